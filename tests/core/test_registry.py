"""The registry: entry-point discovery by name only, lazy loading, clear errors."""

from __future__ import annotations

import sys
import textwrap
from dataclasses import dataclass

import pytest

from cogexplore.core.errors import ConfigError, PluginLoadError, PluginNotFoundError
from cogexplore.core.interfaces import SLOTS, Selector
from cogexplore.core.registry import PluginSpec, Registry, registry as global_registry
from cogexplore.testing.doubles import FarthestFrontierSelector


def fake_source(specs: list[PluginSpec]):
    def source(group: str) -> list[PluginSpec]:
        slot = group.split(".", 1)[1]
        return [s for s in specs if s.slot == slot]

    return source


@pytest.fixture
def plugin_module(tmp_path, monkeypatch):
    """A throw-away importable module with a good selector, a broken one and a non-plugin."""
    (tmp_path / "fake_plugins_mod.py").write_text(
        textwrap.dedent(
            """
            from dataclasses import dataclass
            from cogexplore.core.interfaces import Selector
            from cogexplore.core.types import Decision

            @dataclass
            class GoodConfig:
                weight: float = 1.0
                mode: str = "near"

            class Good(Selector):
                Config = GoodConfig
                def select(self, context):
                    return Decision(candidate=context.candidates[0])

            class NotAPlugin:
                pass
            """
        )
    )
    (tmp_path / "fake_broken_mod.py").write_text("raise RuntimeError('boom at import')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield
    for name in ("fake_plugins_mod", "fake_broken_mod"):
        sys.modules.pop(name, None)


def make_registry() -> Registry:
    return Registry(
        fake_source(
            [
                PluginSpec("selector", "good", "fake_plugins_mod:Good", "fake-dist", "1.0"),
                PluginSpec("selector", "broken", "fake_broken_mod:Thing", "broken-dist", "0.1"),
                PluginSpec("selector", "wrong", "fake_plugins_mod:NotAPlugin", "fake-dist", "1.0"),
                PluginSpec("memory", "dup", "a:B", "dist-a"),
                PluginSpec("memory", "dup", "c:D", "dist-b"),
            ]
        )
    )


def test_discovery_reads_names_without_importing(plugin_module):
    reg = make_registry()
    assert reg.names("selector") == ["broken", "good", "wrong"]
    assert "fake_plugins_mod" not in sys.modules
    assert "fake_broken_mod" not in sys.modules


def test_load_imports_on_first_use(plugin_module):
    reg = make_registry()
    cls = reg.load("selector", "good")
    assert issubclass(cls, Selector)
    assert "fake_plugins_mod" in sys.modules


def test_unknown_name_lists_available(plugin_module):
    reg = make_registry()
    with pytest.raises(PluginNotFoundError) as err:
        reg.load("selector", "nope")
    msg = str(err.value)
    assert "nope" in msg and "broken, good, wrong" in msg


def test_unknown_slot_lists_slots():
    with pytest.raises(PluginNotFoundError, match="the slots are: " + ", ".join(SLOTS)):
        Registry(fake_source([])).names("planner")


def test_broken_plugin_reports_distribution_and_error_and_spares_others(plugin_module):
    reg = make_registry()
    with pytest.raises(PluginLoadError) as err:
        reg.load("selector", "broken")
    msg = str(err.value)
    assert "broken-dist" in msg and "RuntimeError" in msg and "boom at import" in msg
    assert reg.check("selector", "good") is None
    assert "boom" in reg.check("selector", "broken")


def test_non_plugin_target_is_rejected(plugin_module):
    with pytest.raises(PluginLoadError, match="not a subclass of cogexplore.core.interfaces.Selector"):
        make_registry().load("selector", "wrong")


def test_duplicate_names_are_reported_with_both_distributions():
    with pytest.raises(PluginLoadError, match="dist-a.*dist-b"):
        make_registry().load("memory", "dup")


def test_build_merges_config_and_names_a_misspelt_key(plugin_module):
    reg = make_registry()
    sel = reg.build("selector", {"name": "good", "weight": 2.5})
    assert sel.config.weight == 2.5 and sel.config.mode == "near"
    with pytest.raises(ConfigError) as err:
        reg.build("selector", {"name": "good", "wieght": 2.5})
    msg = str(err.value)
    assert "selector=good" in msg and "wieght" in msg and "weight" in msg


def test_build_names_a_wrongly_typed_value(plugin_module):
    with pytest.raises(ConfigError, match="weight"):
        make_registry().build("selector", {"name": "good", "weight": "heavy"})


def test_build_without_name_is_an_error():
    with pytest.raises(ConfigError, match="no 'name' key"):
        Registry(fake_source([])).build("selector", {"weight": 1})


def test_decorator_and_in_process_registration_override_entry_points(plugin_module):
    reg = make_registry()
    reg.register("selector", "good", FarthestFrontierSelector)
    assert reg.load("selector", "good") is FarthestFrontierSelector
    assert [s.distribution for s in reg.specs("selector") if s.name == "good"] == ["<registered in-process>"]
    reg.unregister("selector", "good")
    assert reg.load("selector", "good").__name__ == "Good"


def test_register_decorator_uses_global_registry():
    from cogexplore.core.registry import register

    @dataclass
    class Cfg:
        k: int = 1

    @register("selector", "test_only_decorated")
    class Decorated(FarthestFrontierSelector):
        Config = Cfg

    try:
        assert global_registry.load("selector", "test_only_decorated") is Decorated
    finally:
        global_registry.unregister("selector", "test_only_decorated")


def test_real_entry_points_cover_every_slot():
    """cogexplore's own pyproject declares its built-ins exactly like a third-party package."""
    reg = Registry()
    for slot in SLOTS:
        specs = reg.specs(slot)
        assert specs, f"no installed plugin for slot {slot}"
        assert any(s.distribution == "cogexplore" for s in specs)
