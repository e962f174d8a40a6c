"""Speed of the built-in simulator at its default resolutions.

Prints ms per lidar scan, ms per 3-camera frame, ms per full observation, and the real-time factor
(simulated seconds per wall-clock second) of an episode-like sequence: drive 1 m chunks along a
ground-truth path, observing (lidar + cameras) after every chunk, as the loop does with
``loop.sense_every_m = 1``.

    python benchmarks/bench_sim.py [--task fe1] [--repeat 30]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from cogexplore.plugins.env.sim import SimEnvironment, load_task_file
from cogexplore.plugins.env.sim.sensors import render_camera, scan_lidar

REPO = Path(__file__).resolve().parents[1]


def timed(fn, repeat: int) -> float:
    fn()  # warm up
    t0 = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - t0) / repeat * 1000.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="fe1")
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()

    env = SimEnvironment()
    task = load_task_file(REPO / "conf" / "task" / f"{args.task}.yaml")
    t0 = time.perf_counter()
    obs = env.reset(task)
    reset_ms = (time.perf_counter() - t0) * 1000.0
    world, pose = env.world, obs.pose
    c = env.config
    lidar_ms = timed(lambda: scan_lidar(world, pose, env.lidar_model, None), args.repeat)
    cams_ms = timed(lambda: [render_camera(world, pose, m) for m in env.camera_models], args.repeat)
    obs_ms = timed(env.observe, args.repeat)

    # Episode-like sequence: follow the ground-truth path to the target in 1 m chunks, observing after
    # each, then come back the same way (to get a longer run).
    gt = env.ground_truth()
    path = gt.shortest_path(obs.pose.xyz)
    legs = [path, path[::-1]]
    sim0 = env.time_s
    wall0 = time.perf_counter()
    moves = 0
    metres = 0.0
    for leg in legs:
        remaining = leg
        while True:
            res = env.move_along(remaining, 1.0)
            moves += 1
            metres += res.distance_m
            if res.reached_end or res.blocked or res.distance_m == 0.0:
                break
            # Continue from the current pose along the rest of the leg.
            p = res.observation.pose.xy
            seg = np.linalg.norm(np.diff(remaining[:, :2], axis=0), axis=1)
            cum = np.concatenate([[0.0], np.cumsum(seg)])
            k = int(np.searchsorted(cum, res.distance_m + 1e-9))
            remaining = np.vstack([[p[0], p[1], 0.0], remaining[k:]])
    wall = time.perf_counter() - wall0
    sim = env.time_s - sim0

    print(f"scene {world.scene.name} task {task.name}: lidar {c.lidar.beams}x{int(360 / c.lidar.azimuth_resolution_deg)}"
          f" rays, cameras 3 x {c.cameras.width}x{c.cameras.height}")
    print(f"reset (cached world? {'yes' if reset_ms < 300 else 'no'}): {reset_ms:8.1f} ms")
    print(f"lidar scan:                 {lidar_ms:8.2f} ms")
    print(f"3-camera frame:             {cams_ms:8.2f} ms")
    print(f"full observation:           {obs_ms:8.2f} ms")
    print(f"episode-like run: {moves} moves, {metres:.1f} m, {sim:.1f} sim s in {wall:.2f} wall s "
          f"-> real-time factor {sim / wall:.1f}x")
    env.config.cameras_enabled = False
    wall0, sim0 = time.perf_counter(), env.time_s
    for _ in range(10):
        env.move_along(np.array([[*env.pose.xy, 0.0], [*path[1][:2], 0.0]]), 1.0)
        env.move_along(np.array([[*env.pose.xy, 0.0], [*path[0][:2], 0.0]]), 1.0)
    wall = time.perf_counter() - wall0
    print(f"lidar-only moves: real-time factor {(env.time_s - sim0) / wall:.1f}x")


if __name__ == "__main__":
    main()
