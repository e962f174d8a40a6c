"""From per-column evidence to the planner's 2D view: inflation and the FREE/OCCUPIED/UNKNOWN rule.

Shared by both mappers so that they read their 3D maps into exactly the same 2D semantics:
a cell is OCCUPIED within the inflation radius of any column holding an occupied voxel in the body's
height band, FREE where the column has been observed low down (floor evidence band) and is not OCCUPIED,
UNKNOWN otherwise.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN


def disk(radius_cells: float) -> np.ndarray:
    """Boolean footprint of the cells whose centre lies within ``radius_cells`` of the centre cell."""
    r = int(math.floor(radius_cells + 1e-9))
    yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
    return (yy * yy + xx * xx) <= radius_cells * radius_cells + 1e-9


def disk_rectangles(radius_cells: float) -> list[tuple[int, int]]:
    """Half-extents (dy, dx) of rectangles whose union is :func:`disk` (its corner steps)."""
    r = int(math.floor(radius_cells + 1e-9))
    out: list[tuple[int, int]] = []
    for k in range(r, -1, -1):
        w = int(math.floor(math.sqrt(max(radius_cells * radius_cells - k * k, 0.0)) + 1e-9))
        if not out or w > out[-1][1]:
            out.append((k, w))
    return out


def inflate(occupied: np.ndarray, radius_cells: float) -> np.ndarray:
    """Binary dilation by :func:`disk` as a union of separable rectangle max-filters (≈2× faster)."""
    u = occupied.view(np.uint8)
    out = np.zeros_like(u)
    for k, w in disk_rectangles(radius_cells):
        t = ndimage.maximum_filter1d(u, 2 * w + 1, axis=1, mode="constant") if w else u
        t = ndimage.maximum_filter1d(t, 2 * k + 1, axis=0, mode="constant") if k else t
        out |= t
    return out.view(bool)


def classify(occupied: np.ndarray, known: np.ndarray, radius_cells: float) -> np.ndarray:
    """int8 cells from column evidence: inflated ``occupied`` → OCCUPIED, else ``known`` → FREE."""
    inflated = inflate(occupied, radius_cells) if occupied.any() else occupied
    cells = np.full(occupied.shape, UNKNOWN, dtype=np.int8)
    cells[known] = FREE
    cells[inflated] = OCCUPIED
    return cells


def update_window(
    cells: np.ndarray,
    occupied: np.ndarray,
    known: np.ndarray,
    radius_cells: float,
    y0: int,
    y1: int,
    x0: int,
    x1: int,
) -> None:
    """Recompute ``cells`` in place where columns [y0:y1, x0:x1] may have changed.

    Inflation reaches ``r`` cells, so the cells to refresh are the window grown by ``r`` and the
    dilation must see the columns of the window grown by ``2r``.
    """
    h, w = cells.shape
    r = int(math.floor(radius_cells + 1e-9))
    oy0, oy1, ox0, ox1 = max(0, y0 - r), min(h, y1 + r), max(0, x0 - r), min(w, x1 + r)
    iy0, iy1, ix0, ix1 = max(0, oy0 - r), min(h, oy1 + r), max(0, ox0 - r), min(w, ox1 + r)
    sub = classify(occupied[iy0:iy1, ix0:ix1], known[iy0:iy1, ix0:ix1], radius_cells)
    cells[oy0:oy1, ox0:ox1] = sub[oy0 - iy0 : oy1 - iy0, ox0 - ix0 : ox1 - ix0]


class ColumnMap:
    """Per-column evidence (occupied in the body band, observed) over a growable x/y raster.

    Both mappers keep one: they mark the columns a scan touched as dirty, and on demand this class
    asks the mapper to re-read just that window of its 3D map (``reader``) and refreshes the
    inflated cells there. Indices are local ``[iy, ix]``; column (0, 0) is global column
    (``ix0``, ``iy0``), i.e. world x in [ix0 * res, (ix0 + 1) * res).
    """

    def __init__(self, resolution: float, robot_radius_m: float) -> None:
        self.res = float(resolution)
        self.radius_cells = robot_radius_m / self.res
        self.footprint = disk(self.radius_cells)
        self.ix0 = self.iy0 = self.nx = self.ny = 0
        self.occ = np.zeros((0, 0), dtype=bool)
        self.known = np.zeros((0, 0), dtype=bool)
        self.visited = np.zeros((0, 0), dtype=bool)
        self.cells = np.zeros((0, 0), dtype=np.int8)
        self.dirty: tuple[int, int, int, int] | None = None

    def resize(self, gx0: int, gy0: int, gx1: int, gy1: int) -> None:
        """Cover global columns [gx0, gx1) × [gy0, gy1), keeping existing content."""
        nx, ny = gx1 - gx0, gy1 - gy0
        sy, sx = self.iy0 - gy0, self.ix0 - gx0
        new = []
        for arr, fill in (
            (self.occ, False),
            (self.known, False),
            (self.visited, False),
            (self.cells, UNKNOWN),
        ):
            out = np.full((ny, nx), fill, dtype=arr.dtype)
            if self.nx and self.ny:
                out[sy : sy + self.ny, sx : sx + self.nx] = arr
            new.append(out)
        self.occ, self.known, self.visited, self.cells = new
        if self.dirty is not None and self.nx and self.ny:
            y0, y1, x0, x1 = self.dirty
            self.dirty = (y0 + sy, y1 + sy, x0 + sx, x1 + sx)
        self.ix0, self.iy0, self.nx, self.ny = gx0, gy0, nx, ny

    def contains(self, gx0: int, gy0: int, gx1: int, gy1: int) -> bool:
        return (
            bool(self.nx)
            and gx0 >= self.ix0
            and gy0 >= self.iy0
            and gx1 <= self.ix0 + self.nx
            and gy1 <= self.iy0 + self.ny
        )

    def mark_dirty(self, y0: int, y1: int, x0: int, x1: int) -> None:
        y0, x0, y1, x1 = max(0, y0), max(0, x0), min(self.ny, y1), min(self.nx, x1)
        if self.dirty is not None:
            a = self.dirty
            y0, y1, x0, x1 = min(a[0], y0), max(a[1], y1), min(a[2], x0), max(a[3], x1)
        self.dirty = (y0, y1, x0, x1)

    def mark_all_dirty(self) -> None:
        self.dirty = (0, self.ny, 0, self.nx)

    def mark_visited(self, cx: int, cy: int) -> None:
        """The floor under the robot (local column cx, cy) exists: its footprint counts as observed."""
        r = self.footprint.shape[0] // 2
        y0, y1, x0, x1 = cy - r, cy + r + 1, cx - r, cx + r + 1
        if y0 < 0 or x0 < 0 or y1 > self.ny or x1 > self.nx:
            return
        self.visited[y0:y1, x0:x1] |= self.footprint
        self.mark_dirty(y0, y1, x0, x1)

    def refresh(self, reader) -> None:
        """Re-read the dirty window: ``reader(y0, y1, x0, x1) -> (occupied, observed)`` bool arrays."""
        if self.dirty is None:
            return
        y0, y1, x0, x1 = self.dirty
        self.dirty = None
        if y1 <= y0 or x1 <= x0:
            return
        occ, known = reader(y0, y1, x0, x1)
        self.occ[y0:y1, x0:x1] = occ
        self.known[y0:y1, x0:x1] = known | self.visited[y0:y1, x0:x1]
        update_window(self.cells, self.occ, self.known, self.radius_cells, y0, y1, x0, x1)

    def grid(self):
        """A fresh Grid2D snapshot (a new object, so path caches keyed on it stay valid)."""
        from cogexplore.core.grid import Grid2D

        if self.nx == 0 or self.ny == 0:
            return Grid2D(np.full((1, 1), UNKNOWN, dtype=np.int8), (0.0, 0.0), self.res)
        return Grid2D(self.cells.copy(), (self.ix0 * self.res, self.iy0 * self.res), self.res)
