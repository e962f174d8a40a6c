"""A mapper over the real OctoMap library (through ``pyoctomap``), for fidelity with the paper.

Scans go in with OctoMap's own ``insertPointCloud`` (its ray casting, log-odds update, clamping
and pruning); rays without a return are inserted as points beyond ``max_free_range_m`` with that
max range, which makes OctoMap clear free space along them and mark nothing occupied. The 2D view
follows exactly the rules of :mod:`.voxel` (same settings, same :class:`ColumnMap`), reading the
octree's leaves in the touched window. Needs the ``octomap`` extra: ``pip install 'cogexplore[octomap]'``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cogexplore.core.errors import MissingExtraError
from cogexplore.core.grid import Grid2D
from cogexplore.core.interfaces import Mapper, PluginContext
from cogexplore.core.types import LidarScan
from cogexplore.plugins.mapper.traversability import ColumnMap
from cogexplore.plugins.mapper.voxel import HIT_BACKOFF, MapperSettings, check_settings


@dataclass
class OctoMapMapperConfig(MapperSettings):
    """Settings of the OctoMap mapper (the same as the voxel mapper's)."""

    # Extra room (metres) added around the needed extent whenever the 2D view grows.
    grow_margin_m: float = 8.0


class OctoMapMapper(Mapper):
    """Occupancy octree built by OctoMap; same interface and 2D semantics as ``mapper=voxel``."""

    Config = OctoMapMapperConfig

    def __init__(
        self, config: OctoMapMapperConfig | None = None, context: PluginContext | None = None
    ) -> None:
        super().__init__(config, context)
        try:
            import pyoctomap
        except ImportError as e:
            raise MissingExtraError("mapper=octomap", "octomap", f"import pyoctomap failed: {e}") from None
        self._octomap = pyoctomap
        check_settings(self.config, "mapper=octomap")
        self._res = float(self.config.resolution_m)
        self.reset()

    def reset(self) -> None:
        cfg = self.config
        tree = self._octomap.OcTree(self._res)
        tree.setProbHit(cfg.prob_hit)
        tree.setProbMiss(cfg.prob_miss)
        tree.setClampingThresMin(cfg.clamp_min)
        tree.setClampingThresMax(cfg.clamp_max)
        tree.setOccupancyThres(cfg.occupancy_threshold)
        self.tree = tree
        self._cols = ColumnMap(self._res, cfg.robot_radius_m + cfg.inflation_margin_m)
        inv = 1.0 / self._res
        if cfg.bounds_m is not None:
            x0, y0, x1, y1 = cfg.bounds_m
            self._cols.resize(
                math.floor(x0 * inv + 1e-6),
                math.floor(y0 * inv + 1e-6),
                math.ceil(x1 * inv - 1e-6),
                math.ceil(y1 * inv - 1e-6),
            )
        self._grid: Grid2D | None = None
        self.scans = 0

    # -- integration -----------------------------------------------------------------------------
    def integrate(self, scan: LidarScan) -> None:
        o = np.asarray(scan.origin, dtype=np.float64).reshape(3)
        r = np.asarray(scan.ranges, dtype=np.float64).reshape(-1)
        dirs = np.asarray(scan.directions, dtype=np.float64).reshape(-1, 3)
        valid = ~np.isnan(r) & (r > 0)
        hit = valid & (r <= scan.max_range)
        miss = valid & ~hit
        free_len = min(float(self.config.max_free_range_m), float(scan.max_range))
        if not valid.any():
            return
        if miss.any():
            far = o[None, :] + dirs[miss] * (2.0 * free_len + 1.0)
            self.tree.insertPointCloud(np.ascontiguousarray(far), o, max_range=free_len, lazy_eval=True)
        ends = o[None, :] + dirs[hit] * (r[hit, None] - HIT_BACKOFF * self._res)
        self.tree.insertPointCloud(np.ascontiguousarray(ends), o, max_range=-1.0, lazy_eval=False)

        seg_ends = np.vstack([ends, o[None, :] + dirs[miss] * free_len, o[None, :]])
        self._ensure_extent(seg_ends[:, :2])
        inv = 1.0 / self._res
        lo = np.floor(seg_ends[:, :2].min(axis=0) * inv).astype(int) - [self._cols.ix0, self._cols.iy0]
        hi = np.floor(seg_ends[:, :2].max(axis=0) * inv).astype(int) + 1 - [self._cols.ix0, self._cols.iy0]
        self._cols.mark_dirty(int(lo[1]), int(hi[1]), int(lo[0]), int(hi[0]))
        cx = int(math.floor(o[0] * inv)) - self._cols.ix0
        cy = int(math.floor(o[1] * inv)) - self._cols.iy0
        self._cols.mark_visited(cx, cy)
        self._grid = None
        self.scans += 1

    def _ensure_extent(self, xy: np.ndarray) -> None:
        if self.config.bounds_m is not None:
            return
        inv = 1.0 / self._res
        lo = np.floor(xy.min(axis=0) * inv).astype(int)
        hi = np.floor(xy.max(axis=0) * inv).astype(int) + 1
        c = self._cols
        if c.contains(int(lo[0]), int(lo[1]), int(hi[0]), int(hi[1])):
            return
        m = int(math.ceil(self.config.grow_margin_m * inv))
        lo, hi = lo - m, hi + m
        if c.nx:  # grow only the sides that need it, by the margin beyond the need
            lo = np.where(lo < [c.ix0, c.iy0], lo, [c.ix0, c.iy0])
            hi = np.where(hi > [c.ix0 + c.nx, c.iy0 + c.ny], hi, [c.ix0 + c.nx, c.iy0 + c.ny])
        c.resize(int(lo[0]), int(lo[1]), int(hi[0]), int(hi[1]))

    # -- queries ---------------------------------------------------------------------------------
    def query(self, points: np.ndarray) -> np.ndarray:
        """Voxel states at world points (N, 3): -1 unknown, 0 free, 1 occupied."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        out = np.full(p.shape[0], -1, dtype=np.int8)
        search, occupied = self.tree.search, self.tree.isNodeOccupied
        for i in range(p.shape[0]):
            node = search(p[i])
            if node is not None:
                out[i] = 1 if occupied(node) else 0
        return out

    def traversability(self) -> Grid2D:
        """The inflated 2D floor view; the same object until the next :meth:`integrate`."""
        if self._grid is None:
            self._cols.refresh(self._read_columns)
            self._grid = self._cols.grid()
        return self._grid

    def _read_columns(self, y0: int, y1: int, x0: int, x1: int) -> tuple[np.ndarray, np.ndarray]:
        """Column evidence from the octree leaves overlapping the window (pruned leaves span blocks)."""
        cfg, res, c = self.config, self._res, self._cols
        occ = np.zeros((y1 - y0, x1 - x0), dtype=bool)
        known = np.zeros_like(occ)
        inv = 1.0 / res
        # Layer index ranges of the two bands, as in the voxel mapper (global layer = floor(z / res)).
        k_lo = math.floor(cfg.floor_min_z_m * inv + 1e-6)
        k_hi = math.ceil(cfg.free_max_z_m * inv - 1e-6)
        b_lo = math.floor(cfg.body_min_z_m * inv + 1e-6)
        b_hi = math.ceil(cfg.body_max_z_m * inv - 1e-6)
        z_lo, z_hi = min(k_lo, b_lo), max(k_hi, b_hi)
        eps = 1e-3 * res
        bmin = np.array([(c.ix0 + x0) * res + eps, (c.iy0 + y0) * res + eps, z_lo * res + eps])
        bmax = np.array([(c.ix0 + x1) * res - eps, (c.iy0 + y1) * res - eps, z_hi * res - eps])
        occupied = self.tree.isNodeOccupied
        gx0, gy0 = c.ix0 + x0, c.iy0 + y0
        for leaf in self.tree.begin_leafs_bbx(bmin, bmax):
            cx, cy, cz = leaf.getCoordinate()
            half = 0.5 * leaf.getSize()
            zl0 = int(math.floor((cz - half) * inv + 0.5))
            zl1 = int(math.floor((cz + half) * inv + 0.5))  # exclusive
            xs0 = max(int(math.floor((cx - half) * inv + 0.5)) - gx0, 0)
            xs1 = min(int(math.floor((cx + half) * inv + 0.5)) - gx0, x1 - x0)
            ys0 = max(int(math.floor((cy - half) * inv + 0.5)) - gy0, 0)
            ys1 = min(int(math.floor((cy + half) * inv + 0.5)) - gy0, y1 - y0)
            if xs1 <= xs0 or ys1 <= ys0:
                continue
            if zl1 > k_lo and zl0 < k_hi:
                known[ys0:ys1, xs0:xs1] = True
            if zl1 > b_lo and zl0 < b_hi and occupied(leaf):
                occ[ys0:ys1, xs0:xs1] = True
        return occ, known
