"""Generated scenes keep their task's promise: every ``procedural:<kind>:<seed>`` holds the target of
``conf/task/proc_<kind>.yaml``, its free space is connected and the target is reachable from the
start the simulator picks.

The property test runs over 1,000 seeds per kind on the generator's mapping with a 2-D occupancy
check of its own (the full simulator world costs ~70 ms a scene, too slow for 3,000 scenes); the full
path (``generate_scene``, the sim's world, its start choice and ground truth) runs on a smaller
sample that includes every seed known to have broken the promise before.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf
from scipy import ndimage

from cogexplore.core.errors import SceneError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.pipeline import task_from_config
from cogexplore.core.registry import registry
from cogexplore.plugins.env.sim.objects import OBJECT_CLASSES, ROOM_PRIORS
from cogexplore.plugins.env.sim.procedural import (GUARANTEED, KINDS, _KINDS, generate_mapping, generate_scene,
                                                   parse_procedural_ref)
from cogexplore.plugins.env.sim.scene import scene_hash

REPO = Path(__file__).resolve().parents[3]
OLD = json.loads((Path(__file__).with_name("data") / "procedural_5be03e7.json").read_text())["kinds"]

RES = 0.1  # m per cell of the 2-D check
ROBOT_RADIUS = 0.35  # BodyParams.radius_m
BODY_HEIGHT = 0.7  # objects whose bottom is below this block the robot
SUCCESS_RADIUS = 1.0


def task_node(kind: str, seed: int) -> dict:
    node = OmegaConf.load(REPO / "conf" / "task" / f"proc_{kind}.yaml")
    node.scene_seed = seed
    return OmegaConf.to_container(node, resolve=True)


def task_target(kind: str) -> str:
    return task_node(kind, 0)["target"]


def property_seeds(kind: str, n: int = 1000) -> list[int]:
    """n seeds drawn once (fixed, so a failure reproduces), far from the 0..99 the other tests use."""
    rng = np.random.default_rng([7, KINDS.index(kind)])
    return sorted(1000 + int(s) for s in rng.choice(2**31 - 1001, n, replace=False))


# -- a 2-D occupancy check, independent of the simulator's World --------------------------------
def occupancy(mapping: dict):
    """(free, rooms, origin): cells (RES) where the robot's centre fits, and each room's cell mask.

    Walls are every room edge (thickness from the mapping) minus door openings; windows stay solid
    (glass blocks motion); floor objects and wall objects mounted below the body height block.
    """
    rects = np.array([r["rect"] for r in mapping["rooms"]], dtype=float)
    x0, y0 = rects[:, 0].min() - 1.0, rects[:, 1].min() - 1.0
    w = int(math.ceil((rects[:, 2].max() + 1.0 - x0) / RES))
    h = int(math.ceil((rects[:, 3].max() + 1.0 - y0) / RES))
    xs, ys = x0 + (np.arange(w) + 0.5) * RES, y0 + (np.arange(h) + 0.5) * RES
    blocked = np.ones((h, w), dtype=bool)

    def span(a, b, c):  # index range of cell centres in [a, b] along axis with centres c
        return int(np.searchsorted(c, a, "left")), int(np.searchsorted(c, b, "right"))

    rooms = []
    for rx0, ry0, rx1, ry1 in rects:
        m = np.zeros((h, w), dtype=bool)
        (i0, i1), (j0, j1) = span(ry0, ry1, ys), span(rx0, rx1, xs)
        m[i0:i1, j0:j1] = True
        rooms.append(m)
        blocked[m] = False
    half = mapping["defaults"]["wall_thickness"] / 2
    walls = np.zeros((h, w), dtype=bool)
    edges = []  # (horizontal, fixed coordinate, lo, hi)
    for rx0, ry0, rx1, ry1 in rects:
        edges += [(True, ry0, rx0, rx1), (True, ry1, rx0, rx1), (False, rx0, ry0, ry1), (False, rx1, ry0, ry1)]
    for horizontal, c, lo, hi in edges:
        if horizontal:
            (i0, i1), (j0, j1) = span(c - half, c + half, ys), span(lo - half, hi + half, xs)
        else:
            (i0, i1), (j0, j1) = span(lo - half, hi + half, ys), span(c - half, c + half, xs)
        walls[i0:i1, j0:j1] = True
    for d in mapping["doors"]:
        (dx, dy), dw = d["at"], d.get("width", mapping["defaults"]["door_width"])
        for horizontal, c, lo, hi in edges:  # the opening goes through the wall the door is on
            if horizontal and abs(dy - c) < 0.3 and lo <= dx <= hi:
                (i0, i1), (j0, j1) = span(c - half, c + half, ys), span(dx - dw / 2, dx + dw / 2, xs)
                walls[i0:i1, j0:j1] = False
            elif not horizontal and abs(dx - c) < 0.3 and lo <= dy <= hi:
                (i0, i1), (j0, j1) = span(dy - dw / 2, dy + dw / 2, ys), span(c - half, c + half, xs)
                walls[i0:i1, j0:j1] = False
    blocked |= walls
    for o in mapping["objects"]:
        oc = OBJECT_CLASSES[o["class"]]
        on = o.get("on", oc.placement)
        x, y = o["at"]
        if on == "wall":
            if oc.mount_height_m >= BODY_HEIGHT:
                continue
            ex = ey = 0.1 + oc.size[0]  # the sim moves it flush against the wall: cover either way
        elif on == "floor":
            sw, sd = oc.size[:2]
            ex, ey = (sw / 2, sd / 2) if int(o.get("yaw_deg", 0)) % 180 == 0 else (sd / 2, sw / 2)
        else:
            continue  # stands on furniture, which blocks already
        (i0, i1), (j0, j1) = span(y - ey, y + ey, ys), span(x - ex, x + ex, xs)
        blocked[i0:i1, j0:j1] = True
    clearance = ndimage.distance_transform_edt(~blocked) * RES - RES / 2
    return clearance >= ROBOT_RADIUS, rooms, (xs, ys)


def check_layout(mapping: dict, target: str) -> str | None:
    """Why the layout breaks the promise (None if it keeps it): target present, every room reached
    from the main free component, and a main-component cell within the success radius of a target.

    The simulator picks the start among the main component's cells from which the target's success
    region is reachable (``tasks.choose_start``), so a target reachable from the main component is
    reachable from the start it picks.
    """
    targets = [o for o in mapping["objects"] if o["class"] == target]
    if not targets:
        return f"no {target}"
    free, rooms, (xs, ys) = occupancy(mapping)
    labels, n = ndimage.label(free)  # 4-connected, as the sim's planners
    if n == 0:
        return "no free floor"
    main = labels == int(np.argmax(np.bincount(labels.ravel())[1:])) + 1
    cut = [r["id"] for r, m in zip(mapping["rooms"], rooms) if not (main & m).any()]
    if cut:
        return f"rooms not connected: {cut}"
    for o in targets:
        x, y = o["at"]
        oc = OBJECT_CLASSES[o["class"]]
        sw, sd = oc.size[:2]
        if o.get("on") == "wall":
            ex = ey = oc.size[0]  # flush against the wall, an object's width off its 'at' at most
        else:
            ex, ey = (sw / 2, sd / 2) if int(o.get("yaw_deg", 0)) % 180 == 0 else (sd / 2, sw / 2)
        i = (np.abs(ys - y) <= ey + SUCCESS_RADIUS).nonzero()[0]
        j = (np.abs(xs - x) <= ex + SUCCESS_RADIUS).nonzero()[0]
        dx = np.maximum(np.abs(xs[j] - x) - ex, 0.0)[None, :]
        dy = np.maximum(np.abs(ys[i] - y) - ey, 0.0)[:, None]
        if (main[np.ix_(i, j)] & (np.hypot(dx, dy) <= SUCCESS_RADIUS)).any():
            return None
    return f"no {target} within {SUCCESS_RADIUS} m of the main free space"


# -- the promise itself -------------------------------------------------------------------------
@pytest.mark.parametrize("kind", KINDS)
def test_the_task_target_is_a_guaranteed_class_of_its_kind(kind):
    node = task_node(kind, 0)
    assert parse_procedural_ref(node["scene"])[0] == kind
    assert node["target"] in GUARANTEED[kind]
    # Every guaranteed class has a home in every scene: a room type the kind always has (the
    # corridor is a hallway) whose prior lists it.
    always = set(_KINDS[kind].required) | {"hallway"}
    for cls in GUARANTEED[kind]:
        assert any(cls in ROOM_PRIORS[t].objects for t in always), (kind, cls)


@pytest.mark.parametrize("kind", KINDS)
def test_a_thousand_seeds_hold_a_reachable_target_in_connected_free_space(kind):
    """On the generator's mapping; where that fails the 2-D check (pruning drops objects the robot
    cannot reach or see, and the generator then places the target again), on the final scene in
    the full simulator instead."""
    target = task_target(kind)
    env, bad, full = None, {}, []
    for seed in property_seeds(kind):
        if check_layout(generate_mapping(kind, seed), target) is None:
            continue
        full.append(seed)
        env = env or sim_env()
        try:
            check_full(env, kind, seed)
        except (AssertionError, SceneError) as e:
            bad[seed] = str(e).splitlines()[0]
    assert not bad, f"{len(bad)} {kind} seeds break the promise, e.g. {dict(list(bad.items())[:5])}"
    assert len(full) <= 10, f"{kind}: {len(full)} mappings fail the 2-D check before pruning: {full[:10]}"


TWO_ROOMS = {"defaults": {"wall_thickness": 0.15, "door_width": 1.1},
             "rooms": [{"id": "corridor", "type": "hallway", "rect": [0.0, 0.0, 10.0, 3.0]},
                       {"id": "lr", "type": "living room", "rect": [0.0, 3.0, 10.0, 10.0]}],
             "doors": [{"at": [3.0, 3.0], "width": 1.1}],
             "objects": [{"id": "sofa", "class": "sofa", "at": [7.5, 7.5], "yaw_deg": 0}]}


def test_the_layout_check_fails_on_a_layout_that_breaks_the_promise():
    """The 2-D check is not vacuous: it catches a missing target, a blocked door, a walled-in target."""
    m = TWO_ROOMS
    assert check_layout(m, "sofa") is None
    assert check_layout(dict(m, objects=[]), "sofa") == "no sofa"
    plug = {"id": "plug", "class": "cabinet", "at": [3.0, 3.0], "yaw_deg": 0}  # 0.9 m in a 1.1 m door
    assert check_layout(dict(m, objects=m["objects"] + [plug]), "sofa") == "rooms not connected: ['corridor']"
    # A fence of cabinets from x = 5 and y = 5 to the room's walls: the sofa's surroundings are free
    # floor, but not connected to the rest.
    fence = [{"id": f"s{k}", "class": "cabinet", "at": [5.0 + 0.85 * k, 5.0], "yaw_deg": 0} for k in range(6)]
    fence += [{"id": f"w{k}", "class": "cabinet", "at": [5.0, 5.0 + 0.85 * k], "yaw_deg": 90} for k in range(6)]
    assert check_layout(dict(m, objects=m["objects"] + fence), "sofa") == \
        "no sofa within 1.0 m of the main free space"


# -- the full simulator path --------------------------------------------------------------------
def sim_env():
    cfg = OmegaConf.load(REPO / "conf/env/sim.yaml")
    OmegaConf.update(cfg, "cameras_enabled", False)
    return registry.build("env", cfg, PluginContext(seed=0))


def broken_before(kind: str) -> list[int]:
    """Seeds whose old scenes lacked the target, crashed, or lost the target to pruning."""
    rows = OLD[kind]
    return sorted(int(s) for s, r in rows.items()
                  if r["mapping"] is None or not r["has_target"] or r.get("scene_has_target") is False)


FULL_SAMPLE = {kind: broken_before(kind)[:8] + property_seeds(kind)[:6] for kind in KINDS}
FULL_SAMPLE["office"] += [1463, 1789]  # pruning dropped the microwave
FULL_SAMPLE["office"] += [1725530143]  # pruning dropped the microwave (unreachable behind a table)
FULL_SAMPLE["home"] += [10024]  # no spot of the living room met the generator's door rule for a sofa
FULL_SAMPLE["home"] += [837672503]  # the sofa fits only where the bookshelf stood


def check_full(env, kind: str, seed: int) -> None:
    """The episode of conf/task/proc_<kind>.yaml in this scene starts with the target reachable."""
    target = task_target(kind)
    task = task_from_config(task_node(kind, seed))
    env.reset(task)  # builds the world (validates connectivity), picks the start, checks the target
    gt = env.ground_truth()
    assert any(o.cls == target for o in env.world.objects), f"no {target}"
    assert not env.world.disconnected_rooms
    assert math.isfinite(gt.direct_path_m) and gt.direct_path_m > 0, "no path from the start"
    assert gt.shortest_path(env.pose.xyz) is not None, "no path from the start"
    assert not gt.is_success(env.pose), "the start is a success"  # the target starts out of reach
    assert check_layout(env.world.scene.raw, target) is None, "the 2-D check disagrees"


@pytest.mark.parametrize("kind", KINDS)
def test_full_sim_episode_starts_with_the_target_reachable(kind):
    env = sim_env()
    for seed in sorted(set(FULL_SAMPLE[kind])):
        try:
            check_full(env, kind, seed)
        except (AssertionError, SceneError) as e:
            raise AssertionError(f"procedural:{kind}:{seed}: {e}") from e


def test_seeds_that_broke_the_promise_are_among_the_full_sample():
    assert len(broken_before("office")) >= 8 and len(broken_before("school")) >= 8
    assert any(OLD["home"][str(s)]["mapping"] is None for s in FULL_SAMPLE["home"])  # crashed before


# -- scenes that kept the promise stay as they were ---------------------------------------------
def without_repairs(mapping: dict) -> dict:
    return dict(mapping, objects=[o for o in mapping["objects"] if "_extra_" not in o["id"]])


@pytest.mark.parametrize("kind", KINDS)
def test_scenes_with_the_target_are_unchanged_and_repairs_only_add(kind):
    target = task_target(kind)
    changed, repaired = [], 0
    for s, row in OLD[kind].items():
        if row["mapping"] is None:
            continue  # the old generator crashed on it
        new = generate_mapping(kind, int(s))
        if row["has_target"]:
            if scene_hash(new)[:16] != row["mapping"]:
                changed.append(s)
        else:
            added = [o for o in new["objects"] if "_extra_" in o["id"]]
            assert any(o["class"] == target for o in added), (kind, s)
            # Nothing else moved: the repair drew from its own stream.
            assert scene_hash(without_repairs(new))[:16] == row["mapping"], (kind, s)
            repaired += 1
    assert not changed, f"{kind}: scenes that had the {target} changed: {changed[:10]}"
    assert repaired == sum(1 for r in OLD[kind].values() if r.get("has_target") is False)


@pytest.mark.parametrize("kind", KINDS)
def test_full_scenes_that_kept_their_target_are_unchanged(kind):
    rows = {int(s): r for s, r in OLD[kind].items() if r.get("scene_has_target")}
    assert rows
    for s, row in rows.items():
        assert generate_scene(kind, s).hash[:16] == row["scene"], (kind, s)


def test_making_room_for_the_target_only_displaces_floor_furniture_of_its_room(monkeypatch):
    """home 837672503: its small living room has three doors and no free wall for a sofa, so the
    repair moves the bookshelf out; nothing else in the scene changes."""
    import cogexplore.plugins.env.sim.procedural as procedural

    new = generate_mapping("home", 837672503)
    monkeypatch.setattr(procedural, "_guarantee", lambda mapping, *a: mapping)
    raw = generate_mapping("home", 837672503)
    assert {k: v for k, v in new.items() if k != "objects"} == {k: v for k, v in raw.items() if k != "objects"}
    added = [o for o in new["objects"] if o not in raw["objects"]]
    removed = [o for o in raw["objects"] if o not in new["objects"]]
    assert [o["class"] for o in added] == ["sofa"] and "_extra_" in added[0]["id"]
    room = next(r for r in new["rooms"] if _inside_rect(added[0]["at"], r["rect"]))
    assert removed and all(_inside_rect(o["at"], room["rect"]) and o.get("on", "floor") == "floor"
                           for o in removed)


def _inside_rect(p, rect) -> bool:
    return rect[0] <= p[0] <= rect[2] and rect[1] <= p[1] <= rect[3]
