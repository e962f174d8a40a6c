"""Simulated sensors against analytic geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogexplore.core.types import Pose, Task
from cogexplore.plugins.env.sim import SimEnvironment
from cogexplore.plugins.env.sim.environment import SimConfig

ROOM = """
name: box
defaults: {wall_height: 3.0, wall_thickness: 0.2}
rooms:
  - {id: a, type: office, rect: [0, 0, 10, 6]}
objects:
  - {id: cab, class: cabinet, at: [6.0, 1.0]}
  - {id: fe, class: fire extinguisher, at: [9.9, 5.0], on: wall}
"""

# Two rooms split at x = 5 by a floor-to-ceiling window, joined by a door at the north end.
GLASS = """
name: glass
defaults: {wall_height: 3.0, wall_thickness: 0.2}
rooms:
  - {id: a, type: office, rect: [0, 0, 5, 8]}
  - {id: b, type: lounge, rect: [5, 0, 10, 8]}
doors:
  - {at: [5, 7.0], width: 1.2}
windows:
  - {at: [5, 3.0], width: 4.0, sill: 0.0}
objects:
  - {id: target, class: coffee table, at: [5.9, 3.0], yaw_deg: 90}
  - {id: fe, class: fire extinguisher, at: [9.9, 7.5], on: wall}
