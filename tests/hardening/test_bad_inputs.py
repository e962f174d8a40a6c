"""Bad input anywhere gives one clear line naming the culprit and a non-zero exit — never a
traceback — through the real ``cogexplore`` command (COGEXPLORE_DEBUG=1 shows the traceback)."""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from hardening_helpers import cli

#: Keep an input that is (wrongly) accepted from running a long episode.
SHORT = ["loop.max_decisions=1", "time_limit_s=30", "output.topdown_png=false"]

GOOD_SCENE = """
name: tiny
rooms:
  - {id: a, type: office, rect: [0, 0, 6, 5]}
objects:
  - {id: fe, class: fire extinguisher, at: [5, 4]}
"""


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text))
    return path


@dataclass
class Case:
    """One bad input: the command-line (``{tmp}`` is the test's directory), the words the error
    line must contain, and files to create first."""

    args: list[str]
    culprit: list[str]
    files: Callable[[Path], None] = field(default=lambda tmp: None)
    episode: bool = True  # add the SHORT overrides and a run directory


def _bad_task_files(tmp: Path) -> None:
    write(tmp / "conf/task/broken.yaml", "name: broken\nscene: office1\nquery: find it\n")  # no target
    write(tmp / "conf/task/typo.yaml", "name: typo\nscene: office1\nquery: q\ntarget: t\nstrat: {x: 1}\n")
    write(tmp / "conf/task/garbled.yaml", "name: garbled\nscene: [office1\n")


def _scene_files(tmp: Path) -> None:
    write(tmp / "scenes/syntax.yaml", "name: syntax\nrooms: [ {id: a, rect: [0, 0, 5 }\n")
    write(tmp / "scenes/wrong_type.yaml", GOOD_SCENE.replace("rect: [0, 0, 6, 5]", "rect: wide"))
    write(tmp / "scenes/unknown_class.yaml", GOOD_SCENE.replace("fire extinguisher", "flux capacitor"))
    write(tmp / "scenes/not_a_mapping.yaml", "- just\n- a list\n")


def _prompt_files(tmp: Path) -> None:
    write(tmp / "prompts/explore.j2", "Find {{ query }} using {{ no_such_variable }}.\n")
    write(tmp / "badsyntax/explore.j2", "Find {{ query }\n")


def _results_file(tmp: Path) -> None:
    write(tmp / "a_file", "not a directory\n")


