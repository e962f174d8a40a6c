"""A lattice candidate generator: regular tile points (sparse global, dense local) plus frontiers and objects.

It was the default ``gbplanner`` generator before the real GBPlanner graph (``candidates=gbplanner``)
replaced it; it keeps the paper's steps on top of a regular lattice instead of a random graph.

Following the paper's steps (sec. 3.1-3.2): at each decision a sparse *global* graph over the mapped free
space and *dense local* points around the robot are drawn; a 2D Gaussian weight on the distance
from the robot thins them (dense nearby, sparse far away); graph points farther than
``new_threshold_m`` from every graph point of the previous decision are labelled *new* (KD-tree)
and, since the selector is told to prefer them, are exempt from the thinning; frontier clusters
and the detector's object tracks complete the list.

Graph vertices are lattice points: in each ``global_spacing_m`` (resp. ``local_spacing_m``) tile
the reachable cell nearest the tile centre. Tiles are fixed in the world, so an already mapped
area yields the same vertices every time, and an old area can never look new as long as
``new_threshold_m`` exceeds the tile diagonal.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from cogexplore.core.errors import ConfigError
from cogexplore.core.interfaces import CandidateGenerator, Mapper, PluginContext
from cogexplore.core.types import Candidate, CandidateKind, ObjectPoint, Pose
from cogexplore.plugins.candidates.common import (
    block_points,
    by_distance,
    cap_objects,
    floor_points,
    frontier_points,
    number,
    object_points,
    reachability,
)

log = logging.getLogger(__name__)


@dataclass
class LatticeConfig:
    """Settings of the lattice candidate generator."""

    # Spacing (metres) of the sparse global graph over all mapped, reachable free space.
    global_spacing_m: float = 2.0
    # Spacing (metres) of the dense local points around the robot.
    local_spacing_m: float = 0.8
    # Dense local points are drawn within this distance (metres) of the robot.
    local_radius_m: float = 5.0
    # Standard deviation (metres) of the 2D Gaussian weight on a graph point's distance from the robot.
    sigma_m: float = 6.0
    # Keep probability far from the robot (the Gaussian's floor), so distant areas stay represented.
    min_keep_prob: float = 0.12
    # Graph points closer than this (metres) to the robot are not offered.
    min_distance_m: float = 0.75
    # A graph point farther than this (metres) from every graph point of the previous decision is "new".
    new_threshold_m: float = 3.0
    # New points skip the thinning (they are what the selector is told to prefer) and fill up to
    # half of max_graph_points first.
    keep_new: bool = True
    # Frontier clusters (8-connected free cells next to unknown space) smaller than this are noise.
    min_frontier_cells: int = 5
    # Long frontier clusters are cut into pieces of at most this size (metres); 0 keeps one point each.
    frontier_split_m: float = 4.0
    # An object is offered only if a reachable cell lies within this distance (metres) of its centroid.
    object_snap_radius_m: float = 1.5
    # Fill in each candidate's planned path length (grid geodesic from the robot, metres).
    with_path_length: bool = True
    # Caps per kind and in total; the list is ordered objects, frontiers, graph points.
    max_objects: int = 8
    max_frontiers: int = 12
    max_graph_points: int = 20
    max_candidates: int = 40


class LatticeCandidates(CandidateGenerator):
    """Sparse global + dense local graph points, thinned by distance, plus frontiers and objects."""

    Config = LatticeConfig
    #: The random stream it drew as ``GBPlannerCandidates`` before the rename, so every record of the
    #: lattice made before it (the paper protocol, the sample report) stays reproducible.
    rng_name = "GBPlannerCandidates"

    def __init__(self, config: LatticeConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        cfg = self.config
        for name in ("global_spacing_m", "local_spacing_m", "sigma_m"):
            if getattr(cfg, name) <= 0:
                raise ConfigError(f"candidates=lattice: {name} must be > 0 (got {getattr(cfg, name)})")
        if not 0.0 <= cfg.min_keep_prob <= 1.0:
            raise ConfigError(
                f"candidates=lattice: min_keep_prob must lie in [0, 1] (got {cfg.min_keep_prob})"
            )
        if cfg.new_threshold_m < cfg.global_spacing_m * math.sqrt(2.0):
            log.warning(
                "candidates=lattice: new_threshold_m=%.2f is below the global tile diagonal %.2f; "
                "points in explored areas may be labelled new",
                cfg.new_threshold_m,
                cfg.global_spacing_m * math.sqrt(2.0),
            )
        self.reset()

    def reset(self) -> None:
        self._rng = self.rng("thinning")
        #: All graph vertices (before thinning) of the latest call, world xy (N, 2).
        self.graph_points: np.ndarray | None = None

    def generate(self, pose: Pose, mapper: Mapper, objects: list[ObjectPoint]) -> list[Candidate]:
        cfg = self.config
        grid = mapper.traversability()
        tree, reach = reachability(grid, pose)
        dist = tree.distance

        objs = cap_objects(
            object_points(objects, pose, tree, cfg.object_snap_radius_m, cfg.with_path_length),
            cfg.max_objects,
        )

        fy_fx, _ = frontier_points(grid, reach, cfg.min_frontier_cells, cfg.frontier_split_m)
        fronts = by_distance(
            floor_points(CandidateKind.FRONTIER, fy_fx[0], fy_fx[1], grid, pose, dist, cfg.with_path_length)
        )[: max(0, cfg.max_frontiers)]

        gy, gx = self._graph(grid, reach, pose)
        xy = grid.index_to_world(gy, gx).reshape(-1, 2)
        previous, self.graph_points = self.graph_points, xy
        d = np.hypot(xy[:, 0] - pose.x, xy[:, 1] - pose.y)
        if previous is None or previous.shape[0] == 0:
            new = np.ones(xy.shape[0], dtype=bool)  # nothing existed before: all new, but thinned
            exempt = np.zeros(xy.shape[0], dtype=bool)
        else:
            nearest, _ = cKDTree(previous).query(xy, k=1)
            new = nearest > cfg.new_threshold_m
            exempt = new if cfg.keep_new else np.zeros_like(new)
        weight = cfg.min_keep_prob + (1.0 - cfg.min_keep_prob) * np.exp(-0.5 * (d / cfg.sigma_m) ** 2)
        keep = (self._rng.random(xy.shape[0]) < weight) | exempt
        idx = self._cap(np.flatnonzero(keep & (d >= cfg.min_distance_m)), exempt)
        graph = by_distance(
            floor_points(
                CandidateKind.GRAPH, gy[idx], gx[idx], grid, pose, dist, cfg.with_path_length, new=new[idx]
            )
        )

        return number((objs + fronts + graph)[: max(0, cfg.max_candidates)])

    def _cap(self, idx: np.ndarray, first: np.ndarray) -> np.ndarray:
        """At most ``max_graph_points`` of the kept points, a uniform draw, except that points
        flagged in ``first`` (new ones, with ``keep_new``) fill up to half of the cap first."""
        cap = max(0, self.config.max_graph_points)
        if idx.size <= cap:
            return idx
        chosen = np.empty(0, dtype=idx.dtype)
        fresh = idx[first[idx]]
        take = min(fresh.size, cap // 2)
        if take:
            chosen = self._rng.choice(fresh, size=take, replace=False)
        rest = np.setdiff1d(idx, chosen)
        more = self._rng.choice(rest, size=cap - chosen.size, replace=False)
        return np.sort(np.concatenate([chosen, more]))

    def _graph(self, grid, reach: np.ndarray, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """Global lattice vertices outside the local disc plus local lattice vertices inside it."""
        cfg, res = self.config, grid.resolution
        offset = (int(round(grid.origin[1] / res)), int(round(grid.origin[0] / res)))
        gb = max(1, int(round(cfg.global_spacing_m / res)))
        lb = max(1, int(round(cfg.local_spacing_m / res)))
        gy, gx = block_points(reach, gb, offset)
        c = grid.index_to_world(gy, gx).reshape(-1, 2)
        outside = np.hypot(c[:, 0] - pose.x, c[:, 1] - pose.y) > cfg.local_radius_m
        gy, gx = gy[outside], gx[outside]

        r = int(math.ceil(cfg.local_radius_m / res))
        iy, ix = grid.world_to_index(pose.xy)
        h, w = grid.shape
        y0, y1, x0, x1 = (
            max(0, int(iy) - r),
            min(h, int(iy) + r + 1),
            max(0, int(ix) - r),
            min(w, int(ix) + r + 1),
        )
        local = np.zeros_like(reach)
        if y1 > y0 and x1 > x0:
            yy, xx = np.mgrid[y0:y1, x0:x1]
            centres = grid.index_to_world(yy, xx)
            disc = np.hypot(centres[..., 0] - pose.x, centres[..., 1] - pose.y) <= cfg.local_radius_m
            local[y0:y1, x0:x1] = reach[y0:y1, x0:x1] & disc
        ly, lx = block_points(local, lb, offset, (y0, y1, x0, x1))
        return np.concatenate([gy, ly]), np.concatenate([gx, lx])
