"""``cogexplore report DIR``: tables and figures over a sweep's episode records.

Writes into ``DIR/report/`` (or ``--out``): ``table.md`` and ``table.csv`` in the shape of the
paper's Table 1 (one row per task, method and any other setting the records differ in — see
:class:`Grouping`: direct path, success, timeouts, path length median with a bootstrap 95% CI from
5 episodes on, and mean, SPL, time, fallback decisions, LLM calls, tokens, cost; the header names
the settings all rows share and the code that produced the records), ``settings.md`` (every shared
setting), ``significance.md`` (Mann-Whitney U on path length between rows per task), ``failures.md``
(failure causes), ``boxplots_<scene>.png``
(the paper's path-length box plots), ``trajectories_<task>.png`` (bird's-eye overlays of each
method's path) and, per episode with a decision log, a self-contained HTML decision replay under
``replays/``.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections import Counter, defaultdict
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from cogexplore.core.errors import CogExploreError
from cogexplore.core.results import NON_IDENTITY_KEYS, ResultStore, latest_per_episode

BOOTSTRAP_SAMPLES = 2000


def load_records(directory: Path) -> list[dict[str, Any]]:
    """Episode records of a sweep: the store's if it has one, else every ``result.json`` below."""
    directory = Path(directory)
    if not directory.is_dir():
        raise CogExploreError(f"report: {directory} is not a directory")
    store = ResultStore(directory)
    records = store.records() if store.episodes.is_dir() else []
    if not records:
        seen: dict[str, dict[str, Any]] = {}
        for path in sorted(directory.rglob("result.json")):
            try:
                rec = json.loads(path.read_text())
            except (OSError, ValueError) as e:
                raise CogExploreError(f"report: cannot read {path}: {e}") from None
            seen[rec.get("key") or str(path)] = rec
        records = list(seen.values())
    if not records:
        raise CogExploreError(f"report: no episode records (result.json) found under {directory}")
    return records


def method_of(record: dict[str, Any]) -> str:
    """A method's display name: the selector, plus the model for LLM selectors."""
    selector = (record.get("plugins") or {}).get("selector") or record.get("selector", "?")
    model = ((record.get("config") or {}).get("llm") or {}).get("model")
    return f"{selector}({model})" if model and selector == "llm" else selector


#: Config keys whose values are the replicates a row pools (the seed; the generated scene of a
#: procedural task), never split into rows.
REPLICATE_KEYS = ("seed", "task.scene_seed")
#: A value standing for a key a record's config does not have.
UNSET = "(unset)"


def flat_config(record: dict[str, Any]) -> dict[str, str]:
    """A record's config as ``dotted.key -> canonical JSON text``, without the sections that do
    not change what an episode does (output, results, hydra) and without :data:`REPLICATE_KEYS`.
    A record of older code without a config flattens to nothing."""
    out: dict[str, str] = {}

    def walk(prefix: str, node: Any) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                walk(f"{prefix}.{k}", v)
        else:
            out[prefix] = json.dumps(node, sort_keys=True, default=str)

    config = record.get("config")
    for k, v in (config.items() if isinstance(config, dict) else ()):
        if k not in NON_IDENTITY_KEYS:
            walk(str(k), v)
    for k in REPLICATE_KEYS:
        out.pop(k, None)
    return out


def _short(key: str) -> str:
    """A key as one overrides it: ``memory`` for ``memory.name`` (the slot's plugin)."""
    return key[: -len(".name")] if key.count(".") == 1 and key.endswith(".name") else key


def _show(key: str, value: str) -> str:
    """``key=value`` as one would override it: ``memory=full`` for ``memory.name``, strings unquoted."""
    return f"{_short(key)}={json.loads(value) if value.startswith(chr(34)) else value}"


