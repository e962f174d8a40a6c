"""Build an episode's pipeline (the seven plugins, the LLM, the prompts) from a composed config."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cogexplore.core.errors import ConfigError
from cogexplore.core.interfaces import (
    SLOTS,
    CandidateGenerator,
    Describer,
    Detector,
    EnvironmentBackend,
    Mapper,
    Memory,
    PluginContext,
    Selector,
)
from cogexplore.core.registry import Registry, merge_config, registry as default_registry
from cogexplore.core.types import Pose, Task


@dataclass
class StartConfig:
    """Start pose of a task (metres, radians)."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    yaw: float = 0.0


@dataclass
class TaskConfig:
    """A task file under ``conf/task/``."""

    name: str = "?"
    #: Scene name (or path) the environment loads.
    scene: str = "?"
    #: The natural-language command, e.g. "find the fire extinguisher".
    query: str = "?"
    #: Object class whose discovery ends the episode.
    target: str = "?"
    #: Start pose; None lets the environment choose its default.
    start: StartConfig | None = None
    #: Detector labels used when no LLM generates them (goal first).
    labels: list[str] = field(default_factory=list)
    #: Success radius around the target (habitat ObjectNav: 1.0 m).
    success_radius_m: float = 1.0
    #: Seed of a generated scene, for task files that interpolate it into ``scene`` and ``name``
    #: (``scene: procedural:office:${.scene_seed}``) so a sweep can range over scenes.
    scene_seed: int | None = None


@dataclass
class LoopConfig:
    """Settings of the exploration loop (``loop:`` in conf/config.yaml)."""

    max_decisions: int = 300
    sense_every_m: float = 1.0
    interrupt_confidence: float = 0.5
    max_leg_m: float = 0.0
    describe_every: int = 1
    decision_overhead_s: float = 0.0


@dataclass
class Pipeline:
    """The plugins of one episode, plus the shared services they were built with."""

    env: EnvironmentBackend
    mapper: Mapper
    candidates: CandidateGenerator
    detector: Detector
    describer: Describer
    selector: Selector
    memory: Memory
    context: PluginContext
    #: The registry name of each slot's plugin.
    names: dict[str, str] = field(default_factory=dict)

    def plugins(self) -> list[Any]:
        return [getattr(self, slot) for slot in SLOTS]

    def close(self) -> None:
        for plugin in self.plugins():
            plugin.close()
        if self.context.llm is not None and hasattr(self.context.llm, "close"):
            self.context.llm.close()


def _plain(node: Any) -> Any:
    from omegaconf import OmegaConf

    if OmegaConf.is_config(node):
        return OmegaConf.to_container(node, resolve=True)
    return node


def task_from_config(cfg: Mapping[str, Any]) -> Task:
    """Validate a task config and turn it into a :class:`Task`."""
    tc: TaskConfig = merge_config(TaskConfig, _plain(cfg), where=f"task={_plain(cfg).get('name', '?')}")
    missing = [k for k in ("name", "scene", "query", "target") if getattr(tc, k) in ("?", "")]
    if missing:
        raise ConfigError(f"task={tc.name}: missing required key(s): {', '.join(missing)}")
    start = Pose(tc.start.x, tc.start.y, tc.start.z, tc.start.yaw) if tc.start is not None else None
    return Task(
        name=tc.name,
        query=tc.query,
        target=tc.target,
        scene=tc.scene,
        start=start,
        labels=list(tc.labels),
        success_radius_m=tc.success_radius_m,
    )


def loop_config(cfg: Mapping[str, Any] | None) -> LoopConfig:
    lc: LoopConfig = merge_config(LoopConfig, _plain(cfg) or {}, where="loop")
    checks = [
        ("max_decisions", lc.max_decisions >= 1, "must be at least 1"),
        ("sense_every_m", lc.sense_every_m > 0, "must be > 0 (the robot would never sense)"),
        ("interrupt_confidence", 0.0 <= lc.interrupt_confidence <= 1.0, "must be in [0, 1]"),
        ("max_leg_m", lc.max_leg_m >= 0, "must be >= 0 (0 = drive to the waypoint)"),
        ("describe_every", lc.describe_every >= 1, "must be at least 1"),
        ("decision_overhead_s", lc.decision_overhead_s >= 0, "must be >= 0"),
    ]
    for key, ok, why in checks:
        if not ok:
            raise ConfigError(f"loop.{key}: {why}, got {getattr(lc, key)!r}")
    return lc


