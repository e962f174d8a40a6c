"""Wall time of the paper's protocol for the non-LLM methods on this machine.

    python benchmarks/bench_protocol.py                 # 7 tasks x 15 seeds x 3 methods, 2 workers
    python benchmarks/bench_protocol.py --seeds 2       # a quick look

Runs every episode through the same code path as ``cogexplore`` (composed config → pipeline →
loop) in a pool of worker processes, then prints the wall time, episodes per minute and the
per-task table that ``cogexplore report`` would write. Aim (issue 7): ≤ 10 minutes on 2 cores,
reported with the projection; the checked targets (``RESULT`` lines, ``benchmarks/resultline.py``)
are that every scheduled episode finished and that the workers kept the cores busy (worker CPU
time over workers × wall time, measured in the same run).
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from resultline import emit

TASKS = ["fe1", "fe2", "fe3", "office_chair", "coffee_table", "whiteboard_eraser", "bookshelf"]
METHODS = ["vefep", "frontier_utility", "semantic"]


def _init_worker(threads: int) -> None:
    """Run before a worker imports anything: the pool already keeps every core busy, so each
    worker's numerical libraries (OpenMP, BLAS, torch) get ``threads`` threads instead of one per
    core, which would oversubscribe the machine."""
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(threads)
    from cogexplore.plugins.env.sim import world

    world.RAYCAST_THREADS = threads


def run_one(args: tuple[str, str, int, str]) -> dict:
    task, method, seed, out = args
    os.environ.setdefault("CI", "1")  # no progress bars from workers
    from hydra import compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra

    from cogexplore.core.app import run_from_config

    # Initialised once per worker, as Hydra's launchers do (they ship the config loader to the
    # worker and compose each job there).
    if not GlobalHydra.instance().is_initialized():
        initialize_config_module(config_module="cogexplore.conf", version_base="1.3")
    cfg = compose(config_name="config", overrides=[f"task={task}", f"selector={method}", f"seed={seed}",
                                                   "output.topdown_png=false", "output.save_prompts=false"])
    run_dir = Path(out) / f"{task}_{method}_{seed}"
    return run_from_config(cfg, run_dir, store_dir=Path(out))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=15)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--methods", nargs="+", default=METHODS)
    parser.add_argument("--tasks", nargs="+", default=TASKS)
    parser.add_argument("--out", type=Path, default=None, help="keep the episode records here")
    parser.add_argument("--threads-per-worker", type=int, default=1,
                        help="threads of each worker's numerical libraries (default 1: the workers fill the cores)")
    args = parser.parse_args()

    out = args.out or Path(tempfile.mkdtemp(prefix="cogexplore_protocol_"))
    jobs = [(t, m, s, str(out)) for t in args.tasks for m in args.methods for s in range(args.seeds)]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers, initializer=_init_worker,
                             initargs=(args.threads_per_worker,)) as pool:
        results = list(pool.map(run_one, jobs, chunksize=1))
    wall = time.perf_counter() - t0
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)  # the workers, once the pool has shut down
    cpu = usage.ru_utime + usage.ru_stime

    from cogexplore.core.report import summarise, table_markdown

    print(table_markdown(summarise(results)))
    episode_wall = [r["wall_time_s"] for r in results]
    print(f"episodes: {len(results)}  workers: {args.workers}  wall time: {wall:.1f} s ({wall / 60:.2f} min)")
    print(f"per episode: mean {sum(episode_wall) / len(episode_wall):.2f} s, max {max(episode_wall):.2f} s (wall, in a worker)")
    target = 600.0
    full = len(args.tasks) * len(args.methods) * 15
    projected = wall * full / len(results)
    verdict = "met" if projected <= target else "NOT met"
    print(f"projected full protocol ({full} episodes): {projected:.0f} s vs target {target:.0f} s -> {verdict}")
    # On a machine shared with other work the wall time above is inflated, the workers' CPU time
    # much less: scaled the same way (one-time costs included) and spread over idle cores, it
    # estimates the wall time the protocol would take on this machine alone.
    print(f"worker cpu time: {cpu:.1f} s ({cpu / len(results):.2f} s per episode); on {args.workers} idle cores "
          f"the full protocol would take about {cpu * full / len(results) / args.workers:.0f} s")
    print(f"records: {out}")
    emit("protocol_episodes_finished", len(results), "==", len(jobs))
    emit("protocol_parallel_efficiency", cpu / (args.workers * wall), ">=", 0.6)
    emit("protocol_projected_wall_s", projected)
    emit("protocol_projected_idle_s", cpu * full / len(results) / args.workers)


if __name__ == "__main__":
    main()
