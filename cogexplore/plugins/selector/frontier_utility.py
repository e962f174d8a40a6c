"""Distance-weighted frontier utility: information gain times exp(-λ·distance).

The geometry-only explorer that outperformed an LLM pipeline on HM3D (arXiv 2507.20021). The gain
proxy is the unknown area around a frontier point, counted by querying the map on a disc of
samples at a few heights.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cogexplore.core.interfaces import SelectionContext, Selector
from cogexplore.core.types import CandidateKind, Decision
from cogexplore.plugins.selector._geometry import (
    RevisitConfig,
    TargetGateConfig,
    confident_target,
    nearest_unvisited,
    revisit_factor,
    travel_cost,
    unknown_volume,
    xy_of,
)


@dataclass
class FrontierUtilityConfig:
    """Settings of the frontier-utility baseline."""

    # When to go to a detected target instead of exploring.
    target: TargetGateConfig = field(default_factory=TargetGateConfig)
    # Penalty for candidates near visited positions.
    revisit: RevisitConfig = field(default_factory=RevisitConfig)
    # Distance decay λ (1/m) in utility = gain · exp(-λ · distance).
    distance_decay: float = 0.15
    # Radius (m) of the disc around a candidate in which unknown space counts as gain.
    gain_radius_m: float = 2.5
    # Spacing (m) of the gain samples in the disc.
    gain_spacing_m: float = 0.25
    # Heights (m above the robot's floor) at which the disc is sampled.
    gain_heights_m: list[float] = field(default_factory=lambda: [0.5, 1.2])
    # Unknown samples hidden from the candidate behind an obstacle of the traversability map
    # (checked every this many metres along the sight line) do not count; 0 disables the test.
    # Without it, never-observable space behind outer walls keeps attracting the robot.
    visibility_step_m: float = 0.25
    # Sensor height (m above the floor) for the visibility test.
    sensor_height_m: float = 0.7
    # Also score graph points (a frontier is preferred only through its larger gain) when true;
    # when false graph points are used only if there is no frontier with positive gain.
    score_graph_points: bool = False


class FrontierUtilitySelector(Selector):
    """Goes to a confidently detected target; otherwise maximises gain · exp(-λ·distance) over the
    frontier candidates (gain: unknown samples around the point), penalising visited places."""

    Config = FrontierUtilityConfig

    def _score(self, pool, context):
        cfg = self.config
        gain = unknown_volume(
            context.mapper,
            xy_of(pool),
            cfg.gain_heights_m,
            cfg.gain_radius_m,
            cfg.gain_spacing_m,
            base_z=context.pose.z,
            eye_height_m=cfg.sensor_height_m,
            visibility_step_m=cfg.visibility_step_m,
            occluder=context.mapper.traversability() if cfg.visibility_step_m > 0 else None,
        )
        cost = np.array([travel_cost(c) for c in pool])
        utility = gain * np.exp(-cfg.distance_decay * cost) * revisit_factor(pool, context, cfg.revisit)
        return gain, cost, utility

    def select(self, context: SelectionContext) -> Decision:
        cands = context.candidates
        if not cands:
            raise ValueError("frontier_utility: the candidate list is empty")
        hit = confident_target(context, self.config.target)
        if hit is not None:
            return Decision(candidate=hit[0], justification=hit[1], extras={"rule": "target"})

        kinds = (
            {CandidateKind.FRONTIER, CandidateKind.GRAPH}
            if self.config.score_graph_points
            else {CandidateKind.FRONTIER}
        )
        for pool in (
            [c for c in cands if c.kind in kinds],
            [c for c in cands if c.kind != CandidateKind.OBJECT],
        ):
            if not pool:
                continue
            gain, cost, utility = self._score(pool, context)
            if utility.max() > 0:
                order = sorted(range(len(pool)), key=lambda i: (-utility[i], pool[i].number))
                i = order[0]
                best = pool[i]
                why = (
                    f"point {best.number} ({best.kind.value}) has the highest utility {utility[i]:.3g} = "
                    f"gain {gain[i]:.0f} unknown samples x exp(-{self.config.distance_decay:g} x "
                    f"{cost[i]:.1f} m)"
                )
                if len(order) > 1:
                    j = order[1]
                    why += f"; runner-up point {pool[j].number} scored {utility[j]:.3g}"
                extras = {
                    "rule": "utility",
                    "scores": {c.number: float(f"{u:.4g}") for c, u in zip(pool, utility)},
                }
                return Decision(candidate=best, justification=why, extras=extras)
        best, why = nearest_unvisited(list(cands), context, self.config.revisit.radius_m)
        return Decision(
            candidate=best,
            justification="no unknown space near any point; " + why,
            extras={"rule": "fallback"},
        )
