"""benchmarks/run_all.py: RESULT parsing, targets and the exit code, on canned output (no benchmark runs)."""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

import pytest

BENCH_DIR = Path(__file__).resolve().parents[2] / "benchmarks"


sys.path.insert(0, str(BENCH_DIR))
run_all = importlib.import_module("run_all")
resultline = importlib.import_module("resultline")


def canned(values: dict[str, str]) -> str:
    """Benchmark-like output: chatter and one RESULT line per figure (value text as given)."""
    return "== some benchmark ==\nvoxel: 30 ms/scan\n" + "".join(f"RESULT {k} {v}\n" for k, v in values.items())


def all_met() -> dict[str, str]:
    """For every expected figure, a line that meets a target (or has none)."""
    out = {}
    for spec in run_all.BENCHES.values():
        for i, name in enumerate(spec.expected):
            out[name] = "13.2 target >= 5" if i % 2 == 0 else "7.5"
    return out


class FakeRunner:
    """Stands in for running the scripts: returns canned output per script, records the calls."""

    def __init__(self, lines: dict[str, str], problems: dict[str, str] | None = None) -> None:
        self.lines, self.problems, self.calls = lines, problems or {}, []

    def __call__(self, script, args, timeout):
        self.calls.append((script, args))
        spec = next(s for s in run_all.BENCHES.values() if s.script == script)
        mine = {k: v for k, v in self.lines.items() if k in spec.expected or k.startswith(script)}
        return canned(mine), 1.0, self.problems.get(script)


def test_parse_reads_values_and_targets_and_ignores_other_lines():
    p = run_all.parse(canned({"a": "13.2 target >= 5", "b": "1e-3", "c": "1 target == 1", "d": "inf"}))
    assert p.problems == []
    assert p.values["a"] == (13.2, resultline.Target(">=", 5.0))
    assert p.values["b"] == (0.001, None)
    assert p.values["c"][1] == resultline.Target("==", 1.0)
    assert p.values["d"][0] == float("inf")


@pytest.mark.parametrize("line", ["RESULT a", "RESULT a fast", "RESULT a 1 target ~ 2", "RESULT a 1 target >=",
                                  "RESULT a 1 extra", "RESULTS a 1"])
def test_malformed_result_lines_are_problems(line):
    p = run_all.parse(f"x\n{line}\n", where="bench_x.py")
    assert p.values == {} and len(p.problems) == 1
    assert "bench_x.py line 2" in p.problems[0] and line in p.problems[0]


def test_a_figure_printed_twice_is_a_problem():
    p = run_all.parse(canned({"a": "1"}) + "RESULT a 2\n")
    assert p.values["a"] == (2.0, None) and "printed twice" in p.problems[0]


@pytest.mark.parametrize("op, value, target, met", [(">=", 5, 5, True), (">=", 4.99, 5, False), ("<=", 0.1, 0.1, True),
                                                    ("<", 0.1, 0.1, False), (">", 6, 5, True), ("==", 1, 1, True),
                                                    ("==", 0.999, 1, False), (">=", float("nan"), 0, False)])
def test_target_comparisons(op, value, target, met):
    assert resultline.Target(op, target).met(value) is met


def test_emit_prints_the_format_run_all_reads(capsys):
    resultline.emit("voxel_vs_octomap_speedup", 13.2, ">=", 5)
    resultline.emit("overhead_ms", 3.25)
    p = run_all.parse(capsys.readouterr().out)
    assert p.problems == [] and p.values == {"voxel_vs_octomap_speedup": (13.2, resultline.Target(">=", 5.0)),
                                             "overhead_ms": (3.25, None)}


def test_every_benchmark_prints_exactly_the_figures_run_all_expects():
    """The old suite parsed lines bench_sim.py no longer printed: keep scripts and expectations in step."""
    for name, spec in run_all.BENCHES.items():
        source = (BENCH_DIR / spec.script).read_text()
        emitted = re.findall(r'\bemit\(\s*"([^"]+)"', source)
        assert sorted(emitted) == sorted(spec.expected), name
        assert "--quick" not in spec.args


