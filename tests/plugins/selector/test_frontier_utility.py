import numpy as np
from selector_helpers import FakeMapper, cand, make_context, target_object

from cogexplore.core.grid import UNKNOWN
from cogexplore.core.registry import registry
from cogexplore.plugins.selector.frontier_utility import FrontierUtilitySelector
from cogexplore.testing.contracts import SelectorContract


def _map_big_east_tiny_west():
    m = FakeMapper().free(-15, -15, 15, 15)
    m.paint(4.0, -15, 15, 15, UNKNOWN)  # a large unexplored region to the east
    m.paint(-10.2, -0.2, -9.8, 0.2, UNKNOWN)  # a tiny unknown pocket far west
    return m


def test_prefers_large_near_frontier_over_tiny_far_one():
    m = _map_big_east_tiny_west()
    cands = [cand(1, "frontier", -10.5, 0.0), cand(2, "frontier", 3.5, 0.0), cand(3, "graph", 1.0, 1.0)]
    d = FrontierUtilitySelector().select(make_context(cands, m))
    assert d.candidate.number == 2
    assert d.extras["scores"][2] > d.extras["scores"][1] > 0
    assert "gain" in d.justification


def test_distance_decay_trades_gain_against_distance():
    m = FakeMapper().free(-15, -15, 15, 15)
    m.paint(10.0, -15, 15, 15, UNKNOWN)  # large but 9.5 m away
    m.paint(-2.6, -0.5, -2.0, 0.5, UNKNOWN)  # small, 1.5 m away
    cands = [cand(1, "frontier", 9.5, 0.0), cand(2, "frontier", -1.5, 0.0)]
    ctx = make_context(cands, m)
    flat = registry.build("selector", {"name": "frontier_utility", "distance_decay": 0.0})
    steep = registry.build("selector", {"name": "frontier_utility", "distance_decay": 1.0})
    assert flat.select(ctx).candidate.number == 1
    assert steep.select(ctx).candidate.number == 2


def test_visited_frontier_is_penalised():
    m = FakeMapper().free(-15, -15, 15, 15)
    m.paint(4.0, -15, 15, 15, UNKNOWN)
    m.paint(-15, -15, -4.0, 15, UNKNOWN)
    cands = [cand(1, "frontier", 3.5, 0.0), cand(2, "frontier", -3.5, 0.0)]
    visited = [[0.0, 0.0, 0.0], [3.0, 0.2, 0.0]]
    assert FrontierUtilitySelector().select(make_context(cands, m, visited=visited)).candidate.number == 2


def test_unknown_space_behind_a_wall_does_not_count():
    # Point 1 stands by a wall with a large never-observable void behind it; point 2 faces a
    # smaller open unknown area.
    m = FakeMapper().free(-15, -15, 15, 15)
    m.wall(3.0, -15, 3.2, 15)
    m.paint(3.2, -15, 15, 15, UNKNOWN)
    m.paint(-15, -15, -4.2, 15, UNKNOWN)
    cands = [cand(1, "frontier", 2.5, 0.0), cand(2, "frontier", -2.5, 0.0)]
    ctx = make_context(cands, m)
    blind = registry.build("selector", {"name": "frontier_utility", "visibility_step_m": 0.0})
    assert blind.select(ctx).candidate.number == 1
    assert FrontierUtilitySelector().select(ctx).candidate.number == 2


def test_least_visited_wins_when_every_point_was_visited():
    m = FakeMapper().free(-15, -15, 15, 15)
    m.paint(-15, 5.0, 15, 15, UNKNOWN)
    cands = [cand(1, "graph", 3.0, 3.0), cand(2, "graph", -3.0, 3.0)]
    visited = [[0, 0, 0], [3.0, 3.2, 0], [3.1, 2.9, 0], [2.8, 3.0, 0], [-3.0, 3.1, 0]]
    d = FrontierUtilitySelector().select(make_context(cands, m, visited=visited))
    assert d.candidate.number == 2


def test_goes_to_confident_target():
    m = _map_big_east_tiny_west()
    cands = [
        cand(1, "frontier", 3.5, 0.0),
        cand(2, "object", -6.0, 2.0, label="whiteboard eraser", confidence=0.7),
    ]
    d = FrontierUtilitySelector().select(make_context(cands, m, objects=[target_object(1, -6.0, 2.0, 0.7)]))
    assert d.candidate.number == 2 and d.extras["rule"] == "target"


def test_fully_explored_map_falls_back_to_unvisited_point():
    m = FakeMapper().free(-15, -15, 15, 15)
    cands = [cand(1, "graph", 0.2, 0.0), cand(2, "graph", 5.0, 0.0), cand(3, "frontier", 8.0, 0.0)]
    d = FrontierUtilitySelector().select(make_context(cands, m))
    assert d.candidate.number == 2 and d.extras["rule"] == "fallback"


def test_choice_is_from_the_list_and_deterministic():
    rng = np.random.default_rng(3)
    m = _map_big_east_tiny_west()
    cands = [cand(i + 1, ["graph", "frontier"][i % 2], *rng.uniform(-12, 12, 2)) for i in range(15)]
    ctx = make_context(cands, m)
    a, b = FrontierUtilitySelector().select(ctx), FrontierUtilitySelector().select(ctx)
    assert any(a.candidate is c for c in cands)
    assert a.candidate == b.candidate and a.justification == b.justification


class TestFrontierUtilityContract(SelectorContract):
    plugin_name = "frontier_utility"
