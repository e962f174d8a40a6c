"""Camera rendering (lazy frames, cameras of different sizes, lazy shading) and the per-world ground-truth cache of the simulator."""

from __future__ import annotations

import copy
import dataclasses
import math
import pickle

import numpy as np

from cogexplore.core.types import Pose, Task
from cogexplore.plugins.env.sim import SimEnvironment
from cogexplore.plugins.env.sim.groundtruth import SimGroundTruth
from cogexplore.plugins.env.sim.sensors import (
    GLASS_TINT,
    CameraModel,
    SimCameraFrame,
    render_camera,
    render_cameras,
)

# Two rooms split at x = 5 by a window, joined by a door; objects on both sides.
SCENE = """
name: batch
defaults: {wall_height: 3.0, wall_thickness: 0.2}
rooms:
  - {id: a, type: office, rect: [0, 0, 5, 8]}
  - {id: b, type: lounge, rect: [5, 0, 10, 8]}
doors:
  - {at: [5, 7.0], width: 1.2}
windows:
  - {at: [5, 3.0], width: 4.0, sill: 0.0}
objects:
  - {id: table, class: coffee table, at: [5.9, 3.0], yaw_deg: 90}
  - {id: cab, class: cabinet, at: [1.0, 6.5]}
  - {id: fe, class: fire extinguisher, at: [9.9, 7.5], on: wall}
"""

FIELDS = ("depth", "instance_ids", "region_ids", "camera_to_world")


def make_env(path):
    env = SimEnvironment()
    obs = env.reset(Task(name="t", query="find the coffee table", target="coffee table", scene=str(path),
                         start=Pose(2.5, 3.0, 0.0, 0.0)))
    return env, obs


def test_batched_cameras_of_different_sizes_match_single_renders(write_scene):
    env, _ = make_env(write_scene(SCENE))
    models = [CameraModel("wide", 0.0, 0.0, 100.0, 64, 48, 0.7, 40.0),
              CameraModel("small", 90.0, -10.0, 60.0, 32, 20, 0.9, 40.0),
              CameraModel("far-limited", 200.0, 5.0, 90.0, 40, 30, 0.5, 3.0)]
    pose = Pose(2.5, 3.0, 0.0, 0.4)
    batch = render_cameras(env.world, pose, models)
    assert [f.name for f in batch] == [m.name for m in models]
    for model, frame in zip(models, batch):
        alone = render_camera(env.world, pose, model)
        assert frame.shape == (model.height, model.width)
        for name in FIELDS:
            assert np.array_equal(getattr(frame, name), getattr(alone, name)), (model.name, name)
        assert np.array_equal(frame.rgb, alone.rgb)
        assert frame.instance_labels == alone.instance_labels and frame.region_types == alone.region_types
    # The depth limit is per camera: beyond 3 m the third camera sees nothing.
    far = batch[2].depth
    assert np.all(far[np.isfinite(far)] <= 3.0) and np.isinf(far).any()
    assert np.isinf(batch[0].depth).sum() < np.isinf(far).sum()


def test_frames_are_cast_on_first_read_and_shaded_once(write_scene, monkeypatch):
    env, _ = make_env(write_scene(SCENE))
    calls = []
    cast = type(env.world).cast_rays
    monkeypatch.setattr(type(env.world), "cast_rays",
                        lambda self, which, rays: calls.append((which, len(rays))) or cast(self, which, rays))
    obs = env.observe()
    cams = obs.cameras
    # Only the lidar is cast while no camera array has been read; the shape is known without a render.
    assert [c[0] for c in calls] == ["lidar"]
    assert cams["front"].shape == (120, 160)
    assert [c[0] for c in calls] == ["lidar"]
    n_pixels = cams["front"].depth.size
    assert calls[1:] == [("camera", n_pixels)]
    ids, regions = cams["front"].instance_ids, cams["front"].region_ids
    assert ids.shape == regions.shape == (120, 160) and calls[1:] == [("camera", n_pixels)]
    # No glass cast until an image is read, then one per camera, once.
    front = cams["front"].rgb
    assert front.shape == cams["front"].shape + (3,) and front.dtype == np.uint8
    assert [c for c in calls if c[0] == "glass"] == [("glass", n_pixels)]
    assert cams["front"].rgb is front
    left, right = cams["left"].rgb, cams["right"].rgb
    assert [c[0] for c in calls[1:]] == ["camera", "glass", "camera", "glass", "camera", "glass"]
    assert left.std() > 0 and right.std() > 0