class Grouping:
    """Which records a row pools: those of one task and method whose configs agree on every value
    except the replicates (:data:`REPLICATE_KEYS`), so a sweep over ``memory=``, a detector's noise
    or any other key gets one row per value.

    ``split_keys`` is a smallest-first choice of the config keys that separate such rows beyond task
    and method (a key whose value follows from the task, the method or an earlier key is left out,
    e.g. ``task.scene`` or the settings that come with ``memory=window``): they label the rows.
    ``shared`` holds every config value all records have in common.
    """

    def __init__(self, records: list[dict[str, Any]]) -> None:
        flats = [flat_config(r) for r in records]
        self._records = records  # keeps the ids below valid
        self._flats = {id(r): f for r, f in zip(records, flats)}
        keys = sorted(set().union(*flats)) if flats else []
        self.shared: dict[str, str] = {
            k: flats[0][k] for k in keys if all(k in f and f[k] == flats[0][k] for f in flats)
        }
        differing = [k for k in keys if k not in self.shared]
        # Plugin choices first (memory=full rather than the settings that come with it), then the rest.
        differing.sort(key=lambda k: (not (k.count(".") == 1 and k.endswith(".name")), k))
        current = [(r.get("task", "?"), method_of(r)) for r in records]
        blocks = len(set(current))
        chosen = []
        for k in differing:
            refined = [c + (f.get(k, UNSET),) for c, f in zip(current, flats)]
            if len(set(refined)) > blocks:
                current, blocks = refined, len(set(refined))
                chosen.append(k)
        self.split_keys: tuple[str, ...] = tuple(chosen)

    def _flat(self, record: dict[str, Any]) -> dict[str, str]:
        flat = self._flats.get(id(record))
        return flat if flat is not None else flat_config(record)

    def values(self, record: dict[str, Any]) -> tuple[str, ...]:
        flat = self._flat(record)
        return tuple(flat.get(k, UNSET) for k in self.split_keys)

    def settings(self, record: dict[str, Any]) -> str:
        """The row label's settings: ``key=value`` of each split key the record's config has."""
        return ", ".join(_show(k, v) for k, v in zip(self.split_keys, self.values(record)) if v != UNSET)

    def row(self, record: dict[str, Any]) -> tuple[str, str, tuple[str, ...]]:
        return record.get("task", "?"), method_of(record), self.values(record)

    def label(self, record: dict[str, Any]) -> str:
        """The method with the row's settings, as figures and the other tables name it."""
        settings = self.settings(record)
        return f"{method_of(record)} [{settings}]" if settings else method_of(record)

    def shared_summary(self) -> tuple[list[str], int]:
        """The compact list of shared settings (each slot's plugin, the model and the top-level
        values) and the number of further shared plugin settings."""
        compact = [_show(k, v) for k, v in self.shared.items()
                   if "." not in k or (k.count(".") == 1 and k.endswith(".name")) or k == "llm.model"]
        return compact, len(self.shared) - len(compact)


def bootstrap_median_ci(values: np.ndarray, seed: int = 0, level: float = 0.95) -> tuple[float, float]:
    if values.size == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    # Sorted first, so the interval depends on the values only, not on the order records were found.
    values = np.sort(np.asarray(values, dtype=float))
    samples = rng.choice(values, size=(BOOTSTRAP_SAMPLES, values.size), replace=True)
    medians = np.median(samples, axis=1)
    lo, hi = np.quantile(medians, [(1 - level) / 2, 1 - (1 - level) / 2])
    return float(lo), float(hi)


#: Fewer episodes than this and a bootstrap interval is little more than the data's range: not shown.
CI_MIN_EPISODES = 5
#: A row whose share of fallback decisions exceeds this is marked: the method named did not make them.
FALLBACK_WARN_SHARE = 0.10
FALLBACK_MARK = "\u26a0"


