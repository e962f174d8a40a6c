import numpy as np
import pytest
from selector_helpers import cand, make_context

from cogexplore.core.interfaces import GroundTruth
from cogexplore.core.planning import path_length
from cogexplore.core.registry import registry
from cogexplore.core.types import CandidateKind, Pose
from cogexplore.plugins.selector.oracle import OracleSelector
from cogexplore.testing import doubles
from cogexplore.testing.contracts import SelectorContract


class LGroundTruth(GroundTruth):
    """Target at (6, 4): the shortest path goes east along y=0, then north (an L)."""

    def __init__(self, reachable=True, radius=0.0):
        self.reachable = reachable
        self.radius = radius
        self.calls = []

    @property
    def target_xyz(self):
        return np.array([6.0, 4.0, 0.8])

    @property
    def direct_path_m(self):
        return 9.0

    def geodesic_distance(self, xyz):
        return 9.0 if self.reachable else float("inf")

    def shortest_path(self, xyz):
        self.calls.append(np.asarray(xyz, dtype=float))
        if not self.reachable:
            return None
        x, y = float(xyz[0]), float(xyz[1])
        return np.array([[x, y, 0.0], [6.0, y, 0.0], [6.0, 3.0, 0.0]])

    def is_success(self, pose):
        return self.radius > 0 and float(np.hypot(pose.x - 6.0, pose.y - 3.0)) <= self.radius


def test_requires_ground_truth():
    assert OracleSelector.requires_ground_truth is True


def test_hands_the_loop_the_ground_truth_path():
    gt = LGroundTruth()
    cands = [cand(1, "graph", 1.0, 0.0), cand(2, "frontier", 5.5, 3.0), cand(3, "frontier", -4.0, 0.0)]
    d = OracleSelector().select(make_context(cands, ground_truth=gt))
    np.testing.assert_allclose(gt.calls[0][:2], [0.0, 0.0])
    np.testing.assert_allclose(d.path, gt.shortest_path(np.zeros(3)))
    assert path_length(d.path) == pytest.approx(9.0)
    assert d.candidate is cands[1]  # the candidate nearest the path's end
    assert "9.0 m" in d.justification


def test_path_is_cut_where_it_enters_the_success_region():
    gt = LGroundTruth(radius=1.0)
    cands = [cand(1, "graph", 1.0, 0.0)]
    d = OracleSelector().select(make_context(cands, ground_truth=gt))
    assert path_length(d.path) == pytest.approx(8.0, abs=0.11)
    assert gt.is_success(Pose(*d.path[-1][:2]))
    keep = registry.build("selector", {"name": "oracle", "trim_to_success": False})
    assert path_length(keep.select(make_context(cands, ground_truth=gt)).path) == pytest.approx(9.0)


def test_synthetic_candidate_only_when_list_is_empty():
    d = OracleSelector().select(make_context([], ground_truth=LGroundTruth()))
    assert d.candidate.number == 0 and d.candidate.kind == CandidateKind.OBJECT
    assert d.candidate.xyz[:2] == (6.0, 3.0)


def test_unreachable_target_falls_back_with_a_reason():
    cands = [cand(1, "graph", 0.3, 0.0), cand(2, "graph", 4.0, 0.0)]
    d = OracleSelector().select(make_context(cands, ground_truth=LGroundTruth(reachable=False)))
    assert d.path is None and d.fallback_reason
    assert d.candidate.number == 2


def test_missing_ground_truth_is_a_clear_error():
    with pytest.raises(ValueError, match="oracle"):
        OracleSelector().select(make_context([cand(1, "graph", 1.0, 0.0)]))


class TestOracleContract(SelectorContract):
    plugin_name = "oracle"

    def sample_context(self, seed: int = 0):
        ctx = super().sample_context(seed)
        grid = ctx.mapper.traversability()
        ctx.ground_truth = doubles.GridGroundTruth(grid, ctx.pose.xyz, np.array([4.5, 4.5, 0.5]), 0.5)
        return ctx
