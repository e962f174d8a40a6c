"""Writing an episode's outputs: the decision log as it happens, the result record atomically."""

from __future__ import annotations

import json
import math
import os
import tempfile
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


def episode_key(resolved_cfg: dict[str, Any]) -> str:
    """A stable identity for an episode: a hash of its resolved config minus output settings.

    Scene, task, every plugin's settings (hence the method and its noise), the LLM, the seed and the
    time limit all enter it; two runs with the same key do the same thing.
    """
    import hashlib

    identity = {k: v for k, v in resolved_cfg.items() if k not in NON_IDENTITY_KEYS}
    blob = json.dumps(identity, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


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
