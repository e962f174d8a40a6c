"""cogexplore's Ray launcher (hydra/launcher=ray_local) runs sweeps as Ray tasks, in the main venv.

Ray is a test dependency (`scripts/install.sh --test`), so these run in CI (marker `ray`). The
cluster is a local one the test starts on 127.0.0.1 with `ray start --head --block` and stops by
its pid at the end; the sweep is the issue's tiny one (4 episodes, 3 decisions each).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.ray

ROOT = Path(__file__).resolve().parents[2]
SWEEP = ["task=fe3", "selector=vefep", "seed=range(4)", "loop.max_decisions=3", "time_limit_s=120",
         "output.topdown_png=false"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _ray_env(home: Path) -> dict[str, str]:
    """The environment of every process here that runs Ray: its traffic stays on the loopback.

    Ray binds to the machine's network address unless told otherwise; the process that heads a
    cluster probes cloud metadata servers (169.254.169.254) unless ``~/ray_bootstrap_config.yaml``
    names the provider, whatever the usage-statistics setting (HOME is a directory holding one);
    and a `ray start` head with usage statistics off reports that to its usage server (sent to a
    closed loopback port here). Checked with strace: only 127.0.0.1 and unix sockets remain.
    """
    home.mkdir(parents=True, exist_ok=True)
    (home / "ray_bootstrap_config.yaml").write_text("provider:\n  type: local\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
    return {**env, "HOME": str(home), "RAY_USAGE_STATS_ENABLED": "0", "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
            "RAY_USAGE_STATS_REPORT_URL": "http://127.0.0.1:9/", "CI": "1"}


def _cli(*args: str, home: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cogexplore", "-m", *args], capture_output=True, text=True,
                          env=_ray_env(home), timeout=timeout, cwd=ROOT)


def _records(sweep_dir: Path) -> list[dict]:
    return [json.loads(p.read_text()) for p in sorted((sweep_dir / "episodes").glob("*.json"))]


def _processes_mentioning(text: str) -> list[int]:
    """Pids of live processes whose command line contains ``text`` (read from /proc)."""
    pids = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                if text in (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace"):
                    pids.append(int(proc.name))
            except OSError:
                pass
    return pids


@pytest.fixture(scope="module")
def ray_cluster():
    """A one-node Ray cluster on 127.0.0.1 (2 CPUs, a small object store): (address, its temp dir)."""
    # Short: Ray's unix socket paths under it must stay below the 107-character limit.
    temp_dir = Path(tempfile.mkdtemp(prefix="cxray-", dir="/tmp"))
    port = _free_port()
    ray = shutil.which("ray", path=str(Path(sys.executable).parent)) or shutil.which("ray")
    assert ray, "the ray command is missing: install the 'ray' extra (scripts/install.sh --test does)"
    env = _ray_env(temp_dir / "home")
    # Ray's token authentication: the head refuses to start without a token, which the sweep's
    # driver then reads from the same (temporary) home.
    token = subprocess.run([ray, "get-auth-token", "--generate"], env=env, capture_output=True, text=True, timeout=120)
    assert token.returncode == 0 or "No such command" in token.stderr, token.stderr[-2000:]  # older Ray: none
    log = (temp_dir / "ray-start.log").open("w")
    head = subprocess.Popen(
        [ray, "start", "--head", "--block", f"--port={port}", "--node-ip-address=127.0.0.1", "--num-cpus=2",
         "--include-dashboard=false", "--object-store-memory=100000000", f"--temp-dir={temp_dir}",
         "--disable-usage-stats"],
        stdout=log, stderr=subprocess.STDOUT, start_new_session=True, env=env)
    try:
        deadline = time.monotonic() + 180
        while "will now block" not in (temp_dir / "ray-start.log").read_text():
            assert head.poll() is None, "ray start exited:\n" + (temp_dir / "ray-start.log").read_text()[-3000:]
            assert time.monotonic() < deadline, "ray start did not come up in 180 s"
            time.sleep(0.5)
        yield f"127.0.0.1:{port}", temp_dir, temp_dir / "home"
    finally:
        head.send_signal(signal.SIGTERM)  # --block: stops the processes of this cluster, then exits
        try:
            head.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(head.pid, signal.SIGKILL)
            head.wait()
        log.close()
        shutil.rmtree(temp_dir, ignore_errors=True)


def test_sweep_on_a_ray_cluster_matches_the_joblib_sweep(ray_cluster, tmp_path):
    address, temp_dir, home = ray_cluster
    ray_dir, joblib_dir = tmp_path / "ray", tmp_path / "joblib"

    out = _cli("hydra/launcher=ray_local", f"hydra.launcher.address={address}", *SWEEP,
               f"hydra.sweep.dir={ray_dir}", home=home)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    records = _records(ray_dir)
    assert sorted(r["seed"] for r in records) == [0, 1, 2, 3]
    # Every episode ran in a worker of the test's cluster: its pid names one of that cluster's
    # worker logs.
    worker_pids = {int(m.group(1)) for p in temp_dir.glob("session_*/logs/worker-*.out")
                   if (m := re.search(r"-(\d+)\.out$", p.name))}
    assert {r["run"]["pid"] for r in records} <= worker_pids, (sorted(worker_pids), out.stdout[-2000:])
    # Each episode's result line reaches the user, the last one too (Ray's own forwarding of worker
    # output is asynchronous: it lost that one when the sweep disconnected right after the job).
    for seed in range(4):
        assert f"fe3 [vefep, seed {seed}]:" in out.stdout, out.stdout[-3000:]

    out = _cli("hydra/launcher=local_parallel", *SWEEP, f"hydra.sweep.dir={joblib_dir}", home=home)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    compare = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "compare_runs.py"), str(ray_dir), str(joblib_dir)],
                             capture_output=True, text=True, timeout=120)
    assert compare.returncode == 0, compare.stdout + compare.stderr
    assert "identical 4, different 0, only in A 0, only in B 0" in compare.stdout
    for seed in range(4):  # the decision logs too, byte for byte
        (a,), (b,) = ray_dir.glob(f"*_seed{seed}/decisions.jsonl"), joblib_dir.glob(f"*_seed{seed}/decisions.jsonl")
        assert a.read_bytes() == b.read_bytes()


def test_a_failed_episode_on_a_cluster_fails_the_command(ray_cluster, tmp_path):
    # The cluster's workers do not inherit the command's environment: the launcher forwards the
    # variable through which a failed job tells the command to exit non-zero.
    address, _, home = ray_cluster
    out = _cli("hydra/launcher=ray_local", f"hydra.launcher.address={address}", "task=fe3", "selector=vefep",
               "seed=0", "task.start.x=500", f"hydra.sweep.dir={tmp_path}", home=home)
    assert out.returncode == 1, out.stdout[-3000:] + out.stderr[-3000:]
    assert "start (500.00, 13.35) is inside an obstacle or outside the scene" in out.stdout + out.stderr


def test_ray_local_starts_its_own_instance_and_stops_it(tmp_path):
    temp_dir = Path(tempfile.mkdtemp(prefix="cxray-", dir="/tmp"))
    try:
        out = _cli("hydra/launcher=ray_local", f"+hydra.launcher.local._temp_dir={temp_dir}", "task=fe3",
                   "selector=vefep", "seed=0", "loop.max_decisions=2", "output.topdown_png=false",
                   f"hydra.sweep.dir={tmp_path / 'sweep'}", home=temp_dir / "home")
        assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
        (record,) = _records(tmp_path / "sweep")
        assert record["seed"] == 0 and record["decisions"] == 2
        assert list(temp_dir.glob("session_*/logs/worker-*.out")), "no Ray worker ran under the launcher's instance"
        deadline = time.monotonic() + 30
        while (left := _processes_mentioning(str(temp_dir))) and time.monotonic() < deadline:
            time.sleep(0.5)
        assert not left, f"the launcher's Ray instance outlived the sweep: pids {left}"
    finally:
        shutil.rmtree(temp_dir, ignore_errors=True)


def test_an_address_inside_init_is_refused_with_one_line(tmp_path):
    out = _cli("hydra/launcher=ray_local", "+hydra.launcher.init.address=auto", "task=fe3", "selector=vefep",
               "seed=0", f"hydra.sweep.dir={tmp_path / 'sweep'}", home=tmp_path / "home", timeout=120)
    assert out.returncode == 1
    assert ("cogexplore: error: choose the cluster with hydra.launcher.address, not an address in init or local"
            in out.stderr), out.stderr[-2000:]


def test_unknown_ray_task_option_is_refused_before_ray_starts(tmp_path):
    out = _cli("hydra/launcher=ray_local", "+hydra.launcher.remote.num_cpu=1", "task=fe3", "selector=vefep",
               "seed=0", f"hydra.sweep.dir={tmp_path / 'sweep'}", home=tmp_path / "home", timeout=120)
    assert out.returncode == 1
    assert "cogexplore: error: hydra.launcher.remote: ValueError: Invalid option keyword num_cpu" in out.stderr, \
        out.stderr[-2000:]
    assert "Started a local Ray instance" not in out.stdout + out.stderr


COLLECT = """
import os, sys, time
import ray
from hydra_plugins.cogexplore_ray_launcher import _core

