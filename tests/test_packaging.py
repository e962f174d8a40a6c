"""A wheel built from the repository works outside the source tree: conf/ and prompts/ ship inside.

The wheel goes into a fresh virtual environment whose only cogexplore is that wheel; to keep the
test quick, third-party dependencies are borrowed from the running environment through a .pth file
(which, unlike the site-packages directory itself, does not activate the editable install).
"""

from __future__ import annotations

from venv_helpers import REPO, run_in

CHECK = r"""
import importlib.resources as res, json, sys
import cogexplore
from cogexplore.core.registry import registry
conf = res.files("cogexplore.conf")
prompts = res.files("cogexplore.prompts")
print(json.dumps({
    "module": cogexplore.__file__,
    "config_yaml": conf.joinpath("config.yaml").is_file(),
    "conf_groups": sorted(p.name for p in conf.iterdir() if p.is_dir() and not p.name.startswith("_")),
    "templates": sorted(p.name for p in prompts.joinpath("templates").iterdir() if p.name.endswith(".j2")),
    "selectors": registry.names("selector"),
}))
"""

COMPOSE = r"""
from hydra import compose, initialize_config_module
with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
    cfg = compose(config_name="config", overrides=["task=fe2"])
print(cfg.task.scene, cfg.selector.name)
"""


def test_wheel_ships_conf_and_prompt_templates(wheel_venv, tmp_path):
    import json

    info = json.loads(run_in(wheel_venv, CHECK, tmp_path))
    assert str(REPO) not in info["module"], "imported the source tree instead of the wheel"
    assert info["config_yaml"]
    for group in ("env", "mapper", "candidates", "detector", "describer", "selector", "memory", "task", "llm"):
        assert group in info["conf_groups"]
    assert "explore.j2" in info["templates"]
    assert "nearest_frontier" in info["selectors"]


def test_wheel_composes_configs_from_another_directory(wheel_venv, tmp_path):
    scene, selector = run_in(wheel_venv, COMPOSE, tmp_path).split()
    assert scene == "office1"
    assert selector
