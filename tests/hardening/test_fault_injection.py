"""LLM episodes against a server that injects faults: every episode completes, every fault and
fallback is in the decision log, and the time the faults cost is charged to the mission clock."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hardening_helpers import compose, decisions, llm_overrides

from cogexplore.core.app import run_from_config
from cogexplore.testing.fault_server import (
    ALL_FAULTS,
    CONTENT_FAULTS,
    TRANSPORT_FAULTS,
    FaultInjectingLLMServer,
    request_kind,
)
from cogexplore.testing.llm_server import ChatRequest

#: Client settings that make a fault cheap: 0.25 s timeouts, millisecond backoff, 6 retries.
QUICK = ["llm.timeout_s=0.25", "llm.backoff_s=0.001", "llm.retries=6"]
#: Injected timeouts answer after this long, well past the client's timeout.
SERVER_TIMEOUT_S = 0.8
#: Cheap episodes: small camera images, a new decision after every metre.
CHEAP = ["env.cameras.width=64", "env.cameras.height=48", "loop.max_leg_m=1.0"]


def logged_faults(records: list[dict]) -> list[dict]:
    """Every failed attempt the decision log shows (selection, questions, labels and memory calls)."""
    out = []
    for r in records:
        for key in ("llm_faults", "memory_llm_faults"):
            out.extend(e for e in r["extras"].get(key, []) if e["event"] == "fault")
    return out


def content_problems(records: list[dict]) -> list[str]:
    """Unusable replies the selector recorded (LLM call failures are listed separately)."""
    return [p for r in records for p in r["extras"].get("problems", []) if not p.startswith("llm_error")]


def run_episodes(server: FaultInjectingLLMServer, root: Path, seeds: range, *extra: str) -> list[dict]:
    results = []
    for seed in seeds:
        cfg = compose(llm_overrides(server.url, *QUICK, *CHEAP, f"seed={seed}", *extra))
        results.append(run_from_config(cfg, root / f"ep{seed}"))
    return results


@pytest.mark.slow
def test_a_thousand_injected_faults_are_survived_and_logged(tmp_path: Path) -> None:
    # Mostly transport faults, so that calls fail several times in a row (and sometimes give up).
    weights = {k: 4.0 for k in TRANSPORT_FAULTS if k != "timeout"}
    server = FaultInjectingLLMServer(
        faults=ALL_FAULTS, rate=0.9, seed=1, timeout_s=SERVER_TIMEOUT_S, slow_s=0.02, weights=weights
    )
    total_records = []
    with server:
        results = []
        seed = 0
        # Short episodes until at least 1,000 faults were injected (about 10 episodes).
        while server.count(*TRANSPORT_FAULTS, *CONTENT_FAULTS) < 1000:
            assert seed < 40, f"only {server.count()} faults after {seed} episodes"
            results += run_episodes(server, tmp_path, range(seed, seed + 1), "loop.max_decisions=12")
            seed += 1
    injected = server.counts()
    transport = sum(injected[k] for k in TRANSPORT_FAULTS)
    content = sum(injected[k] for k in CONTENT_FAULTS)
    assert transport + content >= 1000
    assert all(injected[k] > 0 for k in ALL_FAULTS), injected  # every kind was exercised

    fallbacks = 0
    for seed, result in enumerate(results):
        run_dir = tmp_path / f"ep{seed}"
        records = decisions(run_dir)
        total_records += records
        stored = json.loads((run_dir / "result.json").read_text())
        assert stored["decisions"] == len(records) == result["decisions"] > 0  # the episode completed
        assert stored["fallbacks"] == sum(r["fallback_reason"] is not None for r in records)
        fallbacks += stored["fallbacks"]
        for r in records:
            if r["fallback_reason"]:
                assert r["justification"].startswith("Fallback (nearest)")

    # Every injected fault is in the log exactly once: transport faults as failed attempts ...
    faults = logged_faults(total_records)
    assert len(faults) == transport, (len(faults), injected)
    # ... and unusable replies as the selector's problems.
    assert len(content_problems(total_records)) == content
    # Calls that failed on every attempt end in a recorded give-up and a fallback.
    gave_up = [e for r in total_records for k in ("llm_faults", "memory_llm_faults")
               for e in r["extras"].get(k, []) if e["event"] == "gave_up"]
    assert gave_up and fallbacks > 0
    assert any(r["extras"].get("memory_fallback", "").startswith("llm_error") for r in total_records)
    # Huge replies are stored cut, not verbatim.
    assert max(len(rep) for r in total_records for rep in r["extras"].get("replies", [])) < 25_000


def _selection_timeouts_only(request: ChatRequest) -> list[str]:
    return ["timeout", "503"] if request_kind(request) in ("selection", "memory") else []


def test_time_lost_to_faults_is_charged_to_the_mission_clock(tmp_path: Path) -> None:
    def episode(charge: bool) -> dict:
        server = FaultInjectingLLMServer(
            faults=("timeout", "503"), rate=0.6, seed=3, timeout_s=SERVER_TIMEOUT_S,
            fault_kinds_for=_selection_timeouts_only,
        )
        with server:
            (result,) = run_episodes(
                server, tmp_path / str(charge), range(1), "loop.max_decisions=3",
                f"charge_llm_latency={str(charge).lower()}",
            )
            result["timeouts"] = server.count("timeout")
        return result

    free, charged = episode(False), episode(True)
    assert charged["timeouts"] == free["timeouts"] > 0
    # The same faults, the same decisions and path: the clocks differ by exactly the LLM time ...
    assert charged["trajectory"] == free["trajectory"]
    lost = charged["sim_time_s"] - free["sim_time_s"]
    assert lost == pytest.approx(charged["llm"]["latency_s"], abs=0.01)
    # ... which includes every timed-out attempt (0.25 s each), not just the final successful ones.
    assert lost >= 0.25 * charged["timeouts"]
