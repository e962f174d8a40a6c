"""VEFEP: the paper's Vision-Enabled Frontier Exploration Planner baseline, GBPlanner's local
planner with a vision stop rule.

GBPlanner (``ntnu-arl/gbplanner_ros``, reimplemented; parameters in conf/selector/vefep.yaml with
their source lines) scores every path σ = (ν_1 … ν_m) from the robot to a leaf of its graph by

    g(σ) = exp(−γS · S(σ, σe)) · Σ_j VG(ν_j) · exp(−γD · D(ν_1, ν_j))

where VG is the volumetric gain of a vertex (unknown voxels a lidar there would see, ray-cast
against the map with the robot's own lidar range and vertical field of view, times
``unknown_voxel_gain``), D the distance along σ, and S the dynamic-time-warping distance of σ from
a straight path along the exploring direction (an exponential average of the robot's recent
motion directions) divided by σ's squared length: paths that turn back score lower. The best
path is driven up to ``traverse_length_max_m`` (its first vertex beyond that), then the robot
plans again. When no path sees anything, GBPlanner's global planner takes over: the frontier of
largest VG · exp(−``global_distance_penalty`` · distance). It stops exploring once the detector
confidently reports the target (the paper's rule).

Paths come from the candidates: with ``candidates=gbplanner`` each point carries its graph path
(:attr:`Candidate.graph_path`) and ``wants_full_graph`` asks that generator to list its whole
graph; with other generators the path to each candidate is planned on the traversable map (A*)
and sampled every ``vertex_spacing_m``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from cogexplore.core.errors import ConfigError
from cogexplore.core.interfaces import PluginContext, SelectionContext, Selector
from cogexplore.core.planning import plan_path
from cogexplore.core.types import Candidate, CandidateKind, Decision, Task
from cogexplore.core.volumetric import (
    LidarGainConfig,
    cluster_representatives,
    heading_deviations,
    unknown_samples,
)
from cogexplore.plugins.selector._geometry import (
    TargetGateConfig,
    confident_target,
    nearest_unvisited,
    resample_polyline,
    travel_cost,
)


@dataclass
class VEFEPConfig:
    """Settings of the VEFEP baseline (GBPlanner's ground-robot parameters by default)."""

    # When to go to a detected target: confidence and number of fused observations.
    target: TargetGateConfig = field(default_factory=lambda: TargetGateConfig(min_observations=2))
    # γD (1/m): discount of a vertex's gain by its distance along the path.
    path_length_penalty: float = 0.07
    # γS: weight of the heading-consistency term S(σ, σe).
    path_direction_penalty: float = 0.3
    # Gain per unknown voxel seen (free and occupied voxels count 0).
    unknown_voxel_gain: float = 60.0
    # Resampling step (m) of a path for S(σ, σe).
    direction_step_m: float = 0.2
    # Exploring direction: each robot displacement of at least min_motion_m moves the direction a
    # fraction (1 - alpha) towards the displacement's direction.
    direction_alpha: float = 0.3
    direction_min_motion_m: float = 0.75
    # The best path is driven up to its first vertex beyond this length (m), then re-planned.
    traverse_length_max_m: float = 6.0
    # Global repositioning when no local path gains: frontier VG · exp(-this · path length).
    global_distance_penalty: float = 0.01
    # Vertices within this radius (m) share one gain computation.
    gain_cluster_radius_m: float = 0.5
    # The robot's lidar for the volumetric gain.
    lidar: LidarGainConfig = field(default_factory=LidarGainConfig)
    # Ask the candidate generator for its whole graph (read by candidates=gbplanner's config).
    wants_full_graph: bool = True
    # Without graph paths: spacing (m) of the vertices sampled along each planned path ...
    vertex_spacing_m: float = 1.5
    # ... at most this many per path, for at most this many candidates (the nearest).
    max_vertices_per_path: int = 8
    max_paths: int = 40
    # Without graph paths: let planned paths cross unknown cells; snap radius (m) off the floor.
    allow_unknown: bool = False
    snap_radius_m: float = 1.5


class VEFEPSelector(Selector):
    """GBPlanner's exploration gain over graph paths, driven to the horizon; goes to a confident target."""

    Config = VEFEPConfig

    def __init__(self, config: VEFEPConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        cfg = self.config
        self.gain_model = cfg.lidar.model()
        try:
            self.gain_model.validate("selector=vefep: lidar")
        except ValueError as e:
            raise ConfigError(str(e)) from None
        for name in ("direction_step_m", "traverse_length_max_m", "gain_cluster_radius_m", "vertex_spacing_m"):
            if not getattr(cfg, name) > 0:
                raise ConfigError(f"selector=vefep: {name} must be > 0 (got {getattr(cfg, name)})")
        if not 0.0 <= cfg.direction_alpha <= 1.0:
            raise ConfigError(f"selector=vefep: direction_alpha must lie in [0, 1] (got {cfg.direction_alpha})")
        self.reset(None)

    def reset(self, task: Task | None) -> None:
        #: The exploring direction (radians), None until the first decision sets it.
        self.exploring_direction: float | None = None
        self._last_xy: np.ndarray | None = None

    # -- the exploring direction ------------------------------------------------------------------
    def update_direction(self, context: SelectionContext) -> float:
        cfg = self.config
        here = context.pose.xy
        if self.exploring_direction is None:
            self.exploring_direction = float(context.pose.yaw)
            self._last_xy = here
            return self.exploring_direction
        move = here - self._last_xy
        if float(np.hypot(*move)) >= cfg.direction_min_motion_m:
            d = _wrap(math.atan2(move[1], move[0]) - self.exploring_direction)
            self.exploring_direction = _wrap(self.exploring_direction + (1.0 - cfg.direction_alpha) * d)
            self._last_xy = here
        return self.exploring_direction

    # -- gains --------------------------------------------------------------------------------------
    def vertex_gains(self, mapper, xy: np.ndarray, known: np.ndarray | None = None) -> np.ndarray:
        """VG of each vertex: ``unknown_voxel_gain`` × unknown voxels its lidar view reaches.

        ``known``: (N,) unknown-sample counts already cast with this selector's lidar model (the
        generator's, see :attr:`Candidate.view_gain`), NaN where not; only the others are cast,
        GBPlanner's way (a vertex within ``gain_cluster_radius_m`` of a cast one shares its gain)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        unknown = np.full(xy.shape[0], np.nan) if known is None else np.array(known, dtype=float)
        todo = np.flatnonzero(np.isnan(unknown))
        if todo.size:
            rep = cluster_representatives(xy[todo], self.config.gain_cluster_radius_m)
            heads, inv = np.unique(rep, return_inverse=True)
            centres = np.hstack([xy[todo][heads], np.zeros((heads.size, 1))])
            unknown[todo] = unknown_samples(mapper, centres, self.gain_model)[inv.ravel()]
        return self.config.unknown_voxel_gain * unknown

    def _cast_by_generator(self, graph: list[Candidate], verts: list[tuple]) -> np.ndarray:
        """The generator's unknown-sample counts of ``verts`` where it cast them with this
        selector's lidar model (NaN elsewhere: the robot's own vertex, or another model)."""
        cast = {c.xyz: c.view_gain[1] for c in graph
                if c.view_gain is not None and c.view_gain[0] == self.gain_model}
        return np.array([cast.get(v, np.nan) for v in verts], dtype=float)

    def path_gains(
        self, paths: list[np.ndarray], vertex_gain: list[np.ndarray], heading: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(g(σ), Σ_j VG·exp(−γD·D)) of each path (vertices (m, 2), their VG (m,)).

        S(σ, σe) is computed best-first and only while a path could still beat the best so far
        (exp(−γS·S) ≤ 1 bounds g by the volumetric sum), so the result is exact."""
        cfg = self.config
        vol = np.zeros(len(paths))
        for k, (p, vg) in enumerate(zip(paths, vertex_gain)):
            p = np.asarray(p, dtype=float)[:, :2]
            along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
            vol[k] = float(np.sum(np.asarray(vg, dtype=float) * np.exp(-cfg.path_length_penalty * along)))
        g = np.zeros(len(paths))
        order = np.argsort(-vol, kind="stable")
        best = 0.0
        for s in range(0, len(order), 32):
            chunk = [int(k) for k in order[s : s + 32] if vol[k] > best and vol[k] > 0]
            if not chunk:
                break
            dev = heading_deviations([paths[k] for k in chunk], heading, cfg.direction_step_m)
            for k, sdev in zip(chunk, dev):
                g[k] = vol[k] * (math.exp(-cfg.path_direction_penalty * sdev) if math.isfinite(sdev) else 0.0)
                best = max(best, g[k])
        return g, vol

    # -- selection ----------------------------------------------------------------------------------
    def select(self, context: SelectionContext) -> Decision:
        cands = context.candidates
        if not cands:
            raise ValueError("vefep: the candidate list is empty")
        heading = self.update_direction(context)
        hit = confident_target(context, self.config.target)
        if hit is not None:
            return Decision(candidate=hit[0], justification="VEFEP: " + hit[1], extras={"rule": "target"})
        pool = [c for c in cands if c.kind != CandidateKind.OBJECT] or list(cands)
        graph = [c for c in pool if c.graph_path is not None and len(c.graph_path) >= 2]
        if graph:
            return self._on_graph(graph, pool, context, heading)
        return self._on_planned(pool, context, heading)

    def _on_graph(
        self, graph: list[Candidate], pool: list[Candidate], context: SelectionContext, heading: float
    ) -> Decision:
        cfg = self.config
        interior = {v for c in graph for v in c.graph_path[:-1]}
        leaves = [c for c in graph if c.graph_path[-1] not in interior]
        verts = sorted({v for c in leaves for v in c.graph_path})
        index = {v: i for i, v in enumerate(verts)}
        known = self._cast_by_generator(graph, verts)
        vg_all = self.vertex_gains(context.mapper, np.array([v[:2] for v in verts]), known)
        paths = [np.array([v[:2] for v in c.graph_path]) for c in leaves]
        vgs = [vg_all[[index[v] for v in c.graph_path]] for c in leaves]
        g, _ = self.path_gains(paths, vgs, heading)
        if g.size and g.max() > 0:
            i = int(np.lexsort(([c.number for c in leaves], -g))[0])
            leaf = leaves[i]
            target = self._horizon_target(leaf, graph)
            why = (
                f"VEFEP: the graph path to point {leaf.number} has the largest exploration gain "
                f"{g[i]:.4g} (of {len(leaves)} leaf paths; γD={cfg.path_length_penalty:g}, "
                f"γS={cfg.path_direction_penalty:g}, exploring direction {math.degrees(heading):.0f}°)"
            )
            if target is not leaf:
                why += f"; driving its first {cfg.traverse_length_max_m:g} m, to point {target.number}"
            extras = {
                "rule": "gain",
                "leaf": leaf.number,
                "gain": float(f"{g[i]:.6g}"),
                "exploring_direction_deg": round(math.degrees(heading), 1),
                "gains": {c.number: float(f"{x:.4g}") for c, x in zip(leaves, g) if x > 0},
            }
            return Decision(candidate=target, justification=why, extras=extras)
        return self._global(pool, graph, context, heading)

    def _horizon_target(self, leaf: Candidate, graph: list[Candidate]) -> Candidate:
        """The listed point at the path's first vertex beyond the horizon (the leaf if the path is
        shorter, or if that vertex is not listed: then the farthest listed vertex before it)."""
        path = leaf.graph_path
        at = {c.graph_path[-1]: c for c in graph}
        run = 0.0
        best = leaf
        for a, b in zip(path[:-1], path[1:]):
            run += math.dist(a, b)
            if b in at:
                best = at[b]
            if run > self.config.traverse_length_max_m:
                return best
        return leaf

    def _global(
        self, pool: list[Candidate], graph: list[Candidate], context: SelectionContext, heading: float
    ) -> Decision:
        cfg = self.config
        fronts = [c for c in graph if c.kind == CandidateKind.FRONTIER]
        if fronts:
            known = self._cast_by_generator(fronts, [c.xyz for c in fronts])
            vg = self.vertex_gains(context.mapper, np.array([c.xyz[:2] for c in fronts]), known)
            score = vg * np.exp(-cfg.global_distance_penalty * np.array([travel_cost(c) for c in fronts]))
            if score.max() > 0:
                i = int(np.lexsort(([c.number for c in fronts], -score))[0])
                c = fronts[i]
                return Decision(
                    candidate=c,
                    justification=(
                        f"VEFEP: no local path sees unknown space; global repositioning to frontier "
                        f"point {c.number} (gain {vg[i]:.4g}, {travel_cost(c):.1f} m away)"
                    ),
                    extras={"rule": "global", "gain": float(f"{score[i]:.6g}")},
                )
        best, why = nearest_unvisited(pool, context, 1.0)
        return Decision(candidate=best, justification="VEFEP: no path sees unknown space; " + why,
                        extras={"rule": "fallback"})

    def _on_planned(self, pool: list[Candidate], context: SelectionContext, heading: float) -> Decision:
        """Candidates without graph paths: plan each path on the map, sample vertices along it."""
        cfg = self.config
        pool = sorted(pool, key=lambda c: (travel_cost(c), c.number))[: max(1, cfg.max_paths)]
        grid = context.mapper.traversability()
        start = context.pose.xy
        paths, verts = [], []
        for c in pool:
            p = plan_path(grid, start, np.asarray(c.xyz[:2]), allow_unknown=cfg.allow_unknown,
                          snap_radius_m=cfg.snap_radius_m)
            if p is None or len(p) == 0:
                p = np.array([start, c.xyz[:2]], dtype=float)
            v, _ = resample_polyline(np.vstack([start, np.asarray(p, dtype=float)[:, :2]]),
                                     cfg.vertex_spacing_m, cfg.max_vertices_per_path)
            paths.append(np.vstack([start, v]))
        flat = np.concatenate(paths)
        vg_flat = self.vertex_gains(context.mapper, flat)
        cuts = np.cumsum([len(p) for p in paths])[:-1]
        verts = np.split(vg_flat, cuts)
        g, _ = self.path_gains(paths, verts, heading)
        if g.max() <= 0:
            best, why = nearest_unvisited(pool, context, 1.0)
            return Decision(candidate=best, justification="VEFEP: no path sees unknown space; " + why,
                            extras={"rule": "fallback"})
        i = int(np.lexsort(([c.number for c in pool], -g))[0])
        best = pool[i]
        why = (
            f"VEFEP: the planned path to point {best.number} has the largest exploration gain {g[i]:.4g} "
            f"(γD={cfg.path_length_penalty:g}, γS={cfg.path_direction_penalty:g})"
        )
        extras = {"rule": "gain", "gains": {c.number: float(f"{x:.4g}") for c, x in zip(pool, g) if x > 0}}
        return Decision(candidate=best, justification=why, extras=extras)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi
