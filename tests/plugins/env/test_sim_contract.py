"""The simulator passes the environment contract, on a paper task and on a procedural scene."""

from __future__ import annotations

from importlib.resources import files

from cogexplore.core.types import Task
from cogexplore.plugins.env.sim import load_task_file
from cogexplore.testing.contracts import EnvironmentContract

SIM_CAMERAS = ("front", "left", "right")


class TestSimOnAPaperTask(EnvironmentContract):
    plugin_name = "sim"
    task = load_task_file(str(files("cogexplore.conf") / "task" / "fe1.yaml"))
    camera_names = SIM_CAMERAS
    renders_topdown = True


class TestSimOnAProceduralScene(EnvironmentContract):
    """No start in the task: the simulator picks one; lidar only (cameras off)."""

    plugin_name = "sim"
    config_overrides = {"cameras_enabled": False}
    task = Task(name="proc", query="find the sofa", target="sofa", scene="procedural:home:5")
    renders_topdown = True
