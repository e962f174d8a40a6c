"""Episode metrics: Success, SPL, SoftSPL (habitat conventions) and path bookkeeping."""

from __future__ import annotations

import numpy as np


def spl(success: bool, shortest_m: float, path_m: float) -> float:
    """Success weighted by normalised inverse path length (Anderson et al., 2018)."""
    if not success or shortest_m <= 0:
        return 0.0
    return float(shortest_m / max(path_m, shortest_m))


def soft_spl(initial_distance_m: float, final_distance_m: float, shortest_m: float, path_m: float) -> float:
    """SoftSPL: progress towards the goal (1 - d_final/d_initial) weighted like SPL."""
    if initial_distance_m <= 0 or shortest_m <= 0 or not np.isfinite(final_distance_m):
        return 0.0
    progress = min(1.0, max(0.0, 1.0 - final_distance_m / initial_distance_m))
    return float(progress * shortest_m / max(path_m, shortest_m))

