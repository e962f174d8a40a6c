"""The ``cogexplore`` command.

Subcommands that are not Hydra overrides are dispatched here before Hydra sees the arguments:

    cogexplore plugins [--check] [SLOT]   list installed plugins (imports nothing unless --check)
    cogexplore report DIR [--out OUT]      tables, box plots and replays over a sweep directory

Everything else is handed to the Hydra application: ``cogexplore selector=llm task=fe2``,
``cogexplore -m seed='range(5)'``, ``cogexplore --help``. Set ``COGEXPLORE_DEBUG=1`` to see full
tracebacks instead of one-line errors.
"""

from __future__ import annotations

import argparse
import os
import sys

from cogexplore.core.errors import CogExploreError


def plugins_command(argv: list[str]) -> int:
    """List every slot's plugins: name, source distribution and (with --check) whether it loads."""
    from cogexplore.core.interfaces import SLOTS
    from cogexplore.core.registry import registry

    parser = argparse.ArgumentParser(prog="cogexplore plugins", description=plugins_command.__doc__)
    parser.add_argument("slot", nargs="?", choices=SLOTS, help="only this slot")
    parser.add_argument("--check", action="store_true", help="import each plugin and report whether it loads")
    args = parser.parse_args(argv)

    slots = [args.slot] if args.slot else list(SLOTS)
    rows = [("SLOT", "NAME", "DISTRIBUTION", "TARGET", "LOADS" if args.check else "")]
    failures = 0
    for slot in slots:
        specs = registry.specs(slot)
        if not specs:
            rows.append((slot, "(none)", "", "", ""))
        for spec in specs:
            dist = f"{spec.distribution} {spec.version}".strip()
            status = ""
            if args.check:
                problem = registry.check(slot, spec.name)
                status = "yes" if problem is None else f"NO: {problem}"
                failures += problem is not None
            rows.append((slot, spec.name, dist, spec.target, status))
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r[:4], widths)) + ("  " + r[4] if r[4] else ""))
    if not args.check:
        print("\n(run 'cogexplore plugins --check' to import each plugin and report whether it loads)")
    return 1 if failures else 0


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = os.environ.get("COGEXPLORE_DEBUG", "") not in ("", "0")
    try:
        if argv and argv[0] == "plugins":
            return plugins_command(argv[1:])
        if argv and argv[0] == "report":
            from cogexplore.core.report import report_command

            return report_command(argv[1:])
        # Anything else is a Hydra command line.
        from cogexplore.core import app

        sys.argv = [sys.argv[0] if sys.argv else "cogexplore"] + argv
        app.hydra_main()
        return 1 if app.FAILED_JOBS else 0
    except CogExploreError as e:
        if debug:
            raise
        print(f"cogexplore: error: {e}", file=sys.stderr)
        return 1
