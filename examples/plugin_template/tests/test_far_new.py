"""The template plugin's tests: the shared contract suite plus its own behaviour."""

from __future__ import annotations

from dataclasses import replace

from cogexplore.core.types import CandidateKind
from cogexplore.testing.contracts import SelectorContract, sample_selection_context


class TestFarNewContract(SelectorContract):
    plugin_name = "far_new"


def test_prefers_the_farthest_new_point():
    from cogexplore.core.registry import registry

    sel = registry.build("selector", {"name": "far_new"})
    ctx = sample_selection_context(n=8)
    decision = sel.select(ctx)
    new = [c for c in ctx.candidates if c.new]
    assert decision.candidate == max(new, key=lambda c: c.distance)


def test_goes_to_a_confident_target_detection():
    from cogexplore.core.registry import registry

    sel = registry.build("selector", {"name": "far_new", "target_confidence": 0.5})
    ctx = sample_selection_context(n=4)
    target = replace(ctx.candidates[1], kind=CandidateKind.OBJECT, label="fire extinguisher", confidence=0.7)
    ctx.candidates[1] = target
    assert sel.select(ctx).candidate == target
