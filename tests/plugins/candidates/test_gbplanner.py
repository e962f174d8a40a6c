import math

import numpy as np
import pytest

from cogexplore.core.errors import ConfigError
from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN, Grid2D
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.types import CandidateKind, Pose
from cogexplore.core.volumetric import LidarGainConfig
from cogexplore.plugins.candidates.gbplanner import GBPlannerCandidates, GBPlannerConfig, segments_free
from cogexplore.testing.contracts import CandidateGeneratorContract

SMALL_LIDAR = LidarGainConfig(max_range_m=6.0, fov_down_deg=0.0, fov_up_deg=5.0)


def make(seed=0, **kw):
    kw.setdefault("lidar", SMALL_LIDAR)
    return GBPlannerCandidates(GBPlannerConfig(**kw), PluginContext(seed=seed))


def office(grid_mapper):
    """Two free rooms (0.1 m cells) joined by a door, with a pillar, a long unknown corridor east."""
    c = np.full((160, 420), UNKNOWN, dtype=np.int8)
    c[10:150, 10:300] = FREE
    c[:, 150:153] = OCCUPIED
    c[70:90, 150:153] = FREE  # the door
    c[40:60, 60:80] = OCCUPIED  # a pillar
    c[10:150, 10] = OCCUPIED
    return grid_mapper(c)


def densely_free(grid: Grid2D, a, b, step=0.005) -> bool:
    n = max(2, int(math.ceil(math.dist(a, b) / step)) + 1)
    pts = np.linspace(a, b, n)
    return bool((grid.value_at(pts) == FREE).all())


def all_edges(gen):
    for g in (gen.local_graph, gen.global_graph):
        for i, j in g.edges:
            yield g.xy[i], g.xy[j]


def test_vertices_are_free_and_edges_collision_free(grid_mapper):
    mapper = office(grid_mapper)
    gen = make(seed=1)
    for pose in (Pose(3.0, 3.0), Pose(12.0, 8.0), Pose(25.0, 7.0)):
        cands = gen.generate(pose, mapper, [])
        grid = mapper.traversability()
        for g in (gen.local_graph, gen.global_graph):
            assert g.xy.shape[0] > 1
            assert (grid.value_at(g.xy) == FREE).all()
        edges = list(all_edges(gen))
        assert len(edges) > 100
        assert all(densely_free(grid, a, b) for a, b in edges)
        for c in cands:  # every listed path runs along free edges
            path = [p[:2] for p in c.graph_path]
            assert all(densely_free(grid, a, b) for a, b in zip(path[1:-1], path[2:]))
            assert abs(c.distance - pose.distance_to(c.xyz)) < 1e-9
        assert all(len(c.graph_path) >= 2 for c in cands if c.kind is not CandidateKind.OBJECT)


def test_edges_respect_the_limits(grid_mapper):
    gen = make(seed=2)
    gen.generate(Pose(3.0, 3.0), office(grid_mapper), [])
    g = gen.local_graph
    length = np.linalg.norm(g.xy[g.edges[:, 0]] - g.xy[g.edges[:, 1]], axis=1)
    assert length.max() <= 3.0 + 1e-9 and length.min() > 0.1
    assert np.allclose(length, g.lengths)
    assert g.xy.shape[0] <= 500 and g.edges.shape[0] <= 5000 + 50
    assert (np.abs(g.xy - g.xy[0]) <= 10.0 + 1e-9).all()  # inside the local box


def test_segment_check_catches_a_corner_cut():
    cells = np.zeros((3, 3), dtype=np.int8)
    cells[1, 1] = OCCUPIED
    grid = Grid2D(cells, (0.0, 0.0), 1.0)
    # Passes through cell (1, 1) only near its corner.
    assert not segments_free(grid, np.array([[0.5, 0.9]]), np.array([[2.5, 2.05]]))[0]
    assert segments_free(grid, np.array([[0.5, 0.5]]), np.array([[2.5, 0.5]]))[0]


def test_local_graph_is_denser_than_the_global_graph(grid_mapper):
    mapper = office(grid_mapper)
    gen = make(seed=3)
    for x in (3.0, 8.0, 14.0, 20.0, 26.0):
        gen.generate(Pose(x, 8.0), mapper, [])
    grid = mapper.traversability()
    cell = grid.resolution**2
    g, loc = gen.global_graph, gen.local_graph
    box = np.all(np.abs(grid.index_to_world(*np.indices(grid.shape)) - loc.xy[0]) <= 10.0, axis=-1)
    local_density = loc.xy.shape[0] / ((grid.cells == FREE) & box).sum() / cell
    global_density = g.xy.shape[0] / (grid.cells == FREE).sum() / cell
    assert local_density > 2 * global_density
    assert g.xy.shape[0] > 20  # kept across decisions: it spans the rooms the robot went through
    assert (g.xy[:, 0] < 10.0).any() and (g.xy[:, 0] > 20.0).any()
    # Sparse: no two global vertices closer than the spacing.
    d = np.linalg.norm(g.xy[:, None] - g.xy[None], axis=-1) + np.eye(g.xy.shape[0]) * 99
    assert d.min() >= 2.0 - 1e-9


