"""Uniform random choice among the candidates: the floor any strategy should beat."""

from __future__ import annotations

from dataclasses import dataclass

from cogexplore.core.interfaces import PluginContext, SelectionContext, Selector
from cogexplore.core.types import CandidateKind, Decision, Task


@dataclass
class RandomConfig:
    """Settings of the random baseline."""

    # Draw only among graph and frontier points (object points are never drawn) when true.
    exclude_objects: bool = False


class RandomSelector(Selector):
    """Picks a candidate uniformly at random, from a generator seeded by the episode seed (the same
    seed and candidate lists give the same choices)."""

    Config = RandomConfig

    def __init__(self, config=None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        self._gen = self.rng("choice")

    def reset(self, task: Task) -> None:
        self._gen = self.rng("choice")

    def select(self, context: SelectionContext) -> Decision:
        pool = list(context.candidates)
        if self.config.exclude_objects:
            pool = [c for c in pool if c.kind != CandidateKind.OBJECT] or pool
        if not pool:
            raise ValueError("random: the candidate list is empty")
        i = int(self._gen.integers(len(pool)))
        c = pool[i]
        return Decision(
            candidate=c,
            justification=f"point {c.number} drawn uniformly at random from {len(pool)} candidates (seed {self.context.seed})",
            extras={"rule": "random"},
        )
