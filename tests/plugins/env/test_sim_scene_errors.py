"""Malformed scene files fail at load with one line naming the file, the field path and the problem."""

from __future__ import annotations

import pytest

from cogexplore.core.errors import SceneError
from cogexplore.core.types import Pose, Task
from cogexplore.plugins.env.sim import SimEnvironment

OK_ROOMS = """
rooms:
  - {id: a, type: office, rect: [0, 0, 5, 5]}
  - {id: b, type: hallway, rect: [5, 0, 8, 5]}
doors:
  - {at: [5, 2.5]}
"""

CASES = [
    ("missing_rooms", "name: x\n", "rooms", "missing required field"),
    ("missing_type", "rooms:\n  - {id: a, rect: [0, 0, 5, 5]}\n", "rooms[0].type", "missing required field"),
    ("wrong_type", "rooms:\n  - {id: a, type: office, rect: [0, 0, five, 5]}\n", "rooms[0].rect[2]",
     "expected a number"),
    ("rooms_not_list", "rooms: {id: a}\n", "rooms", "non-empty list"),
    ("unknown_field", "rooms:\n  - {id: a, type: office, rect: [0, 0, 5, 5], colour: red}\n", "rooms[0].colour",
     "unknown field"),
    ("unknown_room_type", "rooms:\n  - {id: a, type: spaceship, rect: [0, 0, 5, 5]}\n", "rooms[0].type",
     "unknown room type"),
    ("self_crossing", "rooms:\n  - {id: a, type: office, polygon: [[0, 0], [4, 4], [4, 0], [0, 4]]}\n",
     "rooms[0].polygon", "cross"),
    ("overlap", "rooms:\n  - {id: a, type: office, rect: [0, 0, 5, 5]}\n"
                "  - {id: b, type: office, rect: [4, 0, 9, 5]}\n", "rooms[1].polygon", "overlaps rooms[0]"),
    ("disconnected", "rooms:\n  - {id: a, type: office, rect: [0, 0, 5, 5]}\n"
                     "  - {id: b, type: office, rect: [5, 0, 9, 5]}\n", "rooms[", "not connected"),
    ("narrow_door", "rooms:\n  - {id: a, type: office, rect: [0, 0, 5, 5]}\n"
                    "  - {id: b, type: office, rect: [5, 0, 9, 5]}\ndoors:\n  - {at: [5, 2.5], width: 0.5}\n",
     "rooms[", "not connected"),
    ("door_off_wall", OK_ROOMS + "  - {at: [2.5, 2.5]}\n", "doors[1].at", "not on any wall"),
    ("unknown_class", OK_ROOMS + "objects:\n  - {class: flux capacitor, at: [1, 1]}\n", "objects[0].class",
     "unknown object class 'flux capacitor'"),
    ("object_outside", OK_ROOMS + "objects:\n  - {class: desk, at: [20, 1]}\n", "objects[0].at",
     "outside every room"),
    ("bad_support", OK_ROOMS + "objects:\n  - {class: laptop, on: nothing_here}\n", "objects[0].on",
     "no object with id 'nothing_here'"),
    ("furniture_needs_support", OK_ROOMS + "objects:\n  - {class: laptop, at: [1, 1]}\n", "objects[0].on",
     "give the supporting object's id"),
    ("wall_object_far", OK_ROOMS + "objects:\n  - {class: whiteboard, at: [2.5, 2.5], on: wall}\n",
     "objects[0].at", "no wall within 1 m"),
    ("negative_size", OK_ROOMS + "objects:\n  - {class: desk, at: [2, 2], size: [1, -1, 1]}\n",
     "objects[0].size[1]", "must be > 0"),
    ("bad_yaml", "rooms: [\n  - {id: a\n", "", "not valid YAML"),
]


@pytest.mark.parametrize("case,text,field,problem", CASES, ids=[c[0] for c in CASES])
def test_malformed_scene_fails_with_one_line(tmp_path, case, text, field, problem):
    path = tmp_path / f"{case}.yaml"
    path.write_text(text)
    env = SimEnvironment()
    with pytest.raises(SceneError) as info:
        env.load(str(path))
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(str(path))
    assert field in msg and problem in msg, msg


UNREACHABLE = OK_ROOMS + """
objects:
  # A fire extinguisher walled in by cabinets: no free cell within 1 m with a line of sight.
  - {id: fe, class: fire extinguisher, at: [2.5, 0.1], on: wall}
  - {id: c1, class: cabinet, at: [2.5, 0.95], size: [3.0, 0.45, 1.2]}
  - {id: c2, class: cabinet, at: [0.85, 0.5], size: [0.3, 1.0, 1.2]}
  - {id: c3, class: cabinet, at: [4.15, 0.5], size: [0.3, 1.0, 1.2]}
"""


def test_unreachable_target_fails_at_reset(tmp_path):
    path = tmp_path / "unreachable.yaml"
    path.write_text(UNREACHABLE)
    env = SimEnvironment()
    env.load(str(path))  # the scene itself is fine
    task = Task(name="t", query="find the fire extinguisher", target="fire extinguisher", scene=str(path),
                start=Pose(6.5, 2.5))
    with pytest.raises(SceneError) as info:
        env.reset(task)
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith(str(path))
    assert "objects[0]" in msg and "unreachable" in msg


def test_missing_target_and_unknown_scene(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text(OK_ROOMS)
    env = SimEnvironment()
    with pytest.raises(SceneError, match="no object of target class 'desk'"):
        env.reset(Task(name="t", query="q", target="desk", scene=str(path), start=Pose(6.5, 2.5)))
    with pytest.raises(SceneError, match="unknown target class"):
        env.reset(Task(name="t", query="q", target="warp core", scene=str(path), start=Pose(6.5, 2.5)))
    with pytest.raises(SceneError, match="scene 'nowhere' not found"):
        env.load("nowhere")
    with pytest.raises(SceneError, match="procedural:<kind>:<seed>"):
        env.load("procedural:castle:1")
    with pytest.raises(SceneError, match="inside an obstacle or outside"):
        env.reset(Task(name="t", query="q", target="desk", scene=str(path), start=Pose(20.0, 2.5)))
