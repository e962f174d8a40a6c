"""benchmarks/compare_runs.py tells identical result stores from differing ones."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "compare_runs.py"


def store(root: Path, episodes: dict[tuple, list]) -> Path:
    (root / "episodes").mkdir(parents=True)
    for i, ((task, selector, seed), traj) in enumerate(episodes.items()):
        rec = {"task": task, "selector": selector, "seed": seed, "trajectory": traj, "path_length_m": len(traj),
               "decisions": 2, "success": True, "sim_time_s": 9.5}
        (root / "episodes" / f"{i}.json").write_text(json.dumps(rec))
    return root


def run(a: Path, b: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), str(a), str(b)], capture_output=True, text=True)


def test_identical_and_differing_stores(tmp_path: Path):
    base = {("fe1", "vefep", 0): [[0, 0, 0], [1, 0, 0]], ("fe2", "vefep", 1): [[0, 0, 0]]}
    a = store(tmp_path / "a", base)
    same = run(a, store(tmp_path / "b", base))
    assert same.returncode == 0 and "identical 2, different 0" in same.stdout
    moved = dict(base) | {("fe2", "vefep", 1): [[0, 0, 0], [0, 1, 0]], ("fe3", "oracle", 0): [[0, 0, 0]]}
    diff = run(a, store(tmp_path / "c", moved))
    assert diff.returncode == 1
    assert "DIFF ('fe2', 'vefep', 1): trajectory, path_length_m" in diff.stdout
    assert "identical 1, different 1, only in A 0, only in B 1" in diff.stdout