"""


def make_env(path, pose, target="fire extinguisher", **noise):
    cfg = SimConfig()
    for k, v in noise.items():
        setattr(cfg.noise, k, v)
    env = SimEnvironment(cfg)
    obs = env.reset(Task(name="t", query=f"find the {target}", target=target,
                         scene=str(path), start=pose))
    return env, obs


def test_lidar_ranges_match_walls_floor_and_ceiling(write_scene):
    env, obs = make_env(write_scene(ROOM), Pose(2.0, 4.0, 0.0, 0.0))
    scan = obs.lidar
    beams, n_az = scan.shape
    assert scan.ranges.shape == (beams * n_az,) and scan.directions.shape == (beams * n_az, 3)
    assert np.allclose(np.linalg.norm(scan.directions, axis=1), 1.0)
    assert np.allclose(scan.origin, [2.0, 4.0, 0.75])
    rng = scan.ranges.reshape(beams, n_az)
    dirs = scan.directions.reshape(beams, n_az, 3)
    h, ceiling = 0.75, 3.0
    for az_index, wall_dist in ((0, 10 - 0.1 - 2.0), (n_az // 4, 6 - 0.1 - 4.0), (n_az // 2, 2.0 - 0.1)):
        for b in range(beams):
            d = dirs[b, az_index]
            horiz = math.hypot(d[0], d[1])
            expect = wall_dist / horiz
            if d[2] < 0:
                expect = min(expect, h / -d[2])
            elif d[2] > 0:
                expect = min(expect, (ceiling - h) / d[2])
            assert rng[b, az_index] == pytest.approx(expect, abs=2e-3), (az_index, b)
    assert scan.max_range == 30.0
    assert np.isfinite(scan.ranges).all()  # a closed room: every ray hits something


def test_lidar_noise_is_seeded(write_scene):
    path = write_scene(ROOM)
    a = make_env(path, Pose(2.0, 4.0), lidar_range_std_m=0.05)[1].lidar.ranges
    b = make_env(path, Pose(2.0, 4.0), lidar_range_std_m=0.05)[1].lidar.ranges
    clean = make_env(path, Pose(2.0, 4.0))[1].lidar.ranges
    assert np.array_equal(a, b)
    assert 0.02 < np.std(a - clean) < 0.08


def test_camera_sees_known_object_with_its_instance_id_and_depth(write_scene):
    env, obs = make_env(write_scene(ROOM), Pose(2.0, 1.0, 0.0, 0.0))
    front = obs.cameras["front"]
    h, w = front.shape
    assert front.rgb.shape == (h, w, 3) and front.rgb.dtype == np.uint8
    cab = next(o for o in env.world.objects if o.id == "cab")
    fx, fy, cx, cy = front.intrinsics
    u, v = int(round(cx)), int(round(cy))
    assert front.instance_ids[v, u] == cab.index
    assert front.instance_labels[cab.index] == "cabinet"
    # The cabinet's near face is at x = 6 - 0.9 / 2; the camera at x = 2 looks along +x.
    assert front.depth[v, u] == pytest.approx(6.0 - 0.45 - 2.0, abs=1e-3)
    origin, ray = front.pixel_ray(u, v)
    hit = origin + ray * front.depth[v, u] / ray[np.argmax(np.abs(ray))] * 1.0
    assert hit[0] == pytest.approx(5.55, abs=1e-2)
    # Region channel: the cabinet stands in the office.
    assert front.region_types[int(front.region_ids[v, u])] == "office"
    # The cabinet is not in the side cameras.
    assert cab.index not in obs.cameras["left"].instance_labels
    assert cab.index not in obs.cameras["right"].instance_labels
    # The cabinet pixels carry its colour, shaded (darker or equal, same hue order).
    rgb = front.rgb[v, u].astype(int)
    assert rgb.max() <= 170 and abs(int(rgb[0]) - int(rgb[2])) < 30


def test_camera_axes_follow_opencv(write_scene):
    env, obs = make_env(write_scene(ROOM), Pose(5.0, 3.0, 0.0, math.pi / 2))
    front = obs.cameras["front"]
    rot = front.camera_to_world[:3, :3]
    assert np.allclose(rot[:, 2], [0, 1, 0], atol=1e-9)  # z forward = robot heading (+y)
    assert np.allclose(rot[:, 1], [0, 0, -1], atol=1e-9)  # y down
    assert np.allclose(rot[:, 0], [1, 0, 0], atol=1e-9)  # x right
    # The upper image half sees the ceiling, the lower half the floor, far enough out.
    assert front.depth[0, front.shape[1] // 2] < np.inf


def test_no_rear_camera_coverage(write_scene):
    env, obs = make_env(write_scene(ROOM), Pose(5.0, 3.0, 0.0, 0.0))
    assert set(obs.cameras) == {"front", "left", "right"}
    for cam in obs.cameras.values():
        h, w = cam.shape
        for u, v in ((0, 0), (w - 1, 0), (0, h - 1), (w - 1, h - 1), (w // 2, h // 2)):
            _, d = cam.pixel_ray(u, v)
            az = math.degrees(math.atan2(d[1], d[0]))
            assert abs(az) <= 135.0 + 1e-6
    # An object straight behind the robot is seen by no camera; turned around, the front one sees it.
    env2, obs2 = make_env(write_scene(ROOM), Pose(8.5, 1.0, 0.0, 0.0))
    cab = next(o for o in env2.world.objects if o.id == "cab")
    assert all(cab.index not in c.instance_labels for c in obs2.cameras.values())
    turned = env2.turn_to(math.pi).observation
    assert cab.index in turned.cameras["front"].instance_labels


def test_glass_blocks_lidar_and_motion_but_not_cameras(write_scene):
    env, obs = make_env(write_scene(GLASS), Pose(2.5, 3.0, 0.0, 0.0), target="coffee table")
    scan = obs.lidar
    beams, n_az = scan.shape
    d = scan.directions.reshape(beams, n_az, 3)
    r = scan.ranges.reshape(beams, n_az)
    mid = beams // 2  # a near-horizontal beam
    assert r[mid, 0] == pytest.approx((5.0 - 0.1 - 2.5) / math.hypot(*d[mid, 0, :2]), abs=2e-3)
    front = obs.cameras["front"]
    table = next(o for o in env.world.objects if o.id == "target")
    assert table.index in front.instance_labels
    ys, xs = np.nonzero(front.instance_ids == table.index)
    assert front.depth[ys, xs].min() > 5.0 - 2.5  # seen beyond the glass
    assert "lounge" in front.region_types.values()
    res = env.move_along(np.array([[2.5, 3.0, 0.0], [8.0, 3.0, 0.0]]), 10.0)
    assert res.blocked and not res.reached_end
    stop = res.observation.pose.x
    assert 5.0 - 0.1 - 0.35 - 0.1 <= stop <= 5.0 - 0.1 - 0.3 + 1e-6
    assert res.distance_m == pytest.approx(stop - 2.5, abs=1e-6)
    assert res.elapsed_s == pytest.approx(res.distance_m / 1.0, abs=1e-6)
    # Success needs a line of sight that glass blocks: beside the table but behind glass fails.
    gt = env.ground_truth()
    assert not gt.is_success(Pose(4.65, 3.0))  # 0.95 m from the table, but behind the glass
    assert gt.is_success(Pose(6.0, 4.2))
    assert not gt.is_success(Pose(8.5, 6.5))  # same room, too far
    # The ground-truth path goes round through the door, not through the glass.
    path = gt.shortest_path(np.array([2.5, 3.0, 0.0]))
    assert path[:, 1].max() > 6.0
    assert gt.direct_path_m > 6.0  # vs ~2 m straight through the glass
