"""The privileged reference: follow the ground-truth shortest path to the target.

Its episode path length is the A* direct path of the paper's table (what the other strategies are
compared against).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cogexplore.core.interfaces import SelectionContext, Selector
from cogexplore.core.planning import path_length
from cogexplore.core.types import Candidate, CandidateKind, Decision
from cogexplore.plugins.selector._geometry import nearest_unvisited


@dataclass
class OracleConfig:
    """Settings of the oracle baseline."""

    # xy radius (m) for the fallback when the ground truth has no path: nearest unvisited point.
    visited_radius_m: float = 1.0
    # Cut the path where it first enters the success region (``GroundTruth.first_success_along``,
    # the query the loop stops the motion with), so the planned length is the length driven.
    trim_to_success: bool = True


class OracleSelector(Selector):
    """Reads ``context.ground_truth`` and hands the loop the ground-truth shortest path.

    The decision's ``path`` is ``ground_truth.shortest_path(robot xyz)``, cut where it first enters
    the success region (``trim_to_success``): the loop drives it as is.
    Its ``candidate`` (for logs, memory and the contract that a candidate comes from the list) is
    the candidate nearest to the path's end; only when the candidate list is empty is it a
    synthetic ``Candidate(number=0, kind=OBJECT, label=<target>)`` at the path's end. If the ground
    truth has no path (target unreachable from here) the oracle falls back to the nearest
    unvisited candidate and says so in ``fallback_reason``.
    """

    Config = OracleConfig
    requires_ground_truth = True

    def select(self, context: SelectionContext) -> Decision:
        gt = context.ground_truth
        if gt is None:
            raise ValueError("oracle: the loop passed no ground truth (requires_ground_truth is set)")
        path = gt.shortest_path(context.pose.xyz)
        if path is None or len(path) == 0:
            if not context.candidates:
                raise ValueError("oracle: no ground-truth path and no candidates")
            c, why = nearest_unvisited(list(context.candidates), context, self.config.visited_radius_m)
            return Decision(
                candidate=c,
                justification="ground truth has no path from here; " + why,
                fallback_reason="ground truth shortest_path returned None",
                extras={"rule": "fallback"},
            )
        path = np.asarray(path, dtype=float)
        if self.config.trim_to_success:
            path = self._trim(path, gt)
        end = path[-1]
        length = path_length(path)
        if context.candidates:
            xy = np.array([c.xyz[:2] for c in context.candidates], dtype=float)
            d = np.linalg.norm(xy - end[None, :2], axis=1)
            i = int(np.argmin(d))
            cand = context.candidates[i]
            note = f"point {cand.number} is the candidate nearest its end ({d[i]:.1f} m from it)"
        else:
            z = float(end[2]) if end.shape[0] > 2 else 0.0
            cand = Candidate(
                number=0,
                kind=CandidateKind.OBJECT,
                xyz=(float(end[0]), float(end[1]), z),
                label=context.task.target,
                distance=context.pose.distance_to(end[:3]),
                path_length=length,
            )
            note = "no candidates were offered: a synthetic point at its end stands in"
        return Decision(
            candidate=cand,
            justification=(
                f"oracle: following the ground-truth shortest path to the {context.task.target} "
                f"({length:.1f} m, {len(path)} waypoints); {note}"
            ),
            path=path,
            extras={"rule": "ground_truth", "path_length_m": round(length, 3)},
        )

    def _trim(self, path: np.ndarray, gt) -> np.ndarray:
        """``path`` up to its first point inside the success region (unchanged if none)."""
        s = gt.first_success_along(path)
        if s is None:
            return path
        seg = np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        if len(seg) == 0 or s >= cum[-1]:
            return path
        k = min(int(np.searchsorted(cum, s, side="right")) - 1, len(seg) - 1)
        f = 0.0 if seg[k] <= 0 else (s - cum[k]) / seg[k]
        p = path[k] + f * (path[k + 1] - path[k])
        return np.vstack([path[: k + 1], p[None, :]])
