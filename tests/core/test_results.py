"""Episode keys, the result store and the per-run outputs."""

from __future__ import annotations

import json

from double_episodes import episode_cfg, register_doubles

from cogexplore.core.app import run_from_config
from cogexplore.core.registry import registry
from cogexplore.core.results import ResultStore, episode_key, write_json_atomic
from cogexplore.testing.doubles import DOUBLES


CODE = {"cogexplore_version": "0.1.0", "source_sha": "s", "distributions": {"cogexplore": "0.1.0"}, "modules": {}}


def test_key_ignores_output_settings_but_not_what_the_episode_does():
    base = {"seed": 0, "selector": {"name": "a"}, "output": {"topdown_png": True}}
    assert episode_key(base, CODE) == episode_key({**base, "output": {"topdown_png": False}}, CODE)
    assert episode_key(base, CODE) != episode_key({**base, "seed": 1}, CODE)
    assert episode_key(base, CODE) != episode_key({**base, "selector": {"name": "b"}}, CODE)


def test_atomic_write_leaves_no_temporary_files(tmp_path):
    write_json_atomic(tmp_path / "r.json", {"x": float("inf"), "y": [1.5]})
    assert json.loads((tmp_path / "r.json").read_text()) == {"x": None, "y": [1.5]}
    assert [p.name for p in tmp_path.iterdir()] == ["r.json"]


def test_store_ignores_corrupt_and_foreign_records(tmp_path):
    store = ResultStore(tmp_path)
    store.put("abc", {"task": "t"})
    (store.episodes / "bad.json").write_text("{not json")
    (store.episodes / "other.json").write_text(json.dumps({"key": "mismatch"}))
    assert store.get("abc")["task"] == "t"
    assert [r["key"] for r in store.records()] == ["abc"]


def test_run_writes_outputs_and_a_rerun_skips_the_finished_episode(tmp_path):
    register_doubles()
    try:
        cfg = episode_cfg()
        first = run_from_config(cfg, tmp_path / "run1", store_dir=tmp_path)
        assert (tmp_path / "run1" / "result.json").is_file()
        lines = (tmp_path / "run1" / "decisions.jsonl").read_text().splitlines()
        assert len(lines) == first["decisions"] and json.loads(lines[0])["step"] == 0
        for field in ("success", "path_length_m", "sim_time_s", "direct_path_m", "spl", "decisions", "key"):
            assert field in first
        again = run_from_config(cfg, tmp_path / "run2", store_dir=tmp_path)
        assert again.get("skipped") and again["key"] == first["key"]
        assert not (tmp_path / "run2").exists()
        other = run_from_config(episode_cfg(seed=1), tmp_path / "run3", store_dir=tmp_path)
        assert not other.get("skipped")
        assert len(ResultStore(tmp_path).records()) == 2
    finally:
        for slot in DOUBLES:
            registry.unregister(slot, "double")
