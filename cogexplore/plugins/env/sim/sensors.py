"""Simulated sensors: a 360° multi-beam lidar and pinhole RGB-D cameras with semantic channels."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cogexplore.core.types import CameraFrame, LidarScan, Pose
from cogexplore.plugins.env.sim.world import (
    KIND_CEILING,
    KIND_FLOOR,
    KIND_GLASS,
    KIND_NONE,
    KIND_OBJECT,
    KIND_WALL,
    World,
)

SKY = np.array([165.0, 200.0, 235.0])
CEILING = np.array([238.0, 238.0, 235.0])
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
    valid = ids[ids >= 0]
    return np.flatnonzero(np.bincount(valid)) if valid.size else valid


def render_camera(world: World, pose: Pose, model: CameraModel, rng: np.random.Generator | None = None,
                  depth_noise_m: float = 0.0) -> CameraFrame:
    fx, fy, cx, cy = model.intrinsics()
    c2w = model.camera_to_world(pose)
    d_cam, lengths = _pixel_rays(model)
    dirs = d_cam @ c2w[:3, :3].T  # unnormalised: the ray parameter t is the optical-axis depth
    origin = c2w[:3, 3]
    hit = world.cast("camera", origin, dirs)
    depth = hit["t"]
    kind = hit["kind"]
    far = depth > model.max_depth_m
    depth = np.where(far, np.inf, depth)
    kind = np.where(far, KIND_NONE, kind)
    obj = np.where(kind == KIND_OBJECT, hit["object"], -1).astype(np.int32)

    pts = origin + dirs * np.where(np.isfinite(depth), depth, 0.0)[..., None]
    unit = dirs / lengths
    normal = hit["normal"].astype(float)
    flip = np.sum(normal * unit, axis=-1) > 0
    normal[flip] *= -1
    # The surface's room: step off the surface along its normal before looking it up.
    region = world.region_at(pts[..., :2] + normal[..., :2] * 0.06)
    region = np.where(np.isfinite(depth), region, -1).astype(np.int32)

    floor_c, wall_c = world.room_colours()
    colour = np.broadcast_to(SKY, depth.shape + (3,)).copy()
    colour[kind == KIND_WALL] = wall_c[region[kind == KIND_WALL]]
    colour[kind == KIND_FLOOR] = floor_c[region[kind == KIND_FLOOR]]
    colour[kind == KIND_CEILING] = CEILING
    if world.objects:
        obj_colours = np.array([o.colour for o in world.objects], dtype=float)
        colour[obj >= 0] = obj_colours[obj[obj >= 0]]
    lit = np.isfinite(depth)
    lambert = np.clip(np.abs(np.sum(normal * LIGHT, axis=-1)), 0.0, 1.0)
    shade = np.where(lit, (0.45 + 0.55 * lambert) / (1.0 + 0.015 * np.where(lit, depth, 0.0)), 1.0)
    rgb = colour * shade[..., None]
    if world.has_glass():
        g = world.cast("glass", origin, dirs)["t"]
        through = np.isfinite(g) & (g < np.where(np.isfinite(depth), depth, np.inf))
        rgb[through] = 0.8 * rgb[through] + 0.2 * GLASS_TINT
    if rng is not None and depth_noise_m > 0:
        depth = depth + rng.normal(0.0, depth_noise_m, depth.shape) * np.isfinite(depth)
    labels = {int(i): world.objects[int(i)].cls for i in _present(obj)}
    types = {int(i): world.region_types[int(i)] for i in _present(region)}
    return CameraFrame(
        name=model.name,
        rgb=np.clip(rgb, 0, 255).astype(np.uint8),
        depth=depth.astype(np.float32),
        intrinsics=(fx, fy, cx, cy),
        camera_to_world=c2w,
        instance_ids=obj,
        instance_labels=labels,
        region_ids=region,
        region_types=types,
    )


__all__ = ["LidarModel", "CameraModel", "scan_lidar", "render_camera", "KIND_GLASS"]
