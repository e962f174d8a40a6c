"""The simulated open-vocabulary detector on rendered box scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogexplore.core.errors import ConfigError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import registry
from cogexplore.core.types import Pose
from cogexplore.plugins.detector.sim import SimDetector, SimDetectorConfig
from cogexplore.plugins.detector.synthetic_scene import Box, Region, SyntheticScene
from cogexplore.testing.contracts import DetectorContract

FE = np.array([4.0, 0.5, 0.35])


class TestSimDetectorContract(DetectorContract):
    plugin_name = "sim"


def make(seed: int = 0, **overrides) -> SimDetector:
    cfg = registry.make_config("detector", "sim", overrides)
    return SimDetector(cfg, PluginContext(seed=seed))


@pytest.fixture(scope="module")
def office():
    """A fire extinguisher, two look-alike red bins and a side table in a walled office."""
    scene = SyntheticScene(
        objects=[
            Box(tuple(FE), (0.3, 0.3, 0.7), "fire extinguisher"),
            Box((2.5, 2.6, 0.35), (0.4, 0.4, 0.7), "red bin"),
            Box((3.0, -2.6, 0.35), (0.4, 0.4, 0.7), "red bin"),
            Box((-0.5, -3.0, 0.3), (0.8, 0.6, 0.6), "side table"),
            Box((0.5, 3.0, 0.45), (0.5, 0.5, 0.9), "office chair"),
        ],
        walls=[
            Box((7.0, 0.0, 1.5), (0.2, 14.0, 3.0)),
            Box((0.0, 4.0, 1.5), (14.0, 0.2, 3.0)),
            Box((0.0, -4.0, 1.5), (14.0, 0.2, 3.0)),
        ],
        regions=[Region(-7, -4, 7, 4, "office")],
    )
    poses = [Pose(-1.0 + 0.25 * k, 0.3 * math.sin(k), 0.0, 0.2 * math.sin(0.7 * k)) for k in range(16)]
    return scene, [scene.observe(p) for p in poses]


def test_true_target_is_detected_and_fused_near_its_centroid(office):
    _, observations = office
    det = make(seed=1, false_positive_scale=0.0, clutter_rate=0.0)
    seen = 0
    for obs in observations + observations:
        out = det.detect(obs, ["fire extinguisher"])
        for d in out:
            assert d.label == "fire extinguisher" and d.camera in obs.cameras
            frame = obs.cameras[d.camera]
            assert d.mask.shape == frame.shape and d.mask.any()
            x0, y0, x1, y1 = d.box
            assert d.mask[y0:y1, x0:x1].sum() == d.mask.sum()  # the box bounds the mask
            assert 0.0 < d.confidence < 1.0
        seen += len(out)
    assert seen >= 8
    (track,) = det.object_points()
    assert track.label == "fire extinguisher" and track.observations == seen
    assert np.linalg.norm(track.xyz - FE) < 0.3


def test_matching_uses_synonyms_and_generic_labels_but_not_more_specific_ones(office):
    _, observations = office
    quiet = dict(false_positive_scale=0.0, clutter_rate=0.0)
    hits = {}
    for label in ["extinguisher", "chair", "armchair", "office chair", "table", "coffee table"]:
        det = make(seed=2, **quiet)
        hits[label] = sum(len(det.detect(o, [label])) for o in observations)
    assert hits["extinguisher"] > 0  # synonym
    assert hits["office chair"] > 0 and hits["chair"] > 0  # exact, and more generic than the class
    assert hits["table"] > 0  # "side table" answers a request for a table
    assert hits["coffee table"] == 0 and hits["armchair"] == 0  # more specific / different: no true hit


def test_configured_synonyms_are_true_matches():
    scene = SyntheticScene(objects=[Box((2.5, 0.0, 0.3), (0.4, 0.4, 0.6), "red bin")])
    obs = scene.observe(Pose(0.0, 0.0), cameras={"front": 0.0})
    quiet = dict(false_positive_scale=0.0, clutter_rate=0.0)

    def hits(label, **overrides):
        det = make(seed=4, **quiet, **overrides)
        return sum(len(det.detect(obs, [label])) for _ in range(20))

    assert hits("bin") > 10  # from the default table, which mirrors the simulator's classes
    assert hits("rubbish") == 0
    assert hits("rubbish", synonyms={"red bin": ["rubbish"]}) > 10


def test_detection_probability_falls_with_distance_and_area():
    def rate(center, size, n=60):
        scene = SyntheticScene(objects=[Box(center, size, "plant")])
        obs = scene.observe(Pose(0.0, 0.0), cameras={"front": 0.0})
        det = make(seed=3, clutter_rate=0.0)
        return sum(len(det.detect(obs, ["plant"])) for _ in range(n)) / n

    near, far, beyond = (
        rate((2.0, 0, 0.4), (0.5, 0.5, 0.8)),
        rate((8.0, 0, 0.4), (0.5, 0.5, 0.8)),
        rate((11.0, 0, 0.4), (0.5, 0.5, 0.8)),
    )
    big, small = rate((4.0, 0, 0.4), (0.6, 0.6, 0.8)), rate((4.0, 0, 0.1), (0.15, 0.15, 0.2))
    assert near > 0.8 > 0.4 > far > 0.0
    assert beyond == 0.0  # beyond max_range_m
    assert big > small + 0.2


def test_deterministic_for_a_seed_and_reset_restarts_the_noise(office):
    _, observations = office
    labels = ["fire extinguisher", "coffee table"]

    def run(det):
        return [
            (d.camera, d.label, round(d.confidence, 6), d.box)
            for o in observations
            for d in det.detect(o, labels)
        ]

    a, b, c = make(seed=5), make(seed=5), make(seed=6)
    first = run(a)
    assert first == run(b)
    assert first != run(c)
    a.reset()
    assert a.object_points() == []
    assert run(a) == first


def test_false_tracks_appear_with_lower_confidence_at_a_high_false_positive_setting(office):
    _, observations = office
    det = make(seed=11, false_positive_scale=3.0, clutter_rate=0.3)
    for _ in range(3):  # many frames: the same views again, with fresh noise
        for obs in observations:
            det.detect(obs, ["fire extinguisher", "coffee table"])
    tracks = det.object_points()
    true = [t for t in tracks if t.label == "fire extinguisher" and np.linalg.norm(t.xyz - FE) < 0.5]
    false = [t for t in tracks if t not in true]
    assert len(true) == 1 and len(false) >= 2
    assert any(t.label == "fire extinguisher" for t in false)  # a red bin read as the target
    assert any(t.label == "coffee table" for t in false)  # the side table read as a coffee table
    false_obs = sum(t.observations for t in false)
    false_mean = sum(t.confidence * t.observations for t in false) / false_obs
    assert true[0].confidence > false_mean + 0.1
    # ... yet the distributions overlap: some false track is at least as confident as a weak true one
    assert max(t.confidence for t in false) > true[0].confidence - 0.3


def test_a_look_alike_is_mistaken_less_often_than_the_real_thing_is_seen():
    scene = SyntheticScene(
        objects=[
            Box((3.0, 0.8, 0.35), (0.35, 0.35, 0.7), "fire extinguisher"),
            Box((3.0, -0.8, 0.35), (0.35, 0.35, 0.7), "red bin"),
        ]
    )
    obs = scene.observe(Pose(0.0, 0.0), cameras={"front": 0.0})
    ids = obs.cameras["front"].instance_ids
    assert abs(int((ids == 0).sum()) - int((ids == 1).sum())) < 10  # equally visible

    def counts(**overrides):
        det = make(seed=7, clutter_rate=0.0, **overrides)
        out = [d for _ in range(150) for d in det.detect(obs, ["fire extinguisher"])]
        true = sum(1 for d in out if d.xyz[1] > 0)
        return true, len(out) - true, out

    true, false, out = counts()
    assert false > 10 and true > 1.3 * false
    conf_true = np.mean([d.confidence for d in out if d.xyz[1] > 0])
    conf_false = np.mean([d.confidence for d in out if d.xyz[1] < 0])
    assert conf_true > conf_false
    assert counts(false_positive_scale=0.0)[1] == 0


def test_camera_selection_and_empty_labels(office):
    _, observations = office
    det = make(cameras=["left"], false_positive_scale=0.0, clutter_rate=0.0)
    out = [d for o in observations for d in det.detect(o, ["office chair"])]
    assert out and {d.camera for d in out} == {"left"}
    assert make().detect(observations[0], []) == []


def test_bad_settings_are_config_errors():
    with pytest.raises(ConfigError, match="p_detect_max"):
        registry.build("detector", {"name": "sim", "p_detect_max": 1.5}, PluginContext())
    with pytest.raises(ConfigError, match="gate_mm"):
        registry.build("detector", {"name": "sim", "fusion": {"gate_mm": 1.0}}, PluginContext())
    assert SimDetectorConfig().fusion.gate_m == 1.0


def _conf_dir():
    from pathlib import Path

    repo = Path(__file__).resolve().parents[3]
    return next(d for d in (repo / "conf", repo / "cogexplore" / "conf") if (d / "detector").is_dir())


@pytest.mark.parametrize(
    "name, cls_path", [("sim", "sim:SimDetectorConfig"), ("yolo_world", "yolo_world:YoloWorldConfig")]
)
def test_shipped_yaml_lists_every_field_with_its_default(name, cls_path):
    import dataclasses
    import importlib

    import yaml

    from cogexplore.core.registry import merge_config

    module, attr = cls_path.split(":")
    cls = getattr(importlib.import_module(f"cogexplore.plugins.detector.{module}"), attr)
    data = yaml.safe_load((_conf_dir() / "detector" / f"{name}.yaml").read_text())
    assert data.pop("name") == name
    assert set(data) == {f.name for f in dataclasses.fields(cls)}
    assert merge_config(cls, data, where=name) == cls()
