"""The Hydra application behind ``cogexplore``: compose the config, run one episode, write outputs.

Outputs in Hydra's run directory: ``.hydra/config.yaml`` (the resolved config), ``result.json``,
``decisions.jsonl`` (one record per decision, written as it happens) and ``topdown.png``; with
``output.rerun=true`` also ``episode.rrd``, the episode as a Rerun recording (extra ``viz``).
"""

from __future__ import annotations

import logging
import os
import socket
import sys
import time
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


def run_from_config(cfg: DictConfig, run_dir: Path, store_dir: Path | None = None) -> dict[str, Any]:
    """Build the pipeline from ``cfg``, run one episode and write its outputs into ``run_dir``.

    With a ``store_dir``, the finished record also goes into that :class:`ResultStore`, and an
    episode whose key is already there is skipped (its stored record is returned).
    """
    from cogexplore.core.loop import run_episode
    from cogexplore.core.pipeline import build_pipeline, episode_settings, loop_config, task_from_config
    from cogexplore.core.progress import EpisodeProgress
    from cogexplore.core.results import (
        DecisionLog,
        ResultStore,
        code_fingerprint,
        config_key,
        episode_key,
        write_json_atomic,
    )

    settings = episode_settings(cfg)
    resolved = OmegaConf.to_container(cfg, resolve=True)
    # The code that will run enters the key: after a code change a rerun reruns, identical code skips.
    code = code_fingerprint(resolved)
    key = episode_key(resolved, code)
    store = ResultStore(store_dir) if store_dir is not None else None
    results_cfg = cfg.get("results") or {}
    if store is not None and results_cfg.get("skip_finished", True):
        done = store.get(key)
        if done is not None:
            return {**done, "skipped": True}

    started = time.time()
    task = task_from_config(cfg.task)
    loop = loop_config(cfg.get("loop"))
    output = cfg.get("output") or {}
    pipeline = build_pipeline(cfg, run_dir)
    decisions = DecisionLog(run_dir / "decisions.jsonl", save_prompts=bool(output.get("save_prompts", True)))
    progress = EpisodeProgress(f"{task.name}/{pipeline.names.get('selector')}", settings.time_limit_s)
    recorder = None

    def on_decision(record: dict[str, Any]) -> None:
        decisions.write(record)
        progress.update(record)
        if recorder is not None:
            recorder.decision(record)

    try:
        if output.get("rerun", False):
            # Imported only here: a run without a recording never imports rerun.
            from cogexplore.viz.rerun_recorder import RerunRecorder

            recorder = RerunRecorder(run_dir / "episode.rrd", pipeline, describe_every=loop.describe_every,
                                     name=task.name)
        episode = run_episode(
            pipeline,
            task,
            time_limit_s=settings.time_limit_s,
            loop=loop,
            charge_llm_latency=settings.charge_llm_latency,
            on_decision=on_decision,
            on_sense=recorder.sense if recorder is not None else None,
        )
        if recorder is not None:
            recorder.close(episode.result.to_dict(), episode.trajectory)
        if output.get("topdown_png", True):
            pipeline.env.render_topdown(run_dir / "topdown.png", episode.trajectory)
            extent = pipeline.env.render_topdown(run_dir / "map.png", None, bare=True)
            if isinstance(extent, (list, tuple)) and len(extent) == 4:
                write_json_atomic(run_dir / "map.json", {"extent": [float(v) for v in extent], "image": "map.png"})
    finally:
        if recorder is not None:
            recorder.close()
        progress.close()
        decisions.close()
        pipeline.close()
    # regret_m is scored once the episode ended (no ground truth in the loop): rewrite the log with it.
    scored = DecisionLog(run_dir / "decisions.jsonl", save_prompts=bool(output.get("save_prompts", True)))
    for record in episode.decisions:
        scored.write(record)
    scored.close()
    result = episode.result.to_dict()
    result.update(plugins=dict(pipeline.names), key=key, config_key=config_key(resolved), code=code,
                  run_dir=str(run_dir), config=resolved)
    result["plugin_info"] = {s: i for s in pipeline.names if (i := getattr(pipeline, s).record_info())}
    # Facts about this particular run, not the episode: excluded from determinism comparisons.
    result["run"] = {"started": started, "finished": time.time(), "pid": os.getpid(), "host": socket.gethostname()}
    write_json_atomic(run_dir / "result.json", result)
    if store is not None:
        store.put(key, result)
    return result