def summarise(records: Iterable[dict[str, Any]], grouping: Grouping | None = None) -> list[dict[str, Any]]:
    """One row per task, method and setting (see :class:`Grouping`)."""
    records = list(records)
    grouping = grouping or Grouping(records)
    groups: dict[tuple[str, str, tuple[str, ...]], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        groups[grouping.row(r)].append(r)
    rows = []
    for (task, method, _), recs in sorted(groups.items()):
        paths = np.array([r["path_length_m"] for r in recs], dtype=float)
        lo, hi = bootstrap_median_ci(paths) if len(recs) >= CI_MIN_EPISODES else (None, None)
        llm = [r.get("llm") or {} for r in recs]
        decisions = int(sum(r.get("decisions") or 0 for r in recs))
        known = all(isinstance(r.get("fallbacks"), int) for r in recs)  # older records may lack it
        fallbacks = int(sum(r["fallbacks"] for r in recs)) if known else None
        rows.append(
            {
                "task": task,
                "scene": recs[0].get("scene", "?"),
                "method": method,
                "settings": grouping.settings(recs[0]),
                "episodes": len(recs),
                "direct_path_m": float(np.median([r["direct_path_m"] for r in recs])),
                "success_rate": float(np.mean([bool(r["success"]) for r in recs])),
                "timeouts": int(sum(bool(r.get("timeout")) for r in recs)),
                "path_median_m": float(np.median(paths)),
                "path_ci_low_m": lo,
                "path_ci_high_m": hi,
                "path_mean_m": float(np.mean(paths)),
                "spl": float(np.mean([r["spl"] for r in recs])),
                "soft_spl": float(np.mean([r.get("soft_spl", 0.0) or 0.0 for r in recs])),
                "time_median_s": float(np.median([r["sim_time_s"] for r in recs])),
                "llm_calls_mean": float(np.mean([u.get("calls", 0) for u in llm])),
                "tokens_mean": float(np.mean([u.get("prompt_tokens", 0) + u.get("completion_tokens", 0) for u in llm])),
                "cost_usd_total": float(sum(u.get("cost_usd", 0.0) for u in llm)),
                "fallbacks": fallbacks,
                "decisions_total": decisions,
                "fallback_share": (fallbacks / decisions) if fallbacks is not None and decisions else None,
            }
        )
    return rows


COLUMNS = [
    ("task", "Task", "{}"),
    ("method", "Method", "{}"),
    ("settings", "Settings", "{}"),
    ("episodes", "N", "{}"),
    ("direct_path_m", "Direct path (m)", "{:.1f}"),
    ("success_rate", "Success", "{:.0%}"),
    ("timeouts", "Timeouts", "{}"),
    ("path_median_m", "Path median (m)", "{:.1f}"),
    ("path_ci", "95% CI", "{}"),
    ("path_mean_m", "Path mean (m)", "{:.1f}"),
    ("spl", "SPL", "{:.2f}"),
    ("time_median_s", "Time median (s)", "{:.0f}"),
    ("fallbacks", "Fallbacks", "{}"),
    ("llm_calls_mean", "LLM calls", "{:.1f}"),
    ("tokens_mean", "Tokens", "{:.0f}"),
    ("cost_usd_total", "Cost ($)", "{:.4f}"),
]


def fallback_flagged(row: dict[str, Any]) -> bool:
    share = row.get("fallback_share")
    return share is not None and share > FALLBACK_WARN_SHARE


def _cell(row: dict[str, Any], key: str, fmt: str) -> str:
    if key == "path_ci":
        if row["path_ci_low_m"] is None:
            return f"n<{CI_MIN_EPISODES}"
        return f"[{row['path_ci_low_m']:.1f}, {row['path_ci_high_m']:.1f}]"
    if key == "fallbacks":
        if row["fallbacks"] is None:
            return "?"
        cell = f"{row['fallbacks']}/{row['decisions_total']}"
        return f"{cell} {FALLBACK_MARK}" if fallback_flagged(row) else cell
    return fmt.format(row[key])


def table_markdown(rows: list[dict[str, Any]], header: list[str] | None = None) -> str:
    """The table, after the ``header`` lines (:func:`header_lines`), with a footnote for marked rows.

    The Settings column appears only when some rows differ by more than task and method.
    """
    columns = [c for c in COLUMNS if c[0] != "settings" or any(r.get("settings") for r in rows)]
    out = io.StringIO()
    for line in header or []:
        out.write(line + "\n\n")
    out.write("| " + " | ".join(title for _, title, _ in columns) + " |\n")
    out.write("|" + "---|" * len(columns) + "\n")
    for row in rows:
        out.write("| " + " | ".join(_cell(row, key, fmt) for key, _, fmt in columns) + " |\n")
    if any(fallback_flagged(r) for r in rows):
        out.write(f"\n{FALLBACK_MARK} more than {FALLBACK_WARN_SHARE:.0%} of this row's decisions were fallbacks "
                  "(Fallbacks = fallback decisions / decisions): the method named did not make them.\n")
    return out.getvalue()


def _code_label(record: dict[str, Any]) -> str:
    code = record.get("code")
    if not isinstance(code, dict):
        return "unrecorded (older records)"
    return f"cogexplore {code.get('cogexplore_version', '?')}, source {code.get('source_sha', '?')}"


def header_lines(records: list[dict[str, Any]], grouping: Grouping, superseded: int = 0) -> list[str]:
    """What a reader must know before the numbers: the settings every row shares, what a row
    pools, which code produced the records, and records left out."""
    compact, more = grouping.shared_summary()
    shared = ", ".join(compact) or "(none)"
    if more:
        shared += f"; and {more} further plugin settings (settings.md)"
    lines = [f"Shared by all rows: {shared}.",
             f"Each row pools its episodes over {', '.join(_replicates(records))}."
             + (f" Rows differ by task, method and {', '.join(_short(k) for k in grouping.split_keys)}."
                if grouping.split_keys else "")]
    codes = Counter(_code_label(r) for r in records)
    if len(codes) == 1:
        lines.append(f"Code: {next(iter(codes))}.")
    else:
        listed = "; ".join(f"{label} ({n} episodes)" for label, n in sorted(codes.items()))
        lines.append(f"{FALLBACK_MARK} these records come from {len(codes)} code versions: {listed}. "
                     "Rerun the sweep to bring every episode to the current code.")
    if superseded:
        lines.append(f"{superseded} older records of the same episodes (runs of earlier code) are left out; "
                     "each episode's most recent record is used.")
    return lines


def _replicates(records: list[dict[str, Any]]) -> list[str]:
    """The replicate keys some record's config has (``seed`` always)."""
    def has(config: Any, key: str) -> bool:
        for part in key.split("."):
            if not isinstance(config, dict) or part not in config:
                return False
            config = config[part]
        return True

    return [k for k in REPLICATE_KEYS if k == "seed" or any(has(r.get("config"), k) for r in records)]


def settings_markdown(grouping: Grouping) -> str:
    """Every config value all records share, and the keys that tell the rows apart."""
    lines = ["# Settings", "", "Rows differ by task, method"
             + (" and " + ", ".join(f"`{k}`" for k in grouping.split_keys) if grouping.split_keys else "")
             + f"; each pools {', '.join(REPLICATE_KEYS)}.", "", "| Setting shared by all rows | Value |", "|---|---|"]
    for k, v in grouping.shared.items():
        lines.append(f"| `{k}` | `{v}` |")
    return "\n".join(lines) + "\n"


def table_csv(rows: list[dict[str, Any]]) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0].keys()))
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def significance_markdown(records: list[dict[str, Any]], grouping: Grouping | None = None) -> str:
    """Two-sided Mann-Whitney U on path length for every pair of rows (method and settings) within a task."""
    from scipy.stats import mannwhitneyu

    grouping = grouping or Grouping(records)
    by_task: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for r in records:
        by_task[r["task"]][grouping.label(r)].append(float(r["path_length_m"]))
    lines = ["| Task | Method A | Method B | median A (m) | median B (m) | U | p |", "|---|---|---|---|---|---|---|"]
    for task, methods in sorted(by_task.items()):
        names = sorted(methods)
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                xa, xb = methods[a], methods[b]
                if len(xa) < 2 or len(xb) < 2:
                    continue
                u, p = mannwhitneyu(xa, xb, alternative="two-sided")
                lines.append(f"| {task} | {a} | {b} | {np.median(xa):.1f} | {np.median(xb):.1f} | {u:.1f} | {p:.3g} |")
    return "\n".join(lines) + "\n"


