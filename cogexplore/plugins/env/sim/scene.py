"""Scene files: parsing and schema validation (see ``scenes/SCENES.md`` for the format).

A scene is plain data: rooms (polygons with a semantic type), extra walls, doorways, windows and
objects. :func:`parse_scene` validates a loaded YAML mapping field by field and raises a
:class:`~cogexplore.core.errors.SceneError` whose one-line message names the file, the field path
and the problem. Geometric checks (overlapping or disconnected rooms, doors off any wall,
unreachable targets) happen when the :class:`~cogexplore.plugins.env.sim.world.World` is built.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cogexplore.core.errors import SceneError
from cogexplore.plugins.env.sim.objects import OBJECT_CLASSES, ROOM_TYPES, object_class

#: Directory of the scenes shipped with the package.
BUILTIN_SCENE_DIR = Path(__file__).with_name("scenes")


@dataclass
class SceneDefaults:
    """Scene-wide defaults; every field may be set in the file's ``defaults`` mapping."""

    wall_height: float = 3.0
    wall_thickness: float = 0.15
    door_width: float = 1.0
    door_height: float = 2.1
    fence_height: float = 1.2  # boundary of outdoor regions not shared with a building


@dataclass
class Room:
    id: str
    type: str
    polygon: list[tuple[float, float]]
    height: float
    outdoor: bool
    name: str = ""


@dataclass
class WallSpec:
    a: tuple[float, float]
    b: tuple[float, float]
    height: float
    thickness: float
    glass: bool
    where: str  # field path, for error messages


@dataclass
class DoorSpec:
    at: tuple[float, float]
    width: float
    height: float | None  # None: full-height opening
    where: str


@dataclass
class WindowSpec:
    at: tuple[float, float]
    width: float
    sill: float
    top: float | None  # None: up to the top of the wall
    where: str


@dataclass
class ObjectSpec:
    id: str
    cls: str
    at: tuple[float, float] | None
    yaw_deg: float
    size: tuple[float, float, float]
    colour: tuple[int, int, int]
    on: str  # "floor", "wall" or the id of the supporting object
    z: float | None
    where: str


@dataclass
class Scene:
    """A validated scene description (geometry not yet built)."""

    name: str
    source: str  # file path or generator reference, for messages
    defaults: SceneDefaults
    rooms: list[Room]
    walls: list[WallSpec] = field(default_factory=list)
    doors: list[DoorSpec] = field(default_factory=list)
    windows: list[WindowSpec] = field(default_factory=list)
    objects: list[ObjectSpec] = field(default_factory=list)
    raw: dict[str, Any] = field(default_factory=dict)

    @property
    def hash(self) -> str:
        """Stable content hash (sha256 of the canonical JSON of the parsed data)."""
        return scene_hash(self.raw)

    def fail(self, where: str, problem: str) -> SceneError:
        return SceneError(f"{self.source}: {where}: {problem}")


