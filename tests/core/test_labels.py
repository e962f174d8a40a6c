"""Label matching, robust list parsing and LLM label generation (fakes and a scripted server)."""

from __future__ import annotations

from pathlib import Path

import pytest

from cogexplore.core.errors import LLMError
from cogexplore.core.labels import (
    default_labels,
    generate_labels,
    label_similarity,
    labels_match,
    normalize_label,
    parse_list_reply,
    query_class_score,
)
from cogexplore.core.types import LLMUsage, Task

TEMPLATES = Path(__file__).resolve().parents[2] / "prompts" / "templates"
TASK = Task(
    "fe1",
    "Find the fire extinguisher in the office.",
    "fire extinguisher",
    "office1",
    labels=["fire extinguisher", "red sign"],
)


def test_normalize_label():
    assert normalize_label("  The Fire-Extinguishers ") == "fire extinguisher"
    assert normalize_label("bookshelves") == "bookshelf"
    assert normalize_label("boxes") == "box"
    assert normalize_label("glass") == "glass"
    assert normalize_label("an office_chair") == "office chair"


@pytest.mark.parametrize(
    "a, b, match",
    [
        ("sofa", "couch", True),
        ("book shelf", "bookshelf", True),
        ("trash can", "wastebasket", True),
        ("chair", "office chair", True),
        ("fire extinguisher", "fire extinguisher", True),
        ("fire extinguisher", "fire extingusher", True),  # a typo
        ("coffee table", "side table", False),
        ("chair", "table", False),
        ("whiteboard", "whiteboard eraser", False),
        ("", "chair", False),
    ],
)
def test_label_similarity(a, b, match):
    assert labels_match(a, b) is match
    assert label_similarity(a, b) == pytest.approx(label_similarity(b, a))


def test_query_class_score_is_directional():
    assert query_class_score("chair", "office chair") >= 0.75  # a generic request finds the specific thing
    assert query_class_score("office chair", "chair") < 0.75  # a specific request is not met by a plain chair


@pytest.mark.parametrize(
    "reply, expected",
    [
        ('["chair", "table", "helmet"]', ["chair", "table", "helmet"]),
        ("Sure! Here is the list:\n['chair', 'table']\nHope this helps.", ["chair", "table"]),
        ('```python\n["fire extinguisher", "exit sign"]\n```', ["fire extinguisher", "exit sign"]),
        ('["chair" "table", "lamp"]', ["chair", "table", "lamp"]),  # missing comma
        ("[\u201cchair\u201d, \u201ctable\u201d]", ["chair", "table"]),  # smart quotes
        ("['What's on the wall?', 'Is there a door?']", ["What's on the wall?", "Is there a door?"]),
        ("[chair, table , lamp]", ["chair", "table", "lamp"]),
        ("1. chair\n2. table\n- lamp", ["chair", "table", "lamp"]),
        ("chair, table, lamp", ["chair", "table", "lamp"]),
        ('The labels are "chair" and "desk".', ["chair", "desk"]),
        ("", []),
        ("I cannot help with that request because it is unclear to me what you want.", []),
    ],
)
def test_parse_list_reply(reply, expected):
    assert parse_list_reply(reply) == expected


class FakeLLM:
    """Answers from a list; records the messages."""

    family = "default"

    def __init__(self, *replies):
        self.replies = list(replies)
        self.messages = []

    def complete(self, messages, **params):
        from cogexplore.core.llm import LLMResponse

        self.messages.append(messages)
        reply = self.replies.pop(0)
        if isinstance(reply, Exception):
            raise reply
        return LLMResponse(
            text=reply,
            usage=LLMUsage(calls=1, prompt_tokens=10, completion_tokens=3),
            cached=False,
            model="fake",
        )


@pytest.fixture(scope="module")
def prompts():
    from cogexplore.core.prompts import PromptLibrary

    return PromptLibrary([TEMPLATES], include_plugins=False)


def test_no_llm_falls_back_to_the_task_labels(prompts):
    r = generate_labels(TASK, "An office.", None, prompts)
    assert r.labels == ["fire extinguisher", "red sign"] and "no LLM" in r.fallback_reason
    bare = Task("t", "find a whiteboard", "whiteboard", "s")
    assert generate_labels(bare, "", None, prompts).labels == ["whiteboard"]
    assert default_labels(Task("t", "q", "chair", "s", labels=["desk", "Chair", "desk"])) == ["chair", "desk"]


def test_reply_is_cleaned_goal_first_deduplicated_capped(prompts):
    llm = FakeLLM(
        'Here you go: ["desk", "Fire Extinguisher", "wall", "desk", "exit sign", "plant", "door", "bin", "cabinet"]'
    )
    r = generate_labels(TASK, "A corridor with doors.", llm, prompts)
    assert r.fallback_reason is None and not r.goal_inserted
    assert r.labels == ["fire extinguisher", "desk", "exit sign", "plant", "door"]
    assert r.usage.calls == 1 and r.raw_reply.startswith("Here you go")
    text = llm.messages[0][0]["content"]
    assert "A corridor with doors." in text and TASK.query in text and r.prompt == text and r.prompt_hash


def test_reply_without_the_goal_gets_it_inserted_first(prompts):
    r = generate_labels(TASK, "x", FakeLLM("['chair', 'table']"), prompts, max_labels=2)
    assert r.labels == ["fire extinguisher", "chair"] and r.goal_inserted and r.fallback_reason is None


@pytest.mark.parametrize("reply", ["", "I am not sure what objects would help.", '["wall", "floor"]'])
def test_unusable_reply_falls_back_and_is_recorded(prompts, reply):
    r = generate_labels(TASK, "x", FakeLLM(reply), prompts)
    assert r.labels == ["fire extinguisher", "red sign"]
    assert r.fallback_reason and "no usable list" in r.fallback_reason
    assert r.raw_reply == reply


def test_failed_call_falls_back(prompts):
    r = generate_labels(TASK, "x", FakeLLM(LLMError("server down")), prompts)
    assert r.labels == ["fire extinguisher", "red sign"] and "server down" in r.fallback_reason


def test_labels_from_a_scripted_openai_compatible_server(prompts):
    from cogexplore.core.llm import make_llm
    from cogexplore.testing.llm_server import ScriptedLLMServer, ScriptedReply

    with ScriptedLLMServer(
        ['["fire extinguisher", "red bin", "exit sign"]', ScriptedReply(status=500, text="bad")]
    ) as server:
        llm = make_llm({"model": "scripted", "provider": "openai", "api_base": server.url, "retries": 0})
        r = generate_labels(TASK, "An office hallway with a red sign.", llm, prompts)
        assert r.labels == ["fire extinguisher", "red bin", "exit sign"] and r.fallback_reason is None
        assert r.usage.calls == 1 and r.usage.prompt_tokens > 0
        (request,) = server.chat_requests
        assert "An office hallway with a red sign." in request.last_user_text
        assert TASK.query in request.last_user_text
        bad = generate_labels(TASK, "again", llm, prompts)
        assert (
            bad.labels == ["fire extinguisher", "red sign"] and "label LLM call failed" in bad.fallback_reason
        )
