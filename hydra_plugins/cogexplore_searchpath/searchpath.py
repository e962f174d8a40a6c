"""Hydra search-path plugin: adds the config directories that installed cogexplore plugins ship.

A plugin distribution declares an entry point in the group ``cogexplore.conf`` whose value is an
importable package holding ``<slot>/<name>.yaml`` files, e.g.::

    [project.entry-points."cogexplore.conf"]
    my_plugin = "my_plugin.conf"

after which ``cogexplore selector=my_selector`` composes ``my_plugin/conf/selector/my_selector.yaml``.
Only metadata is read here: no plugin code is imported.

Hydra finds this class by scanning the ``hydra_plugins`` namespace package, which works for a wheel
and for a ``compat`` editable install but not for a default (PEP 660) editable install such as
``scripts/install.sh`` makes: there the package is importable but ``pkgutil`` cannot list it. So
the ``cogexplore`` command also registers it itself (:func:`register_with_hydra`) before Hydra
composes anything; registering an already discovered plugin is a no-op.
"""

from __future__ import annotations

import importlib.metadata as md
from typing import NamedTuple

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin

PRIMARY = "pkg://cogexplore.conf"
#: The entry-point group through which a distribution ships config group files.
CONF_GROUP = "cogexplore.conf"


# Not a dataclass: Hydra's plugin scan executes this module before it is in sys.modules, which
# dataclasses need.
class ConfigSource(NamedTuple):
    """One ``cogexplore.conf`` entry point: the package holding a distribution's config files."""

    name: str
    package: str
    distribution: str

    @property
    def provider(self) -> str:
        """The provider name Hydra shows for it (``cogexplore --info searchpath``)."""
        return f"{CONF_GROUP}:{self.name}"

    @property
    def path(self) -> str:
        return f"pkg://{self.package}"


def config_sources() -> list[ConfigSource]:
    """The installed ``cogexplore.conf`` entry points, sorted by name (reads metadata only)."""
    sources = []
    for ep in md.entry_points(group=CONF_GROUP):
        dist = getattr(ep, "dist", None)
        sources.append(ConfigSource(ep.name, ep.value, dist.metadata["Name"] if dist is not None else "?"))
    return sorted(sources, key=lambda s: (s.name, s.package))


class CogexploreSearchPathPlugin(SearchPathPlugin):
    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        paths = {element.path for element in search_path.get_path()}
        if PRIMARY not in paths:
            return  # another Hydra application: leave its search path alone
        for source in config_sources():
            if source.path not in paths:  # idempotent: never the same package twice
                search_path.append(provider=source.provider, path=source.path)
                paths.add(source.path)


def register_with_hydra() -> None:
    """Make sure Hydra uses :class:`CogexploreSearchPathPlugin`, however cogexplore was installed.

    ``Plugins.instance().register`` is Hydra's API for plugins its namespace scan cannot see. The
    scan re-executes this module, so the class is looked up only after the scan has run.
    """
    from hydra.core.plugins import Plugins

    plugins = Plugins.instance()
    name = f"{CogexploreSearchPathPlugin.__module__}.{CogexploreSearchPathPlugin.__name__}"
    if name not in plugins.class_name_to_class:
        plugins.register(CogexploreSearchPathPlugin)
