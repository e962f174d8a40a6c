import numpy as np
import pytest

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN, Grid2D
from cogexplore.core.interfaces import Mapper


class FixedGridMapper(Mapper):
    """Serves a hand-made traversability grid (a new Grid2D object per ``set``)."""

    def __init__(self, cells: np.ndarray, origin=(0.0, 0.0), resolution: float = 0.1) -> None:
        super().__init__()
        self.set(cells, origin, resolution)

    def set(self, cells, origin=(0.0, 0.0), resolution=0.1) -> None:
        self.grid = Grid2D(np.asarray(cells, dtype=np.int8).copy(), tuple(origin), resolution)

    def reset(self) -> None:
        pass

    def integrate(self, scan) -> None:
        pass

    def query(self, points):
        return self.grid.value_at(np.asarray(points)[:, :2])

    def traversability(self) -> Grid2D:
        return self.grid


@pytest.fixture
def grid_mapper():
    return FixedGridMapper


def cells(h, w, fill=UNKNOWN):
    return np.full((h, w), fill, dtype=np.int8)


@pytest.fixture
def two_openings():
    """A free 6 × 4 m room (cells 0.1 m) whose right wall has two doorways onto unknown space."""
    c = cells(40, 100)
    c[:, :60] = FREE
    c[:, 58:60] = OCCUPIED
    c[5:12, 58:60] = FREE  # doorway 1 (y 0.5 - 1.2)
    c[25:35, 58:60] = FREE  # doorway 2 (y 2.5 - 3.5)
    c[0, :60] = OCCUPIED
    c[-1, :60] = OCCUPIED
    c[:, 0] = OCCUPIED
    return c


__all__ = ["FREE", "OCCUPIED", "UNKNOWN", "cells"]