def scene_hash(raw: dict[str, Any]) -> str:
    text = json.dumps(raw, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


# -- field readers ------------------------------------------------------------------------------


class _Reader:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, problem: str) -> SceneError:
        return SceneError(f"{self.source}: {where}: {problem}")

    def mapping(self, value: Any, where: str, allowed: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(where, f"expected a mapping, got {type(value).__name__}")
        for k in value:
            if k not in allowed:
                raise self.fail(f"{where}.{k}" if where else str(k),
                                f"unknown field; allowed: {', '.join(sorted(allowed))}")
        return value

    def required(self, m: dict[str, Any], key: str, where: str) -> Any:
        if key not in m or m[key] is None:
            raise self.fail(f"{where}.{key}" if where else key, "missing required field")
        return m[key]

    def number(self, value: Any, where: str, minimum: float | None = None, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise self.fail(where, f"expected a number, got {value!r}")
        if positive and value <= 0:
            raise self.fail(where, f"must be > 0, got {value!r}")
        if minimum is not None and value < minimum:
            raise self.fail(where, f"must be >= {minimum}, got {value!r}")
        return float(value)

    def string(self, value: Any, where: str) -> str:
        if not isinstance(value, str) or not value.strip():
            raise self.fail(where, f"expected a non-empty string, got {value!r}")
        return value.strip()

    def point(self, value: Any, where: str) -> tuple[float, float]:
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise self.fail(where, f"expected [x, y], got {value!r}")
        return (self.number(value[0], f"{where}[0]"), self.number(value[1], f"{where}[1]"))

    def numbers(self, value: Any, where: str, n: int, positive: bool = False) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise self.fail(where, f"expected a list of {n} numbers, got {value!r}")
        return tuple(self.number(v, f"{where}[{i}]", positive=positive) for i, v in enumerate(value))

    def boolean(self, value: Any, where: str) -> bool:
        if not isinstance(value, bool):
            raise self.fail(where, f"expected true or false, got {value!r}")
        return value

    def items(self, m: dict[str, Any], key: str, where: str = "") -> list[Any]:
        value = m.get(key, [])
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.fail(f"{where}{key}", f"expected a list, got {type(value).__name__}")
        return value


def _polygon_area(poly: list[tuple[float, float]]) -> float:
    s = 0.0
    for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]):
        s += x0 * y1 - x1 * y0
    return 0.5 * s


def _segments_cross(p1, p2, p3, p4) -> bool:
    """Proper crossing of segments p1p2 and p3p4 (touching endpoints does not count)."""

    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    d1, d2 = orient(p3, p4, p1), orient(p3, p4, p2)
    d3, d4 = orient(p1, p2, p3), orient(p1, p2, p4)
    return d1 * d2 < -1e-12 and d3 * d4 < -1e-12


