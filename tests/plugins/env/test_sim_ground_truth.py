"""SimGroundTruth.first_success_along: the loop's one ground-truth query while an episode runs."""

from __future__ import annotations

import numpy as np
import pytest
from test_sim_env import CORRIDOR, build_env, corridor_task

from cogexplore.core.interfaces import GroundTruth
from cogexplore.core.types import Pose


def point_at(path: np.ndarray, s: float) -> Pose:
    seg = np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    k = min(int(np.searchsorted(cum, s, side="right")) - 1, len(seg) - 1)
    p = path[k] + (s - cum[k]) / seg[k] * (path[k + 1] - path[k])
    return Pose(float(p[0]), float(p[1]))


@pytest.fixture
def gt(write_scene):
    env = build_env()
    env.reset(corridor_task(write_scene(CORRIDOR)))
    return env.ground_truth()


def test_first_point_of_a_path_inside_the_success_region(gt):
    # Along the corridor's far side (y = 2.5, past the bin) towards the extinguisher at x = 11.9.
    path = np.array([[1.0, 2.5, 0.0], [7.0, 2.5, 0.0], [11.3, 2.0, 0.0]])
    s = gt.first_success_along(path)
    assert s is not None and 8.0 < s < 11.0
    assert gt.is_success(point_at(path, s)) and not gt.is_success(point_at(path, s - 0.005))
    # The generic answer (is_success sampled along the path, refined by bisection) agrees.
    assert GroundTruth.first_success_along(gt, path) == pytest.approx(s, abs=2e-3)


def test_one_point_and_missing_paths(gt):
    assert gt.first_success_along(np.array([[1.0, 1.5, 0.0]])) is None
    inside = gt.shortest_path(np.array([1.0, 1.5, 0.0]))[-1]
    assert gt.first_success_along(inside[None, :]) == 0.0
    assert gt.first_success_along(np.array([[1.0, 2.5, 0.0], [5.0, 2.5, 0.0]])) is None
    # A path that starts inside answers 0 without looking further.
    assert gt.first_success_along(np.vstack([inside, [1.0, 1.5, 0.0]])) == 0.0
