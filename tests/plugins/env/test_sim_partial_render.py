"""Partial camera renders: ``SimCameraFrame.visible_instances`` casts only the rays in the projected
boxes of the requested objects, and must read exactly what the full render reads."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from cogexplore.core.grid import FREE
from cogexplore.core.types import CameraFrame, Pose
from cogexplore.plugins.env.sim import SimEnvironment, sensors
from cogexplore.plugins.env.sim.sensors import (
    NEAR_M,
    SimCameraFrame,
    projected_box,
    projected_boxes,
    render_cameras,
)

SCENES = ["office1", "office2", "school", "procedural:office:3"]


def sample_poses(world, n_free: int, n_near: int, seed: int) -> list[Pose]:
    """Random free poses, plus poses close to objects (which then straddle some camera's image
    plane or fill a frame) with random headings."""
    rng = np.random.default_rng(seed)
    free = np.argwhere((world.grid.cells == FREE) & world.main_component)
    xy = world.grid.index_to_world(free[:, 0], free[:, 1])
    poses = [Pose(float(x), float(y), 0.0, float(rng.uniform(-math.pi, math.pi)))
             for x, y in xy[rng.choice(len(xy), n_free, replace=False)]]
    objects = [world.objects[i] for i in rng.choice(len(world.objects), n_near, replace=False)]
    for o in objects:
        d = np.hypot(xy[:, 0] - o.x, xy[:, 1] - o.y)
        x, y = xy[int(np.argmin(d))]
        poses.append(Pose(float(x), float(y), 0.0, float(rng.uniform(-math.pi, math.pi))))
    return poses


@pytest.fixture(scope="module", params=SCENES)
def scene(request):
    env = SimEnvironment()
    world = env.load(request.param)
    return world, env.camera_models, sample_poses(world, 30, 20, seed=len(request.param))


def test_projected_boxes_hold_every_pixel_of_their_object(scene):
    world, models, poses = scene
    vertices = world.object_vertices()
    everything = list(range(len(world.objects)))
    cases = {"box": 0, "none": 0, "clipped": 0}
    for pose in poses:
        for frame, model in zip(render_cameras(world, pose, models), models):
            ids = frame.instance_ids
            boxes = projected_boxes(world, model, frame.camera_to_world, everything)
            for i, box in zip(everything, boxes):
                cam = (vertices[i] - frame.camera_to_world[:3, 3]) @ frame.camera_to_world[:3, :3]
                straddles = (cam[:, 2] < NEAR_M).any() and (cam[:, 2] >= NEAR_M).any()
                assert box == projected_box(vertices[i], model, frame.camera_to_world) or not straddles
                vs, us = np.nonzero(ids == i)
                if box is None:
                    cases["none"] += 1
                    assert us.size == 0, (world.scene.name, pose, model.name, i)
                    continue
                cases["box"] += 1
                cases["clipped"] += bool(straddles and us.size)
                x0, y0, x1, y1 = box
                assert 0 <= x0 < x1 <= model.width and 0 <= y0 < y1 <= model.height
                if us.size:
                    assert x0 <= us.min() and us.max() < x1 and y0 <= vs.min() and vs.max() < y1, \
                        (world.scene.name, pose, model.name, i, box)
    # The sample exercises culling, plain boxes and near-plane clipping of visible objects.
    assert cases["none"] > 0 and cases["box"] > 0 and cases["clipped"] > 0, cases


@pytest.mark.parametrize("noise_m", [0.0, 0.05])
def test_visible_instances_read_exactly_what_the_full_render_reads(scene, noise_m):
    world, models, poses = scene
    classes = sorted({o.cls for o in world.objects})
    some = set(classes[::3])
    checked = 0
    rng_fast, rng_full = np.random.default_rng(7), np.random.default_rng(7)
    for pose in poses:
        fast = render_cameras(world, pose, models, rng_fast, noise_m)
        full = render_cameras(world, pose, models, rng_full, noise_m)
        for f, g in zip(fast, full):
            assert f.shape == g.shape
            g.depth  # noqa: B018 - renders g in full, so it answers from its arrays
            for accept in (lambda c: True, lambda c: c in some):
                got = f.visible_instances(accept)
                want = CameraFrame.visible_instances(g, accept)
                assert [(p.instance_id, p.label) for p in got] == [(p.instance_id, p.label) for p in want]
                for p in got:
                    x0, y0, x1, y1 = p.box
                    assert np.array_equal(p.instance_ids, g.instance_ids[y0:y1, x0:x1])
                    assert np.array_equal(p.depth, g.depth[y0:y1, x0:x1])
                    assert np.array_equal(p.full_mask(g.shape), g.instance_ids == p.instance_id)
                    checked += 1
            assert "_depth" not in f.__dict__ or f.__dict__["_depth"] is None  # still not fully rendered
            # Reading the fast frame's arrays afterwards renders them exactly as well.
            assert np.array_equal(f.depth, g.depth) and np.array_equal(f.instance_ids, g.instance_ids)
            assert np.array_equal(f.region_ids, g.region_ids) and f.instance_labels == g.instance_labels
    # The noise was drawn when the frames were made, whatever was read later.
    assert rng_fast.random() == rng_full.random()
    assert checked > 50


def test_partial_render_casts_fewer_rays_and_pickles_in_full(write_scene, monkeypatch):
    path = write_scene("""
        name: partial
        defaults: {wall_height: 3.0, wall_thickness: 0.2}
        rooms:
          - {id: a, type: office, rect: [0, 0, 8, 6]}
        objects:
          - {id: fe, class: fire extinguisher, at: [5.0, 3.0], on: floor}
          - {id: cab, class: cabinet, at: [5.0, 1.0]}
    """)
    env = SimEnvironment()
    world = env.load(str(path))
    calls = []
    cast = type(world).cast_rays
    monkeypatch.setattr(type(world), "cast_rays",
                        lambda self, which, rays: calls.append((which, len(rays))) or cast(self, which, rays))
    frame = render_cameras(world, Pose(2.0, 3.0, 0.0, 0.0), env.camera_models)[0]
    assert isinstance(frame, SimCameraFrame) and not calls
    found = frame.visible_instances(lambda c: c == "fire extinguisher")
    assert [p.label for p in found] == ["fire extinguisher"]
    assert len(calls) == 1 and 0 < calls[0][1] < 0.2 * 160 * 120
    assert frame.visible_instances(lambda c: c == "sofa") == [] and len(calls) == 1  # none in view: no cast
    clone = pickle.loads(pickle.dumps(frame))
    assert type(clone) is SimCameraFrame and clone.depth.shape == (120, 160)
    assert np.array_equal(clone.instance_ids, frame.instance_ids) and clone.rgb.shape == (120, 160, 3)
    assert found[0].instance_id in clone.instance_labels
    # Once the arrays exist the frame answers from them; with partial renders off it always does.
    n = len(calls)
    again = frame.visible_instances(lambda c: c == "fire extinguisher")
    assert len(calls) == n and again[0].box == (0, 0, 160, 120)
    monkeypatch.setattr(sensors, "PARTIAL_RENDERS", False)
    other = render_cameras(world, Pose(2.0, 3.0, 0.0, 0.0), env.camera_models)[0]
    full = other.visible_instances(lambda c: c == "fire extinguisher")
    assert calls[-1] == ("camera", 160 * 120) and full[0].box == (0, 0, 160, 120)
    assert np.array_equal(full[0].full_mask((120, 160)), found[0].full_mask((120, 160)))
