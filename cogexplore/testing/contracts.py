"""Contract test suites, one per slot, that a plugin's own tests subclass (like Hydra's
``LauncherTestSuite``)::

    from cogexplore.testing.contracts import SelectorContract

    class TestMySelector(SelectorContract):
        plugin_name = "my_selector"          # resolved through the installed entry points

The suites check what the loop relies on. Override ``make_plugin`` to build the plugin yourself
(e.g. with non-default config), and the ``sample_*`` hooks to feed slot-specific inputs.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import numpy as np
import pytest

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN, Grid2D
from cogexplore.core.interfaces import SLOT_BASES, PluginContext, SelectionContext
from cogexplore.core.registry import Registry, registry as default_registry
from cogexplore.core.types import (
    CameraFrame,
    Candidate,
    CandidateKind,
    Decision,
    Description,
    LidarScan,
    MemoryEntry,
    MoveResult,
    ObjectPoint,
    Observation,
    Pose,
)
from cogexplore.testing import doubles


class PluginContract:
    """Checks shared by every slot: registration, config dataclass, shipped config file."""

    slot: ClassVar[str] = ""
    #: Registered name of the plugin under test.
    plugin_name: ClassVar[str] = ""
    #: Registry to resolve ``plugin_name`` in (the installed entry points by default).
    registry: ClassVar[Registry] = default_registry
    #: Config overrides used by the default ``make_plugin``.
    config_overrides: ClassVar[dict[str, Any]] = {}

    def plugin_class(self) -> type:
        return self.registry.load(self.slot, self.plugin_name)

    def make_plugin(self, seed: int = 0) -> Any:
        cfg = {"name": self.plugin_name, **self.config_overrides}
        return self.registry.build(self.slot, cfg, PluginContext(seed=seed))

    def test_is_a_plugin_of_its_slot(self) -> None:
        assert issubclass(self.plugin_class(), SLOT_BASES[self.slot])

    def test_config_is_a_dataclass_with_defaults(self) -> None:
        cls = self.plugin_class()
        assert dataclasses.is_dataclass(cls.Config)
        cls.Config()  # every field has a default

    def test_unknown_config_key_is_named(self) -> None:
        from cogexplore.core.errors import ConfigError

        with pytest.raises(ConfigError, match="no_such_key_xyz"):
            self.registry.build(self.slot, {"name": self.plugin_name, "no_such_key_xyz": 1}, PluginContext())

    def test_shipped_config_file_composes(self) -> None:
        """If a conf/<slot>/<name>.yaml is on the config search path, it merges into Config."""
        from hydra import compose, initialize_config_module
        from hydra.core.global_hydra import GlobalHydra
        from omegaconf import OmegaConf

        GlobalHydra.instance().clear()
        with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
            try:
                cfg = compose(config_name="config", overrides=[f"{self.slot}={self.plugin_name}"])
            except Exception as e:  # no shipped file for this plugin: nothing to check
                pytest.skip(f"no config file {self.slot}/{self.plugin_name}.yaml on the search path ({e})")
        node = OmegaConf.to_container(cfg[self.slot], resolve=True)
        assert node["name"] == self.plugin_name
        self.registry.make_config(self.slot, self.plugin_name, {k: v for k, v in node.items() if k != "name"})


def box_room_scan(origin_xy: tuple[float, float] = (2.0, 2.0), size: float = 6.0, beams: int = 9, azimuths: int = 180) -> LidarScan:
    """An analytic lidar scan of a size × size square room with 2.5 m walls (floor at z = 0)."""
    ox, oy = origin_xy
    oz = 0.5
    elev = np.linspace(-0.26, 0.26, beams)
    az = np.linspace(-np.pi, np.pi, azimuths, endpoint=False)
    e, a = np.meshgrid(elev, az, indexing="ij")
    d = np.stack([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)], axis=-1).reshape(-1, 3)
    t = np.full(d.shape[0], np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis, lo, hi, o in ((0, 0.0, size, ox), (1, 0.0, size, oy)):
            for plane in (lo, hi):
                tt = (plane - o) / d[:, axis]
                t = np.where((tt > 0) & (tt < t), tt, t)
        for plane in (0.0, 2.5):
            tt = (plane - oz) / d[:, 2]
            t = np.where((tt > 0) & (tt < t), tt, t)
    return LidarScan(origin=np.array([ox, oy, oz]), directions=d, ranges=t, max_range=30.0, shape=(beams, azimuths))


class MapperContract(PluginContract):
    slot = "mapper"

    def sample_scan(self) -> LidarScan:
        return box_room_scan()

    def test_unknown_before_any_scan(self) -> None:
        m = self.make_plugin()
        m.reset()
        states = m.query(np.array([[2.0, 2.0, 0.5], [4.0, 4.0, 1.0]]))
        assert states.dtype == np.int8 and (states == UNKNOWN).all()

    def test_scan_marks_free_space_and_walls(self) -> None:
        m = self.make_plugin()
        m.reset()
        m.integrate(self.sample_scan())
        free_pt, wall_pt = [3.0, 2.0, 0.5], [5.99, 2.0, 0.5]
        states = m.query(np.array([free_pt, wall_pt]))
        assert states[0] == FREE
        assert states[1] == OCCUPIED

    def test_traversability_is_a_grid_with_free_floor_at_the_robot(self) -> None:
        m = self.make_plugin()
        m.reset()
        m.integrate(self.sample_scan())
        grid = m.traversability()
        assert isinstance(grid, Grid2D)
        assert grid.value_at(np.array([[3.0, 3.0]]))[0] == FREE

    def test_reset_forgets(self) -> None:
        m = self.make_plugin()
        m.reset()
        m.integrate(self.sample_scan())
        m.reset()
        assert m.query(np.array([[3.0, 2.0, 0.5]]))[0] == UNKNOWN


class CandidateGeneratorContract(PluginContract):
    slot = "candidates"

    def sample_mapper(self) -> Any:
        mapper = doubles.KnownMapMapper()
        mapper.reset()
        mapper.integrate(box_room_scan())
        return mapper

    def sample_objects(self) -> list[ObjectPoint]:
        return [ObjectPoint(0, "fire extinguisher", np.array([4.0, 3.0, 0.5]), 0.8, 3)]

    def test_candidates_are_numbered_from_one_and_reachable(self) -> None:
        gen = self.make_plugin()
        gen.reset()
        pose = Pose(2.0, 2.0)
        mapper = self.sample_mapper()
        cands = gen.generate(pose, mapper, self.sample_objects())
        assert cands, "no candidates in a partly explored map"
        assert [c.number for c in cands] == list(range(1, len(cands) + 1))
        grid = mapper.traversability()
        for c in cands:
            assert isinstance(c, Candidate)
            assert abs(c.distance - pose.distance_to(c.xyz)) < 1e-6 or c.kind is CandidateKind.OBJECT
            if c.kind is not CandidateKind.OBJECT:
                assert grid.value_at(np.array([c.xyz[:2]]))[0] != OCCUPIED

    def test_deterministic_for_a_seed(self) -> None:
        a = self.make_plugin(seed=3).generate(Pose(2.0, 2.0), self.sample_mapper(), self.sample_objects())
        b = self.make_plugin(seed=3).generate(Pose(2.0, 2.0), self.sample_mapper(), self.sample_objects())
        assert a == b


def sample_camera(name: str = "front") -> CameraFrame:
    h, w = 60, 80
    depth = np.full((h, w), 4.0, dtype=np.float32)
    ids = np.full((h, w), -1, dtype=np.int32)
    ids[20:40, 30:50] = 7
    depth[20:40, 30:50] = 3.0
    rgb = np.full((h, w, 3), 128, dtype=np.uint8)
    rgb[20:40, 30:50] = (200, 30, 30)
    # Camera at (0, 0, 1) looking along +x: camera z -> world x, camera x -> world -y, camera y -> world -z.
    c2w = np.eye(4)
    c2w[:3, :3] = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], dtype=float)
    c2w[:3, 3] = [0.0, 0.0, 1.0]
    return CameraFrame(
        name=name, rgb=rgb, depth=depth, intrinsics=(60.0, 60.0, w / 2, h / 2), camera_to_world=c2w,
        instance_ids=ids, instance_labels={7: "fire extinguisher"},
        region_ids=np.zeros((h, w), dtype=np.int32), region_types={0: "office"},
    )


def sample_observation() -> Observation:
    return Observation(time_s=0.0, pose=Pose(0.0, 0.0), lidar=box_room_scan((0.5, 0.5)), cameras={"front": sample_camera()})


class DetectorContract(PluginContract):
    slot = "detector"

    def sample_observation(self) -> Observation:
        return sample_observation()

    def test_detect_returns_detections_and_tracks(self) -> None:
        det = self.make_plugin()
        det.reset()
        for _ in range(5):
            out = det.detect(self.sample_observation(), ["fire extinguisher"])
            assert isinstance(out, list)
        for track in det.object_points():
            assert isinstance(track, ObjectPoint) and np.asarray(track.xyz).shape == (3,)
            assert 0.0 <= track.confidence <= 1.0

    def test_reset_clears_tracks(self) -> None:
        det = self.make_plugin()
        det.reset()
        det.detect(self.sample_observation(), ["fire extinguisher"])
        det.reset()
        assert det.object_points() == []


class DescriberContract(PluginContract):
    slot = "describer"

    def test_describe_returns_text(self) -> None:
        d = self.make_plugin()
        d.reset(doubles.DEFAULT_TASK)
        desc = d.describe(sample_observation(), doubles.DEFAULT_TASK)
        assert isinstance(desc, Description) and desc.text.strip()


def sample_selection_context(n: int = 6, seed: int = 0) -> SelectionContext:
    rng = np.random.default_rng(seed)
    mapper = doubles.KnownMapMapper()
    mapper.reset()
    mapper.integrate(box_room_scan())
    pose = Pose(2.0, 2.0)
    cands = []
    for i in range(n):
        kind = (CandidateKind.FRONTIER, CandidateKind.GRAPH)[i % 2]
        xy = rng.uniform(1.0, 5.0, size=2)
        cands.append(Candidate(i + 1, kind, (float(xy[0]), float(xy[1]), 0.0), new=bool(i % 3 == 0),
                               distance=pose.distance_to([xy[0], xy[1], 0.0])))
    return SelectionContext(
        task=doubles.DEFAULT_TASK, step=0, time_s=0.0, pose=pose, candidates=cands, objects=[],
        labels=["fire extinguisher"], description=Description(text="An office with desks."), memory=[],
        interrupt=None, mapper=mapper, visited=np.array([[2.0, 2.0, 0.0]]),
    )


class SelectorContract(PluginContract):
    slot = "selector"

    def sample_context(self, seed: int = 0) -> SelectionContext:
        return sample_selection_context(seed=seed)

    def test_selects_one_of_the_offered_candidates(self) -> None:
        sel = self.make_plugin()
        ctx = self.sample_context()
        sel.reset(ctx.task)
        decision = sel.select(ctx)
        assert isinstance(decision, Decision)
        assert decision.path is not None or decision.candidate in ctx.candidates

    def test_single_candidate(self) -> None:
        sel = self.make_plugin()
        ctx = self.sample_context()
        ctx.candidates = ctx.candidates[:1]
        sel.reset(ctx.task)
        decision = sel.select(ctx)
        assert decision.path is not None or decision.candidate == ctx.candidates[0]

    def test_same_seed_same_choice(self) -> None:
        picks = []
        for _ in range(2):
            sel = self.make_plugin(seed=5)
            ctx = self.sample_context(seed=1)
            sel.reset(ctx.task)
            picks.append(sel.select(ctx).candidate.number)
        assert picks[0] == picks[1]


class MemoryContract(PluginContract):
    slot = "memory"
    #: False for memories that keep nothing by design (``none``).
    keeps_entries: ClassVar[bool] = True

    def test_record_then_recall(self) -> None:
        mem = self.make_plugin()
        mem.reset()
        ctx = sample_selection_context()
        entry = mem.record(Decision(candidate=ctx.candidates[0], justification="closest frontier"), ctx)
        recalled = mem.recall()
        assert all(isinstance(e, MemoryEntry) for e in recalled)
        if self.keeps_entries:
            assert entry is not None and recalled and recalled[-1] == entry
        else:
            assert recalled == []

    def test_reset_forgets(self) -> None:
        mem = self.make_plugin()
        mem.reset()
        ctx = sample_selection_context()
        mem.record(Decision(candidate=ctx.candidates[0]), ctx)
        mem.reset()
        assert mem.recall() == []


class EnvironmentContract(PluginContract):
    slot = "env"

    def sample_task(self) -> Any:
        return doubles.DEFAULT_TASK

    def test_reset_observes_the_start(self) -> None:
        env = self.make_plugin()
        task = self.sample_task()
        obs = env.reset(task)
        assert isinstance(obs, Observation) and isinstance(obs.pose, Pose)
        if task.start is not None:
            assert obs.pose.distance_to(task.start.xy) < 0.5

    def test_move_along_advances_time_and_reports_distance(self) -> None:
        env = self.make_plugin()
        task = self.sample_task()
        obs = env.reset(task)
        gt = env.ground_truth()
        path = gt.shortest_path(obs.pose.xyz)
        assert path is not None and len(path) >= 2
        path3 = np.hstack([path[:, :2], np.zeros((len(path), 1))])
        res = env.move_along(path3, 1.0)
        assert isinstance(res, MoveResult)
        assert 0.0 < res.distance_m <= 1.0 + 1e-6
        assert res.elapsed_s > 0.0

    def test_ground_truth_is_consistent(self) -> None:
        env = self.make_plugin()
        obs = env.reset(self.sample_task())
        gt = env.ground_truth()
        assert gt.direct_path_m > 0
        assert abs(gt.geodesic_distance(obs.pose.xyz) - gt.direct_path_m) <= max(0.5, 0.05 * gt.direct_path_m)
        assert not gt.is_success(obs.pose)
