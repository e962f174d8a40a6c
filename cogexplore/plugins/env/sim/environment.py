"""``env=sim``: the built-in simulator backend (a Spot-like robot in YAML scenes, Open3D ray casting)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cogexplore.core.errors import ConfigError, SceneError
from cogexplore.core.grid import Grid2D
from cogexplore.core.interfaces import EnvironmentBackend, GroundTruth, PluginContext, SceneMesh
from cogexplore.core.types import MoveResult, Observation, Pose, Task
from cogexplore.plugins.env.sim.groundtruth import SimGroundTruth
from cogexplore.plugins.env.sim.objects import canonical_class
from cogexplore.plugins.env.sim.render import render_world
from cogexplore.plugins.env.sim.scene import load_scene
from cogexplore.plugins.env.sim.sensors import CameraModel, LidarModel, render_cameras, scan_lidar
from cogexplore.plugins.env.sim.tasks import choose_start
from cogexplore.plugins.env.sim.world import BodyParams, World, build_world


@dataclass
class RobotConfig:
    """The Spot-like base."""

    radius_m: float = 0.35  # body radius: ground-truth traversability is inflated by it
    body_height_m: float = 0.7  # obstacles whose bottom is above this height do not block motion
    collision_tolerance_m: float = 0.05  # contact when clearance < radius - tolerance (absorbs grid error)
    max_speed_mps: float = 1.0  # walking speed
    turn_rate_dps: float = 90.0  # turning speed in place, degrees per second
    step_m: float = 0.05  # collision-check step along the path


@dataclass
class LidarConfig:
    """360° multi-beam lidar (Velodyne-like) on top of the body."""

    height_m: float = 0.75  # above the floor
    beams: int = 16  # vertical beams, evenly spread over [-fov_down, +fov_up]
    fov_down_deg: float = 15.0
    fov_up_deg: float = 15.0
    azimuth_resolution_deg: float = 1.0  # horizontal angular step
    max_range_m: float = 30.0  # returns beyond are reported as inf
    min_range_m: float = 0.1  # returns closer are reported as inf


@dataclass
class CameraConfig:
    """One pinhole camera fixed to the body."""

    name: str = "front"
    yaw_offset_deg: float = 0.0  # heading relative to the body, CCW
    pitch_deg: float = 0.0  # positive looks up


def _default_cameras() -> list[CameraConfig]:
    return [CameraConfig("front", 0.0, 0.0), CameraConfig("left", 90.0, 0.0), CameraConfig("right", -90.0, 0.0)]


@dataclass
class CamerasConfig:
    """The body cameras: front, left and right as on the paper's Spot (no rear camera)."""

    width: int = 160  # pixels
    height: int = 120  # pixels
    hfov_deg: float = 90.0  # horizontal field of view of each camera
    height_m: float = 0.7  # optical centre above the floor
    max_depth_m: float = 40.0  # farther surfaces read as inf (nothing)
    rigs: list[CameraConfig] = field(default_factory=_default_cameras)


@dataclass
class NoiseConfig:
    """Sensor noise, drawn from the episode seed."""

    lidar_range_std_m: float = 0.0  # Gaussian range noise per lidar return
    lidar_dropout: float = 0.0  # probability that a lidar return is lost
    depth_std_m: float = 0.0  # Gaussian depth noise per camera pixel


