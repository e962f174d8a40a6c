"""Simulated sensors: a 360° multi-beam lidar and pinhole RGB-D cameras with semantic channels."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from cogexplore.core.types import CameraFrame, InstancePixels, LidarScan, Pose
from cogexplore.plugins.env.sim.world import (
    CEILING_RGB,
    KIND_GLASS,
    KIND_NONE,
    KIND_OBJECT,
    SKY_RGB,
    World,
)

SKY = np.array(SKY_RGB)
CEILING = np.array(CEILING_RGB)
GLASS_TINT = np.array([170.0, 205.0, 225.0])
LIGHT = np.array([0.35, 0.25, 0.9]) / np.linalg.norm([0.35, 0.25, 0.9])


@dataclass(frozen=True)
class LidarModel:
    height_m: float
    beams: int
    fov_down_deg: float
    fov_up_deg: float
    azimuth_resolution_deg: float
    max_range_m: float
    min_range_m: float
    range_noise_m: float
    dropout: float

    def directions(self, yaw: float) -> np.ndarray:
        el = np.radians(np.linspace(-self.fov_down_deg, self.fov_up_deg, self.beams))
        n_az = int(round(360.0 / self.azimuth_resolution_deg))
        az = yaw + np.arange(n_az) * (2 * math.pi / n_az)
        ce, se = np.cos(el)[:, None], np.sin(el)[:, None]
        d = np.stack([ce * np.cos(az)[None], ce * np.sin(az)[None], np.broadcast_to(se, (self.beams, n_az))], -1)
        return d.reshape(-1, 3)


def scan_lidar(world: World, pose: Pose, model: LidarModel, rng: np.random.Generator | None) -> LidarScan:
    origin = np.array([pose.x, pose.y, pose.z + model.height_m])
    dirs = model.directions(pose.yaw)
    hit = world.cast("lidar", origin, dirs)
    r = hit["t"]
    if rng is not None and model.range_noise_m > 0:
        r = r + rng.normal(0.0, model.range_noise_m, r.shape)
    if rng is not None and model.dropout > 0:
        r = np.where(rng.random(r.shape) < model.dropout, np.inf, r)
    r = np.where((r > model.max_range_m) | (r < model.min_range_m), np.inf, r)
    n_az = int(round(360.0 / model.azimuth_resolution_deg))
    return LidarScan(origin=origin, directions=dirs, ranges=r, max_range=model.max_range_m,
                     shape=(model.beams, n_az))


@dataclass(frozen=True)
class CameraModel:
    name: str
    yaw_offset_deg: float
    pitch_deg: float
    hfov_deg: float
    width: int
    height: int
    height_m: float
    max_depth_m: float

    def intrinsics(self) -> tuple[float, float, float, float]:
        fx = (self.width / 2) / math.tan(math.radians(self.hfov_deg) / 2)
        return fx, fx, (self.width - 1) / 2, (self.height - 1) / 2

    def camera_to_world(self, pose: Pose) -> np.ndarray:
        yaw = pose.yaw + math.radians(self.yaw_offset_deg)
        pitch = math.radians(self.pitch_deg)
        f0, f1, f2 = math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), math.sin(pitch)
        r0, r1, r2 = math.sin(yaw), -math.cos(yaw), 0.0
        # down = fwd × right, each component rounded as np.cross rounds it (a·b - c·d in float64)
        d0, d1, d2 = f1 * r2 - f2 * r1, f2 * r0 - f0 * r2, f0 * r1 - f1 * r0
        return np.array([[r0, d0, f0, float(pose.x)], [r1, d1, f1, float(pose.y)],
                         [r2, d2, f2, float(pose.z + self.height_m)], [0.0, 0.0, 0.0, 1.0]])


_PIXEL_RAYS: dict[CameraModel, tuple[np.ndarray, np.ndarray]] = {}


def _pixel_rays(model: CameraModel) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame ray per pixel with unit z (so t is the depth) and the ray lengths (cached)."""
    if model not in _PIXEL_RAYS:
        fx, fy, cx, cy = model.intrinsics()
        u, v = np.meshgrid(np.arange(model.width), np.arange(model.height))
        d_cam = np.stack([(u - cx) / fx, (v - cy) / fy, np.ones_like(u, dtype=float)], -1)
        _PIXEL_RAYS[model] = (d_cam, np.linalg.norm(d_cam, axis=-1, keepdims=True))
    return _PIXEL_RAYS[model]


