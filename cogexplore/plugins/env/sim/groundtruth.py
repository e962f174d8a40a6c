"""Evaluation-only ground truth of a task in the simulator.

Success (habitat ObjectNav convention): the robot's base is within ``success_radius_m`` of the
target's footprint (horizontal distance) and its camera has a line of sight to the target (glass
blocks it: a target seen through a window is not found). The *success region* is the set of free
ground-truth cells meeting that condition for any instance of the target class; distances and
paths are measured on the ground-truth traversability grid (10 cm cells, inflated by the robot
radius) with :mod:`cogexplore.core.planning`'s graph, from all success cells at once.
"""

from __future__ import annotations

import math

import numpy as np

from cogexplore.core import planning
from cogexplore.core.grid import FREE
from cogexplore.core.interfaces import GroundTruth
from cogexplore.core.types import Pose
from cogexplore.plugins.env.sim.geometry import footprint_distance
from cogexplore.plugins.env.sim.world import KIND_OBJECT, PlacedObject, World


def visible_from(world: World, eye: np.ndarray, target: PlacedObject, which: str = "lidar") -> np.ndarray:
    """For eye points (N, 3): is any of a few sample points of ``target`` in line of sight?

    ``which="lidar"`` casts in the scene with glass (line of sight for success), ``"camera"`` in the
    scene without glass (what the cameras could see).
    """
    eye = np.atleast_2d(eye)
    hw, hd = target.size[0] / 2 * 0.8, target.size[1] / 2 * 0.8
    c, s = math.cos(target.yaw), math.sin(target.yaw)
    top = target.z1 - 0.01
    mid = (target.z0 + target.z1) / 2
    local = [(0, 0, mid), (0, 0, top), (hw, 0, top), (-hw, 0, top), (0, hd, top), (0, -hd, top), (hw, 0, mid),
             (-hw, 0, mid)]
    samples = np.array([[target.x + lx * c - ly * s, target.y + lx * s + ly * c, z] for lx, ly, z in local])
    vec = samples[None, :, :] - eye[:, None, :]  # (N, S, 3)
    dist = np.linalg.norm(vec, axis=-1)
    unit = vec / np.maximum(dist, 1e-9)[..., None]
    hit = world.cast(which, np.repeat(eye[:, None, :], len(samples), axis=1), unit)
    ok = ((hit["kind"] == KIND_OBJECT) & (hit["object"] == target.index)) | (hit["t"] >= dist - 0.05)
    return ok.any(axis=1)


