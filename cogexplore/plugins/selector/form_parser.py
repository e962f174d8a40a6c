"""Reading the "mad-lib" form an LLM fills in, tolerantly, and constraining a small model to it.

The contract is the form sentence of ``explore.j2``::

    ... The point I have selected is point number: [N]. I am selecting this point because ...
    My environment can be described as [...]. My reasoning is that this point [...].

:func:`parse_form` never raises: it returns the number (or None) and, when the reply cannot be
used, a short machine-readable ``problem`` ("empty", "missing", "out_of_range", "refusal") with a
human-readable ``detail`` for the corrective re-ask and the decision record.
:func:`form_grammar` builds a GBNF grammar (llama.cpp) that admits only the form with a valid
point number.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

#: Parsing looks at most at this many characters (replies of megabytes are cut, not choked on).
MAX_PARSE_CHARS = 200_000
#: Stored environment/reasoning texts are trimmed to this many characters.
MAX_FIELD_CHARS = 2_000

# Every quantifier next to another one that can match the same characters is bounded, so that
# matching stays linear on adversarial input (e.g. megabytes of spaces after "point number").
_NUM = r"([0-9]+)"
_WS = r"\s{1,8}"
_OPEN = r"[\s\[\(\{<\"'`*_#:=-]{0,12}"  # brackets, quotes, markdown emphasis, "#" before the number
# "point number: 3", "point number is [3]", "Point Number: **#3**", "point number 3"
_FORM_NUMBER = re.compile(
    r"point" + _WS + r"number(?:\s{0,4}(?:is|was|=))?" + _OPEN + r"(?:point\s{0,4})?" + _NUM, re.I
)
# "I select point 3", "I have chosen point #3", "my choice is point 3"
_CHOICE_NUMBER = re.compile(
    r"(?:select(?:ed|ing)?|choos(?:e|ing)|chose(?:n)?|pick(?:ed|ing)?|choice\s{1,4}is|go(?:ing)?\s{1,4}to)"
    + _WS
    + r"(?:the\s{1,4})?(?:(?:graph|frontier|object)\s{1,4})?point"
    + _OPEN
    + _NUM,
    re.I,
)
_BARE_NUMBER = re.compile(r"^\W{0,5}" + _NUM + r"\W{0,5}$")
_ENVIRONMENT = re.compile(
    r"environment"
    + _WS
    + r"can"
    + _WS
    + r"be"
    + _WS
    + r"described"
    + _WS
    + r"as"
    + r"(.*?)(?=[.\s]\s{0,8}my"
    + _WS
    + r"reasoning"
    + _WS
    + r"is|\Z)",
    re.I | re.S,
)
_REASONING = re.compile(
    r"my" + _WS + r"reasoning" + _WS + r"is(?:\s{1,8}that)?(?:\s{1,8}this\s{1,8}point)?(.*)", re.I | re.S
)
_REFUSAL = re.compile(
    r"\b(?:i\s{0,3}(?:'m|am)\s{1,3}(?:sorry|unable|not\s{1,3}able)|i\s{1,3}(?:can(?:'|no)t|cannot|won't|will"
    r"\s{1,3}not)\s{1,3}(?:help|assist|select|choose|comply|do\s{1,3}that|provide)|as\s{1,3}an\s{1,3}ai\b)",
    re.I,
)


@dataclass(frozen=True)
class ParsedForm:
    """What could be read from a reply."""

    number: int | None  # the chosen point number when it is one of the valid numbers
    environment: str
    reasoning: str
    problem: str | None = None  # None when ``number`` is usable
    detail: str = ""
    mentioned: int | None = None  # the number the reply named, valid or not

    @property
    def ok(self) -> bool:
        return self.problem is None


def _clean_field(text: str) -> str:
    text = text.strip().strip("[]").strip()
    text = re.sub(r"\s+", " ", text)
    if len(text) > MAX_FIELD_CHARS:
        text = text[: MAX_FIELD_CHARS - 3].rstrip() + "..."
    return text


def _describe_valid(valid: list[int]) -> str:
    if not valid:
        return "none"
    if valid == list(range(valid[0], valid[-1] + 1)):
        return f"{valid[0]} to {valid[-1]}" if len(valid) > 1 else str(valid[0])
    shown = ", ".join(str(v) for v in valid[:40])
    return shown + (", ..." if len(valid) > 40 else "")


def _to_int(digits: str) -> int:
    # int() of thousands of digits raises in Python >= 3.11, and no list is that long anyway
    return int(digits) if len(digits) <= 9 else -1


def _find_number(text: str) -> int | None:
    """The number the reply names: the form field first, then "I select point N", then a bare N.
    -1 stands for a number too long to be a point number."""
    for pattern in (_FORM_NUMBER, _CHOICE_NUMBER):
        m = pattern.search(text)
        if m:
            return _to_int(m.group(1))
    m = _BARE_NUMBER.match(text.strip())
    if m:
        return _to_int(m.group(1))
    return None


def parse_form(reply: object, valid_numbers: Iterable[int]) -> ParsedForm:
    """Read the point number, environment and reasoning from ``reply``; never raises."""
    try:
        valid = sorted({int(v) for v in valid_numbers})
    except (TypeError, ValueError):
        valid = []
    text = reply if isinstance(reply, str) else ("" if reply is None else str(reply))
    text = text[:MAX_PARSE_CHARS]
    if not text.strip():
        return ParsedForm(None, "", "", "empty", "the reply was empty")

    env_m = _ENVIRONMENT.search(text)
    reason_m = _REASONING.search(text)
    environment = _clean_field(env_m.group(1)) if env_m else ""
    reasoning = _clean_field(reason_m.group(1)) if reason_m else _clean_field(text)

    number = _find_number(text)
    if number is None:
        if _REFUSAL.search(text):
            return ParsedForm(None, environment, reasoning, "refusal", "the reply declined to choose a point")
        return ParsedForm(
            None, environment, reasoning, "missing", "the reply did not give a point number in the form"
        )
    if number not in set(valid):
        return ParsedForm(
            None,
            environment,
            reasoning,
            "out_of_range",
            f"point number {number if number >= 0 else '(too long)'} is not in the list "
            f"(valid numbers: {_describe_valid(valid)})",
            mentioned=number if number >= 0 else None,
        )
    return ParsedForm(number, environment, reasoning, mentioned=number)


# -- grammar ------------------------------------------------------------------------------------
FORM_PREFIX = (
    "I need to select a waypoint from a numbered list of graph points, frontier points and object points. "
    "The point I have selected is point number: "
)


def _gbnf_literal(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def form_grammar(valid_numbers: Iterable[int], query: str, max_field_chars: int = 240) -> str:
    """GBNF admitting only the filled-in form with one of ``valid_numbers``.

    The free-text fields are bounded runs of characters without full stops or brackets, so a
    small model cannot wander off; the grammar is rebuilt every call because the valid numbers
    change.
    """
    numbers = sorted({int(v) for v in valid_numbers})
    if not numbers:
        raise ValueError("form_grammar needs at least one valid point number")
    choices = " | ".join(_gbnf_literal(str(n)) for n in numbers)
    middle = (
        ". I am selecting this point because I believe it makes strategic sense to get me closer to "
        f'solving my navigation task "{query}". My environment can be described as '
    )
    n = max(8, int(max_field_chars))
    return "\n".join(
        [
            f"root ::= {_gbnf_literal(FORM_PREFIX)} number {_gbnf_literal(middle)} field "
            f'". My reasoning is that this point " field "."',
            f"number ::= {choices}",
            f"field ::= fchar{{1,{n}}}",
            r'fchar ::= [^.\n\[\]"\\]',
        ]
    )
