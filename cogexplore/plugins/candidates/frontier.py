"""Plain frontier candidates (Yamauchi 1997): one point per frontier cluster, plus object points.

For baselines and ablations: no graph points, no "new" labels, no thinning.
"""

from __future__ import annotations

from dataclasses import dataclass

from cogexplore.core.interfaces import CandidateGenerator, Mapper
from cogexplore.core.types import Candidate, CandidateKind, ObjectPoint, Pose
from cogexplore.plugins.candidates.common import (
    by_distance,
    cap_objects,
    floor_points,
    frontier_points,
    number,
    object_points,
    reachability,
)


@dataclass
class FrontierConfig:
    """Settings of the plain frontier candidate generator."""

    # Frontier clusters (8-connected free cells next to unknown space) smaller than this are noise.
    min_frontier_cells: int = 5
    # Long frontier clusters are cut into pieces of at most this size (metres); 0 keeps one point each.
    frontier_split_m: float = 0.0
    # An object is offered only if a reachable cell lies within this distance (metres) of its centroid.
    object_snap_radius_m: float = 1.5
    # Fill in each candidate's planned path length (grid geodesic from the robot, metres).
    with_path_length: bool = True
    # Caps per kind; the list is ordered objects, then frontiers, each nearest first.
    max_objects: int = 8
    max_frontiers: int = 30


class FrontierCandidates(CandidateGenerator):
    """Frontier-cluster points and reachable object points."""

    Config = FrontierConfig

    def generate(self, pose: Pose, mapper: Mapper, objects: list[ObjectPoint]) -> list[Candidate]:
        cfg = self.config
        grid = mapper.traversability()
        tree, reach = reachability(grid, pose)
        objs = cap_objects(
            object_points(objects, pose, tree, cfg.object_snap_radius_m, cfg.with_path_length),
            cfg.max_objects,
        )
        cells, _ = frontier_points(grid, reach, cfg.min_frontier_cells, cfg.frontier_split_m)
        fronts = by_distance(
            floor_points(
                CandidateKind.FRONTIER, cells[0], cells[1], grid, pose, tree.distance, cfg.with_path_length
            )
        )[: max(0, cfg.max_frontiers)]
        return number(objs + fronts)
