"""Cost of ``output.rerun=true``: the same episode with and without its Rerun recording.

    python benchmarks/bench_rerun.py [--repeat 5] [--decisions 15] [--task fe1] [--selector frontier_utility]

Runs the episode once each way to warm up (importing rerun, building the scene), then ``--repeat``
interleaved pairs in one process, and prints:

    RESULT rerun_overhead_ratio <median wall with / without>   (reported, no target: issue 17 asks
                                                              for the figure, and none was promised)
    RESULT rerun_cpu_ratio <median process CPU time with / without>   (rerun's writer threads included;
                                                                        less sensitive to a loaded machine)
    RESULT rerun_same_episode 1 target == 1    (the recording changes nothing the episode does)
    RESULT rerun_rrd_kb_per_decision <size of episode.rrd / decisions>
    RESULT rerun_import_s <first import of rerun, seconds; paid once per process>

The wall time is ``run_from_config`` (the whole episode with its outputs, bird's-eye PNGs off).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from resultline import emit  # noqa: E402

def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--decisions", type=int, default=15)
    ap.add_argument("--task", default="fe1")
    ap.add_argument("--selector", default="frontier_utility")
    args = ap.parse_args()

    from hydra import compose, initialize_config_module

    from cogexplore.core.app import run_from_config

    def cfg(rerun: bool):
        with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
            return compose(config_name="config", overrides=[
                f"task={args.task}", f"selector={args.selector}", f"loop.max_decisions={args.decisions}",
                "output.topdown_png=false", f"output.rerun={str(rerun).lower()}"])

    def run(rerun: bool, root: Path, name: str) -> tuple[float, float, dict]:
        c = cfg(rerun)
        t0, c0 = time.perf_counter(), time.process_time()
        result = run_from_config(c, root / name)
        return time.perf_counter() - t0, time.process_time() - c0, result

    with tempfile.TemporaryDirectory(prefix="bench-rerun-") as tmp:
        root = Path(tmp)
        t0 = time.perf_counter()
        import rerun  # noqa: F401

        import_s = time.perf_counter() - t0
        run(False, root, "warm_off")
        run(True, root, "warm_on")
        on, off, same = [], [], True
        for i in range(args.repeat):
            # Interleaved, alternating which goes first, so a change in machine load hits both.
            for rerun_on in ((True, False) if i % 2 else (False, True)):
                wall, cpu, result = run(rerun_on, root, f"{'on' if rerun_on else 'off'}_{i}")
                (on if rerun_on else off).append((wall, cpu, result))
        reference = off[0][2]
        for _, _, result in on + off:
            same &= (result["trajectory"] == reference["trajectory"] and result["decisions"] == reference["decisions"]
                     and result["success"] == reference["success"])
        decisions = max(1, reference["decisions"])
        rrd_kb = (root / "on_0" / "episode.rrd").stat().st_size / 1024
        wall_on, wall_off = (statistics.median(r[0] for r in runs) for runs in (on, off))
        cpu_on, cpu_off = (statistics.median(r[1] for r in runs) for runs in (on, off))
        print(json.dumps({"task": args.task, "selector": args.selector, "decisions": reference["decisions"],
                          "sensing_steps": len(reference["trajectory"]),
                          "wall_on_s": [round(r[0], 3) for r in on], "wall_off_s": [round(r[0], 3) for r in off],
                          "cpu_on_s": [round(r[1], 3) for r in on], "cpu_off_s": [round(r[1], 3) for r in off],
                          "rrd_kb": round(rrd_kb, 1)}))
    emit("rerun_overhead_ratio", wall_on / wall_off)
    emit("rerun_cpu_ratio", cpu_on / cpu_off)
    emit("rerun_same_episode", 1.0 if same else 0.0, "==", 1)
    emit("rerun_rrd_kb_per_decision", rrd_kb / decisions)
    emit("rerun_import_s", import_s)
    return 0


if __name__ == "__main__":
    sys.exit(main())
