"""One registry for every slot, fed by entry points and (for tests and notebooks) decorators.

Discovery reads entry-point *names* only; a plugin's module is imported the first time the plugin
is used, so start-up stays fast and one broken plugin cannot break the others. The entry-point
group of a slot is ``cogexplore.<slot>``, the same word as its config group and registry kind.
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.metadata as md
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from cogexplore.core.errors import ConfigError, PluginLoadError, PluginNotFoundError
from cogexplore.core.interfaces import SLOT_BASES, SLOTS, Plugin, PluginContext

LOCAL_DISTRIBUTION = "<registered in-process>"


@dataclass(frozen=True)
class PluginSpec:
    """Where a plugin comes from, known without importing it."""

    slot: str
    name: str
    target: str  # "module:attribute"
    distribution: str
    version: str = ""


EntryPointSource = Callable[[str], Iterable[PluginSpec]]


def installed_entry_points(group: str) -> list[PluginSpec]:
    """Specs of the installed entry points of one group (reads metadata, imports nothing)."""
    slot = group.split(".", 1)[1]
    specs = []
    for ep in md.entry_points(group=group):
        dist = getattr(ep, "dist", None)
        specs.append(
            PluginSpec(
                slot=slot,
                name=ep.name,
                target=ep.value,
                distribution=dist.metadata["Name"] if dist is not None else "?",
                version=dist.version if dist is not None else "",
            )
        )
    return specs


def _check_slot(slot: str) -> None:
    if slot not in SLOTS:
        raise PluginNotFoundError(f"unknown slot '{slot}'; the slots are: {', '.join(SLOTS)}")


class Registry:
    """Maps (slot, name) to a plugin class, importing it only on first use."""

    def __init__(self, entry_points: EntryPointSource = installed_entry_points) -> None:
        self._entry_points = entry_points
        self._discovered: dict[str, dict[str, list[PluginSpec]]] | None = None
        self._local: dict[tuple[str, str], tuple[PluginSpec, Any]] = {}
        self._loaded: dict[tuple[str, str], type[Plugin]] = {}

    # -- discovery -------------------------------------------------------------------------------
    def _discover(self) -> dict[str, dict[str, list[PluginSpec]]]:
        if self._discovered is None:
            found: dict[str, dict[str, list[PluginSpec]]] = {s: {} for s in SLOTS}
            for slot in SLOTS:
                for spec in self._entry_points(f"cogexplore.{slot}"):
                    found[slot].setdefault(spec.name, []).append(spec)
            self._discovered = found
        return self._discovered

    def refresh(self) -> None:
        """Forget discovered entry points (after installing a package in-process)."""
        self._discovered = None
        self._loaded = {k: v for k, v in self._loaded.items() if k in self._local}

    def specs(self, slot: str | None = None) -> list[PluginSpec]:
        """All known plugins (of one slot), sorted by slot order then name."""
        slots = [slot] if slot else list(SLOTS)
        out: list[PluginSpec] = []
        for s in slots:
            _check_slot(s)
            for name, specs in sorted(self._discover()[s].items()):
                if (s, name) not in self._local:
                    out.extend(specs)
            out.extend(spec for (ls, _), (spec, _) in sorted(self._local.items()) if ls == s)
        return sorted(out, key=lambda p: (SLOTS.index(p.slot), p.name, p.distribution))

    def names(self, slot: str) -> list[str]:
        return sorted({spec.name for spec in self.specs(slot)})

    # -- registration ----------------------------------------------------------------------------
    def register(self, slot: str, name: str, plugin: type[Plugin] | str) -> None:
        """Register a class (or a lazy ``"module:Class"`` target) in-process; overrides entry points."""
        _check_slot(slot)
        target = plugin if isinstance(plugin, str) else f"{plugin.__module__}:{plugin.__qualname__}"
        spec = PluginSpec(slot=slot, name=name, target=target, distribution=LOCAL_DISTRIBUTION)
        self._local[(slot, name)] = (spec, plugin)
        self._loaded.pop((slot, name), None)

    def unregister(self, slot: str, name: str) -> None:
        self._local.pop((slot, name), None)
        self._loaded.pop((slot, name), None)

    # -- loading ---------------------------------------------------------------------------------
    def spec(self, slot: str, name: str) -> PluginSpec:
        _check_slot(slot)
        if (slot, name) in self._local:
            return self._local[(slot, name)][0]
        candidates = self._discover()[slot].get(name)
        if not candidates:
            available = ", ".join(self.names(slot)) or "(none installed)"
            raise PluginNotFoundError(f"no {slot} plugin named '{name}'; available {slot} plugins: {available}")
        if len(candidates) > 1:
            dists = ", ".join(f"{c.distribution} ({c.target})" for c in candidates)
            raise PluginLoadError(f"{slot} plugin '{name}' is registered by several distributions: {dists}")
        return candidates[0]

    def load(self, slot: str, name: str) -> type[Plugin]:
        """The plugin class, importing its module on first use."""
        key = (slot, name)
        if key in self._loaded:
            return self._loaded[key]
        spec = self.spec(slot, name)
        local = self._local.get(key)
        obj = local[1] if local is not None and not isinstance(local[1], str) else None
        if obj is None:
            obj = _import_target(spec)
        base = SLOT_BASES[slot]
        if not (isinstance(obj, type) and issubclass(obj, base)):
            raise PluginLoadError(
                f"{slot} plugin '{name}' ({spec.target} from {spec.distribution}) is not a subclass of "
                f"{base.__module__}.{base.__name__}"
            )
        config_cls = getattr(obj, "Config", None)
        if not dataclasses.is_dataclass(config_cls):
            raise PluginLoadError(f"{slot} plugin '{name}' ({spec.target}): its Config attribute must be a dataclass")
        self._loaded[key] = obj
        return obj

    def check(self, slot: str, name: str) -> str | None:
        """None if the plugin loads, else the one-line reason."""
        try:
            self.load(slot, name)
        except (PluginLoadError, PluginNotFoundError) as e:
            return str(e)
        return None

    # -- construction ----------------------------------------------------------------------------
    def make_config(self, slot: str, name: str, params: Mapping[str, Any]) -> Any:
        """Merge ``params`` into the plugin's config dataclass; a wrong key or type names itself."""
        cls = self.load(slot, name)
        return merge_config(cls.Config, params, where=f"{slot}={name}")

    def build(self, slot: str, cfg: Mapping[str, Any], context: PluginContext | None = None) -> Plugin:
        """Instantiate the plugin named by ``cfg['name']`` with the rest of ``cfg`` as its config."""
        params = dict(cfg)
        name = params.pop("name", None)
        if not name:
            raise ConfigError(f"config for slot '{slot}' has no 'name' key naming the plugin")
        cls = self.load(slot, str(name))
        config = merge_config(cls.Config, params, where=f"{slot}={name}")
        try:
            return cls(config, context or PluginContext())
        except (ConfigError, PluginLoadError):
            raise
        except (ValueError, TypeError) as e:
            raise ConfigError(f"{slot}={name}: {e}") from e


