"""YOLO-World detector: clear errors without the extra, and its projection/fusion path driven by a
stand-in ``ultralytics`` module (no real weights can be downloaded here)."""

from __future__ import annotations

import importlib.util
import sys
import types

import numpy as np
import pytest

from cogexplore.core.errors import ConfigError, MissingExtraError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import Registry
from cogexplore.core.types import Pose
from cogexplore.plugins.detector.projection import box_of_mask
from cogexplore.plugins.detector.synthetic_scene import Box, SyntheticScene
from cogexplore.plugins.detector.yolo_world import YoloWorldConfig, YoloWorldDetector

TARGET = np.array([3.5, -0.4, 0.4])


class FakeBoxes:
    def __init__(self, rows):
        arr = np.array(rows, dtype=float).reshape(-1, 6)
        self.xyxy, self.conf, self.cls = arr[:, :4], arr[:, 4], arr[:, 5]


class FakeYOLOWorld:
    """Records set_classes/predict calls; answers with scripted boxes (x0, y0, x1, y1, conf, cls)."""

    instances: list["FakeYOLOWorld"] = []
    rows: list[list[float]] = []

    def __init__(self, path):
        self.path = path
        self.classes = None
        self.calls = []
        FakeYOLOWorld.instances.append(self)

    def set_classes(self, classes):
        self.classes = list(classes)

    def predict(self, image, **kwargs):
        self.calls.append((image.copy(), kwargs))
        return [types.SimpleNamespace(boxes=FakeBoxes(FakeYOLOWorld.rows))]


class FakeSAM:
    masks: list[np.ndarray] = []

    def __init__(self, path):
        self.path = path
        self.bboxes = None

    def __call__(self, image, bboxes=None, **kwargs):
        self.bboxes = bboxes
        data = np.stack(FakeSAM.masks).astype(np.float32)
        return [types.SimpleNamespace(masks=types.SimpleNamespace(data=data))]


@pytest.fixture
def fake_ultralytics(monkeypatch):
    module = types.ModuleType("ultralytics")
    module.YOLOWorld = FakeYOLOWorld
    module.SAM = FakeSAM
    monkeypatch.setitem(sys.modules, "ultralytics", module)
    FakeYOLOWorld.instances = []
    return module


@pytest.fixture
def weights(tmp_path):
    path = tmp_path / "yolov8s-worldv2.pt"
    path.write_bytes(b"not really weights")
    return str(path)


@pytest.fixture(scope="module")
def frame():
    scene = SyntheticScene(
        objects=[Box(tuple(TARGET), (0.4, 0.4, 0.8), "fire extinguisher")],
        walls=[Box((7.0, 0.0, 1.5), (0.2, 10.0, 3.0))],
    )
    return scene.observe(Pose(0.0, 0.0), cameras={"front": 0.0})


@pytest.mark.skipif(importlib.util.find_spec("ultralytics") is not None, reason="ultralytics is installed")
def test_without_ultralytics_the_error_says_what_to_install():
    with pytest.raises(MissingExtraError, match="ultralytics"):
        YoloWorldDetector(YoloWorldConfig(weights="/nonexistent.pt"), PluginContext())


def test_missing_weights_are_config_errors_naming_the_setting(fake_ultralytics, tmp_path):
    with pytest.raises(ConfigError, match="detector.weights"):
        YoloWorldDetector(YoloWorldConfig(), PluginContext())
    with pytest.raises(ConfigError, match="nope.pt"):
        YoloWorldDetector(YoloWorldConfig(weights=str(tmp_path / "nope.pt")), PluginContext())
    (tmp_path / "w.pt").write_bytes(b"x")
    with pytest.raises(ConfigError, match="sam_weights"):
        YoloWorldDetector(
            YoloWorldConfig(weights=str(tmp_path / "w.pt"), sam_weights="/no/sam.pt"), PluginContext()
        )


def test_registered_build_goes_through_the_registry(fake_ultralytics, weights):
    reg = Registry(entry_points=lambda group: [])
    reg.register("detector", "yolo_world", YoloWorldDetector)
    det = reg.build("detector", {"name": "yolo_world", "weights": weights, "conf_threshold": 0.2})
    assert isinstance(det, YoloWorldDetector) and FakeYOLOWorld.instances[-1].path == weights


def test_boxes_are_segmented_projected_and_fused(fake_ultralytics, weights, frame):
    front = frame.cameras["front"]
    x0, y0, x1, y1 = box_of_mask(front.instance_ids == 0)
    # A loose box around the target, plus a box on the far wall for a second label.
    FakeYOLOWorld.rows = [
        [x0 - 3, y0 - 3, x1 + 3, y1 + 2, 0.7, 0],
        [120, 50, 135, 65, 0.3, 1],
        [0, 0, 4, 4, 0.9, 7],
    ]
    det = YoloWorldDetector(YoloWorldConfig(weights=weights, conf_threshold=0.25), PluginContext())
    labels = ["fire extinguisher", "door"]
    for _ in range(3):
        out = det.detect(frame, labels)
    model = FakeYOLOWorld.instances[-1]
    assert model.classes == labels
    image, kwargs = model.calls[-1]
    np.testing.assert_array_equal(image, front.rgb[..., ::-1])  # ultralytics gets BGR
    assert kwargs["conf"] == 0.25 and kwargs["verbose"] is False
    assert [d.label for d in out] == ["fire extinguisher", "door"]  # class 7 is not a requested label
    fe = out[0]
    assert fe.box == (x0 - 3, y0 - 3, x1 + 3, y1 + 2) and fe.confidence == pytest.approx(0.7)
    assert np.linalg.norm(fe.xyz - TARGET) < 0.3
    tracks = {t.label: t for t in det.object_points()}
    assert tracks["fire extinguisher"].observations == 3
    assert np.linalg.norm(tracks["fire extinguisher"].xyz - TARGET) < 0.3
    assert tracks["door"].xyz[0] == pytest.approx(6.9, abs=0.1)  # on the wall
    det.reset()
    assert det.object_points() == []


def test_segment_anything_masks_are_used_when_configured(fake_ultralytics, weights, tmp_path, frame):
    front = frame.cameras["front"]
    truth = front.instance_ids == 0
    sam_path = tmp_path / "mobile_sam.pt"
    sam_path.write_bytes(b"x")
    x0, y0, x1, y1 = box_of_mask(truth)
    FakeYOLOWorld.rows = [[x0, y0, x1, y1, 0.8, 0]]
    FakeSAM.masks = [truth]
    det = YoloWorldDetector(YoloWorldConfig(weights=weights, sam_weights=str(sam_path)), PluginContext())
    (d,) = det.detect(frame, ["fire extinguisher"])
    assert det._sam.bboxes == [[x0, y0, x1, y1]]
    np.testing.assert_array_equal(d.mask, truth)
    assert np.linalg.norm(d.xyz - TARGET) < 0.3
