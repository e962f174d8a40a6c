"""Object labels: lexical matching of class names and the LLM-written detector label list.

The paper asks a language model for 1–5 object labels (goal first) given the scene description
and the query, and hands them to the open-vocabulary detector. :func:`generate_labels` does that
with the ``object_labels`` prompt and parses the reply robustly; anything unusable falls back to
the task's default labels and says why. :func:`label_similarity` is the shared notion of "these two
class names mean the same thing" used by the simulated detector and the simulated VQA model.
"""

from __future__ import annotations

import ast
import difflib
import json
import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from cogexplore.core.errors import LLMError
from cogexplore.core.types import LLMUsage, Task

if TYPE_CHECKING:
    from cogexplore.core.llm import LLMClient
    from cogexplore.core.prompts import PromptLibrary

#: Groups of class names that denote the same kind of object.
SYNONYM_GROUPS: list[list[str]] = [
    ["sofa", "couch", "settee"],
    ["tv", "television", "tv monitor"],
    [
        "trash can",
        "trash bin",
        "garbage can",
        "garbage bin",
        "waste bin",
        "wastebasket",
        "dustbin",
        "rubbish bin",
    ],
    ["bookshelf", "bookcase", "book shelf", "bookshelves"],
    ["fire extinguisher", "extinguisher"],
    ["office chair", "desk chair", "swivel chair"],
    ["whiteboard", "white board", "dry erase board", "marker board"],
    ["whiteboard eraser", "board eraser", "dry erase eraser", "eraser"],
    ["refrigerator", "fridge"],
    ["potted plant", "plant", "houseplant"],
    ["monitor", "computer monitor", "computer screen"],
    ["cabinet", "cupboard"],
    ["hallway", "corridor", "hall"],
    ["doorway", "door opening"],
]

#: Whole-frame entities the label prompt forbids; they are dropped from generated lists.
GENERIC_ENTITIES = frozenset(
    {"wall", "floor", "ceiling", "path", "road", "park", "room", "ground", "sky", "building", "area", "space"}
)

_ARTICLES = frozenset({"a", "an", "the", "some", "any"})
_SMART_QUOTES = str.maketrans({"\u201c": '"', "\u201d": '"', "\u2018": "'", "\u2019": "'"})


def _singular(word: str) -> str:
    if len(word) <= 3 or word.endswith(("ss", "us", "is")):
        return word
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith("ves") and len(word) > 4:
        return word[:-3] + "f"
    if word.endswith(("ches", "shes", "xes", "sses")):
        return word[:-2]
    if word.endswith("s"):
        return word[:-1]
    return word


def normalize_label(label: str) -> str:
    """Lower case, punctuation to spaces, no leading article, singular head noun."""
    s = str(label).translate(_SMART_QUOTES).lower()
    s = re.sub(r"[_\-/]+", " ", s)
    s = re.sub(r"[^a-z0-9 ]+", "", s)
    words = s.split()
    while words and words[0] in _ARTICLES:
        words = words[1:]
    if words:
        words[-1] = _singular(words[-1])
    return " ".join(words)


_CANONICAL: dict[str, str] = {}
for _group in SYNONYM_GROUPS:
    for _name in _group:
        _CANONICAL[normalize_label(_name)] = normalize_label(_group[0])


def canonical_label(label: str) -> str:
    """The normalised label, mapped to its synonym group's first member when it has one."""
    n = normalize_label(label)
    return _CANONICAL.get(n, n)


def label_similarity(a: str, b: str) -> float:
    """How likely two class names denote the same kind of object, in [0, 1].

    1.0 identical after normalisation; 0.95 synonyms or the same word spelt with/without spaces;
    0.85 one name is a more specific form of the other ("chair" / "office chair"); 0.6 same head
    noun with different modifiers ("side table" / "coffee table"); otherwise a character-level
    similarity scaled below the match range unless the names are near-identical (typos).
    """
    na, nb = normalize_label(a), normalize_label(b)
    if not na or not nb:
        return 0.0
    if na == nb:
        return 1.0
    if _CANONICAL.get(na, na) == _CANONICAL.get(nb, nb) or na.replace(" ", "") == nb.replace(" ", ""):
        return 0.95
    ta, tb = na.split(), nb.split()
    if ta[-1] == tb[-1]:
        if set(ta) <= set(tb) or set(tb) <= set(ta):
            return 0.85
        return 0.6
    return 0.9 * difflib.SequenceMatcher(None, na, nb).ratio()


