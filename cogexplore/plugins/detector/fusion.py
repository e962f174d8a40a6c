"""Fusing 3D projections into object tracks with a confidence-weighted median filter.

Each projected detection is associated with the nearest track of the same (canonical) label
within a distance gate, or starts a new track. A track's position is the per-axis weighted median
of its recent projections, weights being the detection confidences, so a single wild projection
(a centroid that fell on the background) cannot drag it. Its confidence is the mean detection
confidence over all its observations.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from cogexplore.core.labels import canonical_label
from cogexplore.core.types import ObjectPoint

#: Canonical label of a detection label, memoised: fusion compares keys for every track on every update.
_label_key = lru_cache(maxsize=4096)(canonical_label)


@dataclass
class FusionConfig:
    """Settings of the track fusion."""

    # A projection joins the nearest same-label track whose estimate is within this distance (m).
    gate_m: float = 1.0
    # Projections kept per track for the weighted median (the filter window).
    history: int = 30
    # Two same-label tracks whose estimates come closer than this (m) are merged.
    merge_m: float = 0.5
    # Tracks with fewer observations are not reported by object_points().
    min_observations: int = 1


def weighted_median(values: np.ndarray, weights: np.ndarray) -> float:
    """The value at which the cumulative weight first reaches half the total (lower median)."""
    values = np.asarray(values, dtype=float)
    weights = np.clip(np.asarray(weights, dtype=float), 0.0, None)
    if values.size == 0:
        raise ValueError("weighted_median of no values")
    if not np.any(weights > 0):
        weights = np.ones_like(values)
    order = np.argsort(values, kind="stable")
    cum = np.cumsum(weights[order])
    idx = int(np.searchsorted(cum, 0.5 * cum[-1], side="left"))
    return float(values[order][min(idx, values.size - 1)])


def weighted_median_point(points: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Per-axis weighted median of (N, D) points."""
    points = np.asarray(points, dtype=float)
    return np.array([weighted_median(points[:, k], weights) for k in range(points.shape[1])])


@dataclass(eq=False)  # identity semantics: tracks are compared and removed by object
class Track:
    """One fused object hypothesis."""

    track_id: int
    label: str
    points: list[np.ndarray] = field(default_factory=list)
    weights: list[float] = field(default_factory=list)
    observations: int = 0
    confidence_sum: float = 0.0
    max_confidence: float = 0.0
    xyz: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @property
    def key(self) -> str:
        return _label_key(self.label)

    @property
    def confidence(self) -> float:
        return self.confidence_sum / max(self.observations, 1)

    def add(self, xyz: np.ndarray, confidence: float, history: int) -> None:
        self.points.append(np.asarray(xyz, dtype=float).copy())
        self.weights.append(float(confidence))
        del self.points[:-history], self.weights[:-history]
        self.observations += 1
        self.confidence_sum += float(confidence)
        self.max_confidence = max(self.max_confidence, float(confidence))
        self.xyz = weighted_median_point(np.stack(self.points), np.asarray(self.weights))

    def absorb(self, other: "Track", history: int) -> None:
        self.points = (self.points + other.points)[-history:]
        self.weights = (self.weights + other.weights)[-history:]
        self.observations += other.observations
        self.confidence_sum += other.confidence_sum
        self.max_confidence = max(self.max_confidence, other.max_confidence)
        self.xyz = weighted_median_point(np.stack(self.points), np.asarray(self.weights))

    def to_object_point(self) -> ObjectPoint:
        return ObjectPoint(
            track_id=self.track_id,
            label=self.label,
            xyz=self.xyz.copy(),
            confidence=float(self.confidence),
            observations=self.observations,
        )


class TrackFuser:
    """Associates projections with tracks (label + distance gate) and filters their positions."""

    def __init__(self, config: FusionConfig | None = None) -> None:
        self.config = config or FusionConfig()
        self.tracks: list[Track] = []
        self._next_id = 1

    def reset(self) -> None:
        self.tracks = []
        self._next_id = 1

    def update(self, label: str, xyz: np.ndarray, confidence: float) -> Track:
        """Fuse one projection; returns the track it now belongs to."""
        xyz = np.asarray(xyz, dtype=float)
        key = _label_key(label)
        best, best_d = None, float(self.config.gate_m)
        for track in self.tracks:
            if track.key != key:
                continue
            d = float(np.linalg.norm(track.xyz - xyz))
            if d <= best_d:
                best, best_d = track, d
        if best is None:
            best = Track(track_id=self._next_id, label=label)
            self._next_id += 1
            self.tracks.append(best)
        best.add(xyz, confidence, self.config.history)
        return self._merge_into(best)

    def _merge_into(self, track: Track) -> Track:
        merged = True
        while merged:
            merged = False
            for other in self.tracks:
                if other is track or other.key != track.key:
                    continue
                if float(np.linalg.norm(other.xyz - track.xyz)) < self.config.merge_m:
                    keep, drop = (other, track) if other.track_id < track.track_id else (track, other)
                    keep.absorb(drop, self.config.history)
                    self.tracks = [t for t in self.tracks if t is not drop]
                    track, merged = keep, True
                    break
        return track

    def object_points(self) -> list[ObjectPoint]:
        return [
            t.to_object_point()
            for t in sorted(self.tracks, key=lambda t: t.track_id)
            if t.observations >= self.config.min_observations
        ]
