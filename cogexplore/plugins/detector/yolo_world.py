"""YOLO-World detector (optional extra): the paper's real open-vocabulary pipeline.

Boxes come from ultralytics' YOLO-World for the current label list; each box is segmented by
Segment Anything when ``sam_weights`` is given (else by a depth band inside the box); the mask
centroid is ray-cast through the depth image and fused into tracks exactly as for the simulated
detector (:mod:`.projection`, :mod:`.fusion`). Weights are read from local files only: nothing
is downloaded.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from cogexplore.core.errors import ConfigError, MissingExtraError
from cogexplore.core.interfaces import Detector, PluginContext
from cogexplore.core.types import CameraFrame, Detection, ObjectPoint, Observation
from cogexplore.plugins.detector.fusion import FusionConfig, TrackFuser
from cogexplore.plugins.detector.projection import depth_segment_box, project_mask


@dataclass
class YoloWorldConfig:
    """Model files and thresholds of the YOLO-World detector."""

    # Local path of the YOLO-World weights (e.g. yolov8s-worldv2.pt); required.
    weights: str = ""
    # Local path of Segment Anything weights (sam_b.pt, mobile_sam.pt); "" = depth-band masks.
    sam_weights: str = ""
    # Torch device for both models ("cpu", "cuda:0").
    device: str = "cpu"
    # YOLO-World score threshold.
    conf_threshold: float = 0.1
    # Non-maximum-suppression IoU threshold.
    iou_threshold: float = 0.5
    # Inference image size (pixels, longer side).
    image_size: int = 640
    # Depth band (m) around the box's central depth kept by the depth-band segmentation.
    depth_band_m: float = 0.35
    # Projections farther than this (m) are discarded.
    max_range_m: float = 10.0
    # Use the median mask depth when the centroid pixel has no valid depth.
    fallback_to_mask_depth: bool = True
    # Cameras to run on (empty = all cameras of the observation).
    cameras: list[str] = field(default_factory=list)
    # Track association and confidence-weighted-median filtering.
    fusion: FusionConfig = field(default_factory=FusionConfig)


def _to_numpy(x: Any) -> np.ndarray:
    if hasattr(x, "detach"):
        x = x.detach()
    if hasattr(x, "cpu"):
        x = x.cpu()
    if hasattr(x, "numpy"):
        x = x.numpy()
    return np.asarray(x)


class YoloWorldDetector(Detector):
    """YOLO-World boxes + SAM (or depth-band) masks, projected and fused into tracks."""

    Config = YoloWorldConfig

    def __init__(self, config: YoloWorldConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        self.fuser = TrackFuser(self.config.fusion)
        self._classes: list[str] | None = None
        self._model, self._sam = self._load_models()
        self.last_detections: list[Detection] = []

    # -- models ----------------------------------------------------------------------------------
    @staticmethod
    def _import_ultralytics() -> Any:
        try:
            return importlib.import_module("ultralytics")
        except ImportError as e:
            raise MissingExtraError(
                "detector=yolo_world", "yolo", f"ultralytics is not importable: {e}; pip install ultralytics"
            ) from None

    def _load_models(self) -> tuple[Any, Any]:
        ultralytics = self._import_ultralytics()
        c = self.config
        if not c.weights:
            raise ConfigError(
                "detector=yolo_world: no weights file; set detector.weights=/path/to/yolov8s-worldv2.pt "
                "(a local file: weights are never downloaded)"
            )
        for key in ("weights", "sam_weights"):
            path = getattr(c, key)
            if path and not Path(path).expanduser().is_file():
                raise ConfigError(
                    f"detector=yolo_world: {key} '{path}' is not a file; set detector.{key} to a local path"
                )
        try:
            model = ultralytics.YOLOWorld(str(Path(c.weights).expanduser()))
            sam = ultralytics.SAM(str(Path(c.sam_weights).expanduser())) if c.sam_weights else None
        except Exception as e:  # a corrupt or wrong weights file: name it, not a deep traceback
            raise ConfigError(
                f"detector=yolo_world: could not load the model weights: {type(e).__name__}: {e}"
            ) from e
        for m in (model, sam):
            if m is not None and hasattr(m, "to") and c.device:
                try:
                    m.to(c.device)
                except Exception as e:
                    raise ConfigError(f"detector=yolo_world: device '{c.device}' unusable: {e}") from e
        return model, sam

    def reset(self) -> None:
        self.fuser.reset()
        self.last_detections = []

    # -- stages ----------------------------------------------------------------------------------
    def predict_boxes(
        self, frame: CameraFrame, labels: list[str]
    ) -> list[tuple[tuple[int, int, int, int], float, str]]:
        """YOLO-World boxes (x0, y0, x1, y1), scores and labels for one frame."""
        if self._classes != labels:
            self._model.set_classes(list(labels))
            self._classes = list(labels)
        bgr = np.ascontiguousarray(frame.rgb[..., ::-1])
        c = self.config
        results = self._model.predict(
            bgr, conf=c.conf_threshold, iou=c.iou_threshold, imgsz=c.image_size, verbose=False
        )
        out = []
        for result in results or []:
            boxes = getattr(result, "boxes", None)
            if boxes is None:
                continue
            xyxy, conf, cls = _to_numpy(boxes.xyxy), _to_numpy(boxes.conf), _to_numpy(boxes.cls)
            for b, s, k in zip(xyxy.reshape(-1, 4), conf.reshape(-1), cls.reshape(-1)):
                k = int(k)
                if 0 <= k < len(labels):
                    box = (int(np.floor(b[0])), int(np.floor(b[1])), int(np.ceil(b[2])), int(np.ceil(b[3])))
                    out.append((box, float(s), labels[k]))
        return out

    def segment(self, frame: CameraFrame, boxes: list[tuple[int, int, int, int]]) -> list[np.ndarray]:
        """One (H, W) bool mask per box: Segment Anything when configured, else a depth band."""
        h, w = frame.shape
        if self._sam is None or not boxes:
            return [depth_segment_box(frame, b, self.config.depth_band_m) for b in boxes]
        bgr = np.ascontiguousarray(frame.rgb[..., ::-1])
        results = self._sam(bgr, bboxes=[list(b) for b in boxes], verbose=False)
        data = (
            _to_numpy(results[0].masks.data)
            if results and getattr(results[0], "masks", None) is not None
            else None
        )
        masks = []
        for k, b in enumerate(boxes):
            if data is None or k >= len(data):
                masks.append(depth_segment_box(frame, b, self.config.depth_band_m))
                continue
            m = data[k] > 0.5
            if m.shape != (h, w):
                import cv2

                m = cv2.resize(m.astype(np.uint8), (w, h), interpolation=cv2.INTER_NEAREST) > 0
            masks.append(m)
        return masks

    def detect(self, observation: Observation, labels: list[str]) -> list[Detection]:
        labels = [str(lbl) for lbl in labels if str(lbl).strip()]
        out: list[Detection] = []
        if labels:
            for name in self.config.cameras or sorted(observation.cameras):
                frame = observation.cameras.get(name)
                if frame is None:
                    continue
                found = self.predict_boxes(frame, labels)
                masks = self.segment(frame, [b for b, _, _ in found])
                for (box, score, label), mask in zip(found, masks):
                    xyz = project_mask(
                        frame, mask, self.config.max_range_m, self.config.fallback_to_mask_depth
                    )
                    out.append(Detection(label, score, frame.name, box, mask, xyz))
        for det in out:
            if det.xyz is not None:
                self.fuser.update(det.label, det.xyz, det.confidence)
        self.last_detections = out
        return out

    def object_points(self) -> list[ObjectPoint]:
        return self.fuser.object_points()
