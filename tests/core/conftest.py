"""Fixtures of the core tests."""

from __future__ import annotations

import pytest
from double_episodes import episode_cfg

from cogexplore.core.app import run_from_config
from cogexplore.core.interfaces import Selector
from cogexplore.core.registry import registry
from cogexplore.core.types import Decision
from cogexplore.testing.doubles import DOUBLES


class NearestFirst(Selector):
    def select(self, context):
        pick = min(context.candidates, key=lambda c: (c.distance, c.number))
        return Decision(candidate=pick, justification="nearest")


@pytest.fixture(scope="session")
def sweep(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep")
    for slot, cls in DOUBLES.items():
        registry.register(slot, "double", cls)
    registry.register("selector", "nearest_first", NearestFirst)
    try:
        for method in ("double", "nearest_first"):
            for seed in range(3):
                cfg = episode_cfg(seed=seed, selector={"name": method})
                run_from_config(cfg, root / f"{method}_{seed}", store_dir=root)
    finally:
        for slot in DOUBLES:
            registry.unregister(slot, "double")
        registry.unregister("selector", "nearest_first")
    return root
