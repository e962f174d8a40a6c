"""The exploration loop: one episode, read top to bottom.

    observe → map update → detect → describe → generate candidates → select (with memory)
    → plan and drive toward the chosen point, sensing every ``sense_every_m`` metres and
      interrupting when the target is detected along the way
    → until the target is found or the mission clock runs out.

Core owns the loop, the mission clock and the metrics; plugins are strategies that receive data
and return data. While the episode runs, the loop asks the ground truth one thing only: where the
stretch about to be driven enters the success region (``GroundTruth.first_success_along``), so a
successful episode stops exactly there. Everything else it knows (distances, the target's place)
scores the episode after it ended. Ground truth is never handed to a strategy, except to a selector
that declares ``requires_ground_truth``; only such a selector may hand the loop its own path.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cogexplore.core.errors import PluginError
from cogexplore.core.interfaces import GroundTruth, SelectionContext
from cogexplore.core.metrics import soft_spl, spl
from cogexplore.core.pipeline import LoopConfig, Pipeline
from cogexplore.core.planning import path_length, plan_path
from cogexplore.core.types import (
    Candidate,
    Decision,
    Description,
    EpisodeResult,
    LLMUsage,
    ObjectPoint,
    Observation,
    Task,
)

#: Consecutive decisions whose waypoint could not be reached before the episode counts as stuck.
MAX_FAILED_LEGS = 8
#: A leg that ends blocked after less than this much motion counts as a failed leg.
MIN_PROGRESS_M = 0.1
#: Waypoints the robot failed to reach are withheld from the selector for this many decisions...
FAILED_MEMORY = 10
#: ... together with every candidate within this distance of them.
FAILED_RADIUS_M = 0.75


@dataclass
class MissionClock:
    """Simulated mission time: motion time from the environment, plus charged compute time."""

    limit_s: float
    time_s: float = 0.0

    def advance(self, seconds: float) -> None:
        self.time_s += max(0.0, float(seconds))

    @property
    def expired(self) -> bool:
        return self.time_s >= self.limit_s


@dataclass
class Episode:
    """Everything one episode produced: the scored result and the per-decision log."""

    result: EpisodeResult
    decisions: list[dict[str, Any]] = field(default_factory=list)
    trajectory: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))


DecisionCallback = Callable[[dict[str, Any]], None]
#: An observer of every sensing step: the observation, once the mapper and the detector have taken it
#: in, and the mission-clock time (s). It only reads: what it does never reaches the episode.
SenseCallback = Callable[[Observation, float], None]


class _Run:
    """State of one running episode; `run_episode` is the public entry point."""

    def __init__(
        self,
        pipeline: Pipeline,
        task: Task,
        time_limit_s: float,
        loop: LoopConfig,
        charge_llm_latency: bool,
        on_decision: DecisionCallback | None,
        on_sense: SenseCallback | None = None,
    ) -> None:
        self.p = pipeline
        self.task = task
        self.loop = loop
        self.charge_llm_latency = charge_llm_latency
        self.on_decision = on_decision
        self.on_sense = on_sense
        self.clock = MissionClock(time_limit_s)
        self.usage = LLMUsage()
        self.labels: list[str] = list(task.labels) or [task.target]
        self.trajectory: list[np.ndarray] = []
        self.travelled_m = 0.0
        self.success = False
        self.fallbacks = 0
        self.records: list[dict[str, Any]] = []
        self.interrupted_tracks: set[int] = set()
        self.interrupts_to_false_tracks = 0
        self.label_fallback: str | None = None
        #: (record, robot xyz, chosen xyz, planned length) of each driven decision, scored at the end.
        self.to_score: list[tuple[dict[str, Any], np.ndarray, np.ndarray, float]] = []

    # -- sensing ---------------------------------------------------------------------------------
    def sense(self, obs: Observation) -> None:
        self.obs = obs
        self.trajectory.append(obs.pose.xyz)
        if obs.lidar is not None:
            self.p.mapper.integrate(obs.lidar)
        self.p.detector.detect(obs, self.labels)
        if self.on_sense is not None:
            self.on_sense(obs, self.clock.time_s)

    def charge(self, usage: LLMUsage) -> None:
        self.usage.add(usage)
        if self.charge_llm_latency:
            self.clock.advance(usage.latency_s)

    def target_track(self) -> ObjectPoint | None:
        """The most confident un-visited track of the goal label above the interrupt threshold."""
        goal = self.labels[0]
        best = None
        for track in self.p.detector.object_points():
            if track.label != goal or track.track_id in self.interrupted_tracks:
                continue
            if track.confidence >= self.loop.interrupt_confidence and (best is None or track.confidence > best.confidence):
                best = track
        return best

    # -- driving ---------------------------------------------------------------------------------
    def drive(self, path_xy: np.ndarray, record: dict[str, Any], interruptible: bool = True) -> float:
        """Drive along ``path_xy`` in sensing chunks; re-plan to a target detection if one appears
        (unless not ``interruptible``). Returns the distance driven.
        """
        path = _from_here(path_xy, self.obs.pose.xyz)
        leg = 0.0
        heading_to_track: int | None = None if interruptible else -1
        while path.shape[0] >= 2 and not self.success and not self.clock.expired:
            chunk = self.loop.sense_every_m
            # Success is looked for along the stretch about to be driven, and the motion stops where
            # it is first reached; the sensing schedule itself never depends on the goal.
            reach = self.gt.first_success_along(_prefix(path, chunk))
            move = self.p.env.move_along(path, chunk if reach is None else reach)
            self.travelled_m += move.distance_m
            leg += move.distance_m
            self.clock.advance(move.elapsed_s)
            if reach is not None and not move.blocked and move.distance_m >= reach - 1e-6:
                self.success = True
                # The episode ends here: the final pose is recorded, nothing senses it.
                self.obs = move.observation
                self.trajectory.append(move.observation.pose.xyz)
                break
            self.sense(move.observation)
            if move.blocked:
                record["events"].append({"event": "blocked", "time_s": round(self.clock.time_s, 2)})
                break
            path = _remaining(path, self.obs.pose.xyz, move.distance_m)
            if heading_to_track is None:
                track = self.target_track()
                if track is not None:
                    new_path = plan_path(self.p.mapper.traversability(), self.obs.pose.xy, track.xyz[:2])
                    if new_path is not None:
                        heading_to_track = track.track_id
                        self.interrupted_tracks.add(track.track_id)
                        path = _from_here(new_path, self.obs.pose.xyz)
                        self.interrupt = (
                            f"While driving to point {record['choice']}, the detector reported a "
                            f"{track.label} (confidence {track.confidence:.2f}) at "
                            f"({track.xyz[0]:.1f}, {track.xyz[1]:.1f}, {track.xyz[2]:.1f}); the robot "
                            f"interrupted its route and went to it."
                        )
                        record["events"].append(
                            {"event": "interrupt", "track": track.to_dict(), "time_s": round(self.clock.time_s, 2)}
                        )
                        continue
            if move.reached_end or (self.loop.max_leg_m > 0 and leg >= self.loop.max_leg_m):
                break
        if heading_to_track is not None and heading_to_track >= 0 and not self.success:
            self.interrupts_to_false_tracks += 1
        record["travelled_m"] = round(leg, 3)
        return leg

    # -- one episode -----------------------------------------------------------------------------
    def run(self) -> Episode:
        p = self.p
        wall0 = time.perf_counter()
        for plugin_reset in (p.mapper.reset, p.candidates.reset, p.detector.reset, p.memory.reset):
            plugin_reset()
        p.describer.reset(self.task)
        p.selector.reset(self.task)
        first = p.env.reset(self.task)
        self.gt: GroundTruth = p.env.ground_truth()
        self.interrupt: str | None = None
        self.sense(first)
        if self.gt.first_success_along(first.pose.xyz[None, :]) is not None:
            self.success = True

        description: Description | None = None
        failed_legs = 0
        failed: list[np.ndarray] = []  # recent waypoints the robot could not reach
        failure_cause: str | None = None
        step = 0
        while not self.success and not self.clock.expired and step < self.loop.max_decisions:
            if step % max(1, self.loop.describe_every) == 0:
                description = p.describer.describe(self.obs, self.task)
                self.charge(description.usage)
                if step == 0:
                    self.generate_labels(description)
            candidates = _withhold(p.candidates.generate(self.obs.pose, p.mapper, p.detector.object_points()), failed)
            if not candidates:
                failure_cause = "exploration exhausted (no reachable candidates)"
                break
            context = SelectionContext(
                task=self.task,
                step=step,
                time_s=self.clock.time_s,
                pose=self.obs.pose,
                candidates=candidates,
                objects=p.detector.object_points(),
                labels=list(self.labels),
                description=description,
                memory=p.memory.recall(),
                interrupt=self.interrupt,
                mapper=p.mapper,
                visited=np.array(self.trajectory),
                ground_truth=self.gt if p.selector.requires_ground_truth else None,
            )
            decision = p.selector.select(context)
            _check_decision(decision, candidates, p.selector, p.names.get("selector"))
            self.charge(decision.usage)
            if decision.fallback_reason:
                self.fallbacks += 1
            memory_entry = self.record_memory(decision, context)
            self.clock.advance(self.loop.decision_overhead_s)
            record = self.decision_record(step, context, decision, memory_entry)
            self.interrupt = None

            path = decision.path
            if path is None:
                path = plan_path(p.mapper.traversability(), self.obs.pose.xy, np.asarray(decision.candidate.xyz)[:2])
            driven = 0.0
            if path is None or path.shape[0] < 2:
                record["events"].append({"event": "unreachable"})
            else:
                record["planned_m"] = round(path_length(path), 3)
                self.to_score.append((record, self.obs.pose.xyz, np.asarray(decision.candidate.xyz, dtype=float),
                                      path_length(path)))
                # A selector that supplies its own complete path (the oracle) is not interrupted.
                driven = self.drive(path, record, interruptible=decision.path is None)
            if driven < MIN_PROGRESS_M and not self.success:
                failed_legs += 1
                failed = (failed + [np.asarray(decision.candidate.xyz, dtype=float)])[-FAILED_MEMORY:]
                # Even a failed leg costs a little time, so a stuck episode still ends.
                self.clock.advance(1.0)
            else:
                failed_legs = 0
            self.emit(record)
            step += 1
            if failed_legs >= MAX_FAILED_LEGS:
                failure_cause = "stuck (waypoints unreachable)"
                break

        return self.finish(step, failure_cause, wall0)

    def record_memory(self, decision: Decision, context: SelectionContext) -> Any:
        """Let the memory keep the decision, charging whatever LLM calls it made (compression)."""
        llm = self.p.context.llm
        before = dataclasses.replace(llm.total_usage) if llm is not None and hasattr(llm, "total_usage") else None
        entry = self.p.memory.record(decision, context)
        if before is not None:
            spent = dataclasses.replace(llm.total_usage)
            for f in dataclasses.fields(LLMUsage):
                setattr(spent, f.name, getattr(spent, f.name) - getattr(before, f.name))
            self.charge(spent)
        return entry

    def generate_labels(self, description: Description) -> None:
        if self.p.context.llm is None:
            return
        from cogexplore.core.labels import generate_labels

        result = generate_labels(self.task, description.text, self.p.context.llm, self.p.context.prompts)
        self.charge(result.usage)
        self.labels = list(result.labels)
        self.label_fallback = result.fallback_reason

    def regret(self, here: np.ndarray, chosen: np.ndarray, planned_m: float) -> float | None:
        """Extra geodesic distance a choice implied versus the oracle's (scoring, after the episode)."""
        d_here = self.gt.geodesic_distance(here)
        d_there = self.gt.geodesic_distance(chosen)
        if not (math.isfinite(d_here) and math.isfinite(d_there)):
            return None
        return round(planned_m + d_there - d_here, 3)

    def decision_record(self, step: int, context: SelectionContext, decision: Decision, memory_entry: Any) -> dict[str, Any]:
        d = decision
        return {
            "step": step,
            "time_s": round(self.clock.time_s, 2),
            "pose": [round(v, 3) for v in (context.pose.x, context.pose.y, context.pose.z, context.pose.yaw)],
            "labels": context.labels,
            "description": context.description.text if context.description else None,
            "description_fallback": context.description.fallback_reason if context.description else None,
            "labels_fallback": self.label_fallback if step == 0 else None,
            "questions": context.description.questions if context.description else [],
            "objects": [o.to_dict() for o in context.objects],
            "candidates": [c.to_dict() for c in context.candidates],
            "memory": [m.to_dict() for m in context.memory],
            "interrupt": context.interrupt,
            "choice": d.choice,
            "chosen": d.candidate.to_dict(),
            "justification": d.justification,
            "environment": d.environment,
            "raw_reply": d.raw_reply,
            "prompt": d.prompt,
            "template": d.template,
            "prompt_hash": d.prompt_hash,
            "usage": _usage_dict(d.usage),
            "fallback_reason": d.fallback_reason,
            "memory_entry": memory_entry.to_dict() if memory_entry is not None else None,
            "extras": d.extras,
            "trajectory_index": len(self.trajectory) - 1,
            "events": [],
        }

    def emit(self, record: dict[str, Any]) -> None:
        self.records.append(record)
        if self.on_decision is not None:
            self.on_decision(record)

    def finish(self, decisions: int, failure_cause: str | None, wall0: float) -> Episode:
        """Score the episode that just ended: the ground truth's distances are read from here on."""
        traj = np.array(self.trajectory)
        for record, here, chosen, planned_m in self.to_score:
            record["regret_m"] = self.regret(here, chosen, planned_m)
        initial_distance = self.gt.geodesic_distance(self.trajectory[0])
        final_distance = self.gt.geodesic_distance(self.obs.pose.xyz)
        direct = self.gt.direct_path_m
        timeout = not self.success and self.clock.expired
        if self.success:
            failure_cause = None
        elif failure_cause is None:
            failure_cause = self.classify_failure(timeout, decisions)
        result = EpisodeResult(
            task=self.task.name,
            scene=self.task.scene,
            selector=self.p.names.get("selector", type(self.p.selector).__name__),
            seed=self.p.context.seed,
            success=self.success,
            timeout=timeout,
            path_length_m=self.travelled_m,
            sim_time_s=self.clock.time_s,
            direct_path_m=direct,
            spl=spl(self.success, direct, self.travelled_m),
            soft_spl=soft_spl(initial_distance, 0.0 if self.success else final_distance, direct, self.travelled_m),
            final_distance_m=0.0 if self.success else final_distance,
            decisions=decisions,
            llm=self.usage,
            fallbacks=self.fallbacks,
            failure_cause=failure_cause,
            wall_time_s=time.perf_counter() - wall0,
            trajectory=[[round(float(v), 3) for v in row] for row in traj],
        )
        return Episode(result=result, decisions=self.records, trajectory=traj)

    def classify_failure(self, timeout: bool, decisions: int) -> str:
        target = self.gt.target_xyz
        # Only tracks of the target's own label count: a chair detected next to it is not a sighting.
        target_labels = {self.task.target.strip().lower(), self.labels[0].strip().lower()}
        saw_target = any(
            t.label.strip().lower() in target_labels and float(np.linalg.norm(t.xyz[:2] - target[:2])) < 2.0
            for t in self.p.detector.object_points()
        )
        if self.interrupts_to_false_tracks >= 3:
            return "false-positive loop"
        if saw_target:
            return "saw target but did not reach it"
        if decisions >= self.loop.max_decisions:
            return "decision limit reached"
        return "timeout exploring (never saw target)" if timeout else "never saw target"


