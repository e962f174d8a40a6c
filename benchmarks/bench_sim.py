"""Speed of the built-in simulator at its default resolutions, as an episode uses it.

Drives an episode-like sequence (1 m chunks along the ground-truth path to the target and back,
as the loop does with ``loop.sense_every_m = 1``) and times, per observation, side by side in one
run:

* the lidar scan;
* the three cameras (``render_cameras``) read in full: depth, instance and region ids of every
  frame (what a decision's describer reads, and what every observation cost before frames were
  rendered lazily);
* the cameras as the simulated detector reads them after every chunk: with the fast path
  (``SimCameraFrame.visible_instances`` casts only the rays around the requested objects) and with
  it forced off (the whole frames rendered) — the two must give identical detections;
* the whole observation + detection, and the real-time factor of the run.

    python benchmarks/bench_sim.py [--task fe2] [--repeat 3] [--threads 1]

Prints ``RESULT`` lines (``benchmarks/resultline.py``) for ``benchmarks/run_all.py``: the fast
path's speed-up over the full render (targets) and that it detects exactly the same (target).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import registry
from cogexplore.core.types import Observation, Pose
from cogexplore.plugins.detector.sim import SimDetector
from cogexplore.plugins.env.sim import SimEnvironment, load_task_file, sensors, world as sim_world
from cogexplore.plugins.env.sim.sensors import render_cameras, scan_lidar
from resultline import emit

REPO = Path(__file__).resolve().parents[1]


def episode_poses(env: SimEnvironment, start: Pose) -> list[Pose]:
    """Poses after every 1 m chunk along the shortest path to the target and back."""
    path = env.ground_truth().shortest_path(start.xyz)
    poses = []
    for leg in (path, path[::-1]):
        env.pose = Pose(float(leg[0][0]), float(leg[0][1]), 0.0, start.yaw)
        remaining = leg
        while True:
            res = env.move_along(remaining, 1.0)
            poses.append(res.observation.pose)
            if res.reached_end or res.blocked or res.distance_m == 0.0:
                break
            p = res.observation.pose.xy
            seg = np.linalg.norm(np.diff(remaining[:, :2], axis=0), axis=1)
            cum = np.concatenate([[0.0], np.cumsum(seg)])
            k = int(np.searchsorted(cum, res.distance_m + 1e-9))
            remaining = np.vstack([[p[0], p[1], 0.0], remaining[k:]])
    return poses


def per_pose_ms(fn, poses: list[Pose], repeat: int) -> float:
    """Median over ``repeat`` passes of the mean ms per pose of ``fn(pose)``."""
    fn(poses[0])  # warm up
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for p in poses:
            fn(p)
        runs.append((time.perf_counter() - t0) / len(poses) * 1000.0)
    return statistics.median(runs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="fe2")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1,
                    help="ray-casting threads (default 1, as in a benchmarks/bench_protocol.py worker; 0 = all cores)")
    args = ap.parse_args()
    sim_world.RAYCAST_THREADS = args.threads

    env = SimEnvironment()
    task = load_task_file(REPO / "conf" / "task" / f"{args.task}.yaml")
    t0 = time.perf_counter()
    obs = env.reset(task)
    reset_ms = (time.perf_counter() - t0) * 1000.0
    world, models, c = env.world, env.camera_models, env.config
    poses = episode_poses(env, obs.pose)
    labels = list(task.labels) or [task.target]
    detector_cfg = registry.make_config("detector", "sim", {})

    def lidar(pose: Pose) -> None:
        scan_lidar(world, pose, env.lidar_model, None)

    def cameras_read_in_full(pose: Pose) -> None:
        for f in render_cameras(world, pose, models):
            f.depth, f.instance_ids, f.region_ids  # noqa: B018 - reading renders

    def observe_and_detect(partial: bool):
        detector = SimDetector(detector_cfg, PluginContext(seed=0))
        out = []

        def run(pose: Pose) -> None:
            sensors.PARTIAL_RENDERS = partial
            env.pose = pose
            out.append(detector.detect(env.observe(), labels))

        return run, out

    def cameras_for_detector(partial: bool):
        detector = SimDetector(detector_cfg, PluginContext(seed=0))

        def run(pose: Pose) -> None:
            sensors.PARTIAL_RENDERS = partial
            frames = render_cameras(world, pose, models)
            detector.detect(Observation(0.0, pose, None, {f.name: f for f in frames}), labels)

        return run

    lidar_ms = per_pose_ms(lidar, poses, args.repeat)
    full_read_ms = per_pose_ms(cameras_read_in_full, poses, args.repeat)
    det_full_ms = per_pose_ms(cameras_for_detector(False), poses, args.repeat)
    det_fast_ms = per_pose_ms(cameras_for_detector(True), poses, args.repeat)
    run_full, out_full = observe_and_detect(False)
    run_fast, out_fast = observe_and_detect(True)
    obs_full_ms = per_pose_ms(run_full, poses, args.repeat)
    obs_fast_ms = per_pose_ms(run_fast, poses, args.repeat)
    sensors.PARTIAL_RENDERS = True
    n = len(poses)
    same = all(
        [(d.label, d.confidence, d.box, d.mask.tobytes(), None if d.xyz is None else d.xyz.tobytes()) for d in a]
        == [(d.label, d.confidence, d.box, d.mask.tobytes(), None if d.xyz is None else d.xyz.tobytes()) for d in b]
        for a, b in zip(out_full[:n], out_fast[:n]))
    sim_s = n / c.robot.max_speed_mps  # about 1 m per observation

    print(f"scene {world.scene.name} task {task.name}: lidar {c.lidar.beams}x{int(360 / c.lidar.azimuth_resolution_deg)}"
          f" rays, cameras 3 x {c.cameras.width}x{c.cameras.height}; {n} observations along the path and back;"
          f" ray-casting threads {args.threads or 'all'}; detector labels {labels}")
    print(f"reset (cached world? {'yes' if reset_ms < 300 else 'no'}): {reset_ms:8.1f} ms")
    print(f"{'per observation, ms':44s} {'full render':>12s} {'fast path':>10s} {'ratio':>7s}")
    print(f"{'lidar scan':44s} {lidar_ms:12.2f} {lidar_ms:10.2f}")
    print(f"{'3 cameras, every array read (a decision)':44s} {full_read_ms:12.2f} {'-':>10s}")
    print(f"{'3 cameras + sim detector (every metre)':44s} {det_full_ms:12.2f} {det_fast_ms:10.2f} "
          f"{det_full_ms / det_fast_ms:6.1f}x")
    print(f"{'observe() + sim detector':44s} {obs_full_ms:12.2f} {obs_fast_ms:10.2f} {obs_full_ms / obs_fast_ms:6.1f}x")
    print(f"{'real-time factor (1 m/s, sense every 1 m)':44s} {sim_s / (obs_full_ms * n / 1000):11.0f}x "
          f"{sim_s / (obs_fast_ms * n / 1000):9.0f}x")
    print(f"identical detections, fast vs full: {'yes' if same else 'NO'} "
          f"({sum(len(o) for o in out_fast[:n])} detections)")
    emit("sim_fast_path_identical_detections", 1.0 if same else 0.0, "==", 1)
    emit("sim_detector_fast_vs_full_speedup", det_full_ms / det_fast_ms, ">=", 4)
    emit("sim_observe_fast_vs_full_speedup", obs_full_ms / obs_fast_ms, ">=", 2)
    emit("sim_observe_ms", obs_fast_ms)
    emit("sim_lidar_ms", lidar_ms)
    emit("sim_rtf", sim_s / (obs_fast_ms * n / 1000))


if __name__ == "__main__":
    main()
