"""Data types that flow through the exploration loop.

World frame: metres, z up, yaw in radians counter-clockwise from +x. Arrays are numpy arrays.
Everything here is plain data: no behaviour beyond small conveniences, so that any plugin can
produce or consume it and results can be serialised.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Pose:
    """Robot base pose: position of the base on the floor plus heading."""

    x: float
    y: float
    z: float = 0.0
    yaw: float = 0.0

    @property
    def xyz(self) -> np.ndarray:
        return np.array([self.x, self.y, self.z], dtype=float)

    @property
    def xy(self) -> np.ndarray:
        return np.array([self.x, self.y], dtype=float)

    def distance_to(self, xyz: Any) -> float:
        p = np.asarray(xyz, dtype=float)
        return float(np.linalg.norm(self.xyz[: p.shape[0]] - p))


@dataclass
class LidarScan:
    """One 360° multi-beam lidar sweep in the world frame.

    ``directions`` are unit vectors from ``origin``; ``ranges`` holds the hit distance per ray, or
    ``inf`` where the ray hit nothing within ``max_range``. When the rays form a regular
    beam × azimuth pattern, ``shape`` gives it so that a mapper can view ranges as a range image.
    """

    origin: np.ndarray  # (3,)
    directions: np.ndarray  # (N, 3)
    ranges: np.ndarray  # (N,)
    max_range: float
    shape: tuple[int, int] | None = None  # (beams, azimuth bins) when regular

    @property
    def hit_mask(self) -> np.ndarray:
        return np.isfinite(self.ranges) & (self.ranges <= self.max_range)

    @property
    def points(self) -> np.ndarray:
        """World-frame end points of the rays that hit something, (M, 3)."""
        m = self.hit_mask
        return self.origin[None, :] + self.directions[m] * self.ranges[m, None]


@dataclass
class CameraFrame:
    """One camera image with depth; pinhole intrinsics; ``camera_to_world`` is a 4×4 transform.

    Camera axes follow the OpenCV convention: x right, y down, z forward.
    ``instance_ids``/``instance_labels`` and ``region_ids``/``region_types`` are present only for
    simulated cameras: they let a simulated detector and VQA model emulate real ones. Selectors,
    mappers and candidate generators must never read them.
    """

    name: str
    rgb: np.ndarray  # (H, W, 3) uint8
    depth: np.ndarray  # (H, W) float32, metres along the optical axis, inf where nothing was hit
    intrinsics: tuple[float, float, float, float]  # fx, fy, cx, cy
    camera_to_world: np.ndarray  # (4, 4)
    instance_ids: np.ndarray | None = None  # (H, W) int32, -1 where no object
    instance_labels: dict[int, str] | None = None  # object instance id -> class label
    region_ids: np.ndarray | None = None  # (H, W) int32: room/region of the surface hit, -1 none
    region_types: dict[int, str] | None = None  # region id -> semantic type ("office", "hallway", ...)

    @property
    def shape(self) -> tuple[int, int]:
        return int(self.depth.shape[0]), int(self.depth.shape[1])

    def pixel_ray(self, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
        """World-frame origin and unit direction of the ray through pixel (u, v)."""
        fx, fy, cx, cy = self.intrinsics
        d_cam = np.array([(u - cx) / fx, (v - cy) / fy, 1.0])
        d_cam /= np.linalg.norm(d_cam)
        rot = self.camera_to_world[:3, :3]
        return self.camera_to_world[:3, 3].copy(), rot @ d_cam

    def visible_instances(self, accept: Callable[[str], bool]) -> list["InstancePixels"]:
        """The visible object instances whose class label passes ``accept``, ascending by id.

        An optional query for simulated frames (those with ``instance_ids``; others give ``[]``):
        a consumer that only cares about a few classes asks for them instead of scanning the full
        arrays, so that a lazy frame can render just the pixels around those objects. Every
        answer is exact: each :class:`InstancePixels` holds the frame's ``instance_ids`` and
        ``depth`` cut to a box containing all of the instance's pixels. This default reads the
        full arrays (boxes = the whole frame); a simulator's frame may answer it more cheaply.
        """
        ids, labels = self.instance_ids, self.instance_labels
        if ids is None or not labels:
            return []
        per_id = np.bincount(np.maximum(ids.reshape(-1), -1) + 1)[1:]
        h, w = ids.shape
        out = []
        for iid in np.flatnonzero(per_id).tolist():
            label = labels.get(iid)
            if label is not None and accept(label):
                out.append(InstancePixels(iid, label, (0, 0, w, h), ids, self.depth))
        return out


@dataclass
class InstancePixels:
    """The pixels of one visible instance in a simulated camera frame (see
    :meth:`CameraFrame.visible_instances`).

    ``box`` (x0, y0, x1, y1; exclusive max) contains every pixel of the instance; ``instance_ids``
    and ``depth`` are the frame's arrays cut to the box (``frame.depth[y0:y1, x0:x1]``), other
    instances and background included. Treat them as read-only (they may be views).
    """

    instance_id: int
    label: str
    box: tuple[int, int, int, int]
    instance_ids: np.ndarray  # (y1 - y0, x1 - x0) int32
    depth: np.ndarray  # (y1 - y0, x1 - x0) float32

    @property
    def mask(self) -> np.ndarray:
        """The instance's pixels within the box, (y1 - y0, x1 - x0) bool."""
        return self.instance_ids == self.instance_id

    def full_mask(self, shape: tuple[int, int]) -> np.ndarray:
        """The instance's pixels as a mask of the whole frame of ``shape`` (H, W)."""
        x0, y0, x1, y1 = self.box
        out = np.zeros(shape, dtype=bool)
        out[y0:y1, x0:x1] = self.mask
        return out


