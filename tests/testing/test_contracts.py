"""The contract suites themselves: each check fails for a plugin that breaks what it checks."""

from __future__ import annotations

import inspect
import textwrap
from pathlib import Path

import numpy as np
import pytest

from cogexplore.core.interfaces import Detector
from cogexplore.core.registry import Registry
from cogexplore.core.types import Detection, ObjectPoint
from cogexplore.plugins.selector.random_choice import RandomSelector
from cogexplore.testing import doubles
from cogexplore.testing.contracts import DetectorContract, EnvironmentContract, SelectorContract


def run(contract: type, test: str, tmp_path: Path | None = None) -> None:
    """Run one check of a contract class outside pytest's collection."""
    method = getattr(contract(), test)
    kwargs = {"tmp_path": tmp_path} if "tmp_path" in inspect.signature(method).parameters else {}
    method(**kwargs)


def contract_tests(contract: type) -> list[str]:
    return sorted(n for n in dir(contract) if n.startswith("test_"))


# -- shipped config file ----------------------------------------------------------------------------
def config_contract(tmp_path: Path, name: str, yaml_text: str | None) -> type:
    """A selector contract for plugin ``name`` (the random selector's class), its config file in tmp_path."""
    (tmp_path / "selector").mkdir(exist_ok=True)
    if yaml_text is not None:
        (tmp_path / "selector" / f"{name}.yaml").write_text(textwrap.dedent(yaml_text))
    reg = Registry(entry_points=lambda group: [])
    reg.register("selector", name, RandomSelector)
    return type("C", (SelectorContract,), {"plugin_name": name, "registry": reg,
                                           "config_search_path": (f"file://{tmp_path}",)})


def test_a_good_config_file_passes(tmp_path):
    run(config_contract(tmp_path, "good_sel", "name: good_sel\nexclude_objects: true\n"),
        "test_shipped_config_file_composes")


def test_no_config_file_skips(tmp_path):
    with pytest.raises(pytest.skip.Exception, match="no config file selector/lonely_sel.yaml"):
        run(config_contract(tmp_path, "lonely_sel", None), "test_shipped_config_file_composes")


@pytest.mark.parametrize(
    "text, problem",
    [
        ("name: broken_sel\n  exclude_objects: [\n", "does not compose"),  # not YAML
        ("defaults:\n  - /selector/no_such_base\nname: broken_sel\n", "does not compose"),  # bad defaults entry
        ("name: broken_sel\nexclude_objects: ${no_such_node}\n", "does not resolve"),
        ("name: broken_sel\nno_such_key_zz: 1\n", "no_such_key_zz"),  # key the Config lacks
        ("name: other_name\n", "'name' is 'other_name'"),
    ],
)
def test_a_broken_config_file_fails_naming_it(tmp_path, text, problem):
    with pytest.raises((pytest.fail.Exception, AssertionError)) as err:
        run(config_contract(tmp_path, "broken_sel", text), "test_shipped_config_file_composes")
    assert "selector/broken_sel.yaml" in str(err.value) and problem in str(err.value)


# -- detector ---------------------------------------------------------------------------------------
class NullDetector(Detector):
    """Never detects anything (the old contract passed it)."""

    def detect(self, observation, labels):
        return []

    def object_points(self):
        return []


class NoTracksDetector(NullDetector):
    """Reports detections but never keeps a track."""

    def detect(self, observation, labels):
        return [Detection(labels[0], 0.9, "front", (30, 20, 50, 40))]


class MisplacedDetector(NullDetector):
    """Detects the object and keeps a track of it, 5 m from where it is."""

    def reset(self):
        self.tracks = []

    def detect(self, observation, labels):
        self.tracks = [ObjectPoint(0, labels[0], np.array([3.0, 5.0, 1.0]), 0.9)]
        return [Detection(labels[0], 0.9, "front", (30, 20, 50, 40), xyz=self.tracks[0].xyz)]

    def object_points(self):
        return list(self.tracks)


def detector_contract(cls: type) -> type:
    reg = Registry(entry_points=lambda group: [])
    reg.register("detector", "bad", cls)
    return type("C", (DetectorContract,), {"plugin_name": "bad", "registry": reg})


@pytest.mark.parametrize(
    "cls, problem",
    [(NullDetector, "no 'fire extinguisher' detection"), (NoTracksDetector, "holds no 'fire extinguisher' track"),
     (MisplacedDetector, "m from the object")],
)
def test_detector_contract_fails_a_detector_that_does_not_find_the_sample_object(cls, problem):
    with pytest.raises(AssertionError, match=problem):
        run(detector_contract(cls), "test_sample_object_becomes_a_track_near_it")


# -- environment ------------------------------------------------------------------------------------
class GridWorldContract(EnvironmentContract):
    """The grid-world double: a 2D world whose motion ignores walls."""

    plugin_name = "double"
    registry = doubles.double_registry()
    task = doubles.DEFAULT_TASK


#: Where the grid-world double departs from the interface, and what the contract says about it.
GRID_WORLD_DEVIATIONS = {
    # It ignores walls.
    "test_blocked_motion_stops_at_contact_and_never_teleports": "straight out of the scene without contact",
    # It jumps to the first point of the path it is given, wherever the robot is.
    "test_move_along_a_free_path_stops_at_the_budget": "moved farther than the reported distance",
    # Its shortest_path is (K, 2), not (K, 3).
    "test_ground_truth_is_consistent": "shortest_path shape",
}


def test_environment_contract_holds_a_non_simulator_backend_to_the_interface(tmp_path):
    """The 2D grid-world double runs every check; it passes the rest and fails exactly where it
    departs from the interface (it drives through walls)."""
    failed, skipped = {}, []
    for name in contract_tests(GridWorldContract):
        try:
            run(GridWorldContract, name, tmp_path)
        except AssertionError as e:
            failed[name] = str(e)
        except pytest.skip.Exception:
            skipped.append(name)
    assert skipped == ["test_shipped_config_file_composes"]  # the double ships no config file
    assert "test_blocked_motion_stops_at_contact_and_never_teleports" in failed
    for name, message in failed.items():
        assert name in GRID_WORLD_DEVIATIONS and GRID_WORLD_DEVIATIONS[name] in message, (name, message)
    assert len(contract_tests(GridWorldContract)) - len(failed) - len(skipped) >= 7


def test_environment_contract_needs_a_task():
    contract = type("C", (GridWorldContract,), {"task": None})
    with pytest.raises(AssertionError, match="set the class attribute `task`"):
        run(contract, "test_reset_observes_the_start")


def test_environment_contract_checks_the_declared_cameras():
    contract = type("C", (GridWorldContract,), {"camera_names": ("front",)})
    with pytest.raises(AssertionError, match=r"cameras \[\], expected \['front'\]"):
        run(contract, "test_reset_observes_the_start")


def test_environment_contract_checks_a_declared_renderer(tmp_path):
    contract = type("C", (GridWorldContract,), {"renders_topdown": True})
    with pytest.raises(AssertionError, match="no PNG written"):
        run(contract, "test_render_topdown_as_declared", tmp_path)
