"""Report rows never pool unlike runs; intervals, fallbacks and old records are shown honestly."""

from __future__ import annotations

import csv

from cogexplore.core.report import Grouping, header_lines, summarise, table_markdown, write_report
from cogexplore.core.results import ResultStore, config_key

TASKS = {"fe1": "office1", "fe2": "office2"}


def record(task="fe1", selector="vefep", seed=0, memory="window", noise=1.0, path=20.0, fallbacks=0,
           decisions=10, code="abc", **extra):
    memory_cfg = {"name": memory, "size": 10} if memory == "window" else {"name": memory}
    config = {
        "seed": seed, "time_limit_s": 2700,
        "task": {"name": task, "scene": TASKS[task], "start": {"x": 1.0, "y": 2.0}},
        "env": {"name": "sim"}, "selector": {"name": selector},
        "detector": {"name": "sim", "false_positive_scale": noise},
        "memory": memory_cfg, "llm": {"model": None},
        "output": {"topdown_png": seed % 2 == 0}, "hydra": {"x": seed},
    }
    rec = {"task": task, "scene": TASKS[task], "selector": selector, "seed": seed, "plugins": {"selector": selector},
           "path_length_m": path + seed, "direct_path_m": 10.0, "success": True, "timeout": False, "spl": 0.5,
           "sim_time_s": 30.0, "decisions": decisions, "fallbacks": fallbacks, "config": config,
           "config_key": config_key(config), "code": {"cogexplore_version": "0.1.0", "source_sha": code},
           "key": f"{task}-{selector}-{seed}-{memory}-{noise}-{code}", "run": {"finished": float(seed)}}
    rec.update(extra)
    return rec


def labelled(rows):
    return {(r["task"], r["method"], r["settings"]): r["episodes"] for r in rows}


def test_a_sweep_over_any_key_gets_one_row_per_value():
    records = [record(task=t, selector=m, memory=mem, seed=s)
               for t in TASKS for m in ("vefep", "llm") for mem in ("window", "full") for s in range(3)]
    records += [record(selector="vefep", memory="window", noise=3.0, seed=s) for s in range(2)]
    grouping = Grouping(records)
    assert grouping.split_keys == ("memory.name", "detector.false_positive_scale")  # not memory.size, task.scene
    rows = summarise(records, grouping)
    assert labelled(rows)[("fe1", "vefep", "memory=window, detector.false_positive_scale=3.0")] == 2
    assert labelled(rows)[("fe1", "vefep", "memory=window, detector.false_positive_scale=1.0")] == 3
    assert labelled(rows)[("fe2", "llm", "memory=full, detector.false_positive_scale=1.0")] == 3
    assert len(rows) == 2 * 2 * 2 + 1 and sum(r["episodes"] for r in rows) == len(records)

    md = table_markdown(rows, header_lines(records, grouping))
    shared = md.splitlines()[0]
    assert shared.startswith("Shared by all rows: ") and "env=sim" in shared and "time_limit_s=2700" in shared
    assert "llm.model=null" in shared
    assert "memory=" not in shared and "task=" not in shared and "seed" not in shared
    assert "| Settings |" in md and "| memory=full, detector.false_positive_scale=1.0 |" in md


def test_seeds_and_output_settings_pool_into_one_row():
    rows = summarise([record(seed=s) for s in range(4)])
    assert [(r["settings"], r["episodes"]) for r in rows] == [("", 4)]
    assert "| Settings |" not in table_markdown(rows)


def test_confidence_interval_only_from_five_episodes():
    four, five = summarise([record(seed=s) for s in range(4)]), summarise([record(seed=s) for s in range(5)])
    assert four[0]["path_ci_low_m"] is None and "| n<5 |" in table_markdown(four)
    lo, hi = five[0]["path_ci_low_m"], five[0]["path_ci_high_m"]
    assert lo <= five[0]["path_median_m"] <= hi and f"| [{lo:.1f}, {hi:.1f}] |" in table_markdown(five)


def test_fallback_column_marks_rows_above_ten_percent():
    records = ([record(selector="llm", seed=s, fallbacks=2) for s in range(2)]      # 4/20: marked
               + [record(selector="vefep", seed=s, fallbacks=1) for s in range(2)])  # 2/20 = 10%: not
    rows = {r["method"]: r for r in summarise(records)}
    assert (rows["llm"]["fallbacks"], rows["llm"]["decisions_total"]) == (4, 20)
    md = table_markdown(list(rows.values()))
    assert "| 4/20 \u26a0 |" in md and "| 2/20 |" in md
    assert "\u26a0 more than 10% of this row's decisions were fallbacks" in md
    assert "\u26a0" not in table_markdown([rows["vefep"]])


def test_records_of_older_code_without_the_new_fields_still_report():
    old = [{k: v for k, v in record(seed=s).items() if k not in ("config", "config_key", "code", "fallbacks",
                                                                 "timeout", "run", "plugins")}
           for s in range(2)]
    grouping = Grouping(old)
    rows = summarise(old, grouping)
    assert rows[0]["episodes"] == 2 and rows[0]["fallbacks"] is None
    md = table_markdown(rows, header_lines(old, grouping))
    assert "| ? |" in md and "unrecorded (older records)" in md


def test_report_counts_an_episode_rerun_on_new_code_once_and_names_mixed_code(tmp_path):
    store = ResultStore(tmp_path)
    for s in range(3):
        store.put(f"old{s}", record(seed=s, code="old", path=50.0))
    store.put("new0", record(seed=0, code="new", run={"finished": 99.0}))
    out = write_report(tmp_path, replays=False)
    rows = list(csv.DictReader((out / "table.csv").open()))
    assert [int(r["episodes"]) for r in rows] == [3]
    md = (out / "table.md").read_text()
    assert "1 older records of the same episodes" in md
    assert "2 code versions" in md and "source new (1 episodes)" in md and "source old (2 episodes)" in md
    assert "`detector.false_positive_scale` | `1.0` |" in (out / "settings.md").read_text()