def run_episode(
    pipeline: Pipeline,
    task: Task,
    *,
    time_limit_s: float = 2700.0,
    loop: LoopConfig | None = None,
    charge_llm_latency: bool | None = None,
    on_decision: DecisionCallback | None = None,
    on_sense: SenseCallback | None = None,
) -> Episode:
    """Run one episode of ``task`` with ``pipeline``; ``on_decision`` sees each decision record,
    ``on_sense`` each sensing step (:data:`SenseCallback`).

    ``charge_llm_latency``: True/False, or None (``auto``) for "charge when a model is in use"
    (:func:`uses_model`). Records reach ``on_decision`` as decisions finish; their ``regret_m``
    is scored once the episode ended and is in the returned :attr:`Episode.decisions`.
    """
    charge = uses_model(pipeline) if charge_llm_latency is None else bool(charge_llm_latency)
    return _Run(pipeline, task, time_limit_s, loop or LoopConfig(), charge, on_decision, on_sense).run()


def uses_model(pipeline: Pipeline) -> bool:
    """Whether the episode's choices wait on a model: the run has an LLM client (selector, describer,
    label generation and memory compression all use it), or the selector, describer or memory
    declares ``uses_model = True`` (a plugin bringing its own model)."""
    if pipeline.context.llm is not None:
        return True
    return any(bool(getattr(plugin, "uses_model", False))
               for plugin in (pipeline.selector, pipeline.describer, pipeline.memory))


