"""Perception cost per decision step: simulated detection (+ projection and fusion) and VQA description.

Observations come from the built-in simulator (office1, FE1 start, driving along the ground-truth
shortest path) with its three body cameras, at the default 160×120 and at 320×240 for comparison;
if the simulator plugin cannot be loaded, from the small box-world renderer used by the tests.
Also timed: the VLM describer's image preparation (tiling + PNG/base64 encoding), without a model.
The simulator's frames are rendered in full while observing (RGB stays lazy: the VLM image
preparation shades it), so that detection and description are timed on ready frames; ``benchmarks/bench_sim.py`` times the detector's fast path
on lazy frames.

    python benchmarks/bench_perception.py [--steps 40] [--repeats 3]

Prints ``RESULT`` lines (``benchmarks/resultline.py``) for ``benchmarks/run_all.py``: that the
observations came from the simulator (target), and how the cost of detection + description grows
with 4× the pixels, both resolutions timed in the same run (target: no worse than linear).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np
import yaml

from cogexplore.core.interfaces import PluginContext
from cogexplore.core.registry import registry
from cogexplore.core.types import Observation, Pose, Task
from resultline import emit

REPO = Path(__file__).resolve().parents[1]


def _task() -> Task:
    t = yaml.safe_load((REPO / "conf" / "task" / "fe1.yaml").read_text())
    return Task(
        t["name"],
        t["query"],
        t["target"],
        t["scene"],
        Pose(**t["start"]),
        list(t["labels"]),
        float(t["success_radius_m"]),
    )


def sim_observations(task: Task, steps: int, width: int, height: int) -> tuple[list[Observation], float, str]:
    """Observations along the shortest path; returns them, ms per observation, and the source."""
    try:
        cfg = yaml.safe_load((REPO / "conf" / "env" / "sim.yaml").read_text())
        cfg["cameras"]["width"], cfg["cameras"]["height"] = width, height
        env = registry.build("env", cfg, PluginContext(seed=0))
        obs = env.reset(task)
    except Exception as e:  # the simulator is another helper's plugin: fall back, but say so
        return synthetic_observations(steps, width, height) + (f"box world (env=sim unavailable: {e})",)
    out, t_obs = [obs], 0.0
    gt = env.ground_truth()
    for _ in range(steps - 1):
        path = gt.shortest_path(obs.pose.xyz)
        if path is None:
            break
        t0 = time.perf_counter()
        res = env.move_along(path, 1.0)
        obs = res.observation
        for frame in obs.cameras.values():  # render the lazy frames now, so perception is timed alone
            frame.depth, frame.instance_ids, frame.region_ids  # noqa: B018
        t_obs += time.perf_counter() - t0
        out.append(obs)
        if res.reached_end:
            break
    return out, 1000 * t_obs / max(1, len(out) - 1), f"env=sim scene {task.scene}"


def synthetic_observations(steps: int, width: int, height: int) -> tuple[list[Observation], float]:
    from cogexplore.plugins.detector.synthetic_scene import Box, Region, SyntheticScene

    rng = np.random.default_rng(0)
    labels = ["fire extinguisher", "red bin", "chair", "desk", "plant", "bookshelf"]
    objects = [
        Box((float(x), float(y), 0.4), (0.5, 0.5, 0.8), labels[k % len(labels)])
        for k, (x, y) in enumerate(rng.uniform(-8, 8, size=(30, 2)))
    ]
    walls = [
        Box((0, 9, 1.5), (18, 0.2, 3)),
        Box((0, -9, 1.5), (18, 0.2, 3)),
        Box((9, 0, 1.5), (0.2, 18, 3)),
        Box((-9, 0, 1.5), (0.2, 18, 3)),
    ]
    scene = SyntheticScene(objects, walls, [Region(-9, -9, 0, 9, "office"), Region(0, -9, 9, 9, "hallway")])
    t0 = time.perf_counter()
    obs = [
        scene.observe(Pose(-6 + 0.3 * k, 0.5 * np.sin(k), 0, 0.1 * k), width=width, height=height)
        for k in range(steps)
    ]
    return obs, 1000 * (time.perf_counter() - t0) / steps


def time_steps(observations: list[Observation], task: Task, repeats: int) -> dict[str, list[float]]:
    times: dict[str, list[float]] = {"detect": [], "describe": [], "step": []}
    for r in range(repeats):
        det = registry.build("detector", {"name": "sim"}, PluginContext(seed=r))
        des = registry.build("describer", {"name": "sim_vqa"}, PluginContext(seed=r))
        det.reset()
        des.reset(task)
        for obs in observations:
            t0 = time.perf_counter()
            det.detect(obs, task.labels)
            t1 = time.perf_counter()
            des.describe(obs, task)
            t2 = time.perf_counter()
            times["detect"].append(1000 * (t1 - t0))
            times["describe"].append(1000 * (t2 - t1))
            times["step"].append(1000 * (t2 - t0))
    return times


def time_vlm_images(observations: list[Observation]) -> float:
    from cogexplore.plugins.describer.vlm import VLMDescriber

    class _NoModel:  # image preparation needs no model; the describer only insists one is configured
        family = "default"

    d = VLMDescriber(VLMDescriber.Config(), PluginContext(llm=_NoModel()))
    t0 = time.perf_counter()
    for obs in observations:
        d.image_parts(obs)
    return 1000 * (time.perf_counter() - t0) / len(observations)


def summary(values: list[float]) -> str:
    v = sorted(values)
    p95 = v[min(len(v) - 1, int(0.95 * len(v)))]
    return f"mean {statistics.fmean(v):7.2f}  median {statistics.median(v):7.2f}  p95 {p95:7.2f} ms"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=40, help="observations per resolution")
    parser.add_argument("--repeats", type=int, default=3, help="passes over the observations (fresh plugins)")
    args = parser.parse_args()
    task = _task()
    print(f"task {task.name}: labels {task.labels}; 3 cameras (front, left, right)")
    means, sources = {}, []
    for w, h in [(160, 120), (320, 240)]:
        obs, obs_ms, source = sim_observations(task, args.steps, w, h)
        sources.append(source)
        times = time_steps(obs, task, args.repeats)
        vlm_ms = time_vlm_images(obs)
        means[(w, h)] = statistics.fmean(times["step"])
        print(f"\n{w}x{h}: {len(obs)} observations from {source}, {args.repeats} passes")
        for key in ("detect", "describe", "step"):
            label = "detect+describe" if key == "step" else key
            print(f"  {label:16s} {summary(times[key])}")
        print(f"  {'env observe':16s} mean {obs_ms:7.2f} ms (move + full render, for scale)")
        print(f"  {'vlm images':16s} mean {vlm_ms:7.2f} ms (tile + PNG + base64, no model call)")
        print(f"  perception / observe ratio: {means[(w, h)] / max(obs_ms, 1e-9):.2f}")
    print(f"\nratio 320x240 / 160x120 detect+describe: {means[(320, 240)] / means[(160, 120)]:.2f}")
    emit("perception_ms_160x120", means[(160, 120)])
    emit("perception_ms_320x240", means[(320, 240)])
    emit("perception_on_simulator", float(all(s.startswith("env=sim") for s in sources)), "==", 1)
    emit("perception_320x240_vs_160x120_cost", means[(320, 240)] / means[(160, 120)], "<=", 4)


if __name__ == "__main__":
    main()
