from collections import Counter

from selector_helpers import TASK, cand, make_context

from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import registry
from cogexplore.plugins.selector.random_choice import RandomSelector
from cogexplore.testing.contracts import SelectorContract


def _cands(n=6):
    return [cand(i + 1, "graph" if i % 3 else "object", float(i), 1.0, label="desk") for i in range(n)]


def _draws(seed, n=40, **cfg):
    sel = registry.build("selector", {"name": "random", **cfg}, PluginContext(seed=seed))
    ctx = make_context(_cands())
    return [sel.select(ctx).candidate.number for _ in range(n)]


def test_reproducible_by_seed():
    assert _draws(7) == _draws(7)
    assert _draws(7) != _draws(8)


def test_reset_restarts_the_sequence():
    sel = RandomSelector(context=PluginContext(seed=3))
    ctx = make_context(_cands())
    first = [sel.select(ctx).candidate.number for _ in range(10)]
    sel.reset(TASK)
    assert [sel.select(ctx).candidate.number for _ in range(10)] == first


def test_covers_all_candidates_roughly_uniformly():
    counts = Counter(_draws(1, n=600))
    assert set(counts) == {1, 2, 3, 4, 5, 6}
    assert min(counts.values()) > 60  # expected 100 each


def test_exclude_objects():
    assert set(_draws(2, n=200, exclude_objects=True)) == {2, 3, 5, 6}


def test_returns_a_member_of_the_list():
    cands = _cands()
    d = RandomSelector().select(make_context(cands))
    assert any(d.candidate is c for c in cands)
    assert "random" in d.justification


class TestRandomContract(SelectorContract):
    plugin_name = "random"