def _number(cfg: Mapping[str, Any], key: str, kind: type, default: Any) -> Any:
    value = cfg.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ConfigError(f"{key}: expected {'an integer' if kind is int else 'a number'}, got {value!r}")
    try:
        number = kind(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{key}: expected {'an integer' if kind is int else 'a number'}, got {value!r}") from None
    if kind is int and isinstance(value, float) and value != number:
        raise ConfigError(f"{key}: expected an integer, got {value!r}")
    return number


@dataclass(frozen=True)
class EpisodeSettings:
    """The validated top-level settings of an episode."""

    seed: int
    time_limit_s: float
    #: Charge the latency of model calls to the mission clock: True, False, or None for ``auto``
    #: (charged whenever the pipeline uses a model; resolved by ``cogexplore.core.loop.uses_model``).
    charge_llm_latency: bool | None


def episode_settings(cfg: Mapping[str, Any]) -> EpisodeSettings:
    """``seed``, ``time_limit_s`` and ``charge_llm_latency``, checked: a bad one names itself."""
    seed = _number(cfg, "seed", int, 0)
    limit = _number(cfg, "time_limit_s", float, 2700.0)
    if not (limit > 0 and limit != float("inf")):
        raise ConfigError(f"time_limit_s: must be a positive number of seconds, got {cfg.get('time_limit_s')!r}")
    charge = cfg.get("charge_llm_latency", "auto")
    if isinstance(charge, str) and charge.strip().lower() == "auto":
        charge = None
    elif not isinstance(charge, bool):
        raise ConfigError(f"charge_llm_latency: expected auto, true or false, got {charge!r}")
    return EpisodeSettings(seed=seed, time_limit_s=limit, charge_llm_latency=charge)


def make_context(cfg: Mapping[str, Any], seed: int, run_dir: Path | None) -> PluginContext:
    """The shared services: the LLM client (None for ``llm=none``) and the prompt library."""
    llm_cfg = _plain(cfg.get("llm")) or {}
    llm = None
    family = "default"
    if llm_cfg.get("model"):
        from cogexplore.core.llm import make_llm

        llm = make_llm(llm_cfg)
        family = getattr(llm, "family", "default") or "default"
        _check_api_key(llm)
    from cogexplore.core.prompts import PromptLibrary

    prompt_cfg = _plain(cfg.get("prompts")) or {}
    prompts = PromptLibrary(list(prompt_cfg.get("dirs") or []), family=family)
    return PluginContext(seed=seed, llm=llm, prompts=prompts, run_dir=run_dir)


def _check_api_key(llm: Any) -> None:
    """Fail before the episode, not with a fallback at every decision, when the key is missing.

    A replay-only run reads the cache and needs no key.
    """
    import os

    config = getattr(llm, "config", None)
    name = getattr(config, "api_key_env", None)
    if name and getattr(config, "cache_mode", "") != "replay" and not os.environ.get(name):
        llm.close()
        raise ConfigError(
            f"llm.api_key_env: the environment variable {name} is not set (export it, or use "
            f"llm.cache_mode=replay with a recorded llm.cache_dir)"
        )


def build_pipeline(
    cfg: Mapping[str, Any], run_dir: Path | None = None, registry: Registry | None = None
) -> Pipeline:
    """Instantiate every slot's plugin from ``cfg[<slot>]`` (each names its plugin in ``name``)."""
    reg = registry or default_registry
    seed = episode_settings(cfg).seed
    context = make_context(cfg, seed, run_dir)
    built: dict[str, Any] = {}
    names: dict[str, str] = {}
    try:
        for slot in SLOTS:
            node = cfg.get(slot)
            if node is None:
                raise ConfigError(f"the config has no '{slot}' section; choose a plugin with {slot}=<name>")
            built[slot] = reg.build(slot, _plain(node), context)
            names[slot] = str(_plain(node).get("name"))
    except BaseException:
        # A plugin that refuses its config must not leave the others' resources (or a local model
        # server) running.
        for plugin in built.values():
            plugin.close()
        if context.llm is not None and hasattr(context.llm, "close"):
            context.llm.close()
        raise
    return Pipeline(context=context, names=names, **built)
