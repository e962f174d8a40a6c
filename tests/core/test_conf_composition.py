"""Every file under conf/ composes, and every plugin config names a registered plugin."""

from __future__ import annotations

from pathlib import Path

import cogexplore.conf
import pytest
from hydra import compose, initialize_config_module
from omegaconf import OmegaConf

from cogexplore.core.interfaces import SLOTS
from cogexplore.core.pipeline import loop_config, task_from_config
from cogexplore.core.registry import registry

CONF = Path(cogexplore.conf.__file__).parent


def conf_files() -> list[tuple[str, str]]:
    out = []
    for group in (*SLOTS, "task", "llm"):
        out += [(group, f.stem) for f in sorted((CONF / group).glob("*.yaml"))]
    return out


def composed(*overrides: str):
    with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides))


def test_default_config_composes_with_every_slot_and_a_valid_loop_section():
    cfg = composed()
    for slot in SLOTS:
        assert cfg[slot].name in registry.names(slot)
    loop_config(cfg.loop)
    task_from_config(cfg.task)
    assert cfg.time_limit_s == 2700


@pytest.mark.parametrize("group,name", conf_files())
def test_conf_file_composes_and_resolves(group: str, name: str):
    cfg = composed(f"{group}={name}")
    node = OmegaConf.to_container(cfg[group], resolve=True)
    if group in SLOTS:
        assert node["name"] == name, f"conf/{group}/{name}.yaml must say name: {name}"
        registry.make_config(group, name, {k: v for k, v in node.items() if k != "name"})
    elif group == "task":
        task = task_from_config(node)
        seed = node.get("scene_seed")
        assert task.name == (name if seed is None else f"{name}{seed}")
    elif group == "llm" and node.get("model"):
        from cogexplore.core.llm import LLMConfig
        from cogexplore.core.registry import merge_config

        merge_config(LLMConfig, node, where=f"llm={name}")


@pytest.mark.parametrize("slot", SLOTS)
def test_every_builtin_plugin_ships_a_config_file(slot: str):
    builtins = [s.name for s in registry.specs(slot) if s.distribution == "cogexplore"]
    missing = [n for n in builtins if not (CONF / slot / f"{n}.yaml").is_file()]
    assert not missing, f"built-in {slot} plugins without conf/{slot}/<name>.yaml: {missing}"


def sweep_params(experiment: str) -> dict[str, list[str]]:
    raw = OmegaConf.load(CONF / "experiment" / f"{experiment}.yaml")
    params = OmegaConf.to_container(raw.hydra.sweeper.params)
    return {k: [v.strip() for v in str(vals).split(",")] for k, vals in params.items()}


@pytest.mark.parametrize("experiment", sorted(f.stem for f in (CONF / "experiment").glob("*.yaml")))
def test_experiment_sweeps_only_existing_choices(experiment: str):
    """Every task/plugin an experiment sweeps over has a conf file, and each of its episodes'
    configs composes (one per swept task; the other keys at their first value)."""
    params = sweep_params(experiment)
    for group, values in params.items():
        if group in (*SLOTS, "task", "llm"):
            missing = [v for v in values if not (CONF / group / f"{v}.yaml").is_file()]
            assert not missing, f"experiment={experiment} sweeps {group} over missing {missing}"
    first = {k: v[0] for k, v in params.items() if not v[0].startswith("range(")}
    ranges = {k: "0" for k, v in params.items() if v[0].startswith("range(")}
    for task in params.get("task", ["fe1"]):
        overrides = {**first, **ranges, "task": task}
        cfg = composed(f"+experiment={experiment}", *(f"{k}={v}" for k, v in overrides.items()))
        resolved = task_from_config(OmegaConf.to_container(cfg.task, resolve=True))
        assert resolved.scene and "${" not in resolved.scene and "${" not in resolved.name