def test_glass_tints_the_lazily_shaded_image(write_scene):
    """Seen through the window, the lounge looks as through an opening of the same size, blended
    with the glass tint; depth and ids are the same."""
    env, obs = make_env(write_scene(SCENE))
    opening = SCENE.replace("windows:\n  - {at: [5, 3.0], width: 4.0, sill: 0.0}",
                            "  - {at: [5, 3.0], width: 4.0, height: 3.5}")
    assert "windows" not in opening
    env_open, obs_open = make_env(write_scene(opening, name="open"))
    glass, open_ = obs.cameras["front"], obs_open.cameras["front"]
    # Same surfaces (the wall is split differently: depths agree but at a few edge pixels).
    same = np.isclose(glass.depth, open_.depth, atol=1e-4) & (glass.instance_ids == open_.instance_ids)
    assert same.mean() > 0.99
    through = same & (glass.region_ids == 1) & (open_.region_ids == 1)  # the lounge, through the window
    assert through.sum() > 100
    expected = 0.8 * open_.rgb[through].astype(float) + 0.2 * GLASS_TINT
    assert np.abs(glass.rgb[through].astype(float) - expected).max() <= 2.0
    # Surfaces in front of the window's plane (x = 4.9, 2.4 m ahead along the optical axis) are untinted.
    before = same & (glass.depth < 2.39)
    assert before.sum() > 1000
    assert np.array_equal(glass.rgb[before], open_.rgb[before])


def test_lazy_frame_copies_pickles_and_replaces_with_its_image(write_scene):
    env, obs = make_env(write_scene(SCENE))
    frame = env.observe().cameras["front"]
    assert isinstance(frame, SimCameraFrame)
    clone = pickle.loads(pickle.dumps(frame))
    deep = copy.deepcopy(frame)
    replaced = dataclasses.replace(frame, name="other")
    for other in (clone, deep, replaced):
        assert np.array_equal(other.rgb, frame.rgb)
        assert np.array_equal(other.depth, frame.depth)
    assert replaced.name == "other"
    # Assigning an image replaces the lazy one.
    frame.rgb = np.zeros_like(frame.rgb)
    assert not frame.rgb.any()


def test_region_lookup_by_separate_coordinates_matches_points(write_scene):
    env, _ = make_env(write_scene(SCENE))
    world = env.world
    rng = np.random.default_rng(3)
    pts = rng.uniform(-3.0, 13.0, size=(500, 2))
    got = world.region_at_xy(pts[:, 0], pts[:, 1])
    assert np.array_equal(got, world.region_at(pts))
    assert set(np.unique(got)) == {-1, 0, 1}
    assert int(world.region_at(np.array([7.0, 4.0]))) == 1 and world.region_at(np.array([7.0, 4.0])).shape == ()
    inside = (pts[:, 0] > 0.05) & (pts[:, 0] < 4.95) & (pts[:, 1] > 0.05) & (pts[:, 1] < 7.95)
    assert np.all(got[inside] == 0)


def test_ground_truth_region_and_tree_are_built_once_per_world(write_scene, monkeypatch):
    env, _ = make_env(write_scene(SCENE))
    world = env.world
    first = env.ground_truth()
    built = []
    original = SimGroundTruth._success_region
    monkeypatch.setattr(SimGroundTruth, "_success_region", lambda self: built.append(1) or original(self))
    start = Pose(2.5, 3.0, 0.0, 0.0)
    again = SimGroundTruth(world, "coffee table", start, first.radius, first.eye_height)
    assert not built and again.success_region is first.success_region
    assert again.geodesic_distance(np.array([1.0, 1.0, 0.0])) == first.geodesic_distance(np.array([1.0, 1.0, 0.0]))
    other_start = SimGroundTruth(world, "coffee table", Pose(8.0, 6.0, 0.0, 0.0), first.radius, first.eye_height)
    assert not built and other_start.direct_path_m < first.direct_path_m  # per-start values are not shared
    wider = SimGroundTruth(world, "coffee table", start, first.radius + 0.5, first.eye_height)
    assert built == [1] and wider.success_region.sum() > first.success_region.sum()
    assert not first.success_region.flags.writeable
    assert math.isfinite(wider.direct_path_m)
