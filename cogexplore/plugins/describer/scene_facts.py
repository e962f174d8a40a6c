"""What the simulated cameras actually show, and VQA-style answers derived from it.

:func:`scene_facts` reads the simulator's instance and region layers of every camera; the
``answer_*`` functions turn those facts into the short answers a VQA model would give to the
question kinds the paper's prompts produce: the setting, the room type, the prominent objects,
counts, and yes/no presence ("Is there a …").
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from cogexplore.core.labels import normalize_label, query_class_score
from cogexplore.core.types import Observation

#: Region-type keywords -> the kind of setting the first starter question asks about.
SETTING_KEYWORDS: list[tuple[str, tuple[str, ...]]] = [
    (
        "domestic",
        ("kitchen", "bedroom", "living", "bathroom", "dining", "apartment", "house", "home", "laundry"),
    ),
    (
        "office",
        (
            "office",
            "conference",
            "meeting",
            "cubicle",
            "lobby",
            "reception",
            "break room",
            "copy",
            "workspace",
        ),
    ),
    ("educational", ("classroom", "school", "library", "lecture", "lab", "auditorium", "gym")),
    (
        "industrial",
        ("warehouse", "factory", "garage", "workshop", "storage", "loading", "plant room", "utility"),
    ),
    ("natural", ("outdoor", "park", "garden", "forest", "yard", "field")),
]

_CAMERA_PLACE = {"front": "in front", "left": "on the left", "right": "on the right", "rear": "behind"}


@dataclass
class SeenObject:
    """One object class as seen across the cameras."""

    label: str
    count: int = 0
    pixels: int = 0
    nearest_m: float = float("inf")
    camera_pixels: dict[str, int] = field(default_factory=dict)

    @property
    def main_camera(self) -> str:
        return max(self.camera_pixels, key=lambda k: self.camera_pixels[k]) if self.camera_pixels else ""


@dataclass
class SceneFacts:
    """Object classes (by visible area) and region types (by pixel share) in view."""

    objects: dict[str, SeenObject] = field(default_factory=dict)
    regions: list[tuple[str, float]] = field(default_factory=list)
    #: (region type, camera) of other rooms seen through an opening (a doorway, a corridor mouth).
    openings: list[tuple[str, str]] = field(default_factory=list)

    def ranked(self) -> list[SeenObject]:
        return sorted(self.objects.values(), key=lambda o: (-o.pixels, o.label))

    def matching(self, phrase: str, threshold: float = 0.75) -> list[SeenObject]:
        """Seen classes that answer a request for ``phrase`` (adjectives in the phrase allowed)."""
        words = set(normalize_label(phrase).split())
        out = []
        for obj in self.ranked():
            cls_words = set(normalize_label(obj.label).split())
            if query_class_score(phrase, obj.label) >= threshold or (cls_words and cls_words <= words):
                out.append(obj)
        return out

    def region_matching(self, phrase: str) -> list[str]:
        words = set(normalize_label(phrase).split())
        return [
            t
            for t, _ in self.regions
            if set(normalize_label(t).split()) <= words or query_class_score(phrase, t) >= 0.75
        ]


def scene_facts(
    observation: Observation, min_pixels: int = 40, max_range_m: float = 8.0, min_region_share: float = 0.1
) -> SceneFacts:
    """Aggregate the visible instances and regions of all cameras of ``observation``."""
    facts = SceneFacts()
    region_px: dict[str, int] = {}
    counted: set[tuple[int, str]] = set()
    for name in sorted(observation.cameras):
        frame = observation.cameras[name]
        if frame.instance_ids is not None and frame.instance_labels:
            ids = frame.instance_ids
            for iid, count in _id_counts(ids):
                label = frame.instance_labels.get(iid)
                if label is None or count < min_pixels:
                    continue
                d = frame.depth[ids == iid]
                d = d[np.isfinite(d)]
                near = float(np.min(d)) if d.size else float("inf")
                if near > max_range_m:
                    continue
                obj = facts.objects.setdefault(label, SeenObject(label))
                if (iid, label) not in counted:  # one instance seen by two cameras counts once
                    counted.add((iid, label))
                    obj.count += 1
                obj.pixels += count
                obj.nearest_m = min(obj.nearest_m, near)
                obj.camera_pixels[name] = obj.camera_pixels.get(name, 0) + count
        if frame.region_ids is not None and frame.region_types:
            for rid, count in _id_counts(frame.region_ids):
                rtype = frame.region_types.get(rid)
                if rtype:
                    region_px[rtype] = region_px.get(rtype, 0) + count
    facts.openings = _openings(observation, min_region_share)
    total = sum(region_px.values())
    if total:
        shares = sorted(((t, n / total) for t, n in region_px.items()), key=lambda x: (-x[1], x[0]))
        facts.regions = [(t, s) for t, s in shares if s >= min_region_share] or shares[:1]
    return facts


def _id_counts(ids: np.ndarray) -> list[tuple[int, int]]:
    """(id, pixel count) of each non-negative id in ``ids``, ascending (negative ids: none)."""
    counts = np.bincount(ids[ids >= 0].ravel())
    present = np.flatnonzero(counts)
    return list(zip(present.tolist(), counts[present].tolist()))


def _openings(observation: Observation, min_share: float) -> list[tuple[str, str]]:
    """Other rooms filling at least ``min_share`` of a camera's view: seen through an opening.

    The robot's own room is the one most of the floor just around it (the cameras' bottom rows)
    belongs to; a region id, not a type, so that a neighbouring room of the same type counts.
    """
    frames = [observation.cameras[n] for n in sorted(observation.cameras)]
    frames = [f for f in frames if f.region_ids is not None and f.region_types]
    near = [f.region_ids[int(0.85 * f.region_ids.shape[0]) :].ravel() for f in frames]
    near_all = np.concatenate(near) if near else np.zeros(0, dtype=np.int32)
    near_all = near_all[near_all >= 0]
    if near_all.size == 0:
        return []
    here = int(np.bincount(near_all).argmax())
    out = []
    for f in frames:
        present = _id_counts(f.region_ids)
        total = sum(count for _, count in present)
        for rid, count in present:
            rtype = f.region_types.get(rid)
            if rid != here and rtype and count >= min_share * total:
                out.append((rtype, f.name))
    return out


# -- wording ---------------------------------------------------------------------------------------
def plural(label: str) -> str:
    words = label.split()
    w = words[-1] if words else label
    if w.endswith(("s", "x", "ch", "sh")):
        w += "es"
    elif w.endswith("y") and len(w) > 1 and w[-2] not in "aeiou":
        w = w[:-1] + "ies"
    else:
        w += "s"
    return " ".join(words[:-1] + [w])


def with_article(label: str) -> str:
    return ("an " if label[:1].lower() in "aeiou" else "a ") + label


def counted(label: str, n: int) -> str:
    return with_article(label) if n == 1 else f"{n} {plural(label)}"


def place(camera: str) -> str:
    return _CAMERA_PLACE.get(camera, f"in the {camera} view" if camera else "in view")


def join_words(items: list[str]) -> str:
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def setting_of(region_types: list[str]) -> str:
    for kind, keys in SETTING_KEYWORDS:
        if any(k in t.lower() for t in region_types for k in keys):
            return kind
    return "indoor"


# -- answers ---------------------------------------------------------------------------------------
def answer_setting(region_types: list[str]) -> str:
    kind = setting_of(region_types)
    where = f" ({', '.join(region_types[:3])})" if region_types else ""
    if kind == "natural":
        return f"This is a natural outdoor setting{where}."
    if kind == "indoor":
        return f"This is an indoor setting{where}."
    return f"This is an indoor {kind} setting{where}."


_PLACE_NOUNS = (
    "room",
    "office",
    "hallway",
    "corridor",
    "hall",
    "kitchen",
    "lobby",
    "classroom",
    "bathroom",
    "bedroom",
    "library",
    "lab",
    "laboratory",
    "garage",
    "warehouse",
    "area",
    "space",
    "entrance",
    "reception",
    "cafeteria",
    "gym",
    "storage",
    "closet",
    "stairwell",
    "staircase",
    "restroom",
    "toilet",
    "workshop",
    "yard",
    "garden",
    "park",
    "lounge",
)


def place_noun(region_type: str) -> str:
    """A region type as a noun phrase ("conference" -> "conference area")."""
    words = region_type.replace("_", " ").split()
    if not words:
        return "area"
    return " ".join(words) if words[-1].lower() in _PLACE_NOUNS else " ".join(words) + " area"


def answer_room(region_types: list[str]) -> str:
    if not region_types:
        return "It is hard to tell what kind of room this is."
    names = [place_noun(t) for t in region_types]
    text = f"It looks like {with_article(names[0])}"
    if len(names) > 1:
        text += f", with {join_words([with_article(t) for t in names[1:3]])} also in view"
    return text + "."


def opening_phrase(openings: list[tuple[str, str]]) -> str:
    """ "an opening to a hallway on the left and an office in front" (first mention per room type)."""
    seen: dict[str, str] = {}
    for rtype, camera in openings:
        seen.setdefault(rtype, camera)
    parts = [f"{with_article(place_noun(t))} {place(c)}" for t, c in seen.items()]
    return f"an opening to {join_words(parts)}" if parts else ""


def answer_prominent(
    objects: list[SeenObject], max_listed: int = 6, openings: list[tuple[str, str]] | None = None
) -> str:
    by_place: dict[str, list[str]] = {}
    for obj in objects[:max_listed]:
        by_place.setdefault(place(obj.main_camera), []).append(counted(obj.label, obj.count))
    parts = [f"{join_words(items)} {where}" for where, items in by_place.items()]
    if openings:
        parts.append(opening_phrase(openings))
    if not parts:
        return "Only walls and floor are visible."
    return "The most prominent features are " + "; ".join(parts) + "."


#: Words for ways out of a room; a presence question about them is answered from the openings.
DOOR_WORDS = frozenset({"door", "doorway", "opening", "entrance", "exit", "passage", "archway", "entryway"})


def asks_about_doors(phrase: str) -> bool:
    """True when one of the phrase's alternatives names a way out of a room."""
    for alt in alternatives(phrase) or [phrase]:
        words = normalize_label(alt).split()
        if words and words[-1] in DOOR_WORDS:
            return True
    return False


