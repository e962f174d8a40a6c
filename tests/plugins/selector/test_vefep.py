import math

import numpy as np
from selector_helpers import FakeMapper, cand, make_context, target_object

from cogexplore.core.grid import UNKNOWN
from cogexplore.core.interfaces import Mapper
from cogexplore.core.types import Pose
from cogexplore.core.volumetric import LidarGainConfig
from cogexplore.plugins.selector.vefep import VEFEPConfig, VEFEPSelector
from cogexplore.testing.contracts import SelectorContract


class AllUnknown(Mapper):
    """Nothing observed yet: every ray sample is unknown, so every view's gain is known by hand."""

    def reset(self):
        pass

    def integrate(self, scan):
        pass

    def query(self, points):
        return np.full(np.asarray(points).reshape(-1, 3).shape[0], -1, dtype=np.int8)

    def traversability(self):
        return FakeMapper().free(-15, -15, 15, 15).traversability()


def sim_lidar_selector(**kw) -> VEFEPSelector:
    """VEFEP with the simulator's lidar (30 m, -15°..+15°, 0.75 m high) and the published γ."""
    lidar = LidarGainConfig(max_range_m=30.0, fov_down_deg=15.0, fov_up_deg=15.0, height_m=0.75, step_m=1.0,
                             nonuniform=False)
    return VEFEPSelector(VEFEPConfig(lidar=lidar, **kw))


def test_nonuniform_ray_steps_grow_every_4_m():
    from cogexplore.core.volumetric import LidarGainModel

    assert np.allclose(LidarGainModel(max_range_m=10.0, step_m=1.0).distances(), [0, 1, 2, 3, 4, 5, 7, 9])


def naive_dtw(a, b):
    n, m = len(a), len(b)
    acc = [[math.inf] * (m + 1) for _ in range(n + 1)]
    acc[0][0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            c = math.dist(a[i - 1], b[j - 1])
            acc[i][j] = c + min(acc[i - 1][j - 1], acc[i - 1][j], acc[i][j - 1])
    return acc[n][m]


def hand_S(path, heading, step=0.2):
    """S(σ, σe) by hand: resample σ every 0.2 m, compare with the straight line along heading."""
    seg = [math.dist(a, b) for a, b in zip(path[:-1], path[1:])]
    total = sum(seg)
    s_values = [k * step for k in range(int(math.ceil(total / step - 1e-12)))] + [total]
    pts = []
    for s in s_values:
        run = 0.0
        for (a, b), length in zip(zip(path[:-1], path[1:]), seg):
            if s <= run + length + 1e-12:
                f = (s - run) / length
                pts.append((a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])))
                break
            run += length
    ref = [(path[0][0] + s * math.cos(heading), path[0][1] + s * math.sin(heading)) for s in s_values]
    return naive_dtw(pts, ref) / total**2


def with_paths(points, **kw):
    """Graph candidates 1..n at the given path ends, each carrying its graph path."""
    out = []
    for k, path in enumerate(points):
        xyz_path = tuple((float(x), float(y), 0.0) for x, y in path)
        out.append(cand(k + 1, kw.get("kind", "graph"), *path[-1], graph_path=xyz_path))
    return out


def test_gain_of_a_hand_computed_path_matches():
    # All unknown: each vertex sees 72 azimuths × 6 elevations (-15°, -10°, ..., +10°) rays, each
    # sampled every metre from 0 to 30 m (31 samples, uniform steps here).
    samples = [float(k) for k in range(31)]
    vg = 60.0 * 72 * 6 * len(samples)
    path = [(0.0, 0.0), (3.0, 0.0), (3.0, 4.0)]
    along = [0.0, 3.0, 7.0]
    heading = 0.0
    expected = math.exp(-0.3 * hand_S(path, heading)) * sum(vg * math.exp(-0.07 * d) for d in along)

    sel = sim_lidar_selector()
    assert np.allclose(sel.gain_model.distances(), samples)
    gains = sel.vertex_gains(AllUnknown(), np.array(path))
    assert np.allclose(gains, vg)
    g, _ = sel.path_gains([np.array(path)], [gains], heading)
    assert abs(g[0] - expected) <= 1e-6 * expected
    # ... and the same figure reaches the decision (6 significant digits there).
    d = sel.select(make_context(with_paths([path]), AllUnknown(), pose=Pose(0.0, 0.0, 0.0, heading)))
    assert d.extras["rule"] == "gain" and abs(d.extras["gain"] - expected) <= 1e-5 * expected


