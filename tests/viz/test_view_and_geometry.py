"""``cogexplore view`` and the simulator's static scene geometry."""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from cogexplore.core import cli
from cogexplore.core.types import Task


def test_view_without_a_recording_is_a_one_line_error(tmp_path, capsys):
    assert cli.main(["view", str(tmp_path)]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and f"no recording {tmp_path}/episode.rrd" in err and "output.rerun=true" in err


def test_view_without_a_display_prints_how_to_open_it_and_launches_nothing(tmp_path, capsys, monkeypatch):
    (tmp_path / "episode.rrd").write_bytes(b"")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.setattr(subprocess, "call", lambda *a, **k: (_ for _ in ()).throw(AssertionError("launched")))
    assert cli.main(["view", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "no display" in out and f"cogexplore view {tmp_path} --web" in out and "rerun episode.rrd" in out


def test_view_with_a_display_opens_the_viewer_on_the_recording(tmp_path, monkeypatch):
    (tmp_path / "episode.rrd").write_bytes(b"")
    monkeypatch.setenv("DISPLAY", ":0")
    calls = []
    monkeypatch.setattr(subprocess, "call", lambda command: calls.append(command) or 0)
    assert cli.main(["view", str(tmp_path)]) == 0
    assert calls and calls[0][-1] == str(tmp_path / "episode.rrd") and "rerun" in " ".join(calls[0])
    assert cli.main(["view", str(tmp_path / "episode.rrd"), "--web"]) == 0
    assert calls[1][-2:] == ["--web-viewer", str(tmp_path / "episode.rrd")]


def test_sim_scene_geometry_covers_walls_glass_floor_and_objects():
    from cogexplore.plugins.env.sim import SimEnvironment

    env = SimEnvironment()
    assert env.scene_geometry() is None  # before reset: no scene
    env.reset(Task(name="t", query="find the fire extinguisher", target="fire extinguisher", scene="office1"))
    meshes = {m.name: m for m in env.scene_geometry()}
    assert {"walls", "floor", "objects"} <= set(meshes)
    for m in meshes.values():
        assert m.vertices.shape[1] == 3 and m.triangles.shape[1] == 3
        assert m.triangles.min() >= 0 and m.triangles.max() < len(m.vertices)
        colours = np.asarray(m.colours)
        assert colours.shape in ((4,), (len(m.vertices), 4))
    objects = meshes["objects"]
    assert len(objects.labels) == len(env.world.objects)
    assert any(label.startswith("fire extinguisher") for label, _ in objects.labels)
    if env.world.has_glass():
        assert "glass" in meshes