def parse_scene(data: Any, source: str, name: str | None = None) -> Scene:
    """Validate a scene mapping (as loaded from YAML) and return a :class:`Scene`."""
    r = _Reader(source)
    top = r.mapping(data, "", {"name", "description", "defaults", "rooms", "walls", "doors", "windows",
                               "objects"})
    scene_name = r.string(top["name"], "name") if "name" in top else (name or Path(source).stem)

    d = SceneDefaults()
    if top.get("defaults") is not None:
        dm = r.mapping(top["defaults"], "defaults", set(SceneDefaults.__dataclass_fields__))
        for k, v in dm.items():
            setattr(d, k, r.number(v, f"defaults.{k}", positive=True))

    rooms_raw = r.required(top, "rooms", "")
    if not isinstance(rooms_raw, list) or not rooms_raw:
        raise r.fail("rooms", "expected a non-empty list of rooms")
    rooms: list[Room] = []
    ids: set[str] = set()
    for i, rm in enumerate(rooms_raw):
        w = f"rooms[{i}]"
        rm = r.mapping(rm, w, {"id", "type", "polygon", "rect", "height", "name"})
        rid = r.string(r.required(rm, "id", w), f"{w}.id")
        if rid in ids:
            raise r.fail(f"{w}.id", f"duplicate room id '{rid}'")
        ids.add(rid)
        rtype = r.string(r.required(rm, "type", w), f"{w}.type")
        if rtype not in ROOM_TYPES:
            raise r.fail(f"{w}.type", f"unknown room type '{rtype}'; known: {', '.join(ROOM_TYPES)}")
        if "rect" in rm:
            x0, y0, x1, y1 = r.numbers(rm["rect"], f"{w}.rect", 4)
            if x1 <= x0 or y1 <= y0:
                raise r.fail(f"{w}.rect", "expected [x0, y0, x1, y1] with x1 > x0 and y1 > y0")
            poly = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        else:
            praw = r.required(rm, "polygon", w)
            if not isinstance(praw, list) or len(praw) < 3:
                raise r.fail(f"{w}.polygon", "expected a list of at least 3 [x, y] points")
            poly = [r.point(p, f"{w}.polygon[{j}]") for j, p in enumerate(praw)]
            area = _polygon_area(poly)
            if abs(area) < 1e-6:
                raise r.fail(f"{w}.polygon", "polygon has zero area")
            if area < 0:
                poly = poly[::-1]
            n = len(poly)
            for a in range(n):
                for b in range(a + 2, n):
                    if a == 0 and b == n - 1:
                        continue
                    if _segments_cross(poly[a], poly[(a + 1) % n], poly[b], poly[(b + 1) % n]):
                        raise r.fail(f"{w}.polygon", f"edges {a} and {b} cross (polygon must be simple)")
        outdoor = rtype == "outdoor"
        height = r.number(rm["height"], f"{w}.height", positive=True) if "height" in rm else (
            d.fence_height if outdoor else d.wall_height)
        rooms.append(Room(rid, rtype, poly, height, outdoor, str(rm.get("name", rid))))

    walls = []
    for i, wm in enumerate(r.items(top, "walls")):
        w = f"walls[{i}]"
        wm = r.mapping(wm, w, {"from", "to", "height", "thickness", "glass"})
        a = r.point(r.required(wm, "from", w), f"{w}.from")
        b = r.point(r.required(wm, "to", w), f"{w}.to")
        if math.dist(a, b) < 1e-3:
            raise r.fail(w, "wall has zero length")
        walls.append(WallSpec(
            a, b,
            r.number(wm["height"], f"{w}.height", positive=True) if "height" in wm else d.wall_height,
            r.number(wm["thickness"], f"{w}.thickness", positive=True) if "thickness" in wm else d.wall_thickness,
            r.boolean(wm["glass"], f"{w}.glass") if "glass" in wm else False, w))

    doors = []
    for i, dm_ in enumerate(r.items(top, "doors")):
        w = f"doors[{i}]"
        dm_ = r.mapping(dm_, w, {"at", "width", "height"})
        at = r.point(r.required(dm_, "at", w), f"{w}.at")
        width = r.number(dm_["width"], f"{w}.width", positive=True) if "width" in dm_ else d.door_width
        if "height" in dm_ and dm_["height"] is None:
            height = None
        else:
            height = r.number(dm_["height"], f"{w}.height", positive=True) if "height" in dm_ else d.door_height
        doors.append(DoorSpec(at, width, height, w))

    windows = []
    for i, wm in enumerate(r.items(top, "windows")):
        w = f"windows[{i}]"
        wm = r.mapping(wm, w, {"at", "width", "sill", "top"})
        at = r.point(r.required(wm, "at", w), f"{w}.at")
        width = r.number(r.required(wm, "width", w), f"{w}.width", positive=True)
        sill = r.number(wm["sill"], f"{w}.sill", minimum=0.0) if "sill" in wm else 0.0
        top_ = r.number(wm["top"], f"{w}.top", positive=True) if wm.get("top") is not None else None
        if top_ is not None and top_ <= sill:
            raise r.fail(f"{w}.top", f"must be above the sill ({sill})")
        windows.append(WindowSpec(at, width, sill, top_, w))

    objects = []
    oids: set[str] = set()
    for i, om in enumerate(r.items(top, "objects")):
        w = f"objects[{i}]"
        om = r.mapping(om, w, {"id", "class", "at", "yaw_deg", "size", "colour", "on", "z"})
        cname = r.string(r.required(om, "class", w), f"{w}.class")
        oc = object_class(cname)
        if oc is None:
            raise r.fail(f"{w}.class", f"unknown object class '{cname}' (see objects.py; e.g. "
                         f"{', '.join(sorted(OBJECT_CLASSES)[:6])}, ...)")
        oid = r.string(om["id"], f"{w}.id") if "id" in om else f"{oc.name.replace(' ', '_')}_{i}"
        if oid in oids:
            raise r.fail(f"{w}.id", f"duplicate object id '{oid}'")
        oids.add(oid)
        on = r.string(om["on"], f"{w}.on") if "on" in om else ("furniture" if oc.placement == "furniture"
                                                               else oc.placement)
        if on == "furniture":
            raise r.fail(f"{w}.on", f"'{oc.name}' sits on furniture: give the supporting object's id")
        at = r.point(om["at"], f"{w}.at") if om.get("at") is not None else None
        if at is None and on in ("floor", "wall"):
            raise r.fail(f"{w}.at", "missing required field")
        size = r.numbers(om["size"], f"{w}.size", 3, positive=True) if "size" in om else oc.size
        colour = oc.colour
        if "colour" in om:
            c = r.numbers(om["colour"], f"{w}.colour", 3)
            if any(v < 0 or v > 255 for v in c):
                raise r.fail(f"{w}.colour", f"components must be 0..255, got {list(c)}")
            colour = tuple(int(v) for v in c)
        objects.append(ObjectSpec(
            oid, oc.name, at, r.number(om["yaw_deg"], f"{w}.yaw_deg") if "yaw_deg" in om else 0.0,
            tuple(size), tuple(colour), on,
            r.number(om["z"], f"{w}.z", minimum=0.0) if om.get("z") is not None else None, w))
    for o in objects:
        if o.on not in ("floor", "wall") and o.on not in oids:
            raise r.fail(f"{o.where}.on", f"no object with id '{o.on}' to sit on (use floor, wall or an object id)")

    raw = json.loads(json.dumps(data, default=str))
    return Scene(scene_name, source, d, rooms, walls, doors, windows, objects, raw)


