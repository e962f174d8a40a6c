"""Simulated VQA describer: the question flow and answers grounded in what the cameras see."""

from __future__ import annotations

from pathlib import Path

import pytest

from cogexplore.core.errors import ConfigError, LLMError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import registry
from cogexplore.core.types import LLMUsage, Pose, Task
from cogexplore.plugins.describer import scene_facts as sf
from cogexplore.plugins.describer.questions import STARTER_QUESTIONS, compress_answers
from cogexplore.plugins.describer.sim_vqa import SimVQADescriber
from cogexplore.plugins.detector.synthetic_scene import Box, Region, SyntheticScene
from cogexplore.testing.contracts import DescriberContract

TEMPLATES = Path(__file__).resolve().parents[3] / "prompts" / "templates"
TASK = Task("fe", "Find the fire extinguisher.", "fire extinguisher", "office")


class TestSimVQAContract(DescriberContract):
    plugin_name = "sim_vqa"


def make(llm=None, prompts=None, seed=0, **overrides) -> SimVQADescriber:
    cfg = registry.make_config("describer", "sim_vqa", overrides)
    return SimVQADescriber(cfg, PluginContext(seed=seed, llm=llm, prompts=prompts))


@pytest.fixture(scope="module")
def scene():
    return SyntheticScene(
        objects=[
            Box((3.0, 0.3, 0.35), (0.35, 0.35, 0.7), "fire extinguisher"),
            Box((0.6, 2.5, 0.45), (0.5, 0.5, 0.9), "chair"),
            Box((-0.6, 2.5, 0.45), (0.5, 0.5, 0.9), "chair"),
            Box((0.0, -2.5, 0.4), (1.4, 0.7, 0.8), "desk"),
            Box((20.0, 0.0, 0.4), (0.5, 0.5, 0.8), "plant"),  # far beyond max range
        ],
        walls=[Box((6.0, 0.0, 1.5), (0.2, 12.0, 3.0))],
        regions=[Region(-10, -10, 1.5, 10, "office"), Region(1.5, -10, 10, 10, "hallway")],
    )


@pytest.fixture(scope="module")
def obs(scene):
    return scene.observe(Pose(0.0, 0.0))


def test_fixed_questions_without_an_llm_are_set_once_per_episode(obs):
    d = make()
    d.reset(TASK)
    assert d.questions[:2] == STARTER_QUESTIONS
    assert "Is there a fire extinguisher in the image?" in d.questions and len(d.questions) == 5
    first = d.describe(obs, TASK)
    assert first.fallback_reason is None  # the fixed set is the designed no-LLM behaviour
    assert d.describe(obs, TASK).questions == first.questions
    other = Task("wb", "Find the whiteboard.", "whiteboard", "school")
    assert (
        "Is there a whiteboard in the image?" in d.describe(obs, other).questions
    )  # new task, new questions


def test_answers_come_from_what_the_cameras_see(obs):
    d = make()
    d.reset(TASK)
    desc = d.describe(obs, TASK)
    answers = dict(zip(desc.questions, desc.answers))
    assert "office setting" in answers[STARTER_QUESTIONS[0]] and "hallway" in answers[STARTER_QUESTIONS[0]]
    prominent = answers[STARTER_QUESTIONS[1]]
    assert "2 chairs on the left" in prominent and "a desk on the right" in prominent
    assert "a fire extinguisher in front" in prominent and "plant" not in prominent
    assert "an opening to a hallway in front" in prominent  # another room seen beyond this one
    assert answers["Is there a fire extinguisher in the image?"].startswith("Yes")
    assert answers["Is there a door or a hallway visible in the image?"].startswith("Yes")
    assert "office" in answers["What type of room or area is shown in the image?"]
    assert "fire extinguisher" in desc.text and "2 chairs" in desc.text
    assert len(desc.text.split()) <= 90


