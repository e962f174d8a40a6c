"""Shared helpers of the hardening tests (a uniquely named module, imported directly)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[2]


def compose(overrides: list[str]):
    """The composed Hydra config of ``cogexplore <overrides>``, as the CLI would build it."""
    from hydra import compose as hydra_compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra

    GlobalHydra.instance().clear()
    with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
        return hydra_compose(config_name="config", overrides=overrides)


def llm_overrides(url: str, *extra: str) -> list[str]:
    """An LLM episode against a local server, quick to fail over."""
    return [
        "selector=llm",
        "llm=openai_compatible",
        f"llm.api_base={url}",
        "output.topdown_png=false",
        *extra,
    ]


def decisions(run_dir: Path) -> list[dict[str, Any]]:
    path = Path(run_dir) / "decisions.jsonl"
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def cli(*args: str, env: dict[str, str] | None = None, cwd: Path | None = None, timeout: float = 300):
    """Run the real ``cogexplore`` command in a subprocess."""
    full_env = {**os.environ, "CI": "1", **(env or {})}
    full_env.pop("COGEXPLORE_DEBUG", None)
    full_env.pop("HYDRA_FULL_ERROR", None)
    if env and "COGEXPLORE_DEBUG" in env:
        full_env["COGEXPLORE_DEBUG"] = env["COGEXPLORE_DEBUG"]
    return subprocess.run(
        [sys.executable, "-m", "cogexplore", *args],
        capture_output=True,
        text=True,
        env=full_env,
        cwd=str(cwd) if cwd else None,
        timeout=timeout,
    )
