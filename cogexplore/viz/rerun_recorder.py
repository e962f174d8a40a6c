"""``output.rerun=true``: the episode as a Rerun recording (``episode.rrd`` in the run directory).

What the robot believed, next to what was there, on three timelines: ``sim_time`` (the mission
clock, s), ``decision`` (the decision index) and ``sense`` (the sensing-step index).

Per sensing step: the robot's pose (:data:`POSE`), its trajectory so far, the lidar hits and the
fused object tracks (label and confidence). Per decision: the numbered candidates coloured by kind
("new" ones ringed), the chosen one, the camera images the describer saw (RGB and depth, in 3D with
their frusta), and one text entry with the justification, the environment summary, the scene
description, any fallback, the interrupt and the memory window. The map the next decision sees
(occupied voxels, decimated to :data:`VOXEL_M`, and the traversability grid as a floor texture) is
logged once at the start and after every decision, at ``decision`` = the index of the decision that
sees it. Once, static: the scene's geometry when the backend provides it
(:meth:`EnvironmentBackend.scene_geometry`) and the target's true position as the ground-truth
entity :data:`GT_TARGET`.

Needs the optional extra ``viz`` (``rerun-sdk``); nothing imports this module unless a run asks for
a recording. The recorder only reads: the pipeline's mapper and detector, the observations and the
decision records; the episode runs exactly as without it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from cogexplore.core.errors import ConfigError

try:
    import rerun as rr
    import rerun.blueprint as rrb
except ImportError as e:  # pragma: no cover - exercised by the message test without the extra
    raise ConfigError(
        "output.rerun=true needs the optional extra 'viz' (rerun-sdk): pip install 'cogexplore[viz]'"
    ) from e

from cogexplore.core.grid import FREE, OCCUPIED
from cogexplore.core.types import Observation

#: Timelines.
SIM_TIME, DECISION, SENSE = "sim_time", "decision", "sense"

#: Entity paths (what a test or a blueprint refers to).
POSE = "world/robot"
TRAJECTORY = "world/trajectory"
LIDAR = "world/lidar"
OBJECTS = "world/objects"
GT_TARGET = "world/ground_truth/target"
OCCUPIED_VOXELS = "world/map/occupied"
TRAVERSABILITY = "world/map/traversability"
CANDIDATES = "world/decision/candidates"
NEW_CANDIDATES = "world/decision/new"
CHOSEN = "world/decision/chosen"
CAMERAS = "world/cameras"
REASONING = "reasoning/decision"
DECISION_LOG = "reasoning/log"
RESULT = "reasoning/result"
SCENE = "world/scene"

#: Edge (m) of the cells occupied voxels are decimated to.
VOXEL_M = 0.2
#: Every this many lidar hits is logged.
LIDAR_STRIDE = 2

KIND_COLOURS = {"graph": (70, 130, 255), "frontier": (255, 150, 30), "object": (40, 200, 90)}
CHOSEN_COLOUR = (255, 230, 0)
NEW_COLOUR = (255, 255, 255, 110)
GT_COLOUR = (255, 0, 200)
#: Traversability texture (opaque: the viewer does not blend textures), cropped to the known cells.
GRID_COLOURS = {FREE: (175, 225, 175), OCCUPIED: (110, 70, 70)}
GRID_UNKNOWN = (205, 205, 205)


class RerunRecorder:
    """Writes one episode to ``path`` as it runs; feed it :meth:`sense` and :meth:`decision`.

    ``pipeline`` is read for its env (static geometry and the ground-truth target, once), mapper
    (the map) and detector (tracks). ``describe_every`` is the loop's setting: camera images are
    logged at the decisions the describer looked at them.
    """

    def __init__(self, path: Path, pipeline: Any, *, describe_every: int = 1, name: str = "episode") -> None:
        self.path = Path(path)
        self.p = pipeline
        self.describe_every = max(1, int(describe_every))
        self.rec = rr.RecordingStream("cogexplore", recording_id=f"{name}-{self.path.parent.name}")
        self.rec.save(str(self.path))
        self._senses = 0
        self._decisions = 0
        self._last_time = 0.0
        self._trajectory: list[np.ndarray] = []
        self._observations: dict[int, Observation] = {}
        self._voxel_keys = np.zeros(0, dtype=np.int64)
        self._voxel_points = np.zeros((0, 3), dtype=np.float32)
        self._pending_keys: list[np.ndarray] = []
        self._pending_points: list[np.ndarray] = []
        self._closed = False

    # -- timelines -------------------------------------------------------------------------------
    def _at(self, sense: int, time_s: float, decision: int) -> None:
        self.rec.reset_time()
        self.rec.set_time(SENSE, sequence=int(sense))
        self.rec.set_time(SIM_TIME, duration=float(time_s))
        self.rec.set_time(DECISION, sequence=int(decision))

    # -- once ------------------------------------------------------------------------------------
    def _static(self, obs: Observation) -> None:
        rec = self.rec
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log(f"{POSE}/body", rr.Boxes3D(centers=[[0.0, 0.0, 0.35]], half_sizes=[[0.5, 0.25, 0.3]],
                                            colors=[(230, 200, 40)]), static=True)
        rec.log(f"{POSE}/heading", rr.Arrows3D(origins=[[0.0, 0.0, 0.7]], vectors=[[0.8, 0.0, 0.0]],
                                                colors=[(230, 60, 40)]), static=True)
        geometry = self.p.env.scene_geometry()
        bounds = []
        for mesh in geometry or []:
            bounds.append(np.asarray(mesh.vertices, dtype=float))
            colours = np.asarray(mesh.colours, dtype=np.uint8)
            kwargs: dict[str, Any] = {"vertex_colors": colours} if colours.ndim == 2 else {"albedo_factor": colours}
            rec.log(f"{SCENE}/{mesh.name}", rr.Mesh3D(vertex_positions=mesh.vertices,
                                                       triangle_indices=mesh.triangles, **kwargs), static=True)
            if mesh.labels:
                rec.log(f"{SCENE}/{mesh.name}/labels",
                        rr.Points3D([xyz for _, xyz in mesh.labels], labels=[t for t, _ in mesh.labels],
                                    radii=0.03, colors=[(90, 90, 90)], show_labels=False), static=True)
        try:
            gt = self.p.env.ground_truth()
            target = np.asarray(gt.target_xyz, dtype=float)
        except Exception:  # a backend without ground truth (a real robot) has no target to show
            target = None
        if target is not None and target.shape == (3,) and np.all(np.isfinite(target)):
            what = getattr(getattr(self.p.env, "task", None), "target", None) or "target"
            rec.log(GT_TARGET, rr.Points3D([target], radii=0.25, colors=[GT_COLOUR],
                                           labels=[f"GROUND TRUTH: {what}"], show_labels=True), static=True)
        seen = np.vstack(bounds) if bounds else obs.pose.xyz[None, :] + [[-10, -10, 0], [10, 10, 2]]
        rec.send_blueprint(_blueprint(sorted(obs.cameras), seen.min(axis=0), seen.max(axis=0)),
                           make_active=True, make_default=True)

    # -- per sensing step ------------------------------------------------------------------------
    def sense(self, obs: Observation, time_s: float) -> None:
        """Log one sensing step (the loop's ``on_sense``)."""
        i = self._senses
        if i == 0:
            self._static(obs)
        self._senses += 1
        self._last_time = float(time_s)
        self._observations[i] = obs
        self._at(i, time_s, self._decisions)
        rec = self.rec
        pose = obs.pose
        rec.log(POSE, rr.Transform3D(translation=[pose.x, pose.y, pose.z],
                                     rotation_axis_angle=rr.RotationAxisAngle(axis=[0, 0, 1], radians=pose.yaw)))
        self._trajectory.append(pose.xyz + [0.0, 0.0, 0.05])
        if len(self._trajectory) >= 2:
            rec.log(TRAJECTORY, rr.LineStrips3D([np.array(self._trajectory)], colors=[(230, 60, 40)], radii=0.04))
        if obs.lidar is not None:
            hits = obs.lidar.points
            rec.log(LIDAR, rr.Points3D(hits[::LIDAR_STRIDE], radii=0.025, colors=[(255, 90, 90)]))
            if len(hits):
                self._pending_keys.append(_voxel_keys(hits))
                self._pending_points.append(hits.astype(np.float32))
        tracks = self.p.detector.object_points()
        if tracks:
            rec.log(OBJECTS, rr.Points3D(
                [t.xyz for t in tracks], radii=[0.1 + 0.2 * float(t.confidence) for t in tracks],
                colors=[_confidence_colour(t.confidence) for t in tracks],
                labels=[f"{t.label} {t.confidence:.2f} (track {t.track_id})" for t in tracks], show_labels=True))
        else:
            rec.log(OBJECTS, rr.Clear(recursive=False))
        if i == 0:
            self._log_map(i, time_s, 0)

    # -- per decision ----------------------------------------------------------------------------
    def decision(self, record: dict[str, Any]) -> None:
        """Log one decision record (the loop's ``on_decision``); records arrive after their leg."""
        step = int(record["step"])
        k = int(record.get("trajectory_index", self._senses - 1))
        self._at(k, float(record["time_s"]), step)
        rec = self.rec
        cands = record.get("candidates") or []
        if cands:
            rec.log(CANDIDATES, rr.Points3D(
                [c["xyz"] for c in cands], radii=0.15,
                colors=[KIND_COLOURS.get(c["kind"], (200, 200, 200)) for c in cands],
                labels=[_candidate_label(c) for c in cands], show_labels=True))
        new = [c for c in cands if c.get("new")]
        rec.log(NEW_CANDIDATES, rr.Points3D([c["xyz"] for c in new], radii=0.3, colors=[NEW_COLOUR])
                if new else rr.Clear(recursive=False))
        chosen = record.get("chosen") or {}
        if chosen.get("xyz") is not None:
            rec.log(CHOSEN, rr.Points3D([chosen["xyz"]], radii=0.35, colors=[CHOSEN_COLOUR],
                                        labels=[f"chosen {record.get('choice')}"], show_labels=True))
        rec.log(REASONING, rr.TextDocument(decision_markdown(record), media_type=rr.MediaType.MARKDOWN))
        level = rr.TextLogLevel.WARN if record.get("fallback_reason") else rr.TextLogLevel.INFO
        rec.log(DECISION_LOG, rr.TextLog(f"decision {step}: point {record.get('choice')} — "
                                         f"{_one_line(record.get('justification'))}", level=level))
        obs = self._observations.get(k)
        if obs is not None and step % self.describe_every == 0:
            self._log_cameras(obs)
        self._decisions = step + 1
        # What the next decision will see: the map as it stands after this leg.
        self._log_map(self._senses - 1, self._last_time, self._decisions)
        last = self._senses - 1
        self._observations = {last: self._observations[last]} if last in self._observations else {}

    def _log_cameras(self, obs: Observation) -> None:
        for name, frame in obs.cameras.items():
            base = f"{CAMERAS}/{name}"
            c2w = np.asarray(frame.camera_to_world, dtype=float)
            fx, fy, cx, cy = frame.intrinsics
            h, w = frame.shape
            self.rec.log(base, rr.Transform3D(translation=c2w[:3, 3], mat3x3=c2w[:3, :3]))
            self.rec.log(base, rr.Pinhole(focal_length=[fx, fy], principal_point=[cx, cy], width=w, height=h,
                                          camera_xyz=rr.ViewCoordinates.RDF, image_plane_distance=0.6))
            if frame.rgb is not None:
                self.rec.log(f"{base}/rgb", rr.Image(np.asarray(frame.rgb, dtype=np.uint8)))
            if frame.depth is not None:
                depth = np.asarray(frame.depth, dtype=np.float32)
                self.rec.log(f"{base}/depth", rr.DepthImage(np.where(np.isfinite(depth), depth, 0.0), meter=1.0))

    def _log_map(self, sense: int, time_s: float, decision: int) -> None:
        self._at(sense, time_s, decision)
        if self._pending_keys:
            keys = np.concatenate([self._voxel_keys, *self._pending_keys])
            pts = np.concatenate([self._voxel_points, *self._pending_points])
            self._voxel_keys, first = np.unique(keys, return_index=True)
            self._voxel_points = pts[first]
            self._pending_keys, self._pending_points = [], []
        mapper = self.p.mapper
        if len(self._voxel_points):
            occupied = np.asarray(mapper.query(self._voxel_points.astype(float))) == 1
            centres = (_unpack(self._voxel_keys[occupied]) + 0.5) * VOXEL_M
            z = centres[:, 2] if len(centres) else np.zeros(0)
            self.rec.log(OCCUPIED_VOXELS, rr.Points3D(centres, radii=VOXEL_M / 2, colors=_height_colours(z)))
        grid = mapper.traversability()
        cells = np.asarray(grid.cells)
        known_rows = np.flatnonzero(((cells == FREE) | (cells == OCCUPIED)).any(axis=1))
        known_cols = np.flatnonzero(((cells == FREE) | (cells == OCCUPIED)).any(axis=0))
        if len(known_rows) and len(known_cols):
            r0, r1, c0, c1 = known_rows[0], known_rows[-1] + 1, known_cols[0], known_cols[-1] + 1
            cells = cells[r0:r1, c0:c1]
            tex = np.empty(cells.shape + (3,), dtype=np.uint8)
            tex[:] = GRID_UNKNOWN
            for value, rgb in GRID_COLOURS.items():
                tex[cells == value] = rgb
            x0, y0 = grid.origin[0] + c0 * grid.resolution, grid.origin[1] + r0 * grid.resolution
            x1, y1 = x0 + cells.shape[1] * grid.resolution, y0 + cells.shape[0] * grid.resolution
            z = 0.02
            self.rec.log(TRAVERSABILITY, rr.Mesh3D(
                vertex_positions=[[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]],
                triangle_indices=[[0, 1, 2], [0, 2, 3]],
                vertex_texcoords=[[0, 0], [1, 0], [1, 1], [0, 1]], albedo_texture=tex))

    # -- end -------------------------------------------------------------------------------------
    def close(self, result: dict[str, Any] | None = None, trajectory: np.ndarray | None = None) -> None:
        """Log the episode's outcome (and the final, unsensed pose of a success) and finish the file."""
        if self._closed:
            return
        self._closed = True
        if result is not None:
            self._at(max(0, self._senses - 1), float(result.get("sim_time_s") or self._last_time), self._decisions)
            if trajectory is not None and len(trajectory) > len(self._trajectory) >= 1:
                full = np.asarray(trajectory, dtype=float) + [0.0, 0.0, 0.05]
                self.rec.log(TRAJECTORY, rr.LineStrips3D([full], colors=[(230, 60, 40)], radii=0.04))
            status = "SUCCESS" if result.get("success") else f"FAILED ({result.get('failure_cause')})"
            self.rec.log(RESULT, rr.TextDocument(
                f"## {result.get('task')} — {status}\n\npath {result.get('path_length_m', 0):.1f} m, "
                f"SPL {result.get('spl', 0):.2f}, sim time {result.get('sim_time_s', 0):.0f} s, "
                f"{result.get('decisions')} decisions", media_type=rr.MediaType.MARKDOWN))
        self.rec.flush()
        self.rec.disconnect()


def decision_markdown(record: dict[str, Any]) -> str:
    """The text entry of one decision: the model's reasoning and what it was given."""
    chosen = record.get("chosen") or {}
    what = chosen.get("kind", "?") + (", new" if chosen.get("new") else "")
    if chosen.get("label"):
        what += f", {chosen['label']}"
    xyz = ", ".join(f"{v:.1f}" for v in chosen.get("xyz") or [])
    parts = [f"## Decision {record.get('step')} at {float(record.get('time_s', 0.0)):.1f} s",
             f"**Chose point {record.get('choice')}** ({what}) at ({xyz}).",
             "### Justification", record.get("justification") or "(none)"]
    if record.get("environment"):
        parts += ["### Environment", record["environment"]]
    if record.get("description"):
        parts += ["### Scene description", record["description"]]
    fallbacks = [(k, record.get(k)) for k in ("fallback_reason", "description_fallback", "labels_fallback")]
    if any(v for _, v in fallbacks):
        parts += ["### Fallback"] + [f"- {k}: {v}" for k, v in fallbacks if v]
    if record.get("interrupt"):
        parts += ["### Interrupt", record["interrupt"]]
    memory = record.get("memory") or []
    parts += ["### Memory window"] + ([f"{i + 1}. step {m.get('step')}, {float(m.get('time_s', 0)):.0f} s: "
                                        f"{m.get('summary')}" for i, m in enumerate(memory)] or ["(empty)"])
    if record.get("labels"):
        parts += ["### Detector labels", ", ".join(record["labels"])]
    return "\n\n".join(parts)


def _blueprint(cameras: list[str], lo: np.ndarray, hi: np.ndarray) -> Any:
    """3D view framing the scene (``lo``..``hi``) from the south, above; the cameras' RGB, the
    decision's text and the decision log beside it; the time panel on the decision timeline."""
    side: list[Any] = []
    if cameras:
        side.append(rrb.Horizontal(*[rrb.Spatial2DView(origin=f"{CAMERAS}/{c}", name=c,
                                                       contents=["+ $origin/**", "- $origin/depth"])
                                     for c in cameras]))
    centre = (np.asarray(lo, dtype=float) + np.asarray(hi, dtype=float)) / 2
    span = float(max(np.ptp([lo[0], hi[0]]), np.ptp([lo[1], hi[1]]), 5.0))
    eye = rrb.EyeControls3D(position=centre + [0.0, -0.75 * span, 0.8 * span], look_target=centre,
                            eye_up=[0.0, 0.0, 1.0])
    side += [rrb.TextDocumentView(origin=REASONING, name="decision"),
             rrb.TextLogView(origin=DECISION_LOG, name="decisions")]
    return rrb.Blueprint(
        rrb.Horizontal(rrb.Spatial3DView(origin="world", name="map, candidates, tracks", eye_controls=eye),
                       rrb.Vertical(*side, row_shares=[1, 2, 1][: len(side)]), column_shares=[3, 2]),
        rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"), rrb.TimePanel(timeline=DECISION))


def _candidate_label(c: dict[str, Any]) -> str:
    label = str(c["number"])
    if c.get("new"):
        label += " new"
    if c.get("label"):
        label += f" {c['label']}"
    return label


def _one_line(text: Any, limit: int = 160) -> str:
    s = " ".join(str(text or "").split())
    return s if len(s) <= limit else s[: limit - 1] + "…"


_OFFSET = 1 << 20  # voxel keys: 21 bits per axis, ±100 km at 0.2 m


def _voxel_keys(points: np.ndarray) -> np.ndarray:
    idx = np.floor(np.asarray(points, dtype=float) / VOXEL_M).astype(np.int64) + _OFFSET
    return (idx[:, 0] << 42) | (idx[:, 1] << 21) | idx[:, 2]


def _unpack(keys: np.ndarray) -> np.ndarray:
    mask = (1 << 21) - 1
    return np.stack([(keys >> 42) & mask, (keys >> 21) & mask, keys & mask], axis=1).astype(float) - _OFFSET


def _height_colours(z: np.ndarray) -> np.ndarray:
    t = np.clip(np.asarray(z, dtype=float) / 2.5, 0.0, 1.0)
    return np.stack([60 + 140 * t, 90 + 60 * (1 - t), 200 - 120 * t], axis=1).astype(np.uint8)


def _confidence_colour(c: float) -> tuple[int, int, int]:
    c = min(1.0, max(0.0, float(c)))
    return (int(255 * (1 - c)), int(60 + 180 * c), 60)


