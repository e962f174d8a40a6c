"""VQA questions (the paper's flow) and the compression of answers into a description.

Two fixed starter questions are always asked; an LLM adds 3–5 more written for the query from the
``vqa_questions`` prompt. Without an LLM, or when its reply holds no usable question, a fixed set
is used instead and the reason recorded. Shared by the simulated and the real VQA describers.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from cogexplore.core.errors import LLMError
from cogexplore.core.labels import normalize_label, parse_list_reply
from cogexplore.core.types import LLMUsage, Task

#: The paper's two starter questions.
STARTER_QUESTIONS: list[str] = [
    "What is the general setting of the environment: domestic, industrial, natural?",
    "What are the most prominent features visible in this environment?",
]

#: Asked after the starters when no LLM writes questions; ``{target}`` is the task's target.
FIXED_QUESTIONS: list[str] = [
    "Is there a {target} in the image?",
    "What type of room or area is shown in the image?",
    "Is there a door or a hallway visible in the image?",
]


@dataclass
class QuestionSettings:
    """Question-generation settings shared by the describers."""

    # Always asked first (the paper's two starter questions).
    starter_questions: list[str] = field(default_factory=lambda: list(STARTER_QUESTIONS))
    # Asked after the starters when no LLM writes questions ({target} = the task's target).
    fixed_questions: list[str] = field(default_factory=lambda: list(FIXED_QUESTIONS))
    # Fewest generated questions accepted; a shorter reply is padded from fixed_questions.
    min_generated: int = 3
    # Most generated questions kept.
    max_generated: int = 5
    # Prompt template that asks the LLM for the questions.
    question_template: str = "vqa_questions.j2"
    # Extra parameters for the question-writing LLM call (temperature, max_tokens, ...).
    question_llm_params: dict[str, Any] = field(default_factory=dict)
    # The description keeps at most this many words.
    max_words: int = 90


@dataclass
class QuestionSet:
    """The questions of one episode and how they were obtained."""

    questions: list[str]
    generated: list[str] = field(default_factory=list)
    usage: LLMUsage = field(default_factory=LLMUsage)
    fallback_reason: str | None = None
    raw_reply: str | None = None
    prompt_hash: str | None = None


def fixed_questions(settings: QuestionSettings, task: Task) -> list[str]:
    return [q.replace("{target}", task.target) for q in settings.fixed_questions]


_QUESTION_START = re.compile(
    r"^(?:is|are|was|were|does|do|did|can|could|what|which|where|how|who|describe|list|name)\b", re.I
)


def _looks_like_question(text: str) -> bool:
    words = text.split()
    if not 2 <= len(words) <= 40 or not re.search(r"[A-Za-z]", text):
        return False
    return text.rstrip().endswith("?") or bool(_QUESTION_START.match(text.strip()))


def _key(question: str) -> str:
    return normalize_label(question)


def generate_questions(settings: QuestionSettings, task: Task, llm: Any, prompts: Any) -> QuestionSet:
    """Starters plus LLM-written questions (or the fixed set, with the reason)."""
    starters = list(settings.starter_questions)
    fixed = fixed_questions(settings, task)
    if llm is None or prompts is None:
        why = "no LLM configured" if llm is None else "no prompt library"
        return QuestionSet(starters + fixed, fallback_reason=f"{why}: fixed VQA questions")
    rendered = prompts.render(
        settings.question_template,
        query=task.query,
        target=task.target,
        task=task,
        starter_questions=starters,
        min_questions=settings.min_generated,
        max_questions=settings.max_generated,
    )
    try:
        response = llm.complete(
            [{"role": "user", "content": rendered.text}], **dict(settings.question_llm_params)
        )
    except LLMError as e:  # transient only: LLMRejectedError (a rejected request) aborts the run
        return QuestionSet(
            starters + fixed,
            usage=e.usage if isinstance(e.usage, LLMUsage) else LLMUsage(),  # the time the failure cost
            fallback_reason=f"question LLM call failed: {e}",
            prompt_hash=rendered.sha256,
        )
    seen = {_key(q) for q in starters}
    generated: list[str] = []
    for item in parse_list_reply(response.text):
        if not _looks_like_question(item) or _key(item) in seen:
            continue
        seen.add(_key(item))
        generated.append(item)
    generated = generated[: max(1, settings.max_generated)]
    reason = None
    if not generated:
        snippet = (response.text or "").strip().replace("\n", " ")[:80]
        reason = f"question reply had no usable list: {snippet!r}; fixed VQA questions"
        extra = fixed
    elif len(generated) < settings.min_generated:
        reason = f"question reply had {len(generated)} questions (< {settings.min_generated}); padded with fixed ones"
        extra = (
            generated + [q for q in fixed if _key(q) not in seen][: settings.min_generated - len(generated)]
        )
    else:
        extra = generated
    return QuestionSet(
        starters + extra,
        generated=generated,
        usage=response.usage,
        fallback_reason=reason,
        raw_reply=response.text,
        prompt_hash=rendered.sha256,
    )


def compress_answers(answers: list[str], max_words: int = 90) -> str:
    """Join the answers into one short description: first sentence of each, deduplicated,
    truncated to ``max_words`` words."""
    parts: list[str] = []
    seen: set[str] = set()
    for answer in answers:
        a = " ".join(str(answer).split())
        if not a:
            continue
        m = re.match(r"(.+?[.!?])(\s|$)", a)
        sentence = m.group(1) if m else a
        if sentence[-1] not in ".!?":
            sentence += "."
        if sentence.lower() in seen:
            continue
        seen.add(sentence.lower())
        parts.append(sentence)
    words = " ".join(parts).split()
    if len(words) > max_words:
        words = words[:max_words]
        return " ".join(words).rstrip(",;:") + " ..."
    return " ".join(words)
