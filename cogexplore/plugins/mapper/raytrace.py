"""Vectorised voxel traversal: every voxel a batch of rays passes through, without a per-ray loop.

A ray enters a new voxel exactly when it crosses a voxel boundary plane. For each axis the
crossings of all rays are enumerated at once (``np.repeat`` over per-ray crossing counts); the
voxel entered at a crossing is known from the crossing's boundary index on that axis and the
floored coordinates of the other two axes there. The union over the three axes plus the start
voxel is exactly the set of voxels a 3D DDA (Amanatides & Woo, as in OctoMap's computeRayKeys)
visits, in no particular order and with duplicates across rays.

The crossing arithmetic is float32 (half the memory traffic of float64); the crossing parameter
``t`` is clamped to the segment only at a ray's last crossing on each axis, the one place where
rounding can push it past the end (crossings on one axis are ``1 / |d|`` >= 1 voxel apart, far more
than the float32 error of a few 1e-4).
"""

from __future__ import annotations

import numpy as np

_ARANGE = np.arange(0, dtype=np.int32)


def _arange(n: int) -> np.ndarray:
    """A read-only view of 0..n-1 (int32), grown on demand instead of allocated per call."""
    global _ARANGE
    if _ARANGE.size < n:
        _ARANGE = np.arange(max(n, 2 * _ARANGE.size), dtype=np.int32)
        _ARANGE.flags.writeable = False
    return _ARANGE[:n]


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


def end_voxels(start: np.ndarray, directions: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Voxel indices (N, 3) int64 holding the end points ``start + length * direction``."""
    o = np.asarray(start, dtype=np.float64)
    return np.floor(o[None, :] + np.asarray(directions, dtype=np.float64) * lengths[:, None]).astype(np.int64)


def traversed_keys(
    start: np.ndarray,
    directions: np.ndarray,
    lengths: np.ndarray,
    strides: tuple[int, int, int],
    ends: np.ndarray | None = None,
) -> np.ndarray:
    """Flat keys (intp) of the voxels entered by the segments ``start + t * directions``, t in (0, length].

    ``start`` (3,) and ``lengths`` are in voxel units with the voxel grid's corner at 0; every
    segment must lie inside the grid (see :func:`clip_lengths`). The start voxel itself is not
    included; the end voxel is. ``strides`` maps voxel indices (x, y, z) to a flat key. ``ends``
    may pass :func:`end_voxels` of the same segments when the caller has it already.
    """
    o = np.asarray(start, dtype=np.float64)
    d = np.asarray(directions, dtype=np.float64)
    i1 = end_voxels(o, d, lengths) if ends is None else ends
    i0 = np.floor(o).astype(np.int64)
    o32 = o.astype(np.float32)
    len32 = lengths.astype(np.float32)
    groups = []
    total = 0
    for a in range(3):
        delta = i1[:, a] - i0[a]
        for positive in (True, False):
            idx = np.flatnonzero(delta > 0 if positive else delta < 0)
            if idx.size == 0:
                continue
            n = delta[idx] if positive else -delta[idx]
            end = np.cumsum(n)
            groups.append((a, positive, idx, n, end, total))
            total += int(end[-1])
    out = np.empty(total, dtype=np.intp)
    if total == 0:
        return out
    cols = [np.ascontiguousarray(d[:, k], dtype=np.float32) for k in range(3)]
    for a, positive, idx, n, end, off in groups:
        b, c = [k for k in range(3) if k != a]
        m = int(end[-1])
        first = end - n
        # Boundary plane index of each crossing: i0+1, i0+2, ... going up; i0, i0-1, ... going down.
        if positive:
            bnd = np.repeat((i0[a] + 1 - first).astype(np.int32), n)
            bnd += _arange(m)
        else:
            bnd = np.repeat((i0[a] + first).astype(np.int32), n)
            bnd -= _arange(m)
        t = bnd.astype(np.float32)
        t -= o32[a]
        t *= np.repeat(np.float32(1.0) / cols[a][idx], n)
        last = end - 1
        t[last] = np.minimum(t[last], len32[idx])
        cb = np.repeat(cols[b][idx], n)
        cb *= t
        cb += o32[b]
        cc = np.repeat(cols[c][idx], n)
        cc *= t
        cc += o32[c]
        if not positive:
            bnd -= 1  # index of the voxel entered along axis a
        bnd *= np.int32(strides[a])
        kb = cb.astype(np.int32)  # coordinates are >= 0 inside the grid: truncation == floor
        kb *= np.int32(strides[b])
        bnd += kb
        kc = cc.astype(np.int32)
        kc *= np.int32(strides[c])
        np.add(bnd, kc, out=out[off : off + m])
    return out
