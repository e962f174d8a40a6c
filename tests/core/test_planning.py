"""Grid shortest paths: correctness on hand-made grids."""

from __future__ import annotations

import math

import numpy as np

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN, Grid2D
from cogexplore.core.planning import distance_field, line_of_sight, path_length, plan_path, shortest_path_tree


def wall_grid() -> Grid2D:
    cells = np.full((40, 60), FREE, dtype=np.int8)
    cells[:, 30] = OCCUPIED
    cells[35:38, 30] = FREE  # a gap near the top
    return Grid2D(cells, (0.0, 0.0), 0.1)


def test_straight_line_in_free_space_is_euclidean():
    g = Grid2D(np.zeros((50, 50), dtype=np.int8), (0.0, 0.0), 0.1)
    p = plan_path(g, [0.5, 0.5], [4.5, 3.5])
    assert p is not None and len(p) == 2  # string pulling leaves one segment
    assert path_length(p) == math.hypot(4.0, 3.0) or abs(path_length(p) - 5.0) < 0.01


def test_path_goes_through_the_gap_and_never_crosses_occupied_cells():
    g = wall_grid()
    p = plan_path(g, [1.0, 0.5], [5.0, 0.5])
    assert p is not None
    dense = np.concatenate([np.linspace(a, b, 50) for a, b in zip(p[:-1], p[1:])])
    assert (g.value_at(dense) == FREE).all()
    assert dense[:, 1].max() > 3.4  # it had to detour to the gap at y ∈ [3.5, 3.8]


def test_unknown_space_is_blocked_unless_allowed():
    cells = np.full((20, 20), FREE, dtype=np.int8)
    cells[:, 10] = UNKNOWN
    g = Grid2D(cells, (0.0, 0.0), 0.1)
    assert plan_path(g, [0.5, 0.5], [1.5, 0.5], snap_radius_m=0.0) is None
    assert plan_path(g, [0.5, 0.5], [1.5, 0.5], allow_unknown=True, snap_radius_m=0.0) is not None


def test_goal_inside_an_obstacle_snaps_to_nearest_reachable_cell():
    g = wall_grid()
    p = plan_path(g, [1.0, 0.5], [3.05, 0.5], snap_radius_m=0.5)  # goal on the wall itself
    assert p is not None and np.linalg.norm(p[-1] - [3.05, 0.5]) <= 0.15


def test_distance_field_is_inf_where_unreachable_and_grows_with_distance():
    cells = np.full((20, 40), FREE, dtype=np.int8)
    cells[:, 20] = OCCUPIED
    g = Grid2D(cells, (0.0, 0.0), 0.1)
    d = distance_field(g, [0.5, 0.5])
    assert np.isinf(d[:, 21:]).all()
    assert d[5, 15] > d[5, 10] > d[5, 6]


def test_tree_is_cached_per_grid_object():
    g = wall_grid()
    assert shortest_path_tree(g, [1.0, 0.5]) is shortest_path_tree(g, [1.0, 0.5])


def test_old_grids_and_their_trees_are_released():
    """A mapper makes a new grid per scan: the cache must not keep an episode's grids alive."""
    import gc
    import weakref

    from cogexplore.core import planning

    first = wall_grid()
    tree = weakref.ref(shortest_path_tree(first, [1.0, 0.5]))
    grid = weakref.ref(first)
    del first
    for _ in range(planning.CACHED_GRIDS + 1):
        g = wall_grid()
        assert shortest_path_tree(g, [1.0, 0.5]).distance[5, 10] == 0.0
    gc.collect()
    assert grid() is None and tree() is None
    assert len(planning._cache) <= planning.CACHED_GRIDS


def test_line_of_sight_sees_walls():
    g = wall_grid()
    mask = g.cells == FREE
    assert not line_of_sight(mask, (5, 5), (5, 50))
    assert line_of_sight(mask, (5, 5), (5, 25))
