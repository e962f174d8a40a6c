"""The README's plugin path, as a new user follows it, in a fresh copy of this checkout:

    bash scripts/install.sh                      # editable install into ./.venv
    .venv/bin/pip install ./examples/plugin_template
    .venv/bin/cogexplore selector=far_new task=fe3
    pytest examples/plugin_template/tests

Unlike tests/test_plugin_template.py (the template next to a wheel, deps borrowed), nothing here
is borrowed: install.sh makes its own venv from the configured package index (torch 2.13.0
included), so this takes a few minutes and is marked slow; ``.ci/run`` runs it (its ``pytest -q``
deselects no marker).
"""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest
from venv_helpers import REPO

pytestmark = pytest.mark.slow


def run(args, cwd, timeout=600):
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH", "PYTHONHOME")}
    env.update(HYDRA_FULL_ERROR="0", COGEXPLORE_DEBUG="0")
    out = subprocess.run([str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    assert out.returncode == 0, f"{' '.join(map(str, args))} exited {out.returncode}:\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}"
    return out.stdout


@pytest.fixture(scope="module")
def checkout(tmp_path_factory):
    """A copy of this working tree (tracked and new files, as a clone with these changes would
    have), installed by ``scripts/install.sh`` exactly as the README says, plus the template."""
    dest = tmp_path_factory.mktemp("readme") / "cogexplore"
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                            cwd=REPO, capture_output=True, text=True, check=True).stdout
    for rel in filter(None, listed.split("\0")):
        src = REPO / rel
        if src.is_file():  # a tracked file deleted in the working tree is not part of it
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    run(["bash", "scripts/install.sh"], cwd=dest, timeout=1800)
    run([dest / ".venv/bin/pip", "install", "-q", "./examples/plugin_template"], cwd=dest)
    return dest


def test_plugin_selector_runs_an_episode_after_the_readme_install(checkout, tmp_path):
    out = run([checkout / ".venv/bin/cogexplore", "selector=far_new", "task=fe3", "loop.max_decisions=2",
               "time_limit_s=120"], cwd=tmp_path)
    assert "fe3 [far_new, seed" in out, out
    assert list(tmp_path.glob("outputs/*/*/result.json")), "no result.json written"


def test_template_tests_pass_after_the_readme_install(checkout):
    run([checkout / ".venv/bin/pip", "install", "-q", "pytest"], cwd=checkout)
    out = run([checkout / ".venv/bin/pytest", "-q", "-p", "no:cacheprovider", "examples/plugin_template/tests"],
              cwd=checkout)
    assert " passed" in out and "failed" not in out, out
