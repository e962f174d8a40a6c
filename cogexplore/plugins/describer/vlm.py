"""Vision-language describer: the same questions, answered by a multimodal model from the images.

Each question goes to the run's LLM client (``context.llm``) together with the camera images as
PNG data URLs — LLaVA behind a local OpenAI-compatible server, as in the paper, or a GPT-4o-class
model. By default the views are tiled left | front | right into one image (LLaVA-1.5 takes a single
image). A failed call or an unusable reply (empty, no words, "I cannot see the image") yields no
answer for that question and is recorded in ``Description.fallback_reason``.
"""

from __future__ import annotations

import base64
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cogexplore.core.errors import ConfigError, LLMError
from cogexplore.core.interfaces import Describer, PluginContext
from cogexplore.core.types import CameraFrame, Description, LLMUsage, Observation, Task
from cogexplore.plugins.describer.questions import (
    QuestionSet,
    QuestionSettings,
    compress_answers,
    generate_questions,
)

_PREFERRED_ORDER = ("left", "front", "right")
_REFUSAL = re.compile(
    r"(?:can(?:not|'t)|unable to|do not|don't)\s+(?:see|view|access|process|open|analy[sz]e)\s+"
    r"(?:the\s+|any\s+|this\s+)?(?:image|picture|photo)|no\s+image\s+(?:was\s+|is\s+)?(?:provided|attached)|as an ai\b",
    re.I,
)


@dataclass
class VLMDescriberConfig(QuestionSettings):
    """Settings of the vision-language describer (plus the question settings)."""

    # Cameras whose images are sent (empty = all, ordered left, front, right, then others).
    cameras: list[str] = field(default_factory=list)
    # Tile the views side by side into one image (for single-image models such as LLaVA-1.5).
    tile_images: bool = True
    # Downscale images so that their longer side is at most this many pixels (0 = keep size).
    max_image_side: int = 0
    # Tell the model which camera each view is (left/front/right) in the question text.
    describe_layout: bool = True
    # Appended to every question.
    answer_instruction: str = "Answer in one short sentence."
    # Answers are cut to this many words.
    max_answer_words: int = 40
    # Completion token limit of one answer.
    max_tokens: int = 96
    # Extra parameters for the answering calls (temperature, ...).
    llm_params: dict[str, Any] = field(default_factory=dict)


def encode_png_data_url(rgb: np.ndarray) -> str:
    """``data:image/png;base64,...`` of an (H, W, 3) RGB uint8 image."""
    import cv2

    ok, buf = cv2.imencode(".png", cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.uint8), cv2.COLOR_RGB2BGR))
    if not ok:
        raise ValueError("cv2.imencode failed to encode a PNG")
    return "data:image/png;base64," + base64.b64encode(buf.tobytes()).decode("ascii")


def _resize(rgb: np.ndarray, max_side: int) -> np.ndarray:
    h, w = rgb.shape[:2]
    if max_side <= 0 or max(h, w) <= max_side:
        return rgb
    import cv2

    scale = max_side / float(max(h, w))
    return cv2.resize(rgb, (max(1, round(w * scale)), max(1, round(h * scale))), interpolation=cv2.INTER_AREA)


def tile(images: list[np.ndarray]) -> np.ndarray:
    """Images side by side (padded to the tallest), with a 4-pixel black gap."""
    h = max(im.shape[0] for im in images)
    cols = []
    for k, im in enumerate(images):
        pad = np.zeros((h, im.shape[1], 3), dtype=np.uint8)
        pad[: im.shape[0]] = im
        cols.append(pad)
        if k < len(images) - 1:
            cols.append(np.zeros((h, 4, 3), dtype=np.uint8))
    return np.concatenate(cols, axis=1)


def clean_answer(text: str | None, max_words: int) -> tuple[str | None, str | None]:
    """(answer, None) for a usable reply, else (None, why it is unusable)."""
    t = " ".join(str(text or "").split())
    if not t:
        return None, "empty reply"
    if not re.search(r"[A-Za-z]{2}", t):
        return None, f"no words in reply {t[:40]!r}"
    if _REFUSAL.search(t):
        return None, f"model could not see the image: {t[:60]!r}"
    words = t.split()
    if len(words) > max_words:
        t = " ".join(words[:max_words]) + " ..."
    return t, None


