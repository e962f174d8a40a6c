"""Every benchmark in one command: one table of figures, targets and verdicts, and an exit code.

    python benchmarks/run_all.py [--quick] [--only sim mapping ...] [--target NAME='OP VALUE' ...]

Runs each benchmark script as a subprocess (a fresh interpreter, as a user would run it), shows
its output and reads its ``RESULT <name> <value> [target <op> <value>]`` lines
(``benchmarks/resultline.py``). Prints the table of all figures, then exits 1 if any expected
figure is missing, any target is missed, a RESULT line is malformed, or a benchmark failed; 0
otherwise. Targets are ratios measured side by side in one run, or correctness figures, never
absolute times. ``--target`` replaces (or adds) a figure's target, e.g. to show that a check
can fail: ``--target voxel_vs_octomap_speedup='>= 1000'``. Without ``--quick`` the suite takes
about 10-15 minutes on 2 idle cores.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from resultline import LINE, Target, parse_target  # noqa: E402


@dataclass(frozen=True)
class Bench:
    """One benchmark script, the arguments run_all gives it, and the figures it must print."""

    script: str
    args: tuple[str, ...]
    quick_args: tuple[str, ...]
    expected: tuple[str, ...]
    timeout_s: float


BENCHES: dict[str, Bench] = {
    "sim": Bench("bench_sim.py", ("--repeat", "3"), ("--repeat", "1"),
                 ("sim_fast_path_identical_detections", "sim_detector_fast_vs_full_speedup",
                  "sim_observe_fast_vs_full_speedup", "sim_observe_ms", "sim_lidar_ms", "sim_rtf"), 300),
    # Not --quick in the full suite: its few, sparse scans each map a fresh area, which is not the
    # work the compiled-vs-numpy and voxel-vs-octomap ratios are about.
    "mapping": Bench("bench_mapping.py", (), ("--quick",),
                     ("voxel_points_per_s", "voxel_compiled_vs_numpy_speedup", "voxel_compiled_numpy_identical",
                      "voxel_vs_octomap_speedup", "voxel_octomap_agreement_3d", "voxel_octomap_agreement_2d",
                      "decision_onboard_ms", "decision_onboard_gbplanner_ms"), 500),
    # candidates=lattice vs candidates=gbplanner (GBPlanner's graphs) and a VEFEP decision, per decision
    # on the same Office-2 map and poses; the ratios are reported (issue 14 aims at ~3x, not yet met).
    "candidates": Bench("bench_candidates.py", (), ("--quick",),
                        ("candidates_lattice_ms", "candidates_gbplanner_ms", "candidates_gbplanner_full_ms",
                         "vefep_select_full_graph_ms", "candidates_gbplanner_vs_lattice_cost",
                         "vefep_decision_vs_lattice_cost"), 600),
    "overhead": Bench("bench_overhead.py", ("--episodes", "2", "--rtf-tasks", "fe3"),
                      ("--episodes", "1", "--decisions", "20", "--rtf-tasks", "fe3"),
                      ("overhead_vs_real_decision", "overhead_ms", "overhead_plain_ms", "overhead_replay_ms",
                       "real_decision_ms", "episode_rtf"), 400),
    "perception": Bench("bench_perception.py", ("--steps", "20", "--repeats", "2"), ("--steps", "8", "--repeats", "1"),
                        ("perception_ms_160x120", "perception_ms_320x240", "perception_on_simulator",
                         "perception_320x240_vs_160x120_cost"), 300),
    "protocol": Bench("bench_protocol.py", ("--seeds", "1"), ("--seeds", "1", "--tasks", "fe1", "fe3"),
                      ("protocol_episodes_finished", "protocol_parallel_efficiency", "protocol_projected_wall_s",
                       "protocol_projected_idle_s"), 500),
    "llm": Bench("bench_llm_concurrency.py", ("--decisions", "1"), ("--decisions", "1", "--latency", "0.5"),
                 ("llm_concurrency_ratio", "llm_concurrency_same_decisions", "llm_concurrency_fallbacks"), 400),
    # Whole processes: the default episode (warm embedding cache) vs selector=vefep, interleaved, median.
    "startup": Bench("bench_startup.py", ("--pairs", "5"), ("--pairs", "5"),
                     ("default_vs_vefep_wall_ratio", "default_cold_vs_vefep_wall_ratio", "default_decisions_identical",
                      "default_warm_imports_torch", "default_vs_vefep_rss_ratio", "default_third_party_info_lines"),
                     900),
    # output.rerun=true: episode wall with the recording / without (interleaved, median); needs the viz extra.
    "rerun": Bench("bench_rerun.py", ("--repeat", "5"), ("--repeat", "1", "--decisions", "6"),
                   ("rerun_overhead_ratio", "rerun_cpu_ratio", "rerun_same_episode", "rerun_rrd_kb_per_decision",
                    "rerun_import_s"), 300),
}


@dataclass
class Figure:
    name: str
    value: float | None = None
    target: Target | None = None
    bench: str = ""
    expected: bool = True
    note: str = ""

    @property
    def ok(self) -> bool:
        if self.value is None:
            return not self.expected
        return self.target is None or self.target.met(self.value)

    def verdict(self) -> str:
        if self.value is None:
            return "MISSING" + (f" ({self.note})" if self.note else "")
        if self.target is None:
            return "(info)" if self.expected else "(not expected)"
        return "met" if self.target.met(self.value) else "NOT met"


@dataclass
class Parsed:
    """The RESULT lines of one benchmark's output."""

    values: dict[str, tuple[float, Target | None]] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)


