"""Framework overhead per decision, excluding the LLM call, and the episode real-time factor.

    python benchmarks/bench_overhead.py [--decisions 40] [--episodes 3]

Overhead: episodes whose world, mapper, candidates, detector and describer are the cheap test
doubles (``cogexplore.testing.doubles``), so what is left is the framework — the loop, the
selection context, prompt rendering, the LLM client layer, form parsing, the memory, the decision
log and the result store — driven with

* ``selector=double`` (a trivial geometric choice, no LLM): the loop's own cost;
* ``selector=llm memory=window`` against a scripted loopback server that answers at once: the
  CogExplore path. The time spent inside ``LLMClient.complete`` (the LLM wait, measured by the
  client) is subtracted; what remains is reported per decision ;
* the same, replayed from the response cache (no HTTP at all).

Episode real-time factor: whole episodes of the real pipeline (simulator, voxel mapper, gbplanner,
simulated detector and VQA describer) with a non-LLM selector: simulated seconds per wall second,
and wall time per decision.

Prints ``RESULT`` lines (``benchmarks/resultline.py``) for ``benchmarks/run_all.py``. The target
is a ratio of two things timed in the same run: the framework overhead of an LLM decision over the
wall time of one decision of the real pipeline (its sensing, mapping, planning and perception),
so that a slower or busier machine moves both alike. The absolute figures are reported alone.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("CI", "1")  # no progress bars

from resultline import emit  # noqa: E402


def double_cfg(**overrides):
    from omegaconf import OmegaConf

    from cogexplore.testing.doubles import DEFAULT_TASK, double_config

    task = {"name": DEFAULT_TASK.name, "scene": DEFAULT_TASK.scene, "query": DEFAULT_TASK.query,
            "target": DEFAULT_TASK.target, "start": {"x": 2.0, "y": 2.0}, "labels": DEFAULT_TASK.labels}
    base = double_config(task=task, time_limit_s=100000, loop={}, output={"topdown_png": False}, results={})
    for k, v in overrides.items():
        base[k] = v
    return OmegaConf.create(base)


def run_double_episodes(root: Path, episodes: int, decisions: int, **overrides) -> tuple[float, float, int]:
    """(wall s, LLM-wait s, decisions) summed over ``episodes`` episodes (seeds 0..)."""
    from cogexplore.core.app import run_from_config

    wall = wait = 0.0
    n = 0
    for seed in range(episodes):
        cfg = double_cfg(seed=seed, loop={"max_decisions": decisions, "max_leg_m": 1.0}, **overrides)
        t0 = time.perf_counter()
        result = run_from_config(cfg, root / f"{len(list(root.iterdir()))}", store_dir=root / "store")
        wall += time.perf_counter() - t0
        wait += float(result["llm"]["latency_s"])
        n += int(result["decisions"])
    return wall, wait, n


def overhead(decisions: int, episodes: int) -> dict[str, float]:
    from cogexplore.core.registry import registry
    from cogexplore.testing.doubles import DOUBLES
    from cogexplore.testing.fault_server import cooperative_answer
    from cogexplore.testing.llm_server import ScriptedLLMServer

    for slot, cls in DOUBLES.items():
        registry.register(slot, "double", cls)
    root = Path(tempfile.mkdtemp(prefix="cogexplore_overhead_"))
    (root / "warm").mkdir()
    run_double_episodes(root / "warm", 1, 3)  # imports, first-call costs

    (root / "plain").mkdir()
    wall0, _, n0 = run_double_episodes(root / "plain", episodes, decisions)
    out = {"plain_ms": wall0 / n0 * 1e3, "plain_decisions": n0}

    with ScriptedLLMServer(cooperative_answer) as server:
        cache = root / "cache"
        llm = {"model": "scripted", "provider": "openai", "api_base": server.url, "retries": 0,
               "cache_dir": str(cache)}
        llm_slots = {"selector": {"name": "llm"}, "memory": {"name": "window"}, "llm": llm}
        uncached = {**llm_slots, "llm": {**llm, "cache_dir": None}}
        (root / "llm_warm").mkdir()
        run_double_episodes(root / "llm_warm", 1, 3, **uncached)
        (root / "llm").mkdir()
        before = server.request_count
        wall1, wait1, n1 = run_double_episodes(root / "llm", episodes, decisions, **uncached)
        requests = server.request_count - before
        (root / "record").mkdir()
        run_double_episodes(root / "record", episodes, decisions, **llm_slots)  # fills the cache
    (root / "replay").mkdir()
    replay = {**llm_slots, "llm": {**llm, "cache_mode": "replay"}}
    wall2, _, n2 = run_double_episodes(root / "replay", episodes, decisions, **replay)
    out.update(
        llm_total_ms=wall1 / n1 * 1e3,
        llm_wait_ms=wait1 / n1 * 1e3,
        llm_overhead_ms=(wall1 - wait1) / n1 * 1e3,
        llm_decisions=n1,
        llm_requests_per_decision=requests / max(1, n1),
        # No model is waited for in a replay; the latency its result reports is the recorded one.
        replay_ms=wall2 / n2 * 1e3,
    )
    return out


def episode_rtf(tasks: list[str], selector: str) -> tuple[float, float, int, int]:
    """(sim s, wall s, episodes, decisions) of whole real-pipeline episodes."""
    from hydra import compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra

    from cogexplore.core.app import run_from_config

    root = Path(tempfile.mkdtemp(prefix="cogexplore_rtf_"))
    sim = wall = 0.0
    decisions = 0
    for task in tasks:
        GlobalHydra.instance().clear()
        with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
            cfg = compose(config_name="config", overrides=[f"task={task}", f"selector={selector}",
                                                           "output.topdown_png=false", "output.save_prompts=false"])
        t0 = time.perf_counter()
        result = run_from_config(cfg, root / task)
        wall += time.perf_counter() - t0
        sim += float(result["sim_time_s"])
        decisions += int(result["decisions"])
    return sim, wall, len(tasks), decisions


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--decisions", type=int, default=40, help="decision cap per overhead episode")
    ap.add_argument("--episodes", type=int, default=3, help="overhead episodes per configuration")
    ap.add_argument("--rtf-tasks", nargs="+", default=["fe1", "fe3"], help="tasks of the real-time-factor episodes")
    ap.add_argument("--rtf-selector", default="frontier_utility")
    args = ap.parse_args()

    o = overhead(args.decisions, args.episodes)
    print("== framework overhead per decision (test-double world, loopback LLM) ==")
    print(f"selector=double, no LLM:            {o['plain_ms']:7.2f} ms/decision ({o['plain_decisions']} decisions)")
    print(f"selector=llm memory=window:         {o['llm_total_ms']:7.2f} ms/decision, of which LLM wait "
          f"{o['llm_wait_ms']:.2f} ms ({o['llm_requests_per_decision']:.1f} requests/decision)")
    print(f"  excluding the LLM wait:           {o['llm_overhead_ms']:7.2f} ms/decision")
    print(f"  replayed from the response cache: {o['replay_ms']:7.2f} ms/decision")

    sim, wall, n, decisions = episode_rtf(args.rtf_tasks, args.rtf_selector)
    real_ms = wall / max(1, decisions) * 1e3
    share = o["llm_overhead_ms"] / real_ms
    print("== episode real-time factor (real pipeline, selector=" + args.rtf_selector + ") ==")
    print(f"{n} episodes ({', '.join(args.rtf_tasks)}): {sim:.0f} sim s in {wall:.1f} wall s -> {sim / wall:.0f}x real time")
    print(f"{decisions} decisions: {real_ms:.1f} ms of real pipeline per decision; the LLM path's framework "
          f"overhead is {share:.3f} of that (target <= 0.1)")
    emit("overhead_vs_real_decision", share, "<=", 0.1)
    emit("overhead_ms", o["llm_overhead_ms"])
    emit("overhead_plain_ms", o["plain_ms"])
    emit("overhead_replay_ms", o["replay_ms"])
    emit("real_decision_ms", real_ms)
    emit("episode_rtf", sim / wall)


if __name__ == "__main__":
    main()
