"""Start-up cost of the default episode: ``cogexplore`` (selector semantic) against ``selector=vefep``.

    python benchmarks/bench_startup.py [--pairs 5] [--keep DIR]

Whole processes, as a user runs them (``.venv/bin/cogexplore`` with the embedded defaults, outputs
included). The embedding cache is a fresh temporary directory (``COGEXPLORE_EMBEDDING_CACHE``), so
the first default run is *cold* (it loads the model and fills the cache) and every later one is
*warm*. Then ``--pairs`` interleaved pairs (the order flips every pair, so drift on a shared machine
cancels), and one more warm run that reports whether torch was imported. Prints:

    RESULT default_vs_vefep_wall_ratio <median warm default / median vefep> target <= 1.3
    RESULT default_cold_vs_vefep_wall_ratio <the cold first run / median vefep>
    RESULT default_decisions_identical <1 if every default run's decisions (choice, point,
           justification, scores) equal the log recorded before the cache (data/, commit 6433657)
           and the cold run's> target == 1
    RESULT default_warm_imports_torch <1 if a warm default run imported torch> target == 0
    RESULT default_vs_vefep_rss_ratio <median peak RSS warm default / vefep>
    RESULT default_third_party_info_lines <INFO lines of other loggers in a warm run's output> target == 0

The wall times (seconds) are printed too. About 3 minutes on 2 idle cores.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from resultline import emit  # noqa: E402

TARGET_RATIO = 1.3
REFERENCE = HERE / "data" / "startup_default_decisions.json"
CLI = Path(sys.executable).with_name("cogexplore")
_PROBE = (
    "import sys\n"
    "from cogexplore.core.cli import main\n"
    "rc = main(sys.argv[1:])\n"
    "print('TORCH_IMPORTED', int('torch' in sys.modules))\n"
    "raise SystemExit(rc)\n"
)
_INFO = re.compile(r"^\[[^\]]*\]\[([^\]]+)\]\[INFO\]")


def run(args: list[str], run_dir: Path, env: dict[str, str], probe: bool = False) -> tuple[float, int, str]:
    """(wall s, peak RSS KiB, stdout+stderr) of one whole process; raises if it fails."""
    cmd = [sys.executable, "-c", _PROBE] if probe else [str(CLI)]
    cmd += [*args, f"hydra.run.dir={run_dir}"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                            cwd=run_dir.parent, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise SystemExit(f"bench_startup: {' '.join(cmd)} exited {proc.returncode}:\n{out}")
    return wall, usage.ru_maxrss, out


def decisions(run_dir: Path) -> list[dict]:
    """What the default episode decided: per decision the choice, point, justification and scores."""
    recs = [json.loads(ln) for ln in (run_dir / "decisions.jsonl").read_text().splitlines() if ln.strip()]
    return [{"step": r["step"], "choice": r["choice"], "chosen": r["chosen"]["number"],
             "xyz": r["chosen"]["xyz"], "justification": r["justification"],
             "scores": (r.get("extras") or {}).get("scores")} for r in recs]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=5, help="interleaved default/vefep pairs (median of these)")
    ap.add_argument("--keep", type=Path, default=None, help="keep the runs' outputs in this directory")
    args = ap.parse_args()
    if args.pairs < 1:
        ap.error("--pairs must be at least 1")
    if not CLI.exists():
        raise SystemExit(f"bench_startup: no cogexplore script next to {sys.executable}")
    reference = json.loads(REFERENCE.read_text())["decisions"]

    with tempfile.TemporaryDirectory(prefix="bench-startup-") as tmp:
        root = args.keep or Path(tmp)
        root.mkdir(parents=True, exist_ok=True)
        env = {**os.environ, "COGEXPLORE_EMBEDDING_CACHE": str(root / "embedding-cache")}
        env.pop("COGEXPLORE_DEBUG", None)
        cold_wall, cold_rss, _ = run([], root / "default-cold", env)
        print(f"cold default run (empty embedding cache): {cold_wall:.1f} s, {cold_rss / 1024:.0f} MiB",
              flush=True)
        walls: dict[str, list[float]] = {"default": [], "vefep": []}
        rss: dict[str, list[int]] = {"default": [], "vefep": []}
        for i in range(args.pairs):
            order = ["default", "vefep"] if i % 2 else ["vefep", "default"]
            for which in order:
                w, m, _ = run([] if which == "default" else ["selector=vefep"], root / f"{which}-{i}", env)
                walls[which].append(w)
                rss[which].append(m)
            print(f"pair {i + 1}: default {walls['default'][-1]:.1f} s, vefep {walls['vefep'][-1]:.1f} s",
                  flush=True)
        _, _, out = run([], root / "default-probe", env, probe=True)

        runs = ["default-cold", "default-probe"] + [f"default-{i}" for i in range(args.pairs)]
        logs = {name: decisions(root / name) for name in runs}
        identical = all(log == reference for log in logs.values())
        for name, log in logs.items():
            if log != reference:
                first = next((i for i, (a, b) in enumerate(zip(log, reference)) if a != b),
                             min(len(log), len(reference)))
                print(f"{name}: decisions differ from {REFERENCE.name} from decision {first} on "
                      f"({len(log)} vs {len(reference)} decisions)")
        torch = re.search(r"^TORCH_IMPORTED (\d)", out, re.MULTILINE)
        info_lines = [ln for ln in out.splitlines()
                      if (m := _INFO.match(ln)) and not m.group(1).startswith(("cogexplore", "hydra"))]
        for ln in info_lines:
            print(f"third-party INFO line: {ln}")

    med_default, med_vefep = statistics.median(walls["default"]), statistics.median(walls["vefep"])
    print(f"median wall: default (warm cache) {med_default:.2f} s, vefep {med_vefep:.2f} s; "
          f"cold default {cold_wall:.2f} s; "
          f"peak RSS default {statistics.median(rss['default']) / 1024:.0f} MiB, "
          f"vefep {statistics.median(rss['vefep']) / 1024:.0f} MiB")
    emit("default_vs_vefep_wall_ratio", med_default / med_vefep, "<=", TARGET_RATIO)
    emit("default_cold_vs_vefep_wall_ratio", cold_wall / med_vefep)
    emit("default_decisions_identical", int(identical), "==", 1)
    emit("default_warm_imports_torch", int(torch.group(1)) if torch else 1, "==", 0)
    emit("default_vs_vefep_rss_ratio", statistics.median(rss["default"]) / statistics.median(rss["vefep"]))
    emit("default_third_party_info_lines", len(info_lines), "==", 0)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