@hydra.main(config_path="pkg://cogexplore.conf", config_name="config", version_base="1.3")
def hydra_main(cfg: DictConfig) -> None:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    hc = HydraConfig.get()
    quiet_third_party_logs(hc.verbose)
    run_dir = Path(hc.runtime.output_dir)
    store = (cfg.get("results") or {}).get("store")
    if store is None and hc.mode == RunMode.MULTIRUN:
        store = hc.sweep.dir
    failures = os.environ.get(FAILURES_ENV)
    marker = Path(failures) / f"{os.getpid()}-{time.time_ns()}.txt" if failures else None
    try:
        result = run_from_config(cfg, run_dir, Path(store) if store else None)
    except Exception as e:
        if _debug():
            raise
        message = str(e) if isinstance(e, CogExploreError) else _unexpected(e)
        FAILED_JOBS.append(message)
        print(f"cogexplore: error: {message}", file=sys.stderr)
        if marker is not None:  # the CLI's exit status must see failures in launcher worker processes
            try:
                marker.write_text(message + "\n", encoding="utf-8")
            except OSError:
                pass
        return
    if result.get("skipped"):
        print(f"{result['task']} [{result['selector']}, seed {result['seed']}]: already finished, skipped "
              f"(record {result['key']} in {result['run_dir']})")
        return
    print(summary_line(result))
    print(f"outputs: {run_dir}")


class _DropFontCacheNotice(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        return not str(record.msg).startswith("Matplotlib is building the font cache")


def quiet_third_party_logs(verbose: Any = False) -> None:
    """Console and ``app.log`` get cogexplore's (and Hydra's) INFO and everyone's warnings, not
    libraries' INFO (Hydra's job logging sets the root logger to INFO: sentence-transformers' model
    loading, matplotlib's font cache). ``hydra.verbose`` keeps Hydra's levels untouched."""
    if verbose:
        return
    root = logging.getLogger()
    if root.getEffectiveLevel() < logging.WARNING:
        root.setLevel(logging.WARNING)
        for ours in ("cogexplore", "hydra"):  # hydra: the launcher's "#1 : task=..." lines
            if logging.getLogger(ours).level == logging.NOTSET:
                logging.getLogger(ours).setLevel(logging.INFO)
    # A progress note logged as a warning while the font cache is first built, not a problem.
    font_log = logging.getLogger("matplotlib.font_manager")
    if not any(isinstance(f, _DropFontCacheNotice) for f in font_log.filters):
        font_log.addFilter(_DropFontCacheNotice())


#: The CLI names a directory here; a failed job writes its message into it, so that the exit status
#: also sees failures in launcher worker processes (joblib, Ray), which inherit the environment.
FAILURES_ENV = "COGEXPLORE_FAILURES_DIR"


def _unexpected(error: BaseException) -> str:
    """One line for an error that is not one of ours (a bug, or a plugin that broke its contract)."""
    first = next((ln.strip() for ln in str(error).splitlines() if ln.strip()), "")
    return f"unexpected {type(error).__name__}: {first} (set COGEXPLORE_DEBUG=1 to see the traceback)"


def _debug() -> bool:
    import os

    return os.environ.get("COGEXPLORE_DEBUG", "") not in ("", "0")


def resolved_yaml(cfg: DictConfig) -> str:
    return OmegaConf.to_yaml(cfg, resolve=True)
