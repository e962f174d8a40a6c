"""cogexplore's own config and a third-party plugin's shipped config reach composition however
cogexplore was installed: a wheel, an editable install (what ``scripts/install.sh`` does) and an
editable install in setuptools' ``compat`` mode.

Before the search-path plugin was registered by the command itself, a default editable install
hid it from Hydra's plugin scan ("Could not find 'selector/far_new'"), and a compat install could
not import ``cogexplore.conf`` at all.
"""

from __future__ import annotations

import subprocess

import pytest
from venv_helpers import INSTALL_MODES, REPO, borrowing_venv, pip_into, run_in

TEMPLATE = REPO / "examples" / "plugin_template"

OWN_DATA = r"""
import importlib.resources as res
from hydra import compose, initialize_config_module
with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
    cfg = compose(config_name="config", overrides=["task=fe3"])
templates = res.files("cogexplore.prompts") / "templates"
print(cfg.task.name, cfg.selector.name != "", (templates / "explore.j2").is_file())
"""


@pytest.fixture(scope="module", params=INSTALL_MODES)
def mode_venv(request, tmp_path_factory):
    if request.param == "wheel":  # the session's wheel venv: no second wheel build
        py = request.getfixturevalue("wheel_venv")
    else:
        py = borrowing_venv(tmp_path_factory.mktemp(request.param), request.param)
    pip_into(py, str(TEMPLATE))
    return request.param, py


PROMPTS_PROJECT = {
    "pyproject.toml": """
[build-system]
requires = ["setuptools>=69"]
build-backend = "setuptools.build_meta"
[project]
name = "cogexplore-test-prompts"
version = "0.1.0"
[project.entry-points."cogexplore.prompts"]
test_prompts = "test_prompts"
[tool.setuptools.package-data]
test_prompts = ["templates/*.j2"]
""",
    "test_prompts/__init__.py": "",
    "test_prompts/templates/plugin_hello.j2": "hello {{ who }} from a plugin",
}

PLUGIN_PROMPT = r"""
from cogexplore.core.prompts import PromptLibrary
print(PromptLibrary().render("plugin_hello.j2", who="robot").text)
"""


def test_plugin_prompt_templates_are_found(mode_venv, tmp_path):
    mode, py = mode_venv
    project = tmp_path / "project"
    for rel, text in PROMPTS_PROJECT.items():
        (project / rel).parent.mkdir(parents=True, exist_ok=True)
        (project / rel).write_text(text)
    pip_into(py, str(project))
    assert run_in(py, PLUGIN_PROMPT, tmp_path).strip() == "hello robot from a plugin", mode


def cogexplore(py, *args, cwd):
    return subprocess.run([str(py.parent / "cogexplore"), *args], cwd=cwd, capture_output=True, text=True)


def test_own_config_and_prompts_resolve(mode_venv, tmp_path):
    mode, py = mode_venv
    assert run_in(py, OWN_DATA, tmp_path).split() == ["fe3", "True", "True"], mode


def test_plugin_config_composes_from_the_command_line(mode_venv, tmp_path):
    mode, py = mode_venv
    out = cogexplore(py, "selector=far_new", "task=fe3", "--cfg", "job", cwd=tmp_path)
    assert out.returncode == 0, f"{mode}: {out.stderr}"
    assert "name: far_new" in out.stdout and "target_confidence: 0.6" in out.stdout, mode


def test_plugins_check_passes_for_the_template(mode_venv, tmp_path):
    mode, py = mode_venv
    out = cogexplore(py, "plugins", "--check", cwd=tmp_path)
    assert out.returncode == 0, f"{mode}: {out.stdout}{out.stderr}"
    row = next(ln for ln in out.stdout.splitlines() if ln.split()[:2] == ["selector", "far_new"])
    assert "cogexplore-plugin-template" in row and row.rstrip().endswith("yes"), row
