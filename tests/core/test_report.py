"""The report over a small sweep of test-double episodes: tables, statistics, figures, replays."""

from __future__ import annotations

import csv
import json

import pytest

from cogexplore.core.errors import CogExploreError
from cogexplore.core.replay import render_replay
from cogexplore.core.report import bootstrap_median_ci, load_records, summarise, write_report


def test_records_load_once_per_episode(sweep):
    recs = load_records(sweep)
    assert len(recs) == 6 and len({r["key"] for r in recs}) == 6


def test_table_has_one_row_per_task_and_method(sweep):
    out = write_report(sweep)
    rows = list(csv.DictReader((out / "table.csv").open()))
    assert sorted(r["method"] for r in rows) == ["double", "nearest_first"]
    for r in rows:
        assert int(r["episodes"]) == 3
        assert r["path_ci_low_m"] == r["path_ci_high_m"] == ""  # 3 episodes: no interval
        assert int(r["fallbacks"]) == 0 and int(r["decisions_total"]) > 0
    md = (out / "table.md").read_text()
    table = [line for line in md.splitlines() if line.startswith("| two_rooms |")]
    assert len(table) == len(rows) and all("| n<5 |" in line for line in table)
    assert md.startswith("Shared by all rows: ") and "env=double" in md.splitlines()[0]
    assert "| two_rooms | double | nearest_first |" in (out / "significance.md").read_text()
    assert "success" in (out / "failures.md").read_text()
    png = out / "boxplots_two_rooms.png"
    assert png.is_file() and png.read_bytes()[:4] == b"\x89PNG"
    replays = sorted((out / "replays").glob("*.html"))
    assert len(replays) == 6


def test_replay_embeds_every_decision_without_external_resources(sweep):
    rec = load_records(sweep)[0]
    decisions = [json.loads(line) for line in open(f"{rec['run_dir']}/decisions.jsonl")]
    page = render_replay(rec, decisions)
    assert "http://" not in page.replace("http://www.w3.org/2000/svg", "")
    assert "https://" not in page
    start = page.index("const DATA = ") + len("const DATA = ")
    data = json.loads(page[start : page.index(";\n", start)])
    assert len(data["decisions"]) == len(decisions)
    assert data["decisions"][0]["justification"] == decisions[0]["justification"]


def test_summary_statistics():
    lo, hi = bootstrap_median_ci(__import__("numpy").array([10.0, 11.0, 12.0, 13.0, 40.0]))
    assert 10.0 <= lo <= 12.0 <= hi <= 40.0
    rows = summarise([
        {"task": "t", "selector": "a", "path_length_m": p, "direct_path_m": 5.0, "success": s, "timeout": not s,
         "spl": 0.5 if s else 0.0, "sim_time_s": 10.0}
        for p, s in ((10.0, True), (20.0, False))
    ])
    assert rows[0]["success_rate"] == 0.5 and rows[0]["timeouts"] == 1 and rows[0]["path_mean_m"] == 15.0


def test_report_on_a_directory_without_records_names_it(tmp_path):
    with pytest.raises(CogExploreError, match=str(tmp_path)):
        load_records(tmp_path)


def test_bootstrap_interval_does_not_depend_on_record_order():
    import numpy as np

    values = np.array([48.9, 13.5, 95.1, 122.8, 40.7, 12.7, 300.0, 64.8, 17.4, 87.3, 51.0, 33.3, 20.1, 70.2, 15.5])
    reference = bootstrap_median_ci(values)
    rng = np.random.default_rng(3)
    for _ in range(5):
        assert bootstrap_median_ci(rng.permutation(values)) == reference


def test_replay_cap_keeps_a_spread_over_tasks_and_methods():
    from cogexplore.core.report import replay_order

    records = [{"task": t, "selector": m, "seed": s} for t in ("b", "a") for m in ("y", "x") for s in (2, 0, 1)]
    order = [(r["task"], r["selector"], r["seed"]) for r in replay_order(records)]
    assert order[:4] == [("a", "x", 0), ("a", "y", 0), ("b", "x", 0), ("b", "y", 0)]
    assert order[4:6] == [("a", "x", 1), ("a", "y", 1)] and len(order) == 12 and len(set(order)) == 12