def _import_target(spec: PluginSpec) -> Any:
    module_name, _, attr = spec.target.partition(":")
    try:
        module = importlib.import_module(module_name)
        obj = module
        for part in attr.split(".") if attr else []:
            obj = getattr(obj, part)
        return obj
    except Exception as e:  # any failure in a third-party module must not escape as a traceback
        raise PluginLoadError(
            f"{spec.slot} plugin '{spec.name}' from {spec.distribution} failed to load ({spec.target}): "
            f"{type(e).__name__}: {e}"
        ) from e


def merge_config(config_cls: type, params: Mapping[str, Any], where: str) -> Any:
    """Validate ``params`` against a config dataclass with OmegaConf; returns a dataclass instance."""
    from omegaconf import OmegaConf
    from omegaconf.errors import ConfigKeyError, OmegaConfBaseException

    valid = [f.name for f in dataclasses.fields(config_cls)]
    try:
        schema = OmegaConf.structured(config_cls)
        merged = OmegaConf.merge(schema, OmegaConf.create(dict(params)) if not OmegaConf.is_config(params) else params)
        return OmegaConf.to_object(merged)
    except ConfigKeyError as e:
        key = getattr(e, "full_key", None) or getattr(e, "key", None) or str(e)
        raise ConfigError(
            f"{where}: unknown config key '{key}'; valid keys: {', '.join(valid) or '(none)'}"
        ) from None
    except OmegaConfBaseException as e:
        key = getattr(e, "full_key", None) or getattr(e, "key", None)
        msg = str(e).splitlines()[0]
        raise ConfigError(f"{where}: {'key ' + repr(key) + ': ' if key else ''}{msg}") from None


#: The process-wide registry used by the CLI and the loop.
registry = Registry()


def register(slot: str, name: str) -> Callable[[type[Plugin]], type[Plugin]]:
    """Decorator registering a class in the global registry (in-process use: tests, notebooks)."""

    def deco(cls: type[Plugin]) -> type[Plugin]:
        registry.register(slot, name, cls)
        return cls

    return deco
