"""The oracle drives the A* direct path on every paper task, though the loop's sensing no longer
knows where the goal is: the motion stops where the success query says the region begins."""

from __future__ import annotations

import math

import pytest
from hydra import compose, initialize_config_module

from cogexplore.core.loop import run_episode
from cogexplore.core.pipeline import build_pipeline, loop_config, task_from_config
from cogexplore.core.types import Pose

PAPER_TASKS = ["fe1", "fe2", "fe3", "office_chair", "coffee_table", "whiteboard_eraser", "bookshelf"]
#: ``direct_path_m`` runs to the centre of the first success cell (10 cm grid); the region's edge
#: is at most half a cell diagonal before it.
CELL_HALF_DIAGONAL_M = 0.05 * math.sqrt(2)


@pytest.mark.parametrize("task", PAPER_TASKS)
def test_oracle_path_is_the_direct_path(task):
    with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"task={task}", "selector=oracle"])
    pipeline = build_pipeline(cfg)
    try:
        ep = run_episode(pipeline, task_from_config(cfg.task), loop=loop_config(cfg.loop))
        r = ep.result
        gt = pipeline.env.ground_truth()
        assert r.success and r.decisions == 1
        assert r.direct_path_m - CELL_HALF_DIAGONAL_M <= r.path_length_m <= r.direct_path_m + 1e-6
        end = ep.trajectory[-1]  # unrounded
        assert gt.is_success(Pose(float(end[0]), float(end[1])))
        # Sensing every sense_every_m (1 m) up to the stop, never more often near the goal.
        assert len(r.trajectory) == math.ceil(r.path_length_m / cfg.loop.sense_every_m) + 1
    finally:
        pipeline.close()
