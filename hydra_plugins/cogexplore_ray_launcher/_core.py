"""The Ray side of :class:`~.ray_launcher.RayLauncher`: connect, submit the jobs, collect them.

Each job runs Hydra's own ``run_job`` in a Ray worker, on the per-job config the driver composed,
exactly as the joblib launcher runs it in a joblib worker: the same task function, job config,
output directory and callbacks, so an episode's record does not depend on the launcher.
"""

from __future__ import annotations

import contextlib
import fnmatch
import io
import logging
import os
import sys
from pathlib import Path
from typing import Any, Sequence

from hydra.core.hydra_config import HydraConfig
from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, configure_log, filter_overrides, run_job, setup_globals
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf, open_dict

log = logging.getLogger(__name__)

#: Below Ray's default (30% of RAM): jobs exchange only configs and results, and /dev/shm is small
#: on containers and CI machines.
DEFAULT_OBJECT_STORE_BYTES = 200 * 1024 * 1024  # hydra.launcher.local.object_store_memory overrides it


class RayLauncherError(HydraException):
    """A sweep that the Ray launcher cannot run or that Ray failed to finish."""


def _import_ray(local_instance: bool) -> Any:
    """Ray, imported with the settings this launcher needs (Ray reads them at import)."""
    # Ray folds worker lines that differ only in numbers into "[repeated 3x across cluster]":
    # that would hide the result line of every episode but one.
    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    if local_instance:
        # A local instance serves this machine only: without this Ray binds and connects on the
        # machine's network address instead of the loopback (Ray's switch for single-machine
        # platforms, read on Linux too). It also reports no usage statistics unless the user
        # opted in (RAY_USAGE_STATS_ENABLED=1): the user asked for a sweep, not for Ray telemetry.
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    try:
        import ray
    except ImportError as e:
        raise RayLauncherError(
            f"hydra/launcher=cogexplore_ray needs Ray, which is not installed ({e}): "
            "pip install 'cogexplore[ray]'") from None
    return ray


def _plain(value: Any, name: str) -> dict[str, Any]:
    """A launcher mapping setting as a dict, or a one-line error naming it."""
    if value is None:
        return {}
    if isinstance(value, DictConfig):
        value = OmegaConf.to_container(value, resolve=True)
    if not isinstance(value, dict):
        raise RayLauncherError(f"hydra.launcher.{name} must be a mapping of keyword arguments, got {value!r}")
    return dict(value)


def _env_to_forward(patterns: list[str]) -> dict[str, str]:
    for p in patterns:
        if not isinstance(p, str):
            raise RayLauncherError(f"hydra.launcher.forward_env must list variable names, got {p!r}")
    return {k: v for k, v in os.environ.items() if any(fnmatch.fnmatchcase(k, p) for p in patterns)}


def _connect(ray: Any, address: str | None, local: dict[str, Any], init: dict[str, Any]) -> bool:
    """Initialise Ray for this process; True if this call did it (so the sweep shuts it down)."""
    if "address" in init or "address" in local:
        raise RayLauncherError("choose the cluster with hydra.launcher.address, not an address in init or local")
    if ray.is_initialized():
        log.info("Ray is already initialised in this process: using it")
        return False
    if address is None:
        # "local" always starts a new instance; ray.init() alone would join whatever cluster
        # `ray start` left running on this machine.
        local.setdefault("object_store_memory", DEFAULT_OBJECT_STORE_BYTES)
        ray.init(address="local", **{**local, **init})
        return True
    if not isinstance(address, str) or not address.strip():
        raise RayLauncherError(f"hydra.launcher.address must be null, 'auto' or HOST:PORT, got {address!r}")
    try:
        ray.init(address=address, **init)
    except ConnectionError as e:
        raise RayLauncherError(f"cannot connect to the Ray cluster at hydra.launcher.address={address}: "
                               f"{_describe(e)}") from None
    return True


