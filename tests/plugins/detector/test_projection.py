"""Mask-centroid ray casting through the depth image, on rendered box scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogexplore.core.types import CameraFrame, Pose
from cogexplore.plugins.detector.projection import (
    box_of_mask,
    depth_segment_box,
    depth_to_point,
    mask_centroid,
    project_mask,
)
from cogexplore.plugins.detector.synthetic_scene import Box, SyntheticScene, camera_pose


def _instance_mask(frame: CameraFrame, iid: int = 0) -> np.ndarray:
    return frame.instance_ids == iid


@pytest.mark.parametrize(
    "center, camera, yaw",
    [
        ((3.0, 0.4, 0.3), "front", 0.0),
        ((5.5, -1.0, 0.5), "front", 0.0),
        ((0.5, 4.0, 0.4), "left", 0.0),  # seen by the left camera of a robot facing +x
        ((3.5, -0.6, 0.3), "right", math.pi / 2),  # robot facing +y: its right camera looks along +x
    ],
)
def test_fully_visible_object_projects_near_its_centroid(center, camera, yaw):
    scene = SyntheticScene(objects=[Box(center, (0.35, 0.35, 0.6), "fire extinguisher")])
    obs = scene.observe(Pose(0.0, 0.0, 0.0, yaw))
    frame = obs.cameras[camera]
    mask = _instance_mask(frame)
    assert mask.sum() > 20, "object not in view: the test scene is wrong"
    xyz = project_mask(frame, mask)
    assert xyz is not None
    assert np.linalg.norm(xyz - np.array(center)) < 0.3


def test_partly_occluded_object_projection_falls_short():
    # A cabinet 5 m ahead, its middle hidden by a pillar 2 m ahead: the visible mask is two strips
    # whose centroid pixel lands on the pillar, so the ray stops there.
    target = Box((5.0, 0.0, 0.5), (0.5, 1.6, 1.0), "cabinet")
    pillar = Box((2.0, 0.0, 1.5), (0.2, 0.25, 3.0))
    scene = SyntheticScene(objects=[target], walls=[pillar])
    frame = scene.render("front", camera_pose(0.0, 0.0, 0.6, 0.0))
    mask = _instance_mask(frame)
    assert mask.sum() > 50
    u, v = mask_centroid(mask)
    assert not mask[int(round(v)), int(round(u))], "the centroid should fall on the occluder"
    xyz = project_mask(frame, mask)
    cam = frame.camera_to_world[:3, 3]
    front_face = 5.0 - 0.25
    assert np.linalg.norm(xyz - np.array(target.center)) > 2.0
    assert np.linalg.norm(xyz[:2] - cam[:2]) < front_face - 2.0  # well short of the object

    # Unoccluded, the same object projects onto its front face.
    clear = SyntheticScene(objects=[target]).render("front", camera_pose(0.0, 0.0, 0.6, 0.0))
    xyz_clear = project_mask(clear, _instance_mask(clear))
    assert abs(xyz_clear[0] - front_face) < 0.05


def test_depth_to_point_recovers_the_optical_depth_off_axis():
    scene = SyntheticScene(walls=[Box((4.0, 0.0, 1.5), (0.2, 20.0, 3.0))])
    frame = scene.render("front", camera_pose(0.0, 0.0, 1.0, 0.3, pitch=0.2), 64, 48, 90.0)
    rot, t = frame.camera_to_world[:3, :3], frame.camera_to_world[:3, 3]
    for u, v in [(3, 5), (60, 40), (32, 10)]:
        d = float(frame.depth[v, u])
        assert np.isfinite(d)
        p = depth_to_point(frame, u, v, d)
        p_cam = rot.T @ (p - t)
        assert p_cam[2] == pytest.approx(d, rel=1e-4)
        assert p[0] == pytest.approx(3.9, abs=0.02) or p[2] == pytest.approx(
            0.0, abs=0.02
        )  # wall face or floor


def _manual_frame(depth: np.ndarray) -> CameraFrame:
    h, w = depth.shape
    return CameraFrame(
        name="front",
        rgb=np.zeros((h, w, 3), np.uint8),
        depth=depth.astype(np.float32),
        intrinsics=(50.0, 50.0, (w - 1) / 2, (h - 1) / 2),
        camera_to_world=camera_pose(0.0, 0.0, 1.0, 0.0),
    )


def test_invalid_centroid_depth_falls_back_to_the_mask_median_or_none():
    depth = np.full((40, 60), np.inf)
    mask = np.zeros((40, 60), bool)
    mask[10:30, 20:40] = True
    mask[18:22, 28:32] = False  # a ring: its centroid pixel sees the sky
    depth[mask] = 3.0
    frame = _manual_frame(depth)
    xyz = project_mask(frame, mask, fallback_to_mask_depth=True)
    assert xyz is not None and xyz[0] == pytest.approx(3.0, abs=0.05)
    assert project_mask(frame, mask, fallback_to_mask_depth=False) is None
    assert project_mask(frame, np.zeros_like(mask)) is None


def test_depth_segmentation_cuts_the_background_out_of_a_box():
    scene = SyntheticScene(
        objects=[Box((3.0, 0.0, 0.4), (0.5, 0.5, 0.8), "trash can")],
        walls=[Box((7.0, 0.0, 1.5), (0.2, 20.0, 3.0))],
    )
    frame = scene.render("front", camera_pose(0.0, 0.0, 0.6, 0.0))
    truth = _instance_mask(frame)
    x0, y0, x1, y1 = box_of_mask(truth)
    mask = depth_segment_box(frame, (x0 - 4, y0 - 4, x1 + 4, y1 + 4))  # a loose detector box
    iou = (mask & truth).sum() / (mask | truth).sum()
    assert iou > 0.7  # what remains besides the object is floor right at its base
    assert not (mask & (frame.depth > 5.0)).any()  # the wall behind is cut away
    assert (mask & truth).sum() >= 0.95 * truth.sum()
    xyz = project_mask(frame, mask)
    assert np.linalg.norm(xyz - np.array([3.0, 0.0, 0.4])) < 0.3
