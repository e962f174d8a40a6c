"""``cogexplore plugins --check`` on third-party distributions whose code loads but whose shipped
data does not: a selector whose YAML is missing from its config package, one with no config
entry point at all, config and prompt entry points naming unusable packages, and a YAML that does
not fit the plugin's Config.

The distributions are made on disk (a package plus its ``.dist-info`` with ``entry_points.txt``)
and put on ``PYTHONPATH``, which is all ``importlib.metadata`` needs to find them.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

SELECTOR = '''
from dataclasses import dataclass
from cogexplore.core.interfaces import Selector
from cogexplore.core.types import Decision


@dataclass
class Config:
    reach_m: float = 10.0


class {cls}(Selector):
    Config = Config

    def select(self, context):
        return Decision(candidate=context.candidates[0], justification="first")
'''


def make_dist(site: Path, dist: str, package: str, entry_points: str, files: dict[str, str]) -> None:
    for rel, text in {f"{package}/__init__.py": "", **files}.items():
        path = site / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    info = site / f"{dist.replace('-', '_')}-0.1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1.0\n")
    (info / "entry_points.txt").write_text(textwrap.dedent(entry_points))


def check(site: Path, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(site), "HYDRA_FULL_ERROR": "0", "COGEXPLORE_DEBUG": "0"}
    code = "import sys; from cogexplore.core.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run([sys.executable, "-c", code, "plugins", "--check"], capture_output=True, text=True,
                          cwd=cwd, env=env)


def row(out: str, kind: str, name: str) -> str:
    rows = [ln for ln in out.splitlines() if ln.split()[:2] == [kind, name]]
    assert len(rows) == 1, out
    return rows[0]


def test_loading_plugins_with_unusable_data_are_reported(tmp_path):
    site = tmp_path / "site"
    # YAML missing from the config package the distribution declares.
    make_dist(site, "cogexplore-missing-yaml", "missing_yaml", """
        [cogexplore.selector]
        missing_yaml = missing_yaml.sel:MissingYaml
        [cogexplore.conf]
        missing_yaml = missing_yaml.conf
        """, {"missing_yaml/sel.py": SELECTOR.format(cls="MissingYaml"), "missing_yaml/conf/__init__.py": "",
              "missing_yaml/conf/selector/other.yaml": "name: other\n"})
    # No cogexplore.conf entry point at all.
    make_dist(site, "cogexplore-no-conf", "no_conf", """
        [cogexplore.selector]
        no_conf = no_conf.sel:NoConf
        """, {"no_conf/sel.py": SELECTOR.format(cls="NoConf")})
    # A YAML that is found but does not fit the plugin's Config.
    make_dist(site, "cogexplore-bad-key", "bad_key", """
        [cogexplore.selector]
        bad_key = bad_key.sel:BadKey
        [cogexplore.conf]
        bad_key = bad_key.conf
        """, {"bad_key/sel.py": SELECTOR.format(cls="BadKey"), "bad_key/conf/__init__.py": "",
              "bad_key/conf/selector/bad_key.yaml": "name: bad_key\nreach: 3\n"})
    # Config and prompt entry points that name packages which do not exist / have no templates/.
    make_dist(site, "cogexplore-ghost-data", "ghost_data", """
        [cogexplore.conf]
        ghost = ghost_data.nowhere
        [cogexplore.prompts]
        ghost = ghost_data
        """, {})
    # A healthy one, so that the check is seen to tell them apart.
    make_dist(site, "cogexplore-fine", "fine", """
        [cogexplore.selector]
        fine = fine.sel:Fine
        [cogexplore.conf]
        fine = fine.conf
        """, {"fine/sel.py": SELECTOR.format(cls="Fine"), "fine/conf/__init__.py": "",
              "fine/conf/selector/fine.yaml": "name: fine\nreach_m: 3\n"})

    out = check(site, tmp_path)
    assert out.returncode == 1, out.stdout + out.stderr

    missing = row(out.stdout, "selector", "missing_yaml")
    assert "NO: loads, but cogexplore-missing-yaml ships no config file selector/missing_yaml.yaml" in missing
    assert "not in its config package 'missing_yaml.conf'" in missing

    no_conf = row(out.stdout, "selector", "no_conf")
    assert "NO: loads, but cogexplore-no-conf ships no config file selector/no_conf.yaml" in no_conf
    assert "declares no 'cogexplore.conf' entry point" in no_conf

    bad_key = row(out.stdout, "selector", "bad_key")
    assert "NO: config file selector/bad_key.yaml of cogexplore-bad-key" in bad_key
    assert "unknown config key 'reach'" in bad_key

    ghost_conf = row(out.stdout, "conf", "ghost")
    assert "NO: config package 'ghost_data.nowhere' of cogexplore-ghost-data cannot be imported" in ghost_conf
    ghost_prompts = row(out.stdout, "prompts", "ghost")
    assert "NO: prompt templates package 'ghost_data' of cogexplore-ghost-data has no templates/ directory" in ghost_prompts

    assert row(out.stdout, "selector", "fine").rstrip().endswith("yes")
    assert row(out.stdout, "conf", "fine").rstrip().endswith("yes")
    assert row(out.stdout, "selector", "nearest_frontier").rstrip().endswith("yes")


def test_listing_without_check_shows_data_sources_and_imports_nothing(tmp_path):
    site = tmp_path / "site"
    make_dist(site, "cogexplore-ghost-data", "ghost_data", """
        [cogexplore.conf]
        ghost = ghost_data.nowhere
        """, {"ghost_data/__init__.py": "raise RuntimeError('imported')\n"})
    env = {**os.environ, "PYTHONPATH": str(site)}
    code = "import sys; from cogexplore.core.cli import main; sys.exit(main(['plugins']))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr
    assert "cogexplore-ghost-data" in row(out.stdout, "conf", "ghost")
