import numpy as np

from cogexplore.core.grid import FREE
from cogexplore.core.types import CandidateKind, ObjectPoint, Pose
from cogexplore.plugins.candidates.frontier import FrontierCandidates, FrontierConfig
from cogexplore.testing.contracts import CandidateGeneratorContract


def test_one_point_per_frontier_cluster_plus_objects(grid_mapper, two_openings):
    objects = [ObjectPoint(5, "plant", np.array([3.0, 1.0, 0.3]), 0.6)]
    cands = FrontierCandidates().generate(Pose(2.0, 2.0), grid_mapper(two_openings), objects)
    assert [c.kind for c in cands] == [CandidateKind.OBJECT, CandidateKind.FRONTIER, CandidateKind.FRONTIER]
    assert cands[0].xyz == (3.0, 1.0, 0.3) and cands[0].label == "plant"
    assert sorted(round(c.xyz[1], 2) for c in cands[1:]) == [0.85, 2.95]
    assert [c.number for c in cands] == [1, 2, 3]
    assert not any(c.new for c in cands)
    grid = grid_mapper(two_openings).traversability()
    for c in cands[1:]:
        assert grid.value_at(np.array(c.xyz[:2])) == FREE


def test_caps_and_min_cluster_size(grid_mapper, two_openings):
    small = FrontierCandidates(FrontierConfig(min_frontier_cells=8))
    cands = small.generate(Pose(2.0, 2.0), grid_mapper(two_openings), [])
    assert [round(c.xyz[1], 2) for c in cands] == [2.95]  # the 7-cell doorway is too small
    capped = FrontierCandidates(FrontierConfig(max_frontiers=1))
    assert len(capped.generate(Pose(2.0, 2.0), grid_mapper(two_openings), [])) == 1


class TestFrontierContract(CandidateGeneratorContract):
    plugin_name = "frontier"
