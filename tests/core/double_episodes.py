"""Composed-config stand-ins that run the exact test doubles through the real app code."""

from __future__ import annotations

from omegaconf import OmegaConf

from cogexplore.core.registry import registry
from cogexplore.testing.doubles import DEFAULT_TASK, DOUBLES, double_config


def task_cfg():
    return {"name": DEFAULT_TASK.name, "scene": DEFAULT_TASK.scene, "query": DEFAULT_TASK.query,
            "target": DEFAULT_TASK.target, "start": {"x": 2.0, "y": 2.0}, "labels": DEFAULT_TASK.labels}


def episode_cfg(**overrides):
    return OmegaConf.create(double_config(task=task_cfg(), time_limit_s=2700, loop={}, output={}, results={},
                                          **overrides))


def register_doubles():
    for slot, cls in DOUBLES.items():
        registry.register(slot, "double", cls)
