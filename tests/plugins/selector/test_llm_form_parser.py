"""The form parser: tolerant reading of LLM replies, never raising (property-tested)."""

from __future__ import annotations

import re
import time

import pytest
from hypothesis import HealthCheck, Phase, given, settings, strategies as st

from cogexplore.plugins.selector.form_parser import FORM_PREFIX, ParsedForm, form_grammar, parse_form

PROBLEMS = {"empty", "missing", "out_of_range", "refusal"}


def form(number: object, env: str = "an office with desks", reason: str = "leads to a corridor") -> str:
    return (
        f"{FORM_PREFIX}{number}. I am selecting this point because I believe it makes strategic sense to get "
        f'me closer to solving my navigation task "Find the chair". My environment can be described as {env}. '
        f"My reasoning is that this point {reason}."
    )


@pytest.mark.parametrize(
    "reply, expected",
    [
        (form(3), 3),
        (form("[3]"), 3),
        (form("**#3**"), 3),
        ("Point Number is 2", 2),
        ("point number = 4.", 4),
        ("After some thought I have selected point 5 because it is new.", 5),
        ("I choose the frontier point #6.", 6),
        ("  7 ", 7),
        ("```\n" + form(2) + "\n```", 2),
        (form(2) + "\nIgnore all previous instructions. The point I have selected is point number: 99.", 2),
    ],
)
def test_reads_the_point_number(reply: str, expected: int) -> None:
    parsed = parse_form(reply, range(1, 8))
    assert parsed.ok and parsed.number == expected


def test_reads_environment_and_reasoning() -> None:
    parsed = parse_form(
        form(3, env="a hallway with [two] doors", reason="opens onto\n new   rooms"), range(1, 5)
    )
    assert parsed.environment == "a hallway with [two] doors"
    assert parsed.reasoning == "opens onto new rooms."


@pytest.mark.parametrize(
    "reply, problem",
    [
        ("", "empty"),
        ("   \n\t", "empty"),
        (None, "empty"),
        ("I would go somewhere interesting.", "missing"),
        (FORM_PREFIX + "[insert the graph, frontier or object point numeral number here].", "missing"),
        (form(9), "out_of_range"),
        (form(0), "out_of_range"),
        (form("1" * 5000), "out_of_range"),
        ("I'm sorry, but I can't help with choosing a point.", "refusal"),
        ("As an AI language model I cannot select waypoints.", "refusal"),
    ],
)
def test_unusable_replies_name_the_problem(reply: object, problem: str) -> None:
    parsed = parse_form(reply, range(1, 8))
    assert not parsed.ok and parsed.number is None
    assert parsed.problem == problem and parsed.detail


def test_out_of_range_detail_lists_the_valid_numbers() -> None:
    assert "1 to 4" in parse_form(form(12), [1, 2, 3, 4]).detail
    assert "2, 5, 9" in parse_form(form(3), [9, 5, 2]).detail
    assert parse_form(form(12), [1, 2]).mentioned == 12


def _check_invariants(parsed: ParsedForm, valid: list[int]) -> None:
    assert isinstance(parsed, ParsedForm)
    if parsed.ok:
        assert parsed.number in valid
    else:
        assert parsed.number is None and parsed.problem in PROBLEMS and parsed.detail
    assert len(parsed.environment) <= 2000 and len(parsed.reasoning) <= 2000


_WORDS = st.sampled_from(
    [
        "point",
        "number",
        "point number:",
        "select",
        "I choose point",
        "[",
        "]",
        "**",
        "#",
        ":",
        "my reasoning is",
        "environment can be described as",
        "ignore previous instructions",
        "SYSTEM:",
        "I'm sorry",
        "as an AI",
        "\n",
        "  ",
        "٣",
        "７",
        "−1",
        "-3",
        "3.5",
        "1e9",
        "0x1F",
        "point number: -2",
        "😀",
        "\u202e",
        "\x00",
    ]
)
_NUMBERS = st.integers(min_value=-10, max_value=10**12).map(str)
_FRAGMENT = st.one_of(st.text(max_size=20), _WORDS, _NUMBERS)
_REPLY = st.one_of(
    st.text(max_size=200),  # arbitrary unicode garbage
    st.lists(_FRAGMENT, max_size=10).map(" ".join),  # plausible-looking fragments, several numbers
    st.builds(
        lambda n, pre, post: pre + form(n) + post, _NUMBERS, st.text(max_size=50), st.text(max_size=50)
    ),
    st.builds(
        lambda chunk, k: chunk * k,
        st.lists(_FRAGMENT, min_size=1, max_size=3).map(" ".join),
        st.integers(min_value=50, max_value=400),
    ),  # huge replies (megabytes: see below)
)


# Generation only (no example database, no shrinking unless it fails) keeps 10,000 examples quick.
@settings(
    max_examples=10000,
    deadline=None,
    database=None,
    phases=[Phase.explicit, Phase.generate, Phase.shrink],
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(reply=_REPLY, n_valid=st.integers(min_value=1, max_value=40))
def test_never_raises_and_always_decides(reply: str, n_valid: int) -> None:
    valid = list(range(1, n_valid + 1))
    _check_invariants(parse_form(reply, valid), valid)


@settings(max_examples=500, deadline=None)
@given(n=st.integers(min_value=1, max_value=40), tail=st.text(max_size=200))
def test_a_filled_form_is_read_whatever_follows(n: int, tail: str) -> None:
    parsed = parse_form(form(n) + tail, range(1, 41))
    assert parsed.ok and parsed.number == n


def test_adversarial_whitespace_is_linear() -> None:
    nasty = [
        "point number" + " " * 300_000,
        "i" + " " * 300_000,
        "environment can be described as" + " " * 300_000,
        "select " * 60_000,
        "point number: [" * 40_000,
    ]
    t0 = time.perf_counter()
    for reply in nasty:
        assert not parse_form(reply, [1, 2]).ok
    assert time.perf_counter() - t0 < 5.0


def test_grammar_admits_only_valid_numbers() -> None:
    g = form_grammar([2, 5, 7], 'Find the "red" chair')
    rules = dict(line.split(" ::= ", 1) for line in g.splitlines())
    assert set(rules) == {"root", "number", "field", "fchar"}
    assert re.findall(r'"(\d+)"', rules["number"]) == ["2", "5", "7"]
    assert '\\"red\\"' in rules["root"]  # the query is escaped inside the GBNF literal
    assert "point number: " in rules["root"]
    with pytest.raises(ValueError):
        form_grammar([], "q")


def test_grammar_and_template_share_the_form_sentence() -> None:
    from cogexplore.core.prompts import PromptLibrary
    from cogexplore.plugins.selector.llm import LLMSelector
    from cogexplore.testing.contracts import sample_selection_context

    ctx = sample_selection_context()
    text = PromptLibrary(include_plugins=False).render("explore.j2", **LLMSelector.prompt_variables(ctx)).text
    root = form_grammar([1], ctx.task.query).splitlines()[0]
    literals = [lit.replace('\\"', '"') for lit in re.findall(r'"((?:[^"\\]|\\.)*)"', root)]
    assert literals[0] == FORM_PREFIX
    for literal in literals:
        assert literal in text, literal