CASES: dict[str, Case] = {
    "unknown plugin": Case(["selector=telepathy"], ["selector", "telepathy"]),
    "unknown task": Case(["task=fe9"], ["task", "fe9"]),
    "unknown launcher": Case(["-m", "hydra/launcher=warp_drive"], ["launcher", "warp_drive"], episode=False),
    "bad override syntax": Case(["seed=[1"], ["seed=[1"]),
    "unknown key of a plugin": Case(["selector=nearest_frontier", "+selector.colour=red"], ["selector=nearest_frontier", "colour"]),
    "key not in the config": Case(["loop.max_speed=3"], ["max_speed"]),
    "non-numeric seed": Case(["seed=abc"], ["seed", "abc"]),
    "non-numeric time limit": Case(["time_limit_s=soon"], ["time_limit_s", "soon"]),
    "wrong type of a plugin field": Case(["detector.max_range_m=far"], ["detector=sim", "max_range_m"]),
    "wrong type of a loop field": Case(["loop.max_decisions=many"], ["loop", "max_decisions"]),
    "zero sensing step": Case(["loop.sense_every_m=0"], ["loop.sense_every_m"]),
    "negative time limit": Case(["time_limit_s=-5"], ["time_limit_s", "-5"]),
    "list where a number goes": Case(["mapper.resolution_m=[1,2]"], ["mapper=voxel", "resolution_m"]),
    "bad choice of an llm selector option": Case(
        ["selector=llm", "selector.fallback=coin_toss"], ["selector=llm", "fallback", "coin_toss"]
    ),
    "bad llm cache mode": Case(
        ["selector=llm", "llm=openai_compatible", "llm.cache_mode=sometimes"], ["llm.cache_mode", "sometimes"]
    ),
    "llm api key variable not set": Case(
        ["selector=llm", "llm=openai_compatible", "llm.api_key_env=COGEXPLORE_NO_SUCH_KEY_VAR"],
        ["COGEXPLORE_NO_SUCH_KEY_VAR"],
    ),
    "task file missing a required key": Case(
        ["hydra.searchpath=[file://{tmp}/conf]", "task=broken"], ["task=broken", "target"], _bad_task_files
    ),
    "task file with an unknown key": Case(
        ["hydra.searchpath=[file://{tmp}/conf]", "task=typo"], ["task=typo", "strat"], _bad_task_files
    ),
    "task file that is not valid YAML": Case(
        ["hydra.searchpath=[file://{tmp}/conf]", "task=garbled"], ["garbled"], _bad_task_files
    ),
    "scene file that is not valid YAML": Case(["task.scene={tmp}/scenes/syntax.yaml"], ["syntax.yaml", "YAML"], _scene_files),
    "scene field of the wrong type": Case(["task.scene={tmp}/scenes/wrong_type.yaml"], ["wrong_type.yaml", "rect"], _scene_files),
    "scene with an unknown object class": Case(
        ["task.scene={tmp}/scenes/unknown_class.yaml"], ["unknown_class.yaml", "flux capacitor"], _scene_files
    ),
    "scene file that is not a mapping": Case(["task.scene={tmp}/scenes/not_a_mapping.yaml"], ["not_a_mapping.yaml"], _scene_files),
    "scene file missing": Case(["task.scene={tmp}/scenes/nowhere.yaml"], ["nowhere.yaml"]),
    "unknown scene name": Case(["task.scene=atlantis"], ["atlantis"]),
    "missing scene dir": Case(["env.scene_dirs=[{tmp}/no_scenes]", "task.scene=atlantis"], ["atlantis"]),
    "missing prompt dir": Case(["prompts.dirs=[{tmp}/no_prompts]"], ["prompts.dirs", "no_prompts"]),
    "missing template variable": Case(
        ["selector=llm", "llm=openai_compatible", "llm.api_base=http://127.0.0.1:9/v1", "llm.retries=0",
         "prompts.dirs=[{tmp}/prompts]"],
        ["explore.j2", "no_such_variable"],
        _prompt_files,
    ),
    "template syntax error": Case(
        ["selector=llm", "llm=openai_compatible", "llm.api_base=http://127.0.0.1:9/v1", "llm.retries=0",
         "prompts.dirs=[{tmp}/badsyntax]"],
        ["explore.j2"],
        _prompt_files,
    ),
    "missing optional extra": Case(["detector=yolo_world"], ["yolo", "pip install"]),
    "results store under a file": Case(["results.store={tmp}/a_file/store"], ["a_file"], _results_file),
    "report of a missing directory": Case(["report", "{tmp}/no_sweep"], ["no_sweep"], episode=False),
    "report of a file": Case(["report", "{tmp}/a_file"], ["a_file"], _results_file, episode=False),
    "bad value in a parallel sweep": Case(
        ["-m", "hydra/launcher=local_parallel", "seed=0,abc"], ["seed", "abc"]
    ),
    "plugins of an unknown slot": Case(["plugins", "teleporter"], ["teleporter"], episode=False),
}


def _args(case: Case, tmp: Path) -> list[str]:
    args = [a.replace("{tmp}", str(tmp)) for a in case.args]
    if case.episode:  # the case's own overrides come last, so that they win
        run_key = "hydra.sweep.dir" if "-m" in args else "hydra.run.dir"
        flags = [a for a in args if a.startswith("-")]
        args = flags + SHORT + [f"{run_key}={tmp}/run"] + [a for a in args if not a.startswith("-")]
    return args


def test_the_table_has_at_least_twenty_kinds() -> None:
    assert len(CASES) >= 20


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_gives_one_clear_line(name: str, tmp_path: Path) -> None:
    case = CASES[name]
    case.files(tmp_path)
    proc = cli(*_args(case, tmp_path), cwd=tmp_path, timeout=180)
    err = proc.stderr
    assert proc.returncode != 0, f"accepted: {proc.stdout[-500:]}{err[-500:]}"
    assert "Traceback" not in err and "Traceback" not in proc.stdout, err
    lines = [ln for ln in err.splitlines() if ln.strip() and not _is_hint(ln)]
    assert len(lines) == 1, f"expected one error line, got:\n{err}"
    for word in case.culprit:
        assert word.lower() in lines[0].lower(), f"{word!r} not named in: {lines[0]}"


def _is_hint(line: str) -> bool:
    """Hydra's standing advice after its own one-line errors, and argparse's usage line."""
    return line.startswith("Set the environment variable HYDRA_FULL_ERROR=1") or line.startswith("usage:")


def test_debug_mode_shows_the_traceback(tmp_path: Path) -> None:
    proc = cli(*_args(CASES["non-numeric seed"], tmp_path), cwd=tmp_path, env={"COGEXPLORE_DEBUG": "1"})
    assert proc.returncode != 0 and "Traceback" in proc.stderr
