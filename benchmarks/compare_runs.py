"""Compare the episode records of two result stores (e.g. a protocol run before and after a change).

    python benchmarks/compare_runs.py /tmp/run_a /tmp/run_b

Episodes are matched by their config key: the ``config_key`` a record carries (the hash of the
resolved config minus output settings; for records of older code it is computed from the stored
``config``), not by the store key, which also hashes the code that ran, so that two runs of
different code never share one. Where a store holds several records of one episode (a rerun on
changed code into the same directory) its most recently finished record is used. For each pair the
trajectory, path length, decision count, success and simulated time must be equal.

Prints the differing and unmatched episodes and a summary line. Exits 0 only when both stores hold
the same episodes and every pair is identical; 1 when a pair differs, when either store has an
episode the other lacks, or when a store has no records (then nothing was compared); 2 on wrong usage.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from cogexplore.core.results import config_key_of, latest_per_episode

FIELDS = ("trajectory", "path_length_m", "decisions", "success", "sim_time_s")


class StoreError(Exception):
    """A store that cannot be compared (missing, empty, unreadable); the message names it."""


def load(store: Path) -> tuple[dict[str, dict], int]:
    """(records by config key, number of older records of the same episodes left out)."""
    episodes = Path(store, "episodes")
    if not episodes.is_dir():
        raise StoreError(f"{store}: no result store here (no episodes/ directory)")
    records = []
    for path in sorted(episodes.glob("*.json")):
        try:
            records.append(json.loads(path.read_text()))
        except (OSError, ValueError) as e:
            raise StoreError(f"{path}: unreadable record ({e})") from None
    if not records:
        raise StoreError(f"{store}: the store holds no episode records, so nothing can be compared")
    latest, superseded = latest_per_episode(records)
    return {config_key_of(r): r for r in latest}, superseded


def _name(record: dict) -> str:
    return f"{record.get('task')}/{record.get('selector')}/seed {record.get('seed')}"


def compare(a: dict[str, dict], b: dict[str, dict]) -> tuple[list[str], int]:
    """(lines describing each differing episode, number of identical shared episodes)."""
    diffs, same = [], 0
    for key in sorted(set(a) & set(b)):
        bad = [f for f in FIELDS if a[key].get(f) != b[key].get(f)]
        if bad:
            diffs.append(f"DIFF {_name(a[key])} ({key}): {', '.join(bad)}")
        else:
            same += 1
    return diffs, same


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip())
        return 2
    try:
        (a, old_a), (b, old_b) = load(Path(argv[0])), load(Path(argv[1]))
    except StoreError as e:
        print(f"compare_runs: error: {e}", file=sys.stderr)
        return 1
    diffs, same = compare(a, b)
    only_a, only_b = sorted(set(a) - set(b)), sorted(set(b) - set(a))
    lines = diffs + [f"ONLY IN A {_name(a[k])} ({k})" for k in only_a] + [f"ONLY IN B {_name(b[k])} ({k})" for k in only_b]
    lines.append(f"identical {same}, different {len(diffs)}, only in A {len(only_a)}, only in B {len(only_b)}"
                 + (f" (older records left out: A {old_a}, B {old_b})" if old_a or old_b else ""))
    print("\n".join(lines))
    if not set(a) & set(b):
        print("compare_runs: error: the two stores share no episode (matched by config key)", file=sys.stderr)
        return 1
    if only_a or only_b:
        print("compare_runs: error: the stores do not hold the same episodes", file=sys.stderr)
        return 1
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
