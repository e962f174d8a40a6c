"""The coarse-to-fine search used on large grids agrees with the exact one."""

from __future__ import annotations

import numpy as np

from cogexplore.core import planning
from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN, Grid2D


def office_like() -> Grid2D:
    rng = np.random.default_rng(4)
    cells = np.full((300, 400), FREE, dtype=np.int8)
    cells[:, 200:207] = OCCUPIED  # a thick wall with two doors
    cells[40:46, 200:207] = FREE
    cells[250:253, 200:207] = FREE
    for _ in range(25):  # pillars
        y, x = rng.integers(10, 290), rng.integers(10, 390)
        cells[y : y + 12, x : x + 9] = OCCUPIED
    cells[:, 380:] = UNKNOWN
    return Grid2D(cells, (0.0, 0.0), 0.1)


def test_large_grids_use_the_coarse_tree_and_agree_with_the_exact_one():
    g = office_like()
    assert (g.cells == FREE).sum() > planning.COARSE_MIN_CELLS
    start = np.array([3.0, 3.0])
    tree = planning.shortest_path_tree(g, start)
    assert isinstance(tree, planning.CoarseShortestPathTree)
    exact = planning._exact_tree(g, tree.mask, tree.start)
    reach = np.isfinite(exact.distance)
    assert (np.isfinite(tree.distance) == reach).all()
    err = tree.distance[reach] - exact.distance[reach]
    assert np.abs(err).max() < 0.6  # within a few block diagonals
    rng = np.random.default_rng(0)
    ys, xs = np.nonzero(reach)
    for k in rng.integers(len(ys), size=3):  # within EXACT_AFTER_PATHS: the corridor search answers
        goal = g.index_to_world(ys[k], xs[k])
        p = tree.path_to(goal)
        q = exact.path_to(goal)
        dense = np.concatenate([np.linspace(a, b, 100) for a, b in zip(p[:-1], p[1:])]) if len(p) > 1 else p
        assert (g.value_at(dense) == FREE).all()
        assert planning.path_length(p) <= planning.path_length(q) * 1.03 + 0.2
    assert tree._exact is None


def test_a_block_straddling_a_thin_wall_falls_back_to_the_exact_search():
    cells = np.full((200, 200), FREE, dtype=np.int8)
    i = np.arange(180)
    cells[i, i] = OCCUPIED  # a one-cell diagonal wall: the 2 × 2 blocks on it hold cells of both sides
    g = Grid2D(cells, (0.0, 0.0), 0.1)
    tree = planning.shortest_path_tree(g, np.array([5.05, 10.05]))  # below the diagonal
    assert isinstance(tree, planning.CoarseShortestPathTree)
    p = tree.path_to(np.array([10.05, 5.05]))  # above it: only around the wall's end
    assert p is not None and tree._exact is not None  # the corridor held no path
    dense = np.concatenate([np.linspace(a, b, 400) for a, b in zip(p[:-1], p[1:])])
    assert (g.value_at(dense) == FREE).all()
    assert dense.min(axis=0).min() >= 0 and (dense > 17.9).all(axis=1).any()  # went round the end


def test_start_in_a_pocket_moves_to_the_floor_nearby():
    cells = np.full((60, 60), FREE, dtype=np.int8)
    cells[20:40, 20:40] = OCCUPIED
    cells[30, 30:32] = FREE  # a two-cell pocket inside the obstacle, right under the robot
    g = Grid2D(cells, (0.0, 0.0), 0.1)
    tree = planning.shortest_path_tree(g, np.array([3.05, 3.05]), snap_radius_m=1.5)
    assert tree.start is not None and cells[tree.start] == FREE
    assert not (19 < tree.start[0] < 40 and 19 < tree.start[1] < 40)
    assert np.isfinite(tree.distance).sum() > 1000
    assert planning.plan_path(g, np.array([3.05, 3.05]), np.array([0.5, 0.5])) is not None
