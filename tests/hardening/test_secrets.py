"""API keys come from the environment only and are never written: not to run or sweep
directories, not to the LLM cache, not to the console — even when the server echoes the key back."""

from __future__ import annotations

from pathlib import Path

import pytest
from hardening_helpers import cli

from cogexplore.testing.fault_server import cooperative_answer, request_kind
from cogexplore.testing.llm_server import ChatRequest, ScriptedLLMServer, ScriptedReply

FAKE_KEY = "sk-test-FAKE-9f3b7c1d2e4a6b8c0d1e2f3a4b5c6d7e"


def echoing_model(request: ChatRequest) -> ScriptedReply | str:
    """A cooperative model that, like some providers, quotes the key back in an error, once per
    episode (the first selection request), with status ``echoing_model.status``: a transient 500
    (recorded in the decision log, the episode goes on) or a 401 (the run aborts with one line)."""
    auth = request.headers.get("authorization", "")
    if request_kind(request) == "selection" and echoing_model.echo_next:
        echoing_model.echo_next = False
        text = f"Incorrect API key provided: {auth.removeprefix('Bearer ')}"
        return ScriptedReply(status=echoing_model.status, text=text)
    return cooperative_answer(request)


def files_under(*roots: Path) -> list[Path]:
    return [p for root in roots for p in root.rglob("*") if p.is_file()]


@pytest.mark.slow
def test_the_key_is_used_but_never_written(tmp_path: Path) -> None:
    cache = tmp_path / "cache"
    with ScriptedLLMServer(echoing_model) as server:
        llm = ["selector=llm", "llm=openai_compatible", f"llm.api_base={server.url}", "llm.api_key_env=OPENAI_API_KEY",
               f"llm.cache_dir={cache}", "llm.retries=0", "loop.max_decisions=3", "output.topdown_png=false"]
        env = {"OPENAI_API_KEY": FAKE_KEY}
        echoing_model.echo_next, echoing_model.status = True, 500
        one = cli(*llm, f"hydra.run.dir={tmp_path / 'run'}", env=env, cwd=tmp_path)
        assert one.returncode == 0, one.stderr
        echoing_model.echo_next = True
        two = cli("-m", *llm, "seed=0,1", f"hydra.sweep.dir={tmp_path / 'sweep'}", env=env, cwd=tmp_path)
        assert two.returncode == 0, two.stderr
        # A rejected key stops the run; its one-line error quotes the server without the key.
        echoing_model.echo_next, echoing_model.status = True, 401
        three = cli(*llm, "seed=2", f"hydra.run.dir={tmp_path / 'rejected'}", env=env, cwd=tmp_path)
        assert three.returncode != 0 and "Incorrect API key provided: ***" in three.stderr, three.stderr
        # The key was really sent (so the checks below can fail) ...
        assert any(r.headers.get("authorization") == f"Bearer {FAKE_KEY}" for r in server.chat_requests)
    files = files_under(tmp_path / "run", tmp_path / "sweep", tmp_path / "rejected", cache)
    assert len(files) > 10 and any(p.suffix == ".jsonl" for p in files) and any(cache.rglob("*.json"))
    # ... the server quoted it back in an error the decision log records ...
    logs = "".join(p.read_text() for p in files if p.name == "decisions.jsonl")
    assert "Incorrect API key provided" in logs
    # ... and it appears nowhere: not in any file, nor on the console.
    for p in files:
        assert FAKE_KEY.encode() not in p.read_bytes(), p
        assert b"sk-test-FAKE" not in p.read_bytes(), p
    for proc in (one, two, three):
        assert FAKE_KEY not in proc.stdout + proc.stderr
    # Neither the resolved config nor the result names anything but the variable.
    config = (tmp_path / "run" / ".hydra" / "config.yaml").read_text()
    assert "api_key_env: OPENAI_API_KEY" in config