def test_turning_back_scores_lower_by_the_heading_term():
    sel = sim_lidar_selector()
    east = np.array([(0.0, 0.0), (2.0, 0.0), (4.0, 0.0)])
    west = -east
    vg = sel.vertex_gains(AllUnknown(), east)
    g, vol = sel.path_gains([east, west], [vg, vg], heading=0.0)
    assert vol[0] == vol[1]  # identical volumetric sums: only the heading term differs
    assert g[1] < g[0]
    assert abs(g[1] / g[0] - math.exp(-0.3 * hand_S(west.tolist(), 0.0))) < 1e-9
    # Through select: the robot heading east keeps going east; heading west, it goes west.
    cands = with_paths([east.tolist(), west.tolist()])
    assert sim_lidar_selector().select(make_context(cands, AllUnknown(), pose=Pose(0, 0, 0, 0.0))).candidate.number == 1
    assert sim_lidar_selector().select(make_context(cands, AllUnknown(), pose=Pose(0, 0, 0, math.pi))).candidate.number == 2


def test_exploring_direction_follows_the_motion():
    sel = sim_lidar_selector()
    c = with_paths([[(0.0, 0.0), (1.0, 0.0)]])
    sel.select(make_context(c, AllUnknown(), pose=Pose(0.0, 0.0, 0.0, 0.0)))
    assert sel.exploring_direction == 0.0
    sel.select(make_context(c, AllUnknown(), pose=Pose(0.0, 2.0, 0.0, 0.0)))  # moved north
    assert abs(sel.exploring_direction - 0.7 * math.pi / 2) < 1e-9  # (1 - alpha) of the way
    sel.select(make_context(c, AllUnknown(), pose=Pose(0.0, 2.3, 0.0, 0.0)))  # < 0.75 m: unchanged
    assert abs(sel.exploring_direction - 0.7 * math.pi / 2) < 1e-9


def test_best_path_is_driven_to_the_horizon_only():
    xs = [0.0, 2.0, 4.0, 6.5, 9.0]
    chain = [(x, 0.0) for x in xs]
    cands = with_paths([chain[: k + 1] for k in range(1, len(chain))])
    d = sim_lidar_selector().select(make_context(cands, AllUnknown()))
    assert d.extras["leaf"] == 4  # the whole path is scored ...
    assert d.candidate.xyz[:2] == (6.5, 0.0)  # ... and driven to its first vertex beyond 6 m


def test_only_leaf_paths_are_scored():
    cands = with_paths([[(0, 0), (2, 0)], [(0, 0), (2, 0), (4, 0)], [(0, 0), (0, 2)]])
    d = sim_lidar_selector().select(make_context(cands, AllUnknown()))
    assert set(d.extras["gains"]) == {2, 3}


def test_planned_paths_without_a_graph_prefer_unknown_space():
    m = FakeMapper().free(-15, -15, 15, 15)
    m.paint(5.0, -15, 15, 15, UNKNOWN)
    cands = [cand(1, "graph", -3.0, 0.0), cand(2, "frontier", 3.0, 0.0), cand(3, "graph", 0.0, 3.0)]
    d = sim_lidar_selector().select(make_context(cands, m))
    assert d.candidate.number == 2
    g = d.extras["gains"]
    assert g[2] > g[3] and g[2] > g[1]


def test_occluded_unknown_space_does_not_count():
    m = FakeMapper(height=50.0).free(-15, -15, 15, 15)
    m.wall(-15, 4.0, 15, 4.3)
    m.paint(-15, 4.3, 15, 15, UNKNOWN)  # behind a wall to the north: rays stop at the wall
    m.paint(-15, -15, 15, -8.0, UNKNOWN)  # open to the south
    sel = sim_lidar_selector()
    north, south = sel.vertex_gains(m, np.array([(0.0, 3.0), (0.0, -3.0)]))
    assert north < south


def test_goes_to_confident_target_with_enough_observations():
    m = FakeMapper().free(-15, -15, 15, 15).paint(5.0, -15, 15, 15, UNKNOWN)
    cands = [
        cand(1, "frontier", 3.0, 0.0),
        cand(2, "object", -6.0, -2.0, label="whiteboard eraser", confidence=0.8),
    ]
    twice = make_context(cands, m, objects=[target_object(4, -6.0, -2.0, 0.8, observations=2)])
    once = make_context(cands, m, objects=[target_object(4, -6.0, -2.0, 0.8, observations=1)])
    d = VEFEPSelector().select(twice)
    assert d.candidate.number == 2 and d.extras["rule"] == "target"
    assert VEFEPSelector().select(once).candidate.number == 1  # default needs 2 observations


def test_explored_map_falls_back_and_choice_is_always_a_candidate():
    m = FakeMapper(height=50.0).free(-15, -15, 15, 15)
    m.wall(-15, -15, 15, -13).wall(-15, 13, 15, 15).wall(-15, -15, -13, 15).wall(13, -15, 15, 15)
    rng = np.random.default_rng(0)
    cands = [cand(i + 1, "graph", *rng.uniform(-8, 8, 2)) for i in range(10)]
    sel = VEFEPSelector(VEFEPConfig(lidar=LidarGainConfig(fov_down_deg=0.0, fov_up_deg=5.0, max_range_m=25.0)))
    d = sel.select(make_context(cands, m))
    assert d.extras["rule"] == "fallback"
    assert any(d.candidate is c for c in cands)


class TestVEFEPContract(SelectorContract):
    plugin_name = "vefep"
