"""Nearest-frontier exploration (Yamauchi 1997): always drive to the closest frontier."""

from __future__ import annotations

from dataclasses import dataclass, field

from cogexplore.core.interfaces import SelectionContext, Selector
from cogexplore.core.types import CandidateKind, Decision
from cogexplore.plugins.selector._geometry import (
    TargetGateConfig,
    confident_target,
    distance_to_visited,
    nearest_unvisited,
    travel_cost,
    visited_xy,
    xy_of,
)


@dataclass
class NearestFrontierConfig:
    """Settings of the nearest-frontier baseline."""

    # When to go to a detected target instead of exploring.
    target: TargetGateConfig = field(default_factory=TargetGateConfig)
    # Frontiers (and graph points) within this xy distance of a visited position are skipped while
    # any other remains, so the robot does not pick the spot it stands on again and again.
    visited_radius_m: float = 1.0


class NearestFrontierSelector(Selector):
    """Goes to a confidently detected target; otherwise to the nearest frontier candidate (by
    planned path length when the generator gives it, else Euclidean distance); with no frontier,
    to the nearest graph point not yet visited."""

    Config = NearestFrontierConfig

    def select(self, context: SelectionContext) -> Decision:
        cands = context.candidates
        if not cands:
            raise ValueError("nearest_frontier: the candidate list is empty")
        hit = confident_target(context, self.config.target)
        if hit is not None:
            return Decision(candidate=hit[0], justification=hit[1], extras={"rule": "target"})

        visited = visited_xy(context)
        frontiers = [c for c in cands if c.kind == CandidateKind.FRONTIER]
        if frontiers:
            d_vis = distance_to_visited(xy_of(frontiers), visited)
            fresh = [c for c, d in zip(frontiers, d_vis) if d >= self.config.visited_radius_m]
            pool = fresh or frontiers
            best = min(pool, key=lambda c: (travel_cost(c), c.number))
            why = (
                f"point {best.number} is the nearest frontier ({travel_cost(best):.1f} m"
                f"{' by path' if best.path_length is not None else ' straight-line'}) of "
                f"{len(frontiers)} frontier point(s)"
            )
            if not fresh:
                why += "; all frontiers are near visited positions"
            return Decision(candidate=best, justification=why, extras={"rule": "frontier"})

        graph = [c for c in cands if c.kind == CandidateKind.GRAPH] or list(cands)
        best, why = nearest_unvisited(graph, context, self.config.visited_radius_m)
        return Decision(candidate=best, justification="no frontier left; " + why, extras={"rule": "graph"})
