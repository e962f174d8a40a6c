"""The shared candidate pieces agree with plain per-item definitions."""

import numpy as np

from cogexplore.core.grid import Grid2D
from cogexplore.core.types import CandidateKind, Pose
from cogexplore.plugins.candidates.common import _centre_order, block_points, floor_points


def test_block_points_pick_the_reachable_cell_nearest_each_tile_centre():
    rng = np.random.default_rng(2)
    reach = rng.random((47, 61)) < 0.3
    for block, offset, window in ((5, (0, 0), None), (4, (3, -2), None), (6, (1, 1), (5, 40, 7, 50))):
        ys, xs = block_points(reach, block, offset, window)
        y0, y1, x0, x1 = window or (0, reach.shape[0], 0, reach.shape[1])
        order = _centre_order(block)
        expect = []
        oy, ox = offset
        for ty in range((y0 + oy) // block, (y1 - 1 + oy) // block + 1):
            for tx in range((x0 + ox) // block, (x1 - 1 + ox) // block + 1):
                for p in order:  # centre-first order inside the tile
                    y, x = ty * block + p // block - oy, tx * block + p % block - ox
                    if y0 <= y < y1 and x0 <= x < x1 and reach[y, x]:
                        expect.append((y, x))
                        break
        assert sorted(zip(ys.tolist(), xs.tolist())) == sorted(expect)


def test_floor_point_distances_equal_pose_distance_to_bit_for_bit():
    rng = np.random.default_rng(0)
    g = Grid2D(np.zeros((80, 90), dtype=np.int8), (-3.17, 1.29), 0.1)
    iy, ix = rng.integers(0, 80, 200), rng.integers(0, 90, 200)
    pose = Pose(1.2345678, 4.4444, 0.3)
    dist = rng.random((80, 90))
    pts = floor_points(CandidateKind.GRAPH, iy, ix, g, pose, dist, True)
    assert [p.distance for p in pts] == [pose.distance_to(p.xyz) for p in pts]
