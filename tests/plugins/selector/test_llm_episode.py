"""Whole episodes with selector=llm llm=openai_compatible against the scripted server."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from cogexplore.testing.llm_server import ChatRequest, ScriptedLLMServer

FAKE_KEY = "sk-fake-episode-key-31415926535-MUST-NOT-APPEAR"


def scripted_model(request: ChatRequest) -> str:
    """Answers each kind of prompt the run sends; every fourth selection reply is malformed."""
    text = request.last_user_text
    if "visual question answering" in text:
        return '["Is there a door?", "Is this an office?", "Are there desks?"]'
    if "Return nothing except the list" in text:
        return '["fire extinguisher", "door", "desk"]'
    if "Summarise this step" in text:
        return "I stood in an office and went to a new point towards unexplored space to look for the target."
    if len(request.messages) == 1 and scripted_model.selections % 4 == 1:
        scripted_model.selections += 1
        return "Hmm, the corridor looks promising."
    scripted_model.selections += len(request.messages) == 1
    numbers = re.findall(r"^(\d+)\. \w+ point.*, new$", text, flags=re.M) or re.findall(
        r"^(\d+)\. ", text, flags=re.M
    )
    return (
        f"The point I have selected is point number: {numbers[-1] if numbers else 1}. My environment can be "
        "described as an office. My reasoning is that this point is new."
    )


def compose(overrides: list[str]):
    from hydra import compose as hydra_compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra

    GlobalHydra.instance().clear()
    with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
        return hydra_compose(config_name="config", overrides=overrides)


def run(server: ScriptedLLMServer, run_dir: Path, cache: Path) -> dict:
    from cogexplore.core.app import run_from_config

    scripted_model.selections = 0
    cfg = compose(
        [
            "selector=llm",
            "llm=openai_compatible",
            f"llm.api_base={server.url}",
            "llm.retries=0",
            "llm.api_key_env=COGEXPLORE_EPISODE_KEY",
            f"llm.cache_dir={cache}",
            "output.topdown_png=false",
            "loop.max_decisions=5",
        ]
    )
    return run_from_config(cfg, run_dir)


def test_llm_episode_records_and_replays(tmp_path: Path, monkeypatch) -> None:
    pytest.importorskip("cogexplore.core.app")
    monkeypatch.setenv("COGEXPLORE_EPISODE_KEY", FAKE_KEY)
    with ScriptedLLMServer(scripted_model) as server:
        first = run(server, tmp_path / "a", tmp_path / "cache")
        requests = server.request_count
        assert requests > 0
        records = [json.loads(line) for line in (tmp_path / "a" / "decisions.jsonl").read_text().splitlines()]
        assert records and first["decisions"] == len(records)
        # Every request is accounted: the episode total (selection, labels, questions) plus the memory
        # compressions, which the loop records per decision in extras["memory_usage"].
        memory_calls = sum(r["extras"].get("memory_usage", {}).get("calls", 0) for r in records)
        assert memory_calls == len(records)
        # the episode total counts every call, memory compression included
        assert first["llm"]["calls"] == requests and first["llm"]["prompt_tokens"] > 0
        for r in records:
            assert r["template"] == "explore.j2" and r["prompt"] and r["raw_reply"] is not None
            assert r["memory_entry"]["summary"].startswith("I stood in an office")
        recovered = [r for r in records if r["extras"].get("recovered_from")]
        assert recovered and all(r["fallback_reason"] is None for r in records)
        # Rerun with the same cache: zero requests, identical decisions.
        second = run(server, tmp_path / "b", tmp_path / "cache")
        assert server.request_count == requests
        again = [json.loads(line) for line in (tmp_path / "b" / "decisions.jsonl").read_text().splitlines()]
        assert [r["choice"] for r in again] == [r["choice"] for r in records]
        assert [r["raw_reply"] for r in again] == [r["raw_reply"] for r in records]
        assert second["success"] == first["success"] and second["path_length_m"] == first["path_length_m"]
    for f in tmp_path.rglob("*"):
        if f.is_file():
            assert FAKE_KEY not in f.read_text(errors="replace"), f
