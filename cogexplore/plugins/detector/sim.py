"""Simulated open-vocabulary detector over simulated CameraFrames.

It plays YOLO-World + Segment Anything using the frames' instance ids: a visible instance whose
class matches a requested label is detected with a probability that falls with distance and with
visible pixel area; visible instances of confusable classes (a red bin for a fire extinguisher, a
side table for a coffee table) and random clutter produce false positives; confidences of true and
false detections are drawn from overlapping distributions. The instance's visible pixels are the
mask. Detections are projected to 3D through the depth image and fused into tracks (see
:mod:`.projection` and :mod:`.fusion`). All randomness comes from the episode seed.

Frames are asked only for the instances of classes that can match a requested label
(:meth:`CameraFrame.visible_instances`), so a lazy simulator frame renders just the pixels around
them; only clutter, which needs the background, reads a whole frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from cogexplore.core.interfaces import Detector, PluginContext
from cogexplore.core.labels import canonical_label, query_class_score
from cogexplore.core.types import CameraFrame, Detection, InstancePixels, ObjectPoint, Observation
from cogexplore.plugins.detector.fusion import FusionConfig, TrackFuser
from cogexplore.plugins.detector.projection import box_of_mask, depth_segment_box, project_mask

#: Object class -> {requested label it can be mistaken for: weight in [0, 1]}. Besides the paper's
#: examples (a red bin read as a fire extinguisher, a side table as a coffee table) it covers the
#: look-alikes of the built-in simulator's classes.
DEFAULT_CONFUSIONS: dict[str, dict[str, float]] = {
    "red bin": {"fire extinguisher": 0.6},
    "fire alarm": {"fire extinguisher": 0.4},
    "exit sign": {"fire extinguisher": 0.15},
    "vending machine": {"fire extinguisher": 0.2},
    "trash can": {"fire extinguisher": 0.1, "red bin": 0.3},
    "fire extinguisher": {"red bin": 0.3, "fire alarm": 0.2},
    "side table": {"coffee table": 0.6},
    "end table": {"coffee table": 0.5},
    "table": {"coffee table": 0.35, "desk": 0.3},
    "desk": {"coffee table": 0.25, "table": 0.3},
    "bench": {"coffee table": 0.3, "sofa": 0.2},
    "coffee table": {"table": 0.3, "desk": 0.2},
    "chair": {"office chair": 0.5},
    "stool": {"chair": 0.4, "office chair": 0.2},
    "armchair": {"office chair": 0.35, "sofa": 0.3},
    "office chair": {"chair": 0.3},
    "cabinet": {"bookshelf": 0.3},
    "filing cabinet": {"bookshelf": 0.3, "cabinet": 0.3},
    "locker": {"bookshelf": 0.2, "cabinet": 0.3},
    "shelf": {"bookshelf": 0.5},
    "bookshelf": {"cabinet": 0.2},
    "projector screen": {"whiteboard": 0.4},
    "blackboard": {"whiteboard": 0.3},
    "poster": {"whiteboard": 0.3},
    "whiteboard": {"projector screen": 0.3},
    "marker": {"whiteboard eraser": 0.3},
    "book": {"whiteboard eraser": 0.3},
    "stapler": {"whiteboard eraser": 0.3},
    "box": {"whiteboard eraser": 0.15},
    "monitor": {"tv": 0.4, "laptop": 0.2},
    "tv": {"monitor": 0.4},
    "tree": {"plant": 0.4},
    "refrigerator": {"cabinet": 0.2},
}

#: Object class -> extra words that name it (a request for the word is a true match). Mirrors the
#: built-in simulator's class table; core.labels.SYNONYM_GROUPS covers the general vocabulary.
DEFAULT_SYNONYMS: dict[str, list[str]] = {
    "fire extinguisher": ["extinguisher"],
    "fire alarm": ["alarm", "fire alarm pull station"],
    "exit sign": ["exit"],
    "red bin": ["bin", "waste basket"],
    "trash can": ["bin", "garbage can", "waste basket"],
    "desk": ["work desk"],
    "table": ["dining table", "meeting table"],
    "coffee table": ["low table"],
    "chair": ["seat"],
    "armchair": ["lounge chair"],
    "bookshelf": ["shelf"],
    "cabinet": ["storage cabinet"],
    "filing cabinet": ["file cabinet"],
    "blackboard": ["chalkboard"],
    "projector screen": ["screen"],
    "whiteboard eraser": ["dry eraser"],
    "marker": ["pen", "whiteboard marker"],
    "book": ["textbook"],
    "laptop": ["computer"],
    "monitor": ["display"],
    "bench": ["park bench"],
    "coffee machine": ["coffee maker"],
    "counter": ["kitchen counter"],
    "sink": ["washbasin"],
    "reception desk": ["front desk"],
    "water fountain": ["drinking fountain"],
    "backpack": ["bag"],
}


@dataclass
class SimDetectorConfig:
    """Noise model and fusion settings of the simulated detector."""

    # Minimum query/class similarity (core.labels.query_class_score) counted as a true match.
    match_threshold: float = 0.75
    # Instances whose median depth is beyond this (m) are never detected.
    max_range_m: float = 10.0
    # Detection probability of a close, large, exactly matching object.
    p_detect_max: float = 0.95
    # Distance (m) at which the range factor of the detection probability is one half.
    range_mid_m: float = 7.0
    # Width (m) of the logistic fall-off of the range factor.
    range_width_m: float = 1.0
    # Visible pixel area at which the area factor is one half (factor = a / (a + this)).
    area_half_px: float = 60.0
    # Instances with fewer visible pixels are never detected.
    min_pixels: int = 6
    # Multiplies every confusion weight (0 disables confusions; >1 a trigger-happy detector).
    false_positive_scale: float = 1.0
    # Object class -> {label it is mistaken for: weight}; see DEFAULT_CONFUSIONS.
    confusions: dict[str, dict[str, float]] = field(default_factory=lambda: dict(DEFAULT_CONFUSIONS))
    # Object class -> extra words that name it (true matches); see DEFAULT_SYNONYMS.
    synonyms: dict[str, list[str]] = field(default_factory=lambda: dict(DEFAULT_SYNONYMS))
    # Per camera and frame, probability of a spurious detection on random background (clutter).
    clutter_rate: float = 0.02
    # Mean confidence of a true detection of average visibility.
    conf_true_mean: float = 0.62
    # Extra true-detection confidence per unit of visibility quality above 0.5.
    conf_true_gain: float = 0.3
    # Mean confidence of a false detection.
    conf_false_mean: float = 0.4
    # Standard deviation of detection confidences (true and false overlap).
    conf_std: float = 0.12
    # Detections below this confidence are dropped (the detector's score threshold).
    min_confidence: float = 0.15
    # Use the median mask depth when the centroid pixel has no valid depth.
    fallback_to_mask_depth: bool = True
    # Cameras to run on (empty = all cameras of the observation).
    cameras: list[str] = field(default_factory=list)
    # Track association and weighted-median filtering.
    fusion: FusionConfig = field(default_factory=FusionConfig)


class SimDetector(Detector):
    """Open-vocabulary detection emulated from simulator instance ids, with a seeded noise model."""

    Config = SimDetectorConfig

    def __init__(self, config: SimDetectorConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        c = self.config
        if not 0.0 <= c.p_detect_max <= 1.0:
            raise ValueError(f"p_detect_max must be in [0, 1], got {c.p_detect_max}")
        if c.range_width_m <= 0 or c.area_half_px < 0:
            raise ValueError("range_width_m must be > 0 and area_half_px >= 0")
        self._confusions = {
            canonical_label(k): {canonical_label(lbl): float(w) for lbl, w in v.items()}
            for k, v in c.confusions.items()
        }
        self._synonyms = {
            canonical_label(k): {canonical_label(w) for w in words} for k, words in c.synonyms.items()
        }
        self._score_cache: dict[tuple[str, str], float] = {}
        self._confusion_cache: dict[tuple[str, str], float] = {}
        self._relevant_cache: dict[tuple[str, ...], Callable[[str], bool]] = {}
        self.fuser = TrackFuser(c.fusion)
        self._rng = self.rng("detect")
        self.last_detections: list[Detection] = []

    def reset(self) -> None:
        self.fuser.reset()
        self._rng = self.rng("detect")
        self.last_detections = []

    # -- model -----------------------------------------------------------------------------------
    def _score(self, label: str, cls: str) -> float:
        key = (label, cls)
        if key not in self._score_cache:
            score = query_class_score(label, cls)
            if canonical_label(label) in self._synonyms.get(canonical_label(cls), ()):
                score = max(score, 0.95)
            self._score_cache[key] = score
        return self._score_cache[key]

    def _confusion(self, label: str, cls: str) -> float:
        key = (label, cls)
        if key not in self._confusion_cache:
            row = self._confusions.get(canonical_label(cls), {})
            self._confusion_cache[key] = row.get(canonical_label(label), 0.0)
        return self._confusion_cache[key]

    def visibility(self, depth_m: float, pixels: int) -> float:
        """Quality in [0, 1]: range factor × area factor."""
        c = self.config
        range_factor = 1.0 / (1.0 + math.exp((depth_m - c.range_mid_m) / c.range_width_m))
        area_factor = pixels / (pixels + c.area_half_px) if pixels > 0 else 0.0
        return range_factor * area_factor

    def _confidence(self, true: bool, quality: float) -> float:
        c = self.config
        mean = c.conf_true_mean + c.conf_true_gain * (quality - 0.5) if true else c.conf_false_mean
        return float(np.clip(self._rng.normal(mean, c.conf_std), 0.01, 0.99))

    # -- detection -------------------------------------------------------------------------------
    def detect(self, observation: Observation, labels: list[str]) -> list[Detection]:
        labels = [str(lbl) for lbl in labels if str(lbl).strip()]
        names = self.config.cameras or sorted(observation.cameras)
        out: list[Detection] = []
        if labels:
            for name in names:
                frame = observation.cameras.get(name)
                if frame is not None:
                    out.extend(self._detect_frame(frame, labels))
        for det in out:
            if det.xyz is not None:
                self.fuser.update(det.label, det.xyz, det.confidence)
        self.last_detections = out
        return out

    def _relevant(self, labels: list[str]) -> Callable[[str], bool]:
        """Predicate on object classes: can an instance of the class be detected as one of ``labels``
        (a true match or a confusion)? Instances of other classes draw no random numbers."""
        c = self.config
        key = tuple(labels)
        if key in self._relevant_cache:
            return self._relevant_cache[key]
        verdict: dict[str, bool] = {}

        def accept(cls: str) -> bool:
            if cls not in verdict:
                verdict[cls] = any(
                    self._score(lbl, cls) >= c.match_threshold or self._confusion(lbl, cls) > 0.0
                    for lbl in labels
                )
            return verdict[cls]

        self._relevant_cache = {key: accept}  # the labels rarely change within an episode
        return accept

    def _detect_frame(self, frame: CameraFrame, labels: list[str]) -> list[Detection]:
        c = self.config
        out: list[Detection] = []
        # Only the instances of relevant classes, in ascending id order; a simulated frame renders
        # just the pixels around them (CameraFrame.visible_instances).
        for inst in frame.visible_instances(self._relevant(labels)):
            local = inst.mask
            count = int(np.count_nonzero(local))
            if count < c.min_pixels:
                continue
            cls = inst.label
            d = inst.depth[local]
            d = d[np.isfinite(d)]
            if d.size == 0 or float(np.median(d)) > c.max_range_m:
                continue
            quality = self.visibility(float(np.median(d)), count)
            best: tuple[float, str] | None = None
            for label in labels:
                score = self._score(label, cls)
                if score >= c.match_threshold:
                    p, true = c.p_detect_max * quality * score, True
                else:
                    w = self._confusion(label, cls)
                    if w <= 0.0:
                        continue
                    p, true = min(1.0, c.false_positive_scale * w * quality), False
                if self._rng.random() < p:
                    conf = self._confidence(true, quality)
                    if conf >= c.min_confidence and (best is None or conf > best[0]):
                        best = (conf, label)
            if best is not None:  # one box per instance, as after non-maximum suppression
                out.append(self._make(_cut_to(frame, inst), best[1], best[0], inst.full_mask(frame.shape)))
        if c.clutter_rate > 0 and self._rng.random() < c.clutter_rate:
            det = self._clutter(frame, labels)
            if det is not None:
                out.append(det)
        return out

    def _clutter(self, frame: CameraFrame, labels: list[str]) -> Detection | None:
        c = self.config
        valid = np.isfinite(frame.depth) & (frame.depth <= c.max_range_m)
        if frame.instance_ids is not None:
            valid &= frame.instance_ids < 0
        vs, us = np.nonzero(valid)
        if us.size == 0:
            return None
        k = int(self._rng.integers(us.size))
        half = int(self._rng.integers(3, 10))
        box = (us[k] - half, vs[k] - half, us[k] + half + 1, vs[k] + half + 1)
        mask = depth_segment_box(frame, box)
        if mask.sum() < c.min_pixels:
            return None
        label = labels[int(self._rng.integers(len(labels)))]
        conf = self._confidence(False, 0.5)
        if conf < c.min_confidence:
            return None
        return self._make(frame, label, conf, mask)

    def _make(self, frame: CameraFrame, label: str, confidence: float, mask: np.ndarray) -> Detection:
        box = box_of_mask(mask) or (0, 0, 0, 0)
        xyz = project_mask(
            frame,
            mask,
            max_range_m=self.config.max_range_m,
            fallback_to_mask_depth=self.config.fallback_to_mask_depth,
        )
        return Detection(label=label, confidence=confidence, camera=frame.name, box=box, mask=mask, xyz=xyz)

    def object_points(self) -> list[ObjectPoint]:
        return self.fuser.object_points()


def _cut_to(frame: CameraFrame, inst: InstancePixels) -> CameraFrame:
    """A frame with ``frame``'s camera whose depth is known only inside the instance's box (inf
    elsewhere): all that projecting the instance's mask reads (its pixels and the centroid pixel,
    which lies in the mask's bounding box), without rendering the rest of a lazy frame."""
    h, w = frame.shape
    x0, y0, x1, y1 = inst.box
    if (x0, y0, x1, y1) == (0, 0, w, h):
        depth = inst.depth
    else:
        depth = np.full((h, w), np.inf, dtype=np.float32)
        depth[y0:y1, x0:x1] = inst.depth
    return CameraFrame(
        name=frame.name,
        rgb=None,
        depth=depth,
        intrinsics=frame.intrinsics,
        camera_to_world=frame.camera_to_world,
    )
