"""Pieces shared by the candidate generators: reachability, frontier clusters, block sampling,
object snapping and the final numbered list.

All of them work on the mapper's :class:`~cogexplore.core.grid.Grid2D` and one shortest-path tree
from the robot (:func:`cogexplore.core.planning.shortest_path_tree`, cached per grid, so the loop's
path planning afterwards reuses it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from cogexplore.core.grid import FREE, UNKNOWN, Grid2D
from cogexplore.core.planning import ShortestPathTree, shortest_path_tree
from cogexplore.core.types import Candidate, CandidateKind, ObjectPoint, Pose

_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass
class Point:
    """A candidate before numbering: world xyz plus what the list shows about it."""

    kind: CandidateKind
    xyz: tuple[float, float, float]
    distance: float
    path_length: float | None
    label: str | None = None
    confidence: float | None = None
    new: bool = False


def reachability(grid: Grid2D, pose: Pose) -> tuple[ShortestPathTree, np.ndarray]:
    """The shortest-path tree from the robot and the mask of reachable cells."""
    tree = shortest_path_tree(grid, pose.xy)
    return tree, tree.reachable()


def frontier_mask(grid: Grid2D, reachable: np.ndarray) -> np.ndarray:
    """Reachable free cells with an UNKNOWN 4-neighbour (Yamauchi's frontier cells)."""
    unknown = grid.cells == UNKNOWN
    near = np.zeros_like(unknown)
    near[1:, :] |= unknown[:-1, :]
    near[:-1, :] |= unknown[1:, :]
    near[:, 1:] |= unknown[:, :-1]
    near[:, :-1] |= unknown[:, 1:]
    return near & reachable & (grid.cells == FREE)


def frontier_points(
    grid: Grid2D, reachable: np.ndarray, min_cells: int, split_m: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """One cell per frontier cluster (8-connected), the cluster cell nearest the cluster's centroid.

    Clusters smaller than ``min_cells`` are noise (gaps between lidar returns) and dropped. With
    ``split_m`` > 0 a long cluster is cut into pieces no larger than a ``split_m`` square.
    Returns (iy, ix) arrays of the chosen cells and the cluster sizes.
    """
    mask = frontier_mask(grid, reachable)
    # The (sparse) frontier cells in row-major order; flatnonzero of the whole contiguous mask is
    # much faster than nonzero of a window of it.
    ys, xs = np.divmod(np.flatnonzero(mask), mask.shape[1])
    if ys.size == 0:
        return np.empty((2, 0), np.int64), np.empty(0, np.int64)
    y0, x0 = int(ys[0]), int(xs.min())
    labels, n = ndimage.label(mask[y0 : int(ys[-1]) + 1, x0 : int(xs.max()) + 1], structure=_EIGHT)
    lab = labels[ys - y0, xs - x0].astype(np.int64)
    if split_m > 0:
        b = max(1, int(round(split_m / grid.resolution)))
        bw = (grid.shape[1] + b - 1) // b
        piece = (ys // b) * bw + (xs // b)
        lab = lab * ((grid.shape[0] + b - 1) // b * bw) + piece
    uniq, group, sizes = np.unique(lab, return_inverse=True, return_counts=True)
    cy = np.bincount(group, weights=ys) / sizes
    cx = np.bincount(group, weights=xs) / sizes
    d2 = (ys - cy[group]) ** 2 + (xs - cx[group]) ** 2
    order = np.lexsort((xs, ys, d2, group))  # nearest to the centroid first, ties by cell
    first = order[np.r_[True, group[order][1:] != group[order][:-1]]]
    keep = sizes[group[first]] >= min_cells
    first = first[keep]
    return np.stack([ys[first], xs[first]]), sizes[group[first]]


def block_points(
    reachable: np.ndarray,
    block: int,
    offset: tuple[int, int] = (0, 0),
    window: tuple[int, int, int, int] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One reachable cell per ``block`` × ``block`` tile: the one nearest the tile centre.

    A lattice over the mapped free space, computed with reshapes (no per-tile loop). Tiles are
    aligned to global cell indices (``offset`` = global (iy, ix) of the grid's cell (0, 0)), so the
    same cell is chosen in every call while the map around it is unchanged, even when the grid
    grows. ``window`` (y0, y1, x0, x1) restricts the lattice to part of the grid.
    """
    h, w = reachable.shape
    y0, y1, x0, x1 = window if window is not None else (0, h, 0, w)
    y0, x0, y1, x1 = max(0, y0), max(0, x0), min(h, y1), min(w, x1)
    if y1 <= y0 or x1 <= x0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    oy, ox = offset
    ya = ((y0 + oy) // block) * block - oy  # tile-aligned start, may lie before the grid
    xa = ((x0 + ox) // block) * block - ox
    ny, nx = -(-(y1 - ya) // block), -(-(x1 - xa) // block)
    tile = np.zeros((ny * block, nx * block), dtype=bool)
    tile[y0 - ya : y1 - ya, x0 - xa : x1 - xa] = reachable[y0:y1, x0:x1]
    order = _centre_order(block)
    # (block², ny, nx): the tiles' cells in centre-first order, gathered in one go.
    ranked = tile.reshape(ny, block, nx, block)[:, order // block, :, order % block]
    has = ranked.any(axis=0)
    pick = order[np.argmax(ranked, axis=0)]  # first reachable cell in centre-first order
    ty, tx = np.nonzero(has)
    p = pick[ty, tx]
    return ya + ty * block + p // block, xa + tx * block + p % block


_ORDERS: dict[int, np.ndarray] = {}


def _centre_order(block: int) -> np.ndarray:
    if block not in _ORDERS:
        yy, xx = np.mgrid[0:block, 0:block]
        c = (block - 1) / 2.0
        d2 = ((yy - c) ** 2 + (xx - c) ** 2).ravel()
        _ORDERS[block] = np.lexsort((np.arange(block * block), d2))
    return _ORDERS[block]


def object_points(
    objects: list[ObjectPoint], pose: Pose, tree: ShortestPathTree, snap_radius_m: float, with_path: bool
) -> list[Point]:
    """Object tracks the robot can get to within ``snap_radius_m``; xyz stays the track centroid."""
    out = []
    for obj in objects:
        xyz = np.asarray(obj.xyz, dtype=float).reshape(-1)
        if xyz.size < 3 or not np.isfinite(xyz[:3]).all():
            continue
        cell = tree.goal_cell(xyz[:2], snap_radius_m)
        if cell is None:
            continue
        out.append(
            Point(
                CandidateKind.OBJECT,
                (float(xyz[0]), float(xyz[1]), float(xyz[2])),
                pose.distance_to(xyz[:3]),
                float(tree.distance[cell]) if with_path else None,
                label=obj.label,
                confidence=float(obj.confidence),
            )
        )
    return out


def floor_points(
    kind: CandidateKind,
    iy: np.ndarray,
    ix: np.ndarray,
    grid: Grid2D,
    pose: Pose,
    distance: np.ndarray,
    with_path: bool,
    new: np.ndarray | None = None,
) -> list[Point]:
    """Points on the floor (z = 0) at cell centres."""
    xy = grid.index_to_world(iy, ix).reshape(-1, 2)
    # Pose.distance_to for every point at once: the same differences and the same dot product
    # per point (np.linalg.norm of a vector is sqrt(x.dot(x))), without its per-call overhead.
    diff = np.empty((xy.shape[0], 3))
    diff[:, 0] = pose.x - xy[:, 0]
    diff[:, 1] = pose.y - xy[:, 1]
    diff[:, 2] = pose.z - 0.0
    out = []
    for k in range(xy.shape[0]):
        xyz = (float(xy[k, 0]), float(xy[k, 1]), 0.0)
        row = diff[k]
        out.append(
            Point(
                kind,
                xyz,
                math.sqrt(row.dot(row)),
                float(distance[iy[k], ix[k]]) if with_path else None,
                new=bool(new[k]) if new is not None else False,
            )
        )
    return out


def by_distance(points: list[Point]) -> list[Point]:
    return sorted(points, key=lambda p: (p.distance, p.xyz))


def number(points: list[Point]) -> list[Candidate]:
    """The final list, numbered from 1 in the given order."""
    return [
        Candidate(
            i + 1,
            p.kind,
            p.xyz,
            label=p.label,
            confidence=p.confidence,
            new=p.new,
            distance=float(p.distance),
            path_length=p.path_length,
        )
        for i, p in enumerate(points)
    ]


def cap_objects(points: list[Point], limit: int) -> list[Point]:
    """The ``limit`` most confident object points, listed nearest first."""
    ranked = sorted(points, key=lambda p: (-(p.confidence or 0.0), p.distance, p.xyz))[: max(0, limit)]
    return by_distance(ranked)
