"""The same resolved config and seed give a byte-identical trajectory, decision log and result
record (but for the run-specific fields) across processes and across the joblib launcher; with an
LLM, replays from the response cache are identical too."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hardening_helpers import cli

from cogexplore.testing.fault_server import FaultInjectingLLMServer

#: Fields that describe the run, not the episode (documented in app.run_from_config).
RUN_SPECIFIC = ("run", "wall_time_s", "run_dir")
EPISODE = ["task=fe3", "time_limit_s=120", "loop.max_decisions=6", "output.topdown_png=false"]


def episode_record(path: Path) -> str:
    record = json.loads(Path(path).read_text())
    for key in RUN_SPECIFIC:
        record.pop(key, None)
    return json.dumps(record, sort_keys=True)


def single(run_dir: Path, *overrides: str) -> Path:
    proc = cli(*EPISODE, *overrides, f"hydra.run.dir={run_dir}", cwd=run_dir.parent)
    assert proc.returncode == 0, proc.stderr
    return run_dir


def sweep(sweep_dir: Path, *overrides: str) -> dict[int, Path]:
    proc = cli("-m", *EPISODE, *overrides, f"hydra.sweep.dir={sweep_dir}", cwd=sweep_dir.parent)
    assert proc.returncode == 0, proc.stderr
    runs = {}
    for p in (sweep_dir / "episodes").glob("*.json"):
        record = json.loads(p.read_text())
        runs[record["seed"]] = Path(record["run_dir"])
    return runs


@pytest.fixture(scope="module")
def baseline(tmp_path_factory) -> dict[int, Path]:
    root = tmp_path_factory.mktemp("determinism")
    return {seed: single(root / f"seed{seed}", f"seed={seed}") for seed in (0, 1)}


@pytest.mark.slow
def test_same_seed_is_byte_identical_across_processes(baseline, tmp_path: Path) -> None:
    again = single(tmp_path / "again", "seed=0")
    assert (again / "decisions.jsonl").read_bytes() == (baseline[0] / "decisions.jsonl").read_bytes()
    assert episode_record(again / "result.json") == episode_record(baseline[0] / "result.json")
    # A different seed is a different episode (the comparison above can fail).
    assert episode_record(baseline[1] / "result.json") != episode_record(baseline[0] / "result.json")


@pytest.mark.slow
def test_joblib_launcher_reproduces_single_runs(baseline, tmp_path: Path) -> None:
    runs = sweep(tmp_path / "sweep", "seed=0,1", "hydra/launcher=local_parallel")
    assert sorted(runs) == [0, 1]
    for seed, run_dir in runs.items():
        assert (run_dir / "decisions.jsonl").read_bytes() == (baseline[seed] / "decisions.jsonl").read_bytes()
        assert episode_record(run_dir / "result.json") == episode_record(baseline[seed] / "result.json")


@pytest.mark.slow
def test_llm_episodes_replay_identically_from_the_cache(tmp_path: Path) -> None:
    cache = tmp_path / "cache"
    # Some slow replies and server errors while recording: they must not leak into the replays.
    with FaultInjectingLLMServer(faults=("slow", "503"), rate=0.3, seed=5) as server:
        llm = ["selector=llm", "llm=openai_compatible", f"llm.api_base={server.url}", f"llm.cache_dir={cache}",
               "llm.backoff_s=0.001", "loop.max_decisions=4"]
        recorded = sweep(tmp_path / "record", "seed=0,1", *llm)
        assert server.request_count > 0
    # The server is gone: the replays can only come from the cache.
    replay = [*llm, "llm.cache_mode=replay"]
    first = sweep(tmp_path / "replay_basic", "seed=0,1", *replay)
    second = sweep(tmp_path / "replay_joblib", "seed=0,1", "hydra/launcher=local_parallel", *replay)
    for seed in (0, 1):
        a, b = first[seed], second[seed]
        assert (a / "decisions.jsonl").read_bytes() == (b / "decisions.jsonl").read_bytes()
        assert episode_record(a / "result.json") == episode_record(b / "result.json")
        # ... and they retrace the recorded episode.
        rec = json.loads((recorded[seed] / "result.json").read_text())
        rep = json.loads((a / "result.json").read_text())
        assert rep["trajectory"] == rec["trajectory"] and rep["llm"]["cached_calls"] == rec["llm"]["calls"] > 0
        choices = [json.loads(line)["choice"] for line in (a / "decisions.jsonl").read_text().splitlines()]
        recorded_choices = [
            json.loads(line)["choice"] for line in (recorded[seed] / "decisions.jsonl").read_text().splitlines()
        ]
        assert choices == recorded_choices
