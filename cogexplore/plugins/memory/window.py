"""The selector's memory of its own past decisions (the paper's compressed states J and s).

After each decision the entry is compressed: by the LLM with ``memory_compress.j2`` into a
50–100 word note when the run has a language model, otherwise by a deterministic template
(position, chosen point, label, a trimmed justification). ``window`` keeps the last N entries
(the paper: 10), ``full`` keeps all of them, ``none`` keeps nothing.

When the decision follows an interrupt (the robot left its route for a target detection), the
loop's interrupt text opens the entry verbatim, whatever the compression: the paper adds the
interrupt to the summary, so later prompts still know the robot went to that detection.

The kept entry is stored in ``decision.extras["memory_entry"]`` and the compression call's usage in
``decision.extras["memory_usage"]`` (also summed in ``memory.usage``; the LLM client's
``total_usage`` counts every call of the run).
"""

from __future__ import annotations

import dataclasses
from collections import deque
from dataclasses import dataclass
from typing import Any

from cogexplore.core.errors import ConfigError, LLMError
from cogexplore.core.interfaces import Memory, PluginContext, SelectionContext
from cogexplore.core.types import Decision, LLMUsage, MemoryEntry


@dataclass
class CompressingMemoryConfig:
    """Settings shared by the memories that keep entries."""

    # Entries kept (the paper's memory window: 10).
    length: int = 10
    # Compress with the LLM when the run has one (false = always the deterministic summary).
    use_llm: bool = True
    # Prompt template of the compression call.
    template: str = "memory_compress.j2"
    # Target length of a compressed entry, words.
    min_words: int = 50
    # Upper bound: longer LLM summaries are cut to this many words.
    max_words: int = 100
    # Characters of the justification kept by the deterministic summary.
    justification_chars: int = 240


@dataclass
class FullMemoryConfig:
    """Settings of the unbounded memory."""

    # Compress with the LLM when the run has one (false = always the deterministic summary).
    use_llm: bool = True
    # Prompt template of the compression call.
    template: str = "memory_compress.j2"
    # Target length of a compressed entry, words.
    min_words: int = 50
    # Upper bound: longer LLM summaries are cut to this many words.
    max_words: int = 100
    # Characters of the justification kept by the deterministic summary.
    justification_chars: int = 240


def _fmt_xyz(xyz: Any) -> str:
    return "(" + ", ".join(f"{float(v):.2f}" for v in list(xyz)[:3]) + ")"


def _trim_words(text: str, max_words: int) -> str:
    words = text.split()
    if len(words) <= max_words:
        return " ".join(words)
    return " ".join(words[:max_words]) + " ..."


def _trim_chars(text: str, n: int) -> str:
    text = " ".join(text.split())
    return text if len(text) <= n else text[: max(0, n - 3)].rstrip() + "..."


def template_summary(decision: Decision, context: SelectionContext, justification_chars: int = 240) -> str:
    """The deterministic summary used when no LLM compresses the entry."""
    c = decision.candidate
    what = f"{c.kind.value} point {c.number}"
    if c.label:
        what += f' labelled "{c.label}"'
    text = f"At {_fmt_xyz(context.pose.xyz)} I chose {what} at {_fmt_xyz(c.xyz)}, {c.distance:.1f} m away."
    if decision.fallback_reason:
        text += " The choice was a fallback."
    if decision.environment:
        text += f" Environment: {_trim_chars(decision.environment, justification_chars)}."
    if decision.justification:
        text += f" Reason: {_trim_chars(decision.justification, justification_chars)}"
    return text


class _CompressingMemory(Memory):
    """Compresses every decision into an entry; subclasses choose how many to keep."""

    def __init__(self, config: Any = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        self._entries: deque[MemoryEntry] = deque(maxlen=self._capacity())
        self.usage = LLMUsage()

    def _capacity(self) -> int | None:
        return None

    def reset(self) -> None:
        self._entries.clear()

    def recall(self) -> list[MemoryEntry]:
        return list(self._entries)

    def record(self, decision: Decision, context: SelectionContext) -> MemoryEntry | None:
        summary = self._compress(decision, context)
        if context.interrupt:
            summary = f"{' '.join(context.interrupt.split())} {summary}"
        entry = MemoryEntry(
            step=int(context.step),
            time_s=float(context.time_s),
            position=tuple(float(v) for v in context.pose.xyz),  # type: ignore[arg-type]
            chosen=tuple(float(v) for v in decision.candidate.xyz),  # type: ignore[arg-type]
            summary=summary,
        )
        self._entries.append(entry)
        decision.extras["memory_entry"] = entry.to_dict()
        llm = self.context.llm
        if llm is not None and hasattr(llm, "drain_faults"):
            faults = llm.drain_faults()
            if faults:  # the compression call's failed attempts, for the decision log
                decision.extras["memory_llm_faults"] = faults
        return entry

    def _compress(self, decision: Decision, context: SelectionContext) -> str:
        fallback = template_summary(decision, context, self.config.justification_chars)
        llm = self.context.llm
        if llm is None or not self.config.use_llm:
            return fallback
        prompts = self.context.prompts
        if prompts is None:
            from cogexplore.core.prompts import PromptLibrary

            prompts = self.context.prompts = PromptLibrary()
        c = decision.candidate
        rendered = prompts.render(
            self.config.template,
            family=getattr(llm, "family", None),
            query=context.task.query,
            step=int(context.step),
            time_s=float(context.time_s),
            position=[float(v) for v in context.pose.xyz],
            chosen={"number": c.number, "kind": c.kind.value, "xyz": list(c.xyz), "label": c.label},
            reply=decision.raw_reply or decision.justification or "(no reasoning was given)",
            min_words=self.config.min_words,
            max_words=self.config.max_words,
        )
        try:
            response = llm.complete([{"role": "user", "content": rendered.text}])
        except LLMError as e:
            decision.extras["memory_fallback"] = f"llm_error: {e}"
            return fallback
        self.usage.add(response.usage)
        # Not added to decision.usage: the loop has already charged it when record() runs.
        decision.extras["memory_usage"] = dataclasses.asdict(response.usage)
        text = _trim_words(response.text, self.config.max_words)
        if not text:
            decision.extras["memory_fallback"] = "empty compression reply"
            return fallback
        return text


class WindowMemory(_CompressingMemory):
    """Keeps the last ``length`` compressed decisions (the paper's memory window)."""

    Config = CompressingMemoryConfig

    def __init__(self, config: Any = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        if self.config.length < 1:
            raise ConfigError(
                f"memory=window: length must be at least 1, got {self.config.length} (use memory=none)"
            )

    def _capacity(self) -> int | None:
        return int(self.config.length)


class FullMemory(_CompressingMemory):
    """Keeps every compressed decision of the episode."""

    Config = FullMemoryConfig


class NoMemory(Memory):
    """Remembers nothing: the selector sees no past decisions."""

    def reset(self) -> None:
        pass

    def record(self, decision: Decision, context: SelectionContext) -> MemoryEntry | None:
        return None

    def recall(self) -> list[MemoryEntry]:
        return []
