"""The code fingerprint in episode keys and records: changed code reruns, identical code skips."""

from __future__ import annotations

import os
import shutil
import sys

from double_episodes import episode_cfg, register_doubles

from cogexplore.core import results
from cogexplore.core.app import run_from_config
from cogexplore.core.registry import PluginSpec, Registry, registry
from cogexplore.core.results import (
    ResultStore,
    code_fingerprint,
    config_key,
    config_key_of,
    episode_key,
    latest_per_episode,
    source_fingerprint,
    source_roots,
)
from cogexplore.testing.doubles import DOUBLES

_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc")


def _copy_tree(dest, wheel_layout=False):
    """cogexplore's installed trees copied under ``dest``; in a wheel, conf/ and prompts/ sit inside
    the package directory."""
    roots = source_roots()
    pkg = dest / "cogexplore"
    shutil.copytree(roots["cogexplore"], pkg, ignore=_IGNORE)
    if wheel_layout:
        copies = {"cogexplore": pkg, "cogexplore/conf": pkg / "conf", "cogexplore/prompts": pkg / "prompts"}
    else:
        copies = {"cogexplore": pkg, "cogexplore/conf": dest / "conf", "cogexplore/prompts": dest / "prompts"}
    for name in ("cogexplore/conf", "cogexplore/prompts"):
        shutil.copytree(roots[name], copies[name], ignore=_IGNORE, dirs_exist_ok=True)
    return copies


def test_source_fingerprint_sees_content_only_and_an_edited_plugin(tmp_path):
    installed = source_fingerprint(source_roots())
    copy = _copy_tree(tmp_path / "editable")
    assert source_fingerprint(copy) == installed  # same files elsewhere: same hash
    assert source_fingerprint(_copy_tree(tmp_path / "wheel", wheel_layout=True)) == installed

    plugin = copy["cogexplore"] / "plugins" / "selector" / "vefep.py"
    os.utime(plugin, (1, 1))  # an mtime is not a change
    (copy["cogexplore"] / "plugins" / "__pycache__").mkdir(exist_ok=True)
    (copy["cogexplore"] / "plugins" / "__pycache__" / "x.cpython-311.pyc").write_bytes(b"cache")
    (copy["cogexplore"] / "NOTES.md").write_text("documentation is not code\n")
    assert source_fingerprint(copy) == installed

    plugin.write_text(plugin.read_text() + "\n# an edit\n")
    edited = source_fingerprint(copy)
    assert edited != installed
    prompt = copy["cogexplore/prompts"] / "templates" / "explore.j2"
    prompt.write_text(prompt.read_text() + " ")
    assert source_fingerprint(copy) not in (installed, edited)  # shipped prompt templates count too


def test_rerun_skips_identical_code_and_reruns_changed_code(tmp_path, monkeypatch):
    register_doubles()
    try:
        cfg = episode_cfg()
        first = run_from_config(cfg, tmp_path / "run1", store_dir=tmp_path)
        code = first["code"]
        assert code["source_sha"] == results.installed_source_sha()
        assert code["cogexplore_version"] and code["distributions"]
        assert first["config_key"] == config_key(first["config"])
        assert first["key"] == episode_key(first["config"], code) != first["config_key"]

        quiet = episode_cfg()
        quiet.output = {"topdown_png": False, "save_prompts": False}
        assert run_from_config(quiet, tmp_path / "run2", store_dir=tmp_path).get("skipped")

        monkeypatch.setattr(results, "installed_source_sha", lambda: "edited-source")
        again = run_from_config(cfg, tmp_path / "run3", store_dir=tmp_path)
        assert not again.get("skipped")
        assert again["key"] != first["key"] and again["config_key"] == first["config_key"]
        assert again["code"]["source_sha"] == "edited-source"

        kept, dropped = latest_per_episode(ResultStore(tmp_path).records())
        assert dropped == 1 and [r["key"] for r in kept] == [again["key"]]
    finally:
        for slot in DOUBLES:
            registry.unregister(slot, "double")


def _third_party(version, target):
    def source(group):
        if group == "cogexplore.selector":
            return [PluginSpec("selector", "ext", target, distribution="ext-plugins", version=version)]
        return []

    return Registry(source)


def test_third_party_plugin_version_and_module_enter_the_fingerprint(tmp_path, monkeypatch):
    module = f"ext_plugin_{tmp_path.name.replace('-', '_')}"
    source = tmp_path / f"{module}.py"
    source.write_text("class Ext:\n    pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    cfg = {"seed": 0, "selector": {"name": "ext"}, "output": {}}

    code = code_fingerprint(cfg, registry=_third_party("1.0", f"{module}:Ext"))
    assert code["distributions"] == {"ext-plugins": "1.0"} and module in code["modules"]
    assert module not in sys.modules  # looked up, not imported
    bumped = code_fingerprint(cfg, registry=_third_party("1.1", f"{module}:Ext"))
    assert episode_key(cfg, bumped) != episode_key(cfg, code)

    os.utime(source, (1, 1))
    results._module_sha.cache_clear()
    assert code_fingerprint(cfg, registry=_third_party("1.0", f"{module}:Ext")) == code
    source.write_text("class Ext:\n    edited = True\n")
    results._module_sha.cache_clear()
    edited = code_fingerprint(cfg, registry=_third_party("1.0", f"{module}:Ext"))
    assert edited["modules"][module] != code["modules"][module]
    assert episode_key(cfg, edited) != episode_key(cfg, code)


def test_records_of_older_code_get_their_config_key_from_their_config():
    config = {"seed": 2, "selector": {"name": "vefep"}, "output": {"topdown_png": True}}
    old = {"key": "k-old", "config": config}  # before records carried config_key and code
    assert config_key_of(old) == config_key(config) == config_key({**config, "output": {}})
    assert config_key_of({"key": "k-bare"}) == "k-bare"
    newer = {"key": "k-new", "config_key": config_key(config), "run": {"finished": 5.0}}
    kept, dropped = latest_per_episode([newer, old])
    assert dropped == 1 and [r["key"] for r in kept] == ["k-new"]
