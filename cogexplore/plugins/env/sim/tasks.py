"""Tasks for the simulator: reading task mappings (``conf/task/*.yaml``) and generating tasks for
procedural scenes."""

from __future__ import annotations

import math
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from cogexplore.core.errors import SceneError
from cogexplore.core.grid import FREE
from cogexplore.core.types import Pose, Task
from cogexplore.plugins.env.sim.objects import OBJECT_CLASSES, canonical_class

TASK_KEYS = ("name", "scene", "query", "target", "start", "labels", "success_radius_m")

#: Classes a procedural task may ask for (distinctive objects a person would send a robot to find).
TARGET_CLASSES = ("fire extinguisher", "office chair", "coffee table", "bookshelf", "whiteboard eraser", "whiteboard",
                  "refrigerator", "sofa", "plant", "tv", "printer", "bed", "toilet", "microwave", "vending machine",
                  "globe", "locker", "picnic table")


def task_from_mapping(data: dict[str, Any], where: str = "task") -> Task:
    """A :class:`Task` from a task mapping with exactly the keys of ``conf/task/*.yaml``."""
    unknown = set(data) - set(TASK_KEYS)
    if unknown:
        raise SceneError(f"{where}: unknown task key(s) {sorted(unknown)}; keys: {', '.join(TASK_KEYS)}")
    for k in ("name", "scene", "target"):
        if not data.get(k):
            raise SceneError(f"{where}.{k}: missing required field")
    start = data.get("start")
    pose = None
    if start is not None:
        pose = Pose(float(start.get("x", 0.0)), float(start.get("y", 0.0)), float(start.get("z", 0.0)),
                    float(start.get("yaw", 0.0)))
    return Task(name=str(data["name"]), query=str(data.get("query") or f"find the {data['target']}"),
                target=str(data["target"]), scene=str(data["scene"]), start=pose,
                labels=[str(v) for v in data.get("labels") or []],
                success_radius_m=float(data.get("success_radius_m", 1.0)))


def load_task_file(path: str | Path) -> Task:
    from cogexplore.plugins.env.sim.scene import load_yaml

    p = Path(path)
    return task_from_mapping(load_yaml(p.read_text()) or {}, where=str(p))


def default_labels(target: str) -> list[str]:
    oc = OBJECT_CLASSES.get(target)
    return [target] + (list(oc.look_alikes[:3]) if oc else [])


def choose_start(world, target: str, salt: str = "", min_path_m: float = 8.0) -> Pose:
    """A reproducible start pose from which ``target`` is not in view and at least ``min_path_m``
    away (relaxed when the scene is small); prefers corridors and lobbies with room to turn."""
    from cogexplore.plugins.env.sim.groundtruth import SimGroundTruth, visible_from

    g = world.grid
    free = np.argwhere((g.cells == FREE) & world.main_component)
    if len(free) == 0:
        raise SceneError(f"{world.scene.source}: no free floor for a start pose")
    anchor = g.index_to_world(*free[len(free) // 2])
    gt = SimGroundTruth(world, target, Pose(float(anchor[0]), float(anchor[1])), 1.0, 0.7)
    field = gt._field
    rng = np.random.default_rng(zlib.crc32(f"{world.scene.hash}:{target}:{salt}".encode()))
    xy = g.index_to_world(free[:, 0], free[:, 1])
    dist = field[free[:, 0], free[:, 1]]
    clear = world.clearance_at(xy)
    rtype = np.array([world.rooms[r].type if r >= 0 else "" for r in world.region_at(xy)])
    preferred = np.isin(rtype, ["hallway", "lobby"])
    for need, pref in ((min_path_m, True), (min_path_m, False), (min_path_m / 2, False), (0.0, False)):
        ok = np.isfinite(dist) & (dist >= need) & (clear >= 0.6)
        if pref:
            ok &= preferred
        idx = np.flatnonzero(ok)
        rng.shuffle(idx)
        for i in idx[:60]:
            eye = np.array([xy[i, 0], xy[i, 1], 0.7])
            if any(bool(visible_from(world, eye, t, "camera")[0]) for t in gt.targets):
                continue
            yaw = float(rng.uniform(-math.pi, math.pi))
            return Pose(float(round(xy[i, 0], 2)), float(round(xy[i, 1], 2)), 0.0, round(yaw, 3))
    raise SceneError(f"{world.scene.source}: no start pose with '{target}' out of view")


def procedural_task(kind: str, seed: int, target: str | None = None, min_path_m: float = 8.0) -> Task:
    """A task in ``procedural:<kind>:<seed>``: a target class present in the scene (chosen from
    :data:`TARGET_CLASSES` when not given) and a start from which it is out of view."""
    from cogexplore.plugins.env.sim.procedural import generate_scene
    from cogexplore.plugins.env.sim.world import build_world

    ref = f"procedural:{kind}:{seed}"
    world = build_world(generate_scene(kind, seed))
    present = sorted({o.cls for o in world.objects})
    if target is not None:
        cls = canonical_class(target)
        if cls is None or cls not in present:
            raise SceneError(f"{ref}: no '{target}' in this scene; present: {', '.join(present)}")
    else:
        options = [c for c in TARGET_CLASSES if c in present] or present
        cls = options[int(np.random.default_rng([seed, zlib.crc32(kind.encode())]).integers(len(options)))]
    start = choose_start(world, cls, min_path_m=min_path_m)
    return Task(name=f"{kind}{seed}_{cls.replace(' ', '_')}", query=f"find the {cls}", target=cls, scene=ref,
                start=start, labels=default_labels(cls), success_radius_m=1.0)