def _run_in_worker(hydra_context: Any, sweep_config: DictConfig, task_function: Any, singleton_state: Any,
                   driver_cwd: str) -> tuple[JobReturn, str, str]:
    """A job in a Ray worker: Hydra's state as in the driver, then Hydra's ``run_job``.

    Returns the job's result with what it printed to ``sys.stdout`` and ``sys.stderr``, which the
    driver prints: Ray forwards worker output asynchronously, and a sweep that ends (and
    disconnects) right after its last job would lose that job's result line.
    """
    setup_globals()
    Singleton.set_state(singleton_state)
    HydraConfig.instance().set_config(sweep_config)
    worker_cwd = os.getcwd()
    # Relative paths in a config (scene files, the sweep dir) mean the same as under joblib when
    # the worker shares the driver's file system; a worker elsewhere keeps its own directory.
    if os.path.isdir(driver_cwd):
        os.chdir(driver_cwd)
    out, err = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            ret = run_job(hydra_context=hydra_context, task_function=task_function, config=sweep_config,
                          job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir")
    finally:
        os.chdir(worker_cwd)  # Ray reuses worker processes across jobs
    return ret, out.getvalue(), err.getvalue()


def _describe(error: BaseException) -> str:
    text = str(error).strip()
    return f"{type(error).__name__}: {text.splitlines()[-1] if text else ''}".rstrip(": ")


def launch(launcher: Any, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
    assert launcher.config is not None and launcher.hydra_context is not None and launcher.task_function is not None
    config = launcher.config
    setup_globals()
    configure_log(config.hydra.hydra_logging, config.hydra.verbose)
    local = _plain(launcher.local, "local")
    init = _plain(launcher.init, "init")
    remote = _plain(launcher.remote, "remote")
    env = _env_to_forward(launcher.forward_env)
    if launcher.address is None:
        env = {}  # workers of the instance started here inherit this environment
    ray = _import_ray(local_instance=launcher.address is None)

    if env:
        runtime_env = dict(remote.pop("runtime_env", None) or {})
        runtime_env["env_vars"] = {**env, **(runtime_env.get("env_vars") or {})}
        remote["runtime_env"] = runtime_env
    try:  # checked before any Ray instance starts
        task = ray.remote(**remote)(_run_in_worker) if remote else ray.remote(_run_in_worker)
    except (TypeError, ValueError) as e:
        raise RayLauncherError(f"hydra.launcher.remote: {_describe(e)}") from None

    sweep_dir = Path(str(config.hydra.sweep.dir))
    sweep_dir.mkdir(parents=True, exist_ok=True)
    log.info(f"Ray launcher: {len(job_overrides)} jobs, sweep dir {sweep_dir}")
    started = _connect(ray, launcher.address, local, init)
    try:
        # Shared by every job: stored once in the object store instead of pickled per job.
        shared = [ray.put(launcher.hydra_context), ray.put(launcher.task_function), ray.put(Singleton.get_state())]
        cwd = os.getcwd()
        refs, names = [], []
        for offset, overrides in enumerate(job_overrides):
            idx = initial_job_idx + offset
            names.append(f"#{idx} ({' '.join(filter_overrides(overrides))})")
            log.info(f"\t{names[-1]}")
            sweep_config = launcher.hydra_context.config_loader.load_sweep_config(config, list(overrides))
            with open_dict(sweep_config):
                sweep_config.hydra.job.id = f"{sweep_config.hydra.job.name}_{idx}"
                sweep_config.hydra.job.num = idx
            refs.append(task.remote(shared[0], sweep_config, shared[1], shared[2], cwd))
        return _collect(ray, refs, names)
    finally:
        if started:
            ray.shutdown()


def _collect(ray: Any, refs: list[Any], names: list[str]) -> list[JobReturn]:
    """Every job's JobReturn, in submission order. A job Ray could not finish (a crashed worker, an
    unpicklable config) fails the sweep, but only after the other jobs have finished."""
    results: dict[int, JobReturn] = {}
    failures: list[str] = []
    index = {ref: i for i, ref in enumerate(refs)}
    pending = list(refs)
    while pending:
        ready, pending = ray.wait(pending, num_returns=1)
        for ref in ready:
            try:
                results[index[ref]], out, err = ray.get(ref)
            except ray.exceptions.RayError as e:
                failures.append(f"job {names[index[ref]]} failed in Ray: {_describe(e)}")
                continue
            sys.stdout.write(out)
            sys.stdout.flush()
            sys.stderr.write(err)
            sys.stderr.flush()
    if failures:
        more = f" (and {len(failures) - 1} more)" if len(failures) > 1 else ""
        raise RayLauncherError(failures[0] + more)
    return [results[i] for i in range(len(refs))]
