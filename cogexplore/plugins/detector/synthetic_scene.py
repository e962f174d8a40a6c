"""Tiny box-world renderer for the perception tests and benchmark.

Objects and walls are axis-aligned boxes; an Open3D ``RaycastingScene`` renders CameraFrames with
depth, instance ids/labels and region ids/types, exactly the fields the simulated detector and VQA
model read. It is not the simulator (``cogexplore.plugins.env.sim``); it exists so perception can
be tested on scenes whose ground truth is a few lines of code.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field

import numpy as np

from cogexplore.core.types import CameraFrame, Observation, Pose


@dataclass
class Box:
    """An axis-aligned box: ``center`` and ``size`` (x, y, z) in metres."""

    center: tuple[float, float, float]
    size: tuple[float, float, float]
    label: str | None = None  # object class; None for structure (walls)
    color: tuple[int, int, int] | None = None


@dataclass
class Region:
    """An axis-aligned floor rectangle with a semantic type ("office", "hallway", ...)."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float
    type: str


@dataclass
class SyntheticScene:
    """Objects (labelled boxes), walls (unlabelled boxes), regions and a floor at z=0."""

    objects: list[Box] = field(default_factory=list)
    walls: list[Box] = field(default_factory=list)
    regions: list[Region] = field(default_factory=list)

    def __post_init__(self) -> None:
        import open3d as o3d

        self._o3d = o3d
        self._scene = o3d.t.geometry.RaycastingScene()
        self._geom_instance: dict[int, int] = {}
        self._geom_color: dict[int, np.ndarray] = {}
        floor = Box(center=(0.0, 0.0, -0.05), size=(200.0, 200.0, 0.1), color=(120, 110, 100))
        for box in [floor, *self.walls]:
            gid = self._add(box)
            self._geom_instance[gid] = -1
            self._geom_color[gid] = np.array(box.color or (200, 200, 195), dtype=float)
        for iid, box in enumerate(self.objects):
            gid = self._add(box)
            self._geom_instance[gid] = iid
            color = box.color or _label_color(box.label or "")
            self._geom_color[gid] = np.array(color, dtype=float)

    def _add(self, box: Box) -> int:
        size = np.asarray(box.size, dtype=float)
        mesh = self._o3d.t.geometry.TriangleMesh.create_box(*[float(s) for s in size])
        mesh = mesh.translate((np.asarray(box.center, dtype=float) - size / 2).tolist())
        return int(self._scene.add_triangles(mesh))

    @property
    def instance_labels(self) -> dict[int, str]:
        return {i: b.label or "object" for i, b in enumerate(self.objects)}

    def region_at(self, xy: np.ndarray) -> np.ndarray:
        """Region index per point (N, 2); -1 outside every region."""
        out = np.full(len(xy), -1, dtype=np.int32)
        for rid in reversed(range(len(self.regions))):
            r = self.regions[rid]
            inside = (xy[:, 0] >= r.xmin) & (xy[:, 0] < r.xmax) & (xy[:, 1] >= r.ymin) & (xy[:, 1] < r.ymax)
            out[inside] = rid
        return out

    def render(
        self,
        name: str,
        camera_to_world: np.ndarray,
        width: int = 160,
        height: int = 120,
        hfov_deg: float = 90.0,
    ) -> CameraFrame:
        """Render one pinhole camera (OpenCV axes) into a CameraFrame."""
        fx = fy = (width / 2.0) / np.tan(np.radians(hfov_deg) / 2.0)
        cx, cy = (width - 1) / 2.0, (height - 1) / 2.0
        us, vs = np.meshgrid(np.arange(width, dtype=float), np.arange(height, dtype=float))
        d_cam = np.stack([(us - cx) / fx, (vs - cy) / fy, np.ones_like(us)], axis=-1).reshape(-1, 3)
        norms = np.linalg.norm(d_cam, axis=1)
        dirs = (d_cam / norms[:, None]) @ camera_to_world[:3, :3].T
        origin = camera_to_world[:3, 3]
        rays = np.concatenate([np.broadcast_to(origin, dirs.shape), dirs], axis=1).astype(np.float32)
        hit = self._scene.cast_rays(self._o3d.core.Tensor(rays))
        t = hit["t_hit"].numpy().astype(float)
        gids = hit["geometry_ids"].numpy().astype(np.int64)
        normals = hit["primitive_normals"].numpy().astype(float)
        valid = np.isfinite(t)
        depth = np.where(valid, t / norms, np.inf).astype(np.float32)
        inst = np.full(t.shape, -1, dtype=np.int32)
        rgb = np.zeros((t.size, 3), dtype=float)
        shade = 0.55 + 0.45 * np.abs(np.sum(normals * dirs, axis=1))
        for gid, iid in self._geom_instance.items():
            sel = valid & (gids == gid)
            inst[sel] = iid
            rgb[sel] = self._geom_color[gid][None, :] * shade[sel, None]
        region = np.full(t.shape, -1, dtype=np.int32)
        if self.regions and valid.any():
            # A surface belongs to the room it faces: step off it towards the viewer first.
            n = normals[valid]
            n = np.where((np.sum(n * dirs[valid], axis=1) > 0)[:, None], -n, n)
            pts = origin[None, :2] + dirs[valid, :2] * t[valid, None] + 0.06 * n[:, :2]
            region[valid] = self.region_at(pts)
        return CameraFrame(
            name=name,
            rgb=np.clip(rgb, 0, 255).astype(np.uint8).reshape(height, width, 3),
            depth=depth.reshape(height, width),
            intrinsics=(float(fx), float(fy), float(cx), float(cy)),
            camera_to_world=np.asarray(camera_to_world, dtype=float),
            instance_ids=inst.reshape(height, width),
            instance_labels=self.instance_labels,
            region_ids=region.reshape(height, width),
            region_types={i: r.type for i, r in enumerate(self.regions)},
        )

    def observe(
        self,
        pose: Pose,
        cameras: dict[str, float] | None = None,
        width: int = 160,
        height: int = 120,
        hfov_deg: float = 90.0,
        camera_height_m: float = 0.6,
        time_s: float = 0.0,
    ) -> Observation:
        """An Observation with one frame per camera; ``cameras`` maps name to yaw offset (rad).

        Default: the robot's front, left and right cameras (no rear).
        """
        cameras = cameras if cameras is not None else {"front": 0.0, "left": np.pi / 2, "right": -np.pi / 2}
        frames = {
            name: self.render(
                name, camera_pose(pose.x, pose.y, camera_height_m, pose.yaw + off), width, height, hfov_deg
            )
            for name, off in cameras.items()
        }
        return Observation(time_s=time_s, pose=pose, cameras=frames)


def camera_pose(x: float, y: float, z: float, yaw: float, pitch: float = 0.0) -> np.ndarray:
    """4×4 camera-to-world for a camera looking along ``yaw`` (CCW from +x), pitched down by
    ``pitch`` radians, with OpenCV axes (x right, y down, z forward)."""
    forward = np.array([np.cos(yaw) * np.cos(pitch), np.sin(yaw) * np.cos(pitch), -np.sin(pitch)])
    right = np.array([np.sin(yaw), -np.cos(yaw), 0.0])
    down = np.cross(forward, right)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = right, down, forward, (x, y, z)
    return m


def _label_color(label: str) -> tuple[int, int, int]:
    h = zlib.crc32(label.encode())
    return (60 + h % 180, 60 + (h // 180) % 180, 60 + (h // 32400) % 180)