def _check_decision(decision: Decision, candidates: list[Candidate], selector: Any, name: str | None = None) -> None:
    who = f"selector {name or type(selector).__name__} ({type(selector).__name__})"
    if decision.path is not None:
        # A path of its own bypasses every candidate check: only a reference that reads the ground
        # truth (the oracle) may hand one over.
        if not getattr(selector, "requires_ground_truth", False):
            raise PluginError(
                f"{who} returned its own path (Decision.path), which only a selector declaring "
                f"requires_ground_truth may do; return a candidate instead"
            )
        return
    if decision.candidate not in candidates:
        raise PluginError(
            f"{who} returned a candidate that is not in the list it was given "
            f"(number {decision.candidate.number})"
        )


def _withhold(candidates: list[Candidate], failed: list[np.ndarray]) -> list[Candidate]:
    """Drop candidates near waypoints that just failed, renumbering the rest from 1.

    If that would leave nothing, every candidate is offered again.
    """
    if not failed:
        return candidates
    bad = np.array([f[:2] for f in failed])
    keep = [c for c in candidates
            if np.min(np.linalg.norm(bad - np.asarray(c.xyz[:2]), axis=1)) > FAILED_RADIUS_M]
    if not keep or len(keep) == len(candidates):
        return candidates
    return [dataclasses.replace(c, number=i + 1) for i, c in enumerate(keep)]


