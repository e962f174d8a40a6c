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


def _naive_coarse_graph(reach: np.ndarray, f: int):
    """The block quotient graph by plain loops, edges per node in _coarse_graph's direction order."""
    h, w = reach.shape
    hc, wc = -(-h // f), -(-w // f)
    r = np.zeros((hc * f, wc * f), dtype=bool)
    r[:h, :w] = reach

    def node(y, x):
        return 0 <= y < hc and 0 <= x < wc and r[y * f : (y + 1) * f, x * f : (x + 1) * f].any()

    def eh(y, x):  # (y, x) -> (y, x + 1)
        return (
            0 <= y < hc
            and 0 <= x < wc - 1
            and any(r[y * f + i, x * f + f - 1] and r[y * f + i, (x + 1) * f] for i in range(f))
        )

    def ev(y, x):  # (y, x) -> (y + 1, x)
        return (
            0 <= y < hc - 1
            and 0 <= x < wc
            and any(r[y * f + f - 1, x * f + j] and r[(y + 1) * f, x * f + j] for j in range(f))
        )

    def sq(y, x):
        return eh(y, x) and eh(y + 1, x) and ev(y, x) and ev(y, x + 1)

    d = np.sqrt(2.0) * f
    rules = (
        (0, 1, f, lambda y, x: eh(y, x)), (0, -1, f, lambda y, x: eh(y, x - 1)),
        (1, 0, f, lambda y, x: ev(y, x)), (-1, 0, f, lambda y, x: ev(y - 1, x)),
        (1, 1, d, lambda y, x: sq(y, x)), (-1, -1, d, lambda y, x: sq(y - 1, x - 1)),
        (1, -1, d, lambda y, x: sq(y, x - 1)), (-1, 1, d, lambda y, x: sq(y - 1, x)),
    )  # fmt: skip
    cells = [y * wc + x for y in range(hc) for x in range(wc) if node(y, x)]
    index = {c: i for i, c in enumerate(cells)}
    indptr, indices, data = [0], [], []
    for c in cells:
        y, x = divmod(c, wc)
        for dy, dx, cost, ok in rules:
            if ok(y, x):
                indices.append(index[(y + dy) * wc + x + dx])
                data.append(cost)
        indptr.append(len(indices))
    return np.array(indptr), np.array(indices), np.array(data, dtype=float), np.array(cells)


def test_coarse_graph_equals_a_naive_construction():
    rng = np.random.default_rng(11)
    for shape, p in (((23, 31), 0.75), ((40, 17), 0.9), ((9, 9), 0.5)):
        reach = rng.random(shape) < p
        g, cells, _ = planning._coarse_graph(reach, 2)
        indptr, indices, data, ref_cells = _naive_coarse_graph(reach, 2)
        assert np.array_equal(cells, ref_cells)
        assert np.array_equal(g.indptr, indptr)
        assert np.array_equal(g.indices, indices)
        assert np.array_equal(g.data, data)


def test_reachable_mask_equals_finite_distances():
    g = office_like()
    for start in ((3.0, 3.0), (30.0, 20.0), (25.0, 5.0)):
        tree = planning.shortest_path_tree(g, np.array(start))
        assert isinstance(tree, planning.CoarseShortestPathTree)
        assert np.array_equal(tree.reachable(), np.isfinite(tree.distance))
    small = Grid2D(g.cells[:60, :60].copy(), (0.0, 0.0), 0.1)
    tree = planning.shortest_path_tree(small, np.array([1.0, 1.0]))
    assert not isinstance(tree, planning.CoarseShortestPathTree)
    assert np.array_equal(tree.reachable(), np.isfinite(tree.distance))