@dataclass
class SimConfig:
    """Settings of the built-in simulator."""

    scene_dirs: list[str] = field(default_factory=list)  # searched before the built-in scenes
    robot: RobotConfig = field(default_factory=RobotConfig)
    lidar: LidarConfig = field(default_factory=LidarConfig)
    cameras: CamerasConfig = field(default_factory=CamerasConfig)
    noise: NoiseConfig = field(default_factory=NoiseConfig)
    cameras_enabled: bool = True  # render camera frames in every observation


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class SimEnvironment(EnvironmentBackend):
    """A Spot-like robot in a YAML scene; lidar and three cameras by Open3D ray casting.

    Motion: the robot walks the polyline at ``robot.max_speed_mps``, turning in place to face each
    segment at ``robot.turn_rate_dps``; the simulated clock advances by distance / speed plus turn
    time. Every ``robot.step_m`` the body is checked against walls, glass, floor objects and the
    outside of the scene; on contact it stops at the last free point and reports ``blocked``.
    Sensors: a 360° multi-beam lidar (glass blocks it) and front/left/right cameras (no rear camera)
    with depth, RGB and per-pixel object instance and room ids (cameras see through glass).
    Scenes are resolved from ``task.scene`` (see ``scenes/SCENES.md``); built worlds are cached
    per scene within the process.
    """

    Config = SimConfig

    def __init__(self, config: SimConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        c = self.config
        if c.robot.max_speed_mps <= 0 or c.robot.turn_rate_dps <= 0:
            raise ConfigError("env=sim: robot.max_speed_mps and robot.turn_rate_dps must be > 0")
        if c.lidar.beams < 1 or c.lidar.azimuth_resolution_deg <= 0:
            raise ConfigError("env=sim: lidar.beams must be >= 1 and lidar.azimuth_resolution_deg > 0")
        names = [r.name for r in c.cameras.rigs]
        if len(set(names)) != len(names):
            raise ConfigError(f"env=sim: cameras.rigs: duplicate camera names {names}")
        self.lidar_model = LidarModel(c.lidar.height_m, c.lidar.beams, c.lidar.fov_down_deg, c.lidar.fov_up_deg,
                                      c.lidar.azimuth_resolution_deg, c.lidar.max_range_m, c.lidar.min_range_m,
                                      c.noise.lidar_range_std_m, c.noise.lidar_dropout)
        self.camera_models = [CameraModel(r.name, r.yaw_offset_deg, r.pitch_deg, c.cameras.hfov_deg, c.cameras.width,
                                          c.cameras.height, c.cameras.height_m, c.cameras.max_depth_m)
                              for r in c.cameras.rigs]
        self.body = BodyParams(c.robot.radius_m, c.robot.body_height_m, c.robot.collision_tolerance_m)
        self.world: World | None = None
        self.task: Task | None = None
        self.pose: Pose | None = None
        self.time_s = 0.0
        self._gt: SimGroundTruth | None = None
        self._noise_rng = self.rng("sensor-noise")

    # -- episode ---------------------------------------------------------------------------------
    def load(self, scene_ref: str) -> World:
        """Load (cached) the world of a scene reference without starting an episode."""
        return build_world(load_scene(scene_ref, list(self.config.scene_dirs)), self.body)

    def reset(self, task: Task) -> Observation:
        self.world = self.load(task.scene)
        self.task = task
        start = task.start
        if start is None:  # e.g. a procedural scene: pick a reproducible start with the target out of view
            target = canonical_class(task.target)
            if target is None:
                raise SceneError(f"task '{task.name}': unknown target class '{task.target}'")
            start = choose_start(self.world, target, salt=task.name)
            task = dataclasses.replace(task, start=start)
            self.task = task
        if self.world.collides(start.xy):
            raise SceneError(f"task '{task.name}': start ({start.x:.2f}, {start.y:.2f}) is inside an obstacle or "
                             f"outside the scene '{self.world.scene.source}'")
        self.pose = Pose(float(start.x), float(start.y), 0.0, float(start.yaw))
        self.time_s = 0.0
        self._gt = None
        self.ground_truth()  # validates the target (known class, present, reachable) up front
        self._noise_rng = self.rng("sensor-noise")
        return self.observe()

    def observe(self) -> Observation:
        assert self.world is not None and self.pose is not None, "call reset(task) first"
        lidar = scan_lidar(self.world, self.pose, self.lidar_model, self._noise_rng)
        cams = {}
        if self.config.cameras_enabled:
            frames = render_cameras(self.world, self.pose, self.camera_models, self._noise_rng,
                                    self.config.noise.depth_std_m)
            cams = {f.name: f for f in frames}
        return Observation(time_s=self.time_s, pose=self.pose, lidar=lidar, cameras=cams)

    def move_along(self, path: np.ndarray, max_distance_m: float) -> MoveResult:
        assert self.world is not None and self.pose is not None, "call reset(task) first"
        rc = self.config.robot
        pts = np.atleast_2d(np.asarray(path, dtype=float))[:, :2]
        cur = self.pose.xy
        if len(pts) == 0 or np.linalg.norm(pts[0] - cur) > 1e-6:
            pts = np.vstack([cur, pts]) if len(pts) else cur[None]
        yaw = self.pose.yaw
        travelled, turn_time = 0.0, 0.0
        blocked = False
        budget = max(0.0, float(max_distance_m))
        pos = cur.copy()
        was_colliding = bool(self.world.collides(pos))
        reached = True
        for k in range(1, len(pts)):
            seg = pts[k] - pos
            length = float(np.linalg.norm(seg))
            if length < 1e-9:
                continue
            if budget - travelled <= 1e-9:
                reached = False
                break
            heading = math.atan2(seg[1], seg[0])
            turn_time += abs(_wrap(heading - yaw)) / math.radians(rc.turn_rate_dps)
            yaw = heading
            go = min(length, budget - travelled)
            n = max(1, int(math.ceil(go / rc.step_m)))
            ts = np.linspace(go / n, go, n)
            samples = pos + np.outer(ts / length, seg)
            bad = self.world.collides(samples)
            if was_colliding:  # started in contact (e.g. a noisy pose): allow moves that free the robot
                clear = self.world.clearance_at(samples)
                bad = bad & (clear < self.world.clearance_at(pos[None])[0])
            if bad.any():
                i = int(np.argmax(bad))
                if i > 0:
                    travelled += float(ts[i - 1])
                    pos = samples[i - 1]
                blocked = True
                reached = False
                break
            travelled += go
            pos = samples[-1]
            was_colliding = False
            if go < length - 1e-9:
                reached = False
                break
        elapsed = travelled / rc.max_speed_mps + turn_time
        self.time_s += elapsed
        self.pose = Pose(float(pos[0]), float(pos[1]), 0.0, float(_wrap(yaw)))
        return MoveResult(observation=self.observe(), distance_m=travelled, elapsed_s=elapsed, blocked=blocked,
                          reached_end=reached and not blocked)

    def turn_to(self, yaw: float) -> MoveResult:
        """Turn in place to ``yaw`` (radians) and observe."""
        assert self.pose is not None
        dt = abs(_wrap(yaw - self.pose.yaw)) / math.radians(self.config.robot.turn_rate_dps)
        self.time_s += dt
        self.pose = Pose(self.pose.x, self.pose.y, 0.0, float(_wrap(yaw)))
        return MoveResult(observation=self.observe(), distance_m=0.0, elapsed_s=dt, reached_end=True)

    # -- evaluation ------------------------------------------------------------------------------
    def ground_truth(self) -> GroundTruth:
        assert self.world is not None and self.task is not None, "call reset(task) first"
        if self._gt is None:
            target = canonical_class(self.task.target)
            if target is None:
                raise SceneError(f"task '{self.task.name}': unknown target class '{self.task.target}'")
            self._gt = SimGroundTruth(self.world, target, self.task.start, self.task.success_radius_m,
                                      self.config.cameras.height_m, where=f"task {self.task.name}")
        return self._gt

    def traversability(self) -> Grid2D:
        """The ground-truth traversability grid (evaluation and oracle use only)."""
        assert self.world is not None
        return self.world.grid

    def scene_geometry(self) -> list[SceneMesh] | None:
        """Walls (opaque), glass panes, room floors and objects of the current scene as meshes."""
        if self.world is None:
            return None
        from cogexplore.plugins.env.sim.geometry import triangulate_polygon, wall_box
        from cogexplore.plugins.env.sim.world import _object_mesh

        def merged(meshes, colours=None):
            vs, ts, cs, off = [], [], [], 0
            for i, (v, t) in enumerate(meshes):
                vs.append(np.asarray(v, dtype=np.float32))
                ts.append(np.asarray(t, dtype=np.int64) + off)
                if colours is not None:
                    cs.append(np.tile(np.asarray(colours[i], dtype=np.uint8), (len(v), 1)))
                off += len(v)
            return np.vstack(vs), np.vstack(ts), (np.vstack(cs) if colours is not None else None)

        w = self.world
        out: list[SceneMesh] = []
        for glass, name, rgba in ((False, "walls", (190, 190, 185, 90)), (True, "glass", (120, 190, 230, 70))):
            boxes = [wall_box(np.array(p.a), np.array(p.b), p.thickness, p.z0, p.z1)
                     for p in w.wall_pieces if p.glass == glass]
            if boxes:
                v, t, _ = merged(boxes)
                out.append(SceneMesh(name, v, t, rgba))
        floor_rgb, _ = w.room_colours()
        floors, floor_colours = [], []
        for i, room in enumerate(w.rooms):
            poly = np.array(room.polygon, dtype=float)
            floors.append((np.column_stack([poly, np.zeros(len(poly))]), triangulate_polygon(poly)))
            floor_colours.append((*(int(c) for c in floor_rgb[i]), 255))
        if floors:
            v, t, c = merged(floors, floor_colours)
            out.append(SceneMesh("floor", v, t, c))
        if w.objects:
            v, t, c = merged([_object_mesh(o) for o in w.objects], [(*o.colour, 255) for o in w.objects])
            labels = [(f"{o.cls} ({o.id})", (o.x, o.y, o.z1)) for o in w.objects]
            out.append(SceneMesh("objects", v, t, c, labels))
        return out

    def render_topdown(self, path: Path, trajectory=None, bare: bool = False) -> list[float] | None:
        if self.world is None:
            return None
        targets = [o.id for o in self.world.objects if self.task is not None and o.cls == self.task.target]
        title = self.world.scene.name
        if self.task is not None:
            title = f"{self.world.scene.name} — {self.task.name}: {self.task.query}"
        render_world(self.world, Path(path), targets=targets, start=self.task.start if self.task else None,
                     trajectory=trajectory, title=title, bare=bare)
        x0, y0, x1, y1 = self.world.bounds
        return [float(x0), float(x1), float(y0), float(y1)]