def answer_opening(openings: list[tuple[str, str]]) -> str:
    return f"Yes, there is {opening_phrase(openings)}."


def answer_presence(
    phrase: str, found: list[SeenObject], regions: list[str], openings: list[tuple[str, str]] | None = None
) -> str:
    if openings:
        return answer_opening(openings)
    if found:
        obj = found[0]
        verb = "is" if obj.count == 1 else "are"
        return f"Yes, there {verb} {counted(obj.label, obj.count)} {place(obj.main_camera)}."
    if regions:
        return f"Yes, {with_article(regions[0])} is visible."
    alts = alternatives(phrase) or [phrase]
    plural_phrase = any(normalize_label(a) != " ".join(a.lower().split()) for a in alts)
    return f"No, there {'are' if plural_phrase else 'is'} no {' or '.join(alts)} in the image."


def answer_count(phrase: str, found: list[SeenObject]) -> str:
    n = sum(o.count for o in found)
    label = found[0].label if found else normalize_label(phrase)
    if n == 0:
        return f"There are no {plural(label)}."
    return f"There {'is' if n == 1 else 'are'} {counted(label, n)}."


# -- question kinds --------------------------------------------------------------------------------
_PRESENCE = re.compile(
    r"^(?:(?:is|are)\s+there|can\s+you\s+see|do\s+you\s+see|"
    r"(?:does|do)\s+(?:the|this)\s+(?:image|scene|picture|photo|environment|room|area)\s+(?:show|contain|include|have))"
    r"\s+(?P<obj>.+)$",
    re.I,
)
_PRESENCE_VISIBLE = re.compile(
    r"^(?:is|are)\s+(?:an?|any|some|the)\s+(?P<obj>.+?)\s+(?:visible|present|seen|shown)\b", re.I
)
_IS_THIS = re.compile(
    r"^(?:is|does)\s+(?:this|it|the\s+(?:image|scene|picture|room|area|space|environment))\s+"
    r"(?:look\s+like\s+|appear\s+to\s+be\s+|show\s+|contain\s+)?(?P<obj>.+)$",
    re.I,
)
_COUNT = re.compile(r"^how\s+many\s+(?P<obj>.+?)(?:\s+(?:are|is|can|do)\b.*)?$", re.I)
_TRAILING = re.compile(
    r"\s+(?:visible|present|nearby|anywhere|around|here|in\s+view|"
    r"mounted|placed|hanging|located|installed|sitting|standing|lying|attached|"
    r"(?:in|within|inside)\s+(?:the|this)\s+(?:image|scene|picture|photo|environment|room|area|space|view)|"
    r"(?:on|near|by|against|along)\s+(?:the|a)\s+\w+)\b.*$",
    re.I,
)


