"""Volumetric gain by ray casting a lidar model against the map (GBPlanner's "ray model").

Shared by the ``gbplanner`` candidate generator (which marks frontier vertices by it) and the
``vefep`` selector (which scores paths by it); core, because plugin families never import each
other. Only the mapper's read-only :meth:`~cogexplore.core.interfaces.Mapper.query` is used.

From a viewpoint (a floor point lifted to the sensor height), rays leave on a regular
azimuth × elevation pattern spanning the lidar's field of view; each ray is sampled every
``step_m`` (with GBPlanner's non-uniform schedule, coarser farther out) up to the lidar's range and
stops at the first occupied sample. The unknown samples it passes are the view's unknown voxels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from cogexplore.core.interfaces import Mapper

UNKNOWN_STATE = -1
OCCUPIED_STATE = 1


@dataclass
class LidarGainConfig:
    """The lidar whose view defines a vertex's volumetric gain, as a plugin setting (defaults: the
    robot's own, read from ``env.lidar`` in the YAML); :meth:`model` makes the gain model."""

    # Range (m) of the gain rays.
    max_range_m: float = 20.0
    # Field of view below / above the horizon (degrees).
    fov_down_deg: float = 15.0
    fov_up_deg: float = 15.0
    # Sensor height above the floor (m).
    height_m: float = 0.7
    # Angular spacing (degrees) of the gain rays, horizontally and vertically.
    h_res_deg: float = 5.0
    v_res_deg: float = 5.0
    # Sampling step (m) along a gain ray.
    step_m: float = 0.2
    # The step grows with distance (GBPlanner's non-uniform ray cast).
    nonuniform: bool = True

    def model(self) -> LidarGainModel:
        return LidarGainModel(
            max_range_m=self.max_range_m, fov_down_deg=self.fov_down_deg, fov_up_deg=self.fov_up_deg,
            height_m=self.height_m, h_res_deg=self.h_res_deg, v_res_deg=self.v_res_deg,
            step_m=self.step_m, nonuniform=self.nonuniform,
        )


@dataclass(frozen=True)
class LidarGainModel:
    """The sensor a volumetric gain is computed for.

    ``max_range_m``, ``fov_down_deg``/``fov_up_deg`` and ``height_m`` should be the robot's own
    lidar's; ``h_res_deg``/``v_res_deg`` the angular spacing of the gain rays; ``step_m`` the
    sampling step along a ray; ``nonuniform``: the step grows by ``step_m`` every
    ``grow_every_m`` metres until ``grow_until_m``, as GBPlanner's non-uniform ray cast does.
    """

    max_range_m: float = 20.0
    fov_down_deg: float = 15.0
    fov_up_deg: float = 15.0
    height_m: float = 0.7
    h_res_deg: float = 5.0
    v_res_deg: float = 5.0
    step_m: float = 0.2
    nonuniform: bool = True
    grow_every_m: float = 4.0
    grow_until_m: float = 12.0

    def validate(self, where: str) -> None:
        """Raise ValueError naming ``where`` and the culprit field when the model is unusable."""
        for name in ("max_range_m", "h_res_deg", "v_res_deg", "step_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{where}: {name} must be > 0 (got {getattr(self, name)})")
        if self.fov_down_deg + self.fov_up_deg < 0:
            raise ValueError(f"{where}: fov_down_deg + fov_up_deg must be >= 0")

    def directions(self) -> np.ndarray:
        """(R, 3) unit ray directions: azimuth in [-180°, 180°), elevation in [-down, +up)
        (a one-row pattern at the horizon when the field is flat)."""
        az = np.deg2rad(np.arange(-180.0, 180.0 - 1e-9, self.h_res_deg))
        el = np.arange(-self.fov_down_deg, self.fov_up_deg - 1e-9, self.v_res_deg)
        if el.size == 0:
            el = np.array([0.0])
        el = np.deg2rad(el)
        a, e = np.meshgrid(az, el)
        return np.stack([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)], axis=-1).reshape(-1, 3)

    def distances(self) -> np.ndarray:
        """(S,) sample distances along a ray, from 0 up to ``max_range_m``."""
        out, step, size, last_grow = [], 0.0, self.step_m, 0.0
        while step <= self.max_range_m + 1e-9:
            if self.nonuniform and abs(last_grow - step) > self.grow_every_m and step <= self.grow_until_m:
                last_grow = step
                size += self.step_m
            out.append(step)
            step += size
        return np.asarray(out, dtype=float)

    @property
    def full_view_samples(self) -> float:
        """The normaliser of a view's unknown share: rays × range / step (all samples unknown on a
        uniform schedule)."""
        return self.directions().shape[0] * self.max_range_m / self.step_m


