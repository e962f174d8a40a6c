"""Hydra search-path plugin: adds the config directories that installed cogexplore plugins ship.

A plugin distribution declares an entry point in the group ``cogexplore.conf`` whose value is an
importable package holding ``<slot>/<name>.yaml`` files, e.g.::

    [project.entry-points."cogexplore.conf"]
    my_plugin = "my_plugin.conf"

after which ``cogexplore selector=my_selector`` composes ``my_plugin/conf/selector/my_selector.yaml``.
Only metadata is read here: no plugin code is imported.
"""

from __future__ import annotations

import importlib.metadata as md

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin

PRIMARY = "pkg://cogexplore.conf"


class CogexploreSearchPathPlugin(SearchPathPlugin):
    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        if not any(element.path == PRIMARY for element in search_path.get_path()):
            return  # another Hydra application: leave its search path alone
        for ep in sorted(md.entry_points(group="cogexplore.conf"), key=lambda e: e.name):
            search_path.append(provider=f"cogexplore.conf:{ep.name}", path=f"pkg://{ep.value}")
