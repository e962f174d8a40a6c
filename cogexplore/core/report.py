"""``cogexplore report DIR``: tables and figures over a sweep's episode records.

Writes into ``DIR/report/`` (or ``--out``): ``table.md`` and ``table.csv`` in the shape of the
paper's Table 1 (per task and method: direct path, success, timeouts, path length median with a
bootstrap 95% CI and mean, SPL, time, LLM calls, tokens, cost), ``significance.md`` (Mann-Whitney U
on path length between methods per task), ``failures.md`` (failure causes), ``boxplots_<scene>.png``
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
from cogexplore.core.results import ResultStore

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


def summarise(records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (task, method)."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        groups[(r["task"], method_of(r))].append(r)
    rows = []
    for (task, method), recs in sorted(groups.items()):
        paths = np.array([r["path_length_m"] for r in recs], dtype=float)
        lo, hi = bootstrap_median_ci(paths)
        llm = [r.get("llm") or {} for r in recs]
        rows.append(
            {
                "task": task,
                "scene": recs[0].get("scene", "?"),
                "method": method,
                "episodes": len(recs),
                "direct_path_m": float(np.median([r["direct_path_m"] for r in recs])),
                "success_rate": float(np.mean([bool(r["success"]) for r in recs])),
                "timeouts": int(sum(bool(r["timeout"]) for r in recs)),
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
                "fallbacks": int(sum(r.get("fallbacks", 0) for r in recs)),
            }
        )
    return rows


COLUMNS = [
    ("task", "Task", "{}"),
    ("method", "Method", "{}"),
    ("episodes", "N", "{}"),
    ("direct_path_m", "Direct path (m)", "{:.1f}"),
    ("success_rate", "Success", "{:.0%}"),
    ("timeouts", "Timeouts", "{}"),
    ("path_median_m", "Path median (m)", "{:.1f}"),
    ("path_ci", "95% CI", "{}"),
    ("path_mean_m", "Path mean (m)", "{:.1f}"),
    ("spl", "SPL", "{:.2f}"),
    ("time_median_s", "Time median (s)", "{:.0f}"),
    ("llm_calls_mean", "LLM calls", "{:.1f}"),
    ("tokens_mean", "Tokens", "{:.0f}"),
    ("cost_usd_total", "Cost ($)", "{:.4f}"),
]


def table_markdown(rows: list[dict[str, Any]]) -> str:
    out = io.StringIO()
    out.write("| " + " | ".join(title for _, title, _ in COLUMNS) + " |\n")
    out.write("|" + "---|" * len(COLUMNS) + "\n")
    for row in rows:
        cells = []
        for key, _, fmt in COLUMNS:
            if key == "path_ci":
                cells.append(f"[{row['path_ci_low_m']:.1f}, {row['path_ci_high_m']:.1f}]")
            else:
                cells.append(fmt.format(row[key]))
        out.write("| " + " | ".join(cells) + " |\n")
    return out.getvalue()


def table_csv(rows: list[dict[str, Any]]) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0].keys()))
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def significance_markdown(records: list[dict[str, Any]]) -> str:
    """Two-sided Mann-Whitney U on path length for every pair of methods within a task."""
    from scipy.stats import mannwhitneyu

    by_task: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for r in records:
        by_task[r["task"]][method_of(r)].append(float(r["path_length_m"]))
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


def failures_markdown(records: list[dict[str, Any]]) -> str:
    counts: dict[str, Counter] = defaultdict(Counter)
    for r in records:
        counts[method_of(r)][r.get("failure_cause") or "success"] += 1
    causes = sorted({c for cnt in counts.values() for c in cnt})
    lines = ["| Method | " + " | ".join(causes) + " |", "|---|" + "---|" * len(causes)]
    for method, cnt in sorted(counts.items()):
        lines.append(f"| {method} | " + " | ".join(str(cnt.get(c, 0)) for c in causes) + " |")
    return "\n".join(lines) + "\n"


def boxplots(records: list[dict[str, Any]], out_dir: Path) -> list[Path]:
    """Path length per method per task, one figure per scene (the paper's box-plot figure)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    by_scene: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        by_scene[r.get("scene", "?")].append(r)
    for scene, recs in sorted(by_scene.items()):
        tasks = sorted({r["task"] for r in recs})
        methods = sorted({method_of(r) for r in recs})
        fig, axes = plt.subplots(1, len(tasks), figsize=(max(4.0, 3.2 * len(tasks)), 3.6), squeeze=False)
        for ax, task in zip(axes[0], tasks):
            data = [[r["path_length_m"] for r in recs if r["task"] == task and method_of(r) == m] for m in methods]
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


def trajectory_figures(records: list[dict[str, Any]], out_dir: Path) -> list[Path]:
    """Bird's-eye overlays per task: one trajectory per method (its lowest seed), drawn by the
    episode's own environment plugin rebuilt from the stored config (the paper's appendix views)."""
    from cogexplore.core.pipeline import task_from_config
    from cogexplore.core.registry import registry

    written = []
    by_task: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        if r.get("config") and r.get("trajectory"):
            by_task[r["task"]].append(r)
    for task_name, recs in sorted(by_task.items()):
        first: dict[str, dict[str, Any]] = {}
        for r in sorted(recs, key=lambda r: r.get("seed", 0)):
            first.setdefault(method_of(r), r)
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
    records = load_records(directory)
    out_dir = Path(out) if out else Path(directory) / "report"
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = summarise(records)
    (out_dir / "table.md").write_text(table_markdown(rows))
    (out_dir / "table.csv").write_text(table_csv(rows))
    (out_dir / "significance.md").write_text(significance_markdown(records))
    (out_dir / "failures.md").write_text(failures_markdown(records))
    boxplots(records, out_dir)
    trajectory_figures(records, out_dir)
    if replays:
        from cogexplore.core.replay import write_replays

        chosen = replay_order(records)
        write_replays(chosen[:max_replays] if max_replays is not None else chosen, out_dir / "replays")
    return out_dir


def replay_order(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Episodes in the order replays are written, so that a ``--max-replays`` cap keeps a spread:
    the lowest seed of every (task, method) first (methods interleaved within a task), then the
    second-lowest, and so on."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        groups[(r["task"], method_of(r))].append(r)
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
