"""Helpers for the simulator tests: small inline scenes written to tmp_path."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest


@pytest.fixture
def write_scene(tmp_path: Path):
    """write_scene(yaml_text, name="scene") -> path of the written scene file."""

    def write(text: str, name: str = "scene") -> Path:
        p = tmp_path / f"{name}.yaml"
        p.write_text(textwrap.dedent(text))
        return p

    return write
