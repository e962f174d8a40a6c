"""``far_new``: go to the farthest point labelled "new", else the farthest frontier.

It follows the paper's model-specific advice ("newly discovered areas that are far away are highly
advantageous") as a geometric rule, and heads for a confident target detection when there is one.
"""

from __future__ import annotations

from dataclasses import dataclass

from cogexplore.core.interfaces import SelectionContext, Selector
from cogexplore.core.types import CandidateKind, Decision


@dataclass
class FarNewConfig:
    """Settings of the far_new selector."""

    #: A detection of the goal label at least this confident is chosen outright.
    target_confidence: float = 0.6
    #: Points farther than this are not considered (the robot would spend the mission driving).
    max_distance_m: float = 40.0


class FarNewSelector(Selector):
    Config = FarNewConfig

    def select(self, context: SelectionContext) -> Decision:
        goal = context.labels[0] if context.labels else context.task.target
        targets = [
            c for c in context.candidates
            if c.kind is CandidateKind.OBJECT and c.label == goal and (c.confidence or 0.0) >= self.config.target_confidence
        ]
        if targets:
            pick = max(targets, key=lambda c: (c.confidence or 0.0, -c.number))
            return Decision(candidate=pick, justification=f"point {pick.number} is a confident {goal} detection")
        in_range = [c for c in context.candidates if c.distance <= self.config.max_distance_m] or context.candidates
        new = [c for c in in_range if c.new]
        frontier = [c for c in in_range if c.kind is CandidateKind.FRONTIER]
        pool, why = (new, "the farthest new point") if new else (frontier, "the farthest frontier") if frontier else (in_range, "the farthest point")
        pick = max(pool, key=lambda c: (c.distance, -c.number))
        return Decision(candidate=pick, justification=f"point {pick.number} is {why} ({pick.distance:.1f} m away)")
