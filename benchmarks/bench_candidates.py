"""Per-decision cost of the candidate generators at Office-2 scale, side by side in one run.

The same synthetic 60 × 34 m office as ``bench_mapping.py`` (rooms off a corridor), mapped by the
voxel mapper from a tour of scans; then, at the same probe poses and on the same map, one
``generate`` of ``candidates=lattice`` (the tile lattice), ``candidates=gbplanner`` (GBPlanner's
random local graph + global graph + frontier gains; the list an LLM sees) and
``candidates=gbplanner`` with ``full_graph`` (what VEFEP asks for), plus one VEFEP decision on that
full graph. Figures: median milliseconds per decision and, measured in the same run, the ratios
``candidates_gbplanner_vs_lattice_cost`` (gbplanner's generate / the lattice's) and
``vefep_decision_vs_lattice_cost`` (a VEFEP decision, i.e. the full-graph generate plus VEFEP's
select, / the lattice's generate). Reported without a target (issue 14 aims at ~3x).

    python benchmarks/bench_candidates.py [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from bench_mapping import OFFSET, SIM_LIDAR, exploration_poses, make_scans
from resultline import emit

from cogexplore.core.interfaces import SelectionContext
from cogexplore.core.types import Pose, Task
from cogexplore.core.volumetric import LidarGainConfig
from cogexplore.plugins.candidates.gbplanner import GBPlannerCandidates, GBPlannerConfig
from cogexplore.plugins.candidates.lattice import LatticeCandidates
from cogexplore.plugins.mapper import synthetic
from cogexplore.plugins.mapper.voxel import VoxelMapper
from cogexplore.plugins.selector.vefep import VEFEPConfig, VEFEPSelector



def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer scans and probes (smoke run)")
    args = ap.parse_args()
    width, depth, room, corridor = 60.0, 34.0, 6.5, 3.0
    world = synthetic.office_world(width, depth, room, corridor) + OFFSET
    poses = exploration_poses(width, depth, room, corridor, step=2.0 if not args.quick else 6.0)
    scans = make_scans(world, poses, max_range=30.0)
    rng = np.random.default_rng(5)
    probes = [poses[i] + rng.normal(0, 0.3, 2) for i in rng.integers(0, len(poses), 4 if args.quick else 12)]
    mapper = VoxelMapper()
    for s in scans[: len(scans) * 2 // 3]:  # mostly, not fully, explored: frontiers remain
        mapper.integrate(s)
    grid = mapper.traversability()
    print(f"map: {grid.shape[1]} × {grid.shape[0]} cells at {grid.resolution} m after {len(scans) * 2 // 3} scans")

    gens = {
        "lattice": LatticeCandidates(),
        "gbplanner": GBPlannerCandidates(GBPlannerConfig(lidar=LidarGainConfig(**SIM_LIDAR))),
        "gbplanner_full": GBPlannerCandidates(GBPlannerConfig(lidar=LidarGainConfig(**SIM_LIDAR), full_graph=True)),
    }
    vefep = VEFEPSelector(VEFEPConfig(lidar=LidarGainConfig(**SIM_LIDAR)))
    task = Task(name="bench", query="find it", target="fire extinguisher", scene="synthetic")
    times: dict[str, list[float]] = {k: [] for k in [*gens, "vefep_select"]}
    sizes: dict[str, list[int]] = {k: [] for k in gens}
    for k, p in enumerate(probes):
        pose = Pose(float(p[0]), float(p[1]))
        for name, gen in gens.items():
            t0 = time.perf_counter()
            cands = gen.generate(pose, mapper, [])
            times[name].append(time.perf_counter() - t0)
            sizes[name].append(len(cands))
        ctx = SelectionContext(task, k, 0.0, pose, cands, [], [task.target], None, [], None, mapper,
                               np.array([[pose.x, pose.y, 0.0]]))
        t0 = time.perf_counter()
        vefep.select(ctx)
        times["vefep_select"].append(time.perf_counter() - t0)
    med = {k: 1000.0 * statistics.median(v) for k, v in times.items()}
    for name in gens:
        print(f"{name:15s} {med[name]:8.1f} ms per decision, {statistics.median(sizes[name]):.0f} candidates")
    print(f"{'vefep_select':15s} {med['vefep_select']:8.1f} ms per decision (on the full graph)")
    lat = max(med["lattice"], 1e-9)
    print(f"gbplanner generate / lattice: {med['gbplanner'] / lat:.1f}x; VEFEP decision (full-graph generate + "
          f"select) / lattice: {(med['gbplanner_full'] + med['vefep_select']) / lat:.1f}x")
    print(f"local graph: {gens['gbplanner'].local_graph.xy.shape[0]} vertices, "
          f"{gens['gbplanner'].local_graph.edges.shape[0]} edges; global graph: "
          f"{gens['gbplanner'].global_graph.xy.shape[0]} vertices")
    emit("candidates_lattice_ms", med["lattice"])
    emit("candidates_gbplanner_ms", med["gbplanner"])
    emit("candidates_gbplanner_full_ms", med["gbplanner_full"])
    emit("vefep_select_full_graph_ms", med["vefep_select"])
    emit("candidates_gbplanner_vs_lattice_cost", med["gbplanner"] / lat)
    emit("vefep_decision_vs_lattice_cost", (med["gbplanner_full"] + med["vefep_select"]) / lat)


if __name__ == "__main__":
    main()
