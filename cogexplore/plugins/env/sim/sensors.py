"""Simulated sensors: a 360° multi-beam lidar and pinhole RGB-D cameras with semantic channels."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cogexplore.core.types import CameraFrame, LidarScan, Pose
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
        fwd = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), math.sin(pitch)])
        right = np.array([math.sin(yaw), -math.cos(yaw), 0.0])
        down = np.cross(fwd, right)
        t = np.eye(4)
        t[:3, 0], t[:3, 1], t[:3, 2] = right, down, fwd
        t[:3, 3] = [pose.x, pose.y, pose.z + self.height_m]
        return t


_PIXEL_RAYS: dict[CameraModel, tuple[np.ndarray, np.ndarray]] = {}


def _pixel_rays(model: CameraModel) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame ray per pixel with unit z (so t is the depth) and the ray lengths (cached)."""
    if model not in _PIXEL_RAYS:
        fx, fy, cx, cy = model.intrinsics()
        u, v = np.meshgrid(np.arange(model.width), np.arange(model.height))
        d_cam = np.stack([(u - cx) / fx, (v - cy) / fy, np.ones_like(u, dtype=float)], -1)
        _PIXEL_RAYS[model] = (d_cam, np.linalg.norm(d_cam, axis=-1, keepdims=True))
    return _PIXEL_RAYS[model]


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


class SimCameraFrame(CameraFrame):
    """A simulated :class:`CameraFrame` whose ``rgb`` is shaded when first read (see :class:`_Shading`).

    Reading, copying, pickling or comparing a frame all see the full image.
    """

    _shading: tuple[_Shading, slice, tuple[int, int, int]] | None = None
    _rgb: np.ndarray | None = None

    @property  # type: ignore[override]
    def rgb(self) -> np.ndarray:
        if self._rgb is None and self._shading is not None:
            shading, block, shape = self._shading
            self._rgb = shading.rgb()[block].reshape(shape)
            self._shading = None
        return self._rgb

    @rgb.setter
    def rgb(self, value: np.ndarray | None) -> None:
        self._rgb = value

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["_rgb"] = self.rgb
        state.pop("_shading", None)
        return state


def render_camera(world: World, pose: Pose, model: CameraModel, rng: np.random.Generator | None = None,
                  depth_noise_m: float = 0.0) -> CameraFrame:
    """One camera frame (see :func:`render_cameras`)."""
    return render_cameras(world, pose, [model], rng, depth_noise_m)[0]


def render_cameras(world: World, pose: Pose, models: list[CameraModel], rng: np.random.Generator | None = None,
                   depth_noise_m: float = 0.0) -> list[CameraFrame]:
    """Frames of several cameras at one pose, their rays cast together in one call.

    Each pixel's ray is the camera's cached per-pixel template rotated into the world (unnormalised,
    so the ray parameter t is the optical-axis depth). Depth noise is drawn camera by camera, in the
    order of ``models``; RGB is shaded lazily (:class:`SimCameraFrame`).
    """
    if not models:
        return []
    c2ws = [m.camera_to_world(pose) for m in models]
    sizes = [m.width * m.height for m in models]
    n = sum(sizes)
    blocks = []
    k = 0
    for size in sizes:
        blocks.append(slice(k, k + size))
        k += size
    dirs = np.empty((n, 3))
    unit = np.empty((n, 3))
    rays = np.empty((n, 6), dtype=np.float32)
    max_depth = np.empty(n)
    for m, c2w, block in zip(models, c2ws, blocks):
        d_cam, lengths = _pixel_rays(m)
        d = np.matmul(d_cam, c2w[:3, :3].T, out=dirs[block].reshape(d_cam.shape))
        np.divide(d, lengths, out=unit[block].reshape(d_cam.shape))
        rays[block, :3] = c2w[:3, 3]
        max_depth[block] = m.max_depth_m
    rays[:, 3:] = dirs
    hit = world.cast_rays("camera", rays)
    depth = hit["t"]
    far = depth > max_depth
    depth[far] = np.inf
    lit = ~far
    lit &= np.isfinite(depth)
    kind = hit["kind"]
    kind[far] = KIND_NONE
    obj = hit["object"]
    obj[kind != KIND_OBJECT] = -1

    depth0 = np.where(lit, depth, 0.0)
    normal = hit["normal"].astype(np.float64)
    # Normals facing away from the camera are flipped.
    normal[_dot3(normal, unit) > 0] *= -1
    # The surface's room: step off the surface along its normal before looking it up.
    region = np.empty(n, dtype=np.int32)
    for c2w, block in zip(c2ws, blocks):
        ox, oy = c2w[0, 3], c2w[1, 3]
        region[block] = world.region_at_xy((dirs[block, 0] * depth0[block] + ox) + normal[block, 0] * 0.06,
                                           (dirs[block, 1] * depth0[block] + oy) + normal[block, 1] * 0.06)
    region[~lit] = -1
    shading = _Shading(world, rays, kind, region, obj, normal, depth, lit)

    frames = []
    for m, c2w, block in zip(models, c2ws, blocks):
        shape = (m.height, m.width)
        d = depth[block].reshape(shape)
        if rng is not None and depth_noise_m > 0:
            d = d + rng.normal(0.0, depth_noise_m, shape) * np.isfinite(d)
        ids, reg = obj[block].reshape(shape), region[block].reshape(shape)
        frame = SimCameraFrame(
            name=m.name,
            rgb=None,
            depth=d.astype(np.float32),
            intrinsics=m.intrinsics(),
            camera_to_world=c2w,
            instance_ids=ids,
            instance_labels={int(i): world.objects[int(i)].cls for i in _present(ids)},
            region_ids=reg,
            region_types={int(i): world.region_types[int(i)] for i in _present(reg)},
        )
        frame._shading = (shading, block, shape + (3,))
        frames.append(frame)
    return frames


__all__ = ["LidarModel", "CameraModel", "SimCameraFrame", "scan_lidar", "render_camera", "render_cameras",
           "KIND_GLASS"]
