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
    Task,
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
    #: Extra Hydra search-path entries (``"file:///abs/conf"``, ``"pkg://my_plugin.conf"``) holding
    #: the plugin's ``<slot>/<name>.yaml`` when it is not installed through a ``cogexplore.conf``
    #: entry point (e.g. tested from a source checkout).
    config_search_path: ClassVar[tuple[str, ...]] = ()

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
        """The plugin's conf/<slot>/<name>.yaml (if it ships one) composes and merges into Config.

        Skips only when no such file is on the config search path; a file that is there but does
        not parse, does not compose or holds a key the Config lacks fails, naming the file.
        """
        from hydra import compose, initialize_config_module
        from hydra.core.global_hydra import GlobalHydra
        from omegaconf import OmegaConf

        where = f"{self.slot}/{self.plugin_name}.yaml"
        overrides = [f"hydra.searchpath=[{','.join(self.config_search_path)}]"] if self.config_search_path else []
        GlobalHydra.instance().clear()
        try:
            with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
                loader = GlobalHydra.instance().config_loader()
                shipped = loader.get_group_options(self.slot, config_name="config", overrides=overrides)
                if self.plugin_name not in shipped:
                    pytest.skip(f"no config file {where} on the config search path")
                try:
                    cfg = compose(config_name="config", overrides=[*overrides, f"{self.slot}={self.plugin_name}"])
                except Exception as e:
                    pytest.fail(f"config file {where} does not compose: {type(e).__name__}: {e}", pytrace=False)
        finally:
            GlobalHydra.instance().clear()
        try:
            node = OmegaConf.to_container(cfg[self.slot], resolve=True)
        except Exception as e:
            pytest.fail(f"config file {where} does not resolve: {type(e).__name__}: {e}", pytrace=False)
        assert node.get("name") == self.plugin_name, f"{where}: 'name' is {node.get('name')!r}, not {self.plugin_name!r}"
        try:
            self.registry.make_config(self.slot, self.plugin_name, {k: v for k, v in node.items() if k != "name"})
        except Exception as e:
            pytest.fail(f"config file {where} does not fit {self.plugin_name}'s Config: {e}", pytrace=False)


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


#: Where the object in :func:`sample_camera` is: 3 m ahead of the camera, on its axis.
SAMPLE_OBJECT_XYZ = (3.0, 0.025, 1.025)


class DetectorContract(PluginContract):
    slot = "detector"
    #: How many times the sample observation is shown before tracks are checked.
    frames: ClassVar[int] = 5
    #: How far (m) the fused track of the sample object may lie from :meth:`sample_object`'s centre.
    track_tolerance_m: ClassVar[float] = 0.75

    def sample_observation(self) -> Observation:
        return sample_observation()

    def sample_object(self) -> tuple[str, np.ndarray]:
        """Label and world centre of an object plainly in view in :meth:`sample_observation`."""
        return "fire extinguisher", np.array(SAMPLE_OBJECT_XYZ)

    def test_detect_returns_detections_and_tracks(self) -> None:
        det = self.make_plugin()
        det.reset()
        label, _ = self.sample_object()
        for _ in range(self.frames):
            out = det.detect(self.sample_observation(), [label])
            assert isinstance(out, list)
        for track in det.object_points():
            assert isinstance(track, ObjectPoint) and np.asarray(track.xyz).shape == (3,)
            assert 0.0 <= track.confidence <= 1.0

    def test_sample_object_becomes_a_track_near_it(self) -> None:
        det = self.make_plugin()
        det.reset()
        label, xyz = self.sample_object()
        detections = []
        for _ in range(self.frames):
            detections += det.detect(self.sample_observation(), [label])
        assert any(d.label == label for d in detections), (
            f"no '{label}' detection in {self.frames} views of it (detections: {[d.label for d in detections]})"
        )
        tracks = [t for t in det.object_points() if t.label == label]
        assert tracks, f"'{label}' was detected but object_points() holds no '{label}' track"
        dist = min(float(np.linalg.norm(np.asarray(t.xyz, dtype=float) - xyz)) for t in tracks)
        assert dist <= self.track_tolerance_m, (
            f"nearest '{label}' track is {dist:.2f} m from the object at {xyz.tolist()} (tolerance {self.track_tolerance_m} m)"
        )

    def test_reset_clears_tracks(self) -> None:
        det = self.make_plugin()
        det.reset()
        det.detect(self.sample_observation(), [self.sample_object()[0]])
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


