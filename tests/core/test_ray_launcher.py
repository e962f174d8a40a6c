"""The Ray launcher preset runs a sweep on a local Ray cluster it starts itself.

Needs the optional extra, in its own virtual environment (hydra-ray-launcher pins an older
cloudpickle than the joblib launcher wants):

    python3 -m venv .venv-ray && .venv-ray/bin/pip install torch==2.13.0
    .venv-ray/bin/pip install -e '.[test,ray]' && .venv-ray/bin/pytest -m ray tests/core/test_ray_launcher.py
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys

import pytest

pytestmark = [
    pytest.mark.ray,
    pytest.mark.skipif(importlib.util.find_spec("hydra_plugins.hydra_ray_launcher") is None,
                       reason="the 'ray' extra (hydra-ray-launcher) is not installed"),
]


def test_ray_local_preset_runs_a_sweep(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "cogexplore", "-m", "hydra/launcher=ray_local", "seed=0,1", "task=fe3",
         "selector=frontier_utility", "time_limit_s=60", "output.topdown_png=false", f"hydra.sweep.dir={tmp_path}"],
        capture_output=True, text=True, env={**os.environ, "CI": "1"}, timeout=900,
    )
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    records = [json.loads(p.read_text()) for p in (tmp_path / "episodes").glob("*.json")]
    assert sorted(r["seed"] for r in records) == [0, 1]
    assert len({r["run"]["pid"] for r in records}) == 2  # each episode ran in a Ray worker process