@pytest.mark.parametrize(
    "question, expected",
    [
        ("Is there a plant in the image?", "No"),  # too far to be seen
        ("Are there any sofas or couches visible?", "No"),
        ("Can you see a desk near the wall?", "Yes, there is a desk on the right"),
        ("Is there a red fire extinguisher mounted on the wall?", "Yes"),
        ("Are there any chairs in the room?", "Yes, there are 2 chairs"),
        ("How many chairs are there?", "There are 2 chairs"),
        ("How many whiteboards can you see?", "There are no whiteboards"),
        ("Is this an indoor or outdoor environment?", "This is an indoor office setting"),
        ("What kind of room is this?", "It looks like an office"),
        ("Is this a hallway?", "Yes, a hallway is visible"),
        ("Are there any doors or doorways?", "Yes, there is an opening to a hallway in front"),
        ("Does the room look like a kitchen?", "No, there is no kitchen"),
        ("Is the fire extinguisher visible in the image?", "Yes, there is a fire extinguisher in front"),
        (
            "Does the image show any signs of a kitchen or break room?",
            "No, there is no kitchen or break room",
        ),
    ],
)
def test_question_kinds(obs, question, expected):
    d = make()
    facts = sf.scene_facts(obs)
    assert d.answer(question, facts).startswith(expected)


def test_hallucination_rate_corrupts_about_that_share_of_answers_reproducibly(scene):
    honest = make()
    honest.reset(TASK)
    views = [scene.observe(Pose(-1.0 + 0.1 * k, 0.0, 0.0, 0.3 * k)) for k in range(12)]
    truth = [honest.describe(o, TASK).answers for o in views]

    def corrupted(seed, rate):
        d = make(seed=seed, hallucination_rate=rate)
        d.reset(TASK)
        answers = [d.describe(o, TASK).answers for o in views]
        changed = sum(a != b for ta, tb in zip(truth, answers) for a, b in zip(ta, tb))
        return changed / sum(len(t) for t in truth), answers

    share, a1 = corrupted(3, 0.3)
    assert 0.1 < share < 0.5
    assert corrupted(3, 0.3)[1] == a1
    assert corrupted(3, 1.0)[0] > 0.8
    with pytest.raises(ConfigError, match="hallucination_rate"):
        registry.build("describer", {"name": "sim_vqa", "hallucination_rate": 2.0}, PluginContext())


class FakeLLM:
    family = "default"

    def __init__(self, reply):
        self.reply = reply
        self.prompts = []

    def complete(self, messages, **params):
        from cogexplore.core.llm import LLMResponse

        self.prompts.append(messages[0]["content"])
        if isinstance(self.reply, Exception):
            raise self.reply
        return LLMResponse(
            self.reply, LLMUsage(calls=1, prompt_tokens=50, completion_tokens=20), False, "fake"
        )


@pytest.fixture(scope="module")
def prompts():
    from cogexplore.core.prompts import PromptLibrary

    return PromptLibrary([TEMPLATES], include_plugins=False)


def test_llm_written_questions_are_parsed_deduplicated_and_capped(obs, prompts):
    reply = (
        'Here are my questions: ["What is the general setting of the environment: domestic, industrial, natural?", '
        '"Is there a fire extinguisher visible?", "Are there any doors?", "Is there a hallway?", '
        '"Is there a red sign?", "Are there any desks?", "Is there a staircase?", "ok"]'
    )
    llm = FakeLLM(reply)
    d = make(llm=llm, prompts=prompts)
    d.reset(TASK)
    assert d.questions[:2] == STARTER_QUESTIONS
    assert d.questions[2:] == [
        "Is there a fire extinguisher visible?",
        "Are there any doors?",
        "Is there a hallway?",
        "Is there a red sign?",
        "Are there any desks?",
    ]
    assert TASK.query in llm.prompts[0] and STARTER_QUESTIONS[1] in llm.prompts[0]
    first, second = d.describe(obs, TASK), d.describe(obs, TASK)
    assert first.usage.calls == 1 and second.usage.calls == 0  # the question call is charged once
    assert first.fallback_reason is None and len(llm.prompts) == 1


@pytest.mark.parametrize(
    "reply, reason",
    [
        ("I'd rather not.", "no usable list"),
        ('["Is there a door?"]', "padded"),
        (LLMError("rate limited"), "rate limited"),
    ],
)
def test_bad_question_replies_fall_back_and_are_recorded(obs, prompts, reply, reason):
    d = make(llm=FakeLLM(reply), prompts=prompts)
    d.reset(TASK)
    assert len(d.questions) >= 5 and d.questions[:2] == STARTER_QUESTIONS
    desc = d.describe(obs, TASK)
    assert reason in desc.fallback_reason
    assert d.describe(obs, TASK).fallback_reason is None  # reported once, with the first description


