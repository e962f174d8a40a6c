"""Small 2D/3D geometry helpers: polygon rasterisation, triangulation and triangle meshes."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.path import Path as MplPath


def polygon_area(poly: np.ndarray) -> float:
    """Signed area (positive for counter-clockwise vertex order)."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def points_in_polygon(poly: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Boolean mask of points (N, 2) strictly inside the polygon."""
    return MplPath(poly).contains_points(pts)


def point_segment_distance(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of points (..., 2) to segment a-b."""
    ab = b - a
    denom = float(ab @ ab)
    t = np.clip(((pts - a) @ ab) / denom, 0.0, 1.0) if denom > 0 else np.zeros(pts.shape[:-1])
    proj = a + t[..., None] * ab
    return np.linalg.norm(pts - proj, axis=-1)


def triangulate_polygon(poly: np.ndarray) -> np.ndarray:
    """Ear-clipping triangulation of a simple counter-clockwise polygon; (T, 3) vertex indices."""
    idx = list(range(len(poly)))
    tris: list[tuple[int, int, int]] = []

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    guard = 0
    while len(idx) > 3 and guard < 10000:
        guard += 1
        n = len(idx)
        clipped = False
        for k in range(n):
            i0, i1, i2 = idx[(k - 1) % n], idx[k], idx[(k + 1) % n]
            a, b, c = poly[i0], poly[i1], poly[i2]
            if cross(a, b, c) <= 1e-12:  # reflex or degenerate corner
                continue
            inside = False
            for j in idx:
                if j in (i0, i1, i2):
                    continue
                p = poly[j]
                if cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0:
                    inside = True
                    break
            if not inside:
                tris.append((i0, i1, i2))
                idx.pop(k)
                clipped = True
                break
        if not clipped:  # numerically stuck: drop a collinear vertex
            idx.pop(0)
    if len(idx) == 3:
        tris.append(tuple(idx))
    return np.array(tris, dtype=np.int64).reshape(-1, 3)


def box_mesh(cx: float, cy: float, yaw: float, w: float, d: float, z0: float, z1: float):
    """Vertices (8, 3) and outward triangles (12, 3) of a yawed box."""
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[-w / 2, -d / 2], [w / 2, -d / 2], [w / 2, d / 2], [-w / 2, d / 2]])
    xy = local @ np.array([[c, s], [-s, c]]) + [cx, cy]
    v = np.vstack([np.column_stack([xy, np.full(4, z0)]), np.column_stack([xy, np.full(4, z1)])])
    t = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                  [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])
    return v, t


def cylinder_mesh(cx: float, cy: float, radius: float, z0: float, z1: float, n: int = 16):
    """Vertices and triangles of a closed vertical cylinder."""
    ang = np.linspace(0, 2 * math.pi, n, endpoint=False)
    ring = np.column_stack([cx + radius * np.cos(ang), cy + radius * np.sin(ang)])
    v = np.vstack([np.column_stack([ring, np.full(n, z0)]), np.column_stack([ring, np.full(n, z1)]),
                   [[cx, cy, z0], [cx, cy, z1]]])
    tris = []
    for i in range(n):
        j = (i + 1) % n
        tris += [[i, j, n + j], [i, n + j, n + i], [2 * n, j, i], [2 * n + 1, n + i, n + j]]
    return v, np.array(tris)


def wall_box(a: np.ndarray, b: np.ndarray, thickness: float, z0: float, z1: float):
    """Box mesh of a straight wall piece centred on segment a-b."""
    d = b - a
    length = float(np.linalg.norm(d))
    mid = (a + b) / 2
    return box_mesh(float(mid[0]), float(mid[1]), math.atan2(d[1], d[0]), length, thickness, z0, z1)


def footprint_mask(xy: np.ndarray, cx: float, cy: float, yaw: float, w: float, d: float, shape: str,
                   pad: float = 0.0) -> np.ndarray:
    """Points (..., 2) inside an object's footprint (box or cylinder), grown by ``pad``."""
    rel = xy - [cx, cy]
    if shape == "cylinder":
        return np.linalg.norm(rel, axis=-1) <= w / 2 + pad
    c, s = math.cos(yaw), math.sin(yaw)
    lx = rel[..., 0] * c + rel[..., 1] * s
    ly = -rel[..., 0] * s + rel[..., 1] * c
    return (np.abs(lx) <= w / 2 + pad) & (np.abs(ly) <= d / 2 + pad)


def footprint_distance(xy: np.ndarray, cx: float, cy: float, yaw: float, w: float, d: float,
                       shape: str) -> np.ndarray:
    """Horizontal distance of points (..., 2) to an object's footprint (0 inside)."""
    rel = np.asarray(xy, dtype=float) - [cx, cy]
    if shape == "cylinder":
        return np.maximum(np.linalg.norm(rel, axis=-1) - w / 2, 0.0)
    c, s = math.cos(yaw), math.sin(yaw)
    lx = rel[..., 0] * c + rel[..., 1] * s
    ly = -rel[..., 0] * s + rel[..., 1] * c
    dx = np.maximum(np.abs(lx) - w / 2, 0.0)
    dy = np.maximum(np.abs(ly) - d / 2, 0.0)
    return np.hypot(dx, dy)