def labels_match(a: str, b: str, threshold: float = 0.75) -> bool:
    return label_similarity(a, b) >= threshold


def query_class_score(query: str, object_class: str) -> float:
    """How well an object of class ``object_class`` answers a request for ``query``.

    Like :func:`label_similarity`, except that a query more specific than the class ("office
    chair" asked, a plain "chair" seen) is not a match (0.6): that is a confusion, not a hit. A
    more generic query ("chair" asked, an "office chair" seen) still matches.
    """
    score = label_similarity(query, object_class)
    if score == 0.85:
        tq, tc = set(normalize_label(query).split()), set(normalize_label(object_class).split())
        if not tq <= tc:
            return 0.6
    return score


# -- parsing list replies --------------------------------------------------------------------------
_QUOTED = re.compile(r'"([^"\n]+)"|\'((?:[^\'\n]|(?<=\w)\'(?=\w))+)\'')
_BULLET = re.compile(r"^\s*(?:[-*\u2022]|\d+[.)])\s*(.+?)\s*$")


def _literal_list(text: str) -> list[str] | None:
    for loader in (ast.literal_eval, json.loads):
        try:
            value = loader(text)
        except (ValueError, SyntaxError, TypeError, MemoryError, RecursionError):
            continue
        if isinstance(value, (list, tuple)):
            return [str(v) for v in value if isinstance(v, (str, int, float)) and not isinstance(v, bool)]
    return None


def parse_list_reply(text: str | None) -> list[str]:
    """The items of a Python-style list in a model reply, tolerating junk around and inside it.

    Tries, in order: a list literal (first ``[`` to last ``]``, then each bracketed span), quoted
    strings anywhere (which also repairs a literal with missing commas, where Python would glue
    adjacent strings together), an unquoted bracketed comma list, bulleted or numbered lines, and a
    single comma-separated line. Returns the stripped non-empty items, or ``[]``.
    """
    if not text:
        return []
    s = str(text).translate(_SMART_QUOTES)
    s = re.sub(r"```[a-zA-Z]*", "", s)
    quoted = [(m.group(1) or m.group(2) or "").strip() for m in _QUOTED.finditer(s)]
    quoted = [q for q in quoted if q]
    spans = []
    if "[" in s and "]" in s[s.index("[") :]:
        spans.append(s[s.index("[") : s.rindex("]") + 1])
    spans.extend(m.group(0) for m in re.finditer(r"\[[^\[\]]*\]", s))
    for span in spans:
        items = _literal_list(span)
        if items:
            span_quoted = [(m.group(1) or m.group(2) or "").strip() for m in _QUOTED.finditer(span)]
            span_quoted = [q for q in span_quoted if q]
            if len(span_quoted) > len(items):  # adjacent strings were concatenated: commas missing
                items = span_quoted
            return _clean_items(items)
    if quoted:
        return _clean_items(quoted)
    for span in spans:
        inner = span[1:-1]
        if inner.strip():
            return _clean_items(inner.split(","))
    bullets = [m.group(1) for line in s.splitlines() if (m := _BULLET.match(line))]
    if bullets:
        return _clean_items(bullets)
    lines = [ln for ln in s.strip().splitlines() if ln.strip()]
    if len(lines) == 1 and "," in lines[0]:
        return _clean_items(lines[0].split(","))
    if len(lines) == 1 and len(lines[0].split()) <= 6:
        return _clean_items(lines)
    return []