_PIXEL_XY: dict[CameraModel, tuple[np.ndarray, np.ndarray]] = {}


def _pixel_xy(model: CameraModel) -> tuple[np.ndarray, np.ndarray]:
    """The x and y components (H·W,) of :func:`_pixel_rays` (z is 1), flat and contiguous (cached)."""
    found = _PIXEL_XY.get(model)
    if found is None:
        d_cam = _pixel_rays(model)[0].reshape(-1, 3)
        assert (d_cam[:, 2] == 1.0).all()
        found = _PIXEL_XY[model] = (np.ascontiguousarray(d_cam[:, 0]), np.ascontiguousarray(d_cam[:, 1]))
    return found


def _present(ids: np.ndarray) -> np.ndarray:
    """The distinct non-negative values of an id array (-1 = none), ascending."""
    return np.flatnonzero(np.bincount(ids.reshape(-1) + 1)[1:])


def _dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product of (N, 3) arrays, summed in the same order as ``np.sum(a * b, axis=-1)``."""
    p = a * b
    return (p[:, 0] + p[:, 1]) + p[:, 2]


class _Shading:
    """The RGB images of one batch of camera rays, computed on first request.

    Colour and shading need a second cast (through glass) and most of the per-pixel arithmetic, but
    only image consumers (a VLM describer, YOLO-World) read them; the simulated detector and VQA
    read ids and depth only. The result is exactly what eager shading would give.
    """

    def __init__(self, world: World, rays: np.ndarray, kind: np.ndarray, region: np.ndarray, obj: np.ndarray,
                 normal: np.ndarray, depth: np.ndarray, lit: np.ndarray) -> None:
        self._args = (world, rays, kind, region, obj, normal, depth, lit)
        self._rgb: np.ndarray | None = None

    def rgb(self) -> np.ndarray:
        if self._rgb is None:
            world, rays, kind, region, obj, normal, depth, lit = self._args
            colour = world.surface_colours(kind, region, obj)
            lambert = np.clip(np.abs(_dot3(normal, LIGHT[None, :])), 0.0, 1.0)
            shade = np.where(lit, (0.45 + 0.55 * lambert) / (1.0 + 0.015 * np.where(lit, depth, 0.0)), 1.0)
            rgb = colour * shade[:, None]
            if world.has_glass():
                g = world.cast_rays("glass", rays)["t"]
                through = np.isfinite(g) & (g < depth)
                rgb[through] = 0.8 * rgb[through] + 0.2 * GLASS_TINT
            np.clip(rgb, 0, 255, out=rgb)
            self._rgb = rgb.astype(np.uint8)
            self._args = None
        return self._rgb


#: Whether :meth:`SimCameraFrame.visible_instances` casts only the rays around the requested objects.
#: False makes it render the whole frame and read the arrays (the reference the fast path must
#: match exactly: equivalence tests and benchmarks switch it off).
PARTIAL_RENDERS = True

#: Object points closer than this to a camera's image plane are handled by the near-plane rule of
#: :func:`projected_box`.
NEAR_M = 0.05
#: Pixels added on each side of the pixels whose centres lie within an object's projection (the
#: rounding of float32 rays and meshes moves a hit by far less than a pixel).
BOX_MARGIN_PX = 1


def projected_box(vertices: np.ndarray, model: CameraModel, c2w: np.ndarray) -> tuple[int, int, int, int] | None:
    """A pixel box (x0, y0, x1, y1; exclusive max) holding every pixel whose ray can hit the convex
    hull of ``vertices`` (world frame), or None when no pixel's ray can.

    The hull's part at least ``NEAR_M`` in front of the camera projects inside the projection of its
    vertices there and of the points where segments between vertices cross that plane. A pixel ray
    meets the rest (0 < depth < ``NEAR_M``) only within ``NEAR_M`` × the frustum's corner slope of
    the optical centre, so an object that close to the camera gets the whole frame.
    """
    origin = c2w[:3, 3]
    cam = (vertices - origin) @ c2w[:3, :3]  # columns of the rotation: right, down, forward
    fx, fy, cx, cy = model.intrinsics()
    w, h = model.width, model.height
    front = cam[:, 2] >= NEAR_M
    if not front.all():
        if _close(vertices.min(axis=0), vertices.max(axis=0), model, c2w):
            return 0, 0, w, h
        if not front.any():
            return None
        f, b = cam[front], cam[~front]
        s = (NEAR_M - b[None, :, 2]) / (f[:, None, 2] - b[None, :, 2])
        crossing = b[None, :, :] + s[..., None] * (f[:, None, :] - b[None, :, :])
        cam = np.vstack([f, crossing.reshape(-1, 3)])
    u = fx * cam[:, 0] / cam[:, 2] + cx
    v = fy * cam[:, 1] / cam[:, 2] + cy
    x0 = max(0, int(math.ceil(u.min())) - BOX_MARGIN_PX)
    x1 = min(w, int(math.floor(u.max())) + BOX_MARGIN_PX + 1)
    y0 = max(0, int(math.ceil(v.min())) - BOX_MARGIN_PX)
    y1 = min(h, int(math.floor(v.max())) + BOX_MARGIN_PX + 1)
    if x1 <= x0 or y1 <= y0:
        return None
    return x0, y0, x1, y1


def _close(lo: np.ndarray, hi: np.ndarray, model: CameraModel, c2w: np.ndarray) -> np.ndarray:
    """Whether boxes [lo, hi] (..., 3) come within reach of a pixel ray's first ``NEAR_M`` of depth
    (``NEAR_M`` × the length of the frustum's corner ray of unit depth)."""
    fx, fy, cx, cy = model.intrinsics()
    ax = max(cx, model.width - 1 - cx) / fx
    ay = max(cy, model.height - 1 - cy) / fy
    reach = NEAR_M * math.sqrt(1.0 + ax * ax + ay * ay)
    origin = c2w[:3, 3]
    gap = np.maximum(0.0, np.maximum(lo - origin, origin - hi))
    return np.sqrt(np.sum(gap * gap, axis=-1)) <= reach + 1e-3


def projected_boxes(world: World, model: CameraModel, c2w: np.ndarray,
                    indices: list[int]) -> list[tuple[int, int, int, int] | None]:
    """:func:`projected_box` of the meshes of the objects ``indices``, all projected at once."""
    key = ("object-vertex-table", tuple(indices))  # a detector asks for the same objects every time
    if key not in world.derived:
        vertices = world.object_vertices()
        sizes = [len(vertices[i]) for i in indices]
        world.derived[key] = (np.vstack([vertices[i] for i in indices]), np.cumsum([0] + sizes[:-1]),
                              np.array([vertices[i].min(axis=0) for i in indices]),
                              np.array([vertices[i].max(axis=0) for i in indices]))
    table, starts, lo, hi = world.derived[key]
    cam = (table - c2w[:3, 3]) @ c2w[:3, :3]
    z = cam[:, 2]
    front = np.logical_and.reduceat(z >= NEAR_M, starts)
    fx, fy, cx, cy = model.intrinsics()
    w, h = model.width, model.height
    out: list[tuple[int, int, int, int] | None] = [None] * len(indices)
    if front.any():
        with np.errstate(divide="ignore", invalid="ignore"):
            u = fx * cam[:, 0] / z + cx
            v = fy * cam[:, 1] / z + cy
        f = np.flatnonzero(front)
        # The box's float bounds are whole numbers (and finite for objects wholly in front).
        x0 = np.maximum(np.ceil(np.minimum.reduceat(u, starts)[f]) - BOX_MARGIN_PX, 0).astype(np.int64)
        x1 = np.minimum(np.floor(np.maximum.reduceat(u, starts)[f]) + BOX_MARGIN_PX + 1, w).astype(np.int64)
        y0 = np.maximum(np.ceil(np.minimum.reduceat(v, starts)[f]) - BOX_MARGIN_PX, 0).astype(np.int64)
        y1 = np.minimum(np.floor(np.maximum.reduceat(v, starts)[f]) + BOX_MARGIN_PX + 1, h).astype(np.int64)
        for k, bx0, by0, bx1, by1 in zip(f.tolist(), x0.tolist(), y0.tolist(), x1.tolist(), y1.tolist()):
            if bx1 > bx0 and by1 > by0:
                out[k] = (bx0, by0, bx1, by1)
    if not front.all():
        rest = np.flatnonzero(~front)
        # Wholly closer than NEAR_M to the image plane or behind it: seen only by rays very close to the camera.
        behind = np.logical_and.reduceat(z < NEAR_M, starts)[rest]
        hidden = np.zeros(len(rest), dtype=bool)
        if behind.any():
            hidden[behind] = ~_close(lo[rest[behind]], hi[rest[behind]], model, c2w)
        vertices = world.object_vertices()
        for k, skip in zip(rest.tolist(), hidden.tolist()):
            if not skip:
                out[k] = projected_box(vertices[indices[k]], model, c2w)
    return out


_DIRECTIONS: dict[tuple[CameraModel, bytes], tuple[np.ndarray, np.ndarray]] = {}


class _FrameRender:
    """Everything one camera frame is computed from, and the parts computed so far.

    A frame's rays are cast on first need: all of them for the full arrays, or only those around
    some objects for :meth:`instances`. Both take the same float32 rays from one rotation of the
    whole frame's ray templates and apply the same per-ray arithmetic, and ray casting is per ray,
    so a pixel reads the same wherever it was computed.
    """

    def __init__(self, world: World, model: CameraModel, c2w: np.ndarray, noise: np.ndarray | None) -> None:
        self.world, self.model, self.c2w, self.noise = world, model, c2w, noise
        self._cast: dict[str, np.ndarray] | None = None
        self._region: np.ndarray | None = None
        self._normal: np.ndarray | None = None
        self._lit: np.ndarray | None = None
        self._dirs: tuple[np.ndarray, np.ndarray] | None = None

    @property
    def cast_done(self) -> bool:
        return self._cast is not None

    def _directions(self, cache: bool = True) -> tuple[np.ndarray, np.ndarray] | None:
        """World directions of every pixel's ray, (H·W, 3) float64 and float32 (cached per rotation:
        along a straight leg of a path every observation shares its cameras' rotations). With
        ``cache`` False, only a cached value is returned (None when there is none)."""
        found = self._dirs
        if found is not None:
            return found
        key = (self.model, self.c2w[:3, :3].tobytes())
        found = _DIRECTIONS.get(key)
        if found is None:
            if not cache:
                return None
            dirs = self._rotate()
            found = _DIRECTIONS[key] = (dirs, dirs.astype(np.float32))
            for a in found:
                a.flags.writeable = False
            while len(_DIRECTIONS) > 12:
                del _DIRECTIONS[next(iter(_DIRECTIONS))]
        self._dirs = found
        return found

    def _rotate(self, pixels: np.ndarray | None = None) -> np.ndarray:
        """World directions (N, 3) float64 of the flat pixel indices ``pixels`` (None: all): each
        pixel's camera-frame ray (x, y, 1) times the rotation, summed per pixel as
        ``(x·r0 + y·r1) + r2``: the values of the matrix product ``d_cam @ rot.T`` (the simulator
        used it before; test_sim_fast_equivalence checks), but computed pixel by pixel, so that a
        subset of pixels reads exactly what the whole frame does without rotating the whole frame."""
        x, y = _pixel_xy(self.model)
        if pixels is not None:
            x, y = x[pixels], y[pixels]
        rot = self.c2w[:3, :3]
        out = np.empty((3, len(x)))
        for j in range(3):
            row = out[j]
            np.multiply(x, rot[j, 0], out=row)
            row += y * rot[j, 1]
            row += rot[j, 2]
        return out.T

    def _rays(self, pixels: np.ndarray | None = None) -> np.ndarray:
        """Float32 rays (origin, direction) of the flat pixel indices ``pixels`` (None: all), (N, 6)."""
        rays = np.empty((self.model.width * self.model.height if pixels is None else len(pixels), 6),
                        dtype=np.float32)
        rays[:, :3] = self.c2w[:3, 3]
        if pixels is None:
            rays[:, 3:] = self._directions()[1]
        else:
            found = self._directions(cache=False)
            rays[:, 3:] = self._rotate(pixels) if found is None else np.take(found[1], pixels, axis=0)
        return rays

    def _hit(self, rays: np.ndarray) -> dict[str, np.ndarray]:
        hit = self.world.cast_rays("camera", rays)
        depth = hit["t"]
        far = depth > self.model.max_depth_m
        depth[far] = np.inf
        kind = hit["kind"]
        kind[far] = KIND_NONE
        obj = hit["object"]
        obj[kind != KIND_OBJECT] = -1
        hit["far"] = far
        return hit

    def _noisy(self, depth: np.ndarray, noise: np.ndarray | None) -> np.ndarray:
        if noise is not None:
            depth = depth + noise * np.isfinite(depth)
        return depth.astype(np.float32)

    def full(self) -> dict[str, np.ndarray]:
        if self._cast is None:
            rays = self._rays()
            hit = self._hit(rays)
            hit["dirs"], hit["rays"] = self._directions()[0], rays
            self._cast = hit
        return self._cast

    @property
    def shape(self) -> tuple[int, int]:
        return self.model.height, self.model.width

    # -- the frame's arrays ----------------------------------------------------------------------
    def depth(self) -> np.ndarray:
        noise = None if self.noise is None else self.noise.reshape(-1)
        return self._noisy(self.full()["t"], noise).reshape(self.shape)

    def instance_ids(self) -> np.ndarray:
        return self.full()["object"].reshape(self.shape)

    def instance_labels(self) -> dict[int, str]:
        return {int(i): self.world.objects[int(i)].cls for i in _present(self.full()["object"])}

    def _surfaces(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Camera-facing normals, room ids and the lit mask of the full frame."""
        hit = self.full()
        if self._region is None:
            depth, far, dirs = hit["t"], hit["far"], hit["dirs"]
            lit = ~far
            lit &= np.isfinite(depth)
            _, lengths = _pixel_rays(self.model)
            normal = hit["normal"].astype(np.float64)
            # Normals facing away from the camera are flipped: the sign of normal · (dirs / length),
            # summed as _dot3 sums it, one component at a time (dirs is stored by component).
            dirs_t, length = dirs.T, lengths.reshape(-1)
            facing = normal[:, 0] * (dirs_t[0] / length)
            facing += normal[:, 1] * (dirs_t[1] / length)
            facing += normal[:, 2] * (dirs_t[2] / length)
            normal[facing > 0] *= -1
            # The surface's room: step off the surface along its normal before looking it up.
            depth0 = np.where(lit, depth, 0.0)
            ox, oy = self.c2w[0, 3], self.c2w[1, 3]
            region = self.world.region_at_xy((dirs[:, 0] * depth0 + ox) + normal[:, 0] * 0.06,
                                             (dirs[:, 1] * depth0 + oy) + normal[:, 1] * 0.06).astype(np.int32)
            region[~lit] = -1
            self._region, self._normal, self._lit = region, normal, lit
        return self._normal, self._region, self._lit

    def region_ids(self) -> np.ndarray:
        return self._surfaces()[1].reshape(self.shape)

    def region_types(self) -> dict[int, str]:
        return {int(i): self.world.region_types[int(i)] for i in _present(self._surfaces()[1])}

    def rgb(self) -> np.ndarray:
        normal, region, lit = self._surfaces()
        hit = self.full()
        shading = _Shading(self.world, hit["rays"], hit["kind"], region, hit["object"], normal, hit["t"], lit)
        return shading.rgb().reshape(self.shape + (3,))

    # -- the partial render ------------------------------------------------------------------------
    def instances(self, accept: Callable[[str], bool]) -> list[InstancePixels]:
        """:meth:`CameraFrame.visible_instances` by casting only the rays in the projected boxes of the
        objects whose class passes ``accept``."""
        world = self.world
        by_class = world.derived.get(("objects-by-class",))
        if by_class is None:
            by_class = world.derived[("objects-by-class",)] = {}
            for o in world.objects:
                by_class.setdefault(o.cls, []).append(o.index)
        classes = tuple(cls for cls in by_class if accept(cls))
        indices = world.derived.get(("objects-of-classes", classes))
        if indices is None:
            indices = world.derived[("objects-of-classes", classes)] = sorted(
                i for cls in classes for i in by_class[cls])
        if not indices:
            return []
        found = projected_boxes(world, self.model, self.c2w, indices)
        boxes = [(i, world.objects[i].cls, box) for i, box in zip(indices, found) if box is not None]
        if not boxes:
            return []
        h, w = self.shape
        wanted = np.zeros((h, w), dtype=bool)
        for _, _, (x0, y0, x1, y1) in boxes:
            wanted[y0:y1, x0:x1] = True
        pick = np.flatnonzero(wanted)
        hit = self._hit(self._rays(pick))
        noise = None if self.noise is None else self.noise.reshape(-1)[pick]
        ids = np.full((h, w), -1, dtype=np.int32)
        depth = np.full((h, w), np.inf, dtype=np.float32)
        ids.reshape(-1)[pick] = hit["object"]
        depth.reshape(-1)[pick] = self._noisy(hit["t"], noise)
        out = []
        for index, cls, (x0, y0, x1, y1) in boxes:  # ascending ids
            sub = ids[y0:y1, x0:x1]
            if (sub == index).any():
                out.append(InstancePixels(index, cls, (x0, y0, x1, y1), sub, depth[y0:y1, x0:x1]))
        return out


class _Lazy:
    """A :class:`CameraFrame` field of :class:`SimCameraFrame`: computed by the frame's renderer when
    first read, unless a value was assigned."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name, self.key = name, "_" + name

    def __get__(self, frame, owner=None):
        if frame is None:
            return self
        d = frame.__dict__
        value = d.get(self.key)
        if value is None and d.get("_render") is not None:
            value = d[self.key] = getattr(d["_render"], self.name)()
        return value

    def __set__(self, frame, value) -> None:
        frame.__dict__[self.key] = value


class SimCameraFrame(CameraFrame):
    """A simulated :class:`CameraFrame` whose arrays are rendered when first read.

    The frame's rays are cast when depth, instance ids or region ids are first read (region ids
    and RGB then add their own per-pixel work on first read; only image consumers read RGB). Until
    then, :meth:`visible_instances` casts only the rays around the requested objects (the simulated
    detector's per-observation query). Every value is exactly what an eager render gives; reading,
    copying, pickling or comparing a frame sees the full arrays.
    """

    depth = _Lazy()
    instance_ids = _Lazy()
    instance_labels = _Lazy()
    region_ids = _Lazy()
    region_types = _Lazy()
    rgb = _Lazy()

    _LAZY = ("depth", "instance_ids", "instance_labels", "region_ids", "region_types", "rgb")

    @property
    def shape(self) -> tuple[int, int]:
        render = self.__dict__.get("_render")
        if render is not None and self.__dict__.get("_depth") is None:
            return render.shape
        return super().shape

    def visible_instances(self, accept: Callable[[str], bool]) -> list[InstancePixels]:
        d = self.__dict__
        render = d.get("_render")
        untouched = all(d.get(k) is None for k in ("_depth", "_instance_ids", "_instance_labels"))
        if PARTIAL_RENDERS and render is not None and untouched and not render.cast_done:
            return render.instances(accept)
        return super().visible_instances(accept)

    def __getstate__(self) -> dict:
        for name in self._LAZY:
            getattr(self, name)
        state = dict(self.__dict__)
        state.pop("_render", None)
        return state


def render_camera(world: World, pose: Pose, model: CameraModel, rng: np.random.Generator | None = None,
                  depth_noise_m: float = 0.0) -> CameraFrame:
    """One camera frame (see :func:`render_cameras`)."""
    return render_cameras(world, pose, [model], rng, depth_noise_m)[0]


def render_cameras(world: World, pose: Pose, models: list[CameraModel], rng: np.random.Generator | None = None,
                   depth_noise_m: float = 0.0) -> list[CameraFrame]:
    """Frames of several cameras at one pose (lazy :class:`SimCameraFrame` s).

    Each pixel's ray is the camera's cached per-pixel template rotated into the world (unnormalised,
    so the ray parameter t is the optical-axis depth). Depth noise is drawn now, camera by camera in
    the order of ``models``, so that the random stream does not depend on what is read later.
    """
    frames = []
    for m in models:
        c2w = m.camera_to_world(pose)
        noise = None
        if rng is not None and depth_noise_m > 0:
            noise = rng.normal(0.0, depth_noise_m, (m.height, m.width))
        frame = SimCameraFrame(name=m.name, rgb=None, depth=None, intrinsics=m.intrinsics(), camera_to_world=c2w)
        frame._render = _FrameRender(world, m, c2w, noise)
        frames.append(frame)
    return frames


__all__ = ["LidarModel", "CameraModel", "SimCameraFrame", "scan_lidar", "render_camera", "render_cameras",
           "projected_box", "KIND_GLASS"]
