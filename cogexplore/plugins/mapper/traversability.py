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


def disk_offsets(radius_cells: float) -> tuple[np.ndarray, np.ndarray]:
    """(dy, dx) int64 offsets of the cells of :func:`disk`."""
    fp = disk(radius_cells)
    r = fp.shape[0] // 2
    dy, dx = np.nonzero(fp)
    return dy - r, dx - r


def disk_count(occupied: np.ndarray, radius_cells: float, dtype=np.int32) -> np.ndarray:
    """Number of ``occupied`` cells within :func:`disk` of each cell (> 0 exactly where :func:`inflate` is True)."""
    h, w = occupied.shape
    out = np.zeros((h, w), dtype=dtype)
    u = occupied.view(np.uint8)
    for dy, dx in zip(*disk_offsets(radius_cells)):
        dy, dx = int(dy), int(dx)
        # out[y, x] += occupied[y - dy, x - dx]
        ys, yd = slice(max(-dy, 0), h + min(-dy, 0)), slice(max(dy, 0), h + min(dy, 0))
        xs, xd = slice(max(-dx, 0), w + min(-dx, 0)), slice(max(dx, 0), w + min(dx, 0))
        out[yd, xd] += u[ys, xs]
    return out


class ColumnMap:
    """Per-column evidence (occupied in the body band, observed) over a growable x/y raster.

    Both mappers keep one: they mark what a scan touched, and on demand this class asks the mapper
    to re-read just that part of its 3D map and refreshes the inflated cells there. A mapper marks
    either a window (:meth:`mark_dirty`, re-read with ``reader``) or individual columns
    (:meth:`mark_columns`, re-read with ``column_reader``). Only columns whose evidence really
    changed touch the cells: the inflation is kept as a per-cell count of occupied columns within
    the robot's disk (``count``, updated by ± the footprint of each column that flips), so a cell is
    OCCUPIED iff its count is > 0, which is exactly :func:`classify` of the whole raster.
    Indices are local ``[iy, ix]``; column (0, 0) is global column (``ix0``, ``iy0``), i.e. world x
    in [ix0 * res, (ix0 + 1) * res).
    """

    def __init__(self, resolution: float, robot_radius_m: float) -> None:
        self.res = float(resolution)
        self.radius_cells = robot_radius_m / self.res
        self.footprint = disk(self.radius_cells)
        self._fdy, self._fdx = disk_offsets(self.radius_cells)
        self._count_dtype = np.int16 if self._fdy.size < np.iinfo(np.int16).max else np.int32
        self.ix0 = self.iy0 = self.nx = self.ny = 0
        self.occ = np.zeros((0, 0), dtype=bool)
        self.known = np.zeros((0, 0), dtype=bool)
        self.visited = np.zeros((0, 0), dtype=bool)
        self.cells = np.zeros((0, 0), dtype=np.int8)
        self.pending = np.zeros((0, 0), dtype=bool)
        self.count = np.zeros((0, 0), dtype=self._count_dtype)
        self._count_valid = True
        self._any_pending = False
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
            (self.pending, False),
        ):
            out = np.full((ny, nx), fill, dtype=arr.dtype)
            if self.nx and self.ny:
                out[sy : sy + self.ny, sx : sx + self.nx] = arr
            new.append(out)
        self.occ, self.known, self.visited, self.cells, self.pending = new
        # Footprints that were cut off at the old border reach into the new margin: recount.
        self.count = np.zeros((ny, nx), dtype=self._count_dtype)
        self._count_valid = False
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

    def mark_columns(self, flat: np.ndarray) -> None:
        """Columns (local flat indices ``iy * nx + ix``) whose evidence may have changed."""
        if flat.size:
            self.pending.reshape(-1)[flat] = True
            self._any_pending = True

    def note_pending(self) -> None:
        """Columns were marked by writing into ``pending`` directly (a compiled scan update)."""
        self._any_pending = True

    def mark_visited(self, cx: int, cy: int) -> None:
        """The floor under the robot (local column cx, cy) exists: its footprint counts as observed."""
        r = self.footprint.shape[0] // 2
        y0, y1, x0, x1 = cy - r, cy + r + 1, cx - r, cx + r + 1
        if y0 < 0 or x0 < 0 or y1 > self.ny or x1 > self.nx:
            return
        self.visited[y0:y1, x0:x1] |= self.footprint
        self.mark_dirty(y0, y1, x0, x1)

    def refresh(self, reader, column_reader=None) -> None:
        """Re-read what was marked and update the cells where the evidence changed.

        ``reader(y0, y1, x0, x1) -> (occupied, observed)`` bool arrays of a window;
        ``column_reader(flat) -> (occupied, observed)`` bool arrays of listed columns.
        """
        flips, changed = [], []
        if self.dirty is not None:
            y0, y1, x0, x1 = self.dirty
            self.dirty = None
            if y1 > y0 and x1 > x0:
                occ, known = reader(y0, y1, x0, x1)
                known = known | self.visited[y0:y1, x0:x1]
                d_occ = occ != self.occ[y0:y1, x0:x1]
                d_any = d_occ | (known != self.known[y0:y1, x0:x1])
                self.occ[y0:y1, x0:x1] = occ
                self.known[y0:y1, x0:x1] = known
                if self._count_valid:
                    ly, lx = np.nonzero(d_occ)
                    flips.append((ly + y0) * self.nx + (lx + x0))
                    ly, lx = np.nonzero(d_any)
                    changed.append((ly + y0) * self.nx + (lx + x0))
        if self._any_pending:
            self._any_pending = False
            pend = self.pending.reshape(-1)
            cols = np.flatnonzero(pend)
            pend[cols] = False
            if cols.size:
                if column_reader is None:
                    raise RuntimeError("ColumnMap: columns were marked but no column_reader was given")
                occ, known = column_reader(cols)
                known = known | self.visited.reshape(-1)[cols]
                occ_flat, known_flat = self.occ.reshape(-1), self.known.reshape(-1)
                d_occ = occ != occ_flat[cols]
                d_any = d_occ | (known != known_flat[cols])
                occ_flat[cols] = occ
                known_flat[cols] = known
                flips.append(cols[d_occ])
                changed.append(cols[d_any])
        if not self._count_valid:
            self.count = disk_count(self.occ, self.radius_cells, self._count_dtype)
            self._count_valid = True
            self._classify(None)
            return
        if not changed:
            return
        flips = np.concatenate(flips)
        changed = np.concatenate(changed)
        if changed.size == 0:
            return
        if flips.size:
            cells = self._update_count(flips)
            changed = np.concatenate([changed, cells])
        self._classify(changed)

    def _update_count(self, flips: np.ndarray) -> np.ndarray:
        """Add/remove the footprint of columns whose occupancy flipped; returns the cells touched."""
        cy, cx = np.divmod(flips, self.nx)
        ys = cy[:, None] + self._fdy[None, :]
        xs = cx[:, None] + self._fdx[None, :]
        inside = (ys >= 0) & (ys < self.ny) & (xs >= 0) & (xs < self.nx)
        cells = (ys * self.nx + xs)[inside]
        sign = np.where(self.occ.reshape(-1)[flips], 1, -1).astype(self._count_dtype)
        np.add.at(self.count.reshape(-1), cells, np.broadcast_to(sign[:, None], ys.shape)[inside])
        return cells

    def _classify(self, flat: np.ndarray | None) -> None:
        """Cells from count and known (all cells, or the listed ones): the :func:`classify` rule."""
        if flat is None:
            c = np.full(self.occ.shape, UNKNOWN, dtype=np.int8)
            c[self.known] = FREE
            c[self.count > 0] = OCCUPIED
            self.cells = c
            return
        v = np.where(self.known.reshape(-1)[flat], np.int8(FREE), np.int8(UNKNOWN))
        v[self.count.reshape(-1)[flat] > 0] = OCCUPIED
        self.cells.reshape(-1)[flat] = v

    def grid(self):
        """A fresh Grid2D snapshot (a new object, so path caches keyed on it stay valid)."""
        from cogexplore.core.grid import Grid2D

        if self.nx == 0 or self.ny == 0:
            return Grid2D(np.full((1, 1), UNKNOWN, dtype=np.int8), (0.0, 0.0), self.res)
        return Grid2D(self.cells.copy(), (self.ix0 * self.res, self.iy0 * self.res), self.res)
