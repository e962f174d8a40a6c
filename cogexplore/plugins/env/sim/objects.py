"""The object-class table of the simulator: every class a scene may contain.

Each class has a default size (width along the object's local x, depth along local y, height),
a default colour, a shape, where it usually sits (floor, on furniture, wall-mounted, with a mount
height), synonyms (words a detector prompt might use for it) and *look-alikes* (classes a noisy
detector can confuse it with). A scene naming a class that is not here fails at load, so typos are
caught instead of silently producing an invisible target.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class ObjectClass:
    """Defaults and semantics of one object class."""

    name: str
    size: tuple[float, float, float]  # width (local x), depth (local y), height, metres
    colour: tuple[int, int, int]  # sRGB 0..255
    shape: str = "box"  # "box" or "cylinder" (cylinder diameter = width)
    placement: str = "floor"  # "floor", "furniture" (on top of another object) or "wall"
    mount_height_m: float = 0.0  # bottom height for wall-mounted objects
    synonyms: tuple[str, ...] = ()
    look_alikes: tuple[str, ...] = ()
    surface: bool = False  # other objects may be placed on top of it


_CLASSES = [
    ObjectClass("fire extinguisher", (0.18, 0.18, 0.55), (200, 20, 20), "cylinder", "wall", 0.45,
                ("extinguisher", "fire hydrant"), ("red bin", "fire alarm", "exit sign")),
    ObjectClass("fire alarm", (0.12, 0.06, 0.15), (210, 30, 30), "box", "wall", 1.4,
                ("alarm", "fire alarm pull station"), ("fire extinguisher",)),
    ObjectClass("exit sign", (0.35, 0.05, 0.18), (40, 170, 60), "box", "wall", 2.2, ("exit",), ()),
    ObjectClass("red bin", (0.35, 0.35, 0.6), (180, 35, 30), "cylinder", "floor", 0.0,
                ("trash can", "bin", "waste basket"), ("fire extinguisher",)),
    ObjectClass("trash can", (0.35, 0.35, 0.55), (90, 90, 95), "cylinder", "floor", 0.0,
                ("bin", "garbage can", "waste basket"), ("red bin",)),
    ObjectClass("desk", (1.4, 0.7, 0.75), (150, 110, 70), "box", "floor", 0.0,
                ("table", "work desk"), ("table", "coffee table"), True),
    ObjectClass("table", (1.6, 0.9, 0.75), (160, 120, 80), "box", "floor", 0.0,
                ("dining table", "meeting table"), ("desk", "coffee table"), True),
    ObjectClass("coffee table", (1.1, 0.6, 0.45), (120, 80, 50), "box", "floor", 0.0,
                ("low table", "side table"), ("table", "desk"), True),
    ObjectClass("office chair", (0.6, 0.6, 1.0), (30, 30, 40), "box", "floor", 0.0,
                ("desk chair", "swivel chair"), ("chair", "armchair")),
    ObjectClass("chair", (0.45, 0.45, 0.85), (100, 70, 50), "box", "floor", 0.0,
                ("seat",), ("office chair", "stool")),
    ObjectClass("stool", (0.35, 0.35, 0.65), (110, 110, 110), "cylinder", "floor", 0.0, (), ("chair",)),
    ObjectClass("armchair", (0.85, 0.8, 0.9), (70, 90, 140), "box", "floor", 0.0,
                ("lounge chair",), ("office chair", "sofa")),
    ObjectClass("sofa", (2.0, 0.9, 0.85), (80, 100, 150), "box", "floor", 0.0,
                ("couch",), ("armchair",)),
    ObjectClass("bookshelf", (0.9, 0.35, 1.8), (110, 75, 40), "box", "floor", 0.0,
                ("bookcase", "shelf"), ("cabinet", "filing cabinet")),
    ObjectClass("cabinet", (0.9, 0.45, 1.0), (170, 170, 160), "box", "floor", 0.0,
                ("cupboard", "storage cabinet"), ("bookshelf", "filing cabinet"), True),
    ObjectClass("filing cabinet", (0.5, 0.6, 1.3), (140, 140, 145), "box", "floor", 0.0,
                ("file cabinet",), ("cabinet", "bookshelf")),
    ObjectClass("whiteboard", (1.8, 0.04, 1.2), (245, 245, 245), "box", "wall", 0.9,
                ("white board", "dry erase board"), ("projector screen", "blackboard")),
    ObjectClass("blackboard", (2.4, 0.04, 1.2), (30, 50, 40), "box", "wall", 0.9,
                ("chalkboard",), ("whiteboard",)),
    ObjectClass("projector screen", (2.0, 0.03, 1.5), (235, 235, 230), "box", "wall", 1.0,
                ("screen",), ("whiteboard",)),
    ObjectClass("whiteboard eraser", (0.15, 0.06, 0.05), (40, 60, 160), "box", "furniture", 0.0,
                ("eraser", "board eraser", "dry eraser"), ("marker", "book", "stapler")),
    ObjectClass("marker", (0.14, 0.02, 0.02), (20, 20, 20), "box", "furniture", 0.0,
                ("pen", "whiteboard marker"), ("whiteboard eraser",)),
    ObjectClass("book", (0.22, 0.16, 0.04), (150, 40, 60), "box", "furniture", 0.0,
                ("textbook",), ("whiteboard eraser",)),
    ObjectClass("stapler", (0.16, 0.05, 0.06), (60, 60, 60), "box", "furniture", 0.0, (), ("whiteboard eraser",)),
    ObjectClass("laptop", (0.34, 0.24, 0.03), (50, 50, 55), "box", "furniture", 0.0, ("computer",), ("monitor",)),
    ObjectClass("monitor", (0.6, 0.2, 0.45), (25, 25, 30), "box", "furniture", 0.0,
                ("computer screen", "display"), ("tv", "laptop")),
    ObjectClass("tv", (1.2, 0.08, 0.7), (15, 15, 20), "box", "wall", 1.2, ("television",), ("monitor",)),
    ObjectClass("plant", (0.5, 0.5, 1.2), (50, 130, 50), "cylinder", "floor", 0.0,
                ("potted plant", "houseplant"), ("tree",)),
    ObjectClass("tree", (0.8, 0.8, 4.0), (40, 110, 40), "cylinder", "floor", 0.0, (), ("plant",)),
    ObjectClass("bench", (1.8, 0.5, 0.45), (120, 90, 60), "box", "floor", 0.0,
                ("park bench",), ("sofa", "coffee table")),
    ObjectClass("picnic table", (1.8, 1.5, 0.75), (130, 95, 60), "box", "floor", 0.0, (), ("table",), True),
    ObjectClass("refrigerator", (0.8, 0.7, 1.8), (230, 230, 230), "box", "floor", 0.0, ("fridge",), ("cabinet",)),
    ObjectClass("microwave", (0.5, 0.35, 0.3), (200, 200, 200), "box", "furniture", 0.0, (), ("oven",)),
    ObjectClass("coffee machine", (0.3, 0.35, 0.4), (40, 40, 40), "box", "furniture", 0.0,
                ("coffee maker",), ("microwave",)),
    ObjectClass("counter", (2.0, 0.6, 0.9), (200, 190, 170), "box", "floor", 0.0,
                ("kitchen counter",), ("table", "desk"), True),
    ObjectClass("sink", (0.6, 0.5, 0.85), (220, 220, 225), "box", "floor", 0.0, ("washbasin",), ("toilet",)),
    ObjectClass("toilet", (0.4, 0.65, 0.75), (240, 240, 240), "box", "floor", 0.0, (), ("sink",)),
    ObjectClass("bed", (1.6, 2.0, 0.55), (200, 180, 160), "box", "floor", 0.0, (), ("sofa",), True),
    ObjectClass("printer", (0.55, 0.5, 0.45), (210, 210, 215), "box", "furniture", 0.0, (), ("microwave",)),
    ObjectClass("locker", (0.4, 0.5, 1.8), (60, 90, 150), "box", "floor", 0.0, (), ("cabinet", "filing cabinet")),
    ObjectClass("backpack", (0.3, 0.2, 0.45), (40, 80, 40), "box", "floor", 0.0, ("bag",), ()),
    ObjectClass("globe", (0.3, 0.3, 0.45), (60, 120, 190), "cylinder", "furniture", 0.0, (), ()),
    ObjectClass("reception desk", (2.5, 0.8, 1.05), (170, 140, 100), "box", "floor", 0.0,
                ("front desk",), ("desk", "counter"), True),
    ObjectClass("vending machine", (0.9, 0.8, 1.9), (180, 40, 40), "box", "floor", 0.0, (), ("refrigerator", "red bin")),
    ObjectClass("water fountain", (0.4, 0.35, 0.9), (190, 190, 195), "box", "floor", 0.0,
                ("drinking fountain",), ("sink",)),
]

#: Known object classes by name.
OBJECT_CLASSES: dict[str, ObjectClass] = {c.name: c for c in _CLASSES}

#: Word (class name or synonym) -> class name.
SYNONYMS: dict[str, str] = {}
for _c in _CLASSES:
    SYNONYMS.setdefault(_c.name, _c.name)
for _c in _CLASSES:
    for _s in _c.synonyms:
        SYNONYMS.setdefault(_s, _c.name)


def object_class(name: str) -> ObjectClass | None:
    """The class named ``name`` (exact class name, case-insensitive), or None."""
    return OBJECT_CLASSES.get(name.strip().lower())


def canonical_class(word: str) -> str | None:
    """The class a word (class name or synonym) refers to, or None."""
    return SYNONYMS.get(word.strip().lower())


@dataclass(frozen=True)
class RoomPrior:
    """Which objects a room of one semantic type tends to contain (for procedural scenes).

    ``objects`` maps a class to (probability the room has any, max count).
    """

    type: str
    objects: dict[str, tuple[float, int]] = field(default_factory=dict)
    floor: tuple[int, int, int] = (150, 150, 150)
    wall: tuple[int, int, int] = (220, 220, 215)


#: Object–room prior table: semantic room type -> typical contents and surface colours.
ROOM_PRIORS: dict[str, RoomPrior] = {
    p.type: p
    for p in [
        RoomPrior("office", {"desk": (1.0, 3), "office chair": (0.95, 3), "filing cabinet": (0.6, 2),
                             "bookshelf": (0.4, 1), "plant": (0.4, 1), "trash can": (0.7, 1),
                             "monitor": (0.8, 2), "laptop": (0.4, 1), "whiteboard": (0.3, 1),
                             "printer": (0.2, 1)}, (120, 125, 140), (225, 222, 210)),
        RoomPrior("hallway", {"fire extinguisher": (0.7, 2), "red bin": (0.4, 1), "plant": (0.3, 1),
                              "bench": (0.2, 1), "fire alarm": (0.5, 1), "exit sign": (0.4, 1),
                              "water fountain": (0.2, 1), "locker": (0.2, 4)}, (170, 165, 150), (230, 228, 220)),
        RoomPrior("classroom", {"desk": (1.0, 8), "chair": (1.0, 10), "whiteboard": (0.95, 1),
                                "whiteboard eraser": (0.9, 1), "marker": (0.6, 2), "bookshelf": (0.5, 1),
                                "trash can": (0.6, 1), "globe": (0.2, 1), "projector screen": (0.3, 1)},
                  (160, 140, 110), (235, 230, 200)),
        RoomPrior("lobby", {"reception desk": (0.7, 1), "sofa": (0.6, 2), "armchair": (0.5, 2),
                            "coffee table": (0.5, 1), "plant": (0.8, 3), "fire extinguisher": (0.5, 1),
                            "tv": (0.3, 1)}, (190, 180, 160), (220, 215, 200)),
        RoomPrior("kitchen", {"counter": (1.0, 2), "refrigerator": (0.9, 1), "microwave": (0.8, 1),
                              "coffee machine": (0.7, 1), "table": (0.7, 1), "chair": (0.7, 4),
                              "sink": (0.8, 1), "trash can": (0.8, 1), "red bin": (0.3, 1),
                              "fire extinguisher": (0.4, 1), "vending machine": (0.3, 1)},
                  (210, 210, 200), (240, 240, 235)),
        RoomPrior("bathroom", {"toilet": (1.0, 2), "sink": (1.0, 2), "trash can": (0.6, 1)},
                  (200, 210, 215), (230, 235, 240)),
        RoomPrior("lounge", {"sofa": (0.9, 2), "armchair": (0.7, 3), "coffee table": (0.9, 1),
                             "plant": (0.6, 2), "tv": (0.5, 1), "bookshelf": (0.3, 1)},
                  (140, 110, 90), (215, 205, 190)),
        RoomPrior("conference", {"table": (1.0, 1), "office chair": (0.9, 8), "whiteboard": (0.6, 1),
                                 "projector screen": (0.5, 1), "tv": (0.3, 1), "plant": (0.3, 1)},
                  (110, 115, 130), (220, 220, 215)),
        RoomPrior("library", {"bookshelf": (1.0, 6), "table": (0.8, 2), "chair": (0.8, 6), "book": (0.6, 3),
                              "globe": (0.3, 1)}, (150, 110, 80), (225, 215, 195)),
        RoomPrior("storage", {"cabinet": (0.8, 3), "filing cabinet": (0.5, 2), "bookshelf": (0.5, 2),
                              "red bin": (0.3, 1)}, (130, 130, 130), (200, 200, 200)),
        RoomPrior("bedroom", {"bed": (1.0, 1), "cabinet": (0.7, 1), "chair": (0.4, 1), "plant": (0.3, 1),
                              "bookshelf": (0.3, 1)}, (170, 140, 120), (225, 215, 205)),
        RoomPrior("living room", {"sofa": (1.0, 1), "armchair": (0.6, 2), "coffee table": (0.9, 1),
                                  "tv": (0.8, 1), "bookshelf": (0.5, 1), "plant": (0.6, 2)},
                  (160, 120, 90), (230, 220, 200)),
        RoomPrior("gym", {"bench": (0.8, 3), "locker": (0.5, 4), "trash can": (0.5, 1)},
                  (120, 100, 80), (225, 225, 220)),
        RoomPrior("outdoor", {"tree": (0.9, 6), "bench": (0.8, 3), "picnic table": (0.5, 2),
                              "trash can": (0.6, 2), "plant": (0.3, 2)}, (90, 140, 70), (150, 150, 150)),
    ]
}

#: Semantic room types a scene may use.
ROOM_TYPES: tuple[str, ...] = tuple(ROOM_PRIORS)
