import numpy as np
import pytest

from cogexplore.plugins.mapper import synthetic

# Shift the world off the voxel lattice so no surface lies exactly on a voxel boundary (where the
# voxel a return falls in would be decided by rounding).
OFFSET = np.array([0.037, 0.021, 0.013] * 2)


@pytest.fixture
def offset():
    return OFFSET


@pytest.fixture
def room():
    """An 8 × 6 m room with a low box (in the body band) and a shelf above it (out of the band)."""
    w = synthetic.room_world(8.0, 6.0)
    extra = [synthetic.box(2.0, 2.0, 0.0, 3.0, 2.8, 0.8), synthetic.box(5.0, 3.5, 1.2, 6.2, 4.5, 1.5)]
    return np.vstack([w, extra]) + OFFSET


@pytest.fixture
def room_scans(room):
    return [
        synthetic.scan(room, np.array(o), max_range=20.0)
        for o in ([1.5, 1.5, 0.5], [6.0, 1.7, 0.5], [4.0, 4.8, 0.5])
    ]
