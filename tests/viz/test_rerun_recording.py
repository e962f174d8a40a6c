"""``output.rerun=true``: an episode recorded as ``episode.rrd`` and read back with rerun's own API."""

from __future__ import annotations

import json
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_module

from cogexplore.core.app import run_from_config

# rerun-sdk is a test dependency (extras test and viz): a missing one fails here, it is not skipped.
import pyarrow as pa
from rerun.chunk import RrdReader

from cogexplore.viz import rerun_recorder as R


def _compose(*overrides: str):
    with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
        return compose(config_name="config", overrides=["task=fe3", "selector=frontier_utility", *overrides])


def _read(path: Path) -> tuple[dict[str, dict[str, list]], set[str]]:
    """entity path -> component -> [(timeline values..., value)] rows; plus the static entities."""
    rows: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    static: set[str] = set()
    for chunk in RrdReader(path).stream():
        entity = chunk.entity_path.lstrip("/")
        if chunk.is_static:
            static.add(entity)
        batch = chunk.to_record_batch()
        names = batch.schema.names
        # Timeline values as integers (sequences; sim_time in nanoseconds).
        index = {t: batch.column(t).cast(pa.int64()).to_pylist() for t in ("sense", "decision", "sim_time")
                 if t in names}
        for name in names:
            if ":" not in name:
                continue
            values = batch.column(name).to_pylist()
            for i, v in enumerate(values):
                if v is not None:
                    rows[entity][name].append(({t: col[i] for t, col in index.items()}, v))
    return rows, static


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    run = tmp_path_factory.mktemp("rerun") / "run"
    result = run_from_config(_compose("output.rerun=true", "loop.max_decisions=3"), run)
    records = [json.loads(line) for line in (run / "decisions.jsonl").read_text().splitlines()]
    rows, static = _read(run / "episode.rrd")
    return result, records, rows, static


def test_one_pose_per_sensing_step_and_one_candidate_set_per_decision(recorded):
    result, records, rows, _ = recorded
    decisions = result["decisions"]
    assert decisions == len(records) >= 2
    # Every pose in the trajectory was sensed, except the final one of a success (not sensed).
    senses = len(result["trajectory"]) - (1 if result["success"] and decisions else 0)
    poses = rows[R.POSE]["Transform3D:translation"]
    assert sorted(t["sense"] for t, _ in poses) == list(range(senses))
    np.testing.assert_allclose([v[0] for _, v in sorted(poses, key=lambda r: r[0]["sense"])],
                               np.array(result["trajectory"][:senses]), atol=2e-3)
    assert sorted(t["sense"] for t, _ in rows[R.LIDAR]["Points3D:positions"]) == list(range(senses))

    candidates = sorted(rows[R.CANDIDATES]["Points3D:positions"], key=lambda r: r[0]["decision"])
    assert [t["decision"] for t, _ in candidates] == list(range(decisions))
    for (t, points), record in zip(candidates, records):
        assert len(points) == len(record["candidates"])
        assert t["sense"] == record["trajectory_index"]
        assert t["sim_time"] / 1e9 == pytest.approx(record["time_s"], abs=1e-6)
    chosen = sorted(rows[R.CHOSEN]["Points3D:positions"], key=lambda r: r[0]["decision"])
    assert [np.round(v[0], 3).tolist() for _, v in chosen] == [r["chosen"]["xyz"] for r in records]
    labels = sorted(rows[R.CANDIDATES]["Points3D:labels"], key=lambda r: r[0]["decision"])
    for (_, text), record in zip(labels, records):
        new = {c["number"] for c in record["candidates"] if c["new"]}
        assert [t.split()[0] for t in text] == [str(c["number"]) for c in record["candidates"]]
        assert {int(t.split()[0]) for t in text if " new" in t} == new


def test_each_decision_text_holds_its_justification_and_the_map_is_logged_per_decision(recorded):
    result, records, rows, _ = recorded
    texts = {t["decision"]: v[0] for t, v in rows[R.REASONING]["TextDocument:text"]}
    assert sorted(texts) == list(range(len(records)))
    for record in records:
        assert record["justification"] and record["justification"] in texts[record["step"]]
        assert record["description"] in texts[record["step"]]
    # The map each decision saw (and the final one): decisions 0..N.
    for entity, component in ((R.OCCUPIED_VOXELS, "Points3D:positions"), (R.TRAVERSABILITY, "Mesh3D:albedo_texture_buffer")):
        assert sorted(t["decision"] for t, _ in rows[entity][component]) == list(range(len(records) + 1)), entity
    assert len(rows[R.OCCUPIED_VOXELS]["Points3D:positions"][-1][1]) > 100
    for camera in ("front", "left", "right"):
        images = rows[f"{R.CAMERAS}/{camera}/rgb"]["Image:buffer"]
        assert sorted(t["decision"] for t, _ in images) == list(range(len(records)))
        assert rows[f"{R.CAMERAS}/{camera}/depth"]["DepthImage:buffer"]


def test_ground_truth_and_scene_geometry_are_static_and_named(recorded):
    _, _, rows, static = recorded
    assert R.GT_TARGET in static
    assert "GROUND TRUTH" in rows[R.GT_TARGET]["Points3D:labels"][0][1][0]
    assert {f"{R.SCENE}/walls", f"{R.SCENE}/objects", f"{R.SCENE}/floor"} <= static
    tracks = rows[R.OBJECTS]["Points3D:labels"]
    assert tracks and all(any(ch.isdigit() for ch in label) for _, labels in tracks for label in labels)


def test_default_run_writes_no_recording_and_never_imports_rerun(tmp_path):
    code = (
        "import sys\n"
        "from pathlib import Path\n"
        "from hydra import compose, initialize_config_module\n"
        "from cogexplore.core.app import run_from_config\n"
        "with initialize_config_module(config_module='cogexplore.conf', version_base='1.3'):\n"
        "    cfg = compose(config_name='config', overrides=['task=fe3', 'selector=frontier_utility',"
        " 'loop.max_decisions=1'])\n"
        f"run_from_config(cfg, Path({str(tmp_path / 'run')!r}))\n"
        "print('rerun' in sys.modules, 'cogexplore.viz.rerun_recorder' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split()[-2:] == ["False", "False"]
    assert (tmp_path / "run" / "result.json").is_file() and not (tmp_path / "run" / "episode.rrd").exists()


def test_missing_extra_is_a_one_line_error_naming_it(monkeypatch):
    from cogexplore.core.errors import ConfigError

    monkeypatch.setitem(sys.modules, "rerun", None)
    monkeypatch.delitem(sys.modules, "cogexplore.viz.rerun_recorder")
    with pytest.raises(ConfigError, match=r"output.rerun=true needs the optional extra 'viz'.*cogexplore\[viz\]"):
        import cogexplore.viz.rerun_recorder  # noqa: F401
