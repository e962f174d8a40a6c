"""SimEnvironment as the loop sees it: registry build, reset, motion, ground truth, rendering."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from cogexplore.core.errors import ConfigError
from cogexplore.core.interfaces import EnvironmentBackend, PluginContext
from cogexplore.core.registry import registry
from cogexplore.core.types import Observation, Pose, Task
from cogexplore.plugins.env.sim import SimEnvironment, load_task_file

REPO = Path(__file__).resolve().parents[3]
CORRIDOR = """
name: corridor
rooms:
  - {id: a, type: hallway, rect: [0, 0, 12, 3]}
  - {id: b, type: office, rect: [0, 3, 6, 8]}
doors:
  - {at: [3, 3], width: 1.2}
objects:
  - {id: fe, class: fire extinguisher, at: [11.9, 1.5], on: wall}
  - {id: bin, class: red bin, at: [6.0, 1.5]}
"""


def corridor_task(path, **kw) -> Task:
    base = dict(name="t", query="find the fire extinguisher", target="fire extinguisher", scene=str(path),
                start=Pose(1.0, 1.5, 0.0, 0.0))
    base.update(kw)
    return Task(**base)


def build_env(**overrides) -> SimEnvironment:
    cfg = OmegaConf.load(REPO / "conf/env/sim.yaml")
    for k, v in overrides.items():
        OmegaConf.update(cfg, k, v)
    return registry.build("env", cfg, PluginContext(seed=3))


def test_conf_yaml_lists_every_config_field():
    cfg = OmegaConf.to_container(OmegaConf.load(REPO / "conf/env/sim.yaml"))
    assert cfg.pop("name") == "sim"

    def fields(cls):
        return {f.name: f for f in dataclasses.fields(cls)}

    top = fields(SimEnvironment.Config)
    assert set(cfg) == set(top)
    for key in ("robot", "lidar", "cameras", "noise"):
        assert set(cfg[key]) == set(fields(top[key].type if isinstance(top[key].type, type) else
                                           type(getattr(SimEnvironment.Config(), key))))


def test_registry_builds_env_and_rejects_unknown_keys():
    env = build_env()
    assert isinstance(env, SimEnvironment) and isinstance(env, EnvironmentBackend)
    with pytest.raises(ConfigError, match="bogus"):
        registry.build("env", {"name": "sim", "bogus": 1}, PluginContext())


def test_reset_gives_lidar_and_three_cameras(write_scene):
    env = build_env(**{"cameras.width": 64, "cameras.height": 48})
    obs = env.reset(corridor_task(write_scene(CORRIDOR)))
    assert isinstance(obs, Observation) and obs.time_s == 0.0
    assert obs.pose == Pose(1.0, 1.5, 0.0, 0.0)
    assert obs.lidar is not None and obs.lidar.shape == (16, 360)
    assert set(obs.cameras) == {"front", "left", "right"}
    for cam in obs.cameras.values():
        assert cam.rgb.shape == (48, 64, 3) and cam.depth.shape == (48, 64)
        assert cam.instance_ids.shape == cam.region_ids.shape == (48, 64)
    assert "red bin" in obs.cameras["front"].instance_labels.values()


def test_move_along_advances_clock_and_stops_at_budget(write_scene):
    env = build_env(**{"robot.max_speed_mps": 0.5, "robot.turn_rate_dps": 90.0})
    env.reset(corridor_task(write_scene(CORRIDOR)))
    path = np.array([[1.0, 1.5, 0.0], [3.0, 1.5, 0.0], [3.0, 5.0, 0.0]])
    res = env.move_along(path, 3.0)
    assert not res.blocked and not res.reached_end
    assert res.distance_m == pytest.approx(3.0)
    assert res.observation.pose.xy == pytest.approx([3.0, 2.5])
    assert res.observation.pose.yaw == pytest.approx(math.pi / 2)
    # 3 m at 0.5 m/s plus a 90° turn at 90°/s.
    assert res.elapsed_s == pytest.approx(6.0 + 1.0)
    res2 = env.move_along(np.array([[3.0, 2.5, 0.0], [3.0, 5.0, 0.0]]), 10.0)
    assert res2.reached_end and res2.distance_m == pytest.approx(2.5)
    assert res2.observation.time_s == pytest.approx(7.0 + 5.0)


def test_blocked_move_stops_at_contact_never_teleports(write_scene):
    env = build_env()
    env.reset(corridor_task(write_scene(CORRIDOR)))
    # Straight into the office's south wall (y = 3), away from the door at x = 3.
    res = env.move_along(np.array([[1.0, 1.5, 0.0], [1.0, 6.0, 0.0]]), 10.0)
    assert res.blocked and not res.reached_end
    y = res.observation.pose.y
    assert 3.0 - 0.075 - 0.35 - 0.06 <= y <= 3.0 - 0.075 - 0.3 + 1e-6
    assert res.distance_m == pytest.approx(y - 1.5, abs=1e-6)
    # A red bin stands in the corridor at x = 6: driving through it stops in front of it.
    env.reset(corridor_task(write_scene(CORRIDOR, "c2")))
    res = env.move_along(np.array([[1.0, 1.5, 0.0], [11.0, 1.5, 0.0]]), 20.0)
    assert res.blocked and 6.0 - 0.175 - 0.36 <= res.observation.pose.x <= 6.0 - 0.175 - 0.29


def test_ground_truth_success_and_distances(write_scene):
    env = build_env()
    obs = env.reset(corridor_task(write_scene(CORRIDOR)))
    gt = env.ground_truth()
    assert not gt.is_success(obs.pose)
    fe = next(o for o in env.world.objects if o.id == "fe")
    assert gt.target_xyz == pytest.approx(fe.centre)
    # The bin sits in the corridor's middle; the path bends round it; the success region starts
    # 1 m before the extinguisher's footprint.
    assert 9.0 < gt.direct_path_m < 11.2
    assert gt.geodesic_distance(obs.pose.xyz) == pytest.approx(gt.direct_path_m, rel=0.08)
    path = gt.shortest_path(obs.pose.xyz)
    assert gt.is_success(Pose(*path[-1][:2]))
    res = env.move_along(path, 100.0)
    assert res.reached_end and not res.blocked
    assert gt.is_success(res.observation.pose)
    assert gt.geodesic_distance(res.observation.pose.xyz) == pytest.approx(0.0, abs=0.15)
    assert math.isinf(gt.geodesic_distance(np.array([30.0, 30.0, 0.0])))


def test_render_topdown_writes_png(write_scene, tmp_path):
    env = build_env()
    env.reset(load_task_file(REPO / "conf/task/fe1.yaml"))
    out = tmp_path / "top.png"
    traj = np.array([[3.25, 12.15], [6.5, 10.0], [20.0, 9.2]])
    extent = env.render_topdown(out, traj)
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    x0, y0, x1, y1 = env.world.bounds
    assert extent == [x0, x1, y0, y1]


def test_bare_map_spans_the_scene_bounds_edge_to_edge(write_scene, tmp_path):
    import matplotlib.image as mpimg

    env = build_env()
    env.reset(load_task_file(REPO / "conf/task/fe1.yaml"))
    x0, x1, y0, y1 = env.render_topdown(tmp_path / "map.png", None, bare=True)
    h, w = mpimg.imread(tmp_path / "map.png").shape[:2]
    assert abs(w / h - (x1 - x0) / (y1 - y0)) < 0.02  # no margins: the aspect is the scene's


def test_procedural_scene_by_name_with_automatic_start():
    env = build_env(cameras_enabled=False)
    task = Task(name="p", query="find the desk", target="desk", scene="procedural:office:7")
    obs = env.reset(task)
    assert obs.cameras == {} and obs.lidar is not None
    gt = env.ground_truth()
    assert math.isfinite(gt.direct_path_m) and not gt.is_success(obs.pose)


def test_standalone_render_of_a_scene(tmp_path):
    from cogexplore.plugins.env.sim import render_scene

    out = render_scene("office2", tmp_path / "office2.png", targets=["exec_chair"])
    assert out.read_bytes()[:4] == b"\x89PNG"


def test_entry_point_resolves():
    assert registry.check("env", "sim") is None
    assert registry.load("env", "sim") is SimEnvironment