def test_questions_from_a_scripted_server(obs, prompts):
    from cogexplore.core.llm import make_llm
    from cogexplore.testing.llm_server import ScriptedLLMServer

    with ScriptedLLMServer(
        '["Is there a fire extinguisher in the image?", "Are there any chairs?", "Is there a desk?"]'
    ) as server:
        llm = make_llm({"model": "scripted", "provider": "openai", "api_base": server.url, "retries": 0})
        d = make(llm=llm, prompts=prompts)
        d.reset(TASK)
        desc = d.describe(obs, TASK)
        assert server.request_count == 1 and TASK.query in server.chat_requests[0].last_user_text
    assert desc.questions[2:] == [
        "Is there a fire extinguisher in the image?",
        "Are there any chairs?",
        "Is there a desk?",
    ]
    assert desc.answers[3].startswith("Yes, there are 2 chairs") and desc.usage.calls == 1


@pytest.mark.parametrize(
    "reply, reason",
    [("Sorry, I can only help with navigation.", "no usable list"), ("!!!", "no usable list")],
)
def test_malformed_question_reply_from_a_server_falls_back(obs, prompts, reply, reason):
    from cogexplore.core.llm import make_llm
    from cogexplore.testing.llm_server import ScriptedLLMServer, ScriptedReply

    with ScriptedLLMServer([reply, ScriptedReply(body="{not json", status=200)]) as server:
        llm = make_llm({"model": "scripted", "provider": "openai", "api_base": server.url, "retries": 0})
        d = make(llm=llm, prompts=prompts)
        d.reset(TASK)
        desc = d.describe(obs, TASK)
        assert reason in desc.fallback_reason and repr(reply[:20])[1:-1] in desc.fallback_reason
        assert desc.questions[2:] == [q.replace("{target}", TASK.target) for q in d.config.fixed_questions]
        d.reset(TASK)  # a broken response body is a failed call, also recorded
        assert "question LLM call failed" in d.describe(obs, TASK).fallback_reason
        assert server.request_count == 2


def test_compress_answers():
    text = compress_answers(
        ["Yes, there is a door. It is open.", "", "Yes, there is a door.", "An office"], max_words=50
    )
    assert text == "Yes, there is a door. An office."
    assert compress_answers(["word " * 30], max_words=5) == "word word word word word ..."


@pytest.mark.parametrize("name", ["sim_vqa", "vlm"])
def test_shipped_yaml_lists_every_field_with_its_default(name):
    import dataclasses

    import yaml

    from cogexplore.core.registry import merge_config
    from cogexplore.plugins.describer.sim_vqa import SimVQAConfig
    from cogexplore.plugins.describer.vlm import VLMDescriberConfig

    cls = {"sim_vqa": SimVQAConfig, "vlm": VLMDescriberConfig}[name]
    repo = Path(__file__).resolve().parents[3]
    conf = next(d for d in (repo / "conf", repo / "cogexplore" / "conf") if (d / "describer").is_dir())
    data = yaml.safe_load((conf / "describer" / f"{name}.yaml").read_text())
    assert data.pop("name") == name
    assert set(data) == {f.name for f in dataclasses.fields(cls)}
    assert merge_config(cls, data, where=name) == cls()


def test_no_opening_inside_a_closed_room():
    room = SyntheticScene(
        objects=[Box((2.0, 0.0, 0.4), (0.5, 0.5, 0.8), "chair")],
        walls=[
            Box((4.0, 0.0, 1.5), (0.2, 9.0, 3.0)),
            Box((0.0, 4.0, 1.5), (9.0, 0.2, 3.0)),
            Box((0.0, -4.0, 1.5), (9.0, 0.2, 3.0)),
        ],
        regions=[Region(-10, -10, 3.9, 10, "office"), Region(3.9, -10, 10, 10, "hallway")],
    )
    facts = sf.scene_facts(room.observe(Pose(0.0, 0.0)))
    assert facts.openings == []
    assert make().answer("Is there a door?", facts) == "No, there is no door in the image."