@dataclass
class Observation:
    """What the robot senses at one instant."""

    time_s: float
    pose: Pose
    lidar: LidarScan | None = None
    cameras: dict[str, CameraFrame] = field(default_factory=dict)


@dataclass
class Detection:
    """A 2D open-vocabulary detection in one camera, optionally projected to 3D."""

    label: str
    confidence: float
    camera: str
    box: tuple[int, int, int, int]  # x0, y0, x1, y1 (pixels, exclusive max)
    mask: np.ndarray | None = None  # (H, W) bool
    xyz: np.ndarray | None = None  # 3D projection, world frame


@dataclass
class ObjectPoint:
    """A fused 3D object track: the paper's object point O_i = {x, y, z, c, p}."""

    track_id: int
    label: str
    xyz: np.ndarray
    confidence: float
    observations: int = 1

    def to_dict(self) -> dict[str, Any]:
        return {
            "track_id": self.track_id,
            "label": self.label,
            "xyz": [round(float(v), 3) for v in self.xyz],
            "confidence": round(float(self.confidence), 4),
            "observations": self.observations,
        }


class CandidateKind(str, enum.Enum):
    GRAPH = "graph"
    FRONTIER = "frontier"
    OBJECT = "object"


@dataclass(frozen=True)
class Candidate:
    """A point the selector may choose as the next waypoint.

    ``number`` is the 1-based index shown to the selector (the paper's numbered list);
    ``distance`` is the Euclidean distance from the robot; ``path_length`` the planned path length
    when the generator knows it. ``graph_path``: when the generator plans on a graph (``gbplanner``),
    the vertices (world xyz, the robot first, this point last) of its shortest path there, so
    that a selector can score the path itself (VEFEP); None otherwise. ``view_gain``: when the
    generator ray-cast this point's lidar view, ``(model, unknown)``: the
    :class:`~cogexplore.core.volumetric.LidarGainModel` it cast with and the number of unknown ray
    samples seen, so that a selector with the same model need not cast it again; None otherwise.
    Neither is part of ``to_dict``.
    """

    number: int
    kind: CandidateKind
    xyz: tuple[float, float, float]
    label: str | None = None
    confidence: float | None = None
    new: bool = False
    distance: float = 0.0
    path_length: float | None = None
    graph_path: tuple[tuple[float, float, float], ...] | None = None
    view_gain: tuple[Any, float] | None = None

    def to_dict(self) -> dict[str, Any]:
        # Written out field by field: dataclasses.asdict's deep copy was a visible share of the
        # per-decision record cost.
        return {
            "number": self.number,
            "kind": self.kind.value,
            "xyz": [round(float(v), 3) for v in self.xyz],
            "label": self.label,
            "confidence": self.confidence,
            "new": self.new,
            "distance": round(float(self.distance), 3),
            "path_length": None if self.path_length is None else round(float(self.path_length), 3),
        }


