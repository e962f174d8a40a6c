"""The simulated detector on lazy simulator frames: asking the frames for the relevant instances
(partial renders) gives exactly the detections and tracks of reading the fully rendered frames."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogexplore.core.grid import FREE
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import registry
from cogexplore.core.types import Pose, Task
from cogexplore.plugins.detector.sim import SimDetector
from cogexplore.plugins.env.sim import SimEnvironment, sensors

# (scene, target, labels): the paper tasks' label lists, plus common classes so that many
# instances (true matches and look-alikes) are relevant.
SCENES = [
    ("office1", "fire extinguisher", ["fire extinguisher", "red bin", "exit sign", "fire alarm", "chair"]),
    ("office2", "coffee table", ["coffee table", "sofa", "armchair", "tv", "office chair", "desk"]),
    ("school", "bookshelf", ["bookshelf", "book", "table", "cabinet", "whiteboard eraser", "whiteboard"]),
    ("procedural:office:3", "microwave", ["microwave", "refrigerator", "printer", "chair", "table"]),
]
NOISE = {
    "exact": ({}, {}),
    "noisy": (
        {"noise": {"depth_std_m": 0.05, "lidar_range_std_m": 0.02, "lidar_dropout": 0.05}},
        {"false_positive_scale": 2.0, "clutter_rate": 0.3, "conf_std": 0.2},
    ),
}


def reference_detect_frame(self, frame, labels):
    """The detector's frame loop as it was before frames answered queries: scan every instance
    id of the fully rendered arrays (the oracle for what the query path must reproduce)."""
    c = self.config
    out = []
    ids = frame.instance_ids
    if ids is not None and frame.instance_labels:
        per_id = np.bincount(np.maximum(ids.reshape(-1), -1) + 1)[1:]
        uniq = np.flatnonzero(per_id)
        for iid, count in zip(uniq.tolist(), per_id[uniq].tolist()):
            if count < c.min_pixels or iid not in frame.instance_labels:
                continue
            cls = frame.instance_labels[iid]
            mask = ids == iid
            d = frame.depth[mask]
            d = d[np.isfinite(d)]
            if d.size == 0 or float(np.median(d)) > c.max_range_m:
                continue
            quality = self.visibility(float(np.median(d)), count)
            best = None
            for label in labels:
                score = self._score(label, cls)
                if score >= c.match_threshold:
                    p, true = c.p_detect_max * quality * score, True
                else:
                    w = self._confusion(label, cls)
                    if w <= 0.0:
                        continue
                    p, true = min(1.0, c.false_positive_scale * w * quality), False
                if self._rng.random() < p:
                    conf = self._confidence(true, quality)
                    if conf >= c.min_confidence and (best is None or conf > best[0]):
                        best = (conf, label)
            if best is not None:
                out.append(self._make(frame, best[1], best[0], mask))
    if c.clutter_rate > 0 and self._rng.random() < c.clutter_rate:
        det = self._clutter(frame, labels)
        if det is not None:
            out.append(det)
    return out


# Named like the detector: its random streams are seeded from the class name.
ReferenceSimDetector = type("SimDetector", (SimDetector,), {"_detect_frame": reference_detect_frame})


def route(env: SimEnvironment, n: int, seed: int) -> list[Pose]:
    """A sequence of poses: along the ground-truth path to the target in 0.5 m steps, then random
    free poses, some of them next to objects."""
    gt = env.ground_truth()
    path = gt.shortest_path(env.task.start.xyz)[:, :2]
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    poses = []
    for s in np.arange(0.0, cum[-1], 0.5)[: n // 2]:
        k = min(int(np.searchsorted(cum, s, side="right")) - 1, len(seg) - 1)
        p = path[k] + (path[k + 1] - path[k]) * (s - cum[k]) / max(seg[k], 1e-9)
        yaw = math.atan2(path[k + 1][1] - path[k][1], path[k + 1][0] - path[k][0])
        poses.append(Pose(float(p[0]), float(p[1]), 0.0, yaw))
    world = env.world
    rng = np.random.default_rng(seed)
    free = world.grid.index_to_world(*np.nonzero((world.grid.cells == FREE) & world.main_component))
    while len(poses) < n:
        if rng.random() < 0.5:
            o = world.objects[int(rng.integers(len(world.objects)))]
            x, y = free[int(np.argmin(np.hypot(free[:, 0] - o.x, free[:, 1] - o.y)))]
        else:
            x, y = free[int(rng.integers(len(free)))]
        poses.append(Pose(float(x), float(y), 0.0, float(rng.uniform(-math.pi, math.pi))))
    return poses


def run(
    scene: str,
    target: str,
    labels: list[str],
    noise: str,
    partial: bool,
    monkeypatch,
    n: int = 40,
    detector: type = SimDetector,
):
    env_params, det_params = NOISE[noise]
    monkeypatch.setattr(sensors, "PARTIAL_RENDERS", partial)
    env = SimEnvironment(registry.make_config("env", "sim", env_params), PluginContext(seed=11))
    first = env.reset(Task(name="t", query=f"find the {target}", target=target, scene=scene))
    det = detector(registry.make_config("detector", "sim", det_params), PluginContext(seed=5))
    out = [det.detect(first, labels)]
    for pose in route(env, n, seed=3):
        env.pose = pose
        out.append(det.detect(env.observe(), labels))
    return out, det.object_points()


def detection_key(d) -> tuple:
    return (
        d.label,
        d.confidence,
        d.camera,
        d.box,
        d.mask.shape,
        d.mask.tobytes(),
        None if d.xyz is None else d.xyz.tobytes(),
    )


@pytest.mark.parametrize("noise", sorted(NOISE))
@pytest.mark.parametrize("scene,target,labels", SCENES, ids=[s[0] for s in SCENES])
def test_fast_path_gives_identical_detections_and_tracks(scene, target, labels, noise, monkeypatch):
    """Fast path vs the forced full render through the same detector, and vs the original
    array-scanning frame loop on fully rendered frames: identical detections and tracks."""
    clutter_draws = []
    clutter = SimDetector._clutter
    monkeypatch.setattr(
        SimDetector, "_clutter", lambda self, *a: clutter_draws.append(1) or clutter(self, *a)
    )
    fast, fast_tracks = run(scene, target, labels, noise, True, monkeypatch)
    n_clutter = len(clutter_draws)
    for partial, detector in ((False, SimDetector), (True, ReferenceSimDetector)):
        full, full_tracks = run(scene, target, labels, noise, partial, monkeypatch, detector=detector)
        assert len(fast) == len(full)
        for step, (a, b) in enumerate(zip(fast, full)):
            assert [detection_key(d) for d in a] == [detection_key(d) for d in b], (
                scene,
                noise,
                step,
                detector,
            )
        assert [
            (t.track_id, t.label, t.xyz.tobytes(), t.confidence, t.observations) for t in fast_tracks
        ] == [(t.track_id, t.label, t.xyz.tobytes(), t.confidence, t.observations) for t in full_tracks]
    # The comparison is not vacuous: objects were detected and fused (and clutter drawn when noisy).
    n_det = sum(len(a) for a in fast)
    assert n_det >= 5 and fast_tracks, (scene, noise, n_det)
    if noise == "noisy":  # clutter was drawn: those frames were rendered in full on the fast path too
        assert n_clutter >= 10


def test_fast_path_renders_a_fraction_of_the_pixels(monkeypatch):
    """Per observation the detector reads a few boxes, not three whole frames; clutter (which needs
    the background) renders the frame it falls on."""
    scene, target, labels = SCENES[0]
    counted = []
    env = SimEnvironment()
    env.reset(Task(name="t", query="q", target=target, scene=scene))
    cast = type(env.world).cast_rays
    monkeypatch.setattr(
        type(env.world),
        "cast_rays",
        lambda self, which, rays: counted.append((which, len(rays))) or cast(self, which, rays),
    )
    for clutter, bound in ((0.0, 0.3), (1.0, 1.3)):
        counted.clear()
        det = SimDetector(
            registry.make_config("detector", "sim", {"clutter_rate": clutter}), PluginContext(seed=1)
        )
        poses = route(env, 20, seed=4)
        for pose in poses:
            env.pose = pose
            det.detect(env.observe(), labels)
        camera_rays = sum(k for which, k in counted if which == "camera")
        every_pixel = len(poses) * 3 * 160 * 120
        assert 0 < camera_rays <= bound * every_pixel, (clutter, camera_rays / every_pixel)
        if clutter == 1.0:
            assert camera_rays >= every_pixel  # every frame needed its background
