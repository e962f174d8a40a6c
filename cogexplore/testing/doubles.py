"""Small, exact test doubles for every slot, for loop tests and plugin authors' own tests.

They share one hand-made world: a rectangular room split by a wall with a doorway, a target in the
far half. The doubles are deterministic and cheap; none is registered as an entry point, so they
never appear as a user-facing plugin. Register them in a private :class:`Registry` in tests.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN, Grid2D
from cogexplore.core.interfaces import (
    CandidateGenerator,
    Describer,
    Detector,
    EnvironmentBackend,
    GroundTruth,
    Mapper,
    Memory,
    SelectionContext,
    Selector,
)
from cogexplore.core.planning import plan_path, shortest_path_tree
from cogexplore.core.types import (
    Candidate,
    CandidateKind,
    Decision,
    Description,
    Detection,
    LidarScan,
    LLMUsage,
    MemoryEntry,
    MoveResult,
    ObjectPoint,
    Observation,
    Pose,
    Task,
)

RESOLUTION = 0.25


def two_room_grid() -> Grid2D:
    """20 m × 10 m, walls around, a dividing wall at x = 10 m with a 2 m doorway at y ∈ [4, 6]."""
    h, w = int(10 / RESOLUTION), int(20 / RESOLUTION)
    cells = np.full((h, w), FREE, dtype=np.int8)
    cells[0, :] = cells[-1, :] = OCCUPIED
    cells[:, 0] = cells[:, -1] = OCCUPIED
    wall_x = int(10 / RESOLUTION)
    cells[:, wall_x] = OCCUPIED
    cells[int(4 / RESOLUTION) : int(6 / RESOLUTION), wall_x] = FREE
    return Grid2D(cells, (0.0, 0.0), RESOLUTION)


DEFAULT_TASK = Task(
    name="two_rooms",
    query="find the fire extinguisher",
    target="fire extinguisher",
    scene="two_rooms",
    start=Pose(2.0, 2.0, 0.0, 0.0),
    labels=["fire extinguisher"],
)
TARGET_XYZ = np.array([17.0, 8.0, 0.5])


@dataclass
class GridWorldConfig:
    """Settings of the grid-world double."""

    speed_mps: float = 1.0
    target_x: float = 17.0
    target_y: float = 8.0
    success_radius_m: float = 1.0


class GridGroundTruth(GroundTruth):
    def __init__(self, grid: Grid2D, start: np.ndarray, target: np.ndarray, radius: float) -> None:
        self.grid, self.target, self.radius = grid, target, radius
        self._tree = shortest_path_tree(grid, target[:2])
        self._direct = max(0.0, self.geodesic_distance(start))

    @property
    def target_xyz(self) -> np.ndarray:
        return self.target

    @property
    def direct_path_m(self) -> float:
        return self._direct

    def geodesic_distance(self, xyz: np.ndarray) -> float:
        return max(0.0, self._tree.distance_to(np.asarray(xyz)[:2], 1.0) - self.radius)

    def shortest_path(self, xyz: np.ndarray) -> np.ndarray | None:
        return plan_path(self.grid, np.asarray(xyz)[:2], self.target[:2])

    def is_success(self, pose: Pose) -> bool:
        return float(np.linalg.norm(pose.xy - self.target[:2])) <= self.radius

    def first_success_along(self, path: np.ndarray) -> float | None:
        """Exact: where the polyline first enters the success disc around the target."""
        pts = np.atleast_2d(np.asarray(path, dtype=float))[:, :2]
        c, r = self.target[:2], self.radius
        if float(np.linalg.norm(pts[0] - c)) <= r:
            return 0.0
        done = 0.0
        for a, b in zip(pts[:-1], pts[1:]):
            d = b - a
            length = float(np.linalg.norm(d))
            if length > 0:
                # |a + t d - c|^2 = r^2, smallest root t in [0, 1]
                f = a - c
                qa, qb, qc = float(d @ d), 2.0 * float(f @ d), float(f @ f) - r * r
                disc = qb * qb - 4 * qa * qc
                if disc >= 0:
                    t = (-qb - np.sqrt(disc)) / (2 * qa)
                    if 0.0 <= t <= 1.0:
                        return done + t * length
            done += length
        return None


class RecordingGroundTruth(GroundTruth):
    """Wraps a ground truth and appends the name of every member used to ``log`` (shared, so a
    test can interleave its own markers, e.g. when the environment moves or the selector runs)."""

    def __init__(self, inner: GroundTruth, log: list[str] | None = None) -> None:
        self.inner = inner
        self.log: list[str] = log if log is not None else []

    @property
    def target_xyz(self) -> np.ndarray:
        self.log.append("target_xyz")
        return self.inner.target_xyz

    @property
    def direct_path_m(self) -> float:
        self.log.append("direct_path_m")
        return self.inner.direct_path_m

    def geodesic_distance(self, xyz: np.ndarray) -> float:
        self.log.append("geodesic_distance")
        return self.inner.geodesic_distance(xyz)

    def shortest_path(self, xyz: np.ndarray) -> np.ndarray | None:
        self.log.append("shortest_path")
        return self.inner.shortest_path(xyz)

    def is_success(self, pose: Pose) -> bool:
        self.log.append("is_success")
        return self.inner.is_success(pose)

    def first_success_along(self, path: np.ndarray) -> float | None:
        self.log.append("first_success_along")
        return self.inner.first_success_along(path)


class GridWorldEnv(EnvironmentBackend):
    """Moves exactly along the given path at constant speed; a 2D "lidar" of 72 rays."""

    Config = GridWorldConfig

    def reset(self, task: Task) -> Observation:
        self.grid = two_room_grid()
        self.pose = task.start or Pose(2.0, 2.0)
        self.time_s = 0.0
        target = np.array([self.config.target_x, self.config.target_y, 0.5])
        self.gt = GridGroundTruth(self.grid, self.pose.xyz, target, self.config.success_radius_m)
        return self.observe()

    def observe(self) -> Observation:
        return Observation(time_s=self.time_s, pose=self.pose, lidar=self._scan())

    def _scan(self) -> LidarScan:
        angles = np.linspace(-np.pi, np.pi, 72, endpoint=False)
        dirs = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
        steps = np.arange(0.0, 12.0, RESOLUTION / 2)
        pts = self.pose.xy[None, None, :] + dirs[:, None, :2] * steps[None, :, None]
        hit = self.grid.value_at(pts) == OCCUPIED
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), -1)
        ranges = np.where(first >= 0, steps[np.maximum(first, 0)], np.inf)
        origin = np.array([self.pose.x, self.pose.y, 0.5])
        return LidarScan(origin=origin, directions=dirs, ranges=ranges, max_range=12.0, shape=(1, 72))

    def move_along(self, path: np.ndarray, max_distance_m: float) -> MoveResult:
        pts = np.asarray(path, dtype=float)[:, :2]
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        total = float(seg.sum())
        d = min(max_distance_m, total)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        k = min(int(np.searchsorted(cum, d, side="right")) - 1, len(seg) - 1)
        frac = (d - cum[k]) / seg[k] if seg[k] > 0 else 0.0
        xy = pts[k] + frac * (pts[k + 1] - pts[k])
        yaw = float(np.arctan2(*(pts[k + 1] - pts[k])[::-1])) if seg[k] > 0 else self.pose.yaw
        self.pose = Pose(float(xy[0]), float(xy[1]), 0.0, yaw)
        elapsed = d / self.config.speed_mps
        self.time_s += elapsed
        return MoveResult(self.observe(), distance_m=d, elapsed_s=elapsed, reached_end=d >= total - 1e-9)

    def ground_truth(self) -> GroundTruth:
        return self.gt


class KnownMapMapper(Mapper):
    """Reveals the true grid within 6 m of every scan origin (exact, for tests)."""

    def reset(self) -> None:
        self.truth = two_room_grid()
        self.known = np.zeros(self.truth.shape, dtype=bool)

    def integrate(self, scan: LidarScan) -> None:
        h, w = self.truth.shape
        ys, xs = np.mgrid[0:h, 0:w]
        centres = self.truth.index_to_world(ys, xs)
        self.known |= np.linalg.norm(centres - scan.origin[:2], axis=-1) <= 6.0
        self._grid = None

    def traversability(self) -> Grid2D:
        if getattr(self, "_grid", None) is None:
            cells = np.where(self.known, self.truth.cells, UNKNOWN).astype(np.int8)
            self._grid = Grid2D(cells, self.truth.origin, self.truth.resolution)
        return self._grid

    def query(self, points: np.ndarray) -> np.ndarray:
        return self.traversability().value_at(np.asarray(points)[:, :2])


class GridFrontierCandidates(CandidateGenerator):
    """Free cells next to unknown ones, every 8th, plus object tracks; numbered from 1."""

    def generate(self, pose: Pose, mapper: Mapper, objects: list[ObjectPoint]) -> list[Candidate]:
        grid = mapper.traversability()
        free = grid.cells == FREE
        unknown = grid.cells == UNKNOWN
        near_unknown = np.zeros_like(free)
        near_unknown[1:, :] |= unknown[:-1, :]
        near_unknown[:-1, :] |= unknown[1:, :]
        near_unknown[:, 1:] |= unknown[:, :-1]
        near_unknown[:, :-1] |= unknown[:, 1:]
        tree = shortest_path_tree(grid, pose.xy)
        ys, xs = np.nonzero(free & near_unknown & np.isfinite(tree.distance))
        out: list[Candidate] = []
        for obj in objects:
            out.append(Candidate(len(out) + 1, CandidateKind.OBJECT, tuple(map(float, obj.xyz)), obj.label,
                                 obj.confidence, distance=pose.distance_to(obj.xyz)))
        for iy, ix in list(zip(ys, xs))[::8]:
            x, y = grid.index_to_world(iy, ix)
            out.append(Candidate(len(out) + 1, CandidateKind.FRONTIER, (float(x), float(y), 0.0),
                                 distance=pose.distance_to([x, y, 0.0])))
        return out


@dataclass
class ProximityDetectorConfig:
    """Settings of the proximity detector double."""

    range_m: float = 4.0
    confidence: float = 0.9


class ProximityDetector(Detector):
    """Sees the target when the robot is within ``range_m`` of it (line of sight ignored)."""

    Config = ProximityDetectorConfig

    def reset(self) -> None:
        self.tracks: list[ObjectPoint] = []

    def detect(self, observation: Observation, labels: list[str]) -> list[Detection]:
        if np.linalg.norm(observation.pose.xy - TARGET_XYZ[:2]) > self.config.range_m or not labels:
            return []
        if not self.tracks:
            self.tracks.append(ObjectPoint(0, labels[0], TARGET_XYZ.copy(), self.config.confidence))
        else:
            self.tracks[0].observations += 1
        return [Detection(labels[0], self.config.confidence, "front", (0, 0, 1, 1), xyz=TARGET_XYZ.copy())]

    def object_points(self) -> list[ObjectPoint]:
        return list(self.tracks)


@dataclass
class PlantedDetectorConfig:
    """Settings of the planted-track detector double."""

    #: (x, y) of each planted track; the robot sees one when within ``range_m`` of it.
    points: list[list[float]] = field(default_factory=lambda: [[5.0, 8.0]])
    #: Label of the tracks; "" = the goal label (``labels[0]``), i.e. false positives of the target.
    label: str = ""
    range_m: float = 4.0
    confidence: float = 0.9


class PlantedDetector(Detector):
    """Reports a track at each planted point once the robot comes within ``range_m`` of it (line of
    sight ignored): false positives of the target, or, with ``label``, another object."""

    Config = PlantedDetectorConfig

    def reset(self) -> None:
        self.tracks: dict[int, ObjectPoint] = {}

    def detect(self, observation: Observation, labels: list[str]) -> list[Detection]:
        label = self.config.label or (labels[0] if labels else "")
        out = []
        for i, (x, y) in enumerate(self.config.points):
            xyz = np.array([float(x), float(y), 0.5])
            if not label or np.linalg.norm(observation.pose.xy - xyz[:2]) > self.config.range_m:
                continue
            if i in self.tracks:
                self.tracks[i].observations += 1
            else:
                self.tracks[i] = ObjectPoint(i, label, xyz, self.config.confidence)
            out.append(Detection(label, self.config.confidence, "front", (0, 0, 1, 1), xyz=xyz.copy()))
        return out

    def object_points(self) -> list[ObjectPoint]:
        return list(self.tracks.values())


class FixedDescriber(Describer):
    def describe(self, observation: Observation, task: Task) -> Description:
        return Description(text=f"An office setting; the robot is at ({observation.pose.x:.1f}, {observation.pose.y:.1f}).")


class FarthestFrontierSelector(Selector):
    """Objects first, else the farthest frontier: explores quickly in the two-room world."""

    def select(self, context: SelectionContext) -> Decision:
        objects = [c for c in context.candidates if c.kind is CandidateKind.OBJECT]
        pick = objects[0] if objects else max(context.candidates, key=lambda c: (c.distance, -c.number))
        return Decision(candidate=pick, justification=f"{pick.kind.value} point {pick.number}")


@dataclass
class ListMemoryConfig:
    """Settings of the list memory double."""

    length: int = 10


class ListMemory(Memory):
    """Keeps the last ``length`` decisions with a one-line summary."""

    Config = ListMemoryConfig

    def reset(self) -> None:
        self.entries: list[MemoryEntry] = []

    def record(self, decision: Decision, context: SelectionContext) -> MemoryEntry:
        summary = f"{context.interrupt} {decision.justification}" if context.interrupt else decision.justification
        entry = MemoryEntry(context.step, context.time_s, tuple(context.pose.xyz), decision.candidate.xyz, summary)
        self.entries = (self.entries + [entry])[-self.config.length :]
        return entry

    def recall(self) -> list[MemoryEntry]:
        return list(self.entries)


@dataclass
class _Reply:
    text: str
    usage: LLMUsage
    cached: bool = False
    model: str = "scripted"
    faults: list[dict[str, Any]] = field(default_factory=list)


class ScriptedLLMClient:
    """An in-process stand-in for :class:`cogexplore.core.llm.LLMClient` (no server, no network).

    ``answer(prompt_text) -> reply text`` answers each call; every prompt is kept in ``prompts``
    and every call costs ``latency_s`` of reported latency.
    """

    family = "default"
    supports_grammar = False

    def __init__(self, answer: Callable[[str], str], latency_s: float = 0.0) -> None:
        self.answer = answer
        self.latency_s = latency_s
        self.prompts: list[str] = []
        self.total_usage = LLMUsage()

    def complete(self, messages: list[dict[str, Any]], **params: Any) -> _Reply:
        content = messages[-1]["content"]
        text = content if isinstance(content, str) else " ".join(
            part.get("text", "") for part in content if isinstance(part, dict))
        self.prompts.append(text)
        usage = LLMUsage(calls=1, prompt_tokens=len(text.split()), completion_tokens=1, latency_s=self.latency_s)
        self.total_usage.add(usage)
        return _Reply(self.answer(text), usage)

    def drain_faults(self) -> list[dict[str, Any]]:
        return []

    def close(self) -> None:
        pass


DOUBLES = {
    "env": GridWorldEnv,
    "mapper": KnownMapMapper,
    "candidates": GridFrontierCandidates,
    "detector": ProximityDetector,
    "describer": FixedDescriber,
    "selector": FarthestFrontierSelector,
    "memory": ListMemory,
}


def double_registry():
    """A private registry holding every double under the name ``double`` (no entry points)."""
    from cogexplore.core.registry import Registry

    reg = Registry(entry_points=lambda group: [])
    for slot, cls in DOUBLES.items():
        reg.register(slot, "double", cls)
    return reg


def double_config(**overrides: object) -> dict:
    """A composed-config-like dict selecting the doubles for every slot."""
    cfg: dict = {slot: {"name": "double"} for slot in DOUBLES}
    cfg.update({"seed": 0, "llm": {"model": None}, "prompts": {"dirs": []}})
    cfg.update(overrides)
    return cfg

