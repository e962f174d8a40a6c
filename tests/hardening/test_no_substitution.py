"""No silent substitution: a request the provider rejects (bad key, unknown model, invalid request,
no permission) stops the episode with one line wherever the call is made, and no record is written;
transient faults keep their retries and recorded fallbacks (see test_fault_injection)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from hardening_helpers import cli, compose, llm_overrides

from cogexplore.core.app import run_from_config
from cogexplore.core.errors import ConfigError, LLMRejectedError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.labels import generate_labels
from cogexplore.core.llm import make_llm
from cogexplore.core.prompts import PromptLibrary
from cogexplore.core.registry import registry
from cogexplore.core.results import ResultStore
from cogexplore.core.types import Candidate, CandidateKind, Decision, Pose, Task
from cogexplore.plugins.describer.questions import QuestionSettings, generate_questions
from cogexplore.plugins.detector.synthetic_scene import Box, Region, SyntheticScene
from cogexplore.testing.contracts import sample_selection_context
from cogexplore.testing.fault_server import REJECTIONS, FaultInjectingLLMServer, request_kind

TASK = Task(name="t", scene="s", query="find the fire extinguisher", target="fire extinguisher")
SHORT = ["loop.max_decisions=3", "time_limit_s=120", "env.cameras.width=64", "env.cameras.height=48"]


def client(server: FaultInjectingLLMServer):
    return make_llm({"model": "gpt-4o-typo", "provider": "openai", "api_base": server.url, "retries": 3,
                     "backoff_s": 0.0})


def only(kind: str, fault: str):
    """A schedule that rejects only the requests of one kind (the others are answered)."""
    return lambda request: [fault] if request_kind(request) == kind else []


# -- every call site ---------------------------------------------------------------------------------
@pytest.mark.parametrize("fault", REJECTIONS)
def test_label_generation_aborts(fault: str) -> None:
    with FaultInjectingLLMServer(faults=[fault], rate=1.0) as s:
        with pytest.raises(LLMRejectedError, match="rejected the request"):
            generate_labels(TASK, "an office", client(s), PromptLibrary())
        assert s.request_count == 1  # not retried


def test_question_generation_aborts() -> None:
    with FaultInjectingLLMServer(faults=["401"], rate=1.0) as s:
        with pytest.raises(LLMRejectedError, match="authentication"):
            generate_questions(QuestionSettings(), TASK, client(s), PromptLibrary())


def test_vlm_answers_abort() -> None:
    """Questions are written fine; the first VQA call is rejected (a model without vision, say)."""
    scene = SyntheticScene(
        objects=[Box((3.0, 0.0, 0.35), (0.35, 0.35, 0.7), "fire extinguisher")],
        regions=[Region(-10, -10, 10, 10, "office")],
    )
    obs = scene.observe(Pose(0.0, 0.0), width=64, height=48)
    with FaultInjectingLLMServer(faults=["400"], rate=1.0, fault_kinds_for=only("other", "400")) as s:
        context = PluginContext(llm=client(s), prompts=PromptLibrary())
        describer = registry.build("describer", {"name": "vlm"}, context)
        describer.reset(TASK)
        with pytest.raises(LLMRejectedError, match="bad request"):
            describer.describe(obs, TASK)
        assert [f.request_kind for f in s.injected] == ["other"]


def test_memory_compression_aborts() -> None:
    with FaultInjectingLLMServer(faults=["403"], rate=1.0) as s:
        context = PluginContext(llm=client(s), prompts=PromptLibrary())
        memory = registry.build("memory", {"name": "window"}, context)
        chosen = Candidate(2, CandidateKind.FRONTIER, (3.5, -1.25, 0.0), distance=4.2)
        ctx = dataclasses.replace(sample_selection_context(), step=0)
        with pytest.raises(LLMRejectedError, match="permission"):
            memory.record(Decision(candidate=chosen, justification="a new corridor"), ctx)
        assert memory.recall() == []


# -- whole episodes --------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", ["selection", "labels", "memory"])
def test_episode_aborts_and_writes_no_record(kind: str, tmp_path: Path) -> None:
    """Whichever call is rejected first, even after decisions went well, no record is written."""
    with FaultInjectingLLMServer(faults=["404"], rate=1.0, fault_kinds_for=only(kind, "404")) as s:
        cfg = compose(llm_overrides(s.url, *SHORT, "llm.model=gpt-4o-typo"))
        with pytest.raises(LLMRejectedError, match="gpt-4o-typo.*not found.*llm.model"):
            run_from_config(cfg, tmp_path / "run", store_dir=tmp_path / "store")
        assert s.count("404") == 1 and s.count("404", request_kind=kind) == 1
    assert not (tmp_path / "run" / "result.json").exists()
    assert list(ResultStore(tmp_path / "store").records()) == []


def test_transient_faults_still_complete_with_recorded_fallbacks(tmp_path: Path) -> None:
    """The other side of the line: 503s on every selection call are a recorded fallback."""
    with FaultInjectingLLMServer(faults=["503"], rate=1.0, fault_kinds_for=only("selection", "503")) as s:
        quick = ["llm.retries=1", "llm.backoff_s=0.001", "loop.max_decisions=2"]
        cfg = compose(llm_overrides(s.url, *SHORT, *quick))
        result = run_from_config(cfg, tmp_path / "run")
    assert result["decisions"] == result["fallbacks"] > 0
    assert result["plugin_info"]["selector"] == {"llm_model": "openai/default"}


@pytest.mark.slow
def test_cli_prints_one_line_for_a_rejected_key(tmp_path: Path) -> None:
    with FaultInjectingLLMServer(faults=["401"], rate=1.0) as s:
        proc = cli(*llm_overrides(s.url, *SHORT, f"hydra.run.dir={tmp_path}/run"), cwd=tmp_path, timeout=180)
    assert proc.returncode != 0 and "Traceback" not in proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "authentication" in lines[0] and "llm.api_key_env" in lines[0], proc.stderr
    assert not (tmp_path / "run" / "result.json").exists()


@pytest.mark.slow
def test_cli_refuses_selector_llm_without_a_model(tmp_path: Path) -> None:
    proc = cli("selector=llm", "llm=none", f"hydra.run.dir={tmp_path}/run", cwd=tmp_path, timeout=180)
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert proc.returncode != 0 and len(lines) == 1, proc.stderr
    assert "selector=llm needs a model: add llm=gpt35|haiku|local|openai_compatible" in lines[0]
    assert not (tmp_path / "run" / "result.json").exists()


def test_semantic_episode_records_its_similarity_backend(tmp_path: Path) -> None:
    cfg = compose(["selector=semantic", "selector.backend=embedding", "output.topdown_png=false", *SHORT])
    result = run_from_config(cfg, tmp_path / "run")
    assert result["plugin_info"]["selector"] == {"similarity_backend": "all-MiniLM-L6-v2"}
    stored = json.loads((tmp_path / "run" / "result.json").read_text())
    assert stored["plugin_info"] == result["plugin_info"]


def test_a_refused_plugin_config_closes_the_llm(monkeypatch) -> None:
    """build_pipeline must not leave the model client (a local llama.cpp server) running when a
    later plugin refuses its config."""
    from cogexplore.core.llm import LLMClient
    from cogexplore.core.pipeline import build_pipeline

    closed: list[str] = []
    monkeypatch.setattr(LLMClient, "close", lambda self: closed.append(self.model))
    cfg = compose(llm_overrides("http://127.0.0.1:9/v1", "memory=window", "memory.length=-1"))
    with pytest.raises(ConfigError, match="memory"):
        build_pipeline(cfg)
    assert closed == ["default"]


def test_cached_replay_reproduces_the_charged_clock(tmp_path: Path) -> None:
    """With charge_llm_latency, a replay charges each cached reply the latency recorded with it,
    so the mission clock (and every timestamp in the log) retraces the original episode."""
    cache = tmp_path / "cache"
    timed = [*SHORT, "charge_llm_latency=true", f"llm.cache_dir={cache}", "loop.max_decisions=2"]
    with FaultInjectingLLMServer(faults=["slow"], rate=1.0, slow_s=0.1) as s:
        url = s.url
        recorded = run_from_config(compose(llm_overrides(url, *timed)), tmp_path / "record")
    replay = compose(llm_overrides(url, *timed, "llm.cache_mode=replay"))  # the server is gone
    replayed = run_from_config(replay, tmp_path / "replay")
    assert replayed["llm"]["cached_calls"] == recorded["llm"]["calls"] > 0
    assert replayed["llm"]["latency_s"] == recorded["llm"]["latency_s"] >= 0.1 * recorded["llm"]["calls"]
    assert replayed["sim_time_s"] == recorded["sim_time_s"]
    assert replayed["trajectory"] == recorded["trajectory"]
