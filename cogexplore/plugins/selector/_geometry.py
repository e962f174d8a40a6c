"""Geometry helpers shared by the non-LLM selectors (not a plugin: plugins never import each other).

Everything here reads only what a :class:`~cogexplore.core.interfaces.SelectionContext` offers a
strategy: candidates, fused object points, visited positions and the mapper. Nothing reads the
ground truth.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from cogexplore.core.grid import Grid2D
from cogexplore.core.interfaces import Mapper, SelectionContext
from cogexplore.core.types import Candidate, CandidateKind, ObjectPoint

UNKNOWN_STATE = -1
OCCUPIED_STATE = 1


@dataclass
class TargetGateConfig:
    """When a selector stops exploring and heads for a detected target object."""

    # Minimum fused detection confidence of an object candidate labelled as the task's target.
    confidence: float = 0.5
    # Minimum number of observations fused into the object track (when the track is known).
    min_observations: int = 1
    # A target detection the robot has already come this close to (xy, metres) without the episode
    # ending is taken as a false positive (or a badly projected one) and no longer chosen.
    give_up_radius_m: float = 1.0


@dataclass
class RevisitConfig:
    """Penalty for candidates near positions the robot has already been (the paper's "do not go to
    the same point more than once")."""

    # Visited positions (trajectory samples, current pose, remembered decision positions) within
    # this xy distance (metres) of a candidate count against it.
    radius_m: float = 1.5
    # Utility is multiplied by (1 - penalty) per visited position within radius_m.
    penalty: float = 0.8


def normalise_label(label: str | None) -> str:
    """Lower-case, underscores/hyphens to spaces, collapsed whitespace, naive singular."""
    text = re.sub(r"[_\-]+", " ", (label or "").lower())
    words = [w for w in re.split(r"[^a-z0-9]+", text) if w]
    singular = [w[:-1] if len(w) > 3 and w.endswith("s") and not w.endswith("ss") else w for w in words]
    return " ".join(singular)


def is_target_label(label: str | None, target: str) -> bool:
    """True when a detection label names the task's target class."""
    a, b = normalise_label(label), normalise_label(target)
    return bool(a) and a == b


def travel_cost(candidate: Candidate) -> float:
    """Planned path length when the generator knows it, else Euclidean distance."""
    if candidate.path_length is not None and math.isfinite(candidate.path_length):
        return float(candidate.path_length)
    return float(candidate.distance)


def xy_of(candidates: list[Candidate]) -> np.ndarray:
    """(N, 2) candidate positions."""
    if not candidates:
        return np.zeros((0, 2))
    return np.array([c.xyz[:2] for c in candidates], dtype=float)


def visited_xy(context: SelectionContext, include_memory: bool = True) -> np.ndarray:
    """(K, 2) positions the robot has been at (trajectory samples), plus the current pose and
    (optionally) the robot positions of the past decisions kept in memory."""
    parts = [context.pose.xy[None, :]]
    v = np.asarray(context.visited, dtype=float) if context.visited is not None else np.zeros((0, 3))
    if v.size:
        parts.append(v.reshape(-1, v.shape[-1])[:, :2])
    if include_memory and context.memory:
        parts.append(np.array([m.position[:2] for m in context.memory], dtype=float))
    return np.concatenate(parts, axis=0)


def distance_to_visited(points_xy: np.ndarray, visited: np.ndarray) -> np.ndarray:
    """(N,) xy distance from each point to its nearest visited position (inf if none)."""
    points_xy = np.asarray(points_xy, dtype=float).reshape(-1, 2)
    if visited.size == 0 or points_xy.size == 0:
        return np.full(points_xy.shape[0], np.inf)
    if visited.shape[0] > 256:
        from scipy.spatial import cKDTree

        return cKDTree(visited).query(points_xy)[0]
    d = np.linalg.norm(points_xy[:, None, :] - visited[None, :, :], axis=-1)
    return d.min(axis=1)


def visit_counts(points_xy: np.ndarray, visited: np.ndarray, radius_m: float) -> np.ndarray:
    """(N,) number of visited positions within ``radius_m`` (xy) of each point."""
    points_xy = np.asarray(points_xy, dtype=float).reshape(-1, 2)
    if visited.size == 0 or points_xy.size == 0:
        return np.zeros(points_xy.shape[0], dtype=int)
    from scipy.spatial import cKDTree

    hits = cKDTree(visited).query_ball_point(points_xy, r=radius_m, return_length=True)
    return np.asarray(hits, dtype=int)


def revisit_factor(candidates: list[Candidate], context: SelectionContext, cfg: RevisitConfig) -> np.ndarray:
    """(N,) multiplier in (0, 1]: ``(1 - penalty) ** k`` for a candidate with ``k`` visited
    positions (trajectory samples, the current pose, past decisions) within ``radius_m``.

    Counting visits rather than flagging them keeps an order among visited places, so a selector
    whose candidates are all visited moves on to the least visited one instead of dithering."""
    k = visit_counts(xy_of(candidates), visited_xy(context), cfg.radius_m)
    return np.power(max(0.0, 1.0 - cfg.penalty), np.minimum(k, 50)).astype(float)


def match_object(
    candidate: Candidate, objects: list[ObjectPoint], max_dist_m: float = 1.0
) -> ObjectPoint | None:
    """The fused track an object candidate was made from (same label, nearest within range)."""
    best, best_d = None, max_dist_m
    want = normalise_label(candidate.label)
    for obj in objects:
        if normalise_label(obj.label) != want:
            continue
        d = float(np.linalg.norm(np.asarray(obj.xyz, dtype=float)[:3] - np.asarray(candidate.xyz)))
        if d <= best_d:
            best, best_d = obj, d
    return best


def confident_target(context: SelectionContext, gate: TargetGateConfig) -> tuple[Candidate, str] | None:
    """The object candidate to head for (the task's target, confidently detected), with a reason.

    Among passing candidates the most confident wins, then the nearest. Returns None when no
    detection passes the gate.
    """
    visited = visited_xy(context, include_memory=False)
    passing: list[tuple[float, float, Candidate, str]] = []
    for c in context.candidates:
        if c.kind != CandidateKind.OBJECT or not is_target_label(c.label, context.task.target):
            continue
        conf = float(c.confidence or 0.0)
        if conf < gate.confidence:
            continue
        track = match_object(c, context.objects)
        obs = track.observations if track is not None else 1
        if obs < gate.min_observations:
            continue
        near = float(distance_to_visited(np.array([c.xyz[:2]]), visited)[0])
        if near < gate.give_up_radius_m and context.step > 0:
            continue  # already been there without success: a false positive
        reason = (
            f"point {c.number} is a '{c.label}' detection (the target) with confidence {conf:.2f} "
            f"over {obs} observation(s) >= threshold {gate.confidence:.2f}; heading to it "
            f"({travel_cost(c):.1f} m away)"
        )
        passing.append((-conf, travel_cost(c), c, reason))
    if not passing:
        return None
    passing.sort(key=lambda t: (t[0], t[1], t[2].number))
    return passing[0][2], passing[0][3]


def disc_offsets(radius_m: float, spacing_m: float) -> np.ndarray:
    """(M, 2) regular grid offsets inside a disc of ``radius_m``."""
    n = max(1, math.floor(radius_m / spacing_m))
    r = np.arange(-n, n + 1) * spacing_m
    gx, gy = np.meshgrid(r, r)
    off = np.stack([gx.ravel(), gy.ravel()], axis=1)
    return off[np.linalg.norm(off, axis=1) <= radius_m + 1e-9]


def unknown_volume(
    mapper: Mapper,
    centres_xy: np.ndarray,
    heights: list[float],
    radius_m: float,
    spacing_m: float,
    base_z: float = 0.0,
    eye_height_m: float | None = None,
    visibility_step_m: float = 0.0,
    occluder: Grid2D | None = None,
    chunk: int = 20000,
) -> np.ndarray:
    """(N,) number of unknown map samples in a cylinder around each centre.

    Samples lie on a ``spacing_m`` grid in a disc of ``radius_m`` at each of ``heights`` above
    ``base_z``. With ``visibility_step_m > 0`` an unknown sample counts only if no point on the
    segment from the centre (at ``eye_height_m``) to it, checked every ``visibility_step_m`` or
    closer, is occupied: a cheap stand-in for ray casting. Occupancy along the segment is read from
    ``occluder`` (a 2D grid, e.g. the inflated traversability view, whose thick walls a coarse step
    does not skip) when given, else from the mapper (which can miss walls thinner than the step).
    All centres are queried in batched calls.
    """
    centres_xy = np.asarray(centres_xy, dtype=float).reshape(-1, 2)
    n = centres_xy.shape[0]
    if n == 0:
        return np.zeros(0)
    off = disc_offsets(radius_m, spacing_m)
    hz = np.asarray(heights, dtype=float) + base_z
    m, h = off.shape[0], hz.shape[0]
    pts = np.empty((n, h, m, 3))
    pts[..., 0] = centres_xy[:, None, None, 0] + off[None, None, :, 0]
    pts[..., 1] = centres_xy[:, None, None, 1] + off[None, None, :, 1]
    pts[..., 2] = hz[None, :, None]
    flat = pts.reshape(-1, 3)
    unknown = np.asarray(mapper.query(flat)) == UNKNOWN_STATE
    if visibility_step_m > 0 and unknown.any():
        eye_z = base_z + (eye_height_m if eye_height_m is not None else float(np.mean(heights)))
        reach = float(np.hypot(radius_m, max(abs(hz - eye_z).max(), 0.0)))
        steps = max(1, math.ceil(reach / visibility_step_m) - 1)
        t = (np.arange(1, steps + 1) / (steps + 1))[None, :, None]
        idx_all = np.flatnonzero(unknown)
        per = max(1, chunk // steps)
        for s in range(0, idx_all.size, per):
            idx = idx_all[s : s + per]
            eye = np.empty((idx.size, 3))
            eye[:, :2] = centres_xy[idx // (h * m)]
            eye[:, 2] = eye_z
            mids = eye[:, None, :] + t * (flat[idx][:, None, :] - eye[:, None, :])
            if occluder is not None:
                states = occluder.value_at(mids[..., :2].reshape(-1, 2)).reshape(idx.size, steps)
            else:
                states = np.asarray(mapper.query(mids.reshape(-1, 3))).reshape(idx.size, steps)
            unknown[idx[(states == OCCUPIED_STATE).any(axis=1)]] = False
    return unknown.reshape(n, h * m).sum(axis=1).astype(float)


def resample_polyline(
    points: np.ndarray, spacing_m: float, max_vertices: int
) -> tuple[np.ndarray, np.ndarray]:
    """Vertices every ``spacing_m`` along a polyline (always including its end), at most
    ``max_vertices`` (evenly thinned), and their distance along the path from its start."""
    p = np.asarray(points, dtype=float)[:, :2]
    if p.shape[0] == 0:
        return np.zeros((0, 2)), np.zeros(0)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(cum[-1])
    if total <= 1e-9:
        return p[-1:].copy(), np.array([0.0])
    s = np.arange(spacing_m, total, spacing_m) if spacing_m > 0 else np.zeros(0)
    s = np.concatenate([s, [total]])
    if s.size > max_vertices:
        s = s[np.linspace(0, s.size - 1, max_vertices).round().astype(int)]
    x = np.interp(s, cum, p[:, 0])
    y = np.interp(s, cum, p[:, 1])
    return np.stack([x, y], axis=1), s


def nearest_unvisited(
    candidates: list[Candidate], context: SelectionContext, radius_m: float
) -> tuple[Candidate, str]:
    """Fallback: the nearest candidate with no visited position within ``radius_m``; if every
    candidate has been visited, the farthest of the least visited ones (to leave a worked-out area
    instead of dithering in it)."""
    if not candidates:
        raise ValueError("no candidates to choose from")
    counts = visit_counts(xy_of(candidates), visited_xy(context), radius_m)
    fresh = [i for i in range(len(candidates)) if counts[i] == 0]
    if fresh:
        i = min(fresh, key=lambda k: (travel_cost(candidates[k]), candidates[k].number))
        c = candidates[i]
        return c, f"point {c.number} is the nearest not-yet-visited point ({travel_cost(c):.1f} m away)"
    least = int(counts.min())
    pool = [i for i in range(len(candidates)) if counts[i] == least]
    i = max(pool, key=lambda k: (travel_cost(candidates[k]), -candidates[k].number))
    c = candidates[i]
    return c, (
        f"every point has been visited (within {radius_m:.1f} m); point {c.number} is the farthest "
        f"({travel_cost(c):.1f} m) of the least visited ones ({least} visit sample(s))"
    )