def object_phrase(raw: str) -> str:
    s = raw.strip().rstrip("?.! ")
    s = _TRAILING.sub("", s)
    lead = re.compile(r"^(?:any|some|a|an|the|signs?\s+of|kinds?\s+of|types?\s+of)\s+", re.I)
    while (t := lead.sub("", s)) != s:
        s = t
    return s.strip()


def alternatives(phrase: str) -> list[str]:
    parts = re.split(r",\s*|\s+or\s+|\s+and/or\s+|\s+and\s+", phrase)
    return [p.strip() for p in (object_phrase(p) for p in parts) if p.strip()]


def classify(question: str) -> tuple[str, str]:
    """(kind, object phrase): kind is presence, count, setting, room, prominent or other."""
    q = " ".join(question.strip().split())
    ql = q.lower()
    if m := _COUNT.match(q):
        return "count", object_phrase(m.group("obj"))
    if m := (_PRESENCE.match(q) or _PRESENCE_VISIBLE.match(q)):
        return "presence", object_phrase(m.group("obj"))
    if any(
        k in ql
        for k in (
            "setting",
            "indoor",
            "outdoor",
            "kind of environment",
            "type of environment",
            "domestic",
            "industrial",
        )
    ):
        return "setting", ""
    if ql.startswith(("what", "which")) and any(
        k in ql for k in ("room", "area", "space", "building", "place")
    ):
        return "room", ""
    if m := _IS_THIS.match(q):
        return "presence", object_phrase(m.group("obj"))
    if any(
        k in ql for k in ("prominent", "feature", "objects", "furniture", "items", "describe", "what can")
    ):
        return "prominent", ""
    return "other", ""
