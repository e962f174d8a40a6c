"""Shortest collision-free paths on a :class:`~cogexplore.core.grid.Grid2D`.

One Dijkstra from the robot (8-connected, run by scipy in C) yields a :class:`ShortestPathTree`
that answers distances and paths to any goal; the tree is cached per grid object, so the candidate
generator, the selector and the loop share one search per decision. Paths are shortened by
line-of-sight string pulling, so their length approximates the true (any-angle) shortest path.
Paths through unknown cells are allowed only with ``allow_unknown=True``.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from cogexplore.core.grid import FREE, OCCUPIED, Grid2D

_SQRT2 = math.sqrt(2.0)
# (dy, dx, cost in cells) for half of the 8-neighbourhood; the graph is undirected.
_STEPS = ((0, 1, 1.0), (1, 0, 1.0), (1, 1, _SQRT2), (1, -1, _SQRT2))


def traversable_mask(grid: Grid2D, allow_unknown: bool = False) -> np.ndarray:
    return grid.cells != OCCUPIED if allow_unknown else grid.cells == FREE


def _graph(mask: np.ndarray) -> tuple[coo_matrix, np.ndarray]:
    """Sparse adjacency over traversable cells; returns (graph, flat index of node -> cell)."""
    h, w = mask.shape
    node_of = np.full(h * w, -1, dtype=np.int64)
    cells = np.flatnonzero(mask.ravel())
    node_of[cells] = np.arange(cells.size)
    rows, cols, costs = [], [], []
    for dy, dx, cost in _STEPS:
        y0, y1 = 0, h - dy
        x0, x1 = max(0, -dx), w - max(0, dx)
        a = mask[y0:y1, x0:x1]
        b = mask[y0 + dy : y1 + dy, x0 + dx : x1 + dx]
        both = a & b
        if dy == 1 and dx != 0:  # no corner cutting past blocked cells
            both &= mask[y0 + dy : y1 + dy, x0:x1] & mask[y0:y1, x0 + dx : x1 + dx]
        ys, xs = np.nonzero(both)
        src = (ys + y0) * w + (xs + x0)
        dst = (ys + y0 + dy) * w + (xs + x0 + dx)
        rows.append(node_of[src])
        cols.append(node_of[dst])
        costs.append(np.full(src.size, cost))
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    g = coo_matrix((np.concatenate(costs), (r, c)), shape=(cells.size, cells.size))
    return g, cells


def nearest_cell(mask: np.ndarray, iy: int, ix: int, radius_cells: int) -> tuple[int, int] | None:
    """The True cell of ``mask`` nearest to (iy, ix) within a square window, or None."""
    h, w = mask.shape
    if 0 <= iy < h and 0 <= ix < w and mask[iy, ix]:
        return iy, ix
    y0, y1 = max(0, iy - radius_cells), min(h, iy + radius_cells + 1)
    x0, x1 = max(0, ix - radius_cells), min(w, ix + radius_cells + 1)
    if y0 >= y1 or x0 >= x1:
        return None
    ys, xs = np.nonzero(mask[y0:y1, x0:x1])
    if ys.size == 0:
        return None
    d2 = (ys + y0 - iy) ** 2 + (xs + x0 - ix) ** 2
    k = int(np.argmin(d2))
    if d2[k] > radius_cells**2:
        return None
    return int(ys[k] + y0), int(xs[k] + x0)


def line_of_sight(mask: np.ndarray, a: tuple[int, int], b: tuple[int, int]) -> bool:
    """True if every cell the segment a→b (cell indices) passes through is traversable.

    Samples at a quarter cell, which catches the corner cells a diagonal line clips.
    """
    (ay, ax), (by, bx) = a, b
    n = int(max(abs(by - ay), abs(bx - ax)) * 4) + 1
    ys = np.rint(np.linspace(ay, by, n + 1)).astype(np.int64)
    xs = np.rint(np.linspace(ax, bx, n + 1)).astype(np.int64)
    return bool(mask[ys, xs].all())


def _string_pull(mask: np.ndarray, cells: list[tuple[int, int]]) -> list[tuple[int, int]]:
    if len(cells) <= 2:
        return cells
    out = [cells[0]]
    i = 0
    while i < len(cells) - 1:
        # A far cell visible from cells[i]: halve the gap while it is large, then step back.
        j = len(cells) - 1
        while j > i + 1 and not line_of_sight(mask, cells[i], cells[j]):
            j = i + 1 + (j - i - 1) // 2 if j - i > 8 else j - 1
        out.append(cells[j])
        i = j
    return out


def path_length(points: np.ndarray) -> float:
    """Length of a polyline (K, 2 or 3)."""
    p = np.asarray(points, dtype=float)
    if p.shape[0] < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


@dataclass(eq=False)
class ShortestPathTree:
    """Single-source shortest paths from one start cell over a grid."""

    grid: Grid2D
    mask: np.ndarray
    start: tuple[int, int] | None
    distance: np.ndarray  # (H, W) metres, inf where unreachable
    _pred: np.ndarray
    _cells: np.ndarray

    def goal_cell(self, goal_xy: np.ndarray, snap_radius_m: float = 0.0) -> tuple[int, int] | None:
        """The reachable cell nearest to ``goal_xy`` within ``snap_radius_m`` (None if none)."""
        iy, ix = self.grid.world_to_index(np.asarray(goal_xy, dtype=float)[:2])
        radius = int(math.ceil(snap_radius_m / self.grid.resolution))
        return nearest_cell(np.isfinite(self.distance), int(iy), int(ix), radius)

    def distance_to(self, goal_xy: np.ndarray, snap_radius_m: float = 0.0) -> float:
        """Grid path distance (before smoothing) to the goal, inf if unreachable."""
        cell = self.goal_cell(goal_xy, snap_radius_m)
        return float(self.distance[cell]) if cell is not None else math.inf

    def path_to(self, goal_xy: np.ndarray, snap_radius_m: float = 0.0, smooth: bool = True) -> np.ndarray | None:
        """World xy waypoints (K, 2) from the start to the (snapped) goal, or None."""
        if self.start is None:
            return None
        cell = self.goal_cell(goal_xy, snap_radius_m)
        if cell is None:
            return None
        w = self.grid.shape[1]
        flat = cell[0] * w + cell[1]
        node = int(np.searchsorted(self._cells, flat))
        chain = []
        while node >= 0:
            c = int(self._cells[node])
            chain.append((c // w, c % w))
            node = int(self._pred[node])
        chain.reverse()
        if smooth:
            chain = _string_pull(self.mask, chain)
        ys = np.array([c[0] for c in chain])
        xs = np.array([c[1] for c in chain])
        return self.grid.index_to_world(ys, xs)


_cache: "weakref.WeakKeyDictionary[Grid2D, dict]" = weakref.WeakKeyDictionary()


def shortest_path_tree(
    grid: Grid2D, start_xy: np.ndarray, allow_unknown: bool = False, snap_radius_m: float = 1.0
) -> ShortestPathTree:
    """Dijkstra from the traversable cell nearest ``start_xy`` (cached per grid object)."""
    mask = traversable_mask(grid, allow_unknown)
    iy, ix = grid.world_to_index(np.asarray(start_xy, dtype=float)[:2])
    start = nearest_cell(mask, int(iy), int(ix), int(math.ceil(snap_radius_m / grid.resolution)))
    key = (start, allow_unknown)
    per_grid = _cache.setdefault(grid, {})
    if key in per_grid:
        return per_grid[key]
    distance = np.full(grid.shape, np.inf)
    if start is None:
        tree = ShortestPathTree(grid, mask, None, distance, np.empty(0, np.int64), np.empty(0, np.int64))
    else:
        graph, cells = _graph(mask)
        src = int(np.searchsorted(cells, start[0] * grid.shape[1] + start[1]))
        dist, pred = dijkstra(graph, directed=False, indices=src, return_predecessors=True)
        distance.ravel()[cells] = dist * grid.resolution
        tree = ShortestPathTree(grid, mask, start, distance, pred.astype(np.int64), cells)
    per_grid[key] = tree
    return tree


def distance_field(grid: Grid2D, start_xy: np.ndarray, allow_unknown: bool = False) -> np.ndarray:
    """(H, W) path distance in metres from ``start_xy``; inf where unreachable."""
    return shortest_path_tree(grid, start_xy, allow_unknown).distance


def plan_path(
    grid: Grid2D,
    start_xy: np.ndarray,
    goal_xy: np.ndarray,
    allow_unknown: bool = False,
    snap_radius_m: float = 1.5,
) -> np.ndarray | None:
    """Shortest collision-free xy path (K, 2), ending at the reachable cell nearest the goal."""
    return shortest_path_tree(grid, start_xy, allow_unknown).path_to(goal_xy, snap_radius_m)
