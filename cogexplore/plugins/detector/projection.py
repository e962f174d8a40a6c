"""2D detection to 3D point: ray-cast the mask centroid through the depth image.

The paper takes the centroid of the Segment-Anything mask and ray-casts it into the map. We do the
same against the camera's own depth image: the point is where the ray through the centroid pixel
first hits a surface. For a compact, fully visible object that is its front surface, close to its
centre; for a partial view the centroid can land on an occluder or on background, so the point can
fall short of (or beyond) the object — exactly the error the fusion and the selector must live with.
"""

from __future__ import annotations

import numpy as np

from cogexplore.core.types import CameraFrame


def mask_centroid(mask: np.ndarray) -> tuple[float, float] | None:
    """Mean pixel coordinates (u, v) of a boolean mask (pixel centres at integer coordinates, the
    OpenCV convention ``pixel_ray`` uses); None for an empty mask."""
    vs, us = np.nonzero(mask)
    if us.size == 0:
        return None
    return float(us.mean()), float(vs.mean())


def box_of_mask(mask: np.ndarray) -> tuple[int, int, int, int] | None:
    """Tight box (x0, y0, x1, y1), exclusive max, of a boolean mask."""
    vs, us = np.nonzero(mask)
    if us.size == 0:
        return None
    return int(us.min()), int(vs.min()), int(us.max()) + 1, int(vs.max()) + 1


def depth_to_point(frame: CameraFrame, u: float, v: float, depth: float) -> np.ndarray:
    """World point at optical-axis depth ``depth`` along the ray through pixel (u, v)."""
    origin, direction = frame.pixel_ray(u, v)
    forward = frame.camera_to_world[:3, 2]
    cos = float(direction @ forward)
    return origin + direction * (depth / max(cos, 1e-6))


def project_mask(
    frame: CameraFrame,
    mask: np.ndarray,
    max_range_m: float = 20.0,
    fallback_to_mask_depth: bool = True,
) -> np.ndarray | None:
    """3D world point of a detection mask, or None if nothing valid lies behind it.

    The depth is read at the centroid pixel. When that pixel has no valid depth (sky, beyond
    ``max_range_m``) and ``fallback_to_mask_depth`` is set, the median depth of the mask's valid
    pixels is used along the same centroid ray.
    """
    c = mask_centroid(mask)
    if c is None:
        return None
    u, v = c
    h, w = frame.shape
    iu = min(max(int(round(u)), 0), w - 1)
    iv = min(max(int(round(v)), 0), h - 1)
    d = float(frame.depth[iv, iu])
    if not (np.isfinite(d) and 0.0 < d <= max_range_m):
        if not fallback_to_mask_depth:
            return None
        md = frame.depth[mask]
        md = md[np.isfinite(md) & (md > 0) & (md <= max_range_m)]
        if md.size == 0:
            return None
        d = float(np.median(md))
    return depth_to_point(frame, u, v, d)


def depth_segment_box(frame: CameraFrame, box: tuple[int, int, int, int], band_m: float = 0.35) -> np.ndarray:
    """A cheap stand-in for Segment Anything: the box pixels within ``band_m`` of the box's
    central depth (median of its middle third), so background behind the object is cut away."""
    h, w = frame.shape
    x0, y0, x1, y1 = (int(round(b)) for b in box)
    x0, x1 = max(0, min(x0, w)), max(0, min(x1, w))
    y0, y1 = max(0, min(y0, h)), max(0, min(y1, h))
    mask = np.zeros((h, w), dtype=bool)
    if x1 <= x0 or y1 <= y0:
        return mask
    sub = frame.depth[y0:y1, x0:x1]
    bh, bw = sub.shape
    core = sub[bh // 3 : max(bh // 3 + 1, 2 * bh // 3), bw // 3 : max(bw // 3 + 1, 2 * bw // 3)]
    valid = core[np.isfinite(core)]
    if valid.size == 0:
        mask[y0:y1, x0:x1] = True
        return mask
    ref = float(np.median(valid))
    mask[y0:y1, x0:x1] = np.isfinite(sub) & (np.abs(sub - ref) <= band_m)
    return mask
