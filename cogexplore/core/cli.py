"""The ``cogexplore`` command.

Subcommands that are not Hydra overrides are dispatched here before Hydra sees the arguments:

    cogexplore plugins [--check] [SLOT]   list installed plugins and the config files / prompt
                                           templates distributions ship (imports nothing unless
                                           --check, which also checks each plugin's config file)
    cogexplore report DIR [--out OUT]      tables, box plots and replays over a sweep directory
    cogexplore view RUN_DIR [--web]        open a run's Rerun recording (episode.rrd, from
                                           output.rerun=true) in the Rerun viewer

Everything else is handed to the Hydra application: ``cogexplore selector=llm task=fe2``,
``cogexplore -m seed='range(5)'``, ``cogexplore --help``. Set ``COGEXPLORE_DEBUG=1`` to see full
tracebacks instead of one-line errors.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

from cogexplore.core.errors import CogExploreError

if TYPE_CHECKING:
    from cogexplore.core.registry import PluginSpec


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (naming the bad argument), exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def plugins_command(argv: list[str]) -> int:
    """List every slot's plugins: name, source distribution and (with --check) whether it loads.

    The config files (``cogexplore.conf``) and prompt templates (``cogexplore.prompts``) that
    distributions ship are listed too. ``--check`` imports each plugin, and checks that a plugin
    which loads can also be chosen by name: that its ``<slot>/<name>.yaml`` is on the config search
    path the ``cogexplore`` command composes from (and, for a third-party plugin, that it composes
    and fits the plugin's ``Config``).
    """
    from cogexplore.core.interfaces import SLOTS
    from cogexplore.core.registry import registry

    parser = OneLineParser(prog="cogexplore plugins", description=plugins_command.__doc__)
    parser.add_argument("slot", nargs="?", choices=SLOTS, help="only this slot")
    parser.add_argument("--check", action="store_true", help="import each plugin and report whether it loads")
    args = parser.parse_args(argv)

    slots = [args.slot] if args.slot else list(SLOTS)
    rows = [("SLOT", "NAME", "DISTRIBUTION", "TARGET", "LOADS" if args.check else "")]
    failures = 0
    composer = _ConfigChecker() if args.check else None
    for slot in slots:
        specs = registry.specs(slot)
        if not specs:
            rows.append((slot, "(none)", "", "", ""))
        for spec in specs:
            dist = f"{spec.distribution} {spec.version}".strip()
            status = ""
            if composer is not None:
                problem = registry.check(slot, spec.name) or composer.problem(spec)
                status = "yes" if problem is None else f"NO: {problem}"
                failures += problem is not None
            rows.append((slot, spec.name, dist, spec.target, status))
    if not args.slot:
        for kind, name, dist, target, problem in _data_sources(check=args.check):
            status = "" if not args.check else "yes" if problem is None else f"NO: {problem}"
            failures += problem is not None
            rows.append((kind, name, dist, target, status))
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r[:4], widths)) + ("  " + r[4] if r[4] else ""))
    if not args.check:
        print("\n(run 'cogexplore plugins --check' to import each plugin and report whether it loads)")
    return 1 if failures else 0


def view_command(argv: list[str]) -> int:
    """Open a run's Rerun recording (``episode.rrd``, written with ``output.rerun=true``) in the
    Rerun viewer; ``--web`` serves the web viewer instead. Without a display (and without
    ``--web``), print how to open it rather than fail."""
    import importlib.util
    import shutil
    import subprocess

    parser = OneLineParser(prog="cogexplore view", description=view_command.__doc__)
    parser.add_argument("run_dir", type=Path, help="a run directory (or an .rrd file)")
    parser.add_argument("--web", action="store_true", help="serve the web viewer and open it in a browser")
    args = parser.parse_args(argv)
    path = args.run_dir if args.run_dir.suffix == ".rrd" else args.run_dir / "episode.rrd"
    if not path.is_file():
        hint = "" if args.run_dir.exists() else " (no such directory)"
        raise CogExploreError(f"no recording {path}{hint}: run the episode with output.rerun=true")
    if importlib.util.find_spec("rerun") is None:
        raise CogExploreError("cogexplore view needs the optional extra 'viz' (rerun-sdk): "
                              "pip install 'cogexplore[viz]'")
    viewer = shutil.which("rerun") or shutil.which("rerun", path=str(Path(sys.executable).parent))
    command = [viewer] if viewer else [sys.executable, "-m", "rerun"]
    command += (["--web-viewer", str(path)] if args.web else [str(path)])
    if not args.web and not _has_display():
        import importlib.metadata

        version = importlib.metadata.version("rerun-sdk")
        print(f"no display here to open the Rerun viewer. To look at {path}:\n"
              f"  in a browser (here, or through an ssh port forward):  cogexplore view {args.run_dir} --web\n"
              f"  on a machine with a display:  pip install rerun-sdk=={version} && rerun {path.name}")
        return 0
    return subprocess.call(command)


def _has_display() -> bool:
    """Whether a native viewer window can open: always on macOS and Windows, on Linux only with an
    X11 or Wayland display."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _data_sources(check: bool) -> list[tuple[str, str, str, str, str | None]]:
    """(kind, name, distribution, package, problem) of every ``cogexplore.conf`` and
    ``cogexplore.prompts`` entry point; the problem (None if fine) only when ``check``."""
    import importlib.metadata as md

    from hydra_plugins.cogexplore_searchpath.searchpath import config_sources

    from cogexplore.core.prompts import ENTRY_POINT_GROUP as PROMPTS_GROUP

    out: list[tuple[str, str, str, str, str | None]] = []
    for source in config_sources():
        problem = _package_problem(source.package, source.distribution, "config", None) if check else None
        out.append(("conf", source.name, source.distribution, source.package, problem))
    for ep in sorted(md.entry_points(group=PROMPTS_GROUP), key=lambda e: e.name):
        dist = ep.dist.metadata["Name"] if getattr(ep, "dist", None) is not None else "?"
        problem = _package_problem(ep.value, dist, "prompt templates", "templates") if check else None
        out.append(("prompts", ep.name, dist, ep.value, problem))
    return out


def _package_problem(package: str, dist: str, what: str, subdir: str | None) -> str | None:
    """Why the data package an entry point names is unusable (one line), or None."""
    import importlib.resources

    try:
        root = importlib.resources.files(package)
    except Exception as e:  # a third-party package may fail to import in any way
        return f"{what} package '{package}' of {dist} cannot be imported ({type(e).__name__}: {e})"
    if subdir is not None:
        root = root / subdir
        if not root.is_dir():
            return f"{what} package '{package}' of {dist} has no {subdir}/ directory"
    return None


class _ConfigChecker:
    """Answers whether a plugin can be chosen by name: composes from the command's search path."""

    def __init__(self) -> None:
        self._options: dict[str, set[str]] = {}
        self._error: str | None = None

    def _group_options(self, slot: str) -> set[str]:
        if slot not in self._options and self._error is None:
            try:
                with _composition():
                    from hydra.core.global_hydra import GlobalHydra

                    loader = GlobalHydra.instance().config_loader()
                    self._options[slot] = set(loader.get_group_options(slot))
            except Exception as e:
                self._error = one_line(e) if isinstance(e, _hydra_error_types()) else f"{type(e).__name__}: {e}"
        return self._options.get(slot, set())

    def problem(self, spec: PluginSpec) -> str | None:
        """None if ``<slot>/<name>`` is composable, else the one-line reason naming the distribution."""
        from hydra_plugins.cogexplore_searchpath.searchpath import config_sources

        from cogexplore.core.registry import LOCAL_DISTRIBUTION

        if spec.distribution == LOCAL_DISTRIBUTION:
            return None  # registered in this process: chosen in code, not from a config file
        options = self._group_options(spec.slot)
        if self._error is not None:
            return f"the config search path cannot be set up: {self._error}"
        if spec.name not in options:
            shipped = [s.package for s in config_sources() if s.distribution == spec.distribution]
            where = (f"not in its config package {', '.join(repr(p) for p in shipped)}" if shipped
                     else "it declares no 'cogexplore.conf' entry point")
            return (f"loads, but {spec.distribution} ships no config file {spec.slot}/{spec.name}.yaml "
                    f"that composition can find ({where})")
        if spec.distribution == "cogexplore":
            return None  # our own files: composed by the test suite
        return self._composes(spec)

    def _composes(self, spec: PluginSpec) -> str | None:
        from hydra import compose
        from omegaconf import OmegaConf

        from cogexplore.core.errors import CogExploreError
        from cogexplore.core.registry import registry

        try:
            with _composition():
                cfg = compose(config_name="config", overrides=[f"{spec.slot}={spec.name}"])
            params = OmegaConf.to_container(cfg[spec.slot], resolve=True)
            params.pop("name", None)
            registry.make_config(spec.slot, spec.name, params)
        except CogExploreError as e:
            return f"config file {spec.slot}/{spec.name}.yaml of {spec.distribution}: {e}"
        except Exception as e:
            reason = one_line(e) if isinstance(e, _hydra_error_types()) else f"{type(e).__name__}: {e}"
            return f"config file {spec.slot}/{spec.name}.yaml of {spec.distribution} does not compose: {reason}"
        return None


def _composition():
    """Hydra initialised on our config module, with the search path the ``cogexplore`` command uses."""
    from hydra import initialize_config_module
    from hydra_plugins.cogexplore_searchpath.searchpath import register_with_hydra

    register_with_hydra()
    return initialize_config_module(config_module="cogexplore.conf", version_base="1.3")


def one_line(error: BaseException) -> str:
    """A Hydra/OmegaConf error (often several lines: a message, a list of options, the search path)
    as one line that still names the culprit."""
    from hydra.errors import OverrideParseException

    text = str(error)
    cause = error.__cause__
    if cause is not None and type(cause).__module__.startswith("omegaconf") and str(cause) not in text:
        text += "\n" + str(cause)
    parts: list[str] = []
    options: list[str] = []
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("See https://hydra.cc"):
            continue
        if line.startswith("Config search path"):
            break
        if line.startswith(("full_key:", "object_type=", "reference_type=")):
            continue
        if raw.startswith("\t"):
            options.append(line)
            continue
        if options:
            parts[-1] += " " + ", ".join(options)
            options = []
        parts.append(line.rstrip(".;"))
    if options and parts:
        parts[-1] += " " + ", ".join(options)
    message = "; ".join(parts) or type(error).__name__
    if isinstance(error, OverrideParseException) and error.override not in message:
        message = f"override '{error.override}': {message}"
    return message


def _hydra_error_types() -> tuple[type, ...]:
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    return (HydraException, OmegaConfBaseException)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = os.environ.get("COGEXPLORE_DEBUG", "") not in ("", "0")
    user_full_error = os.environ.get("HYDRA_FULL_ERROR", "") not in ("", "0")
    try:
        if argv and argv[0] == "plugins":
            return plugins_command(argv[1:])
        if argv and argv[0] == "report":
            from cogexplore.core.report import report_command

            return report_command(argv[1:])
        if argv and argv[0] == "view":
            return view_command(argv[1:])
        # Anything else is a Hydra command line.
        from cogexplore.core import app

        sys.argv = [sys.argv[0] if sys.argv else "cogexplore"] + argv
        # Plugins' config files reach the search path through our search-path plugin, which Hydra's
        # own discovery misses in a default editable install: register it explicitly.
        from hydra_plugins.cogexplore_searchpath.searchpath import register_with_hydra

        register_with_hydra()
        # Likewise the Ray launcher (hydra/launcher=ray_local); it imports Ray only when it launches.
        from hydra_plugins.cogexplore_ray_launcher import ray_launcher

        ray_launcher.register_with_hydra()
        # Hydra prints its errors over several lines (with a traceback for errors in the job):
        # have it raise them instead, so that they reach the user as one line below.
        os.environ["HYDRA_FULL_ERROR"] = "1"
        with tempfile.TemporaryDirectory(prefix="cogexplore-failures-") as failures:
            os.environ[app.FAILURES_ENV] = failures
            try:
                app.hydra_main()
            finally:
                os.environ.pop(app.FAILURES_ENV, None)
                if not user_full_error:
                    os.environ.pop("HYDRA_FULL_ERROR", None)
            failed_elsewhere = any(Path(failures).iterdir())
        return 1 if app.FAILED_JOBS or failed_elsewhere else 0
    except CogExploreError as e:
        if debug:
            raise
        print(f"cogexplore: error: {e}", file=sys.stderr)
        return 1
    except Exception as e:
        if debug or user_full_error:
            raise
        if isinstance(e, _hydra_error_types()):
            print(f"cogexplore: error: {one_line(e)}", file=sys.stderr)
        elif _is_yaml_error(e):
            print(f"cogexplore: error: {_yaml_error_line(e)}", file=sys.stderr)
        else:
            from cogexplore.core.app import _unexpected

            print(f"cogexplore: error: {_unexpected(e)}", file=sys.stderr)
        return 1



def _is_yaml_error(error: BaseException) -> bool:
    try:
        import yaml
    except ImportError:  # pragma: no cover - a Hydra dependency
        return False
    return isinstance(error, yaml.YAMLError)


def _yaml_error_line(error: BaseException) -> str:
    """A config file that is not valid YAML: name the file (Hydra's loader knows it, the YAML
    error does not) and the position."""
    source = None
    tb = error.__traceback__
    while tb is not None:
        local = tb.tb_frame.f_locals
        for key in ("full_path", "config_path"):
            if isinstance(local.get(key), str):
                source = local[key]
        tb = tb.tb_next
    mark = getattr(error, "problem_mark", None)
    where = f", line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    problem = getattr(error, "problem", None) or str(error).splitlines()[0]
    context = getattr(error, "context", None)
    what = f"{context}: {problem}" if context else problem
    return f"config file {source or '(unknown)'}{where}: not valid YAML ({what})"