def unknown_samples(
    mapper: Mapper, floor_xyz: np.ndarray, model: LidarGainModel, chunk_points: int = 400_000
) -> np.ndarray:
    """(N,) number of unknown samples seen from each floor point (sensor at ``height_m`` above it).

    Rays are marched in blocks of samples, and a ray that has met an occupied sample is not
    queried further: the counts are exactly those of casting every sample (everything past a
    ray's first occupied sample is hidden anyway), at a fraction of the mapper queries.
    """
    p = np.asarray(floor_xyz, dtype=float).reshape(-1, 3)
    n = p.shape[0]
    if n == 0:
        return np.zeros(0)
    dirs = model.directions()
    dist = model.distances()
    eye = p.copy()
    eye[:, 2] += model.height_m
    out = np.zeros(n)
    # The (viewpoint, ray) pairs still open, marched together block by block.
    vi = np.repeat(np.arange(n), dirs.shape[0])
    ri = np.tile(np.arange(dirs.shape[0]), n)
    for s0, s1 in _sample_blocks(dist.size):
        if vi.size == 0:
            break
        length = s1 - s0
        hit = np.zeros(vi.size, dtype=bool)
        block = max(1, chunk_points // length)
        for c in range(0, vi.size, block):
            v, r = vi[c : c + block], ri[c : c + block]
            # Same arithmetic, in the same order, as casting every sample at once.
            pts = eye[v][:, None, :] + dirs[r][:, None, :] * dist[None, s0:s1, None]
            states = np.asarray(mapper.query(pts.reshape(-1, 3))).reshape(v.size, length)
            occ = states == OCCUPIED_STATE
            open_ = np.logical_and.accumulate(~occ, axis=1)  # before the ray's first occupied sample
            seen = np.count_nonzero((states == UNKNOWN_STATE) & open_, axis=1)
            out += np.bincount(v, weights=seen, minlength=n)
            hit[c : c + block] = occ.any(axis=1)
        vi, ri = vi[~hit], ri[~hit]
    return out


def _sample_blocks(s: int, first: int = 12) -> list[tuple[int, int]]:
    """Sample-index blocks of a ray march: short first (most rays indoors end at a near wall),
    doubling after."""
    out, start, size = [], 0, first
    while start < s:
        out.append((start, min(s, start + size)))
        start += size
        size *= 2
    return out


def cluster_representatives(xy: np.ndarray, radius: float, first: np.ndarray | None = None) -> np.ndarray:
    """GBPlanner's vertex clustering for the gain (rrg.cpp ``computeExplorationGain`` with
    ``cluster_vertices_for_gain``): take the next vertex without a gain (the ``first`` ones — its
    leaves — before the others), compute its gain, and give it to every vertex still without one
    within ``radius``. Returns (N,) the index of the vertex whose gain each vertex takes."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    n = xy.shape[0]
    rep = np.full(n, -1, dtype=np.int64)
    if n == 0:
        return rep
    lead = np.zeros(n, dtype=bool) if first is None else np.asarray(first, dtype=bool)
    order = np.concatenate([np.flatnonzero(lead), np.flatnonzero(~lead)])
    near = cKDTree(xy).query_ball_point(xy, r=radius)
    for v in order:
        if rep[v] >= 0:
            continue
        rep[v] = v
        for u in near[v]:
            if rep[u] < 0:
                rep[u] = v
    return rep


def is_frontier_view(unknown: np.ndarray, model: LidarGainModel, threshold: float) -> np.ndarray:
    """GBPlanner's frontier test: the unknown share of the full view is at least ``threshold``."""
    return np.asarray(unknown, dtype=float) / max(model.full_view_samples, 1e-9) >= threshold


def heading_deviation(path_xy: np.ndarray, heading: float, step_m: float = 0.2) -> float:
    """GBPlanner's S(σ, σe): dynamic-time-warping distance between the path σ (resampled every
    ``step_m``) and the straight segment σe of the same length from the path's start along
    ``heading``, divided by the squared path length. 0 for a straight path along ``heading``;
    inf for a path of zero length.
    """
    return float(heading_deviations([path_xy], heading, step_m)[0])


def heading_deviations(paths_xy: list[np.ndarray], heading: float, step_m: float = 0.2, batch: int = 64) -> np.ndarray:
    """:func:`heading_deviation` of many paths at once (one dynamic programme per batch of paths
    of similar length, swept by anti-diagonals)."""
    u = np.array([math.cos(heading), math.sin(heading)])
    seqs, totals = [], np.zeros(len(paths_xy))
    for k, path in enumerate(paths_xy):
        p = np.asarray(path, dtype=float)[:, :2]
        if p.shape[0] < 2:
            seqs.append(None)
            continue
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
        total = float(cum[-1])
        if total <= 1e-9:
            seqs.append(None)
            continue
        s = np.append(np.arange(0.0, total, step_m), total)
        a = np.stack([np.interp(s, cum, p[:, 0]), np.interp(s, cum, p[:, 1])], axis=1)
        b = p[0][None, :] + s[:, None] * u[None, :]
        seqs.append(np.linalg.norm(a[:, None, :] - b[None, :, :], axis=-1))
        totals[k] = total
    out = np.full(len(paths_xy), np.inf)
    live = sorted((k for k, c in enumerate(seqs) if c is not None), key=lambda k: seqs[k].shape[0])
    for g in range(0, len(live), batch):
        group = live[g : g + batch]
        out[group] = _dtw_batch([seqs[k] for k in group]) / totals[group] ** 2
    return out


def _dtw_batch(costs: list[np.ndarray]) -> np.ndarray:
    """DTW distances (sum of matched costs) for square cost matrices of possibly different sizes."""
    n = max(c.shape[0] for c in costs)
    cost = np.full((len(costs), n, n), np.inf)
    for k, c in enumerate(costs):
        cost[k, : c.shape[0], : c.shape[1]] = c
    acc = np.full((len(costs), n + 1, n + 1), np.inf)
    acc[:, 0, 0] = 0.0
    for d in range(2, 2 * n + 1):  # cells (i, j) with i + j = d depend on diagonals d-1 and d-2 only
        i = np.arange(max(1, d - n), min(n, d - 1) + 1)
        j = d - i
        best = np.minimum(np.minimum(acc[:, i - 1, j - 1], acc[:, i - 1, j]), acc[:, i, j - 1])
        acc[:, i, j] = cost[:, i - 1, j - 1] + best
    sizes = np.array([c.shape[0] for c in costs])
    return acc[np.arange(len(costs)), sizes, sizes]
