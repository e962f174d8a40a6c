"""Procedural scenes: ``procedural:<kind>:<seed>`` with kind office, school or home.

A generated scene is a corridor (spine) with a row of rooms on each side, every room with a door
onto the corridor and some with doors to their neighbours; offices may get a fenced outdoor area at
the end of the corridor. Room types are drawn from a kind-specific table and furnished from the
object–room prior table (:data:`~cogexplore.plugins.env.sim.objects.ROOM_PRIORS`): tall storage
against walls, wall-mounted objects on walls clear of doorways, small objects on surfaces, floor
objects kept clear of doorways. The result is the same mapping a scene file holds, validated by the
same parser, so a generated scene can be saved as YAML and edited. Objects the robot could not get
within reach of are removed, so every object is a reachable target. Same (kind, seed) gives the
same mapping and therefore the same :attr:`Scene.hash`.

Every scene of a kind holds its :data:`GUARANTEED` classes (the targets of
``conf/task/proc_<kind>.yaml``): the room priors alone leave them out of some seeds, so a scene that
lacks one after generation, or loses it to pruning, gets one placed by a repair step that draws from
its own random stream — scenes that had it are exactly what they were.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass

import numpy as np

from cogexplore.core.errors import SceneError
from cogexplore.core.grid import FREE
from cogexplore.plugins.env.sim.objects import OBJECT_CLASSES, ROOM_PRIORS
from cogexplore.plugins.env.sim.scene import Scene, parse_scene

KINDS = ("office", "school", "home")

# Against-the-wall floor furniture.
_WALL_HUGGERS = {"bookshelf", "cabinet", "filing cabinet", "locker", "refrigerator", "counter", "vending machine",
                 "sink", "toilet", "reception desk", "sofa", "bed", "water fountain"}


@dataclass(frozen=True)
class _KindSpec:
    length: tuple[float, float]  # corridor length range
    corridor_width: tuple[float, float]
    room_width: tuple[float, float]
    room_depth: tuple[float, float]
    required: tuple[str, ...]  # room types every scene of this kind has (once each)
    weights: dict[str, float]  # other room types
    door_width: float
    wall_height: float
    outdoor_p: float
    # Object classes every scene of this kind contains, whatever the seed: the targets of the
    # kind's task (conf/task/proc_<kind>.yaml). Each must be listed by the prior of a required room.
    guaranteed: tuple[str, ...] = ()


_KINDS: dict[str, _KindSpec] = {
    "office": _KindSpec((22, 40), (2.2, 2.8), (4.0, 8.0), (5.0, 8.0), ("lobby", "kitchen", "bathroom"),
                        {"office": 6, "conference": 2, "lounge": 1.5, "storage": 1}, 1.2, 3.0, 0.4, ("microwave",)),
    "school": _KindSpec((30, 48), (3.0, 3.6), (8.0, 10.0), (8.0, 11.0), ("lobby", "library", "bathroom"),
                        {"classroom": 7, "gym": 1, "storage": 1, "kitchen": 0.7}, 1.4, 3.2, 0.2,
                        ("fire extinguisher",)),
    "home": _KindSpec((9, 15), (1.6, 2.0), (3.2, 5.5), (3.5, 5.0), ("living room", "kitchen", "bathroom"),
                      {"bedroom": 4, "storage": 1, "office": 1}, 1.1, 2.6, 0.3, ("sofa",)),
}

#: Object classes every generated scene of a kind contains, for every seed (kind -> classes).
GUARANTEED: dict[str, tuple[str, ...]] = {k: s.guaranteed for k, s in _KINDS.items()}


def parse_procedural_ref(ref: str) -> tuple[str, int]:
    parts = ref.split(":")
    if len(parts) != 3 or parts[0] != "procedural" or parts[1] not in KINDS:
        raise SceneError(f"scene '{ref}': expected procedural:<kind>:<seed> with kind one of {', '.join(KINDS)}")
    try:
        seed = int(parts[2])
    except ValueError:
        raise SceneError(f"scene '{ref}': the seed must be an integer, got '{parts[2]}'") from None
    return parts[1], seed


def _r(v: float) -> float:
    return round(float(v) * 20) / 20  # 5 cm


class _Furnisher:
    """Places objects in one rectangular room, avoiding doorways and each other."""

    def __init__(self, rng, rect, doors, objects, prefix, sides=(0, 1, 2, 3)):
        self.rng, self.rect, self.doors, self.objects, self.prefix = rng, rect, doors, objects, prefix
        self.sides = sides  # walls that floor furniture may stand against
        self.footprints: list[tuple[float, float, float, float]] = []  # x0, y0, x1, y1 (floor objects)
        self.surfaces: list[dict] = []
        self.n = 0

    def _id(self, cls):
        self.n += 1
        return f"{self.prefix}_{cls.replace(' ', '_')}_{self.n}"

    def _clear_of_doors(self, x, y, margin):
        return all(math.hypot(x - dx, y - dy) > margin for dx, dy in self.doors)

    def _floor_clear_of_doors(self, x, y, ex, ey, box):
        return self._clear_of_doors(x, y, max(ex, ey) + 1.3)

    def _free(self, box, gap):
        x0, y0, x1, y1 = box
        return all(x1 + gap <= a0 or a1 + gap <= x0 or y1 + gap <= b0 or b1 + gap <= y0
                   for a0, b0, a1, b1 in self.footprints)

    def place(self, cls):
        oc = OBJECT_CLASSES[cls]
        rx0, ry0, rx1, ry1 = self.rect
        wth = 0.1  # half a wall plus a little
        for _ in range(25):
            if oc.placement == "furniture":
                if not self.surfaces:
                    return
                s = self.surfaces[int(self.rng.integers(len(self.surfaces)))]
                hw, hd = s["w"] / 2 - oc.size[0] / 2, s["d"] / 2 - oc.size[1] / 2
                if hw < 0 or hd < 0:
                    continue
                # The surface footprint is axis-aligned after swapping for 90° yaws.
                ex, ey = (hd, hw) if s["yaw"] % 180 else (hw, hd)
                x = _r(s["x"] + self.rng.uniform(-ex, ex) * 0.8)
                y = _r(s["y"] + self.rng.uniform(-ey, ey) * 0.8)
                self.objects.append({"id": self._id(cls), "class": cls, "on": s["id"], "at": [x, y]})
                return
            if oc.placement == "wall":
                side = int(self.rng.integers(4))
                half = oc.size[0] / 2 + 0.3
                if side in (0, 1):
                    lo, hi = rx0 + half, rx1 - half
                    if hi <= lo:
                        continue
                    x = _r(self.rng.uniform(lo, hi))
                    y = ry0 + wth if side == 0 else ry1 - wth
                else:
                    lo, hi = ry0 + half, ry1 - half
                    if hi <= lo:
                        continue
                    y = _r(self.rng.uniform(lo, hi))
                    x = rx0 + wth if side == 2 else rx1 - wth
                if not self._clear_of_doors(x, y, half + 0.8):
                    continue
                if oc.mount_height_m < 0.7 and not self._free((x - 0.4, y - 0.4, x + 0.4, y + 0.4), 0.0):
                    continue
                self.objects.append({"id": self._id(cls), "class": cls, "on": "wall", "at": [_r(x), _r(y)]})
                if oc.mount_height_m < 0.7:
                    self.footprints.append((x - 0.3, y - 0.3, x + 0.3, y + 0.3))
                return
            w, d, _ = oc.size
            if cls in _WALL_HUGGERS:
                side = int(self.rng.choice(self.sides))
                yaw = (0, 180, 270, 90)[side]  # back against the wall
                ex, ey = (w / 2, d / 2) if side < 2 else (d / 2, w / 2)
                if side == 0:
                    x, y = self.rng.uniform(rx0 + ex + wth, rx1 - ex - wth), ry0 + wth + ey
                elif side == 1:
                    x, y = self.rng.uniform(rx0 + ex + wth, rx1 - ex - wth), ry1 - wth - ey
                elif side == 2:
                    x, y = rx0 + wth + ex, self.rng.uniform(ry0 + ey + wth, ry1 - ey - wth)
                else:
                    x, y = rx1 - wth - ex, self.rng.uniform(ry0 + ey + wth, ry1 - ey - wth)
                gap = 0.1
            else:
                yaw = int(self.rng.choice([0, 90]))
                ex, ey = (w / 2, d / 2) if yaw == 0 else (d / 2, w / 2)
                margin = 0.9  # keep a walkway along the walls
                if rx1 - rx0 < 2 * (ex + margin) or ry1 - ry0 < 2 * (ey + margin):
                    continue
                xlo, xhi, ylo, yhi = rx0 + ex + margin, rx1 - ex - margin, ry0 + ey + margin, ry1 - ey - margin
                if xhi < xlo or yhi < ylo:  # an exact fit, lost to rounding: numpy refuses high < low
                    continue
                x = self.rng.uniform(xlo, xhi)
                y = self.rng.uniform(ylo, yhi)
                gap = 0.9
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            x, y = _r(x), _r(y)
            ex, ey = ex + 0.02, ey + 0.02
            box = (x - ex, y - ey, x + ex, y + ey)
            if box[0] < rx0 + 0.05 or box[2] > rx1 - 0.05 or box[1] < ry0 + 0.05 or box[3] > ry1 - 0.05:
                continue
            if not self._floor_clear_of_doors(x, y, ex, ey, box) or not self._free(box, gap):
                continue
            oid = self._id(cls)
            self.objects.append({"id": oid, "class": cls, "at": [x, y], "yaw_deg": yaw})
            self.footprints.append(box)
            if oc.surface:
                self.surfaces.append({"id": oid, "x": x, "y": y, "w": w, "d": d, "yaw": yaw})
            return


def _order(classes):
    """Floor furniture first (surfaces exist before what sits on them), wall objects, then small items."""
    rank = {"floor": 0, "wall": 1, "furniture": 2}
    return sorted(classes, key=lambda c: (rank[OBJECT_CLASSES[c].placement], -OBJECT_CLASSES[c].size[0]))


def generate_mapping(kind: str, seed: int) -> dict:
    """The scene mapping (as a scene file would hold it) of ``procedural:<kind>:<seed>``, before the
    unreachable objects are pruned; it holds every class of ``GUARANTEED[kind]``."""
    if kind not in _KINDS:
        raise SceneError(f"procedural scene kind '{kind}' unknown; kinds: {', '.join(KINDS)}")
    spec = _KINDS[kind]
    rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, zlib.crc32(kind.encode())])
    length = _r(rng.uniform(*spec.length))
    cw = _r(rng.uniform(*spec.corridor_width))
    depth_s = _r(rng.uniform(*spec.room_depth))
    depth_n = _r(rng.uniform(*spec.room_depth))
    y_c0, y_c1 = depth_s, depth_s + cw
    rooms = [{"id": "corridor", "type": "hallway", "rect": [0.0, y_c0, length, y_c1], "name": "corridor"}]
    doors: list[dict] = []
    windows: list[dict] = []
    slots = []  # (rect, corridor-side y, side)
    for side in ("s", "n"):
        x = 0.0
        while length - x > 0.1:
            w = _r(rng.uniform(*spec.room_width))
            if length - x - w < spec.room_width[0]:
                w = length - x
            rect = [x, 0.0, x + w, y_c0] if side == "s" else [x, y_c1, x + w, y_c1 + depth_n]
            slots.append((rect, y_c0 if side == "s" else y_c1, side))
            x += w
    types = list(spec.required)
    others = list(spec.weights)
    p = np.array([spec.weights[t] for t in others], dtype=float)
    while len(types) < len(slots):
        types.append(others[int(rng.choice(len(others), p=p / p.sum()))])
    types = types[: len(slots)]
    order = rng.permutation(len(slots))
    room_doors: dict[int, list[tuple[float, float]]] = {}
    for k, slot_i in enumerate(order):
        rect, cy, side = slots[slot_i]
        rtype = types[k]
        rid = f"{rtype.replace(' ', '_')}_{slot_i}"
        rooms.append({"id": rid, "type": rtype, "rect": [_r(v) for v in rect]})
        x0, x1 = rect[0], rect[2]
        dw = spec.door_width if rtype not in ("lobby", "gym", "library") else spec.door_width + 0.6
        lo, hi = x0 + dw / 2 + 0.35, x1 - dw / 2 - 0.35
        dx = _r(rng.uniform(lo, hi)) if hi > lo else _r((x0 + x1) / 2)
        doors.append({"at": [dx, cy], "width": dw})
        room_doors[slot_i] = [(dx, cy)]
        if rng.random() < 0.25 and x1 - x0 > 3.0:
            windows.append({"at": [_r((x0 + x1) / 2 + (1.5 if dx < (x0 + x1) / 2 else -1.5)), cy],
                            "width": 1.5, "sill": 0.9})
        outer_y = rect[1] if side == "s" else rect[3]
        if rng.random() < 0.6 and x1 - x0 > 2.5:
            windows.append({"at": [_r((x0 + x1) / 2), outer_y], "width": _r(min(3.0, x1 - x0 - 1.0)),
                            "sill": 0.9 if rng.random() < 0.7 else 0.0})
    # Connecting doors between neighbours on the same side.
    by_side: dict[str, list[int]] = {"s": [], "n": []}
    for i, (_rect, _, side) in enumerate(slots):
        by_side[side].append(i)
    for idx in by_side.values():
        for a, b in zip(idx, idx[1:]):
            if rng.random() < 0.25:
                rect = slots[a][0]
                ya, yb = rect[1] + 1.0, rect[3] - 1.0
                if yb > ya:
                    y = _r(rng.uniform(ya, yb))
                    doors.append({"at": [rect[2], y], "width": spec.door_width})
                    room_doors[a].append((rect[2], y))
                    room_doors[b].append((rect[2], y))
    outdoor = rng.random() < spec.outdoor_p
    if outdoor:
        ow = _r(rng.uniform(8, 16))
        rooms.append({"id": "outdoor", "type": "outdoor", "rect": [length, 0.0, length + ow, y_c1 + depth_n]})
        doors.append({"at": [length, _r((y_c0 + y_c1) / 2)], "width": 1.6})

    objects: list[dict] = []
    corridor_doors = [tuple(d["at"]) for d in doors]
    hall = _Furnisher(rng, (0.0, y_c0, length, y_c1), corridor_doors, objects, "corridor", sides=(0,))
    for cls in _order([c for c, (p_, n) in ROOM_PRIORS["hallway"].objects.items() if rng.random() < p_]):
        oc = OBJECT_CLASSES[cls]
        if oc.placement == "floor" and (cls not in _WALL_HUGGERS or cw < 2.2):
            continue  # keep the corridor open: floor objects only against its south wall, if wide
        for _ in range(int(rng.integers(1, ROOM_PRIORS["hallway"].objects[cls][1] + 1))):
            hall.place(cls)
    for k, slot_i in enumerate(order):
        rect = rooms[k + 1]["rect"]
        prior = ROOM_PRIORS[types[k]]
        f = _Furnisher(rng, tuple(rect), room_doors[slot_i], objects, rooms[k + 1]["id"])
        chosen = [c for c, (p_, n) in prior.objects.items() if rng.random() < p_]
        for cls in _order(chosen):
            for _ in range(int(rng.integers(1, prior.objects[cls][1] + 1))):
                f.place(cls)
    if outdoor:
        rect = rooms[-1]["rect"]
        f = _Furnisher(rng, tuple(rect), [tuple(doors[-1]["at"])], objects, "outdoor")
        for cls in _order([c for c, (p_, n) in ROOM_PRIORS["outdoor"].objects.items() if rng.random() < p_]):
            for _ in range(int(rng.integers(1, ROOM_PRIORS["outdoor"].objects[cls][1] + 1))):
                f.place(cls)
    mapping = {
        "name": f"procedural-{kind}-{seed}",
        "description": f"Procedurally generated {kind} (seed {seed}).",
        "defaults": {"wall_height": spec.wall_height, "wall_thickness": 0.15, "door_width": spec.door_width,
                     "door_height": 2.1},
        "rooms": rooms,
        "doors": doors,
        "windows": windows,
        "objects": objects,
    }
    return _guarantee(mapping, kind, seed, "generation")


def _missing(mapping: dict, kind: str) -> list[str]:
    present = {o["class"] for o in mapping["objects"]}
    return [c for c in _KINDS[kind].guaranteed if c not in present]


def _inside(p, rect, tol: float = 0.0) -> bool:
    return rect[0] - tol <= p[0] <= rect[2] + tol and rect[1] - tol <= p[1] <= rect[3] + tol


def _on_edge(p, rect, tol: float = 0.2) -> bool:
    x0, y0, x1, y1 = rect
    on_x = min(abs(p[0] - x0), abs(p[0] - x1)) <= tol and y0 - tol <= p[1] <= y1 + tol
    on_y = min(abs(p[1] - y0), abs(p[1] - y1)) <= tol and x0 - tol <= p[0] <= x1 + tol
    return on_x or on_y


class _RoomRefurnisher(_Furnisher):
    """A :class:`_Furnisher` for a room that is already furnished: it knows the room's doors, floor
    footprints and surfaces from the mapping, and gives ids no other object has."""

    def __init__(self, rng, mapping: dict, room: dict, objects: list[dict]) -> None:
        rect = tuple(room["rect"])
        mine = [d for d in mapping["doors"] if _on_edge(d["at"], rect)]
        # The corridor is furnished along its south wall only (see generate_mapping).
        super().__init__(rng, rect, [tuple(d["at"]) for d in mine], objects, f"{room['id']}_extra",
                         sides=(0,) if room["type"] == "hallway" else (0, 1, 2, 3))
        self.owners: list[str | None] = []  # id of the floor object of each footprint
        self.displaced: list[tuple[tuple[float, float, float, float], str]] = []
        #: Keep floor objects out of each doorway's approach (its width plus 0.1 m each side, 1 m
        #: deep) instead of the generator's rule (centre 1.3 m beyond the object's half size from
        #: every door), which no spot of a small room with three doors may meet for a sofa.
        self.relaxed = False
        self.approaches = []
        for d in mine:
            (dx, dy), hw = d["at"], d["width"] / 2 + 0.1
            vertical = min(abs(dx - rect[0]), abs(dx - rect[2])) <= 0.2  # the door is in an x = const wall
            self.approaches.append((dx - 1.0, dy - hw, dx + 1.0, dy + hw) if vertical
                                   else (dx - hw, dy - 1.0, dx + hw, dy + 1.0))
        for o in objects:
            if not _inside(o["at"], rect):
                continue
            oc = OBJECT_CLASSES[o["class"]]
            on = o.get("on", oc.placement)
            x, y = o["at"]
            if on == "wall":
                if oc.mount_height_m < 0.7:
                    self.footprints.append((x - 0.3, y - 0.3, x + 0.3, y + 0.3))
                    self.owners.append(None)  # wall objects stay
            elif on == "floor":
                w, d, _ = oc.size
                yaw = int(o.get("yaw_deg", 0))
                ex, ey = ((w / 2, d / 2) if yaw % 180 == 0 else (d / 2, w / 2))
                ex, ey = ex + 0.02, ey + 0.02
                self.footprints.append((x - ex, y - ey, x + ex, y + ey))
                self.owners.append(o["id"])
                if oc.surface:
                    self.surfaces.append({"id": o["id"], "x": x, "y": y, "w": w, "d": d, "yaw": yaw})
        self.taken = {o["id"] for o in objects}

    def clear_floor(self) -> None:
        """Place as if the room's floor furniture were not there; :meth:`cleared` then names what
        the new objects displace."""
        self.displaced = [(b, oid) for b, oid in zip(self.footprints, self.owners) if oid is not None]
        self.footprints = [b for b, oid in zip(self.footprints, self.owners) if oid is None]
        self.owners = [None] * len(self.footprints)
        self.surfaces = []

    def cleared(self) -> set[str]:
        new = self.footprints[len(self.owners):]
        gap = 0.1
        return {oid for (x0, y0, x1, y1), oid in self.displaced
                if any(not (x1 + gap <= a0 or a1 + gap <= x0 or y1 + gap <= b0 or b1 + gap <= y0)
                       for a0, b0, a1, b1 in new)}

    def _floor_clear_of_doors(self, x, y, ex, ey, box):
        if not self.relaxed:
            return super()._floor_clear_of_doors(x, y, ex, ey, box)
        return all(box[2] <= a0 or a1 <= box[0] or box[3] <= b0 or b1 <= box[1] for a0, b0, a1, b1 in self.approaches)

    def _id(self, cls):
        oid = super()._id(cls)
        while oid in self.taken:
            oid = super()._id(cls)
        self.taken.add(oid)
        return oid


_GUARANTEE_TRIES = 40


def _guarantee(mapping: dict, kind: str, seed: int, stage: str) -> dict:
    """``mapping`` with one object added for each of the kind's guaranteed classes it lacks.

    The object goes into a room whose prior lists its class (on a surface from that prior, placed
    first if the room has none), if need be displacing that room's floor furniture. The draws come
    from a stream of their own (seeded by kind, seed and ``stage``), so a scene that already holds
    every guaranteed class is returned unchanged and its generation stream is not shifted; added
    objects have ``_extra_`` in their id.
    """
    missing = _missing(mapping, kind)
    if not missing:
        return mapping
    rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, zlib.crc32(kind.encode()), zlib.crc32(stage.encode())])
    objects = [dict(o) for o in mapping["objects"]]
    for cls in missing:
        oc = OBJECT_CLASSES[cls]
        hosts = [r for r in mapping["rooms"] if cls in ROOM_PRIORS[r["type"]].objects
                 and not (r["type"] == "hallway" and oc.placement == "floor")]  # the corridor stays open
        if not hosts:
            raise SceneError(f"procedural:{kind}:{seed}: no room can hold the guaranteed '{cls}' "
                             f"(no room type whose prior lists it)")
        for attempt in range(_GUARANTEE_TRIES):
            room = hosts[int(rng.integers(len(hosts)))]
            f = _RoomRefurnisher(rng, mapping, room, objects)
            # First as the generator would, then with the doorway-approach rule, and last making room
            # by removing the floor furniture in the way (a small room with three doors may hold
            # no sofa otherwise).
            f.relaxed = attempt >= _GUARANTEE_TRIES // 4
            if attempt >= 3 * _GUARANTEE_TRIES // 4:
                f.clear_floor()
            n = len(objects)
            if oc.placement == "furniture" and not f.surfaces:
                prior = ROOM_PRIORS[room["type"]].objects
                for sc in [c for c in prior if OBJECT_CLASSES[c].surface]:
                    f.place(sc)
                    if f.surfaces:
                        break
            f.place(cls)
            if any(o["class"] == cls for o in objects[n:]):
                gone = _dependants({"objects": objects}, f.cleared())
                objects[:] = [o for o in objects if o["id"] not in gone]
                break
            del objects[n:]  # a surface placed for it stays only if the object went on it
        else:
            raise SceneError(f"procedural:{kind}:{seed}: could not place the guaranteed '{cls}' "
                             f"in {_GUARANTEE_TRIES} tries")
    return dict(mapping, objects=objects)


def _dependants(mapping: dict, bad: set[str]) -> set[str]:
    bad = set(bad)
    changed = True
    while changed:
        changed = False
        for o in mapping["objects"]:
            if o["id"] not in bad and o.get("on") in bad:
                bad.add(o["id"])
                changed = True
    return bad


def _prune_unreachable(mapping: dict, source: str) -> dict:
    """Drop floor furniture that cuts rooms off, then objects the robot cannot get within 1 m of."""
    from cogexplore.plugins.env.sim.geometry import footprint_distance
    from cogexplore.plugins.env.sim.world import World

    for _ in range(4):
        world = World(parse_scene(mapping, source), validate_connectivity=False)
        if not world.disconnected_rooms:
            break
        # Furniture blocks a doorway or the corridor: clear the floor of the cut-off rooms and the corridor.
        ids = {world.rooms[i].id for i in world.disconnected_rooms} | {"corridor"}
        bad = {o.id for o in world.objects if o.on == "floor" and world.rooms[o.room].id in ids}
        mapping = dict(mapping, objects=[o for o in mapping["objects"] if o["id"] not in _dependants(mapping, bad)])
    from cogexplore.plugins.env.sim.groundtruth import visible_from

    g = world.grid
    ok = (g.cells == FREE) & world.main_component
    bad = set()
    for o in world.objects:
        reach = 1.0 + max(o.size[:2])
        (iy0, ix0), (iy1, ix1) = (g.world_to_index(np.array([o.x - reach, o.y - reach])),
                                  g.world_to_index(np.array([o.x + reach, o.y + reach])))
        iy0, ix0 = max(int(iy0), 0), max(int(ix0), 0)
        iy, ix = np.nonzero(ok[iy0:int(iy1) + 1, ix0:int(ix1) + 1])
        cand = g.index_to_world(iy + iy0, ix + ix0)
        if len(cand):
            cand = cand[footprint_distance(cand, o.x, o.y, o.yaw, o.size[0], o.size[1], o.shape) <= 0.9]
        if len(cand) == 0:
            bad.add(o.id)
            continue
        step = max(1, len(cand) // 40)  # a sample of the cells in reach is enough to find a view
        eye = np.column_stack([cand[::step], np.full(len(cand[::step]), 0.7)])
        if not visible_from(world, eye, o).any():
            bad.add(o.id)
    if not bad:
        return mapping
    bad = _dependants(mapping, bad)
    return dict(mapping, objects=[o for o in mapping["objects"] if o["id"] not in bad])


_PRUNE_REPAIRS = 5


def generate_scene(kind: str, seed: int) -> Scene:
    """The validated :class:`Scene` of ``procedural:<kind>:<seed>``: every object reachable, every class
    of ``GUARANTEED[kind]`` present (a one-line :class:`SceneError` if that cannot be met)."""
    source = f"procedural:{kind}:{seed}"
    mapping = _prune_unreachable(generate_mapping(kind, seed), source)
    for attempt in range(_PRUNE_REPAIRS):
        if not _missing(mapping, kind):
            break
        # Pruning dropped a guaranteed object (it blocked a doorway, had no view, or stood on
        # furniture that did): place it again elsewhere, from a stream of its own.
        mapping = _prune_unreachable(_guarantee(mapping, kind, seed, f"after pruning {attempt}"), source)
    if _missing(mapping, kind):
        raise SceneError(f"{source}: no reachable '{_missing(mapping, kind)[0]}' after {_PRUNE_REPAIRS} "
                         f"placements; every {kind} must have one")
    return parse_scene(mapping, source, name=mapping["name"])