def parse(text: str, where: str = "output") -> Parsed:
    """Read every ``RESULT`` line of ``text``; malformed and repeated lines are problems."""
    out = Parsed()
    for n, line in enumerate(text.splitlines(), 1):
        if not line.startswith("RESULT"):
            continue
        m = LINE.match(line)
        if not m:
            out.problems.append(f"{where} line {n}: malformed RESULT line {line.strip()!r}")
            continue
        name, value, op, tvalue = m.groups()
        if name in out.values:
            out.problems.append(f"{where} line {n}: figure {name} printed twice")
        out.values[name] = (float(value), Target(op, float(tvalue)) if op else None)
    return out


def evaluate(bench: str, spec: Bench, parsed: Parsed, overrides: dict[str, Target], problem: str | None) -> list[Figure]:
    """Figures of one benchmark: every expected one (missing if not printed), then unexpected ones."""
    figures = []
    for name in spec.expected:
        value, target = parsed.values.get(name, (None, None))
        figures.append(Figure(name, value, overrides.get(name, target), bench, note=problem or ""))
    for name, (value, target) in parsed.values.items():
        if name not in spec.expected:
            figures.append(Figure(name, value, overrides.get(name, target), bench, expected=False))
    return figures


def parse_overrides(items: list[str], known: set[str]) -> dict[str, Target]:
    """``["name=>= 5", ...]`` -> {name: Target}; ValueError naming the bad item."""
    out = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"--target {item!r}: expected NAME='OP VALUE', e.g. voxel_vs_octomap_speedup='>= 1000'")
        if name not in known:
            raise ValueError(f"--target {item!r}: no benchmark in this run prints a figure named {name!r}")
        out[name] = parse_target(text)
    return out


def run(script: str, args: tuple[str, ...], timeout: float) -> tuple[str, float, str | None]:
    """(stdout, seconds, problem) of ``python benchmarks/<script> args``; on timeout the whole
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
    print(f"({seconds:.0f} s)", flush=True)
    return out, seconds, None


def fmt(v: float | None) -> str:
    if v is None:
        return "-"
    if math.isinf(v) or math.isnan(v):
        return str(v)
    if abs(v) >= 1e5:
        return f"{v:.3g}"
    if v == int(v) and abs(v) < 1e5:
        return str(int(v))
    return f"{v:.1f}" if abs(v) >= 10 else f"{v:.3g}"


def table(figures: list[Figure]) -> str:
    rows = [("benchmark", "figure", "value", "target", "verdict")]
    rows += [(f.bench, f.name, fmt(f.value), str(f.target or ""), f.verdict()) for f in figures]
    widths = [max(len(r[i]) for r in rows) for i in range(5)]
    lines = [" | ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    lines.insert(1, "-+-".join("-" * w for w in widths))
    return "\n".join(lines)


def suite(names: list[str], quick: bool, overrides: dict[str, Target], runner=run) -> tuple[list[Figure], list[str]]:
    """Run the benchmarks ``names``; (figures, problems)."""
    figures, problems = [], []
    for name in names:
        spec = BENCHES[name]
        out, _, problem = runner(spec.script, spec.quick_args if quick else spec.args, spec.timeout_s)
        parsed = parse(out, where=spec.script)
        problems += parsed.problems
        if problem:
            problems.append(f"{spec.script}: {problem}")
        figures += evaluate(name, spec, parsed, overrides, problem)
    return figures, problems


def main(argv: list[str] | None = None, runner=run) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller runs (a smoke test of the suite)")
    ap.add_argument("--only", nargs="+", choices=list(BENCHES), default=list(BENCHES), help="benchmarks to run")
    ap.add_argument("--target", action="append", default=[], metavar="NAME='OP VALUE'",
                    help="replace or add the target of one figure (repeatable), e.g. voxel_vs_octomap_speedup='>= 1000'")
    ap.add_argument("--list", action="store_true", help="print the expected figures of each benchmark and exit")
    args = ap.parse_args(argv)
    if args.list:
        for name in args.only:
            print(f"{name} ({BENCHES[name].script}): {', '.join(BENCHES[name].expected)}")
        return 0
    try:
        overrides = parse_overrides(args.target, {f for n in args.only for f in BENCHES[n].expected})
    except ValueError as e:
        print(f"run_all.py: {e}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    figures, problems = suite(args.only, args.quick, overrides, runner)
    total = time.perf_counter() - t0

    print("\n" + "=" * 40 + " benchmark summary " + "=" * 40)
    print(table(figures))
    print(f"suite wall time: {total:.0f} s ({total / 60:.1f} min)")
    failed = [f for f in figures if not f.ok]
    for f in failed:
        print(f"FAIL {f.name}: {fmt(f.value)} {('(target ' + str(f.target) + ')') if f.target else ''} {f.verdict()}")
    for p in problems:
        print(f"FAIL {p}")
    if failed or problems:
        print(f"run_all: {len(failed)} figure(s) missing or off target, {len(problems)} problem(s)")
        return 1
    print(f"run_all: all {len(figures)} figures present, {sum(f.target is not None for f in figures)} targets met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
