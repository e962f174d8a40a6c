"""The seven plugin slots of the exploration pipeline.

Each slot is an abstract base class. A plugin subclasses one, declares its settings as a dataclass
in the class attribute ``Config`` (the YAML under ``conf/<slot>/`` is merged into it, so an unknown
key is an error naming the key), and is registered under the entry-point group
``cogexplore.<slot>``. The loop in :mod:`cogexplore.core.loop` is the only code that wires slots
together; plugins receive data, never each other.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from cogexplore.core.grid import Grid2D
from cogexplore.core.types import (
    Candidate,
    Decision,
    Description,
    Detection,
    LidarScan,
    MemoryEntry,
    MoveResult,
    ObjectPoint,
    Observation,
    Pose,
    Task,
)

if TYPE_CHECKING:  # imported lazily at run time: they pull in litellm and jinja2
    from cogexplore.core.llm import LLMClient
    from cogexplore.core.prompts import PromptLibrary

#: The slot names, in the order data flows through the loop.
SLOTS: tuple[str, ...] = ("env", "mapper", "candidates", "detector", "describer", "selector", "memory")


@dataclass
class NoConfig:
    """For plugins without settings."""


@dataclass
class PluginContext:
    """Services the framework hands every plugin at construction.

    ``llm`` is None when the run has no language model configured (``llm=none``).
    ``seed`` is the episode seed; plugins that draw random numbers derive their generator from it
    (see :meth:`Plugin.rng`).
    """

    seed: int = 0
    llm: "LLMClient | None" = None
    prompts: "PromptLibrary | None" = None
    run_dir: Path | None = None
    extras: dict[str, Any] = field(default_factory=dict)


class Plugin(abc.ABC):
    """Base of every slot: holds the merged config and the context."""

    #: Registry kind; set by each slot's base class.
    slot: ClassVar[str] = ""
    #: Dataclass describing this plugin's settings.
    Config: ClassVar[type] = NoConfig

    def __init__(self, config: Any = None, context: PluginContext | None = None) -> None:
        self.config = config if config is not None else self.Config()
        self.context = context if context is not None else PluginContext()

    def rng(self, salt: str = "") -> np.random.Generator:
        """A generator seeded from the episode seed, the slot, the class (or its ``rng_name``, which a
        renamed class sets to keep its former stream) and ``salt``: stable across runs."""
        import zlib

        name = getattr(type(self), "rng_name", None) or type(self).__name__
        key = zlib.crc32(f"{self.slot}:{name}:{salt}".encode())
        return np.random.default_rng([self.context.seed, key])

    def close(self) -> None:
        """Release resources (servers, files). Called once when the episode ends."""

    def record_info(self) -> dict[str, Any]:
        """Facts about how this plugin ran, written into the episode record under
        ``plugin_info.<slot>`` (e.g. the model or similarity backend actually used). JSON-able;
        empty by default, and empty dicts are left out of the record."""
        return {}


class GroundTruth(abc.ABC):
    """Privileged knowledge for evaluation. Strategies never see it, except a selector that
    declares ``requires_ground_truth = True`` (the oracle baseline)."""

    @property
    @abc.abstractmethod
    def target_xyz(self) -> np.ndarray:
        """Centre of the target object."""

    @property
    @abc.abstractmethod
    def direct_path_m(self) -> float:
        """Shortest (A*) path length from the task's start to the success region."""

    @abc.abstractmethod
    def geodesic_distance(self, xyz: np.ndarray) -> float:
        """Shortest traversable distance from ``xyz`` to the success region (inf if unreachable)."""

    @abc.abstractmethod
    def shortest_path(self, xyz: np.ndarray) -> np.ndarray | None:
        """Waypoints (K, 3) of a shortest path from ``xyz`` into the success region."""

    @abc.abstractmethod
    def is_success(self, pose: Pose) -> bool:
        """True when the robot at ``pose`` has found the target (within radius, line of sight)."""

    #: Spacing (m) of the samples the default :meth:`first_success_along` checks.
    success_step_m: ClassVar[float] = 0.05

    def first_success_along(self, path: np.ndarray) -> float | None:
        """Distance along ``path`` (K, 3), measured in xy from its first point, of the first point
        inside the success region, or None if the path never enters it. A one-point path asks about
        that point alone (0.0 or None).

        The loop calls this, and nothing else of the ground truth, while the episode runs: on the
        stretch the robot is about to drive, so it can stop exactly where the target is reached
        without the sensing schedule knowing where the goal is.

        The default checks :meth:`is_success` every ``success_step_m`` metres (heading along the
        path) and refines the first hit by bisection; implementations may answer exactly.
        """
        pts = np.atleast_2d(np.asarray(path, dtype=float))
        if pts.shape[1] == 2:
            pts = np.hstack([pts, np.zeros((len(pts), 1))])
        seg = np.linalg.norm(np.diff(pts[:, :2], axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])

        def pose_at(s: float) -> Pose:
            if len(pts) == 1:
                return Pose(*(float(v) for v in pts[0, :3]))
            k = min(int(np.searchsorted(cum, s, side="right")) - 1, len(seg) - 1)
            f = 0.0 if seg[k] <= 0 else (s - cum[k]) / seg[k]
            p = pts[k] + f * (pts[k + 1] - pts[k])
            d = pts[k + 1, :2] - pts[k, :2]
            return Pose(float(p[0]), float(p[1]), float(p[2]), float(np.arctan2(d[1], d[0])))

        step = max(1e-3, float(self.success_step_m))
        previous = None
        for s in np.append(np.arange(0.0, cum[-1], step), cum[-1]):
            if self.is_success(pose_at(float(s))):
                if previous is None:
                    return float(s)
                lo, hi = previous, float(s)
                while hi - lo > 1e-3:
                    mid = (lo + hi) / 2
                    lo, hi = (lo, mid) if self.is_success(pose_at(mid)) else (mid, hi)
                return hi
            previous = float(s)
        return None


