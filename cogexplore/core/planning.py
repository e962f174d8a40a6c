"""Shortest collision-free paths on a :class:`~cogexplore.core.grid.Grid2D`.

One Dijkstra from the robot (8-connected, run by scipy in C) yields a :class:`ShortestPathTree`
that answers distances and paths to any goal; the tree is cached per grid object, so the candidate
generator, the selector and the loop share one search per decision. Paths are shortened by
line-of-sight string pulling, so their length approximates the true (any-angle) shortest path.
Paths through unknown cells are allowed only with ``allow_unknown=True``.

Large grids (a building mapped at 0.1 m) are searched coarse-to-fine: Dijkstra over 2 × 2 blocks
gives reachability (exact) and distances (to about a block), and a path is refined on the cells
inside a corridor around the coarse path (:class:`CoarseShortestPathTree`). A start that snaps
into a pocket of a few cells (cut off by inflation) moves to a larger piece of floor nearby.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from cogexplore.core.grid import FREE, OCCUPIED, Grid2D

_SQRT2 = math.sqrt(2.0)
# (dy, dx, cost in cells) for half of the 8-neighbourhood; the graph is undirected.
_STEPS = ((0, 1, 1.0), (1, 0, 1.0), (1, 1, _SQRT2), (1, -1, _SQRT2))
# The full 8-neighbourhood, for the directed adjacency.
_STEPS8 = _STEPS + tuple((-dy, -dx, c) for dy, dx, c in _STEPS)


def traversable_mask(grid: Grid2D, allow_unknown: bool = False) -> np.ndarray:
    return grid.cells != OCCUPIED if allow_unknown else grid.cells == FREE


def _graph(mask: np.ndarray) -> tuple[csr_matrix, np.ndarray]:
    """Directed CSR adjacency (both directions stored) over traversable cells.

    Returns (graph, flat index of node -> cell). Built row by row in node order with one gather
    per neighbour direction, so no COO sort is needed, and searched with ``directed=True`` so
    scipy does not symmetrise it again.
    """
    h, w = mask.shape
    W = w + 2
    padded = np.zeros((h + 2, W), dtype=bool)
    padded[1:-1, 1:-1] = mask
    pflat = padded.ravel()
    cells = np.flatnonzero(mask.ravel())
    n = cells.size
    node_of = np.full(padded.size, -1, dtype=np.int32)
    pcell = (cells // w + 1) * W + (cells % w + 1)
    node_of[pcell] = np.arange(n, dtype=np.int32)
    nbr = np.empty((n, 8), dtype=np.int32)
    ok = np.empty((n, 8), dtype=bool)
    cost = np.empty(8, dtype=np.float64)
    for k, (dy, dx, c) in enumerate(_STEPS8):
        nb = pcell + (dy * W + dx)
        nbr[:, k] = node_of[nb]
        good = pflat[nb]
        if dy and dx:  # no corner cutting past blocked cells
            good &= pflat[pcell + dy * W] & pflat[pcell + dx]
        ok[:, k] = good
        cost[k] = c
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(ok.sum(axis=1), out=indptr[1:])
    data = np.broadcast_to(cost, (n, 8))[ok]
    g = csr_matrix((data, nbr[ok], indptr), shape=(n, n))
    return g, cells


def _shift(a: np.ndarray, dy: int, dx: int) -> np.ndarray:
    """``out[y, x] = a[y - dy, x - dx]``, False where that falls outside."""
    h, w = a.shape
    out = np.zeros_like(a)
    out[max(dy, 0) : h + min(dy, 0), max(dx, 0) : w + min(dx, 0)] = a[max(-dy, 0) : h + min(-dy, 0), max(-dx, 0) : w + min(-dx, 0)]
    return out


def _coarse_graph(reach: np.ndarray, f: int) -> tuple[csr_matrix, np.ndarray, tuple[int, int]]:
    """The quotient graph of ``reach`` over f × f blocks.

    A block is a node if it holds a traversable cell; two side-by-side blocks are joined when a
    traversable cell of one touches one of the other across their common edge (so coarse
    connectivity is exactly fine connectivity, as long as a block never holds two pieces that
    are apart); diagonal neighbours are joined when all four blocks around the corner are.
    Edge costs are in fine cells. Returns (graph, flat block index of node, (Hc, Wc)).
    """
    h, w = reach.shape
    hc, wc = -(-h // f), -(-w // f)
    r = np.zeros((hc * f, wc * f), dtype=bool)
    r[:h, :w] = reach
    # Strided ORs instead of reshape(...).any(): several times faster on large grids.
    node = np.zeros((hc, wc), dtype=bool)
    for i in range(f):
        for j in range(f):
            node |= r[i::f, j::f]
    eh = np.zeros((hc, wc), dtype=bool)  # block (y, x) -> (y, x + 1)
    cross = r[:, f - 1 : -1 : f] & r[:, f::f]
    for i in range(f):
        eh[:, :-1] |= cross[i::f]
    ev = np.zeros((hc, wc), dtype=bool)  # block (y, x) -> (y + 1, x)
    cross = r[f - 1 : -1 : f, :] & r[f::f, :]
    for j in range(f):
        ev[:-1, :] |= cross[:, j::f]
    sq = np.zeros((hc, wc), dtype=bool)  # the 2 × 2 blocks from (y, x) are fully joined
    sq[:-1, :-1] = eh[:-1, :-1] & eh[1:, :-1] & ev[:-1, :-1] & ev[:-1, 1:]
    cells = np.flatnonzero(node.ravel())
    n = cells.size
    node_of = np.full(hc * wc, -1, dtype=np.int32)
    node_of[cells] = np.arange(n, dtype=np.int32)
    d = math.sqrt(2.0) * f
    # (dy, dx, cost, edge validity from each block towards that neighbour)
    dirs = (
        (0, 1, f, eh), (0, -1, f, _shift(eh, 0, 1)), (1, 0, f, ev), (-1, 0, f, _shift(ev, 1, 0)),
        (1, 1, d, sq), (-1, -1, d, _shift(sq, 1, 1)), (1, -1, d, _shift(sq, 0, 1)), (-1, 1, d, _shift(sq, 1, 0)),
    )
    # Node-major edge list (per node, directions in the order above), as CSR needs: one (n, 8)
    # mask selects the valid entries of the (n, 8) neighbour and cost tables.
    table = np.empty((hc * wc, 8), dtype=bool)  # edge validity per block and direction
    nbr = np.empty((n, 8), dtype=np.int32)
    cost = np.empty(8, dtype=np.float64)
    for k, (dy, dx, c, valid) in enumerate(dirs):
        table[:, k] = valid.ravel()
        cost[k] = c
        if k == 0:  # the right-hand block, when joined, is the next node in row-major order
            nbr[:, k] = np.arange(1, n + 1, dtype=np.int32)
        elif k == 1:
            nbr[:, k] = np.arange(-1, n - 1, dtype=np.int32)
        else:  # invalid directions may point outside the raster: clip, they are masked out anyway
            nbr[:, k] = node_of.take(cells + (dy * wc + dx), mode="clip")
    ok = table.view(np.uint64).ravel()[cells].view(bool).reshape(n, 8)
    indices = nbr[ok]
    # Per node: its valid side moves (cost f) come first, then its diagonal ones (cost f√2).
    counts = np.bitwise_count(ok.view(np.uint32)).ravel()  # (side, diagonal) per node
    data = np.repeat(np.tile(cost[[0, 4]], n), counts)
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(counts[0::2] + counts[1::2], out=indptr[1:])
    g = csr_matrix((data, indices, indptr), shape=(n, n))
    return g, cells, (hc, wc)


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


def string_pull(mask: np.ndarray, cells: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """Drop cells of a cell chain that a straight, traversable segment can skip."""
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
    start: tuple[int, int] | None  # the source cell (one of them, for a multi-source tree)
    distance: np.ndarray  # (H, W) metres, inf where unreachable
    _pred: np.ndarray
    _cells: np.ndarray

    def reachable(self) -> np.ndarray:
        """(H, W) bool: cells with a path from the source (``isfinite(distance)``)."""
        return np.isfinite(self.distance)

    def goal_cell(self, goal_xy: np.ndarray, snap_radius_m: float = 0.0) -> tuple[int, int] | None:
        """The reachable cell nearest to ``goal_xy`` within ``snap_radius_m`` (None if none)."""
        iy, ix = self.grid.world_to_index(np.asarray(goal_xy, dtype=float)[:2])
        radius = int(math.ceil(snap_radius_m / self.grid.resolution))
        iy, ix = int(iy), int(ix)
        h, w = self.grid.shape
        y0, x0 = max(0, iy - radius), max(0, ix - radius)
        y1, x1 = min(h, iy + radius + 1), min(w, ix + radius + 1)
        if y0 >= y1 or x0 >= x1:
            return None
        # Only the window around the goal is tested (not the whole grid) to keep repeated calls cheap.
        cell = nearest_cell(np.isfinite(self.distance[y0:y1, x0:x1]), iy - y0, ix - x0, radius)
        return None if cell is None else (cell[0] + y0, cell[1] + x0)

    def distance_to(self, goal_xy: np.ndarray, snap_radius_m: float = 0.0) -> float:
        """Grid path distance (before smoothing) to the goal, inf if unreachable."""
        cell = self.goal_cell(goal_xy, snap_radius_m)
        return float(self.distance[cell]) if cell is not None else math.inf

    def _chain(self, cell: tuple[int, int]) -> list[tuple[int, int]]:
        """Cells from ``cell`` back to the source it is closest to."""
        w = self.grid.shape[1]
        node = int(np.searchsorted(self._cells, cell[0] * w + cell[1]))
        chain = []
        while node >= 0:
            c = int(self._cells[node])
            chain.append((c // w, c % w))
            node = int(self._pred[node])
        return chain

    def _to_world(self, chain: list[tuple[int, int]], smooth: bool) -> np.ndarray:
        if smooth:
            chain = string_pull(self.mask, chain)
        ys = np.array([c[0] for c in chain])
        xs = np.array([c[1] for c in chain])
        return self.grid.index_to_world(ys, xs)

    def path_to(self, goal_xy: np.ndarray, snap_radius_m: float = 0.0, smooth: bool = True) -> np.ndarray | None:
        """World xy waypoints (K, 2) from the source to the (snapped) goal, or None."""
        cell = self.goal_cell(goal_xy, snap_radius_m)
        if self.start is None or cell is None:
            return None
        return self._to_world(self._chain(cell)[::-1], smooth)

    def path_from(self, xy: np.ndarray, snap_radius_m: float = 0.0, smooth: bool = True) -> np.ndarray | None:
        """World xy waypoints (K, 2) from ``xy`` (snapped) to the nearest source, or None."""
        cell = self.goal_cell(xy, snap_radius_m)
        if self.start is None or cell is None:
            return None
        return self._to_world(self._chain(cell), smooth)


#: Grids with more traversable cells than this are searched coarse-to-fine (see
#: :class:`CoarseShortestPathTree`); smaller ones get one exact Dijkstra.
COARSE_MIN_CELLS = 20_000
#: Block size (in cells) of the coarse search.
COARSE_FACTOR = 2
#: A start whose reachable floor has fewer cells than this is a pocket (see shortest_path_tree).
POCKET_CELLS = 50
#: After this many path requests on one coarse tree, the exact tree is built once and used.
EXACT_AFTER_PATHS = 3


@dataclass(eq=False)
class CoarseShortestPathTree(ShortestPathTree):
    """Shortest paths for large grids: Dijkstra over 2 × 2 blocks, paths refined on the cells.

    Reachability is exact (the start's 4-connected component of traversable cells, which is what
    the 8-connected no-corner-cutting moves reach). ``distance`` is the coarse path length of the
    cell's block, within about a block diagonal of the exact grid distance. A path is the exact
    shortest path inside a corridor one block around the coarse path; if the corridor holds none
    (a block straddling two pieces of free space), or after a few path requests (a selector
    scoring many candidates), the exact tree over all cells answers instead.
    """

    _factor: int = COARSE_FACTOR
    _origin: tuple[int, int] = (0, 0)  # cell of the first block's corner
    _cpred: np.ndarray | None = None
    _cshape: tuple[int, int] = (0, 0)
    _node_of_block: np.ndarray | None = None
    _block_cells: np.ndarray | None = None
    _paths: int = 0
    _exact: ShortestPathTree | None = None
    _reached: int = 0  # number of reachable cells
    _reach: np.ndarray | None = None  # the reachable cells inside the window at _origin

    def reachable(self) -> np.ndarray:
        # The start's component, known from the search: cheaper than isfinite over the grid.
        out = np.zeros(self.grid.shape, dtype=bool)
        if self._reach is not None:
            y0, x0 = self._origin
            out[y0 : y0 + self._reach.shape[0], x0 : x0 + self._reach.shape[1]] = self._reach
        return out

    def _exact_tree(self) -> ShortestPathTree:
        if self._exact is None:
            self._exact = _exact_tree(self.grid, self.mask, self.start)
        return self._exact

    def path_to(self, goal_xy: np.ndarray, snap_radius_m: float = 0.0, smooth: bool = True) -> np.ndarray | None:
        if self.start is None:
            return None
        cell = self.goal_cell(goal_xy, snap_radius_m)
        if cell is None:
            return None
        self._paths += 1
        if self._exact is not None or self._paths > EXACT_AFTER_PATHS:
            return self._exact_tree().path_to(goal_xy, snap_radius_m, smooth)
        chain = self._corridor_path(cell)
        if chain is None:
            return self._exact_tree().path_to(goal_xy, snap_radius_m, smooth)
        return self._to_world(chain, smooth)

    def path_from(self, xy: np.ndarray, snap_radius_m: float = 0.0, smooth: bool = True) -> np.ndarray | None:
        path = self.path_to(xy, snap_radius_m, smooth)
        return None if path is None else path[::-1].copy()

    def _corridor_path(self, goal: tuple[int, int]) -> list[tuple[int, int]] | None:
        f = self._factor
        hc, wc = self._cshape
        oy, ox = self._origin
        node = int(self._node_of_block[((goal[0] - oy) // f) * wc + (goal[1] - ox) // f])
        blocks = []
        while node >= 0:
            blocks.append(int(self._block_cells[node]))
            node = int(self._cpred[node])
        # Blocks in grid-aligned block coordinates (the first block starts at cell (oy, ox)).
        by, bx = np.array(blocks) // wc + oy // f, np.array(blocks) % wc + ox // f
        y0, y1 = max(0, (by.min() - 1) * f), min(self.grid.shape[0], (by.max() + 2) * f)
        x0, x1 = max(0, (bx.min() - 1) * f), min(self.grid.shape[1], (bx.max() + 2) * f)
        corridor = np.zeros((-(-(y1 - y0) // f) + 2, -(-(x1 - x0) // f) + 2), dtype=bool)
        corridor[by - y0 // f, bx - x0 // f] = True
        corridor = ndimage.binary_dilation(corridor, structure=np.ones((3, 3), dtype=bool))
        fine = np.repeat(np.repeat(corridor, f, axis=0), f, axis=1)[: y1 - y0, : x1 - x0]
        sub = fine & self.mask[y0:y1, x0:x1] & np.isfinite(self.distance[y0:y1, x0:x1])
        sy, sx = self.start[0] - y0, self.start[1] - x0
        gy, gx = goal[0] - y0, goal[1] - x0
        if not (sub[sy, sx] and sub[gy, gx]):
            return None
        graph, cells = _graph(sub)
        w = x1 - x0
        src = int(np.searchsorted(cells, sy * w + sx))
        dst = int(np.searchsorted(cells, gy * w + gx))
        _, pred = dijkstra(graph, directed=True, indices=src, return_predecessors=True)
        if dst != src and pred[dst] < 0:
            return None
        chain = []
        n = dst
        while n >= 0:
            c = int(cells[n])
            chain.append((c // w + y0, c % w + x0))
            n = int(pred[n])
        chain.reverse()
        return chain


def _reached_cells(tree: ShortestPathTree) -> int:
    if tree.start is None:
        return 0
    if isinstance(tree, CoarseShortestPathTree):
        return tree._reached
    return int(tree._cells.size - np.count_nonzero(np.isinf(tree.distance.ravel()[tree._cells])))


def _exact_tree(grid: Grid2D, mask: np.ndarray, start: tuple[int, int] | None) -> ShortestPathTree:
    distance = np.full(grid.shape, np.inf)
    if start is None:
        return ShortestPathTree(grid, mask, None, distance, np.empty(0, np.int64), np.empty(0, np.int64))
    graph, cells = _graph(mask)
    src = int(np.searchsorted(cells, start[0] * grid.shape[1] + start[1]))
    dist, pred = dijkstra(graph, directed=True, indices=src, return_predecessors=True)
    distance.ravel()[cells] = dist * grid.resolution
    return ShortestPathTree(grid, mask, start, distance, pred.astype(np.int64), cells)


def _coarse_tree(grid: Grid2D, mask: np.ndarray, start: tuple[int, int]) -> ShortestPathTree:
    f = COARSE_FACTOR
    # Work inside the bounding box of the traversable cells, aligned to the block size.
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    y0, x0 = (rows[0] // f) * f, (cols[0] // f) * f
    y1, x1 = rows[-1] + 1, cols[-1] + 1
    sub = mask[y0:y1, x0:x1]
    labels, _ = ndimage.label(sub)
    reach = labels == labels[start[0] - y0, start[1] - x0]
    graph, blocks, (hc, wc) = _coarse_graph(reach, f)
    node_of = np.full(hc * wc, -1, dtype=np.int64)
    node_of[blocks] = np.arange(blocks.size)
    src = int(node_of[((start[0] - y0) // f) * wc + (start[1] - x0) // f])
    dist, pred = dijkstra(graph, directed=True, indices=src, return_predecessors=True)
    coarse = np.full(hc * wc, np.inf)
    coarse[blocks] = dist * grid.resolution
    c2 = coarse.reshape(hc, wc)
    distance = np.full(grid.shape, np.inf)
    sub_d = distance[y0:y1, x0:x1]
    for i in range(f):  # strided writes: much faster than repeat or broadcast-and-copy
        for j in range(f):
            view = sub_d[i::f, j::f]
            view[...] = c2[: view.shape[0], : view.shape[1]]
    np.copyto(sub_d, np.inf, where=~reach)
    return CoarseShortestPathTree(
        grid, mask, start, distance, np.empty(0, np.int64), np.empty(0, np.int64),
        _factor=f, _origin=(y0, x0), _cpred=pred.astype(np.int64), _cshape=(hc, wc), _node_of_block=node_of,
        _block_cells=blocks, _reached=int(np.count_nonzero(reach)), _reach=reach,
    )


#: Trees of the most recent grids, by grid identity. Not a WeakKeyDictionary: every tree refers
#: to its grid, so a weak key would never die and an episode's grids would all stay in memory.
_cache: "OrderedDict[int, tuple[Grid2D, dict]]" = OrderedDict()
#: Grids whose trees are kept (a decision plans on one grid; the mapper makes a new one per scan).
CACHED_GRIDS = 4


def _trees_of(grid: Grid2D) -> dict:
    key = id(grid)
    entry = _cache.get(key)
    if entry is not None and entry[0] is grid:
        _cache.move_to_end(key)
        return entry[1]
    trees: dict = {}
    _cache[key] = (grid, trees)
    while len(_cache) > CACHED_GRIDS:
        _cache.popitem(last=False)
    return trees


def shortest_path_tree(
    grid: Grid2D, start_xy: np.ndarray, allow_unknown: bool = False, snap_radius_m: float = 1.0
) -> ShortestPathTree:
    """Shortest paths from the traversable cell nearest ``start_xy`` (cached per grid object)."""
    mask = traversable_mask(grid, allow_unknown)
    iy, ix = grid.world_to_index(np.asarray(start_xy, dtype=float)[:2])
    start = nearest_cell(mask, int(iy), int(ix), int(math.ceil(snap_radius_m / grid.resolution)))
    key = (start, allow_unknown)
    per_grid = _trees_of(grid)
    if key in per_grid:
        return per_grid[key]
    large = np.count_nonzero(mask) > COARSE_MIN_CELLS

    def build(cell: tuple[int, int] | None) -> ShortestPathTree:
        return _coarse_tree(grid, mask, cell) if cell is not None and large else _exact_tree(grid, mask, cell)

    tree = build(start)
    # The nearest traversable cell can be a pocket of a few cells cut off by inflation (the robot
    # squeezed past an obstacle it had not fully seen): then start from the nearest cell of a
    # larger piece of floor within the snap radius instead.
    radius = int(math.ceil(snap_radius_m / grid.resolution))
    size = _reached_cells(tree)
    excluded = None
    for _ in range(3):
        if tree.start is None or size >= POCKET_CELLS:
            break
        if excluded is None:
            excluded = np.isfinite(tree.distance)
        alt = nearest_cell(mask & ~excluded, int(iy), int(ix), radius)
        if alt is None:
            break
        other = build(alt)
        other_reached = np.isfinite(other.distance)
        other_size = int(np.count_nonzero(other_reached))
        if other_size > size:
            tree, size = other, other_size
        excluded = excluded | other_reached
    per_grid[key] = tree
    return tree


def multi_source_tree(grid: Grid2D, sources: np.ndarray, allow_unknown: bool = False) -> ShortestPathTree:
    """Distances and paths to the nearest of several source cells (a boolean mask), e.g. a goal region.

    Not cached: the caller keeps the tree (a ground truth builds it once per episode).
    """
    mask = traversable_mask(grid, allow_unknown)
    flat = np.flatnonzero((sources & mask).ravel())
    distance = np.full(grid.shape, np.inf)
    if flat.size == 0:
        return ShortestPathTree(grid, mask, None, distance, np.empty(0, np.int64), np.empty(0, np.int64))
    graph, cells = _graph(mask)
    src = np.searchsorted(cells, flat)
    dist, pred, _ = dijkstra(graph, directed=True, indices=src, min_only=True, return_predecessors=True)
    distance.ravel()[cells] = dist * grid.resolution
    w = grid.shape[1]
    first = (int(flat[0]) // w, int(flat[0]) % w)
    return ShortestPathTree(grid, mask, first, distance, pred.astype(np.int64), cells)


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