class SimGroundTruth(GroundTruth):
    """Ground truth of one task: target instances, success region and distances to it."""

    def __init__(self, world: World, target_class: str, start: Pose, success_radius_m: float,
                 eye_height_m: float, where: str = "") -> None:
        self.world = world
        self.grid = world.grid
        self.radius = success_radius_m
        self.eye_height = eye_height_m
        self.targets = [o for o in world.objects if o.cls == target_class]
        if not self.targets:
            raise world.scene.fail(where or "objects", f"no object of target class '{target_class}' in the scene")
        # The success region and the tree towards it depend only on the world and these settings:
        # they are kept on the (cached) world, so a sweep's later episodes in the process reuse them.
        key = ("success", target_class, float(success_radius_m), float(eye_height_m))
        if key not in world.derived:
            region = self._success_region()
            region.flags.writeable = False
            tree = planning.multi_source_tree(self.grid, region) if region.any() else None
            world.derived[key] = (region, tree)
        self.region, tree = world.derived[key]
        if tree is None:
            t = self.targets[0]
            raise world.scene.fail(
                next(o.where for o in world.scene.objects if o.id == t.id),
                f"target '{t.id}' ({t.cls}) is unreachable: no free cell within {self.radius} m of it "
                f"with line of sight")
        self._tree = tree
        self._field = self._tree.distance
        self._reachable = np.isfinite(self._field)
        self.start = start
        self._target = self._nearest_target(start.xy)
        d = self.geodesic_distance(start.xyz)
        if not math.isfinite(d):
            raise world.scene.fail(where or "objects", f"target '{target_class}' is unreachable from the start "
                                   f"({start.x:.2f}, {start.y:.2f})")
        path = self.shortest_path(start.xyz)
        self._direct = planning.path_length(path[:, :2]) if path is not None else math.inf

    # -- construction ----------------------------------------------------------------------------
    def _success_region(self) -> np.ndarray:
        g = self.grid
        free = (g.cells == FREE) & self.world.main_component
        region = np.zeros(g.shape, dtype=bool)
        for t in self.targets:
            reach = self.radius + max(t.size[0], t.size[1])
            iy0, ix0 = g.world_to_index(np.array([t.x - reach, t.y - reach]))
            iy1, ix1 = g.world_to_index(np.array([t.x + reach, t.y + reach]))
            iy0, ix0 = max(int(iy0), 0), max(int(ix0), 0)
            iy1, ix1 = min(int(iy1) + 1, g.shape[0]), min(int(ix1) + 1, g.shape[1])
            sub = free[iy0:iy1, ix0:ix1]
            iy, ix = np.nonzero(sub)
            if iy.size == 0:
                continue
            xy = g.index_to_world(iy + iy0, ix + ix0)
            near = footprint_distance(xy, t.x, t.y, t.yaw, t.size[0], t.size[1], t.shape) <= self.radius
            if not near.any():
                continue
            xy, iy, ix = xy[near], iy[near] + iy0, ix[near] + ix0
            eye = np.column_stack([xy, np.full(len(xy), self.eye_height)])
            vis = visible_from(self.world, eye, t)
            region[iy[vis], ix[vis]] = True
        return region

    def _nearest_target(self, xy: np.ndarray) -> PlacedObject:
        return min(self.targets, key=lambda t: math.hypot(t.x - xy[0], t.y - xy[1]))

    def _snap(self, xy: np.ndarray, radius_m: float = 1.0) -> tuple[int, int] | None:
        iy, ix = self.grid.world_to_index(np.asarray(xy, dtype=float)[:2])
        return planning.nearest_cell(self._reachable, int(iy), int(ix),
                                     int(math.ceil(radius_m / self.grid.resolution)))

    # -- GroundTruth -----------------------------------------------------------------------------
    @property
    def target_xyz(self) -> np.ndarray:
        return self._target.centre

    @property
    def target_ids(self) -> list[str]:
        return [t.id for t in self.targets]

    @property
    def direct_path_m(self) -> float:
        return self._direct

    @property
    def success_region(self) -> np.ndarray:
        return self.region

    def geodesic_distance(self, xyz: np.ndarray) -> float:
        cell = self._snap(xyz)
        if cell is None:
            return math.inf
        snap = float(np.linalg.norm(self.grid.index_to_world(*cell) - np.asarray(xyz, float)[:2]))
        return float(self._field[cell]) + (snap if snap > self.grid.resolution else 0.0)

    def shortest_path(self, xyz: np.ndarray) -> np.ndarray | None:
        xy = self._tree.path_from(np.asarray(xyz, dtype=float)[:2], snap_radius_m=1.0)
        if xy is None:
            return None
        p = np.asarray(xyz, dtype=float)
        if np.linalg.norm(xy[0] - p[:2]) > 1e-6:
            xy = np.vstack([p[:2], xy])
        return np.column_stack([xy, np.zeros(len(xy))])

    def is_success(self, pose: Pose) -> bool:
        return bool(self._success_at(pose.xy[None, :], np.array([pose.z]))[0])

    def first_success_along(self, path: np.ndarray) -> float | None:
        """Samples the path every ``success_step_m`` with one vectorised success test, then bisects
        between the last miss and the first hit to about a millimetre."""
        pts = np.atleast_2d(np.asarray(path, dtype=float))
        z = pts[:, 2] if pts.shape[1] > 2 else np.zeros(len(pts))
        xy = pts[:, :2]
        if len(pts) == 1:
            return 0.0 if bool(self._success_at(xy, z)[0]) else None
        seg = np.linalg.norm(np.diff(xy, axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])

        def at(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
            f = np.where(seg[k] > 0, (s - cum[k]) / np.maximum(seg[k], 1e-12), 0.0)
            return xy[k] + f[:, None] * (xy[k + 1] - xy[k]), z[k] + f * (z[k + 1] - z[k])

        s = np.append(np.arange(0.0, cum[-1], max(1e-3, self.success_step_m)), cum[-1])
        hit = self._success_at(*at(s))
        if not hit.any():
            return None
        i = int(np.argmax(hit))
        if i == 0:
            return 0.0
        lo, hi = float(s[i - 1]), float(s[i])
        while hi - lo > 1e-3:
            mid = (lo + hi) / 2
            if self._success_at(*at(np.array([mid])))[0]:
                hi = mid
            else:
                lo = mid
        return hi

    def _success_at(self, xy: np.ndarray, z: np.ndarray) -> np.ndarray:
        """For robot positions ``xy`` (N, 2) at base heights ``z`` (N,): is the target found there?"""
        ok = np.zeros(len(xy), dtype=bool)
        for t in self.targets:
            near = np.asarray(footprint_distance(xy, t.x, t.y, t.yaw, t.size[0], t.size[1], t.shape)) <= self.radius
            near &= ~ok
            if near.any():
                eye = np.column_stack([xy[near], z[near] + self.eye_height])
                idx = np.nonzero(near)[0]
                ok[idx[visible_from(self.world, eye, t)]] = True
        return ok
