"""examples/plugin_template, installed for real next to the cogexplore wheel, is found by name,
composes from its own shipped config file and passes its own (contract-based) tests."""

from __future__ import annotations

import subprocess

import pytest
from venv_helpers import REPO, pip_into, run_in

TEMPLATE = REPO / "examples" / "plugin_template"

FIND = r"""
from cogexplore.core.registry import registry
spec = registry.spec("selector", "far_new")
print(spec.distribution, registry.load("selector", "far_new").__name__)
"""

COMPOSE = r"""
from hydra import compose, initialize_config_module
with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
    cfg = compose(config_name="config", overrides=["selector=far_new"])
print(cfg.selector.name, cfg.selector.target_confidence)
"""


@pytest.fixture(scope="module")
def template_venv(wheel_venv):
    pip_into(wheel_venv, str(TEMPLATE))
    return wheel_venv


def test_installed_template_selector_is_found_by_name(template_venv, tmp_path):
    assert run_in(template_venv, FIND, tmp_path).split() == ["cogexplore-plugin-template", "FarNewSelector"]


def test_template_config_composes_from_its_own_package(template_venv, tmp_path):
    assert run_in(template_venv, COMPOSE, tmp_path).split() == ["far_new", "0.6"]


def test_template_tests_pass_against_the_installed_packages(template_venv, tmp_path):
    out = subprocess.run(
        [str(template_venv), "-m", "pytest", "-q", "-p", "no:cacheprovider", str(TEMPLATE / "tests")],
        cwd=tmp_path, capture_output=True, text=True,
    )
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
    assert " passed" in out.stdout and "failed" not in out.stdout
