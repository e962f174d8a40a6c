"""CogExplore's selector: a language model picks the next waypoint by filling in a form.

Each decision renders ``explore.j2`` (with the model family's additions) from the selection
context, asks the LLM, and reads the form with :mod:`.form_parser`. A reply that names no usable
point (missing, out of range, a refusal, or optionally too close to recent choices) gets one
corrective re-ask; if that fails too, or the LLM call fails after its retries (a transient fault),
a configured fallback picks the point and the reason is recorded in ``Decision.fallback_reason``.
The selector never raises for a bad reply. It does not start without a model (``llm=none``), and a
request the provider rejects (bad key, unknown model, invalid request) raises
:class:`~cogexplore.core.errors.LLMRejectedError` and aborts the episode: a nearest-frontier run
must never be reported as an LLM run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from cogexplore.core.errors import ConfigError, LLMError, PluginError
from cogexplore.core.interfaces import PluginContext, SelectionContext, Selector
from cogexplore.core.types import Candidate, CandidateKind, Decision, LLMUsage, Task
from cogexplore.plugins.selector.form_parser import ParsedForm, form_grammar, parse_form

FALLBACKS = ("nearest", "random")
GRAMMAR_MODES = ("auto", "always", "never")

#: Fallbacks skip candidates closer than this to the robot when others exist (they would not move it).
_MIN_MOVE_M = 0.25


@dataclass
class LLMSelectorConfig:
    """Settings of the LLM selector."""

    # Prompt template of the selection call (family overrides are picked automatically).
    template: str = "explore.j2"
    # Prompt template of the corrective re-ask.
    reask_template: str = "explore_reask.j2"
    # Ask once more, saying what was wrong, when a reply names no usable point.
    reask: bool = True
    # Who chooses when a reply is unusable or the call fails transiently (recorded as a fallback):
    # "nearest" (nearest new/frontier point) or "random". A rejected request aborts instead.
    fallback: str = "nearest"
    # Reject choices within this distance (m) of recently chosen points (0 = off, as in the paper).
    avoid_recent_radius_m: float = 0.0
    # How many recent choices the guard above looks at.
    avoid_recent_count: int = 10
    # Constrain replies to the form with a GBNF grammar: "auto" (when the LLM supports it), "always", "never".
    grammar: str = "auto"
    # Longest free-text field the grammar admits, characters.
    grammar_field_chars: int = 240


#: Replies are kept in the decision log up to this many characters (a runaway model can send megabytes).
MAX_STORED_REPLY_CHARS = 20_000


def _stored(reply: str) -> str:
    if len(reply) <= MAX_STORED_REPLY_CHARS:
        return reply
    return reply[:MAX_STORED_REPLY_CHARS] + f" ... [reply truncated: {len(reply)} characters]"


def _distance(a: Any, b: Any) -> float:
    return float(np.linalg.norm(np.asarray(a, dtype=float)[:3] - np.asarray(b, dtype=float)[:3]))


class LLMSelector(Selector):
    """The paper's LLM waypoint selector (see the module docstring)."""

    Config = LLMSelectorConfig

    def __init__(self, config: Any = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        if self.config.fallback not in FALLBACKS:
            raise ConfigError(
                f"selector=llm: fallback must be one of {', '.join(FALLBACKS)}, got '{self.config.fallback}'"
            )
        if self.config.grammar not in GRAMMAR_MODES:
            raise ConfigError(
                f"selector=llm: grammar must be one of {', '.join(GRAMMAR_MODES)}, got '{self.config.grammar}'"
            )
        if self.context.llm is None:
            raise ConfigError(
                "selector=llm needs a model: add llm=gpt35|haiku|local|openai_compatible "
                "(llm=none has none; without a model every decision would be a fallback)"
            )
        self._prompts = self.context.prompts
        self._rng = self.rng("fallback")

    def record_info(self) -> dict[str, Any]:
        """The model that chose (``provider/model``), as routed."""
        llm = self.context.llm
        config = getattr(llm, "config", None)
        route = getattr(config, "route", None) if config is not None else None
        return {"llm_model": str(route or getattr(llm, "model", "?"))}

    def reset(self, task: Task) -> None:
        self._rng = self.rng("fallback")

    # -- prompt ----------------------------------------------------------------------------------
    @property
    def prompts(self) -> Any:
        if self._prompts is None:
            from cogexplore.core.prompts import PromptLibrary

            self._prompts = PromptLibrary()
        return self._prompts

    def _family(self) -> str | None:
        llm = self.context.llm
        return getattr(llm, "family", None) if llm is not None else None

    @staticmethod
    def prompt_variables(context: SelectionContext) -> dict[str, Any]:
        """The variables ``explore.j2`` is rendered with."""
        description = context.description.text if context.description is not None else ""
        return {
            "query": context.task.query,
            "time_s": float(context.time_s),
            "position": [float(v) for v in context.pose.xyz],
            "description": description,
            "labels": list(context.labels),
            "points": [c.to_dict() for c in context.candidates],
            "calls": int(context.step),
            "memory": [m.to_dict() for m in context.memory],
            "memory_length": len(context.memory),
            "interrupt": context.interrupt or "",
        }

    # -- selection -------------------------------------------------------------------------------
    def select(self, context: SelectionContext) -> Decision:
        if not context.candidates:
            raise ValueError("selector=llm: select() called with no candidates")
        by_number = {c.number: c for c in context.candidates}
        prompt = self.prompts.render(
            self.config.template, family=self._family(), **self.prompt_variables(context)
        )
        usage = LLMUsage()
        replies: list[str] = []
        problems: list[str] = []
        parsed: ParsedForm | None = None
        extras: dict[str, Any] = {"memory": [m.to_dict() for m in context.memory]}

        llm = self.context.llm
        if llm is None:  # only if the context was changed after construction
            raise PluginError("selector=llm: the language model went away after construction")
        grammar = self._grammar(context, llm)
        extras["grammar"] = grammar is not None
        messages: list[dict[str, Any]] = [{"role": "user", "content": prompt.text}]
        attempts = 2 if self.config.reask else 1
        for attempt in range(attempts):
            try:
                response = llm.complete(messages, grammar=grammar)
            except LLMError as e:  # transient, after retries; LLMRejectedError propagates
                problems.append(f"llm_error: {e}")
                if isinstance(e.usage, LLMUsage):
                    usage.add(e.usage)  # the time lost to the failed call is mission time too
                break
            usage.add(response.usage)
            replies.append(response.text)
            parsed = self._check(parse_form(response.text, by_number), by_number, context)
            if parsed.ok:
                break
            problems.append(f"{parsed.problem}: {parsed.detail}")
            if attempt + 1 < attempts:
                reask = self.prompts.render(
                    self.config.reask_template,
                    family=self._family(),
                    query=context.task.query,
                    problem=parsed.detail,
                    valid=", ".join(str(n) for n in sorted(by_number)),
                )
                extras["reask_prompt"] = reask.text
                messages = messages + [
                    {"role": "assistant", "content": response.text},
                    {"role": "user", "content": reask.text},
                ]

        extras["replies"] = [_stored(r) for r in replies]
        extras["attempts"] = len(replies)
        extras["problems"] = problems
        if parsed is not None:
            extras["parsed_number"] = parsed.mentioned
        if llm is not None and hasattr(llm, "drain_faults"):
            # Every LLM fault since the previous decision (question and label calls included), so
            # that the decision log shows each failed attempt, not just the final fallback.
            extras["llm_faults"] = llm.drain_faults()
        environment = parsed.environment if parsed is not None else ""

        if parsed is not None and parsed.ok and parsed.number is not None:
            chosen = by_number[parsed.number]
            justification = parsed.reasoning
            fallback_reason = None
            if problems:  # succeeded on the re-ask: keep what went wrong first
                extras["recovered_from"] = problems[0]
        else:
            chosen = self._fallback(context)
            fallback_reason = "; then ".join(problems) or "no usable reply"
            justification = (
                f"Fallback ({self.config.fallback}): chose {chosen.kind.value} point {chosen.number} "
                f"at {chosen.distance:.1f} m because the language model gave no usable choice."
            )
            if parsed is not None and parsed.reasoning:
                extras["llm_reasoning"] = parsed.reasoning

        return Decision(
            candidate=chosen,
            justification=justification,
            environment=environment,
            raw_reply=_stored(replies[-1]) if replies else None,
            prompt=prompt.text,
            template=prompt.template,
            prompt_hash=prompt.sha256,
            usage=usage,
            fallback_reason=fallback_reason,
            extras=extras,
        )

    def _grammar(self, context: SelectionContext, llm: Any) -> str | None:
        mode = self.config.grammar
        if mode == "never" or (mode == "auto" and not getattr(llm, "supports_grammar", False)):
            return None
        return form_grammar(
            [c.number for c in context.candidates], context.task.query, self.config.grammar_field_chars
        )

    def _recent_choices(self, context: SelectionContext) -> list[tuple[int, Any]]:
        n = max(0, int(self.config.avoid_recent_count))
        return [(m.step, m.chosen) for m in context.memory[-n:]] if n else []

    def _too_close(self, candidate: Candidate, context: SelectionContext) -> tuple[int, float] | None:
        radius = float(self.config.avoid_recent_radius_m)
        if radius <= 0:
            return None
        for step, chosen in self._recent_choices(context):
            d = _distance(candidate.xyz, chosen)
            if d < radius:
                return step, d
        return None

    def _check(
        self, parsed: ParsedForm, by_number: dict[int, Candidate], context: SelectionContext
    ) -> ParsedForm:
        """Apply the optional guard against returning to recently chosen points."""
        if not parsed.ok or parsed.number is None:
            return parsed
        hit = self._too_close(by_number[parsed.number], context)
        if hit is None:
            return parsed
        step, d = hit
        return ParsedForm(
            None,
            parsed.environment,
            parsed.reasoning,
            "too_close_to_recent",
            f"point {parsed.number} is {d:.1f} m from the point chosen at call {step + 1}, closer than "
            f"{self.config.avoid_recent_radius_m:g} m; pick a point away from recent choices",
            mentioned=parsed.number,
        )

    def _fallback(self, context: SelectionContext) -> Candidate:
        pool = [c for c in context.candidates if self._too_close(c, context) is None] or list(
            context.candidates
        )
        moving = [c for c in pool if c.distance >= _MIN_MOVE_M] or pool
        if self.config.fallback == "random":
            return moving[int(self._rng.integers(len(moving)))]
        preferred = [c for c in moving if c.new or c.kind == CandidateKind.FRONTIER] or moving
        return min(
            preferred, key=lambda c: (c.path_length if c.path_length is not None else c.distance, c.number)
        )
