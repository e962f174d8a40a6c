"""benchmarks/compare_runs.py tells identical result stores from differing ones, and fails when
there is nothing (or not everything) to compare."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from cogexplore.core.results import config_key

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "compare_runs.py"


def record(task, selector, seed, traj, code="c1", finished=1.0, with_config_key=True):
    config = {"seed": seed, "task": {"name": task}, "selector": {"name": selector}, "output": {"dir": code}}
    rec = {"task": task, "selector": selector, "seed": seed, "trajectory": traj, "path_length_m": len(traj),
           "decisions": 2, "success": True, "sim_time_s": 9.5, "config": config,
           "code": {"source_sha": code}, "key": f"{task}{selector}{seed}{code}", "run": {"finished": finished}}
    if with_config_key:  # records of older code carry no config_key
        rec["config_key"] = config_key(config)
    return rec


def store(root: Path, episodes: dict[tuple, list], **kw) -> Path:
    (root / "episodes").mkdir(parents=True, exist_ok=True)
    for (task, selector, seed), traj in episodes.items():
        rec = record(task, selector, seed, traj, **kw)
        (root / "episodes" / f"{rec['key']}.json").write_text(json.dumps(rec))
    return root


def run(a: Path, b: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), str(a), str(b)], capture_output=True, text=True)


BASE = {("fe1", "vefep", 0): [[0, 0, 0], [1, 0, 0]], ("fe2", "vefep", 1): [[0, 0, 0]]}


def test_identical_and_differing_stores(tmp_path: Path):
    a = store(tmp_path / "a", BASE)
    same = run(a, store(tmp_path / "b", BASE))
    assert same.returncode == 0 and "identical 2, different 0, only in A 0, only in B 0" in same.stdout
    moved = dict(BASE) | {("fe2", "vefep", 1): [[0, 0, 0], [0, 1, 0]]}
    diff = run(a, store(tmp_path / "c", moved))
    assert diff.returncode == 1
    assert "DIFF fe2/vefep/seed 1" in diff.stdout and "trajectory, path_length_m" in diff.stdout


def test_unmatched_or_disjoint_or_empty_stores_fail(tmp_path: Path):
    a = store(tmp_path / "a", BASE)
    extra = run(a, store(tmp_path / "b", dict(BASE) | {("fe3", "oracle", 0): [[0, 0, 0]]}))
    assert extra.returncode == 1 and "ONLY IN B fe3/oracle/seed 0" in extra.stdout
    assert "identical 2, different 0, only in A 0, only in B 1" in extra.stdout
    assert "do not hold the same episodes" in extra.stderr

    disjoint = run(a, store(tmp_path / "c", {("fe3", "oracle", 0): [[0, 0, 0]]}))
    assert disjoint.returncode == 1 and "share no episode" in disjoint.stderr

    (tmp_path / "empty" / "episodes").mkdir(parents=True)
    empty = run(a, tmp_path / "empty")
    assert empty.returncode == 1 and "holds no episode records" in empty.stderr and str(tmp_path / "empty") in empty.stderr
    missing = run(tmp_path / "nowhere", a)
    assert missing.returncode == 1 and "no result store here" in missing.stderr


def test_runs_of_different_code_match_by_config_key(tmp_path: Path):
    old = store(tmp_path / "old", BASE, code="c1", with_config_key=False)  # older records: key from config
    new = store(tmp_path / "new", BASE, code="c2")  # other store keys (code), other output dir
    result = run(old, new)
    assert result.returncode == 0 and "identical 2" in result.stdout, result.stdout + result.stderr


def test_a_store_rerun_on_new_code_is_compared_by_its_latest_records(tmp_path: Path):
    a = store(tmp_path / "a", BASE, code="c1", finished=1.0)
    store(tmp_path / "a", dict(BASE) | {("fe1", "vefep", 0): [[9, 9, 9]]}, code="c2", finished=2.0)
    result = run(a, store(tmp_path / "b", BASE))
    assert result.returncode == 1 and "DIFF fe1/vefep/seed 0" in result.stdout
    assert "older records left out: A 2, B 0" in result.stdout
