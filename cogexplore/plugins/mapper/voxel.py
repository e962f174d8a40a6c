"""The default mapper: a dense 3D log-odds voxel grid integrated with vectorised ray traversal.

Same update rule as OctoMap (hit/miss log-odds, clamping, occupied wins over free within one
scan, the end voxel of a ray is not freed, every voxel updated at most once per scan), but stored as
one numpy array and updated for a whole scan at once. Two interchangeable implementations produce
the same map bit for bit: with numba (a dependency), one compiled pass traverses all rays, drops the
rays' duplicate voxels with a byte mask and updates each voxel once (:mod:`.scan_kernel`);
if numba cannot be imported (a warning says so), the traversal of all rays is enumerated by
:mod:`.raytrace` and the free update is a gather/add/scatter that is idempotent under duplicate keys (every duplicate computes the same new
value from the same old one). The grid grows in x/y as the robot explores (or stays inside fixed
``bounds_m``); z spans [z_min_m, z_max_m].

The 2D traversability view is kept incrementally: a scan marks the columns holding a voxel whose
state (unknown / free / occupied) may have changed in the floor or body band (or, for a scan of a
largely unseen area on the numpy path, its whole x/y box), and only those are re-read at the next
:meth:`traversability` call; the inflation is updated only around columns whose occupancy flipped.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from cogexplore.core.errors import ConfigError
from cogexplore.core.grid import Grid2D
from cogexplore.core.interfaces import Mapper, PluginContext
from cogexplore.core.types import LidarScan
from cogexplore.plugins.mapper.raytrace import clip_lengths, end_voxels, traversed_keys
from cogexplore.plugins.mapper.traversability import ColumnMap

log = logging.getLogger(__name__)

_KERNEL: object = None


def _scan_kernel():
    """:func:`.scan_kernel.update_scan`, or None when numba cannot be imported (imported on first
    use: numba is slow to load). numba is a dependency, so the fallback is a degraded install and
    is logged at warning level, once per process."""
    global _KERNEL
    if _KERNEL is None:
        try:
            from cogexplore.plugins.mapper.scan_kernel import update_scan

            _KERNEL = update_scan
        except ImportError as e:
            log.warning("mapper=voxel: the compiled scan update is unavailable (%s); falling back to the numpy "
                        "scan update (same map, about 2x slower). numba is a dependency of cogexplore: "
                        "reinstall it (pip install 'numba>=0.68')", e)
            _KERNEL = False
    return _KERNEL or None


#: Returns are pulled back towards the sensor by this fraction of a voxel, so that a surface lying
#: exactly on a voxel boundary (common in grid-aligned simulated worlds) marks the voxel in front of it.
HIT_BACKOFF = 1e-3


def logodds(p: float) -> float:
    return math.log(p / (1.0 - p))


@dataclass
class MapperSettings:
    """Settings shared by the voxel and OctoMap mappers (identical semantics, identical defaults)."""

    # Voxel edge length in metres.
    resolution_m: float = 0.1
    # Lowest and highest mapped heights (metres); rays are clipped to this slab.
    z_min_m: float = -0.3
    z_max_m: float = 3.0
    # Fixed map extent [xmin, ymin, xmax, ymax] in metres; None lets the map grow as rays reach out.
    bounds_m: list[float] | None = None
    # Probability of occupancy after a hit / a pass-through (OctoMap defaults).
    prob_hit: float = 0.7
    prob_miss: float = 0.4
    # Clamping bounds of the occupancy probability (OctoMap defaults).
    clamp_min: float = 0.1192
    clamp_max: float = 0.971
    # A voxel at or above this probability is occupied.
    occupancy_threshold: float = 0.5
    # Rays without a return clear free space up to this range (capped by the scan's max_range).
    max_free_range_m: float = 10.0
    # Observed voxels (free or hit) between these heights make a floor cell known. Keep the top
    # below the lidar: rays passing above a low obstacle must not vouch for the floor under it.
    floor_min_z_m: float = -0.1
    free_max_z_m: float = 0.7
    # Height band of the robot's body: any occupied voxel in it blocks the cell.
    body_min_z_m: float = 0.1
    body_max_z_m: float = 1.0
    # Obstacles are inflated by this radius (the robot's footprint) in the 2D view ...
    robot_radius_m: float = 0.35
    # ... plus this margin, which absorbs the discretisation (a path point anywhere in a free
    # cell, a surface anywhere in an occupied voxel).
    inflation_margin_m: float = 0.05


@dataclass
class VoxelMapperConfig(MapperSettings):
    """Settings of the dense voxel mapper."""

    # Extra room (metres) added around the needed extent whenever the grid grows.
    grow_margin_m: float = 8.0


def check_settings(cfg: MapperSettings, where: str) -> None:
    if cfg.resolution_m <= 0:
        raise ConfigError(f"{where}: resolution_m must be > 0 (got {cfg.resolution_m})")
    if cfg.z_max_m <= cfg.z_min_m:
        raise ConfigError(f"{where}: z_max_m must exceed z_min_m")
    if not cfg.body_min_z_m < cfg.body_max_z_m:
        raise ConfigError(f"{where}: body_min_z_m must be below body_max_z_m")
    if not cfg.floor_min_z_m < cfg.free_max_z_m:
        raise ConfigError(f"{where}: floor_min_z_m must be below free_max_z_m")
    for name in ("prob_hit", "prob_miss", "clamp_min", "clamp_max", "occupancy_threshold"):
        p = getattr(cfg, name)
        if not 0.0 < p < 1.0:
            raise ConfigError(f"{where}: {name} must lie strictly between 0 and 1 (got {p})")
    if cfg.bounds_m is not None and (
        len(cfg.bounds_m) != 4 or cfg.bounds_m[2] <= cfg.bounds_m[0] or cfg.bounds_m[3] <= cfg.bounds_m[1]
    ):
        raise ConfigError(f"{where}: bounds_m must be [xmin, ymin, xmax, ymax] with max > min")


def band_layers(cfg: MapperSettings, iz0: int, nz: int) -> tuple[int, int, int, int]:
    """Layer index ranges [k0, k1) (floor evidence) and [b0, b1) (body) relative to ``iz0``, clipped to [0, nz]."""
    inv = 1.0 / cfg.resolution_m

    def layer(z: float, up: bool) -> int:
        v = z * inv - iz0
        k = math.ceil(v - 1e-6) if up else math.floor(v + 1e-6)
        return min(max(k, 0), nz)

    return (
        layer(cfg.floor_min_z_m, False),
        layer(cfg.free_max_z_m, True),
        layer(cfg.body_min_z_m, False),
        layer(cfg.body_max_z_m, True),
    )


class VoxelMapper(Mapper):
    """Dense 3D log-odds occupancy grid; the default mapper."""

    Config = VoxelMapperConfig
    #: Above this many possibly-changed voxels in a scan (a fresh area), the scan's whole x/y box
    #: is re-read instead of single columns.
    WATCH_LIMIT = 60_000
    #: Use the compiled scan update (:mod:`.scan_kernel`); False forces the numpy path (tests, benchmarks).
    use_kernel = True

    def __init__(self, config: VoxelMapperConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        cfg = self.config
        check_settings(cfg, "mapper=voxel")
        self._res = float(cfg.resolution_m)
        self._hit = np.float32(logodds(cfg.prob_hit))
        self._miss = np.float32(logodds(cfg.prob_miss))
        self._lmin = np.float32(logodds(cfg.clamp_min))
        self._lmax = np.float32(logodds(cfg.clamp_max))
        self._thr = np.float32(logodds(cfg.occupancy_threshold))
        # Lowest value whose state a free update can change (None: any value can, re-read windows).
        self._watch_min = np.float32(min(self._thr, 0.0)) if self._miss <= 0 else None
        self.reset()

    # -- state -----------------------------------------------------------------------------------
    def reset(self) -> None:
        cfg = self.config
        inv = 1.0 / self._res
        self._iz0 = math.floor(cfg.z_min_m * inv + 1e-6)
        self._nz = max(1, math.ceil(cfg.z_max_m * inv - 1e-6) - self._iz0)
        self._ix0 = self._iy0 = 0
        self._nx = self._ny = 0
        self._cols = ColumnMap(self._res, cfg.robot_radius_m + cfg.inflation_margin_m)
        self._L = np.zeros((0, 0, self._nz), dtype=np.float32)
        if cfg.bounds_m is not None:
            x0, y0, x1, y1 = cfg.bounds_m
            self._alloc(
                math.floor(x0 * inv + 1e-6),
                math.floor(y0 * inv + 1e-6),
                math.ceil(x1 * inv - 1e-6),
                math.ceil(y1 * inv - 1e-6),
            )
        self._bands = band_layers(cfg, self._iz0, self._nz)
        k0, k1, b0, b1 = self._bands
        self._watch_layers = (min(k0, b0), max(k1, b1))
        self._grid: Grid2D | None = None
        self._mark = np.zeros(0, dtype=np.uint8)
        self._free_buf = np.empty(0, dtype=np.int64)
        self.scans = 0

    def _alloc(self, gx0: int, gy0: int, gx1: int, gy1: int) -> None:
        """(Re)allocate to cover global columns [gx0, gx1) × [gy0, gy1), keeping what is mapped."""
        nx, ny, nz = gx1 - gx0, gy1 - gy0, self._nz
        L = np.zeros((ny, nx, nz), dtype=np.float32)
        if self._nx and self._ny:
            sy, sx = self._iy0 - gy0, self._ix0 - gx0
            L[sy : sy + self._ny, sx : sx + self._nx] = self._L
        self._L = L
        self._flat = L.reshape(-1)
        self._ix0, self._iy0, self._nx, self._ny = gx0, gy0, nx, ny
        self._strides = (nz, nx * nz, 1)  # key of voxel (x, y, z) in the [y, x, z] array
        self._cols.resize(gx0, gy0, gx1, gy1)

    def _ensure_extent(self, xy: np.ndarray) -> None:
        if self.config.bounds_m is not None:
            return
        inv = 1.0 / self._res
        lo = np.floor(xy.min(axis=0) * inv).astype(int)
        hi = np.floor(xy.max(axis=0) * inv).astype(int) + 1
        if (
            self._nx
            and lo[0] >= self._ix0
            and lo[1] >= self._iy0
            and hi[0] <= self._ix0 + self._nx
            and hi[1] <= self._iy0 + self._ny
        ):
            return
        m = int(math.ceil(self.config.grow_margin_m * inv))
        lo, hi = lo - m, hi + m
        if self._nx:  # grow only the sides that need it, by the margin beyond the need
            lo = np.where(lo < [self._ix0, self._iy0], lo, [self._ix0, self._iy0])
            hi = np.where(
                hi > [self._ix0 + self._nx, self._iy0 + self._ny],
                hi,
                [self._ix0 + self._nx, self._iy0 + self._ny],
            )
        self._alloc(int(lo[0]), int(lo[1]), int(hi[0]), int(hi[1]))

    # -- integration -----------------------------------------------------------------------------
    def integrate(self, scan: LidarScan) -> None:
        """Fuse one sweep: free space along every ray, occupied at the returns."""
        o = np.asarray(scan.origin, dtype=np.float64).reshape(3)
        r = np.asarray(scan.ranges, dtype=np.float64).reshape(-1)
        dirs = np.asarray(scan.directions, dtype=np.float64).reshape(-1, 3)
        valid = r > 0  # also drops NaN
        hit = valid & (r <= scan.max_range)  # inf never passes
        free_len = min(float(self.config.max_free_range_m), float(scan.max_range))
        lengths = np.where(hit, r - HIT_BACKOFF * self._res, free_len)
        if valid.all():
            d = dirs
        else:
            lengths, d, hit = lengths[valid], dirs[valid], hit[valid]
        if lengths.size == 0:
            return
        ex = o[0] + d[:, 0] * lengths
        ey = o[1] + d[:, 1] * lengths
        self._ensure_extent(
            np.array([[min(ex.min(), o[0]), min(ey.min(), o[1])], [max(ex.max(), o[0]), max(ey.max(), o[1])]])
        )
        inv = 1.0 / self._res
        start = o * inv - np.array([self._ix0, self._iy0, self._iz0], dtype=np.float64)
        shape = (self._nx, self._ny, self._nz)
        if not all(0.0 <= start[a] < shape[a] for a in range(3)):
            log.warning(
                "mapper=voxel: scan origin %s lies outside the mapped volume; scan ignored", o.round(2)
            )
            return
        lv = lengths * inv
        lc = clip_lengths(start, d, lv, shape)
        ends = end_voxels(start, d, lc)
        sx, sy, sz = self._strides
        s0 = np.floor(start).astype(np.int64)
        start_key = int(s0[0]) * sx + int(s0[1]) * sy + int(s0[2]) * sz
        hit &= lc >= lv - 1e-9  # a return outside the volume marks nothing occupied
        end_vox = ends[hit]
        occ_keys = end_vox[:, 0] * sx + end_vox[:, 1] * sy + end_vox[:, 2] * sz
        kernel = _scan_kernel() if self.use_kernel else None
        if kernel is not None:
            self._update_compiled(kernel, start, d, lc, s0, ends, occ_keys, start_key)
        else:
            self._update_numpy(start, d, lc, s0, ends, occ_keys, start_key)
        self._cols.mark_visited(int(start[0]), int(start[1]))
        self._grid = None
        self.scans += 1

    def _update_compiled(self, kernel, start, d, lc, s0, ends, occ_keys, start_key) -> None:
        """The scan update in one compiled pass (see :mod:`.scan_kernel`); same map as :meth:`_update_numpy`."""
        crossings = int(np.abs(ends - s0[None, :]).sum()) + 1
        if self._free_buf.size < crossings:
            self._free_buf = np.empty(max(crossings, 2 * self._free_buf.size), dtype=np.int64)
        if self._mark.size != self._flat.size:
            self._mark = np.zeros(self._flat.size, dtype=np.uint8)
        zlo, zhi = self._watch_layers
        _, changed = kernel(
            self._flat, self._mark, self._cols.pending.reshape(-1), start.astype(np.float32),
            np.ascontiguousarray(d, dtype=np.float32), lc.astype(np.float32), s0, ends,
            np.asarray(self._strides, dtype=np.int64), occ_keys, start_key,
            self._miss, self._lmin, self._hit, self._lmax, self._thr, self._nz, zlo, zhi, self._free_buf,
        )  # fmt: skip
        if changed:
            self._cols.note_pending()

    def _update_numpy(self, start, d, lc, s0, ends, occ_keys, start_key) -> None:
        """The scan update with numpy: all crossings (duplicates included), then gather/update/scatter."""
        keys = traversed_keys(start, d, lc, self._strides, ends)
        flat = self._flat
        old_occ = flat.take(occ_keys)
        v = flat.take(keys)
        # Voxels whose state (unknown / free / occupied) the free update may change: the update
        # never raises a value (miss <= 0), so a voxel already free below both 0 and the threshold stays so.
        watch = np.flatnonzero(v >= self._watch_min) if self._watch_min is not None else None
        v += self._miss
        np.maximum(v, self._lmin, out=v)
        flat[keys] = v
        # The sensor's own voxel is free too (unless a return lies in it: then it is in occ_keys).
        flat[start_key] = max(flat[start_key] + self._miss, self._lmin)
        # Occupied wins: voxels hit in this scan get only the hit update.
        v = old_occ + self._hit
        np.minimum(v, self._lmax, out=v)
        v[v == 0] = np.float32(1e-6)  # 0 means "never observed"
        flat[occ_keys] = v

        if watch is not None and watch.size <= self.WATCH_LIMIT:
            # Only the columns of voxels that may have changed state are re-read.
            hit_changed = (old_occ == 0) | (self._occupied(old_occ) != self._occupied(v))
            cand = np.concatenate([keys[watch], occ_keys[hit_changed], [start_key]])
            z = cand % self._nz
            zlo, zhi = self._watch_layers
            self._cols.mark_columns(cand[(z >= zlo) & (z < zhi)] // self._nz)
        else:
            lo = np.minimum(ends[:, :2].min(axis=0), s0[:2])
            hi = np.maximum(ends[:, :2].max(axis=0), s0[:2]) + 1
            self._cols.mark_dirty(int(lo[1]), int(hi[1]), int(lo[0]), int(hi[0]))

    # -- queries ---------------------------------------------------------------------------------
    def query(self, points: np.ndarray) -> np.ndarray:
        """Voxel states at world points (N, 3): -1 unknown, 0 free, 1 occupied."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        idx = np.floor(p / self._res).astype(np.int64) - np.array([self._ix0, self._iy0, self._iz0])
        inside = np.all((idx >= 0) & (idx < np.array([self._nx, self._ny, self._nz])), axis=1)
        out = np.full(p.shape[0], -1, dtype=np.int8)
        v = self._L[idx[inside, 1], idx[inside, 0], idx[inside, 2]]
        out[inside] = np.where(v == 0, -1, np.where(self._occupied(v), 1, 0))
        return out

    def _any_occupied(self, v: np.ndarray) -> np.ndarray:
        """Whether any voxel along the last axis is occupied (one max-reduction when possible)."""
        if self._thr > 0:
            return v.max(axis=-1) >= self._thr
        if self._thr == 0:
            return v.max(axis=-1) > 0
        return self._occupied(v).any(axis=-1)

    def _occupied(self, v: np.ndarray) -> np.ndarray:
        # Never-observed voxels hold exactly 0, observed ones never do (see integrate).
        if self._thr > 0:
            return v >= self._thr
        if self._thr == 0:
            return v > 0
        return (v >= self._thr) & (v != 0)

    def traversability(self) -> Grid2D:
        """The inflated 2D floor view; the same object until the next :meth:`integrate`."""
        if self._grid is None:
            self._cols.refresh(self._read_columns, self._read_column_list)
            self._grid = self._cols.grid()
        return self._grid

    def _read_columns(self, y0: int, y1: int, x0: int, x1: int) -> tuple[np.ndarray, np.ndarray]:
        k0, k1, b0, b1 = self._bands
        cols = self._L[y0:y1, x0:x1]
        if b1 <= b0 or k1 <= k0:
            empty = np.zeros(cols.shape[:2], dtype=bool)
            return (empty if b1 <= b0 else self._any_occupied(cols[:, :, b0:b1])), (
                empty if k1 <= k0 else (cols[:, :, k0:k1] != 0).any(axis=2)
            )
        return self._any_occupied(cols[:, :, b0:b1]), (cols[:, :, k0:k1] != 0).any(axis=2)

    def _read_column_list(self, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(occupied, observed) of listed columns (local flat indices ``iy * nx + ix``)."""
        k0, k1, b0, b1 = self._bands
        lo, hi = self._watch_layers
        if hi <= lo:
            empty = np.zeros(cols.size, dtype=bool)
            return empty, empty.copy()
        v = self._flat[(cols * self._nz + lo)[:, None] + np.arange(hi - lo)[None, :]]
        occ = self._any_occupied(v[:, b0 - lo : b1 - lo]) if b1 > b0 else np.zeros(cols.size, dtype=bool)
        known = (v[:, k0 - lo : k1 - lo] != 0).any(axis=1) if k1 > k0 else np.zeros(cols.size, dtype=bool)
        return occ, known
