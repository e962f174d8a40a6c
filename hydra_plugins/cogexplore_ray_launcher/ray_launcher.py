"""Hydra launcher plugin running each job of a sweep as a Ray task, locally or on a cluster.

    cogexplore -m hydra/launcher=ray_local seed='range(15)'                       # a local Ray instance
    cogexplore -m hydra/launcher=ray_local hydra.launcher.address=HOST:6379 ...   # a running cluster

Only this module is imported by Hydra's plugin scan, and it does not import Ray: the Ray code is in
``_core`` and loads when a sweep is launched, so an environment without Ray still composes.

Like the search-path plugin next to it, the class is invisible to Hydra's namespace scan in a
default (PEP 660) editable install, so the ``cogexplore`` command calls :func:`register_with_hydra`.
"""

# No ``from __future__ import annotations``: Hydra's scan executes this module before it is in
# sys.modules, and dataclasses look string annotations up there.
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence

from hydra.core.config_store import ConfigStore
from hydra.core.utils import JobReturn
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig

#: The name of the launcher config in Hydra's ``hydra/launcher`` group.
CONFIG_NAME = "cogexplore_ray"


@dataclass
class RayLauncherConf:
    """Settings of the Ray launcher (``hydra.launcher.<field>=...``)."""

    _target_: str = "hydra_plugins.cogexplore_ray_launcher.ray_launcher.RayLauncher"
    #: The Ray cluster to run on: ``null`` starts a new local Ray instance for the sweep and stops
    #: it afterwards; ``auto`` or ``HOST:PORT`` connects to a running cluster (``ray start --head``),
    #: which is left running. On another machine the workers need the same code installed, and paths
    #: in the config (the sweep dir too) must exist there.
    address: Optional[str] = None
    #: Keyword arguments of ``ray.init`` for the local instance only (``address: null``): its
    #: resources and services, e.g. ``num_cpus`` (default: all cores), ``object_store_memory``,
    #: ``include_dashboard``. A running cluster has its own, and Ray refuses them when connecting.
    local: Dict[str, Any] = field(default_factory=dict)
    #: Further keyword arguments of ``ray.init`` in either case (``namespace``, ``log_to_driver``,
    #: ``logging_level``, ...); the cluster is chosen by ``address``, not here.
    init: Dict[str, Any] = field(default_factory=dict)
    #: Options of each job's Ray task (``ray.remote``), e.g. ``num_cpus`` or ``memory`` per episode.
    remote: Dict[str, Any] = field(default_factory=lambda: {"num_cpus": 1})
    #: Environment variables (names or ``fnmatch`` patterns) copied from the launching process into
    #: the jobs: workers of a running cluster do not inherit its environment.
    forward_env: List[str] = field(default_factory=lambda: ["COGEXPLORE_*", "HYDRA_FULL_ERROR"])


ConfigStore.instance().store(group="hydra/launcher", name=CONFIG_NAME, node=RayLauncherConf, provider="cogexplore")


class RayLauncher(Launcher):
    """Submits every job of a batch as a Ray task and returns their results in the batch's order."""

    def __init__(self, address: Optional[str] = None, local: Any = None, init: Any = None, remote: Any = None,
                 forward_env: Any = None) -> None:
        self.address = address
        self.local = local if local is not None else {}
        self.init = init if init is not None else {}
        self.remote = remote if remote is not None else {}
        self.forward_env = list(forward_env) if forward_env is not None else []
        self.config: Optional[DictConfig] = None
        self.hydra_context: Optional[HydraContext] = None
        self.task_function: Optional[TaskFunction] = None

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        self.config = config
        self.hydra_context = hydra_context
        self.task_function = task_function

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        from hydra_plugins.cogexplore_ray_launcher import _core

        return _core.launch(self, job_overrides, initial_job_idx)


def register_with_hydra() -> None:
    """Make sure Hydra knows :class:`RayLauncher` and its config, however cogexplore was installed.

    Importing this module stored the config; ``Plugins.instance().register`` is Hydra's API for a
    plugin class its namespace scan cannot see (registering a discovered one again is a no-op).
    """
    from hydra.core.plugins import Plugins

    plugins = Plugins.instance()
    if f"{RayLauncher.__module__}.{RayLauncher.__name__}" not in plugins.class_name_to_class:
        plugins.register(RayLauncher)
