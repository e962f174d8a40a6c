"""examples/sample_report is a complete report of the paper_small experiment, in the report's
current format (regenerate it as its README says when the format changes)."""

from __future__ import annotations

import csv
from pathlib import Path

from cogexplore.core.report import COLUMNS, summarise

SAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sample_report"
TASKS = {"fe1", "fe2", "fe3", "office_chair", "coffee_table", "whiteboard_eraser", "bookshelf"}
METHODS = {"vefep", "frontier_utility", "oracle"}  # conf/experiment/paper_small.yaml


def _current_csv_fields() -> list[str]:
    minimal = {"task": "t", "selector": "m", "path_length_m": 1.0, "direct_path_m": 1.0, "success": True,
               "spl": 1.0, "sim_time_s": 1.0}
    return list(summarise([minimal])[0])


def test_sample_report_is_in_the_current_format():
    with (SAMPLE / "table.csv").open() as f:
        assert next(csv.reader(f)) == _current_csv_fields(), "stale sample report: regenerate it"
    md = (SAMPLE / "table.md").read_text().splitlines()
    assert md[0].startswith("Shared by all rows: ")
    header = next(line for line in md if line.startswith("| Task |"))
    titles = [t.strip() for t in header.strip("|").split("|")]
    # Settings appears only when rows differ by more than task and method.
    assert titles == [title for key, title, _ in COLUMNS if key != "settings" or "Settings" in titles]
    assert (SAMPLE / "settings.md").is_file()


def test_sample_report_covers_every_task_and_method():
    rows = list(csv.DictReader((SAMPLE / "table.csv").open()))
    assert {r["task"] for r in rows} == TASKS
    assert {r["method"] for r in rows} == METHODS
    assert len(rows) == len(TASKS) * len(METHODS)  # one row each: the experiment sweeps nothing else
    for r in rows:
        assert int(r["episodes"]) == 3, r  # the experiment's three seeds
        assert 0 <= int(r["fallbacks"]) <= int(r["decisions_total"])
        if r["method"] == "oracle":  # the A* direct-path reference
            assert abs(float(r["path_median_m"]) - float(r["direct_path_m"])) < 0.1
    for scene in ("office1", "office2", "school"):
        assert (SAMPLE / f"boxplots_{scene}.png").is_file()
    for task in TASKS:
        assert (SAMPLE / f"trajectories_{task}.png").is_file()
    replays = list((SAMPLE / "replays").glob("*.html"))
    assert replays and all("const DATA = " in p.read_text() for p in replays)
