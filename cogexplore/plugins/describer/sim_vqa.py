"""Simulated VQA describer: the paper's question flow, answered from what the cameras really show.

In ``reset(task)`` the questions are fixed for the episode: the two starter questions plus 3–5
written by the LLM from the ``vqa_questions`` prompt (a fixed set without an LLM). Each
``describe`` answers every question from the simulator's instance and region layers (see
:mod:`.scene_facts`), optionally corrupting answers at a seeded hallucination rate, and compresses
the answers into a short description.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cogexplore.core.interfaces import Describer, PluginContext
from cogexplore.core.types import Description, LLMUsage, Observation, Task
from cogexplore.plugins.describer import scene_facts as sf
from cogexplore.plugins.describer.questions import (
    QuestionSet,
    QuestionSettings,
    compress_answers,
    generate_questions,
)


@dataclass
class SimVQAConfig(QuestionSettings):
    """Simulated VQA settings (plus the question settings)."""

    # An instance needs at least this many visible pixels (over all cameras) to be "seen".
    min_object_pixels: int = 40
    # Instances whose nearest visible point is farther than this (m) are not seen.
    max_range_m: float = 8.0
    # Regions covering less than this share of the region pixels are not mentioned.
    min_region_share: float = 0.1
    # Most object classes listed in the prominent-features answer.
    max_listed_objects: int = 6
    # Probability that an answer is corrupted (presence flipped, wrong room, invented object...).
    hallucination_rate: float = 0.0
    # Objects a hallucinated answer may invent.
    hallucination_objects: list[str] = field(
        default_factory=lambda: ["plant", "window", "sofa", "fire extinguisher", "table", "door", "bookshelf"]
    )
    # Room types a hallucinated answer may claim.
    hallucination_regions: list[str] = field(
        default_factory=lambda: [
            "kitchen",
            "living room",
            "warehouse",
            "classroom",
            "office",
            "hallway",
            "lobby",
        ]
    )


class SimVQADescriber(Describer):
    """Scene descriptions from simulated VQA answers (instance/region ground truth + noise)."""

    Config = SimVQAConfig

    def __init__(self, config: SimVQAConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        if not 0.0 <= self.config.hallucination_rate <= 1.0:
            raise ValueError(f"hallucination_rate must be in [0, 1], got {self.config.hallucination_rate}")
        self.question_set: QuestionSet | None = None
        self._pending_usage: LLMUsage | None = None
        self._pending_reason: str | None = None
        self._task_name: str | None = None
        self._rng = self.rng("hallucinate")

    def reset(self, task: Task) -> None:
        self._rng = self.rng("hallucinate")
        self.question_set = generate_questions(self.config, task, self.context.llm, self.context.prompts)
        self._task_name = task.name
        # The question-writing call is accounted with (and its fallback reported on) the first description.
        self._pending_usage = self.question_set.usage
        self._pending_reason = self.question_set.fallback_reason if self.context.llm is not None else None

    @property
    def questions(self) -> list[str]:
        return list(self.question_set.questions) if self.question_set else []

    def describe(self, observation: Observation, task: Task) -> Description:
        if self.question_set is None or self._task_name != task.name:
            self.reset(task)
        c = self.config
        facts = sf.scene_facts(observation, c.min_object_pixels, c.max_range_m, c.min_region_share)
        answers = [self.answer(q, facts) for q in self.questions]
        usage = self._pending_usage or LLMUsage()
        reason = self._pending_reason
        self._pending_usage, self._pending_reason = None, None
        return Description(
            text=compress_answers(answers, c.max_words),
            questions=self.questions,
            answers=answers,
            usage=usage,
            fallback_reason=reason,
        )

    # -- answering -------------------------------------------------------------------------------
    def answer(self, question: str, facts: sf.SceneFacts) -> str:
        """One VQA answer to ``question`` from ``facts`` (hallucinated at the configured rate)."""
        kind, phrase = sf.classify(question)
        hallucinate = (
            self.config.hallucination_rate > 0 and self._rng.random() < self.config.hallucination_rate
        )
        regions = [t for t, _ in facts.regions]
        objects = facts.ranked()
        if kind == "presence":
            found, found_regions = self._presence(phrase, facts)
            openings = facts.openings if sf.asks_about_doors(phrase) and not found else []
            if hallucinate:
                if found or found_regions or openings:
                    found, found_regions, openings = [], [], []
                else:
                    camera = str(self._rng.choice(["front", "left", "right"]))
                    found = [
                        sf.SeenObject(
                            sf.alternatives(phrase)[0] if sf.alternatives(phrase) else phrase,
                            1,
                            1,
                            camera_pixels={camera: 1},
                        )
                    ]
            return sf.answer_presence(phrase or "such thing", found, found_regions, openings)
        if kind == "count":
            found = facts.matching(phrase)
            if hallucinate:
                n = max(0, sum(o.count for o in found) + int(self._rng.choice([-1, 1])))
                found = [sf.SeenObject(found[0].label if found else phrase, n)] if n else []
            return sf.answer_count(phrase, found)
        if kind in ("setting", "room"):
            if hallucinate:
                regions = [str(self._rng.choice(self.config.hallucination_regions))]
            return sf.answer_setting(regions) if kind == "setting" else sf.answer_room(regions)
        if hallucinate:
            present = {o.label for o in objects}
            pool = [o for o in self.config.hallucination_objects if o not in present]
            if pool:
                fake = str(self._rng.choice(pool))
                camera = str(self._rng.choice(["front", "left", "right"]))
                objects = [sf.SeenObject(fake, 1, 10**9, camera_pixels={camera: 1}), *objects]
        return sf.answer_prominent(objects, self.config.max_listed_objects, facts.openings)

    @staticmethod
    def _presence(phrase: str, facts: sf.SceneFacts) -> tuple[list[sf.SeenObject], list[str]]:
        found: list[sf.SeenObject] = []
        regions: list[str] = []
        for alt in sf.alternatives(phrase) or [phrase]:
            found.extend(o for o in facts.matching(alt) if o not in found)
            regions.extend(r for r in facts.region_matching(alt) if r not in regions)
        return found, regions
