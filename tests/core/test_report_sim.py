"""The report over real simulator episodes draws bird's-eye trajectory overlays per task."""

from __future__ import annotations

from pathlib import Path

from hydra import compose, initialize_config_module

from cogexplore.core.app import run_from_config
from cogexplore.core.report import write_report


def test_report_draws_trajectory_overlays_from_the_stored_config(tmp_path: Path):
    for selector, extra in (("oracle", []), ("random", ["loop.max_decisions=2"])):
        with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
            cfg = compose(config_name="config", overrides=["task=fe3", f"selector={selector}", *extra])
        run_from_config(cfg, tmp_path / selector, store_dir=tmp_path)
    out = write_report(tmp_path, max_replays=1)
    png = out / "trajectories_fe3.png"
    assert png.is_file() and png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 20_000
    assert len(list((out / "replays").glob("*.html"))) == 1
    table = (out / "table.md").read_text()
    assert "| fe3 | oracle |" in table and "| fe3 | random |" in table
