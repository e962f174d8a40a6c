"""LLM-episode throughput: 8 episodes one at a time vs 8 at once, against a slow loopback model.

    python benchmarks/bench_llm_concurrency.py [--episodes 8] [--latency 1.0] [--decisions 3]

A scripted OpenAI-compatible server on 127.0.0.1 answers every request (VQA questions, labels,
selection, memory compression) after ``--latency`` seconds, as a remote model would. The same
``--episodes`` short real-pipeline episodes (``selector=llm memory=window``, seeds 0..N-1) run
first in one worker process, one after the other, then in N worker processes at once (the process
model of ``hydra/launcher=local_parallel``). Workers are started and warmed up (imports, first
episode) before the clock starts, so the figure is episode throughput, not interpreter start-up.
Target: N concurrent ≥ 0.75 N × one (6× for 8).

Prints ``RESULT`` lines (``benchmarks/resultline.py``) for ``benchmarks/run_all.py``: the
throughput ratio (target) and the fallback decisions (target 0: every request was answered).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("CI", "1")

from resultline import emit  # noqa: E402

#: Cheap sensing, so that the figure is about waiting for the model, not ray casting on 2 cores.
EPISODE = ["task=fe1", "env.cameras.width=64", "env.cameras.height=48", "output.topdown_png=false",
           "output.save_prompts=false"]


def _compose(overrides: list[str]):
    from hydra import compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra

    GlobalHydra.instance().clear()
    with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


def run_one(job: tuple[int, str, int, str]) -> dict:
    seed, url, decisions, out = job
    from cogexplore.core.app import run_from_config

    cfg = _compose([*EPISODE, "selector=llm", "llm=openai_compatible", f"llm.api_base={url}",
                    "llm.retries=0", "llm.timeout_s=30", f"loop.max_decisions={decisions}", f"seed={seed}"])
    t0 = time.perf_counter()
    result = run_from_config(cfg, Path(out) / f"seed{seed}_{os.getpid()}_{time.time_ns()}")
    return {"wall": time.perf_counter() - t0, "llm_wait": result["llm"]["latency_s"],
            "calls": result["llm"]["calls"], "decisions": result["decisions"], "fallbacks": result["fallbacks"]}


def warm(job: tuple[str, str, float]) -> int:
    """Import everything and run a 1-decision episode, then linger so that each worker gets one."""
    url, out, linger = job
    run_one((99, url, 1, out))
    time.sleep(linger)
    return os.getpid()


def measure(workers: int, seeds: range, url: str, decisions: int, out: str) -> tuple[float, list[dict]]:
    with ProcessPoolExecutor(max_workers=workers) as pool:
        pids = set(pool.map(warm, [(url, out, 3.0)] * workers))
        assert len(pids) == workers, f"only {len(pids)} of {workers} workers warmed up"
        t0 = time.perf_counter()
        results = list(pool.map(run_one, [(s, url, decisions, out) for s in seeds]))
        return time.perf_counter() - t0, results


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--latency", type=float, default=1.0, help="seconds the model takes per request")
    ap.add_argument("--decisions", type=int, default=2, help="decisions per episode")
    args = ap.parse_args()

    from cogexplore.testing.fault_server import cooperative_answer
    from cogexplore.testing.llm_server import ScriptedLLMServer, ScriptedReply

    def slow_model(request):
        return ScriptedReply(text=cooperative_answer(request), delay_s=args.latency)

    out = tempfile.mkdtemp(prefix="cogexplore_llm_concurrency_")
    seeds = range(args.episodes)
    with ScriptedLLMServer(slow_model) as server:
        one_wall, one = measure(1, seeds, server.url, args.decisions, out)
        many_wall, many = measure(args.episodes, seeds, server.url, args.decisions, out)
        requests = server.request_count
    calls = sum(r["calls"] for r in one)
    same_work = [r["decisions"] for r in one] == [r["decisions"] for r in many]
    print(f"== {args.episodes} LLM episodes ({args.decisions} decisions each), model latency {args.latency:.1f} s ==")
    print(f"requests per run: {calls} ({calls / args.episodes:.1f} per episode); server saw {requests} in all")
    print(f"1 at a time:  {one_wall:6.1f} s  -> {args.episodes / one_wall * 60:5.1f} episodes/min "
          f"(LLM wait {sum(r['llm_wait'] for r in one):.1f} s)")
    print(f"{args.episodes} at once:   {many_wall:6.1f} s  -> {args.episodes / many_wall * 60:5.1f} episodes/min")
    ratio = one_wall / many_wall
    target = 0.75 * args.episodes  # 6x for the default 8 episodes
    print(f"throughput ratio: {ratio:.2f}x (target >= {target:g}x); fallbacks: {sum(r['fallbacks'] for r in one + many)}")
    emit("llm_concurrency_ratio", ratio, ">=", target)
    emit("llm_concurrency_same_decisions", 1.0 if same_work else 0.0, "==", 1)  # both runs did the same work
    emit("llm_concurrency_fallbacks", sum(r["fallbacks"] for r in one + many), "==", 0)


if __name__ == "__main__":
    main()