def failures_markdown(records: list[dict[str, Any]], grouping: Grouping | None = None) -> str:
    grouping = grouping or Grouping(records)
    counts: dict[str, Counter] = defaultdict(Counter)
    for r in records:
        counts[grouping.label(r)][r.get("failure_cause") or "success"] += 1
    causes = sorted({c for cnt in counts.values() for c in cnt})
    lines = ["| Method | " + " | ".join(causes) + " |", "|---|" + "---|" * len(causes)]
    for method, cnt in sorted(counts.items()):
        lines.append(f"| {method} | " + " | ".join(str(cnt.get(c, 0)) for c in causes) + " |")
    return "\n".join(lines) + "\n"


def boxplots(records: list[dict[str, Any]], out_dir: Path, grouping: Grouping | None = None) -> list[Path]:
    """Path length per method (and settings) per task, one figure per scene (the paper's box-plot figure)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    label = (grouping or Grouping(records)).label
    written = []
    by_scene: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        by_scene[r.get("scene", "?")].append(r)
    for scene, recs in sorted(by_scene.items()):
        tasks = sorted({r["task"] for r in recs})
        methods = sorted({label(r) for r in recs})
        fig, axes = plt.subplots(1, len(tasks), figsize=(max(4.0, 3.2 * len(tasks)), 3.6), squeeze=False)
        for ax, task in zip(axes[0], tasks):
            data = [[r["path_length_m"] for r in recs if r["task"] == task and label(r) == m] for m in methods]
            ax.boxplot([d if d else [math.nan] for d in data], showmeans=True, meanline=True)
            ax.set_xticks(range(1, len(methods) + 1), methods, rotation=35, ha="right", fontsize=8)
            direct = np.median([r["direct_path_m"] for r in recs if r["task"] == task])
            ax.axhline(direct, color="k", lw=1, ls="--", label="A* direct path")
            ax.set_title(task)
            ax.set_ylabel("path length (m)")
        axes[0][0].legend(fontsize=7, loc="upper left")
        fig.suptitle(f"Path length by method — {scene}")
        fig.tight_layout()
        path = out_dir / f"boxplots_{_safe(scene)}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def trajectory_figures(records: list[dict[str, Any]], out_dir: Path, grouping: Grouping | None = None) -> list[Path]:
    """Bird's-eye overlays per task: one trajectory per method (its lowest seed), drawn by the
    episode's own environment plugin rebuilt from the stored config (the paper's appendix views)."""
    from cogexplore.core.pipeline import task_from_config
    from cogexplore.core.registry import registry

    label = (grouping or Grouping(records)).label
    written = []
    by_task: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        if r.get("config") and r.get("trajectory"):
            by_task[r["task"]].append(r)
    for task_name, recs in sorted(by_task.items()):
        first: dict[str, dict[str, Any]] = {}
        for r in sorted(recs, key=lambda r: r.get("seed", 0)):
            first.setdefault(label(r), r)
        config = recs[0]["config"]
        try:
            env = registry.build("env", config["env"])
            env.reset(task_from_config(config["task"]))
        except CogExploreError:
            continue  # the environment plugin is not installed here: skip the figure, keep the report
        path = out_dir / f"trajectories_{_safe(task_name)}.png"
        overlay = {m: np.asarray(r["trajectory"])[:, :2] for m, r in sorted(first.items())}
        if env.render_topdown(path, overlay) is not None:
            written.append(path)
        env.close()
    return written


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


def write_report(directory: Path, out: Path | None = None, replays: bool = True,
                 max_replays: int | None = None) -> Path:
    """Write the whole report for the sweep under ``directory``; returns the report directory."""
    # A store rerun on changed code keeps the older records of the same episodes: count each once.
    records, superseded = latest_per_episode(load_records(directory))
    out_dir = Path(out) if out else Path(directory) / "report"
    out_dir.mkdir(parents=True, exist_ok=True)
    grouping = Grouping(records)
    rows = summarise(records, grouping)
    (out_dir / "table.md").write_text(table_markdown(rows, header_lines(records, grouping, superseded)))
    (out_dir / "table.csv").write_text(table_csv(rows))
    (out_dir / "settings.md").write_text(settings_markdown(grouping))
    (out_dir / "significance.md").write_text(significance_markdown(records, grouping))
    (out_dir / "failures.md").write_text(failures_markdown(records, grouping))
    boxplots(records, out_dir, grouping)
    trajectory_figures(records, out_dir, grouping)
    if replays:
        from cogexplore.core.replay import write_replays

        chosen = replay_order(records, grouping)
        write_replays(chosen[:max_replays] if max_replays is not None else chosen, out_dir / "replays")
    return out_dir


def replay_order(records: list[dict[str, Any]], grouping: Grouping | None = None) -> list[dict[str, Any]]:
    """Episodes in the order replays are written, so that a ``--max-replays`` cap keeps a spread:
    the lowest seed of every row (task, method and settings) first (rows interleaved within a
    task), then the second-lowest, and so on."""
    label = (grouping or Grouping(records)).label
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        groups[(r["task"], label(r))].append(r)
    ranked = []
    for (task, method), recs in groups.items():
        for rank, r in enumerate(sorted(recs, key=lambda r: r.get("seed", 0))):
            ranked.append(((rank, task, method), r))
    return [r for _, r in sorted(ranked, key=lambda x: x[0])]


def report_command(argv: list[str]) -> int:
    from cogexplore.core.cli import OneLineParser

    parser = OneLineParser(prog="cogexplore report", description="Tables and figures over a sweep directory.")
    parser.add_argument("directory", type=Path, help="a sweep (or run) directory holding episode records")
    parser.add_argument("--out", type=Path, default=None, help="where to write (default: DIRECTORY/report)")
    parser.add_argument("--no-replays", action="store_true", help="skip the per-episode HTML replays")
    parser.add_argument("--max-replays", type=int, default=None, help="write at most this many replays")
    args = parser.parse_args(argv)
    out_dir = write_report(args.directory, args.out, replays=not args.no_replays, max_replays=args.max_replays)
    print((out_dir / "table.md").read_text())
    print(f"report written to {out_dir}")
    return 0
