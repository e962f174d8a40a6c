"""The built-in scenes and the seven paper tasks (Table 1 of the CogExplore paper)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from cogexplore.core.types import Task
from cogexplore.plugins.env.sim import SimEnvironment, load_task_file
from cogexplore.plugins.env.sim.groundtruth import visible_from
from cogexplore.plugins.env.sim.objects import OBJECT_CLASSES
from cogexplore.plugins.env.sim.tasks import TASK_KEYS

REPO = Path(__file__).resolve().parents[3]
PAPER_DIRECT_PATH = {"fe1": 25.2, "fe2": 27.1, "fe3": 15.6, "office_chair": 33.7, "coffee_table": 26.2,
                     "whiteboard_eraser": 26.1, "bookshelf": 13.0}
PAPER_AREA = {"office1": 572.0, "office2": 1450.0, "school": 1287.0}
TASK_SCENE = {"fe1": "office1", "fe2": "office1", "fe3": "office1", "office_chair": "office2",
              "coffee_table": "office2", "whiteboard_eraser": "school", "bookshelf": "school"}


@pytest.fixture(scope="module")
def env():
    e = SimEnvironment()
    e.config.cameras_enabled = False
    return e


@pytest.mark.parametrize("name", sorted(PAPER_DIRECT_PATH))
def test_task_matches_paper_direct_path_and_area(env, name):
    raw = OmegaConf.to_container(OmegaConf.load(REPO / f"conf/task/{name}.yaml"))
    assert list(raw) == list(TASK_KEYS)  # exactly the keys the loop maps onto Task
    task = load_task_file(REPO / f"conf/task/{name}.yaml")
    assert isinstance(task, Task) and task.scene == TASK_SCENE[name]
    assert task.labels[0] == task.target and task.success_radius_m == 1.0
    assert task.target in OBJECT_CLASSES
    obs = env.reset(task)
    gt = env.ground_truth()
    assert gt.direct_path_m == pytest.approx(PAPER_DIRECT_PATH[name], rel=0.10)
    assert env.world.free_floor_area_m2 == pytest.approx(PAPER_AREA[task.scene], rel=0.10)
    # The target is not visible from the start in any direction (cameras see through glass).
    eye = np.array([obs.pose.x, obs.pose.y, env.config.cameras.height_m])
    for t in gt.targets:
        assert not visible_from(env.world, eye, t, "camera")[0]
    assert not gt.is_success(obs.pose)


@pytest.mark.parametrize("scene,target,lookalike", [
    ("office1", "fire extinguisher", "red bin"),
    ("office2", "office chair", "chair"),
    ("office2", "coffee table", "table"),
    ("school", "whiteboard eraser", "marker"),
    ("school", "whiteboard eraser", "desk"),
    ("school", "bookshelf", "cabinet"),
])
def test_scenes_carry_distractors(env, scene, target, lookalike):
    world = env.load(scene)
    classes = [o.cls for o in world.objects]
    assert target in classes and classes.count(lookalike) >= 1


def test_glass_and_outdoor_features():
    env = SimEnvironment()
    w2 = env.load("office2")
    assert any(r.outdoor for r in w2.rooms)
    assert any(p.glass for p in w2.wall_pieces)
    # The garden fence is low; the building walls are full height.
    garden = next(i for i, r in enumerate(w2.rooms) if r.outdoor)
    assert w2.rooms[garden].height < 2.0


def test_scene_dirs_are_searched_first(tmp_path):
    (tmp_path / "office1.yaml").write_text(
        "name: mine\nrooms:\n  - {id: a, type: office, rect: [0, 0, 4, 4]}\n")
    env = SimEnvironment()
    env.config.scene_dirs = [str(tmp_path)]
    assert env.load("office1").scene.name == "mine"
    env.config.scene_dirs = []
    assert env.load("office1").scene.name == "office1"