class VLMDescriber(Describer):
    """Scene descriptions from a vision-capable model answering the episode's VQA questions."""

    Config = VLMDescriberConfig

    def __init__(
        self, config: VLMDescriberConfig | None = None, context: PluginContext | None = None
    ) -> None:
        super().__init__(config, context)
        if self.context.llm is None:
            raise ConfigError(
                "describer=vlm needs a vision-capable language model: configure one with llm=<name> "
                "(llm=none has no model); or use describer=sim_vqa"
            )
        self.question_set: QuestionSet | None = None
        self._task_name: str | None = None
        self._pending_usage: LLMUsage | None = None
        self._pending_reason: str | None = None

    def reset(self, task: Task) -> None:
        self.question_set = generate_questions(self.config, task, self.context.llm, self.context.prompts)
        self._task_name = task.name
        self._pending_usage = self.question_set.usage
        self._pending_reason = self.question_set.fallback_reason

    @property
    def questions(self) -> list[str]:
        return list(self.question_set.questions) if self.question_set else []

    def _frames(self, observation: Observation) -> list[CameraFrame]:
        names = list(self.config.cameras) or (
            [n for n in _PREFERRED_ORDER if n in observation.cameras]
            + sorted(n for n in observation.cameras if n not in _PREFERRED_ORDER)
        )
        return [observation.cameras[n] for n in names if n in observation.cameras]

    def image_parts(self, observation: Observation) -> tuple[list[dict[str, Any]], str]:
        """The image content parts for one observation, and the layout sentence for the prompt."""
        frames = self._frames(observation)
        if not frames:
            return [], ""
        images = [_resize(f.rgb, self.config.max_image_side) for f in frames]
        names = [f.name for f in frames]
        if self.config.tile_images and len(images) > 1:
            parts = [{"type": "image_url", "image_url": {"url": encode_png_data_url(tile(images))}}]
            layout = (
                f"The image shows {len(images)} views side by side, from left to right: {', '.join(names)}."
            )
        else:
            parts = [{"type": "image_url", "image_url": {"url": encode_png_data_url(im)}} for im in images]
            layout = f"The images are, in order, these views: {', '.join(names)}." if len(images) > 1 else ""
        return parts, layout if self.config.describe_layout else ""

    def describe(self, observation: Observation, task: Task) -> Description:
        if self.question_set is None or self._task_name != task.name:
            self.reset(task)
        c = self.config
        usage = LLMUsage()
        usage.add(self._pending_usage or LLMUsage())
        reasons = [self._pending_reason] if self._pending_reason else []
        self._pending_usage, self._pending_reason = None, None
        images, layout = self.image_parts(observation)
        if not images:
            reasons.append("no camera images to describe")
        answers: list[str] = []
        usable: list[str] = []
        params = {"max_tokens": c.max_tokens, **dict(c.llm_params)}
        for k, question in enumerate(self.questions, start=1):
            if not images:
                answers.append("")
                continue
            text = " ".join(p for p in (layout, question, c.answer_instruction) if p)
            messages = [{"role": "user", "content": [{"type": "text", "text": text}, *images]}]
            try:
                response = self.context.llm.complete(messages, **params)
            except LLMError as e:  # transient only: LLMRejectedError aborts the run
                answers.append("")
                reasons.append(f"VQA question {k} failed: {e}")
                continue
            usage.add(response.usage)
            answer, why = clean_answer(response.text, c.max_answer_words)
            if answer is None:
                answers.append("")
                reasons.append(f"VQA question {k}: {why}")
            else:
                answers.append(answer)
                usable.append(answer)
        text = compress_answers(usable, c.max_words) if usable else ""
        if not text:
            text = "No scene description is available: the vision model gave no usable answer."
        return Description(
            text=text,
            questions=self.questions,
            answers=answers,
            usage=usage,
            fallback_reason="; ".join(reasons) if reasons else None,
        )