ray.init(address=sys.argv[1])

@ray.remote(max_retries=0)
def job(i):
    if i == 1:
        os._exit(3)  # the worker dies: Ray cannot finish this job
    time.sleep(2)
    return i, f"job {i} out\\n", ""  # (JobReturn, stdout, stderr) as the launcher's task returns them

refs = [job.remote(i) for i in range(3)]
try:
    _core._collect(ray, refs, ["#0 (seed=0)", "#1 (seed=1)", "#2 (seed=2)"])
except _core.RayLauncherError as e:
    done, _ = ray.wait(refs, num_returns=3, timeout=0)
    print("ERROR", e)
    print("FINISHED", len(done), ray.get(refs[0])[0], ray.get(refs[2])[0])
"""


def test_a_job_ray_cannot_finish_fails_the_sweep_after_the_others(ray_cluster):
    address, _, home = ray_cluster
    out = subprocess.run([sys.executable, "-c", COLLECT, address], capture_output=True, text=True,
                         env=_ray_env(home), timeout=300, cwd=ROOT)
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith(("ERROR", "FINISHED"))]
    assert len(lines) == 2, out.stdout[-2000:] + out.stderr[-2000:]
    assert re.fullmatch(r"ERROR job #1 \(seed=1\) failed in Ray: \w+Error: .+", lines[0]), lines[0]
    assert "\n" not in lines[0]
    assert lines[1] == "FINISHED 3 0 2"  # the other jobs had finished when the error was raised
    assert "job 0 out" in out.stdout and "job 2 out" in out.stdout  # and their output was printed
