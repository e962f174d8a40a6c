"""The shared volumetric gain (cogexplore.core.volumetric): the block-wise ray march counts exactly
what casting every sample counts, GBPlanner's greedy vertex clustering, and VEFEP reusing the counts
the generator already cast (Candidate.view_gain)."""

import numpy as np
from selector_helpers import make_context
from test_vefep import AllUnknown, sim_lidar_selector, with_paths

from cogexplore.core.interfaces import Mapper
from cogexplore.core.types import Pose
from cogexplore.core.volumetric import (
    OCCUPIED_STATE,
    UNKNOWN_STATE,
    LidarGainModel,
    cluster_representatives,
    unknown_samples,
)


class RandomVoxels(Mapper):
    """A 0.1 m voxel map of random states (sparse walls, patches of unknown); counts its queries."""

    def __init__(self, seed=0, occupied=0.02):
        rng = np.random.default_rng(seed)
        self.states = rng.choice([UNKNOWN_STATE, 0, OCCUPIED_STATE], size=(200, 200, 30),
                                 p=[0.3, 0.7 - occupied, occupied]).astype(np.int8)
        self.queried = 0

    def reset(self):
        pass

    def integrate(self, scan):
        pass

    def query(self, points):
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        self.queried += p.shape[0]
        idx = np.floor(p / 0.1).astype(np.int64) + np.array([100, 100, 0])
        inside = np.all((idx >= 0) & (idx < np.array(self.states.shape)), axis=1)
        out = np.full(p.shape[0], UNKNOWN_STATE, dtype=np.int8)
        out[inside] = self.states[idx[inside, 0], idx[inside, 1], idx[inside, 2]]
        return out

    def traversability(self):
        raise NotImplementedError


def every_sample(mapper, floor_xyz, model):
    """The reference: every sample of every ray queried, unknown ones counted up to the first
    occupied sample."""
    out = []
    for p in np.asarray(floor_xyz, dtype=float):
        eye = p + np.array([0.0, 0.0, model.height_m])
        count = 0
        for d in model.directions():
            for s in model.distances():
                state = mapper.query((eye + d * s)[None])[0]
                if state == OCCUPIED_STATE:
                    break
                count += state == UNKNOWN_STATE
        out.append(count)
    return np.array(out, dtype=float)


def test_block_march_counts_exactly_what_every_sample_counts():
    model = LidarGainModel(max_range_m=9.0, fov_down_deg=10.0, fov_up_deg=10.0, height_m=0.75,
                           h_res_deg=30.0, v_res_deg=10.0, step_m=0.2)
    pts = np.array([(0.0, 0.0, 0.0), (3.3, -2.1, 0.0), (-6.0, 5.5, 0.0), (9.7, 9.9, 0.0)])
    for occupied in (0.0, 0.02, 0.3):  # open rays, some walls, walls everywhere
        m = RandomVoxels(seed=int(occupied * 100), occupied=occupied)
        assert np.array_equal(unknown_samples(m, pts, model), every_sample(m, pts, model))


def test_march_stops_querying_rays_behind_a_wall():
    model = LidarGainModel(max_range_m=20.0, height_m=0.75)
    rays = model.directions().shape[0] * model.distances().size
    walled = RandomVoxels(occupied=0.3)
    unknown_samples(walled, np.zeros((1, 3)), model)
    assert walled.queried < 0.5 * rays  # every ray meets a wall early: its far samples are never asked


def test_gbplanner_clustering_is_greedy_leaves_first():
    # Points on a line 0.3 m apart, radius 0.5: GBPlanner's greedy pass from vertex 0 gives 0's gain
    # to 1; 2 is the next without a gain and lends it to 3; then 4.
    xy = np.array([(0.3 * k, 0.0) for k in range(5)])
    assert cluster_representatives(xy, 0.5).tolist() == [0, 0, 2, 2, 4]
    # With vertex 3 a leaf, it is cast first and lends its gain to 2 and 4.
    leaf = np.array([False, False, False, True, False])
    assert cluster_representatives(xy, 0.5, leaf).tolist() == [0, 0, 3, 3, 3]


class CountingUnknown(AllUnknown):
    def __init__(self):
        self.points = []

    def query(self, points):
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        self.points.append(p)
        return super().query(p)


def test_vefep_takes_the_generators_counts_and_casts_only_the_rest():
    sel = sim_lidar_selector()
    path = [(0.0, 0.0), (3.0, 0.0), (3.0, 4.0)]
    [c2, c3] = with_paths([path[:2], path])
    # The generator cast both vertices with the same model (deliberately not the all-unknown count,
    # so that using it shows); the robot's own vertex it did not.
    c2 = c2.__class__(**{**c2.__dict__, "view_gain": (sel.gain_model, 100.0)})
    c3 = c3.__class__(**{**c3.__dict__, "view_gain": (sel.gain_model, 200.0)})
    m = CountingUnknown()
    d = sel.select(make_context([c2, c3], m, pose=Pose(0.0, 0.0, 0.0, 0.0)))
    cast = np.concatenate(m.points)
    one_view = sel.gain_model.directions().shape[0] * sel.gain_model.distances().size
    assert cast.shape[0] == one_view  # all unknown, nothing stops a ray: exactly one view was cast ...
    assert np.allclose(cast[0], (0.0, 0.0, 0.75))  # ... the robot's own
    full = sel.vertex_gains(AllUnknown(), np.zeros((1, 2)))[0]
    g, _ = sel.path_gains([np.array(path)], [np.array([full, 60.0 * 100.0, 60.0 * 200.0])], 0.0)
    assert abs(d.extras["gain"] - g[0]) <= 1e-5 * g[0]


def test_vefep_recasts_counts_from_another_lidar_model():
    sel = sim_lidar_selector()
    other = LidarGainModel(max_range_m=5.0)
    [c] = with_paths([[(0.0, 0.0), (3.0, 0.0)]])
    c = c.__class__(**{**c.__dict__, "view_gain": (other, 1.0)})
    d = sel.select(make_context([c], AllUnknown(), pose=Pose(0.0, 0.0, 0.0, 0.0)))
    full = sel.vertex_gains(AllUnknown(), np.zeros((1, 2)))[0]
    g, _ = sel.path_gains([np.array([(0.0, 0.0), (3.0, 0.0)])], [np.array([full, full])], 0.0)
    assert abs(d.extras["gain"] - g[0]) <= 1e-5 * g[0]

