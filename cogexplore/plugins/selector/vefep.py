"""VEFEP: the paper's Vision-Enabled Frontier Exploration Planner baseline.

GBPlanner-style exploration gain: for the path σ from the robot to each candidate, planned on the
traversable map, the gain is Σ_v VG(v) · exp(-λ · s(v)) over vertices v sampled along σ, where
VG(v) counts unknown voxels within sensor range of v (a cylinder of samples, optionally with a
cheap visibility test) and s(v) is the distance along σ to v. The candidate with the largest gain
wins. It stops exploring once the detector confidently reports the target.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cogexplore.core.interfaces import SelectionContext, Selector
from cogexplore.core.planning import path_length, plan_path
from cogexplore.core.types import Candidate, CandidateKind, Decision
from cogexplore.plugins.selector._geometry import (
    RevisitConfig,
    TargetGateConfig,
    confident_target,
    nearest_unvisited,
    resample_polyline,
    revisit_factor,
    travel_cost,
    unknown_volume,
)


@dataclass
class VEFEPConfig:
    """Settings of the VEFEP baseline (defaults after GBPlanner's)."""

    # When to go to a detected target: confidence and number of fused observations.
    target: TargetGateConfig = field(default_factory=lambda: TargetGateConfig(min_observations=2))
    # Penalty for candidates near visited positions (mild: the gain already falls off there).
    revisit: RevisitConfig = field(default_factory=lambda: RevisitConfig(radius_m=1.0, penalty=0.5))
    # Exponential discount λ (1/m) of a vertex's gain by its distance along the path.
    length_decay: float = 0.1
    # Sensor range (m): radius of the cylinder whose unknown samples count as a vertex's gain.
    sensor_range_m: float = 5.0
    # Spacing (m) of the gain samples in the cylinder.
    sample_spacing_m: float = 0.5
    # Heights (m above the robot's floor) of the cylinder's sample layers.
    sample_heights_m: list[float] = field(default_factory=lambda: [0.4, 1.1, 1.8])
    # Sensor height (m above the floor) for the visibility test.
    sensor_height_m: float = 0.7
    # Occlusion test: sensor→sample segments are checked every this many metres and an occupied
    # point hides the sample (0 disables; walls thinner than the step may be missed).
    visibility_step_m: float = 0.25
    # Read occlusion from the (inflated, so thick-walled) traversability grid rather than the voxel
    # map, whose one-voxel walls a coarse step can skip.
    occlusion_from_grid: bool = True
    # Spacing (m) of the vertices sampled along each path.
    vertex_spacing_m: float = 1.5
    # At most this many vertices per path (evenly thinned; the path's end is always one).
    max_vertices_per_path: int = 8
    # Evaluate at most this many candidates (the nearest ones by travel cost).
    max_paths: int = 40
    # Let paths cross unknown cells of the traversability map.
    allow_unknown: bool = False
    # Snap radius (m) when a candidate lies off the traversable cells.
    snap_radius_m: float = 1.5


class VEFEPSelector(Selector):
    """Maximises the GBPlanner exploration gain over candidate paths; goes to a confident target."""

    Config = VEFEPConfig

    def _paths(self, pool: list[Candidate], context: SelectionContext) -> list[np.ndarray]:
        cfg = self.config
        grid = context.mapper.traversability()
        start = context.pose.xy
        out = []
        for c in pool:
            p = plan_path(
                grid,
                start,
                np.asarray(c.xyz[:2]),
                allow_unknown=cfg.allow_unknown,
                snap_radius_m=cfg.snap_radius_m,
            )
            if p is None or len(p) == 0:
                p = np.array([start, c.xyz[:2]], dtype=float)  # unplannable: straight line, scored as is
            out.append(np.asarray(p, dtype=float)[:, :2])
        return out

    def gains(self, pool: list[Candidate], context: SelectionContext) -> tuple[np.ndarray, np.ndarray]:
        """(exploration gain, path length) of each candidate's path."""
        cfg = self.config
        grid = context.mapper.traversability()
        paths = self._paths(pool, context)
        verts, along, owner = [], [], []
        for k, p in enumerate(paths):
            v, s = resample_polyline(p, cfg.vertex_spacing_m, cfg.max_vertices_per_path)
            verts.append(v)
            along.append(s)
            owner.append(np.full(len(s), k))
        v_all = np.concatenate(verts)
        s_all = np.concatenate(along)
        own = np.concatenate(owner)
        # Paths share prefixes: score each distinct vertex cell once.
        key = np.round(v_all / cfg.sample_spacing_m).astype(np.int64)
        uniq, inv = np.unique(key, axis=0, return_inverse=True)
        vg = unknown_volume(
            context.mapper,
            uniq * cfg.sample_spacing_m,
            cfg.sample_heights_m,
            cfg.sensor_range_m,
            cfg.sample_spacing_m,
            base_z=context.pose.z,
            eye_height_m=cfg.sensor_height_m,
            visibility_step_m=cfg.visibility_step_m,
            occluder=grid if cfg.occlusion_from_grid else None,
        )[inv.ravel()]
        weighted = vg * np.exp(-cfg.length_decay * s_all)
        gain = np.bincount(own, weights=weighted, minlength=len(pool))
        lengths = np.array([path_length(p) for p in paths])
        return gain, lengths

    def select(self, context: SelectionContext) -> Decision:
        cands = context.candidates
        if not cands:
            raise ValueError("vefep: the candidate list is empty")
        hit = confident_target(context, self.config.target)
        if hit is not None:
            return Decision(candidate=hit[0], justification="VEFEP: " + hit[1], extras={"rule": "target"})

        pool = [c for c in cands if c.kind != CandidateKind.OBJECT] or list(cands)
        pool = sorted(pool, key=lambda c: (travel_cost(c), c.number))[: max(1, self.config.max_paths)]
        gain, lengths = self.gains(pool, context)
        score = gain * revisit_factor(pool, context, self.config.revisit)
        if score.max() <= 0:
            best, why = nearest_unvisited(pool, context, self.config.revisit.radius_m)
            return Decision(
                candidate=best,
                justification="VEFEP: no path sees unknown space; " + why,
                extras={"rule": "fallback"},
            )
        order = sorted(range(len(pool)), key=lambda i: (-score[i], pool[i].number))
        i = order[0]
        best = pool[i]
        why = (
            f"VEFEP: point {best.number} has the largest exploration gain {score[i]:.3g} (unknown "
            f"voxels within {self.config.sensor_range_m:g} m along its {lengths[i]:.1f} m path, "
            f"discounted by exp(-{self.config.length_decay:g} x distance))"
        )
        if len(order) > 1:
            j = order[1]
            why += f"; next best point {pool[j].number} with {score[j]:.3g}"
        extras = {"rule": "gain", "gains": {c.number: float(f"{g:.4g}") for c, g in zip(pool, score)}}
        return Decision(candidate=best, justification=why, extras=extras)
