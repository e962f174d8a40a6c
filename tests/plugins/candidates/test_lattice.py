import numpy as np
from scipy.spatial import cKDTree

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.planning import distance_field, plan_path
from cogexplore.core.types import CandidateKind, ObjectPoint, Pose
from cogexplore.plugins.candidates.lattice import LatticeCandidates, LatticeConfig
from cogexplore.plugins.mapper import synthetic
from cogexplore.plugins.mapper.voxel import VoxelMapper
from cogexplore.testing.contracts import CandidateGeneratorContract


def make(seed=0, **kw):
    return LatticeCandidates(LatticeConfig(**kw), PluginContext(seed=seed))


def of_kind(cands, kind):
    return [c for c in cands if c.kind is kind]


def test_frontier_points_where_unknown_meets_free(grid_mapper, two_openings):
    gen = make(frontier_split_m=0.0)
    cands = gen.generate(Pose(2.0, 2.0), grid_mapper(two_openings), [])
    fronts = sorted(of_kind(cands, CandidateKind.FRONTIER), key=lambda c: c.xyz[1])
    assert [tuple(np.round(c.xyz, 2)) for c in fronts] == [(5.95, 0.85, 0.0), (5.95, 2.95, 0.0)]
    # A known map has no frontier.
    closed = two_openings.copy()
    closed[:, 58:60] = OCCUPIED
    assert not of_kind(make().generate(Pose(2.0, 2.0), grid_mapper(closed), []), CandidateKind.FRONTIER)


def test_long_frontiers_are_split_and_specks_dropped(grid_mapper):
    c = np.full((100, 100), UNKNOWN, dtype=np.int8)
    c[:, :50] = FREE  # a 10 m long frontier along x = 5 m
    c[20, 20] = UNKNOWN  # one unseen cell inside the free area: a 4-cell frontier speck
    one = make(frontier_split_m=0.0, max_frontiers=50).generate(Pose(2.0, 5.0), grid_mapper(c), [])
    split = make(frontier_split_m=2.5, max_frontiers=50).generate(Pose(2.0, 5.0), grid_mapper(c), [])
    assert len(of_kind(one, CandidateKind.FRONTIER)) == 1
    assert len(of_kind(split, CandidateKind.FRONTIER)) == 4
    for cand in of_kind(split, CandidateKind.FRONTIER):
        assert abs(cand.xyz[0] - 4.95) < 1e-9


def test_new_label_exactly_beyond_threshold(grid_mapper):
    c = np.full((120, 200), UNKNOWN, dtype=np.int8)
    c[10:110, 10:80] = FREE
    mapper = grid_mapper(c)
    gen = make(min_keep_prob=1.0, max_graph_points=10_000, max_candidates=10_000, new_threshold_m=3.0)
    first = gen.generate(Pose(4.0, 6.0), mapper, [])
    assert all(c.new for c in of_kind(first, CandidateKind.GRAPH))  # nothing existed before
    previous = gen.graph_points.copy()
    c2 = c.copy()
    c2[10:110, 10:190] = FREE  # the robot discovered the area to the east
    mapper.set(c2)
    second = of_kind(gen.generate(Pose(7.5, 6.0), mapper, []), CandidateKind.GRAPH)
    nearest, _ = cKDTree(previous).query(np.array([g.xyz[:2] for g in second]))
    assert [g.new for g in second] == list(nearest > 3.0)
    assert any(g.new for g in second) and not all(g.new for g in second)
    assert all(g.xyz[0] > 8.0 for g in second if g.new)  # new points lie in the discovered part only


