"""Serialised forms of the core types."""

from __future__ import annotations

import dataclasses
import json

import numpy as np

from cogexplore.core.results import dumps
from cogexplore.core.types import Candidate, CandidateKind


def test_candidate_to_dict_carries_every_field_rounded_and_json_ready():
    c = Candidate(number=3, kind=CandidateKind.OBJECT, xyz=(1.23456, np.float64(2.0), 0.5), label="red bin",
                  confidence=0.61, new=True, distance=np.float32(4.56789), path_length=7.00049)
    d = c.to_dict()
    # The graph path and the generator's view gain are in-process hand-overs to the selector, not
    # part of the record (Candidate.to_dict documents it).
    assert list(d) == [f.name for f in dataclasses.fields(Candidate) if f.name not in ("graph_path", "view_gain")]
    assert d == {"number": 3, "kind": "object", "xyz": [1.235, 2.0, 0.5], "label": "red bin", "confidence": 0.61,
                 "new": True, "distance": 4.568, "path_length": 7.0}
    assert json.loads(dumps(d)) == d
    assert Candidate(1, CandidateKind.FRONTIER, (0.0, 0.0, 0.0)).to_dict()["path_length"] is None


def test_dumps_writes_numpy_enums_and_non_finite_values_as_json():
    obj = {2: float("inf"), 10: np.int64(4), "k": CandidateKind.GRAPH,
           "a": np.array([1.5, np.nan]), "t": (np.bool_(False), np.float32(0.25))}
    out = dumps(obj, sort_keys=True)
    assert out.startswith('{"10": 4, "2": null')  # keys sorted as the strings JSON writes
    back = json.loads(out)
    assert back["a"] == [1.5, None] and back["t"] == [False, 0.25] and back["k"] == "graph"
