"""A 2D grid view of the map: the traversability layer planners and candidate generators use."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FREE = 0
OCCUPIED = 1
UNKNOWN = -1


@dataclass(eq=False)  # identity semantics: planners cache per grid object
class Grid2D:
    """Cells indexed ``cells[iy, ix]``; cell (0, 0) has its lower-left corner at ``origin``.

    Values: ``FREE`` (traversable by the robot's footprint), ``OCCUPIED`` (blocked, including
    inflation by the robot radius) or ``UNKNOWN``.
    """

    cells: np.ndarray
    origin: tuple[float, float]
    resolution: float

    @property
    def shape(self) -> tuple[int, int]:
        return int(self.cells.shape[0]), int(self.cells.shape[1])

    def world_to_index(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cell indices (iy, ix) of world points (..., 2); may lie outside the grid."""
        xy = np.asarray(xy, dtype=float)
        ix = np.floor((xy[..., 0] - self.origin[0]) / self.resolution).astype(np.int64)
        iy = np.floor((xy[..., 1] - self.origin[1]) / self.resolution).astype(np.int64)
        return iy, ix

    def index_to_world(self, iy: np.ndarray, ix: np.ndarray) -> np.ndarray:
        """World xy of cell centres, shape (..., 2)."""
        x = self.origin[0] + (np.asarray(ix) + 0.5) * self.resolution
        y = self.origin[1] + (np.asarray(iy) + 0.5) * self.resolution
        return np.stack([x, y], axis=-1)

    def contains(self, iy: np.ndarray, ix: np.ndarray) -> np.ndarray:
        h, w = self.shape
        iy = np.asarray(iy)
        ix = np.asarray(ix)
        return (iy >= 0) & (iy < h) & (ix >= 0) & (ix < w)

    def value_at(self, xy: np.ndarray) -> np.ndarray:
        """Cell values at world points; points outside the grid read as UNKNOWN."""
        iy, ix = self.world_to_index(xy)
        inside = self.contains(iy, ix)
        out = np.full(np.shape(iy), UNKNOWN, dtype=np.int8)
        out[inside] = self.cells[iy[inside], ix[inside]]
        return out