@dataclass
class Task:
    """What to find and where the episode starts.

    ``query`` is the natural-language command given to the robot; ``target`` the object class that
    ends the episode; ``labels`` an optional default detector label list (goal first) used when no
    LLM generates one.
    """

    name: str
    query: str
    target: str
    scene: str
    start: Pose | None = None
    labels: list[str] = field(default_factory=list)
    success_radius_m: float = 1.0


@dataclass
class MoveResult:
    """Outcome of driving the robot along (part of) a path."""

    observation: Observation
    distance_m: float
    elapsed_s: float
    blocked: bool = False
    reached_end: bool = False


@dataclass
class MemoryEntry:
    """One compressed past decision kept by a Memory (the paper's J_{i-n}, s_{i-n})."""

    step: int
    time_s: float
    position: tuple[float, float, float]
    chosen: tuple[float, float, float]
    summary: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "time_s": round(self.time_s, 2),
            "position": [round(float(v), 2) for v in self.position],
            "chosen": [round(float(v), 2) for v in self.chosen],
            "summary": self.summary,
        }


@dataclass
class LLMUsage:
    """Accounting for the language-model calls behind one decision or description."""

    calls: int = 0
    prompt_tokens: int = 0
    completion_tokens: int = 0
    cost_usd: float = 0.0
    latency_s: float = 0.0
    cached_calls: int = 0

    def add(self, other: "LLMUsage") -> None:
        self.calls += other.calls
        self.prompt_tokens += other.prompt_tokens
        self.completion_tokens += other.completion_tokens
        self.cost_usd += other.cost_usd
        self.latency_s += other.latency_s
        self.cached_calls += other.cached_calls


@dataclass
class Decision:
    """A selector's choice of the next waypoint, with everything needed to explain it later.

    ``path`` lets a privileged selector (the oracle) hand the loop a ready path instead of a
    candidate to plan to; the loop follows such a path without target-detection interrupts.
    """

    candidate: Candidate
    justification: str = ""
    environment: str = ""
    raw_reply: str | None = None
    prompt: str | None = None
    template: str | None = None
    prompt_hash: str | None = None
    usage: LLMUsage = field(default_factory=LLMUsage)
    fallback_reason: str | None = None
    path: np.ndarray | None = None
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def choice(self) -> int:
        return self.candidate.number


@dataclass
class Description:
    """A scene description from a Describer (part of the paper's language priors L)."""

    text: str
    questions: list[str] = field(default_factory=list)
    answers: list[str] = field(default_factory=list)
    usage: LLMUsage = field(default_factory=LLMUsage)
    fallback_reason: str | None = None


@dataclass
class EpisodeResult:
    """Per-episode outcome and metrics written to ``result.json``."""

    task: str
    scene: str
    selector: str
    seed: int
    success: bool
    timeout: bool
    path_length_m: float
    sim_time_s: float
    direct_path_m: float
    spl: float
    soft_spl: float
    final_distance_m: float
    decisions: int
    llm: LLMUsage = field(default_factory=LLMUsage)
    fallbacks: int = 0
    failure_cause: str | None = None
    wall_time_s: float = 0.0
    trajectory: list[list[float]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        for k, v in list(d.items()):
            if isinstance(v, float):
                d[k] = round(v, 4) if math.isfinite(v) else None
        return d
