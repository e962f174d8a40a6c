"""Speed-ups in the simulator that must reproduce the straightforward computation bit for bit."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from cogexplore.core.types import Pose
from cogexplore.plugins.env.sim import SimEnvironment, sensors
from cogexplore.plugins.env.sim.scene import BUILTIN_SCENE_DIR, _yaml_loader, load_yaml

REPO = Path(__file__).resolve().parents[3]


def reference_camera_to_world(model: sensors.CameraModel, pose: Pose) -> np.ndarray:
    yaw = pose.yaw + math.radians(model.yaw_offset_deg)
    pitch = math.radians(model.pitch_deg)
    fwd = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), math.sin(pitch)])
    right = np.array([math.sin(yaw), -math.cos(yaw), 0.0])
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2] = right, np.cross(fwd, right), fwd
    t[:3, 3] = [pose.x, pose.y, pose.z + model.height_m]
    return t


@pytest.mark.parametrize("pitch_deg", [0.0, -20.0, 12.5])
def test_camera_to_world_matches_the_matrix_construction(pitch_deg):
    rng = np.random.default_rng(7)
    for base in SimEnvironment().camera_models:
        model = sensors.CameraModel(**{**base.__dict__, "pitch_deg": pitch_deg})
        for _ in range(500):
            pose = Pose(*rng.uniform(-30, 30, 2), float(rng.uniform(0, 1)), float(rng.uniform(-7, 7)))
            assert model.camera_to_world(pose).tobytes() == reference_camera_to_world(model, pose).tobytes()


def test_pixel_directions_match_the_matrix_product_and_any_subset():
    rng = np.random.default_rng(3)
    for model in SimEnvironment().camera_models:
        for _ in range(50):
            pose = Pose(*rng.uniform(-30, 30, 2), 0.0, float(rng.uniform(-math.pi, math.pi)))
            render = sensors._FrameRender(None, model, model.camera_to_world(pose), None)
            d_cam, _ = sensors._pixel_rays(model)
            reference = np.matmul(d_cam, render.c2w[:3, :3].T).reshape(-1, 3)
            assert np.array_equal(render._rotate(), reference)
            pick = np.flatnonzero(rng.random(len(reference)) < 0.2)
            assert np.array_equal(render._rotate(pick), reference[pick])
            assert np.array_equal(render._rays(pick)[:, 3:], reference[pick].astype(np.float32))


def test_fast_yaml_loader_reads_what_the_python_loader_reads():
    files = sorted(BUILTIN_SCENE_DIR.glob("*.yaml")) + sorted((REPO / "cogexplore").rglob("tasks/*.yaml"))
    texts = [f.read_text() for f in files] + ["on: wall\nyes: no\nt: true\nF: FALSE\n", "k: 1e3\nd: 2024-01-01\n"]
    for text in texts:
        assert repr(load_yaml(text)) == repr(yaml.load(text, Loader=_yaml_loader()))
    with pytest.raises(yaml.YAMLError) as fast:
        load_yaml("rooms: [\n  - {id: a\n")
    with pytest.raises(yaml.YAMLError) as slow:
        yaml.load("rooms: [\n  - {id: a\n", Loader=_yaml_loader())
    assert str(fast.value) == str(slow.value)
