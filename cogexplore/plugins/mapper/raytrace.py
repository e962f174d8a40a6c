"""Vectorised voxel traversal: every voxel a batch of rays passes through, without a per-ray loop.

A ray enters a new voxel exactly when it crosses a voxel boundary plane. For each axis the
crossings of all rays are enumerated at once (``np.repeat`` over per-ray crossing counts); the
voxel entered at a crossing is known from the crossing's boundary index on that axis and the
floored coordinates of the other two axes there. The union over the three axes plus the start
voxel is exactly the set of voxels a 3D DDA (Amanatides & Woo, as in OctoMap's computeRayKeys)
visits, in no particular order and with duplicates across rays.
"""

from __future__ import annotations

import numpy as np


def clip_lengths(
    start: np.ndarray, directions: np.ndarray, lengths: np.ndarray, shape: tuple[int, int, int]
) -> np.ndarray:
    """Lengths cut so that every segment stays inside the box [0, shape) (voxel units).

    ``start`` must lie inside the box. A small margin keeps the floored end point inside.
    """
    out = lengths.astype(np.float64, copy=True)
    eps = 1e-4
    with np.errstate(divide="ignore", invalid="ignore"):
        for a in range(3):
            d = directions[:, a]
            hi = (shape[a] - eps - start[a]) / d
            lo = (eps - start[a]) / d
            t_exit = np.where(d > 0, hi, np.where(d < 0, lo, np.inf))
            np.minimum(out, t_exit, out=out)
    np.maximum(out, 0.0, out=out)
    return out


def traversed_keys(
    start: np.ndarray, directions: np.ndarray, lengths: np.ndarray, strides: tuple[int, int, int]
) -> np.ndarray:
    """Flat keys of the voxels entered by the segments ``start + t * directions``, t in (0, length].

    ``start`` (3,) and ``lengths`` are in voxel units with the voxel grid's corner at 0; every
    segment must lie inside the grid (see :func:`clip_lengths`). The start voxel itself is not
    included; the end voxel is. ``strides`` maps voxel indices (x, y, z) to a flat key.
    """
    o = np.asarray(start, dtype=np.float64)
    d = np.asarray(directions, dtype=np.float64)
    ends = o[None, :] + d * lengths[:, None]
    i0 = np.floor(o).astype(np.int64)
    i1 = np.floor(ends).astype(np.int64)
    d32 = d.astype(np.float32)
    len32 = lengths.astype(np.float32)
    out = []
    for a in range(3):
        b, c = [k for k in range(3) if k != a]
        for positive in (True, False):
            sel = i1[:, a] > i0[a] if positive else i1[:, a] < i0[a]
            if not sel.any():
                continue
            n = np.abs(i1[sel, a] - i0[a])
            total = int(n.sum())
            first = np.cumsum(n) - n
            # Boundary plane index of each crossing: i0+1, i0+2, ... going up; i0, i0-1, ... going down.
            if positive:
                bnd = np.arange(total, dtype=np.int32)
                bnd += np.repeat((i0[a] + 1 - first).astype(np.int32), n)
            else:
                bnd = np.repeat((i0[a] + first).astype(np.int32), n)
                bnd -= np.arange(total, dtype=np.int32)
            ds = d32[sel]
            t = bnd.astype(np.float32)
            t -= np.float32(o[a])
            t *= np.repeat(np.float32(1.0) / ds[:, a], n)
            # Clamp guards against rounding on nearly axis-parallel rays.
            np.maximum(t, 0.0, out=t)
            np.minimum(t, np.repeat(len32[sel], n), out=t)
            cb = np.repeat(ds[:, b], n)
            cb *= t
            cb += np.float32(o[b])
            cc = np.repeat(ds[:, c], n)
            cc *= t
            cc += np.float32(o[c])
            key = bnd if positive else bnd - 1  # index of the voxel entered along axis a
            key *= np.int32(strides[a])
            kb = cb.astype(np.int32)  # coordinates are >= 0 inside the grid: truncation == floor
            kb *= np.int32(strides[b])
            key += kb
            kc = cc.astype(np.int32)
            kc *= np.int32(strides[c])
            key += kc
            out.append(key)
    if not out:
        return np.empty(0, dtype=np.int32)
    return np.concatenate(out)
