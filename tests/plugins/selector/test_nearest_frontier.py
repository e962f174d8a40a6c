import numpy as np
import pytest
from selector_helpers import cand, make_context, target_object

from cogexplore.core.registry import registry
from cogexplore.core.types import Pose
from cogexplore.plugins.selector.nearest_frontier import NearestFrontierSelector
from cogexplore.testing.contracts import SelectorContract


def test_picks_the_nearest_frontier_not_graph_points():
    cands = [
        cand(1, "graph", 1.0, 0.0),
        cand(2, "frontier", 6.0, 0.0),
        cand(3, "frontier", 0.0, 3.0),
        cand(4, "frontier", -8.0, 1.0),
    ]
    d = NearestFrontierSelector().select(make_context(cands))
    assert d.candidate is cands[2]
    assert "nearest frontier" in d.justification and "3.0 m" in d.justification


def test_path_length_beats_euclidean_distance_when_known():
    # Point 1 is closer in a straight line, but behind a wall (longer path).
    cands = [cand(1, "frontier", 2.0, 0.0, path_length=9.0), cand(2, "frontier", 0.0, -4.0, path_length=4.2)]
    d = NearestFrontierSelector().select(make_context(cands))
    assert d.candidate.number == 2


def test_skips_frontier_at_a_visited_place():
    cands = [cand(1, "frontier", 0.3, 0.0), cand(2, "frontier", 5.0, 0.0)]
    visited = [[0.0, 0.0, 0.0], [5.0, 5.0, 0.0]]
    d = NearestFrontierSelector().select(make_context(cands, visited=visited))
    assert d.candidate.number == 2


def test_confident_target_detection_takes_priority():
    cands = [
        cand(1, "frontier", 1.0, 0.0),
        cand(2, "object", 9.0, 0.0, label="whiteboard eraser", confidence=0.8),
    ]
    objects = [target_object(7, 9.0, 0.0, 0.8)]
    d = NearestFrontierSelector().select(make_context(cands, objects=objects))
    assert d.candidate.number == 2
    assert "confidence 0.80" in d.justification


def test_weak_target_detection_is_ignored_and_threshold_is_configurable():
    cands = [
        cand(1, "frontier", 1.0, 0.0),
        cand(2, "object", 9.0, 0.0, label="whiteboard eraser", confidence=0.3),
    ]
    ctx = make_context(cands, objects=[target_object(7, 9.0, 0.0, 0.3)])
    assert NearestFrontierSelector().select(ctx).candidate.number == 1
    low = registry.build("selector", {"name": "nearest_frontier", "target": {"confidence": 0.2}})
    assert low.select(ctx).candidate.number == 2


def test_non_target_object_does_not_trigger_the_target_rule():
    cands = [cand(1, "frontier", 4.0, 0.0), cand(2, "object", 1.0, 0.0, label="desk", confidence=0.99)]
    assert NearestFrontierSelector().select(make_context(cands)).candidate.number == 1


def test_target_already_visited_without_success_is_abandoned():
    cands = [
        cand(1, "frontier", 4.0, 0.0),
        cand(2, "object", 0.4, 0.2, label="Whiteboard_Erasers", confidence=0.9),
    ]
    d = NearestFrontierSelector().select(
        make_context(cands, objects=[target_object(1, 0.4, 0.2, 0.9)], step=5)
    )
    assert d.candidate.number == 1


def test_without_frontiers_goes_to_nearest_unvisited_graph_point():
    pose = Pose(0.0, 0.0)
    cands = [cand(1, "graph", 0.5, 0.0), cand(2, "graph", 3.0, 0.0), cand(3, "graph", -6.0, 0.0)]
    visited = [[0.0, 0.0, 0.0], [3.2, 0.0, 0.0]]
    d = NearestFrontierSelector().select(make_context(cands, pose=pose, visited=visited))
    assert d.candidate.number == 3
    assert d.justification.startswith("no frontier left")


def test_all_points_visited_leaves_for_the_farthest_least_visited_one():
    cands = [cand(1, "graph", 1.0, 0.0), cand(2, "graph", 4.0, 0.0), cand(3, "graph", 8.0, 0.0)]
    visited = [[0, 0, 0], [1.0, 0.2, 0], [4.0, 0.3, 0], [8.1, 0.0, 0], [7.9, 0.1, 0]]
    d = NearestFrontierSelector().select(make_context(cands, visited=visited))
    assert d.candidate.number == 2  # point 1: 2 samples (incl. the pose), point 3: 2, point 2: 1
    assert "least visited" in d.justification


@pytest.mark.parametrize("seed", range(5))
def test_choice_is_always_one_of_the_candidates(seed):
    rng = np.random.default_rng(seed)
    kinds = ["graph", "frontier", "object"]
    cands = [
        cand(i + 1, kinds[rng.integers(3)], *rng.uniform(-10, 10, 2), label="chair", confidence=0.5)
        for i in range(12)
    ]
    d = NearestFrontierSelector().select(make_context(cands))
    assert any(d.candidate is c for c in cands)
    assert d.justification


class TestNearestFrontierContract(SelectorContract):
    plugin_name = "nearest_frontier"
