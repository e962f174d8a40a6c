"""cogexplore: language-guided robotic exploration (the CogExplore method).

Import what you need from :mod:`cogexplore.core`; plugins are loaded by name through
:mod:`cogexplore.core.registry`.
"""

__version__ = "0.1.0"


# --- conf/ and prompts/ in a source checkout (owned by the packaging set-up, see setup.py) ------
def _map_source_tree_data() -> None:
    """Make ``cogexplore.conf`` and ``cogexplore.prompts`` importable when this package is imported
    straight from a source checkout (a ``compat``-mode editable install puts the checkout on
    ``sys.path``), where ``conf/`` and ``prompts/`` sit beside this directory instead of inside it.
    A wheel ships them inside, and a default editable install maps them with its own import hook:
    both are left alone."""
    import importlib.util
    import sys
    from pathlib import Path

    here = Path(__file__).resolve().parent
    for name in ("conf", "prompts"):
        full = f"{__name__}.{name}"
        init = here.parent / name / "__init__.py"
        if full in sys.modules or (here / name).exists() or not init.is_file():
            continue
        if importlib.util.find_spec(full) is not None:
            continue
        spec = importlib.util.spec_from_file_location(full, init, submodule_search_locations=[str(init.parent)])
        module = importlib.util.module_from_spec(spec)
        sys.modules[full] = module
        spec.loader.exec_module(module)
        globals()[name] = module


_map_source_tree_data()
# --- end ----------------------------------------------------------------------------------------
