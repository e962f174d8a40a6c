"""Every benchmark in one command, with one table of figures, targets and verdicts.

    python benchmarks/run_all.py [--quick] [--only sim mapping overhead protocol llm]

Runs each benchmark script as a subprocess (so each measures a fresh interpreter, as a user would
run it), shows its output, parses its figures and prints a table: figure, value, target, met /
not met. A benchmark that fails or is not available is marked so instead of stopping the suite.
The suite is meant to finish in under 15 minutes on 2 cores.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent


@dataclass
class Figure:
    name: str
    value: float | None
    unit: str
    target: str = ""
    check: Callable[[float], bool] | None = None
    note: str = ""

    def verdict(self) -> str:
        if self.value is None:
            return "n/a: " + (self.note or "not measured")
        if self.check is None:
            return "(info)"
        verdict = "met" if self.check(self.value) else "NOT met"
        return f"{verdict} ({self.note})" if self.note else verdict


def run(script: str, *args: str, timeout: float) -> tuple[str, float, str | None]:
    """(output, seconds, problem) of ``python benchmarks/<script> args``; on timeout the whole
    process group (worker pools included) is killed."""
    path = HERE / script
    if not path.is_file():
        return "", 0.0, f"{script} does not exist"
    t0 = time.perf_counter()
    print(f"\n### {script} {' '.join(args)}", flush=True)
    proc = subprocess.Popen([sys.executable, str(path), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env={**os.environ, "CI": "1"}, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        print(out.rstrip())
        return out, time.perf_counter() - t0, f"timed out after {timeout:.0f} s"
    seconds = time.perf_counter() - t0
    print(out.rstrip())
    if proc.returncode != 0:
        tail = (err.strip().splitlines() or ["?"])[-1]
        print(err.rstrip()[-1500:])
        return out, seconds, f"exit {proc.returncode}: {tail[:160]}"
    print(f"({seconds:.0f} s)")
    return out, seconds, None


def grab(pattern: str, text: str) -> float | None:
    m = re.search(pattern, text, flags=re.M)
    return float(m.group(1)) if m else None


def result(name: str, text: str) -> float | None:
    return grab(rf"^RESULT {re.escape(name)} ([-0-9.eE+]+)", text)


def bench_sim(quick: bool) -> list[Figure]:
    out, _, problem = run("bench_sim.py", "--repeat", "10" if quick else "30", timeout=300)
    rays = None
    m = re.search(r"lidar (\d+)x(\d+) rays, cameras (\d+) x (\d+)x(\d+)", out)
    obs_ms = grab(r"full observation:\s+([0-9.]+) ms", out)
    if m and obs_ms:
        beams, az, cams, w, h = (int(g) for g in m.groups())
        rays = (beams * az + cams * w * h) / (obs_ms / 1e3)
    rtf = grab(r"episode-like run: .* real-time factor ([0-9.]+)x", out)
    lidar_rtf = grab(r"lidar-only moves: real-time factor ([0-9.]+)x", out)
    note = problem or ""
    return [
        Figure("raycast throughput (lidar + 3 cameras)", rays, "rays/s", note=note),
        Figure("simulator real-time factor (lidar + cameras every 1 m)", rtf, "x", ">= 1000x",
               lambda v: v >= 1000, note),
        Figure("simulator real-time factor (lidar only)", lidar_rtf, "x", ">= 1000x", lambda v: v >= 1000, note),
    ]


def bench_mapping(quick: bool) -> list[Figure]:
    out, _, problem = run("bench_mapping.py", *(["--quick"] if quick else []), timeout=400)
    voxel = grab(r"^voxel\s*:.*?([0-9.]+) k points/s", out)
    octo = grab(r"^octomap\s*:.*?([0-9.]+) k points/s", out)
    ratio = grab(r"ratio voxel/octomap: ([0-9.]+)", out)
    note = problem or ("" if ratio is not None else "bench_mapping.py printed no ratio (not finished?)")
    return [
        Figure("mapper throughput, voxel", voxel * 1e3 if voxel else None, "points/s", note=note),
        Figure("mapper throughput, octomap", octo * 1e3 if octo else None, "points/s", note=note),
        Figure("voxel / octomap throughput", ratio, "x", ">= 5x", lambda v: v >= 5, note),
    ]


def bench_overhead(quick: bool) -> list[Figure]:
    args = ["--episodes", "2" if quick else "3", "--rtf-tasks", "fe3"]
    out, _, problem = run("bench_overhead.py", *args, timeout=400)
    note = problem or ""
    return [
        Figure("framework overhead per decision, excl. LLM wait", result("overhead_ms", out), "ms", "<= 20 ms",
               lambda v: v <= 20, note),
        Figure("  loop alone (no LLM) per decision", result("overhead_plain_ms", out), "ms", note=note),
        Figure("  replayed from the LLM cache per decision", result("overhead_replay_ms", out), "ms", note=note),
        Figure("episode real-time factor (real pipeline)", result("episode_rtf", out), "x", ">= 1000x",
               lambda v: v >= 1000, note),
    ]


PROTOCOL_EPISODES = 7 * 3 * 15  # tasks x non-LLM methods x seeds


def bench_protocol(quick: bool) -> list[Figure]:
    """``bench_protocol.py --seeds 2``, within a time cap; if the cap is hit, the projection comes
    from the episodes finished by then (records in its --out directory)."""
    seeds = "1" if quick else "2"
    out_dir = Path(tempfile.mkdtemp(prefix="cogexplore_protocol_suite_"))
    cap = 240 if quick else 360
    out, seconds, problem = run("bench_protocol.py", "--seeds", seeds, "--out", str(out_dir), timeout=cap)
    projected = grab(r"projected full protocol \(\d+ episodes\): ([0-9.]+) s", out)
    note = problem or ""
    label = f"paper protocol wall time, non-LLM methods (projected from {seeds} seeds to 15)"
    if projected is None:
        done = []
        for p in (out_dir / "episodes").glob("*.json"):
            try:
                done.append(json.loads(p.read_text()))
            except (OSError, ValueError):
                pass
        if done:
            projected = seconds * PROTOCOL_EPISODES / len(done)
            methods = sorted({d["selector"] for d in done})
            label = f"paper protocol wall time, non-LLM methods (projected from {len(done)} finished episodes)"
            note = f"{problem}; {len(done)} episodes ({', '.join(methods)}) finished in {seconds:.0f} s"
    return [Figure(label, projected, "s", "<= 600 s", lambda v: v <= 600, note)]


def bench_llm(quick: bool) -> list[Figure]:
    args = ["--decisions", "1" if quick else "2"]
    out, _, problem = run("bench_llm_concurrency.py", *args, timeout=400)
    return [
        Figure("LLM-episode throughput, 8 concurrent / 1 (1 s model latency)", result("llm_concurrency_ratio", out),
               "x", ">= 6x", lambda v: v >= 6, problem or ""),
    ]


BENCHES = {"sim": bench_sim, "mapping": bench_mapping, "overhead": bench_overhead, "llm": bench_llm,
           "protocol": bench_protocol}


def fmt(v: float | None) -> str:
    if v is None:
        return "-"
    if abs(v) >= 1e5:
        return f"{v:.3g}"
    return f"{v:.1f}" if abs(v) >= 10 else f"{v:.2f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller runs (a smoke test of the suite)")
    ap.add_argument("--only", nargs="+", choices=list(BENCHES), default=list(BENCHES))
    args = ap.parse_args()
    t0 = time.perf_counter()
    figures: list[Figure] = []
    for name in args.only:
        figures += BENCHES[name](args.quick)
    total = time.perf_counter() - t0

    rows = [("figure", "value", "unit", "target", "verdict")]
    rows += [(f.name, fmt(f.value), f.unit, f.target, f.verdict()) for f in figures]
    widths = [max(len(r[i]) for r in rows) for i in range(5)]
    print("\n" + "=" * 40 + " benchmark summary " + "=" * 40)
    for i, r in enumerate(rows):
        print(" | ".join(c.ljust(w) for c, w in zip(r, widths)))
        if i == 0:
            print("-+-".join("-" * w for w in widths))
    print(f"suite wall time: {total:.0f} s ({total / 60:.1f} min; budget 15 min)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