def test_gaussian_thinning_keeps_more_near_than_far(grid_mapper):
    c = np.full((600, 600), FREE, dtype=np.int8)  # 60 m × 60 m of open floor
    mapper = grid_mapper(c)
    gen = make(
        seed=7,
        global_spacing_m=1.0,
        local_radius_m=0.0,
        sigma_m=6.0,
        min_keep_prob=0.05,
        max_graph_points=100_000,
        max_candidates=100_000,
        min_distance_m=0.0,
    )
    pose = Pose(30.0, 30.0)
    graph = of_kind(gen.generate(pose, mapper, []), CandidateKind.GRAPH)
    all_xy = gen.graph_points
    d_all = np.hypot(all_xy[:, 0] - 30.0, all_xy[:, 1] - 30.0)
    d_kept = np.array([g.distance for g in graph])
    near = (d_kept < 6.0).sum() / (d_all < 6.0).sum()
    far = (d_kept > 18.0).sum() / (d_all > 18.0).sum()
    assert near > 0.6 and far < 0.15 and far > 0.0  # far areas stay represented, sparsely
    # Same seed, same draw; another seed, another draw.
    again = of_kind(
        make(
            seed=7,
            global_spacing_m=1.0,
            local_radius_m=0.0,
            sigma_m=6.0,
            min_keep_prob=0.05,
            max_graph_points=100_000,
            max_candidates=100_000,
            min_distance_m=0.0,
        ).generate(pose, mapper, []),
        CandidateKind.GRAPH,
    )
    assert again == graph


def test_no_candidate_inside_an_obstacle_or_unreachable(grid_mapper):
    c = np.full((80, 120), FREE, dtype=np.int8)
    c[:, 60:64] = OCCUPIED  # a wall splits the map ...
    c[30:50, 20:30] = OCCUPIED  # ... a pillar in the reachable half
    c[:, 100:] = UNKNOWN
    mapper = grid_mapper(c)
    objects = [
        ObjectPoint(
            1, "cabinet", np.array([2.5, 4.0, 0.6]), 0.9
        ),  # centroid inside the pillar, edge reachable
        ObjectPoint(2, "chair", np.array([8.0, 4.0, 0.4]), 0.8),  # behind the wall: unreachable
        ObjectPoint(3, "table", np.array([50.0, 50.0, 0.4]), 0.8),  # off the map
    ]
    pose = Pose(1.0, 1.0)
    cands = make(max_graph_points=1000, max_candidates=1000).generate(pose, mapper, objects)
    grid = mapper.traversability()
    reach = np.isfinite(distance_field(grid, pose.xy))
    floor = [k for k in cands if k.kind is not CandidateKind.OBJECT]
    assert floor
    for k in floor:
        iy, ix = grid.world_to_index(np.array(k.xyz[:2]))
        assert grid.cells[iy, ix] == FREE and reach[iy, ix]
        assert k.xyz[2] == 0.0 and k.xyz[0] < 6.0
        assert k.path_length is not None and k.path_length >= k.distance - 0.15  # from the start cell centre
    objs = of_kind(cands, CandidateKind.OBJECT)
    assert [o.label for o in objs] == ["cabinet"]
    assert objs[0].xyz == (2.5, 4.0, 0.6) and objs[0].confidence == 0.9  # the paper's centroid, kept


def test_order_caps_and_numbering(grid_mapper, two_openings):
    objects = [
        ObjectPoint(i, f"obj{i}", np.array([1.0 + i * 0.5, 2.0, 0.5]), 0.5 + 0.1 * i) for i in range(4)
    ]
    gen = make(max_objects=3, max_frontiers=1, max_graph_points=5, max_candidates=8)
    cands = gen.generate(Pose(3.0, 2.0), grid_mapper(two_openings), objects)
    assert [c.number for c in cands] == list(range(1, len(cands) + 1))
    kinds = [c.kind for c in cands]
    assert kinds == [CandidateKind.OBJECT] * 3 + [CandidateKind.FRONTIER] + [CandidateKind.GRAPH] * 4
    assert {c.label for c in cands[:3]} == {"obj1", "obj2", "obj3"}  # the most confident
    for kind in (CandidateKind.OBJECT, CandidateKind.GRAPH):
        d = [c.distance for c in cands if c.kind is kind]
        assert d == sorted(d)
    assert all(c.distance >= 0.75 for c in of_kind(cands, CandidateKind.GRAPH))


