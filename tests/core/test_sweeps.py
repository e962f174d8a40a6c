"""Hydra multiruns of real episodes: a killed sweep resumes without losing or duplicating an
episode, and the joblib launcher runs episodes in parallel processes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

EPISODE = ["task=fe3", "selector=frontier_utility", "time_limit_s=90", "output.topdown_png=false"]


def sweep(directory: Path, *overrides: str, **kw) -> subprocess.Popen:
    env = {**os.environ, "CI": "1"}
    return subprocess.Popen(
        [sys.executable, "-m", "cogexplore", "-m", *EPISODE, f"hydra.sweep.dir={directory}", *overrides],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env, start_new_session=True, **kw,
    )


def records(directory: Path) -> dict[str, dict]:
    out = {}
    for p in (directory / "episodes").glob("*.json"):
        out[p.stem] = json.loads(p.read_text())
    return out


@pytest.mark.slow
def test_killed_sweep_resumes_with_every_episode_exactly_once(tmp_path):
    seeds = "seed=0,1,2,3"
    proc = sweep(tmp_path, seeds)
    deadline = time.time() + 300
    while time.time() < deadline and len(records(tmp_path)) < 2 and proc.poll() is None:
        time.sleep(0.2)
    assert proc.poll() is None, "the sweep finished before it could be killed: " + proc.stdout.read()
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = {k: (tmp_path / "episodes" / f"{k}.json").read_bytes() for k in records(tmp_path)}
    assert 2 <= len(before) < 4

    rerun = sweep(tmp_path, seeds)
    out, _ = rerun.communicate(timeout=600)
    assert rerun.returncode == 0, out
    after = records(tmp_path)
    assert sorted(r["seed"] for r in after.values()) == [0, 1, 2, 3]
    assert len(after) == 4 and all(k == r["key"] for k, r in after.items())
    for key, raw in before.items():  # finished episodes were skipped, not rerun
        assert (tmp_path / "episodes" / f"{key}.json").read_bytes() == raw
    assert out.count("already finished, skipped") == len(before)
    assert not list((tmp_path / "episodes").glob(".*.tmp"))


@pytest.mark.slow
def test_joblib_launcher_runs_episodes_in_parallel_processes(tmp_path):
    proc = sweep(tmp_path, "seed=0,1", "hydra/launcher=local_parallel")
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out
    recs = sorted(records(tmp_path).values(), key=lambda r: r["run"]["started"])
    assert [r["seed"] for r in sorted(recs, key=lambda r: r["seed"])] == [0, 1]
    assert recs[0]["run"]["pid"] != recs[1]["run"]["pid"]
    assert recs[1]["run"]["started"] < recs[0]["run"]["finished"], "the episodes did not overlap in time"
