"""Analytic lidar over axis-aligned boxes: scans with exact ground truth for mapper tests and benchmarks.

A world is an (B, 6) array of boxes ``[xmin, ymin, zmin, xmax, ymax, zmax]``; rays are intersected
with every box by the slab method, vectorised over rays × boxes, so a 16 × 900 sweep over a few
hundred boxes takes milliseconds. Nothing here is used by an exploration run.
"""

from __future__ import annotations

import numpy as np

from cogexplore.core.types import LidarScan


def box(xmin: float, ymin: float, zmin: float, xmax: float, ymax: float, zmax: float) -> list[float]:
    return [xmin, ymin, zmin, xmax, ymax, zmax]


def room_world(
    width: float = 8.0, depth: float = 6.0, height: float = 2.7, wall: float = 0.15, ceiling: bool = True
) -> np.ndarray:
    """A closed rectangular room [0, width] × [0, depth] with floor (and ceiling) slabs."""
    boxes = [
        box(-1, -1, -0.2, width + 1, depth + 1, 0.0),  # floor
        box(-wall, -wall, 0, 0, depth + wall, height),
        box(width, -wall, 0, width + wall, depth + wall, height),
        box(0, -wall, 0, width, 0, height),
        box(0, depth, 0, width, depth + wall, height),
    ]
    if ceiling:
        boxes.append(box(-1, -1, height, width + 1, depth + 1, height + 0.2))
    return np.asarray(boxes, dtype=float)


def office_world(
    width: float = 52.0,
    depth: float = 30.0,
    room_width: float = 6.5,
    corridor: float = 3.0,
    door: float = 1.1,
    height: float = 2.7,
    wall: float = 0.15,
    furniture: bool = True,
    seed: int = 0,
) -> np.ndarray:
    """An office floor: a corridor along x with rooms on both sides, one door each, some furniture."""
    rng = np.random.default_rng(seed)
    boxes = [
        box(-1, -1, -0.2, width + 1, depth + 1, 0.0),
        box(-1, -1, height, width + 1, depth + 1, height + 0.2),
        box(-wall, -wall, 0, 0, depth + wall, height),
        box(width, -wall, 0, width + wall, depth + wall, height),
        box(0, -wall, 0, width, 0, height),
        box(0, depth, 0, width, depth + wall, height),
    ]
    y_lo = (depth - corridor) / 2.0  # corridor between y_lo and y_hi
    y_hi = y_lo + corridor
    xs = np.arange(0.0, width + 1e-9, room_width)
    for y0, y1, wall_y in ((0.0, y_lo, y_lo), (y_hi, depth, y_hi)):
        for i in range(len(xs) - 1):
            x0, x1 = xs[i], xs[i + 1]
            if i > 0:  # partition wall between rooms
                boxes.append(box(x0 - wall / 2, y0, 0, x0 + wall / 2, y1, height))
            d0 = x0 + (x1 - x0 - door) / 2.0
            boxes.append(box(x0, wall_y - wall / 2, 0, d0, wall_y + wall / 2, height))
            boxes.append(box(d0 + door, wall_y - wall / 2, 0, x1, wall_y + wall / 2, height))
            if furniture:
                for _ in range(2):
                    w, d = rng.uniform(0.6, 1.6, size=2)
                    cx = rng.uniform(x0 + 0.5 + w / 2, x1 - 0.5 - w / 2)
                    cy = rng.uniform(y0 + 0.6 + d / 2, y1 - 0.6 - d / 2)
                    h = rng.uniform(0.45, 1.2)
                    boxes.append(box(cx - w / 2, cy - d / 2, 0, cx + w / 2, cy + d / 2, h))
    if len(xs) and xs[-1] < width - 1e-6:  # close the last partial room column
        for y0, y1 in ((0.0, y_lo), (y_hi, depth)):
            boxes.append(box(xs[-1] - wall / 2, y0, 0, xs[-1] + wall / 2, y1, height))
    return np.asarray(boxes, dtype=float)


def lidar_directions(
    beams: int = 16, azimuths: int = 900, fov_deg: tuple[float, float] = (-15.0, 15.0)
) -> np.ndarray:
    """Unit directions (beams * azimuths, 3) of a spinning multi-beam lidar, beam-major."""
    el = np.deg2rad(np.linspace(fov_deg[0], fov_deg[1], beams))
    az = np.arange(azimuths) * (2 * np.pi / azimuths)
    e, a = np.meshgrid(el, az, indexing="ij")
    return np.stack([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)], axis=-1).reshape(-1, 3)


def cast(boxes: np.ndarray, origin: np.ndarray, directions: np.ndarray, max_range: float) -> np.ndarray:
    """Range to the first box hit along each ray, ``inf`` when nothing lies within ``max_range``."""
    o = np.asarray(origin, dtype=float)
    d = np.asarray(directions, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d  # (N, 3); inf for axis-parallel rays is handled by the slab formula
        lo = (boxes[None, :, :3] - o) * inv[:, None, :]
        hi = (boxes[None, :, 3:] - o) * inv[:, None, :]
    t0 = np.nanmax(np.minimum(lo, hi), axis=2)
    t1 = np.nanmin(np.maximum(lo, hi), axis=2)
    inside = t0 <= 0.0  # a ray starting inside a box hits at its exit... treat as a hit at 0
    t_hit = np.where(inside, 0.0, t0)
    valid = (t1 >= np.maximum(t0, 0.0)) & (t1 > 0.0)
    t_hit = np.where(valid, t_hit, np.inf)
    r = t_hit.min(axis=1)
    r[r > max_range] = np.inf
    return r


def scan(
    boxes: np.ndarray,
    origin: np.ndarray,
    beams: int = 16,
    azimuths: int = 900,
    fov_deg: tuple[float, float] = (-15.0, 15.0),
    max_range: float = 30.0,
    noise_m: float = 0.0,
    rng: np.random.Generator | None = None,
) -> LidarScan:
    """A simulated sweep from ``origin`` against ``boxes`` (optionally with Gaussian range noise)."""
    dirs = lidar_directions(beams, azimuths, fov_deg)
    ranges = cast(boxes, origin, dirs, max_range)
    if noise_m > 0:
        rng = rng or np.random.default_rng(0)
        finite = np.isfinite(ranges)
        ranges[finite] = np.maximum(0.0, ranges[finite] + rng.normal(0, noise_m, finite.sum()))
    return LidarScan(
        origin=np.asarray(origin, dtype=float),
        directions=dirs,
        ranges=ranges,
        max_range=max_range,
        shape=(beams, azimuths),
    )


def free_floor_mask(
    boxes: np.ndarray,
    bounds: tuple[float, float, float, float],
    resolution: float,
    z_band: tuple[float, float] = (0.05, 1.0),
) -> np.ndarray:
    """Ground-truth [iy, ix] mask of cells whose centre column is clear of boxes within ``z_band``."""
    x0, y0, x1, y1 = bounds
    xs = x0 + (np.arange(int(round((x1 - x0) / resolution))) + 0.5) * resolution
    ys = y0 + (np.arange(int(round((y1 - y0) / resolution))) + 0.5) * resolution
    X, Y = np.meshgrid(xs, ys)
    blocked = np.zeros(X.shape, dtype=bool)
    for b in boxes:
        if b[5] <= z_band[0] or b[2] >= z_band[1]:
            continue
        blocked |= (X >= b[0]) & (X <= b[3]) & (Y >= b[1]) & (Y <= b[4])
    return ~blocked