def test_same_seed_same_graph_and_other_seed_other_graph(grid_mapper):
    runs = []
    for seed in (5, 5, 6):
        mapper = office(grid_mapper)
        gen = make(seed=seed)
        out = [gen.generate(Pose(x, 8.0), mapper, []) for x in (3.0, 12.0)]
        runs.append((gen.local_graph.xy.copy(), gen.global_graph.xy.copy(), out))
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])
    assert runs[0][2] == runs[1][2]
    assert not (runs[0][0].shape == runs[2][0].shape and np.array_equal(runs[0][0], runs[2][0]))


def test_frontier_vertices_face_unknown_space(grid_mapper):
    mapper = office(grid_mapper)
    gen = make(seed=4, full_graph=True)
    cands = gen.generate(Pose(26.0, 8.0), mapper, [])
    fronts = [c for c in cands if c.kind is CandidateKind.FRONTIER]
    graph = [c for c in cands if c.kind is CandidateKind.GRAPH]
    assert fronts and graph
    # The unknown lies east of x = 30 m: frontier vertices sit near it, plain ones farther away.
    assert np.median([c.xyz[0] for c in fronts]) > np.median([c.xyz[0] for c in graph])


def test_full_graph_lists_every_vertex_and_thinned_list_is_capped(grid_mapper):
    mapper = office(grid_mapper)
    full = make(seed=7, full_graph=True).generate(Pose(3.0, 3.0), mapper, [])
    gen = make(seed=7)
    thin = gen.generate(Pose(3.0, 3.0), mapper, [])
    assert len(full) >= gen.local_graph.xy.shape[0] - 1 > 40 >= len(thin)
    assert [c.number for c in thin] == list(range(1, len(thin) + 1))


def test_new_label_marks_points_in_newly_mapped_space(grid_mapper):
    mapper = office(grid_mapper)
    gen = make(seed=8, full_graph=True)
    gen.generate(Pose(3.0, 8.0), mapper, [])
    second = gen.generate(Pose(12.0, 8.0), mapper, [])
    new = [c for c in second if c.new]
    old = [c for c in second if c.kind is CandidateKind.GRAPH and not c.new]
    assert new and old
    assert min(c.xyz[0] for c in new) > 3.0  # the first box reached x = 13 m; new ones lie beyond
    assert np.mean([c.xyz[0] for c in new]) > np.mean([c.xyz[0] for c in old])


def test_bad_config_names_the_key():
    with pytest.raises(ConfigError, match="edge_length_max_m"):
        make(edge_length_max_m=0.0)
    with pytest.raises(ConfigError, match="max_range_m"):
        make(lidar=LidarGainConfig(max_range_m=0.0))


def test_full_graph_follows_the_selector_config():
    from hydra import compose, initialize_config_module

    from cogexplore.core.pipeline import _plain

    with initialize_config_module(config_module="cogexplore.conf", version_base=None):
        vefep = compose("config", overrides=["selector=vefep", "candidates=gbplanner"])
        other = compose("config", overrides=["selector=nearest_frontier", "candidates=gbplanner"])
    assert _plain(vefep.candidates)["full_graph"] is True
    assert _plain(other.candidates)["full_graph"] is False
    assert _plain(vefep.candidates)["lidar"]["max_range_m"] == vefep.env.lidar.max_range_m
    assert _plain(vefep.selector)["lidar"]["fov_up_deg"] == vefep.env.lidar.fov_up_deg


class TestGBPlannerContract(CandidateGeneratorContract):
    plugin_name = "gbplanner"


def test_candidates_carry_the_gain_cast_at_their_cluster_representative(grid_mapper):
    from cogexplore.core.volumetric import unknown_samples

    mapper = office(grid_mapper)
    gen = make(seed=2, full_graph=True)
    cands = gen.generate(Pose(3.0, 3.0), mapper, [])
    verts = np.vstack([gen.local_graph.xy, gen.global_graph.xy])
    cast = unknown_samples(mapper, np.hstack([verts, np.zeros((verts.shape[0], 1))]), gen.gain_model)
    for c in cands:
        model, unknown = c.view_gain
        assert model == gen.gain_model
        near = np.hypot(*(verts - np.asarray(c.xyz[:2])).T) <= gen.config.gain_cluster_radius_m + 1e-9
        assert np.isin(unknown, cast[near])  # GBPlanner's clustering: a vertex within the radius lent it
