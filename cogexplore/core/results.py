"""Writing an episode's outputs: the decision log as it happens, the result record atomically."""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import sys
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np


def _default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating,)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if hasattr(obj, "value"):  # enums
        return obj.value
    raise TypeError(f"cannot serialise {type(obj).__name__}")


def _plain(obj: Any) -> Any:
    """``obj`` as JSON-ready Python values in one pass: numpy arrays and scalars as lists and
    numbers, enums as their values, inf/nan as None (JSON has neither), dict keys as JSON writes
    them (so ``sort_keys`` orders them as strings)."""
    if isinstance(obj, float):
        return float(obj) if math.isfinite(obj) else None
    if obj is None or isinstance(obj, (str, int)):
        return obj
    if isinstance(obj, dict):
        return {k if isinstance(k, str) else json.dumps(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    return _plain(_default(obj))


def dumps(obj: Any, **kw: Any) -> str:
    return json.dumps(_plain(obj), **kw)


def write_json_atomic(path: Path, obj: Any) -> None:
    """Write JSON so that readers see either the old file or the complete new one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(dumps(obj, indent=2, sort_keys=True))
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class DecisionLog:
    """Appends one JSON line per decision and flushes it, so a killed run keeps what it did."""

    def __init__(self, path: Path, save_prompts: bool = True) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.save_prompts = save_prompts
        self._f = open(self.path, "w")

    def write(self, record: dict[str, Any]) -> None:
        if not self.save_prompts:
            record = {k: v for k, v in record.items() if k != "prompt"}
        self._f.write(dumps(record, sort_keys=True) + "\n")
        self._f.flush()

    def close(self) -> None:
        self._f.close()


#: Top-level config sections that do not change what an episode does (where it writes, how it logs).
NON_IDENTITY_KEYS = ("output", "results", "hydra")


def _hash(obj: Any) -> str:
    blob = json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def config_key(resolved_cfg: Mapping[str, Any]) -> str:
    """A hash of the resolved config minus output settings: *which* episode, whatever code ran it.

    Scene, task, every plugin's settings (hence the method and its noise), the LLM, the seed and the
    time limit all enter it. Two runs of different code share it, so it is what matches the same
    episode across code versions (``benchmarks/compare_runs.py``, the report's de-duplication).
    """
    return _hash({k: v for k, v in resolved_cfg.items() if k not in NON_IDENTITY_KEYS})


def episode_key(resolved_cfg: Mapping[str, Any], code: Mapping[str, Any]) -> str:
    """The store's identity of an episode: its config (as in :func:`config_key`) *and* the code that
    ran it (:func:`code_fingerprint`), so a rerun after a code change reruns every episode while a
    rerun of identical code skips finished ones."""
    return _hash({"config": {k: v for k, v in resolved_cfg.items() if k not in NON_IDENTITY_KEYS},
                  "code": dict(code)})


def config_key_of(record: Mapping[str, Any]) -> str:
    """A record's :func:`config_key`: stored since records carry one; computed from the stored
    config for older records (their ``key`` was exactly this hash); else the record's ``key``."""
    if record.get("config_key"):
        return str(record["config_key"])
    if isinstance(record.get("config"), Mapping):
        return config_key(record["config"])
    return str(record.get("key", ""))


def latest_per_episode(records: Iterable[Mapping[str, Any]]) -> tuple[list[dict[str, Any]], int]:
    """One record per :func:`config_key_of` (the most recently finished one) and the number of
    older records of the same episodes that were dropped (runs of earlier code kept in the store)."""
    best: dict[str, dict[str, Any]] = {}
    dropped = 0
    for rec in records:
        ck = config_key_of(rec)
        old = best.get(ck)
        if old is not None:
            dropped += 1
            if _finished(rec) < _finished(old):
                continue
        best[ck] = dict(rec)
    return list(best.values()), dropped


def _finished(record: Mapping[str, Any]) -> float:
    run = record.get("run")
    value = run.get("finished") if isinstance(run, Mapping) else None
    return float(value) if isinstance(value, (int, float)) else 0.0


# -- the code that ran ---------------------------------------------------------------------------

#: Files of cogexplore's installed tree that decide what an episode does (code, configs, prompt
#: templates, scenes); documentation and caches are left out.
SOURCE_SUFFIXES = frozenset({".py", ".yaml", ".yml", ".json", ".j2", ".txt", ".html", ".js", ".css"})


def source_roots() -> dict[str, Path]:
    """cogexplore's installed trees by their name inside the package: the package itself and the
    ``conf/`` and ``prompts/`` trees shipped as ``cogexplore.conf`` and ``cogexplore.prompts``
    (outside the package directory in an editable install, inside it in a wheel)."""
    import importlib

    roots = {}
    for name in ("cogexplore", "cogexplore.conf", "cogexplore.prompts"):
        module = importlib.import_module(name)
        roots[name.replace(".", "/")] = Path(module.__file__).resolve().parent
    return roots


def source_fingerprint(roots: Mapping[str, Path]) -> str:
    """A hash over every source file below ``roots`` (a name for each tree → its directory), by
    relative path and content: modification times, caches and the install location do not enter
    it. A tree nested inside another root (conf/ in a wheel) is hashed once, under its own name."""
    resolved = {name: Path(d).resolve() for name, d in roots.items()}
    entries: list[tuple[str, Path]] = []
    for name, root in resolved.items():
        nested = [d for other, d in resolved.items() if other != name and d != root and d.is_relative_to(root)]
        for dirpath, dirnames, filenames in os.walk(root):
            here = Path(dirpath)
            dirnames[:] = sorted(d for d in dirnames if not d.startswith(".") and d != "__pycache__"
                                 and (here / d) not in nested)
            for fn in filenames:
                path = here / fn
                if not fn.startswith(".") and path.suffix in SOURCE_SUFFIXES:
                    entries.append((f"{name}/{path.relative_to(root).as_posix()}", path))
    digest = hashlib.sha256()
    for rel, path in sorted(entries):
        try:
            content = path.read_bytes()
        except FileNotFoundError:  # removed while we walked: no longer part of the code
            continue
        digest.update(rel.encode() + b"\0" + hashlib.sha256(content).digest())
    return digest.hexdigest()[:16]


@functools.lru_cache(maxsize=1)
def installed_source_sha() -> str:
    """:func:`source_fingerprint` of the cogexplore that is running, computed once per process."""
    return source_fingerprint(source_roots())


def _module_file(module: str) -> Path | None:
    """The source file of ``module`` without importing it (only its parent packages, as Python must)."""
    import importlib.util

    loaded = sys.modules.get(module)
    origin = getattr(loaded, "__file__", None) if loaded is not None else None
    if origin is None:
        try:
            spec = importlib.util.find_spec(module)
        except (ImportError, ValueError):
            return None
        origin = spec.origin if spec is not None else None
    return Path(origin).resolve() if origin and origin not in ("built-in", "frozen") else None


@functools.lru_cache(maxsize=None)
def _module_sha(path: Path) -> str:
    """The content hash of one plugin module's file, once per process."""
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    except OSError:
        return "?"


def code_fingerprint(resolved_cfg: Mapping[str, Any], registry: Any = None) -> dict[str, Any]:
    """What code runs the episode ``resolved_cfg`` describes, known before it runs:

    - ``cogexplore_version`` and ``source_sha`` (:func:`installed_source_sha`: cogexplore's own code,
      built-in plugins, configs and prompt templates);
    - ``distributions``: the version of every distribution providing one of the pipeline's plugins
      (read from the registry's entry-point metadata; nothing is imported);
    - ``modules``: the content hash of each plugin module that lives outside cogexplore's tree (a
      third-party or in-process plugin), so that editing an editable-installed plugin also counts.

    A slot without a plugin name is left out; building the pipeline reports it.
    """
    from cogexplore import __version__
    from cogexplore.core.interfaces import SLOTS
    from cogexplore.core.registry import registry as default_registry

    reg = registry or default_registry
    roots = list(source_roots().values())
    distributions: dict[str, str] = {}
    modules: dict[str, str] = {}
    for slot in SLOTS:
        node = resolved_cfg.get(slot)
        name = node.get("name") if isinstance(node, Mapping) else None
        if not name:
            continue
        spec = reg.spec(slot, str(name))
        distributions[spec.distribution] = spec.version
        module = spec.target.partition(":")[0]
        if module == "cogexplore" or module.startswith("cogexplore."):
            continue  # in source_sha; looking its file up would import its packages
        path = _module_file(module)
        if path is None:
            modules[module] = "?"
        elif not any(path.is_relative_to(r) for r in roots):
            modules[module] = _module_sha(path)
    return {"cogexplore_version": __version__, "source_sha": installed_source_sha(),
            "distributions": distributions, "modules": modules}


class ResultStore:
    """One JSON record per finished episode, ``<dir>/episodes/<key>.json``, written atomically.

    A record exists only once its episode finished, so a killed sweep leaves no partial record and a
    rerun runs exactly the episodes that are missing.
    """

    def __init__(self, directory: Path) -> None:
        self.dir = Path(directory)
        self.episodes = self.dir / "episodes"

    def path(self, key: str) -> Path:
        return self.episodes / f"{key}.json"

    def get(self, key: str) -> dict[str, Any] | None:
        try:
            record = json.loads(self.path(key).read_text())
        except (OSError, ValueError):
            return None
        return record if isinstance(record, dict) and record.get("key") == key else None

    def put(self, key: str, record: dict[str, Any]) -> None:
        write_json_atomic(self.path(key), {**record, "key": key})

    def records(self) -> list[dict[str, Any]]:
        out = []
        for p in sorted(self.episodes.glob("*.json")):
            rec = self.get(p.stem)
            if rec is not None:
                out.append(rec)
        return out
