"""Procedural scenes: valid, connected, reachable targets, reproducible from the seed."""

from __future__ import annotations

import numpy as np
import pytest

from cogexplore.core.grid import FREE
from cogexplore.core.types import Pose
from cogexplore.plugins.env.sim.geometry import footprint_distance
from cogexplore.plugins.env.sim.groundtruth import SimGroundTruth
from cogexplore.plugins.env.sim.objects import OBJECT_CLASSES, ROOM_PRIORS
from cogexplore.plugins.env.sim.procedural import KINDS, generate_mapping, generate_scene
from cogexplore.plugins.env.sim.scene import parse_scene
from cogexplore.plugins.env.sim.tasks import TARGET_CLASSES, procedural_task
from cogexplore.plugins.env.sim.world import World


def check_scene(kind: str, seed: int, all_targets: bool = False) -> None:
    scene = generate_scene(kind, seed)
    world = World(scene)  # validates: no overlaps, doors on walls, every room connected
    assert not world.disconnected_rooms
    assert len(world.rooms) >= 4 and world.objects
    # Objects stand in rooms whose prior lists them (corridor objects come from the hallway prior).
    for o in world.objects:
        rtype = world.rooms[o.room].type
        assert o.cls in ROOM_PRIORS[rtype].objects, (o.cls, rtype)
        assert o.cls in OBJECT_CLASSES
    # Targets are reachable: a success region exists and is connected to the main floor.
    classes = sorted({o.cls for o in world.objects})
    wanted = classes if all_targets else [c for c in TARGET_CLASSES if c in classes][:2] or classes[:1]
    free = np.argwhere((world.grid.cells == FREE) & world.main_component)
    start = world.grid.index_to_world(*free[0])
    for cls in wanted:
        gt = SimGroundTruth(world, cls, Pose(float(start[0]), float(start[1])), 1.0, 0.7)
        assert np.isfinite(gt.direct_path_m)
        iy, ix = np.nonzero(gt.success_region)
        cells = world.grid.index_to_world(iy, ix)
        for t in gt.targets:  # every instance has success cells of its own, not just the nearest
            d = footprint_distance(cells, t.x, t.y, t.yaw, t.size[0], t.size[1], t.shape)
            assert (d <= 1.0 + 1e-9).any(), (kind, seed, t.id)
    return scene.hash


@pytest.mark.parametrize("kind,seeds", [("office", range(4)), ("school", range(3)), ("home", range(3))])
def test_ten_procedural_scenes(kind, seeds):
    for seed in seeds:
        check_scene(kind, seed, all_targets=(seed == 0))


def test_same_seed_same_hash_different_seed_different_hash():
    for kind in KINDS:
        a, b, c = generate_scene(kind, 5), generate_scene(kind, 5), generate_scene(kind, 6)
        assert a.hash == b.hash and a.hash != c.hash
        assert generate_mapping(kind, 5) == generate_mapping(kind, 5)
    # A generated mapping round-trips through the scene parser unchanged.
    m = generate_mapping("office", 3)
    assert parse_scene(m, "procedural:office:3").hash == parse_scene(m, "again").hash


def test_procedural_task_is_reproducible_and_solvable():
    t1, t2 = procedural_task("school", 11), procedural_task("school", 11)
    assert t1 == t2 and t1.scene == "procedural:school:11"
    assert t1.labels[0] == t1.target
    t3 = procedural_task("home", 2, target="kitchen counter")
    assert t3.target == "counter"


@pytest.mark.slow
@pytest.mark.parametrize("kind", KINDS)
def test_hundred_procedural_scenes(kind):
    hashes = {check_scene(kind, seed) for seed in range(100)}
    assert len(hashes) == 100
