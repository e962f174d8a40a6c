"""Progress bars: one per episode (simulated time, decisions) and one per sweep (episodes, ETA).

Both stay quiet when stderr is not a terminal or ``CI`` is set, so logs and CI output stay clean.
"""

from __future__ import annotations

import math
import os
import sys
import time
from typing import Any


def enabled() -> bool:
    return sys.stderr.isatty() and not os.environ.get("CI")


class EpisodeProgress:
    """Advances with each decision record: simulated seconds out of the limit."""

    def __init__(self, label: str, time_limit_s: float) -> None:
        self.bar = None
        if enabled():
            from tqdm import tqdm

            self.bar = tqdm(total=math.ceil(time_limit_s), desc=label, unit="sim-s", leave=False, file=sys.stderr)

    def update(self, record: dict[str, Any]) -> None:
        if self.bar is not None:
            self.bar.n = min(self.bar.total, int(record.get("time_s", 0)))
            self.bar.set_postfix(decisions=record.get("step", 0) + 1, refresh=False)
            self.bar.refresh()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def sweep_size(overrides: list[str]) -> int | None:
    """Number of jobs a basic sweep over ``overrides`` launches (None if it cannot tell)."""
    try:
        from hydra.core.override_parser.overrides_parser import OverridesParser

        total = 1
        for o in OverridesParser.create().parse_overrides(overrides):
            if o.is_sweep_override():
                total *= len(list(o.sweep_string_iterator()))
        return total
    except Exception:
        return None


try:
    from hydra.experimental.callback import Callback
except ImportError:  # pragma: no cover - hydra is a dependency
    Callback = object  # type: ignore[assignment,misc]


class SweepProgress(Callback):
    """Hydra callback printing 'episodes done / total, ETA' after each job of a multirun."""

    def on_multirun_start(self, config: Any, **kwargs: Any) -> None:
        params = config.hydra.sweeper.get("params") or {}
        overrides = list(config.hydra.overrides.task) + [f"{k}={v}" for k, v in params.items()]
        self.total = sweep_size(overrides)
        self.done = 0
        self.t0 = time.perf_counter()

    def on_job_end(self, config: Any, job_return: Any, **kwargs: Any) -> None:
        if not hasattr(self, "t0"):
            return  # a joblib/Ray worker process: the parent tracks progress
        self.done += 1
        if not enabled():
            return
        elapsed = time.perf_counter() - self.t0
        if self.total:
            eta = elapsed / self.done * (self.total - self.done)
            print(f"[sweep] {self.done}/{self.total} episodes, {elapsed:.0f} s elapsed, ETA {eta:.0f} s", file=sys.stderr)
        else:
            print(f"[sweep] {self.done} episodes, {elapsed:.0f} s elapsed", file=sys.stderr)