@dataclass
class SceneMesh:
    """One piece of an environment's static geometry, as a triangle mesh for viewers.

    ``name`` is a short path-like name (``walls``, ``glass``, ``floor``, ``objects``);
    ``vertices`` (N, 3) are world metres, ``triangles`` (M, 3) index them; ``colours`` is one RGBA
    (0-255) for the whole mesh or one per vertex (N, 4). ``labels`` optionally names parts of the
    mesh for hovering: (label, xyz) pairs, e.g. an object's class at its top.
    """

    name: str
    vertices: np.ndarray
    triangles: np.ndarray
    colours: np.ndarray | tuple[int, int, int, int] = (200, 200, 200, 255)
    labels: list[tuple[str, tuple[float, float, float]]] = field(default_factory=list)


class EnvironmentBackend(Plugin):
    """A world the robot explores: a simulator or a bridge to a real robot."""

    slot = "env"

    @abc.abstractmethod
    def reset(self, task: Task) -> Observation:
        """Load the task's scene, place the robot at its start and return the first observation."""

    @abc.abstractmethod
    def move_along(self, path: np.ndarray, max_distance_m: float) -> MoveResult:
        """Drive along ``path`` (K, 3) for at most ``max_distance_m`` and observe at the end.

        A blocked motion stops at contact and reports ``blocked``; it never teleports.
        """

    @abc.abstractmethod
    def ground_truth(self) -> GroundTruth:
        """Evaluation-only knowledge of the current task."""

    def render_topdown(
        self, path: Path, trajectory: np.ndarray | dict[str, np.ndarray] | None = None, bare: bool = False
    ) -> list[float] | None:
        """Write a bird's-eye PNG of the current scene to ``path``, with a trajectory (or several,
        labelled, for overlays) drawn on it. ``bare``: the map alone, edge to edge, no decorations.

        Returns the world extent ``[xmin, xmax, ymin, ymax]`` that a bare image spans edge to edge
        (replays draw on it), or None if this environment cannot render.
        """
        return None

    def scene_geometry(self) -> list[SceneMesh] | None:
        """The current scene's static geometry (walls, glass, floor, objects), for 3D recordings.

        An optional capability, asked after :meth:`reset` by viewers only: like the ground truth it
        is privileged knowledge and never reaches a strategy. None (the default) when the backend
        cannot tell, e.g. a bridge to a real robot.
        """
        return None