# -- finding and loading ------------------------------------------------------------------------


def resolve_scene_file(ref: str, scene_dirs: list[str] | None = None) -> Path:
    """The file of a scene reference: a path to a file, or a name searched in ``scene_dirs`` then
    the built-in scenes."""
    p = Path(ref).expanduser()
    if p.suffix in (".yaml", ".yml") or "/" in ref:
        if p.is_file():
            return p
        raise SceneError(f"scene file not found: {ref}")
    searched = [Path(s).expanduser() for s in (scene_dirs or [])] + [BUILTIN_SCENE_DIR]
    for d in searched:
        for ext in (".yaml", ".yml"):
            f = d / f"{ref}{ext}"
            if f.is_file():
                return f
    raise SceneError(f"scene '{ref}' not found in: {', '.join(str(d) for d in searched)}")


def builtin_scene_names() -> list[str]:
    return sorted(p.stem for p in BUILTIN_SCENE_DIR.glob("*.yaml"))


_LOADERS: dict[bool, type] = {}


def _yaml_loader(fast: bool = False):
    """A safe YAML loader where only true/false are booleans (``on: wall`` must stay a string);
    ``fast``: the same loader on libyaml's parser, when PyYAML has it (cached)."""
    import re

    import yaml

    fast = fast and getattr(yaml, "__with_libyaml__", False)
    if fast not in _LOADERS:
        class Loader(yaml.CSafeLoader if fast else yaml.SafeLoader):
            pass

        Loader.yaml_implicit_resolvers = {
            k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:bool"]
            for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
        }
        Loader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                                     list("tTfF"))
        _LOADERS[fast] = Loader
    return _LOADERS[fast]


def load_yaml(text: str):
    import yaml

    try:
        return yaml.load(text, Loader=_yaml_loader(fast=True))
    except yaml.YAMLError:
        pass
    # Invalid: raise the pure-Python parser's error (its messages name the line and column).
    return yaml.load(text, Loader=_yaml_loader())


def load_scene_file(path: Path) -> Scene:
    import yaml

    try:
        data = load_yaml(path.read_text())
    except yaml.YAMLError as e:
        first = str(e).replace("\n", " ")
        raise SceneError(f"{path}: not valid YAML: {first}") from None
    except OSError as e:
        raise SceneError(f"{path}: cannot read: {e.strerror}") from None
    return parse_scene(data, str(path), name=path.stem)


def load_scene(ref: str, scene_dirs: list[str] | None = None) -> Scene:
    """Scene by reference: ``procedural:<kind>:<seed>``, a name, or a path to a YAML file."""
    if ref.startswith("procedural:"):
        from cogexplore.plugins.env.sim.procedural import generate_scene, parse_procedural_ref

        kind, seed = parse_procedural_ref(ref)
        return generate_scene(kind, seed)
    return load_scene_file(resolve_scene_file(ref, scene_dirs))