def _usage_dict(u: LLMUsage) -> dict[str, Any]:
    return {
        "calls": u.calls,
        "prompt_tokens": u.prompt_tokens,
        "completion_tokens": u.completion_tokens,
        "cost_usd": round(u.cost_usd, 6),
        "latency_s": round(u.latency_s, 3),
        "cached_calls": u.cached_calls,
    }


def _from_here(path: np.ndarray, here: np.ndarray, snap_m: float = 0.5) -> np.ndarray:
    """A (K, 3) path that starts exactly at the robot: planners start at the robot's cell centre."""
    p = np.asarray(path, dtype=float)
    if p.ndim == 2 and p.shape[1] == 2:
        p = np.hstack([p, np.zeros((p.shape[0], 1))])
    start = np.array([here[0], here[1], p[0, 2]])
    if np.linalg.norm(p[0, :2] - start[:2]) <= snap_m:
        p = p.copy()
        p[0] = start
        return p
    return np.vstack([start, p])


def _prefix(path: np.ndarray, length_m: float) -> np.ndarray:
    """The first ``length_m`` of ``path`` (xy length), ending exactly there."""
    seg = np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    if length_m >= cum[-1]:
        return path
    k = int(np.searchsorted(cum, length_m, side="right")) - 1
    f = 0.0 if seg[k] <= 0 else (length_m - cum[k]) / seg[k]
    return np.vstack([path[: k + 1], path[k] + f * (path[k + 1] - path[k])])


def _remaining(path: np.ndarray, here: np.ndarray, travelled_m: float) -> np.ndarray:
    """The part of ``path`` still ahead after driving ``travelled_m`` along it, starting at ``here``."""
    seg = np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    k = int(np.searchsorted(cum, travelled_m, side="right"))
    rest = path[k:]
    start = np.array([here[0], here[1], path[0, 2] if path.shape[1] > 2 else 0.0])
    if rest.shape[0] == 0:
        return start[None, :]
    return np.vstack([start, rest])