def _clean_items(items: list[str]) -> list[str]:
    out = []
    for item in items:
        t = str(item).strip().strip("\"'`").strip()
        t = re.sub(r"\s+", " ", t)
        if t:
            out.append(t)
    return out


# -- label generation ------------------------------------------------------------------------------
@dataclass
class LabelResult:
    """The detector label list for an episode and how it was obtained.

    ``fallback_reason`` is set when the task's default labels were used instead of a model reply;
    ``goal_inserted`` when the reply was usable but lacked the goal, which was put first.
    """

    labels: list[str]
    usage: LLMUsage = field(default_factory=LLMUsage)
    fallback_reason: str | None = None
    raw_reply: str | None = None
    prompt: str | None = None
    template: str | None = None
    prompt_hash: str | None = None
    goal_inserted: bool = False


def default_labels(task: Task, max_labels: int = 5) -> list[str]:
    """``task.labels`` (or just the target) with the target first, deduplicated, capped."""
    return _finish_labels(list(task.labels) or [task.target], task.target, max_labels)[0]


def _finish_labels(labels: list[str], target: str, max_labels: int) -> tuple[list[str], bool]:
    kept: list[str] = []
    seen: set[str] = set()
    goal_idx = None
    for raw in labels:
        label = re.sub(r"\s+", " ", str(raw).strip().strip(".").strip()).lower()
        norm = canonical_label(label)
        if not norm or norm in seen or norm in GENERIC_ENTITIES:
            continue
        if len(label) > 40 or len(label.split()) > 5:
            continue
        seen.add(norm)
        if goal_idx is None and labels_match(label, target):
            goal_idx = len(kept)
        kept.append(label)
    inserted = goal_idx is None
    if goal_idx is not None:
        kept.pop(goal_idx)
    # The goal keeps the task's spelling so the loop can recognise target detections by label.
    kept = [t for t in kept if canonical_label(t) != canonical_label(target)]
    return ([target] + kept)[: max(1, max_labels)], inserted


def generate_labels(
    task: Task,
    description_text: str | None,
    llm: "LLMClient | None",
    prompts: "PromptLibrary | None",
    *,
    max_labels: int = 5,
    template: str = "object_labels.j2",
    **params: Any,
) -> LabelResult:
    """Ask the LLM for the detector labels (goal first, at most ``max_labels``).

    Without an LLM, or when the call fails or the reply holds no usable list, the result carries
    :func:`default_labels` and a ``fallback_reason``. ``params`` go to ``llm.complete``.
    """
    fallback = default_labels(task, max_labels)
    if llm is None:
        return LabelResult(fallback, fallback_reason="no LLM configured: using the task's labels")
    if prompts is None:
        return LabelResult(fallback, fallback_reason="no prompt library: using the task's labels")
    description = (description_text or "").strip() or "No description of the environment is available yet."
    rendered = prompts.render(
        template,
        query=task.query,
        target=task.target,
        task=task,
        description=description,
        scene_description=description,
        max_labels=max_labels,
    )
    meta = dict(prompt=rendered.text, template=rendered.template, prompt_hash=rendered.sha256)
    try:
        response = llm.complete([{"role": "user", "content": rendered.text}], **params)
    except LLMError as e:  # transient only: LLMRejectedError (a rejected request) aborts the run
        lost = e.usage if isinstance(e.usage, LLMUsage) else LLMUsage()  # the time the failure cost
        return LabelResult(fallback, usage=lost, fallback_reason=f"label LLM call failed: {e}", **meta)
    items = parse_list_reply(response.text)
    labels, inserted = _finish_labels(items, task.target, max_labels)
    if not items or (inserted and len(labels) == 1):
        snippet = (response.text or "").strip().replace("\n", " ")[:80]
        return LabelResult(
            fallback,
            usage=response.usage,
            fallback_reason=f"label reply had no usable list: {snippet!r}",
            raw_reply=response.text,
            **meta,
        )
    return LabelResult(labels, usage=response.usage, raw_reply=response.text, goal_inserted=inserted, **meta)
