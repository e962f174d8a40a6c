"""Track association and the confidence-weighted median filter."""

from __future__ import annotations

import numpy as np
import pytest

from cogexplore.plugins.detector.fusion import (
    FusionConfig,
    TrackFuser,
    weighted_median,
    weighted_median_point,
)


def test_weighted_median_follows_the_weights():
    values = np.array([1.0, 2.0, 3.0, 100.0])
    assert weighted_median(values, np.ones(4)) == 2.0
    assert weighted_median(values, np.array([0.1, 0.1, 0.1, 5.0])) == 100.0
    assert weighted_median(values[::-1], np.array([5.0, 0.1, 0.1, 0.1])) == 100.0  # order-independent
    assert weighted_median(np.array([7.0]), np.array([0.0])) == 7.0  # all-zero weights: plain median
    with pytest.raises(ValueError):
        weighted_median(np.array([]), np.array([]))


def test_weighted_median_rejects_a_single_outlier_projection():
    rng = np.random.default_rng(4)
    truth = np.array([4.0, 2.0, 0.6])
    fuser = TrackFuser(FusionConfig(gate_m=1.5))
    points = [truth + rng.normal(0, 0.03, 3) for _ in range(6)]
    confs = [0.55, 0.6, 0.5, 0.65, 0.58, 0.52]
    outlier = truth + np.array([-1.2, 0.3, 0.0])  # e.g. a centroid that fell on an occluder
    for k, (p, c) in enumerate(zip(points, confs)):
        fuser.update("fire extinguisher", p, c)
        if k == 2:
            fuser.update("fire extinguisher", outlier, 0.9)  # even a confident one
    (track,) = fuser.object_points()
    assert track.observations == 7
    assert np.linalg.norm(track.xyz - truth) < 0.08
    mean = np.average(np.stack(points + [outlier]), axis=0, weights=confs + [0.9])
    assert np.linalg.norm(mean - truth) > 0.15  # a mean filter would have been dragged away


def test_association_by_label_and_distance_gate():
    fuser = TrackFuser(FusionConfig(gate_m=1.0, merge_m=0.3))
    a = fuser.update("chair", [1.0, 1.0, 0.4], 0.6)
    b = fuser.update("chair", [1.5, 1.2, 0.4], 0.5)  # within the gate: same track
    c = fuser.update("chair", [5.0, 1.0, 0.4], 0.7)  # beyond: a new track
    d = fuser.update("table", [1.0, 1.0, 0.4], 0.7)  # other label: a new track
    e = fuser.update("chairs", [5.1, 1.0, 0.4], 0.5)  # plural of the same class joins it
    assert a is b and c is not a and d is not a and e is c
    tracks = fuser.object_points()
    assert [t.track_id for t in tracks] == [1, 2, 3]
    assert tracks[0].observations == 2 and tracks[0].confidence == pytest.approx(0.55)
    assert tracks[1].label == "chair" and tracks[1].observations == 2


def test_converging_tracks_merge_and_history_is_capped():
    fuser = TrackFuser(FusionConfig(gate_m=0.5, merge_m=0.55, history=5))
    fuser.update("desk", [0.0, 0.0, 0.4], 0.5)
    fuser.update("desk", [0.9, 0.0, 0.4], 0.5)
    assert len(fuser.tracks) == 2
    # Confident evidence in between joins the nearer (second) track and pulls it onto the first.
    fuser.update("desk", [0.5, 0.0, 0.4], 0.9)
    assert len(fuser.tracks) == 1
    (track,) = fuser.tracks
    assert track.track_id == 1 and track.observations == 3
    for _ in range(10):
        fuser.update("desk", [0.3, 0.0, 0.4], 0.5)
    assert len(track.points) == 5 and track.observations == 13


def test_min_observations_hides_young_tracks_and_reset_forgets():
    fuser = TrackFuser(FusionConfig(min_observations=2))
    fuser.update("plant", [2.0, 0.0, 0.5], 0.4)
    assert fuser.object_points() == []
    fuser.update("plant", [2.05, 0.0, 0.5], 0.6)
    (track,) = fuser.object_points()
    assert track.confidence == pytest.approx(0.5)
    fuser.reset()
    assert fuser.tracks == [] and fuser.update("plant", [0, 0, 0], 0.5).track_id == 1


def test_weighted_median_point_is_per_axis():
    pts = np.array([[0.0, 10.0, 1.0], [1.0, 0.0, 1.0], [2.0, 5.0, 9.0]])
    np.testing.assert_allclose(weighted_median_point(pts, np.ones(3)), [1.0, 5.0, 1.0])