def _path_length(path: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(np.asarray(path, dtype=float)[:, :2], axis=0), axis=1).sum())


def _distance_to_polyline(xy: np.ndarray, path: np.ndarray) -> float:
    """Distance from a 2D point to the nearest point of a polyline."""
    pts = np.asarray(path, dtype=float)[:, :2]
    if len(pts) == 1:
        return float(np.linalg.norm(xy - pts[0]))
    a, b = pts[:-1], pts[1:]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", xy - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + t[:, None] * ab - xy, axis=1)))


class EnvironmentContract(PluginContract):
    """What the loop relies on from an environment backend, checked on one task of its own.

    A subclass names a task its backend can load (``task``); the checks use only the
    :class:`EnvironmentBackend` interface and the :class:`GroundTruth` it returns, so a backend
    other than the built-in simulator can pass them. The task must start clear of the target
    (not already a success) with the target reachable, inside a bounded scene (a straight line of
    ``far_m`` from the start meets an obstacle).
    """

    slot = "env"
    #: The task the checks run (its scene must be loadable by the backend). Required.
    task: ClassVar[Task | None] = None
    #: Whether observations carry a lidar scan.
    has_lidar: ClassVar[bool] = True
    #: Camera names every observation must carry (empty: no cameras expected).
    camera_names: ClassVar[tuple[str, ...]] = ()
    #: Whether ``render_topdown`` draws the scene (False: it must return None).
    renders_topdown: ClassVar[bool] = False
    #: Whether the same seed and task give identical observations.
    deterministic: ClassVar[bool] = True
    #: Length of the straight drive used to provoke contact with the scene's boundary.
    far_m: ClassVar[float] = 1000.0
    #: How far (m) a motion may deviate from the commanded polyline (controller tracking error).
    path_tolerance_m: ClassVar[float] = 0.05

    def sample_task(self) -> Task:
        assert self.task is not None, f"{type(self).__name__}: set the class attribute `task` to a task of this backend"
        return self.task

    def started(self, seed: int = 0) -> tuple[Any, Observation]:
        env = self.make_plugin(seed=seed)
        return env, env.reset(self.sample_task())

    # -- observations ----------------------------------------------------------------------------
    def check_observation(self, obs: Observation, where: str) -> None:
        assert isinstance(obs, Observation), f"{where}: {type(obs).__name__} is not an Observation"
        assert isinstance(obs.pose, Pose) and np.isfinite(obs.pose.xyz).all(), f"{where}: bad pose {obs.pose}"
        assert np.isfinite(obs.time_s) and obs.time_s >= 0.0, f"{where}: time_s {obs.time_s}"
        if self.has_lidar:
            scan = obs.lidar
            assert isinstance(scan, LidarScan), f"{where}: no lidar scan"
            n = len(scan.ranges)
            assert n > 0 and scan.origin.shape == (3,) and scan.directions.shape == (n, 3), (
                f"{where}: lidar origin {scan.origin.shape}, directions {scan.directions.shape}, ranges ({n},)"
            )
            assert np.allclose(np.linalg.norm(scan.directions, axis=1), 1.0, atol=1e-4), f"{where}: lidar directions not unit"
            assert not np.isnan(scan.ranges).any() and (scan.ranges > 0).all(), f"{where}: lidar ranges NaN or <= 0"
            assert scan.max_range > 0 and scan.hit_mask.any(), f"{where}: lidar hit nothing"
            if scan.shape is not None:
                assert scan.shape[0] * scan.shape[1] == n, f"{where}: lidar shape {scan.shape} for {n} rays"
            assert np.linalg.norm(scan.origin[:2] - obs.pose.xy) < 0.5, f"{where}: lidar origin away from the robot"
        assert sorted(obs.cameras) == sorted(self.camera_names), (
            f"{where}: cameras {sorted(obs.cameras)}, expected {sorted(self.camera_names)}"
        )
        for name, frame in obs.cameras.items():
            h, w = frame.shape
            assert frame.name == name, f"{where}: camera '{name}' frame is named '{frame.name}'"
            assert frame.rgb.shape == (h, w, 3) and frame.rgb.dtype == np.uint8, f"{where}: camera '{name}' rgb {frame.rgb.shape} {frame.rgb.dtype}"
            assert frame.depth.shape == (h, w) and h > 0 and w > 0, f"{where}: camera '{name}' depth {frame.depth.shape}"
            assert not np.isnan(frame.depth).any() and (frame.depth > 0).all(), f"{where}: camera '{name}' depth NaN or <= 0"
            assert len(frame.intrinsics) == 4 and frame.intrinsics[0] > 0 and frame.intrinsics[1] > 0
            c2w = np.asarray(frame.camera_to_world, dtype=float)
            assert c2w.shape == (4, 4) and np.allclose(c2w[:3, :3] @ c2w[:3, :3].T, np.eye(3), atol=1e-6), (
                f"{where}: camera '{name}' camera_to_world is not a rigid transform"
            )
            assert np.linalg.norm(c2w[:2, 3] - obs.pose.xy) < 0.5, f"{where}: camera '{name}' away from the robot"
            for key in ("instance_ids", "region_ids"):
                arr = getattr(frame, key)
                assert arr is None or arr.shape == (h, w), f"{where}: camera '{name}' {key} {arr.shape}"

    def test_reset_observes_the_start(self) -> None:
        env, obs = self.started()
        task = self.sample_task()
        self.check_observation(obs, "reset")
        assert obs.time_s == 0.0, f"reset: the clock starts at {obs.time_s}, not 0"
        if task.start is not None:
            assert obs.pose.distance_to(task.start.xy) < 0.05, f"reset: robot at {obs.pose}, task starts at {task.start}"

    def test_reset_again_restarts_the_episode(self) -> None:
        env, first = self.started()
        env.move_along(env.ground_truth().shortest_path(first.pose.xyz), 2.0)
        again = env.reset(self.sample_task())
        assert again.time_s == 0.0 and again.pose.distance_to(first.pose.xy) < 1e-6, (
            f"second reset: t={again.time_s}, pose {again.pose}; first reset: pose {first.pose}"
        )

    def test_same_seed_same_observation(self) -> None:
        if not self.deterministic:
            return
        _, a = self.started(seed=4)
        _, b = self.started(seed=4)
        assert a.pose == b.pose
        if self.has_lidar:
            np.testing.assert_array_equal(a.lidar.ranges, b.lidar.ranges)
        for name in a.cameras:
            np.testing.assert_array_equal(a.cameras[name].depth, b.cameras[name].depth)

    # -- motion ----------------------------------------------------------------------------------
    def test_move_along_a_free_path_stops_at_the_budget(self) -> None:
        env, obs = self.started()
        path = env.ground_truth().shortest_path(obs.pose.xyz)
        assert path is not None and len(path) >= 2 and _path_length(path) > 1.5, f"shortest path {path}"
        res = env.move_along(path, 1.0)
        assert isinstance(res, MoveResult)
        self.check_observation(res.observation, "move_along")
        assert not res.blocked, f"blocked on the ground truth's own shortest path at {res.observation.pose}"
        assert not res.reached_end, "reached the end of a path longer than the budget"
        assert abs(res.distance_m - 1.0) <= self.path_tolerance_m, f"drove {res.distance_m} m of a 1.0 m budget"
        assert res.elapsed_s > 0.0 and res.observation.time_s == pytest.approx(obs.time_s + res.elapsed_s)
        pose = res.observation.pose
        assert _distance_to_polyline(pose.xy, path) <= self.path_tolerance_m, f"robot at {pose} is off the path"
        assert pose.distance_to(obs.pose.xy) <= res.distance_m + 1e-6, "moved farther than the reported distance"

    def test_driving_the_shortest_path_reaches_success(self) -> None:
        env, obs = self.started()
        gt = env.ground_truth()
        path = gt.shortest_path(obs.pose.xyz)
        res = env.move_along(path, 10.0 * _path_length(path) + 10.0)
        self.check_observation(res.observation, "move_along")
        assert res.reached_end and not res.blocked, f"stopped at {res.observation.pose} (blocked={res.blocked})"
        assert gt.is_success(res.observation.pose), f"the end of the shortest path {res.observation.pose} is no success"
        assert res.distance_m == pytest.approx(_path_length(path), abs=self.path_tolerance_m + 1e-3)
        assert res.distance_m == pytest.approx(gt.direct_path_m, rel=0.05, abs=0.5), (
            f"drove {res.distance_m:.2f} m along the shortest path, direct_path_m says {gt.direct_path_m:.2f} m"
        )

    def test_blocked_motion_stops_at_contact_and_never_teleports(self) -> None:
        env, obs = self.started()
        start = obs.pose.xy
        heading = np.array([np.cos(obs.pose.yaw), np.sin(obs.pose.yaw)])
        goal = start + self.far_m * heading
        path = np.array([[*start, 0.0], [*goal, 0.0]])
        res = env.move_along(path, 2.0 * self.far_m)
        pose = res.observation.pose
        assert res.blocked, f"drove {res.distance_m:.1f} m straight out of the scene without contact (at {pose})"
        assert not res.reached_end
        assert 0.0 <= res.distance_m < self.far_m
        assert _distance_to_polyline(pose.xy, path) <= self.path_tolerance_m, f"robot at {pose} left the straight line"
        assert abs(float(np.linalg.norm(pose.xy - start)) - res.distance_m) <= self.path_tolerance_m, (
            f"reported {res.distance_m:.2f} m, moved {np.linalg.norm(pose.xy - start):.2f} m"
        )
        self.check_observation(res.observation, "blocked move_along")
        onward = np.array([[*pose.xy, 0.0], [*goal, 0.0]])
        again = env.move_along(onward, 2.0 * self.far_m)  # pushing on: no progress through the obstacle
        assert again.blocked and again.distance_m <= self.path_tolerance_m, (
            f"pushing against the obstacle moved the robot {again.distance_m:.2f} m further"
        )

    # -- ground truth ----------------------------------------------------------------------------
    def test_ground_truth_is_consistent(self) -> None:
        env, obs = self.started()
        gt = env.ground_truth()
        target = np.asarray(gt.target_xyz, dtype=float)
        assert target.shape == (3,) and np.isfinite(target).all(), f"target_xyz {target}"
        assert np.isfinite(gt.direct_path_m) and gt.direct_path_m > 0, f"direct_path_m {gt.direct_path_m}"
        assert gt.geodesic_distance(obs.pose.xyz) == pytest.approx(gt.direct_path_m, rel=0.05, abs=0.5)
        assert not gt.is_success(obs.pose), "the task is a success at its start"
        path = np.asarray(gt.shortest_path(obs.pose.xyz), dtype=float)
        assert path.ndim == 2 and path.shape[1] == 3 and len(path) >= 2, f"shortest_path shape {path.shape}"
        assert np.linalg.norm(path[0, :2] - obs.pose.xy) <= 0.5, f"shortest path starts at {path[0]}, robot at {obs.pose}"
        assert gt.geodesic_distance(path[-1]) <= 0.5, f"shortest path ends {gt.geodesic_distance(path[-1]):.2f} m from success"
        assert _path_length(path) == pytest.approx(gt.direct_path_m, rel=0.05, abs=0.5)
        along = [gt.geodesic_distance(p) for p in path]
        assert all(b <= a + 0.5 for a, b in zip(along, along[1:])), f"geodesic distance rises along the shortest path: {along}"
        assert gt.geodesic_distance(np.array([*(obs.pose.xy + 10 * self.far_m), 0.0])) == float("inf"), (
            "a point far outside the scene has a finite geodesic distance"
        )

    def test_ground_truth_is_fixed_for_the_episode(self) -> None:
        env, obs = self.started()
        before = (np.asarray(env.ground_truth().target_xyz).copy(), env.ground_truth().direct_path_m)
        env.move_along(env.ground_truth().shortest_path(obs.pose.xyz), 2.0)
        after = (np.asarray(env.ground_truth().target_xyz), env.ground_truth().direct_path_m)
        np.testing.assert_array_equal(before[0], after[0])
        assert before[1] == after[1], "direct_path_m changed when the robot moved"

    # -- rendering -------------------------------------------------------------------------------
    def test_render_topdown_as_declared(self, tmp_path: Any) -> None:
        env, obs = self.started()
        png = tmp_path / "topdown.png"
        traj = np.array([obs.pose.xyz, obs.pose.xyz + [1.0, 0.0, 0.0]])
        extent = env.render_topdown(png, traj)
        if not self.renders_topdown:
            assert extent is None, "render_topdown returned an extent: declare renders_topdown = True"
            return
        assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"no PNG written at {png}"
        assert len(extent) == 4 and extent[0] < extent[1] and extent[2] < extent[3], f"extent {extent}"
        x, y = obs.pose.xy
        assert extent[0] <= x <= extent[1] and extent[2] <= y <= extent[3], f"start {obs.pose} outside extent {extent}"
        bare = tmp_path / "bare.png"
        assert env.render_topdown(bare, None, bare=True) is not None and bare.is_file()
