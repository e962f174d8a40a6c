"""Mapping and candidate-generation benchmark (issue 4).

1. Integration throughput of ``mapper=voxel`` and ``mapper=octomap`` on identical scans
   (16 beams × 900 azimuths, an office floor, indoor ranges), their ratio, and how well the two
   maps agree over the observed region.
2. One decision's on-board work at Office-2 scale after a long exploration (map mostly known):
   integrate one scan, refresh the traversability view, generate candidates, plan a path to one,
   once with each generator on the same decisions: ``candidates=lattice`` (the tile lattice, which
   ``decision_onboard_ms`` has always timed) and ``candidates=gbplanner`` (GBPlanner's random
   graphs with the simulator's lidar for the frontier gains, ``decision_onboard_gbplanner_ms``).
   ``benchmarks/bench_candidates.py`` compares the generators (and VEFEP) in more detail.

Run: ``python benchmarks/bench_mapping.py [--quick] [--numpy]`` (``--numpy``: without the numba kernel).

Prints ``RESULT`` lines (``benchmarks/resultline.py``) for ``benchmarks/run_all.py``: voxel vs
OctoMap and compiled vs numpy scan update, each timed side by side on the same scans (targets),
and how well the maps agree (targets: the two voxel paths bit for bit, OctoMap nearly).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from cogexplore.core.grid import FREE
from cogexplore.core.planning import plan_path, shortest_path_tree
from cogexplore.core.types import ObjectPoint, Pose
from cogexplore.core.volumetric import LidarGainConfig
from cogexplore.plugins.candidates.gbplanner import GBPlannerCandidates, GBPlannerConfig
from cogexplore.plugins.candidates.lattice import LatticeCandidates
from cogexplore.plugins.mapper import synthetic
from cogexplore.plugins.mapper.voxel import VoxelMapper, _scan_kernel
from resultline import emit

OFFSET = np.array([0.037, 0.021, 0.013] * 2)  # keep surfaces off voxel boundaries
LIDAR_Z = 0.5
# The simulator's lidar (conf/env/sim.yaml), which candidates=gbplanner reads from env.lidar in a run.
SIM_LIDAR = dict(max_range_m=30.0, fov_down_deg=15.0, fov_up_deg=15.0, height_m=0.75)


def exploration_poses(
    width: float, depth: float, room_width: float, corridor: float, step: float
) -> list[np.ndarray]:
    """A tour: along the corridor, then into every room (two stops each)."""
    y_lo = (depth - corridor) / 2.0
    yc = y_lo + corridor / 2.0
    poses = [np.array([x, yc]) for x in np.arange(1.5, width - 1.0, step)]
    for x0 in np.arange(0.0, width - room_width + 1e-6, room_width):
        xc = x0 + room_width / 2.0
        for y in (y_lo - 1.2, y_lo / 2.0, depth - (depth - y_lo - corridor) / 2.0, y_lo + corridor + 1.2):
            poses.append(np.array([xc, y]))
    return poses


def make_scans(world: np.ndarray, poses: list[np.ndarray], max_range: float, seed: int = 0):
    rng = np.random.default_rng(seed)
    return [
        synthetic.scan(
            world, np.array([p[0], p[1], LIDAR_Z]) + OFFSET[:3], max_range=max_range, noise_m=0.01, rng=rng
        )
        for p in poses
    ]


def throughput(scans, quick: bool) -> None:
    print("== 1. integration throughput (identical scans, 0.1 m voxels) ==")
    rays = sum(s.ranges.size for s in scans)
    finite = np.concatenate([s.ranges[np.isfinite(s.ranges)] for s in scans])
    print(
        f"scans: {len(scans)} × {scans[0].shape[0]} beams × {scans[0].shape[1]} azimuths = {rays} rays; "
        f"returns {finite.size / rays:.1%}, median range {np.median(finite):.1f} m"
    )
    results = {}

    class NumpyVoxelMapper(VoxelMapper):
        use_kernel = False

    mappers = {"voxel": VoxelMapper}
    if VoxelMapper.use_kernel:  # not with --numpy: both would be the numpy path
        mappers["voxel_numpy"] = NumpyVoxelMapper
    try:
        from cogexplore.plugins.mapper.octomap import OctoMapMapper

        mappers["octomap"] = OctoMapMapper
    except Exception as e:  # pragma: no cover - reported, not fatal
        print(f"octomap unavailable: {e}")
    built = {}
    for name, cls in mappers.items():
        cls().integrate(scans[0])  # warm-up: numba compiles (or loads its cache) on the first scan
        best = float("inf")
        for _ in range(1 if quick else 2):
            m = cls()
            t0 = time.perf_counter()
            for s in scans:
                m.integrate(s)
            best = min(best, time.perf_counter() - t0)
        built[name] = m
        results[name] = rays / best
        print(f"{name:11s}: {best * 1e3 / len(scans):7.1f} ms/scan  {results[name] / 1e3:8.0f} k points/s")
    emit("voxel_points_per_s", results["voxel"])
    if "voxel_numpy" in results:
        same = np.array_equal(built["voxel"]._L, built["voxel_numpy"]._L) and np.array_equal(
            built["voxel"].traversability().cells, built["voxel_numpy"].traversability().cells)
        print(f"ratio compiled/numpy scan update: {results['voxel'] / results['voxel_numpy']:.1f}×, "
              f"identical maps: {'yes' if same else 'NO'}")
        emit("voxel_compiled_vs_numpy_speedup", results["voxel"] / results["voxel_numpy"], ">=", 1.2)
        emit("voxel_compiled_numpy_identical", 1.0 if same else 0.0, "==", 1)
    if "octomap" in results:
        print(f"ratio voxel/octomap: {results['voxel'] / results['octomap']:.1f}× (target ≥ 5×)")
        emit("voxel_vs_octomap_speedup", results["voxel"] / results["octomap"], ">=", 5)
        a, b = built["voxel"], built["octomap"]
        ga = a.traversability()
        rng = np.random.default_rng(0)
        x0, y0 = ga.origin
        x1, y1 = x0 + ga.shape[1] * ga.resolution, y0 + ga.shape[0] * ga.resolution
        pts = np.column_stack(
            [rng.uniform(x0, x1, 400_000), rng.uniform(y0, y1, 400_000), rng.uniform(-0.3, 3.0, 400_000)]
        )
        qa, qb = a.query(pts), b.query(pts)
        obs = (qa >= 0) | (qb >= 0)
        print(
            f"3D agreement over the observed region: {(qa[obs] == qb[obs]).mean():.4f} "
            f"({obs.sum()} of 400000 random voxels observed)"
        )
        gb = b.traversability()
        print(f"2D traversability agreement: {(ga.cells == gb.cells).mean():.4f}")
        emit("voxel_octomap_agreement_3d", float((qa[obs] == qb[obs]).mean()), ">=", 0.99)
        emit("voxel_octomap_agreement_2d", float((ga.cells == gb.cells).mean()), ">=", 0.99)


def decision_timing(world: np.ndarray, scans, probe_scans, quick: bool) -> None:
    print("== 2. one decision at Office-2 scale, map mostly known ==")
    mapper = VoxelMapper()
    for s in scans:
        mapper.integrate(s)
    grid = mapper.traversability()
    free_m2 = (grid.cells == FREE).sum() * grid.resolution**2
    print(
        f"map: {grid.shape[1]} × {grid.shape[0]} cells at {grid.resolution} m, free floor {free_m2:.0f} m², "
        f"after {len(scans)} scans"
    )
    gens = {
        "lattice": LatticeCandidates(),
        "gbplanner": GBPlannerCandidates(GBPlannerConfig(lidar=LidarGainConfig(**SIM_LIDAR))),
    }
    rng = np.random.default_rng(1)
    t_int, t_trav, t_search = [], [], []
    t_gen, t_plan, t_tot, n_cands = ({k: [] for k in gens} for _ in range(4))
    for i, s in enumerate(probe_scans):
        pose = Pose(float(s.origin[0]), float(s.origin[1]))
        obj = [ObjectPoint(1, "chair", np.array([pose.x + 3.0, pose.y + 1.0, 0.5]), 0.7)]
        t0 = time.perf_counter()
        mapper.integrate(s)
        t1 = time.perf_counter()
        g = mapper.traversability()
        t2 = time.perf_counter()
        shortest_path_tree(g, pose.xy)  # the search generate() would start with (cached per grid)
        t_s = time.perf_counter()
        pick = int(rng.integers(1 << 30))
        for name, gen in gens.items():  # the same map, pose and objects for both
            t3 = time.perf_counter()
            cands = gen.generate(pose, mapper, obj)
            t4 = time.perf_counter()
            if cands:
                plan_path(g, pose.xy, np.asarray(cands[pick % len(cands)].xyz[:2]))
            t5 = time.perf_counter()
            if i == 0:
                continue  # warm-up
            t_gen[name].append(t4 - t3), t_plan[name].append(t5 - t4), n_cands[name].append(len(cands))
            t_tot[name].append((t_s - t0) + (t5 - t3))
        if i:
            t_int.append(t1 - t0), t_trav.append(t2 - t1), t_search.append(t_s - t2)
    med = lambda v: statistics.median(v) * 1e3  # noqa: E731
    print(f"decisions: {len(t_int)}")
    print(f"median ms  integrate {med(t_int):.1f} | traversability {med(t_trav):.1f} | search {med(t_search):.1f}")
    for name in gens:
        print(
            f"  candidates={name:9s} {statistics.median(n_cands[name]):3.0f} candidates | generate "
            f"{med(t_gen[name]):.1f} | plan {med(t_plan[name]):.1f} | total {med(t_tot[name]):.1f} "
            f"(without the scan integration {med([a - b for a, b in zip(t_tot[name], t_int)]):.1f})"
        )
    emit("decision_onboard_ms", med(t_tot["lattice"]))  # candidates=lattice, as this figure always was
    emit("decision_onboard_gbplanner_ms", med(t_tot["gbplanner"]))
    print(f"scan update: {'compiled (numba)' if mapper.use_kernel and _scan_kernel() else 'numpy'}")
    print("(search = the shortest-path tree from the robot, shared by the candidates and the plan)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer scans (smoke run)")
    ap.add_argument("--numpy", action="store_true", help="force the numpy scan update (no numba kernel)")
    args = ap.parse_args()
    if args.numpy:
        VoxelMapper.use_kernel = False
    width, depth, room, corridor = 60.0, 34.0, 6.5, 3.0
    world = synthetic.office_world(width, depth, room, corridor) + OFFSET
    poses = exploration_poses(width, depth, room, corridor, step=2.0 if not args.quick else 6.0)
    t0 = time.perf_counter()
    scans = make_scans(world, poses, max_range=30.0)
    rng = np.random.default_rng(5)
    probe = [poses[i] + rng.normal(0, 0.3, 2) for i in rng.integers(0, len(poses), 8 if args.quick else 25)]
    probe_scans = make_scans(world, probe, max_range=30.0, seed=1)
    print(f"(simulated {len(scans) + len(probe_scans)} scans in {time.perf_counter() - t0:.1f} s)")
    throughput(scans[: 10 if args.quick else 40], args.quick)
    decision_timing(world, scans, probe_scans, args.quick)


if __name__ == "__main__":
    main()
