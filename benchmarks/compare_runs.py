"""Compare the episode records of two result stores (e.g. a protocol run before and after a change).

    python benchmarks/compare_runs.py /tmp/run_a /tmp/run_b

Episodes are matched by (task, selector, seed); for each pair the trajectory, path length, decision
count, success and simulated time must be equal. Prints the differing episodes and a summary line;
exits 1 when any shared episode differs.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

FIELDS = ("trajectory", "path_length_m", "decisions", "success", "sim_time_s")


def load(store: Path) -> dict[tuple, dict]:
    records = {}
    for path in sorted(Path(store, "episodes").glob("*.json")):
        r = json.loads(path.read_text())
        records[(r["task"], r["selector"], r["seed"])] = r
    return records


def compare(a: dict[tuple, dict], b: dict[tuple, dict]) -> tuple[list[str], int]:
    """(lines describing each differing episode, number of identical shared episodes)."""
    diffs, same = [], 0
    for key in sorted(set(a) & set(b)):
        bad = [f for f in FIELDS if a[key].get(f) != b[key].get(f)]
        if bad:
            diffs.append(f"DIFF {key}: {', '.join(bad)}")
        else:
            same += 1
    return diffs, same


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip())
        return 2
    a, b = load(Path(argv[0])), load(Path(argv[1]))
    diffs, same = compare(a, b)
    print("\n".join(diffs + [f"identical {same}, different {len(diffs)}, only in A {len(set(a) - set(b))}, "
                             f"only in B {len(set(b) - set(a))}"]))
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
