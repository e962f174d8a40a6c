"""The built world of a scene: wall pieces, placed objects, rasters, traversability and ray casting.

Building a :class:`World` turns a :class:`~cogexplore.plugins.env.sim.scene.Scene` into geometry:

* walls derived from room outlines (shared edges merged, the taller wall wins), plus explicit
  walls, with doorways cut out (lintels above them) and windows turned into glass;
* objects placed on the floor, on other objects or flush against the nearest wall;
* a fine (5 cm) region raster (which room each point belongs to) and obstacle raster, the
  robot-clearance field and the ground-truth traversability :class:`Grid2D` (10 cm);
* lazily, Open3D ``RaycastingScene`` s: one with glass (lidar, line of sight), one without glass
  (cameras see through windows) and one of glass only (to tint what is seen through it).

Geometric validation happens here, with the same one-line :class:`SceneError` messages.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from cogexplore.core.grid import FREE, OCCUPIED, Grid2D
from cogexplore.plugins.env.sim.geometry import (
    box_mesh,
    cylinder_mesh,
    footprint_mask,
    point_segment_distance,
    points_in_polygon,
    triangulate_polygon,
    wall_box,
)
from cogexplore.plugins.env.sim.objects import OBJECT_CLASSES, ROOM_PRIORS
from cogexplore.plugins.env.sim.scene import Scene

FINE_RES = 0.05  # metres per cell of the region / obstacle rasters
GRID_RES = 0.10  # metres per cell of the ground-truth traversability grid

# Geometry kinds in the ray-casting scenes.
KIND_NONE, KIND_WALL, KIND_GLASS, KIND_FLOOR, KIND_CEILING, KIND_OBJECT = range(6)

#: Threads Open3D may use per ray-casting call (0 = all cores); a process pool that already keeps
#: every core busy sets 1.
RAYCAST_THREADS = 0

SKY_RGB = (165.0, 200.0, 235.0)  # what the cameras see where nothing is hit
CEILING_RGB = (238.0, 238.0, 235.0)


@dataclass(frozen=True)
class WallPiece:
    """A straight wall piece between heights z0 and z1; ``glass`` pieces block motion and lidar only."""

    a: tuple[float, float]
    b: tuple[float, float]
    z0: float
    z1: float
    thickness: float
    glass: bool


@dataclass(frozen=True)
class PlacedObject:
    """An object with its resolved pose: footprint centre (x, y), bottom z0, top z1, yaw (rad)."""

    index: int
    id: str
    cls: str
    x: float
    y: float
    z0: float
    z1: float
    yaw: float
    size: tuple[float, float, float]
    colour: tuple[int, int, int]
    shape: str
    room: int  # index of the room containing it, -1 if none
    on: str

    @property
    def centre(self) -> np.ndarray:
        return np.array([self.x, self.y, (self.z0 + self.z1) / 2])


@dataclass(frozen=True)
class BodyParams:
    """The robot footprint used for traversability and collisions."""

    radius_m: float = 0.35
    height_m: float = 0.7  # obstacles whose bottom is above this do not block motion
    collision_tolerance_m: float = 0.05


class _Line:
    """Wall segments lying on one infinite line, parametrised by t along ``d``."""

    def __init__(self, d: np.ndarray, n: np.ndarray, c: float) -> None:
        self.d, self.n, self.c = d, n, c
        self.edges: list[tuple[float, float, float, float, bool]] = []  # t0, t1, height, thick, outdoor-only
        self.explicit: list[tuple[float, float, float, float, bool]] = []  # t0, t1, height, thick, glass
        self.cuts: list[tuple[float, float, str, float, float]] = []  # t0, t1, kind, z0, z1

    def point(self, t: float) -> np.ndarray:
        return self.d * t + self.n * self.c

    def spans(self) -> list[tuple[float, float, float]]:
        return [(a, b, th) for a, b, _, th, _ in self.edges + self.explicit]


def _line_key(a: np.ndarray, b: np.ndarray):
    d = b - a
    d = d / np.linalg.norm(d)
    if d[0] < -1e-9 or (abs(d[0]) <= 1e-9 and d[1] < 0):
        d = -d
    theta = math.atan2(d[1], d[0])
    n = np.array([-d[1], d[0]])
    c = float(n @ a)
    return (round(theta / 1e-4), round(c / 1e-3)), d, n, c


class World:
    """Geometry, rasters and ray casting of one scene for one robot body."""

    def __init__(self, scene: Scene, body: BodyParams = BodyParams(), validate_connectivity: bool = True) -> None:
        self.scene = scene
        self.body = body
        self.rooms = scene.rooms
        self.region_types = {i: r.type for i, r in enumerate(scene.rooms)}
        polys = [np.array(r.polygon, dtype=float) for r in scene.rooms]
        allpts = np.vstack(polys)
        margin = 1.0
        self.bounds = (float(allpts[:, 0].min() - margin), float(allpts[:, 1].min() - margin),
                       float(allpts[:, 0].max() + margin), float(allpts[:, 1].max() + margin))
        self.wall_pieces = self._build_walls()
        self._build_region_raster(polys)
        self.objects = self._place_objects()
        self._build_obstacles()
        self.disconnected_rooms = self._check_connected(raise_error=validate_connectivity)
        self._rc: dict[str, object] | None = None
        self._palette: np.ndarray | None = None
        #: Data derived from this world by its users (e.g. ground-truth success regions), kept
        #: as long as the world is cached.
        self.derived: dict[tuple, object] = {}

    # -- walls -----------------------------------------------------------------------------------
    def _build_walls(self) -> list[WallPiece]:
        sc = self.scene
        lines: dict[tuple, _Line] = {}

        def line_for(a, b) -> _Line:
            key, d, n, c = _line_key(a, b)
            if key not in lines:
                lines[key] = _Line(d, n, c)
            return lines[key]

        for room in sc.rooms:
            poly = np.array(room.polygon, dtype=float)
            for k in range(len(poly)):
                a, b = poly[k], poly[(k + 1) % len(poly)]
                if np.linalg.norm(b - a) < 1e-6:
                    continue
                ln = line_for(a, b)
                t0, t1 = sorted((float(ln.d @ a), float(ln.d @ b)))
                ln.edges.append((t0, t1, room.height, sc.defaults.wall_thickness, room.outdoor))
        for w in sc.walls:
            a, b = np.array(w.a), np.array(w.b)
            ln = line_for(a, b)
            t0, t1 = sorted((float(ln.d @ a), float(ln.d @ b)))
            ln.explicit.append((t0, t1, w.height, w.thickness, w.glass))

        def host_line(at, width, where, what) -> tuple[_Line, float]:
            p = np.array(at)
            best, best_d = None, math.inf
            for ln in lines.values():
                t = float(ln.d @ p)
                for a0, a1, th in ln.spans():
                    if a0 - 1e-6 <= t <= a1 + 1e-6:
                        dist = abs(float(ln.n @ p) - ln.c)
                        if dist < best_d and dist <= max(th, 0.3):
                            best, best_d = ln, dist
            if best is None:
                raise sc.fail(f"{where}.at", f"{what} at {list(at)} is not on any wall (within 0.3 m)")
            return best, float(best.d @ p)

        for door in sc.doors:
            ln, t = host_line(door.at, door.width, door.where, "doorway")
            z1 = door.height if door.height is not None else math.inf
            ln.cuts.append((t - door.width / 2, t + door.width / 2, "door", 0.0, z1))
        for win in sc.windows:
            ln, t = host_line(win.at, win.width, win.where, "window")
            z1 = win.top if win.top is not None else math.inf
            ln.cuts.append((t - win.width / 2, t + win.width / 2, "window", win.sill, z1))

        pieces: list[WallPiece] = []
        for ln in lines.values():
            bps = sorted({v for e in ln.edges + ln.explicit for v in e[:2]} | {v for c in ln.cuts for v in c[:2]})
            runs: list[list] = []  # [t0, t1, stack, thickness]
            for t0, t1 in zip(bps, bps[1:]):
                if t1 - t0 < 1e-6:
                    continue
                mid = (t0 + t1) / 2
                exp = [e for e in ln.explicit if e[0] - 1e-9 <= mid <= e[1] + 1e-9]
                edg = [e for e in ln.edges if e[0] - 1e-9 <= mid <= e[1] + 1e-9]
                if exp:
                    height = max(e[2] for e in exp)
                    thick = max(e[3] for e in exp)
                    stack = [(0.0, height, all(e[4] for e in exp))]
                elif edg:
                    height = max(e[2] for e in edg)
                    thick = max(e[3] for e in edg)
                    stack = [(0.0, height, False)]
                else:
                    continue
                # Windows first, then doorways: a doorway through a window keeps only glass above it.
                for c0, c1, kind, z0, z1 in sorted(ln.cuts, key=lambda c: c[2] != "window"):
                    if not (c0 <= mid <= c1):
                        continue
                    new = []
                    for s0, s1, g in stack:  # remove [z0, z1]
                        if s1 <= z0 or s0 >= z1:
                            new.append((s0, s1, g))
                            continue
                        if s0 < z0:
                            new.append((s0, z0, g))
                        if s1 > z1:
                            new.append((z1, s1, g))
                    if kind == "window":
                        new.append((z0, min(z1, height), True))
                    stack = sorted(x for x in new if x[1] - x[0] > 1e-6)
                key = tuple((round(a, 4), round(b, 4), g) for a, b, g in stack)
                if runs and abs(runs[-1][1] - t0) < 1e-9 and runs[-1][2] == key and runs[-1][3] == thick:
                    runs[-1][1] = t1
                else:
                    runs.append([t0, t1, key, thick])
            for t0, t1, key, thick in runs:
                a, b = ln.point(t0), ln.point(t1)
                for z0, z1, g in key:
                    pieces.append(WallPiece((float(a[0]), float(a[1])), (float(b[0]), float(b[1])),
                                            z0, z1, thick, g))
        return pieces

    # -- rasters ---------------------------------------------------------------------------------
    def _fine_coords(self):
        x0, y0, x1, y1 = self.bounds
        w = int(math.ceil((x1 - x0) / GRID_RES)) * 2
        h = int(math.ceil((y1 - y0) / GRID_RES)) * 2
        return x0, y0, h, w

    def _window(self, xmin, ymin, xmax, ymax):
        """Index ranges and cell-centre coordinates of the fine cells covering a box."""
        x0, y0, h, w = self.fine_origin[0], self.fine_origin[1], *self.fine_shape
        i0 = max(0, int(math.floor((ymin - y0) / FINE_RES)))
        i1 = min(h, int(math.ceil((ymax - y0) / FINE_RES)) + 1)
        j0 = max(0, int(math.floor((xmin - x0) / FINE_RES)))
        j1 = min(w, int(math.ceil((xmax - x0) / FINE_RES)) + 1)
        ys = y0 + (np.arange(i0, i1) + 0.5) * FINE_RES
        xs = x0 + (np.arange(j0, j1) + 0.5) * FINE_RES
        gx, gy = np.meshgrid(xs, ys)
        return (slice(i0, i1), slice(j0, j1)), np.stack([gx, gy], axis=-1)

    def _build_region_raster(self, polys: list[np.ndarray]) -> None:
        x0, y0, h, w = self._fine_coords()
        self.fine_origin = (x0, y0)
        self.fine_shape = (h, w)
        region = np.full((h, w), -1, dtype=np.int32)
        count = np.zeros((h, w), dtype=np.int16)
        for i, poly in enumerate(polys):
            win, pts = self._window(*poly.min(axis=0), *poly.max(axis=0))
            inside = points_in_polygon(poly, pts.reshape(-1, 2)).reshape(pts.shape[:2])
            sub = region[win]
            sub[inside] = i
            count[win] += inside
            over = (count[win] > 1) & inside
            if over.sum() * FINE_RES**2 > 0.05:
                others = sorted({j for j in range(i) if points_in_polygon(polys[j], pts[over][:50]).any()})
                other = ", ".join(f"rooms[{j}] ({self.rooms[j].id})" for j in others)
                raise self.scene.fail(f"rooms[{i}].polygon",
                                      f"room '{self.rooms[i].id}' overlaps {other} by "
                                      f"{over.sum() * FINE_RES**2:.2f} m²")
        self.region = region

    def region_at(self, xy: np.ndarray) -> np.ndarray:
        """Room index at world points (..., 2); -1 outside all rooms."""
        xy = np.asarray(xy, dtype=float)
        return self.region_at_xy(xy[..., 0], xy[..., 1])

    def region_at_xy(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """:meth:`region_at` for the x and y coordinates given as separate arrays."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        j = np.floor((x.reshape(-1) - self.fine_origin[0]) / FINE_RES).astype(np.int64)
        i = np.floor((y.reshape(-1) - self.fine_origin[1]) / FINE_RES).astype(np.int64)
        h, w = self.fine_shape
        outside = (i < 0) | (i >= h) | (j < 0) | (j >= w)
        i *= w
        i += j
        i[outside] = 0
        out = self.region.ravel().take(i)
        out[outside] = -1
        return out.reshape(x.shape)

    # -- objects ---------------------------------------------------------------------------------
    def _nearest_wall(self, p: np.ndarray, zmid: float):
        best, best_d = None, math.inf
        for wp in self.wall_pieces:
            if not (wp.z0 - 1e-6 <= zmid <= wp.z1 + 1e-6):
                continue
            d = float(point_segment_distance(p[None], np.array(wp.a), np.array(wp.b))[0])
            if d < best_d:
                best, best_d = wp, d
        return best, best_d

    def _place_objects(self) -> list[PlacedObject]:
        sc = self.scene
        by_id = {o.id: o for o in sc.objects}
        placed: dict[str, PlacedObject] = {}
        order = {o.id: i for i, o in enumerate(sc.objects)}

        def place(o, stack=()):
            if o.id in placed:
                return placed[o.id]
            if o.id in stack:
                raise sc.fail(f"{o.where}.on", f"objects sit on each other in a cycle ({' -> '.join(stack)})")
            oc = OBJECT_CLASSES[o.cls]
            w, d, h = o.size
            yaw = math.radians(o.yaw_deg)
            if o.on == "floor":
                x, y = o.at
                z0 = o.z if o.z is not None else 0.0
            elif o.on == "wall":
                z0 = o.z if o.z is not None else oc.mount_height_m
                p = np.array(o.at)
                wp, dist = self._nearest_wall(p, z0 + h / 2)
                if wp is None or dist > 1.0:
                    raise sc.fail(f"{o.where}.at", f"no wall within 1 m of {list(o.at)} to mount a {o.cls} on")
                a, b = np.array(wp.a), np.array(wp.b)
                u = (b - a) / np.linalg.norm(b - a)
                n = np.array([-u[1], u[0]])
                t = float(np.clip((p - a) @ u, 0, np.linalg.norm(b - a)))
                foot = a + u * t
                side = 1.0 if (p - foot) @ n >= 0 else -1.0
                m = n * side
                offset = wp.thickness / 2 + (w if oc.shape == "cylinder" else d) / 2 + 0.005
                x, y = foot + m * offset
                yaw = math.atan2(-m[0], m[1])
            else:
                base = place(by_id[o.on], stack + (o.id,))
                x, y = o.at if o.at is not None else (base.x, base.y)
                if not footprint_mask(np.array([x, y]), base.x, base.y, base.yaw, base.size[0], base.size[1],
                                      base.shape, pad=0.01):
                    raise sc.fail(f"{o.where}.at", f"{list((x, y))} is not over '{base.id}' it sits on")
                z0 = base.z1 if o.z is None else o.z
                if o.yaw_deg == 0.0:
                    yaw = base.yaw
            room = int(self.region_at(np.array([x, y])))
            if room < 0:
                raise sc.fail(f"{o.where}.at", f"{o.cls} '{o.id}' at ({x:.2f}, {y:.2f}) is outside every room")
            po = PlacedObject(order[o.id], o.id, o.cls, float(x), float(y), float(z0), float(z0 + h), float(yaw),
                              tuple(o.size), tuple(o.colour), oc.shape, room, o.on)
            placed[o.id] = po
            return po

        for o in sc.objects:
            place(o)
        return [placed[o.id] for o in sc.objects]

    # -- obstacles, clearance, traversability -----------------------------------------------------
    def _build_obstacles(self) -> None:
        obstacle = self.region < 0
        walls = np.zeros_like(obstacle)
        for wp in self.wall_pieces:
            if wp.z0 >= self.body.height_m:
                continue
            a, b = np.array(wp.a), np.array(wp.b)
            r = wp.thickness / 2
            win, pts = self._window(min(a[0], b[0]) - r, min(a[1], b[1]) - r, max(a[0], b[0]) + r,
                                    max(a[1], b[1]) + r)
            walls[win] |= point_segment_distance(pts, a, b) <= r
        objs = np.zeros_like(obstacle)
        for o in self.objects:
            if o.z0 >= self.body.height_m:
                continue
            ext = max(o.size[0], o.size[1])
            win, pts = self._window(o.x - ext, o.y - ext, o.x + ext, o.y + ext)
            objs[win] |= footprint_mask(pts, o.x, o.y, o.yaw, o.size[0], o.size[1], o.shape)
        self.obstacle = obstacle | walls | objs
        self.free_floor_area_m2 = float(((self.region >= 0) & ~walls & ~objs).sum() * FINE_RES**2)
        # Distance from each fine cell centre to the nearest obstacle cell boundary.
        self.clearance = np.maximum(ndimage.distance_transform_edt(~self.obstacle) * FINE_RES - FINE_RES / 2, 0.0)
        h, w = self.fine_shape
        coarse = self.clearance.reshape(h // 2, 2, w // 2, 2).min(axis=(1, 3))
        cells = np.where(coarse >= self.body.radius_m, FREE, OCCUPIED).astype(np.int8)
        self.grid = Grid2D(cells=cells, origin=self.fine_origin, resolution=GRID_RES)

    def clearance_at(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=float)
        j = np.floor((xy[..., 0] - self.fine_origin[0]) / FINE_RES).astype(np.int64)
        i = np.floor((xy[..., 1] - self.fine_origin[1]) / FINE_RES).astype(np.int64)
        h, w = self.fine_shape
        ok = (i >= 0) & (i < h) & (j >= 0) & (j < w)
        out = np.zeros(i.shape)
        out[ok] = self.clearance[i[ok], j[ok]]
        return out

    def collides(self, xy: np.ndarray) -> np.ndarray:
        """True where a robot centred at xy would touch a wall, glass or floor object."""
        return self.clearance_at(xy) < self.body.radius_m - self.body.collision_tolerance_m

    def _check_connected(self, raise_error: bool = True) -> list[int]:
        free = self.grid.cells == FREE
        # 4-connected components: the planners move diagonally only when both side cells are free.
        labels, n = ndimage.label(free)
        if n == 0:
            raise self.scene.fail("rooms", "no room has floor the robot fits on")
        sizes = np.bincount(labels.ravel())[1:]
        main = int(np.argmax(sizes)) + 1
        coarse_region = self.region[::2, ::2]
        in_main = labels == main
        self.main_component = in_main
        bad = []
        for i, room in enumerate(self.rooms):
            mine = coarse_region == i
            if not (mine & in_main).any():
                bad.append(i)
                if not raise_error:
                    continue
                why = "too narrow for the robot" if not (mine & free).any() else \
                    "not connected to the rest of the scene (missing or too narrow doorway?)"
                raise self.scene.fail(f"rooms[{i}]", f"room '{room.id}' is {why}")
        return bad

    # -- ray casting -----------------------------------------------------------------------------
    def _raycasting(self) -> dict[str, object]:
        if self._rc is not None:
            return self._rc
        import open3d as o3d

        parts: list[tuple[int, int, np.ndarray, np.ndarray]] = []  # kind, object index, verts, tris

        def merged(meshes):
            vs, ts, off = [], [], 0
            for v, t in meshes:
                vs.append(v)
                ts.append(t + off)
                off += len(v)
            return np.vstack(vs), np.vstack(ts)

        solid = [wall_box(np.array(p.a), np.array(p.b), p.thickness, p.z0, p.z1)
                 for p in self.wall_pieces if not p.glass]
        glass = [wall_box(np.array(p.a), np.array(p.b), p.thickness, p.z0, p.z1)
                 for p in self.wall_pieces if p.glass]
        if solid:
            parts.append((KIND_WALL, -1, *merged(solid)))
        x0, y0, x1, y1 = self.bounds
        m = 30.0
        floor_v = np.array([[x0 - m, y0 - m, 0], [x1 + m, y0 - m, 0], [x1 + m, y1 + m, 0], [x0 - m, y1 + m, 0]], float)
        parts.append((KIND_FLOOR, -1, floor_v, np.array([[0, 1, 2], [0, 2, 3]])))
        ceil = []
        for room in self.rooms:
            if room.outdoor:
                continue
            poly = np.array(room.polygon, dtype=float)
            tris = triangulate_polygon(poly)
            ceil.append((np.column_stack([poly, np.full(len(poly), room.height)]), tris[:, ::-1]))
        if ceil:
            parts.append((KIND_CEILING, -1, *merged(ceil)))
        for o in self.objects:
            parts.append((KIND_OBJECT, o.index, *_object_mesh(o)))

        def build(include_glass: bool, only_glass: bool = False):
            scene = o3d.t.geometry.RaycastingScene()
            kinds, objs = [], []

            def add(kind, obj, v, t):
                gid = scene.add_triangles(o3d.core.Tensor(v.astype(np.float32)),
                                          o3d.core.Tensor(t.astype(np.uint32)))
                while len(kinds) <= gid:
                    kinds.append(KIND_NONE)
                    objs.append(-1)
                kinds[gid], objs[gid] = kind, obj

            if not only_glass:
                for kind, obj, v, t in parts:
                    add(kind, obj, v, t)
            if (include_glass or only_glass) and glass:
                add(KIND_GLASS, -1, *merged(glass))
            return {"scene": scene, "kind": np.array(kinds + [KIND_NONE], dtype=np.int8),
                    "object": np.array(objs + [-1], dtype=np.int32)}

        self._rc = {"lidar": build(True), "camera": build(False),
                    "glass": build(False, only_glass=True) if glass else None}
        return self._rc

    def cast(self, which: str, origins: np.ndarray, directions: np.ndarray) -> dict[str, np.ndarray]:
        """Cast rays in the ``lidar`` (with glass), ``camera`` (without glass) or ``glass`` scene.

        Returns t (inf when nothing is hit), kind, object index (-1 when not an object), normals.
        """
        shape = directions.shape[:-1]
        rays = np.empty(shape + (6,), dtype=np.float32)
        rays[..., :3] = origins
        rays[..., 3:] = directions
        hit = self.cast_rays(which, rays.reshape(-1, 6))
        return {"t": hit["t"].reshape(shape), "kind": hit["kind"].reshape(shape),
                "object": hit["object"].reshape(shape), "normal": hit["normal"].reshape(*shape, 3)}

    def cast_rays(self, which: str, rays: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`cast` for prepared (N, 6) float32 rays (origin, direction); flat (N,) results."""
        import open3d as o3d

        rc = self._raycasting()[which]
        ans = rc["scene"].cast_rays(o3d.core.Tensor.from_numpy(np.ascontiguousarray(rays, dtype=np.float32)),
                                    nthreads=RAYCAST_THREADS)
        t = ans["t_hit"].numpy().astype(np.float64)
        gid = ans["geometry_ids"].numpy().astype(np.int64)
        none = len(rc["kind"]) - 1
        gid[~np.isfinite(t) | (gid < 0) | (gid > none)] = none
        return {"t": t, "kind": rc["kind"][gid], "object": rc["object"][gid],
                "normal": ans["primitive_normals"].numpy()}

    def object_vertices(self) -> list[np.ndarray]:
        """Vertices (N, 3) of each object's (convex) ray-casting mesh, by object index (cached)."""
        key = ("object-vertices",)
        if key not in self.derived:
            self.derived[key] = [np.asarray(_object_mesh(o)[0], dtype=float) for o in self.objects]
        return self.derived[key]

    def has_glass(self) -> bool:
        return any(p.glass for p in self.wall_pieces)

    # -- colours ---------------------------------------------------------------------------------
    def surface_colours(self, kind: np.ndarray, region: np.ndarray, obj: np.ndarray) -> np.ndarray:
        """Unshaded RGB (float) per ray from what it hit: sky, ceiling, the room's wall or floor
        colour (outside every room: the last row of :meth:`room_colours`) or the object's colour."""
        if self._palette is None:
            floor_c, wall_c = self.room_colours()
            obj_c = np.array([o.colour for o in self.objects], dtype=float).reshape(-1, 3)
            self._palette = np.vstack([SKY_RGB, CEILING_RGB, wall_c, floor_c, obj_c])
            n_rooms = len(self.rooms) + 1
            base = np.zeros(6, dtype=np.int64)  # row of region/object 0 per kind; sky for nothing
            base[KIND_CEILING], base[KIND_WALL], base[KIND_FLOOR] = 1, 2, 2 + n_rooms
            base[KIND_OBJECT] = 2 + 2 * n_rooms
            self._palette_base = base
        n_rooms = len(self.rooms) + 1
        idx = self._palette_base[kind]
        surface = (kind == KIND_WALL) | (kind == KIND_FLOOR)
        idx[surface] += region[surface] % n_rooms  # -1 (outside every room) -> the last row
        is_obj = kind == KIND_OBJECT
        idx[is_obj] += obj[is_obj]
        return self._palette[idx]

    def room_colours(self) -> tuple[np.ndarray, np.ndarray]:
        """Floor and wall colours per room index (last row: outside every room)."""
        floor = np.array([ROOM_PRIORS[r.type].floor for r in self.rooms] + [(110, 110, 110)], dtype=float)
        wall = np.array([ROOM_PRIORS[r.type].wall for r in self.rooms] + [(200, 200, 200)], dtype=float)
        return floor, wall


def _object_mesh(o: PlacedObject) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of an object's ray-casting mesh (a box or a cylinder: convex)."""
    if o.shape == "cylinder":
        return cylinder_mesh(o.x, o.y, o.size[0] / 2, o.z0, o.z1)
    return box_mesh(o.x, o.y, o.yaw, o.size[0], o.size[1], o.z0, o.z1)


_WORLD_CACHE: "OrderedDict[tuple, World]" = OrderedDict()


def build_world(scene: Scene, body: BodyParams = BodyParams()) -> World:
    """The World of a scene, cached per (scene hash, body) within the process."""
    key = (scene.source, scene.hash, body)
    if key in _WORLD_CACHE:
        _WORLD_CACHE.move_to_end(key)
        return _WORLD_CACHE[key]
    world = World(scene, body)
    _WORLD_CACHE[key] = world
    while len(_WORLD_CACHE) > 8:
        _WORLD_CACHE.popitem(last=False)
    return world