def test_all_figures_present_and_met_exits_0(capsys):
    runner = FakeRunner(all_met())
    assert run_all.main([], runner=runner) == 0
    out = capsys.readouterr().out
    assert "all" in out.splitlines()[-1] and "targets met" in out
    assert [c[0] for c in runner.calls] == [s.script for s in run_all.BENCHES.values()]
    for name in all_met():  # the table shows every figure
        assert re.search(rf"\| {name} +\| ", out), name


def test_a_missing_figure_exits_1():
    lines = all_met()
    del lines["sim_observe_fast_vs_full_speedup"]
    figures, problems = run_all.suite(list(run_all.BENCHES), False, {}, FakeRunner(lines))
    missing = [f for f in figures if not f.ok]
    assert [f.name for f in missing] == ["sim_observe_fast_vs_full_speedup"] and missing[0].verdict() == "MISSING"
    assert run_all.main([], runner=FakeRunner(lines)) == 1


def test_a_missed_target_exits_1(capsys):
    lines = all_met()
    lines["voxel_vs_octomap_speedup"] = "3.1 target >= 5"
    assert run_all.main(["--only", "mapping"], runner=FakeRunner(lines)) == 1
    assert "FAIL voxel_vs_octomap_speedup: 3.1 (target >= 5) NOT met" in capsys.readouterr().out


def test_a_tightened_target_fails_and_a_loosened_one_passes(capsys):
    lines = all_met()
    lines["voxel_vs_octomap_speedup"] = "13.2 target >= 5"
    assert run_all.main(["--only", "mapping"], runner=FakeRunner(lines)) == 0
    assert run_all.main(["--only", "mapping", "--target", "voxel_vs_octomap_speedup=>= 1000"],
                        runner=FakeRunner(lines)) == 1
    assert "13.2 (target >= 1000) NOT met" in capsys.readouterr().out
    lines["voxel_vs_octomap_speedup"] = "3.1 target >= 5"
    assert run_all.main(["--only", "mapping", "--target", "voxel_vs_octomap_speedup=>=3"],
                        runner=FakeRunner(lines)) == 0
    # An info figure (no target of its own) can be given one too.
    lines["voxel_vs_octomap_speedup"] = "13.2 target >= 5"
    assert run_all.main(["--only", "mapping", "--target", "decision_onboard_ms=< 1"], runner=FakeRunner(lines)) == 1


@pytest.mark.parametrize("item, problem", [("voxel_vs_octomap_speedup", "expected NAME='OP VALUE'"),
                                           ("no_such_figure=>= 1", "no benchmark in this run prints"),
                                           ("voxel_vs_octomap_speedup=about 5", "bad target 'about 5'"),
                                           ("sim_rtf=>= 1", "no benchmark in this run prints")])
def test_bad_target_options_are_refused_naming_them(item, problem, capsys):
    assert run_all.main(["--only", "mapping", "--target", item], runner=FakeRunner(all_met())) == 2
    assert problem in capsys.readouterr().err


def test_a_failed_benchmark_exits_1_even_with_its_figures():
    runner = FakeRunner(all_met(), problems={"bench_sim.py": "exit 1: Traceback"})
    figures, problems = run_all.suite(["sim"], False, {}, runner)
    assert all(f.ok for f in figures) and problems == ["bench_sim.py: exit 1: Traceback"]
    assert run_all.main(["--only", "sim"], runner=runner) == 1


def test_malformed_line_in_a_benchmark_exits_1():
    lines = {**all_met(), "sim_rtf": "fast"}
    assert run_all.main(["--only", "sim"], runner=FakeRunner(lines)) == 1


def test_quick_uses_each_benchmarks_small_arguments():
    runner = FakeRunner(all_met())
    run_all.main(["--quick"], runner=runner)
    assert [c[1] for c in runner.calls] == [s.quick_args for s in run_all.BENCHES.values()]