def test_paths_to_candidates_avoid_obstacles_and_glass():
    """End to end on a lidar map: a room split by a glass partition (opaque to lidar) with a gap."""
    off = np.array([0.037, 0.021, 0.013] * 2)
    world = (
        np.vstack([synthetic.room_world(10.0, 6.0), [synthetic.box(5.0, 0.0, 0.0, 5.05, 4.6, 2.7)]]) + off
    )  # glass pane, gap at y > 4.6
    truth_blocked = ~synthetic.free_floor_mask(world, (-2.0, -2.0, 12.0, 8.0), 0.05)
    mapper = VoxelMapper()
    for o in ([2.0, 2.0, 0.5], [3.0, 5.2, 0.5], [7.5, 5.3, 0.5], [8.0, 2.0, 0.5]):
        mapper.integrate(synthetic.scan(world, np.array(o) + off[:3], max_range=20.0))
    pose = Pose(2.0 + off[0], 2.0 + off[1])
    cands = make(max_graph_points=50, max_candidates=100).generate(pose, mapper, [])
    grid = mapper.traversability()
    east = [c for c in cands if c.xyz[0] > 5.6]
    assert east, "the far side of the glass is mapped and reachable through the gap"
    for c in cands:
        path = plan_path(grid, pose.xy, np.array(c.xyz[:2]), snap_radius_m=0.0)
        assert path is not None
        seg = (
            np.concatenate(
                [
                    np.linspace(a, b, max(2, int(np.linalg.norm(b - a) / 0.02)))
                    for a, b in zip(path[:-1], path[1:])
                ]
            )
            if len(path) > 1
            else path
        )
        assert (grid.value_at(seg) == FREE).all()
        iy = np.floor((seg[:, 1] + 2.0) / 0.05).astype(int)
        ix = np.floor((seg[:, 0] + 2.0) / 0.05).astype(int)
        assert not truth_blocked[iy, ix].any()
        if c.xyz[0] > 5.6:  # crossing the glass line only through the gap
            cross = np.flatnonzero(np.diff(np.sign(seg[:, 0] - 5.05 - off[0])))
            assert (seg[cross, 1] > 4.6 + off[1]).all()


class TestLatticeContract(CandidateGeneratorContract):
    plugin_name = "lattice"


def test_new_points_survive_the_thinning(grid_mapper):
    c = np.full((120, 200), UNKNOWN, dtype=np.int8)
    c[10:110, 10:80] = FREE
    mapper = grid_mapper(c)
    gen = make(min_keep_prob=0.0, sigma_m=1.0, max_graph_points=80, max_candidates=200)
    gen.generate(Pose(4.0, 6.0), mapper, [])
    previous = gen.graph_points.copy()
    c2 = c.copy()
    c2[10:110, 10:190] = FREE
    mapper.set(c2)
    shown = of_kind(gen.generate(Pose(4.0, 6.0), mapper, []), CandidateKind.GRAPH)
    nearest, _ = cKDTree(previous).query(gen.graph_points)
    n_new = int((nearest > 3.0).sum())
    assert 0 < n_new <= 40  # within half the cap
    assert sum(g.new for g in shown) == n_new  # all of them, far beyond the Gaussian's reach
    assert all(g.distance > 7.0 for g in shown if g.new)
    # Without keep_new the far new area is thinned away like any other.
    gen2 = make(min_keep_prob=0.0, sigma_m=1.0, max_graph_points=80, max_candidates=200, keep_new=False)
    mapper.set(c)
    gen2.generate(Pose(4.0, 6.0), mapper, [])
    mapper.set(c2)
    assert sum(g.new for g in of_kind(gen2.generate(Pose(4.0, 6.0), mapper, []), CandidateKind.GRAPH)) < n_new
