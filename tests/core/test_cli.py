"""The cogexplore command: subcommand dispatch, lazy start-up, one-line errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from cogexplore.core.interfaces import SLOTS

ENV = {**os.environ, "HYDRA_FULL_ERROR": "0", "COGEXPLORE_DEBUG": "0"}


def cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    code = "import sys; from cogexplore.core.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=cwd, env=ENV)


PROBE = r"""
import json, sys
from cogexplore.core.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
loaded = sorted(m for m in sys.modules if m.startswith("cogexplore.plugins.") or m == "litellm")
print("MODULES=" + json.dumps(loaded))
"""


def imported_modules(*args: str, cwd=None) -> list[str]:
    out = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True, cwd=cwd, env=ENV)
    line = [ln for ln in out.stdout.splitlines() if ln.startswith("MODULES=")]
    assert line, out.stdout + out.stderr
    return json.loads(line[-1][len("MODULES="):])


def test_plugins_lists_every_slot_with_its_builtins():
    out = cli("plugins")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    for slot in SLOTS:
        assert any(ln.split()[:1] == [slot] and "cogexplore" in ln for ln in lines), f"no {slot} row"
    assert any(ln.split()[:2] == ["selector", "nearest_frontier"] for ln in lines)


def test_plugins_check_reports_that_builtins_load():
    out = cli("plugins", "--check")
    rows = [ln for ln in out.stdout.splitlines() if ln.split()[:1] and ln.split()[0] in SLOTS]
    assert rows and all(ln.rstrip().endswith("yes") for ln in rows), out.stdout
    assert out.returncode == 0


def test_listing_and_help_import_no_plugin_module(tmp_path):
    assert imported_modules("plugins", cwd=tmp_path) == []
    assert imported_modules("--help", cwd=tmp_path) == []


def test_unknown_selector_lists_the_available_ones_without_a_traceback(tmp_path):
    out = cli("selector=nope", cwd=tmp_path)
    assert out.returncode != 0
    assert "Traceback" not in out.stderr + out.stdout
    assert "nope" in out.stderr and "nearest_frontier" in out.stderr


def test_misspelt_plugin_key_names_the_key(tmp_path):
    out = cli("+selector.no_such_setting=3", cwd=tmp_path)
    assert out.returncode != 0
    assert "Traceback" not in out.stderr
    assert "no_such_setting" in out.stderr and "selector=" in out.stderr


def test_unknown_plugin_name_inside_a_config_lists_the_available_ones(tmp_path):
    out = cli("selector.name=nope", cwd=tmp_path)
    assert out.returncode != 0 and "Traceback" not in out.stderr
    assert "no selector plugin named 'nope'" in out.stderr and "nearest_frontier" in out.stderr
