"""examples/sample_report is a complete report of the paper_small experiment."""

from __future__ import annotations

import csv
from pathlib import Path

SAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sample_report"
TASKS = {"fe1", "fe2", "fe3", "office_chair", "coffee_table", "whiteboard_eraser", "bookshelf"}


def test_sample_report_covers_every_task_and_method():
    rows = list(csv.DictReader((SAMPLE / "table.csv").open()))
    assert {r["task"] for r in rows} == TASKS
    assert {r["method"] for r in rows} == {"vefep", "frontier_utility", "oracle"}
    for r in rows:
        assert int(r["episodes"]) == 3, r  # the experiment's three seeds
        if r["method"] == "oracle":  # the A* direct-path reference
            assert abs(float(r["path_median_m"]) - float(r["direct_path_m"])) < 0.1
    for scene in ("office1", "office2", "school"):
        assert (SAMPLE / f"boxplots_{scene}.png").is_file()
    for task in TASKS:
        assert (SAMPLE / f"trajectories_{task}.png").is_file()
    replays = list((SAMPLE / "replays").glob("*.html"))
    assert replays and all("const DATA = " in p.read_text() for p in replays)
