"""The Hydra application behind ``cogexplore``: compose the config, run one episode, write outputs.

Outputs in Hydra's run directory: ``.hydra/config.yaml`` (the resolved config), ``result.json``,
``decisions.jsonl`` (one record per decision, written as it happens) and ``topdown.png``.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path
from typing import Any

import hydra
from omegaconf import DictConfig, OmegaConf

from cogexplore.core.errors import CogExploreError

log = logging.getLogger("cogexplore")

#: Set when a job failed with a user-facing error, so the CLI can exit non-zero.
FAILED_JOBS: list[str] = []


def summary_line(result: dict[str, Any]) -> str:
    status = "SUCCESS" if result["success"] else f"FAILED ({result.get('failure_cause') or 'unknown'})"
    return (
        f"{result['task']} [{result['selector']}, seed {result['seed']}]: {status} — "
        f"path {result['path_length_m']:.1f} m (direct {result['direct_path_m']:.1f} m, SPL {result['spl']:.2f}), "
        f"sim time {result['sim_time_s']:.0f} s, {result['decisions']} decisions"
    )


def run_from_config(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Build the pipeline from ``cfg``, run one episode and write its outputs into ``run_dir``."""
    from cogexplore.core.loop import run_episode
    from cogexplore.core.pipeline import build_pipeline, loop_config, task_from_config
    from cogexplore.core.results import DecisionLog, write_json_atomic

    task = task_from_config(cfg.task)
    loop = loop_config(cfg.get("loop"))
    output = cfg.get("output") or {}
    pipeline = build_pipeline(cfg, run_dir)
    decisions = DecisionLog(run_dir / "decisions.jsonl", save_prompts=bool(output.get("save_prompts", True)))
    try:
        episode = run_episode(
            pipeline,
            task,
            time_limit_s=float(cfg.time_limit_s),
            loop=loop,
            charge_llm_latency=bool(cfg.get("charge_llm_latency", False)),
            on_decision=decisions.write,
        )
        if output.get("topdown_png", True):
            pipeline.env.render_topdown(run_dir / "topdown.png", episode.trajectory)
    finally:
        decisions.close()
        pipeline.close()
    result = episode.result.to_dict()
    result["plugins"] = dict(pipeline.names)
    write_json_atomic(run_dir / "result.json", result)
    return result


@hydra.main(config_path="pkg://cogexplore.conf", config_name="config", version_base="1.3")
def hydra_main(cfg: DictConfig) -> None:
    from hydra.core.hydra_config import HydraConfig

    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        result = run_from_config(cfg, run_dir)
    except CogExploreError as e:
        FAILED_JOBS.append(str(e))
        print(f"cogexplore: error: {e}", file=sys.stderr)
        if _debug():
            raise
        return
    print(summary_line(result))
    print(f"outputs: {run_dir}")


def _debug() -> bool:
    import os

    return os.environ.get("COGEXPLORE_DEBUG", "") not in ("", "0")


def resolved_yaml(cfg: DictConfig) -> str:
    return OmegaConf.to_yaml(cfg, resolve=True)
