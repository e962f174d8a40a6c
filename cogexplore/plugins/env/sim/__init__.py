"""The built-in simulator (``env=sim``): YAML scenes, a Spot-like robot, Open3D ray-cast sensors.

Scenes are found by name (``office1``, ``office2``, ``school``), as ``procedural:<kind>:<seed>``
or by file path; see ``scenes/SCENES.md`` for the file format.
"""

from cogexplore.plugins.env.sim.environment import SimConfig, SimEnvironment
from cogexplore.plugins.env.sim.render import render_scene, render_world
from cogexplore.plugins.env.sim.scene import Scene, load_scene
from cogexplore.plugins.env.sim.tasks import load_task_file, procedural_task, task_from_mapping
from cogexplore.plugins.env.sim.world import World, build_world

__all__ = ["SimEnvironment", "SimConfig", "Scene", "World", "load_scene", "build_world", "render_world",
           "render_scene", "procedural_task", "task_from_mapping", "load_task_file"]
