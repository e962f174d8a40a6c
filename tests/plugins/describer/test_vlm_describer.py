"""Vision-language describer against a scripted OpenAI-compatible server on 127.0.0.1."""

from __future__ import annotations

import base64
from pathlib import Path

import numpy as np
import pytest

from cogexplore.core.errors import ConfigError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import Registry
from cogexplore.core.types import Pose, Task
from cogexplore.plugins.describer.questions import STARTER_QUESTIONS
from cogexplore.plugins.describer.vlm import VLMDescriber, clean_answer, encode_png_data_url, tile
from cogexplore.plugins.detector.synthetic_scene import Box, Region, SyntheticScene
from cogexplore.testing.contracts import DescriberContract
from cogexplore.testing.llm_server import ChatRequest, ScriptedLLMServer, ScriptedReply

TEMPLATES = Path(__file__).resolve().parents[3] / "prompts" / "templates"
TASK = Task("fe", "Find the fire extinguisher.", "fire extinguisher", "office")
GENERATED = ["Is there a fire extinguisher in the image?", "Are there any doors?", "Is this a hallway?"]


def _decode(url: str) -> np.ndarray:
    import cv2

    assert url.startswith("data:image/png;base64,")
    raw = np.frombuffer(base64.b64decode(url.split(",", 1)[1]), dtype=np.uint8)
    return cv2.cvtColor(cv2.imdecode(raw, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


def _images(request: ChatRequest) -> list[str]:
    (message,) = request.messages
    parts = message["content"] if isinstance(message["content"], list) else []
    return [p["image_url"]["url"] for p in parts if p.get("type") == "image_url"]


class Script:
    """Question prompt -> a question list; VQA questions -> an answer per question (or a fault)."""

    def __init__(self, faults: dict[int, ScriptedReply | str] | None = None):
        self.faults = faults or {}
        self.vqa = 0

    def __call__(self, request: ChatRequest):
        text = request.last_user_text
        if "visual question answering" in text:
            return repr(GENERATED)
        self.vqa += 1
        if self.vqa in self.faults:
            return self.faults[self.vqa]
        return f"Answer {self.vqa}: an office corridor with a red fire extinguisher."


@pytest.fixture(scope="module")
def prompts():
    from cogexplore.core.prompts import PromptLibrary

    return PromptLibrary([TEMPLATES], include_plugins=False)


@pytest.fixture(scope="module")
def obs():
    scene = SyntheticScene(
        objects=[Box((3.0, 0.0, 0.35), (0.35, 0.35, 0.7), "fire extinguisher")],
        walls=[Box((6.0, 0.0, 1.5), (0.2, 12.0, 3.0))],
        regions=[Region(-10, -10, 10, 10, "office")],
    )
    return scene.observe(Pose(0.0, 0.0), width=64, height=48)


def _client(server):
    from cogexplore.core.llm import make_llm

    return make_llm({"model": "llava", "provider": "openai", "api_base": server.url, "retries": 0})


def make(server, prompts, **overrides) -> VLMDescriber:
    reg = Registry(entry_points=lambda group: [])
    reg.register("describer", "vlm", VLMDescriber)
    return reg.build(
        "describer", {"name": "vlm", **overrides}, PluginContext(llm=_client(server), prompts=prompts)
    )


def test_without_an_llm_it_is_a_config_error():
    with pytest.raises(ConfigError, match="llm="):
        VLMDescriber(None, PluginContext())


def test_questions_answered_with_the_tiled_camera_images(obs, prompts):
    with ScriptedLLMServer(Script()) as server:
        d = make(server, prompts)
        d.reset(TASK)
        assert d.questions == STARTER_QUESTIONS + GENERATED
        desc = d.describe(obs, TASK)
        requests = server.chat_requests
    assert len(requests) == 1 + 5  # one question-writing call, one call per question
    assert "Find the fire extinguisher." in requests[0].last_user_text and not _images(requests[0])
    expected = tile([obs.cameras[n].rgb for n in ("left", "front", "right")])
    for question, request in zip(desc.questions, requests[1:]):
        assert question in request.last_user_text and "left, front, right" in request.last_user_text
        (url,) = _images(request)
        np.testing.assert_array_equal(_decode(url), expected)
        assert request.body["max_tokens"] == 96
    assert desc.answers[0].startswith("Answer 1:") and desc.fallback_reason is None
    assert "Answer 1:" in desc.text and desc.usage.calls == 6


def test_untiled_images_are_sent_one_part_per_camera(obs, prompts):
    with ScriptedLLMServer(Script()) as server:
        d = make(server, prompts, tile_images=False, cameras=["front", "right"], max_image_side=32)
        d.reset(TASK)
        d.describe(obs, TASK)
        request = server.chat_requests[1]
    urls = _images(request)
    assert len(urls) == 2
    front = _decode(urls[0])
    assert front.shape == (24, 32, 3)  # downscaled from 48 x 64
    assert "front, right" in request.last_user_text


def test_malformed_or_failed_answers_fall_back_and_are_recorded(obs, prompts):
    faults = {
        1: "",
        2: "I'm sorry, but I cannot see the image you provided.",
        3: "?!?!",
        4: ScriptedReply(status=500, text="model crashed"),
    }
    with ScriptedLLMServer(Script(faults)) as server:
        d = make(server, prompts)
        d.reset(TASK)
        desc = d.describe(obs, TASK)
    assert desc.answers[:4] == ["", "", "", ""] and desc.answers[4].startswith("Answer 5:")
    for k, why in [
        (1, "empty reply"),
        (2, "could not see the image"),
        (3, "no words"),
        (4, "VQA question 4 failed"),
    ]:
        assert f"VQA question {k}" in desc.fallback_reason and why in desc.fallback_reason
    assert desc.text.startswith("Answer 5:")


def test_all_answers_failing_still_gives_a_description(obs, prompts):
    with ScriptedLLMServer(
        lambda r: repr(GENERATED) if "visual question" in r.last_user_text else ""
    ) as server:
        d = make(server, prompts)
        desc = d.describe(obs, TASK)  # without reset: questions are made on first use
    assert desc.text.startswith("No scene description") and desc.fallback_reason.count("empty reply") == 5


def test_clean_answer_and_png_encoding():
    assert clean_answer("  Yes,\n a door. ", 10) == ("Yes, a door.", None)
    assert clean_answer("one two three four", 2)[0] == "one two ..."
    assert clean_answer("As an AI, I do not know.", 10)[0] is None
    rgb = np.random.default_rng(0).integers(0, 255, (5, 7, 3), dtype=np.uint8)
    np.testing.assert_array_equal(_decode(encode_png_data_url(rgb)), rgb)


class TestVLMContract(DescriberContract):
    plugin_name = "vlm"

    @pytest.fixture(autouse=True)
    def _server(self):
        reg = Registry(entry_points=lambda group: [])
        reg.register("describer", "vlm", VLMDescriber)
        self.registry = reg
        with ScriptedLLMServer(Script()) as server:
            self.server = server
            yield

    def make_plugin(self, seed: int = 0):
        from cogexplore.core.prompts import PromptLibrary

        ctx = PluginContext(
            seed=seed, llm=_client(self.server), prompts=PromptLibrary([TEMPLATES], include_plugins=False)
        )
        return self.registry.build("describer", {"name": "vlm"}, ctx)