class Mapper(Plugin):
    """Builds the occupancy map from lidar scans and exposes the traversable floor."""

    slot = "mapper"

    @abc.abstractmethod
    def reset(self) -> None:
        """Forget everything."""

    @abc.abstractmethod
    def integrate(self, scan: LidarScan) -> None:
        """Fuse one scan (free space along rays, occupied at hits)."""

    @abc.abstractmethod
    def query(self, points: np.ndarray) -> np.ndarray:
        """Voxel states at world points (N, 3): int8 -1 unknown, 0 free, 1 occupied."""

    @abc.abstractmethod
    def traversability(self) -> Grid2D:
        """The 2D traversable-floor view (inflated by the robot radius) of the current map."""


class CandidateGenerator(Plugin):
    """Proposes the numbered points the selector chooses from (the paper's G plus O)."""

    slot = "candidates"

    def reset(self) -> None:
        """Forget state kept between decisions (e.g. the previous graph for the "new" label)."""

    @abc.abstractmethod
    def generate(self, pose: Pose, mapper: Mapper, objects: list[ObjectPoint]) -> list[Candidate]:
        """Candidates numbered from 1, reachable from ``pose`` on the mapper's traversable view."""


class Detector(Plugin):
    """Open-vocabulary detection, 3D projection and fusion into object tracks."""

    slot = "detector"

    def reset(self) -> None:
        """Forget all tracks."""

    @abc.abstractmethod
    def detect(self, observation: Observation, labels: list[str]) -> list[Detection]:
        """Detect ``labels`` in the observation's cameras and update the fused tracks."""

    @abc.abstractmethod
    def object_points(self) -> list[ObjectPoint]:
        """Current fused tracks."""


class Describer(Plugin):
    """Turns camera views into a natural-language scene description (the paper's D)."""

    slot = "describer"

    def reset(self, task: Task) -> None:
        """Prepare for a new episode (e.g. generate the VQA questions for the query)."""

    @abc.abstractmethod
    def describe(self, observation: Observation, task: Task) -> Description:
        """Describe what the cameras see now."""


@dataclass
class SelectionContext:
    """Everything a selector may reason over at one decision (the paper's S, O, G, L)."""

    task: Task
    step: int  # how many decisions were made before this one
    time_s: float
    pose: Pose
    candidates: list[Candidate]
    objects: list[ObjectPoint]
    labels: list[str]
    description: Description | None
    memory: list[MemoryEntry]
    interrupt: str | None
    mapper: Mapper
    visited: np.ndarray  # (K, 3) robot positions so far
    ground_truth: GroundTruth | None = None  # only for selectors with requires_ground_truth


class Selector(Plugin):
    """Chooses the next waypoint from the candidates."""

    slot = "selector"
    #: Set True only for reference baselines that may read the ground truth (the oracle).
    requires_ground_truth: ClassVar[bool] = False

    def reset(self, task: Task) -> None:
        """Prepare for a new episode."""

    @abc.abstractmethod
    def select(self, context: SelectionContext) -> Decision:
        """Return a decision whose candidate is one of ``context.candidates``."""


class Memory(Plugin):
    """Keeps compressed past decisions for the selector's prompt (the paper's memory window)."""

    slot = "memory"

    @abc.abstractmethod
    def reset(self) -> None:
        """Forget everything."""

    @abc.abstractmethod
    def record(self, decision: Decision, context: SelectionContext) -> MemoryEntry | None:
        """Compress and keep a decision; return the entry kept (None if nothing is kept)."""

    @abc.abstractmethod
    def recall(self) -> list[MemoryEntry]:
        """Entries to show the selector, oldest first."""


SLOT_BASES: dict[str, type[Plugin]] = {
    "env": EnvironmentBackend,
    "mapper": Mapper,
    "candidates": CandidateGenerator,
    "detector": Detector,
    "describer": Describer,
    "selector": Selector,
    "memory": Memory,
}
