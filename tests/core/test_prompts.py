"""Prompt templates: search order, families, strictness, sandbox, and golden renders.

Regenerate the golden files after an intended template change with
``COGEXPLORE_REGEN_GOLDEN=1 pytest tests/core/test_prompts.py`` and review the diff.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

import pytest

from cogexplore.core.errors import ConfigError
from cogexplore.core.prompts import PromptLibrary, builtin_templates

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
REGEN = os.environ.get("COGEXPLORE_REGEN_GOLDEN", "") not in ("", "0")
FAMILIES = ["default", "gpt", "claude"]
TEMPLATES = ["explore.j2", "explore_reask.j2", "vqa_questions.j2", "object_labels.j2", "memory_compress.j2"]

POINTS = [
    {
        "number": 1,
        "kind": "graph",
        "xyz": [1.0, 2.5, 0.0],
        "label": None,
        "confidence": None,
        "new": False,
        "distance": 2.69,
    },
    {
        "number": 2,
        "kind": "graph",
        "xyz": [-4.25, 7.0, 0.0],
        "label": None,
        "confidence": None,
        "new": True,
        "distance": 8.19,
    },
    {
        "number": 3,
        "kind": "frontier",
        "xyz": [12.0, -3.5, 0.0],
        "label": None,
        "confidence": None,
        "new": True,
        "distance": 12.5,
    },
    {
        "number": 4,
        "kind": "object",
        "xyz": [3.1, 4.2, 0.9],
        "label": "fire extinguisher",
        "confidence": 0.437,
        "new": False,
        "distance": 5.3,
    },
]
MEMORY = [
    {
        "step": 0,
        "time_s": 0.0,
        "position": [0.0, 0.0, 0.0],
        "chosen": [1.0, 2.5, 0.0],
        "summary": "I started in a hallway with doors on both sides and went north towards an open office.",
    },
    {
        "step": 1,
        "time_s": 41.7,
        "position": [1.0, 2.5, 0.0],
        "chosen": [-4.25, 7.0, 0.0],
        "summary": "The office had desks and chairs but no extinguisher, so I headed west to a new area.",
    },
]

#: Fixed inputs of every template.
INPUTS = {
    "explore.j2": {
        "query": "Find the fire extinguisher",
        "time_s": 83.25,
        "position": [-4.25, 7.0, 0.0],
        "description": "An open-plan office with desks, chairs and a window. Yes, there is a door.",
        "labels": ["fire extinguisher", "door", "desk"],
        "points": POINTS,
        "calls": 2,
        "memory": MEMORY,
        "memory_length": 2,
        "interrupt": "While driving, the robot detected a fire extinguisher (confidence 0.44) and went to it.",
    },
    "explore_reask.j2": {
        "query": "Find the fire extinguisher",
        "problem": "point number 9 is not in the list (valid numbers: 1 to 4)",
        "valid": "1, 2, 3, 4",
    },
    "vqa_questions.j2": {
        "query": "Find the fire extinguisher",
        "starter_questions": [
            "What is the general setting of the environment: domestic, industrial, natural?",
            "What are the most prominent features visible in this environment?",
        ],
    },
    "object_labels.j2": {
        "query": "Find the fire extinguisher",
        "description": "An open-plan office with desks, chairs and a window.",
    },
    "memory_compress.j2": {
        "query": "Find the fire extinguisher",
        "step": 2,
        "time_s": 83.25,
        "position": [-4.25, 7.0, 0.0],
        "chosen": {"number": 3, "kind": "frontier", "xyz": [12.0, -3.5, 0.0], "label": None},
        "reply": "The point I have selected is point number: 3. My environment can be described as an office. "
        "My reasoning is that this point leads to unexplored rooms.",
    },
}


@pytest.fixture(scope="module")
def library() -> PromptLibrary:
    return PromptLibrary(include_plugins=False)


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("name", TEMPLATES)
def test_golden_render(library: PromptLibrary, name: str, family: str) -> None:
    rendered = library.render(name, family=family, **INPUTS[name])
    golden = GOLDEN / family / name.replace(".j2", ".txt")
    if REGEN:
        golden.parent.mkdir(parents=True, exist_ok=True)
        golden.write_text(rendered.text, encoding="utf-8")
    assert golden.is_file(), f"missing golden file {golden}: run with COGEXPLORE_REGEN_GOLDEN=1"
    assert rendered.text == golden.read_text(encoding="utf-8")
    assert rendered.sha256 == hashlib.sha256(rendered.text.encode()).hexdigest()


@pytest.mark.parametrize("name", TEMPLATES)
def test_every_variable_is_required(library: PromptLibrary, name: str) -> None:
    for missing in INPUTS[name]:
        variables = {k: v for k, v in INPUTS[name].items() if k != missing}
        with pytest.raises(ConfigError, match=missing):
            library.render(name, **variables)


def test_families_extend_the_base_prompt(library: PromptLibrary) -> None:
    base = library.render("explore.j2", **INPUTS["explore.j2"])
    gpt = library.render("explore.j2", family="gpt", **INPUTS["explore.j2"])
    claude = library.render("explore.j2", family="claude", **INPUTS["explore.j2"])
    assert (base.template, gpt.template, claude.template) == (
        "explore.j2",
        "families/gpt/explore.j2",
        "families/claude/explore.j2",
    )
    assert "behind glass" in gpt.text and "behind glass" not in claude.text + base.text
    assert "choose them first" in claude.text and "choose them first" not in gpt.text + base.text
    form = "The point I have selected is point number: [insert the graph, frontier or object point numeral number here]."
    for r in (base, gpt, claude):
        assert form in r.text and r.text.rstrip().endswith("[insert your reasoning here].")
    # A family without its own file renders the base template; so does the library's default family.
    assert library.render("explore.j2", family="mistral", **INPUTS["explore.j2"]).text == base.text
    assert (
        PromptLibrary(include_plugins=False, family="gpt").render("explore.j2", **INPUTS["explore.j2"]).text
        == gpt.text
    )


def test_base_template_has_no_model_branches() -> None:
    source = re.sub(r"\{#.*?#\}", "", (builtin_templates() / "explore.j2").read_text(), flags=re.S).lower()
    assert "{% block model_instructions %}" in source
    for word in ("gpt", "claude", "haiku", "model", "family"):
        assert word not in source.replace("model_instructions", "")


def test_prompt_content_from_inputs(library: PromptLibrary) -> None:
    text = library.render("explore.j2", **INPUTS["explore.j2"]).text
    assert "2. graph point at (-4.25, 7.00, 0.00), distance 8.2 m, new" in text
    assert (
        '4. object point "fire extinguisher" (confidence 0.44) at (3.10, 4.20, 0.90), distance 5.3 m\n'
        in text
    )
    assert "83.2 seconds" in text and "asked for help with this navigation task 2 times" in text
    assert "went west to a new area" not in text and "headed west to a new area" in text
    assert INPUTS["explore.j2"]["interrupt"] in text
    empty = dict(INPUTS["explore.j2"], memory=[], memory_length=0, interrupt="", description="")
    text = library.render("explore.j2", **empty).text
    assert "(no earlier calls)" in text and "No description of the surroundings" in text


def test_user_directory_overrides_and_family_files(tmp_path: Path) -> None:
    (tmp_path / "object_labels.j2").write_text("MINE {{ query }}")
    (tmp_path / "families" / "tiny").mkdir(parents=True)
    (tmp_path / "families" / "tiny" / "explore.j2").write_text(
        '{% extends "explore.j2" %}{% block model_instructions %}TINY EXTRA{% endblock %}'
    )
    lib = PromptLibrary([tmp_path], include_plugins=False)
    assert lib.render("object_labels.j2", query="q", description="d").text == "MINE q"
    tiny = lib.render("explore.j2", family="tiny", **INPUTS["explore.j2"])
    assert tiny.template == "families/tiny/explore.j2" and "TINY EXTRA" in tiny.text
    assert "tiny" in lib.families()
    with pytest.raises(ConfigError, match="not a directory"):
        PromptLibrary([tmp_path / "nope"])


def test_unknown_template_and_sandbox(tmp_path: Path) -> None:
    lib = PromptLibrary([tmp_path], include_plugins=False)
    with pytest.raises(ConfigError, match="no_such.j2"):
        lib.render("no_such.j2")
    (tmp_path / "evil.j2").write_text("{{ x.__class__.__mro__[1].__subclasses__() }}")
    with pytest.raises(ConfigError):
        lib.render("evil.j2", x="s")
    (tmp_path / "bad.j2").write_text("{% if %}")
    with pytest.raises(ConfigError, match="bad.j2"):
        lib.render("bad.j2")


def test_builtin_templates_are_package_resources() -> None:
    names = PromptLibrary(include_plugins=False).names()
    for name in TEMPLATES + ["families/gpt/explore.j2", "families/claude/explore.j2"]:
        assert name in names


def test_plugin_templates_sit_between_user_dirs_and_ours(tmp_path: Path, monkeypatch) -> None:
    import importlib.metadata as md
    import sys

    import cogexplore.core.prompts as prompts_module

    pkg = tmp_path / "site" / "fake_prompt_plugin"
    (pkg / "templates").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "templates" / "object_labels.j2").write_text("PLUGIN {{ query }}")
    (pkg / "templates" / "vqa_questions.j2").write_text("PLUGIN VQA")
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    monkeypatch.delitem(sys.modules, "fake_prompt_plugin", raising=False)
    eps = [
        md.EntryPoint(name="fake", value="fake_prompt_plugin", group="cogexplore.prompts"),
        md.EntryPoint(name="broken", value="no_such_prompt_package", group="cogexplore.prompts"),
    ]
    monkeypatch.setattr(
        prompts_module.md, "entry_points", lambda group=None: [e for e in eps if e.group == group]
    )
    user = tmp_path / "user"
    user.mkdir()
    (user / "vqa_questions.j2").write_text("USER VQA")
    lib = PromptLibrary([user])
    assert lib.render("object_labels.j2", query="q").text == "PLUGIN q"  # plugin over ours
    assert lib.render("vqa_questions.j2").text == "USER VQA"  # user over plugin
    assert lib.render("memory_compress.j2", **INPUTS["memory_compress.j2"]).template == "memory_compress.j2"
