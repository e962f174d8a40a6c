import numpy as np
from selector_helpers import FakeMapper, cand, make_context, target_object

from cogexplore.core.grid import UNKNOWN
from cogexplore.core.registry import registry
from cogexplore.plugins.selector.vefep import VEFEPSelector
from cogexplore.testing.contracts import SelectorContract


def _east_unknown_map():
    m = FakeMapper().free(-15, -15, 15, 15)
    m.paint(5.0, -15, 15, 15, UNKNOWN)
    return m


def test_prefers_the_path_that_sees_more_unknown_space():
    m = _east_unknown_map()
    cands = [cand(1, "graph", -3.0, 0.0), cand(2, "frontier", 3.0, 0.0), cand(3, "graph", 0.0, 3.0)]
    d = VEFEPSelector().select(make_context(cands, m))
    assert d.candidate.number == 2
    g = d.extras["gains"]
    assert g[2] > g[3] > g[1] == 0  # north point's cylinder still reaches a corner of the unknown
    assert "exploration gain" in d.justification


def test_gain_accumulates_along_the_planned_path_around_a_wall():
    # Two candidates at the same spot-distance; the one whose planned path detours through the
    # gap next to the unknown region sees more of it on the way.
    m = FakeMapper().free(-15, -15, 15, 15)
    m.wall(2.0, -15, 2.4, 6.0)  # wall east of the robot, gap only at y > 6
    m.paint(8.0, -15, 15, 15, UNKNOWN)
    cands = [cand(1, "graph", 4.0, 0.0), cand(2, "graph", -4.0, 0.0)]
    sel = VEFEPSelector()
    gains, lengths = sel.gains(cands, make_context(cands, m))
    assert lengths[0] > 12.0  # planned around the wall, not straight through it
    assert abs(lengths[1] - 4.0) < 0.5
    assert gains[0] > gains[1]


def test_occluded_unknown_space_counts_less_with_the_visibility_test():
    m = FakeMapper().free(-15, -15, 15, 15)
    m.wall(-15, 4.0, 15, 4.3)
    m.paint(-15, 4.3, 15, 15, UNKNOWN)  # behind a wall to the north
    m.paint(-15, -15, 15, -5.2, UNKNOWN)  # open, but farther, to the south
    cands = [cand(1, "graph", 0.0, 3.0), cand(2, "graph", 0.0, -3.0)]
    ctx = make_context(cands, m)
    blind = registry.build("selector", {"name": "vefep", "visibility_step_m": 0.0})
    seeing = registry.build("selector", {"name": "vefep"})
    assert blind.select(ctx).candidate.number == 1
    assert seeing.select(ctx).candidate.number == 2


def test_goes_to_confident_target_with_enough_observations():
    m = _east_unknown_map()
    cands = [
        cand(1, "frontier", 3.0, 0.0),
        cand(2, "object", -6.0, -2.0, label="whiteboard eraser", confidence=0.8),
    ]
    twice = make_context(cands, m, objects=[target_object(4, -6.0, -2.0, 0.8, observations=2)])
    once = make_context(cands, m, objects=[target_object(4, -6.0, -2.0, 0.8, observations=1)])
    d = VEFEPSelector().select(twice)
    assert d.candidate.number == 2 and d.extras["rule"] == "target"
    assert VEFEPSelector().select(once).candidate.number == 1  # default needs 2 observations


def test_explored_map_falls_back_and_choice_is_always_a_candidate():
    m = FakeMapper().free(-15, -15, 15, 15)
    rng = np.random.default_rng(0)
    cands = [cand(i + 1, "graph", *rng.uniform(-8, 8, 2)) for i in range(10)]
    d = VEFEPSelector().select(make_context(cands, m))
    assert d.extras["rule"] == "fallback"
    assert any(d.candidate is c for c in cands)


class TestVEFEPContract(SelectorContract):
    plugin_name = "vefep"
