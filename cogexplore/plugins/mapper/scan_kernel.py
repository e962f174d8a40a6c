"""Compiled scan update for ``mapper=voxel``: traversal, per-scan dedup and log-odds in one pass.

:class:`~cogexplore.plugins.mapper.voxel.VoxelMapper` hands each scan to
:func:`update_scan` instead of the numpy path (:mod:`.raytrace` plus gather/scatter). The result is the same
map bit for bit: every crossing is computed with the same float32 operations in the same order as
:func:`.raytrace.traversed_keys` (no fast-math, so no fused multiply-add), and the update is the
same per-scan rule: each traversed voxel once (a byte mask dedups the rays' duplicates), returns
win over free space. What changes is the cost: no temporaries, and the log-odds update touches each
voxel once instead of once per ray crossing it. It also reports exactly which voxels changed state
(unknown / free / occupied), so the 2D view re-reads only their columns.

numba is a dependency of cogexplore. Importing this module raises ImportError without it; the
mapper then warns and runs the numpy path (both are tested to agree). Compiled on first use and
cached on disk (``__pycache__``).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def _state(v, thr):  # 0 unknown, 1 free, 2 occupied (the mapper's _occupied rule)
    if v == 0:
        return 0
    return 2 if v >= thr else 1


@numba.njit(cache=True, nogil=True, inline="always")
def _visit(mark, free, nfree, key):
    """Append ``key`` to ``free`` unless marked already (branch-free: the rays' duplicates are
    most crossings, and a mispredicted branch per fresh voxel costs more than the store)."""
    free[nfree] = key
    m = mark[key]
    mark[key] = m | 1
    return nfree + (m == 0)


@numba.njit(cache=True, nogil=True)
def update_scan(
    flat, mark, pending, o32, d32, len32, i0, ends, strides, occ_keys, start_key,
    miss, lmin, hit, lmax, thr, nz, zlo, zhi, free,
):  # fmt: skip
    """Apply one scan to ``flat``; mark ``pending`` columns whose band voxels changed state.

    Arguments as in :meth:`VoxelMapper._update_compiled`: ``o32`` start, ``d32`` directions and
    ``len32`` clipped lengths (voxel units, float32 as in :func:`.raytrace.traversed_keys`), ``i0``
    start voxel, ``ends`` end voxels (int64), ``occ_keys`` voxels holding a return. ``mark``
    (uint8, size of ``flat``) must be all zero and is left so; bit 1 = traversed, bit 2 = return.
    ``free`` must hold the number of crossings plus one. Returns (voxels freed, voxels whose
    state changed in the layers [zlo, zhi)).
    """
    one = np.float32(1.0)
    for j in range(occ_keys.size):
        mark[occ_keys[j]] = 2
    nfree = _visit(mark, free, 0, start_key)
    for r in range(d32.shape[0]):
        lr = len32[r]
        for a in range(3):
            n = ends[r, a] - i0[a]
            if n == 0:
                continue
            b = 1 if a == 0 else 0
            c = 1 if a == 2 else 2
            inv = one / d32[r, a]
            oa, ob, oc = o32[a], o32[b], o32[c]
            db, dc = d32[r, b], d32[r, c]
            sa, sb, sc = strides[a], strides[b], strides[c]
            # Crossings of boundary planes i0+1, i0+2, ... (up) or i0, i0-1, ... (down); the
            # last one's t is clamped to the segment (see raytrace), entered voxel = plane (up) or
            # plane - 1 (down) on axis a, floored coordinates on the other two.
            if n > 0:
                bnd = i0[a] + 1
                for _ in range(n - 1):
                    t = (np.float32(bnd) - oa) * inv
                    key = (
                        bnd * sa + np.int64(np.int32(db * t + ob)) * sb + np.int64(np.int32(dc * t + oc)) * sc
                    )
                    nfree = _visit(mark, free, nfree, key)
                    bnd += 1
                t = (np.float32(bnd) - oa) * inv
                if lr < t:
                    t = lr
                key = bnd * sa + np.int64(np.int32(db * t + ob)) * sb + np.int64(np.int32(dc * t + oc)) * sc
                nfree = _visit(mark, free, nfree, key)
            else:
                bnd = i0[a]
                for _ in range(-n - 1):
                    t = (np.float32(bnd) - oa) * inv
                    key = (
                        (bnd - 1) * sa
                        + np.int64(np.int32(db * t + ob)) * sb
                        + np.int64(np.int32(dc * t + oc)) * sc
                    )
                    nfree = _visit(mark, free, nfree, key)
                    bnd -= 1
                t = (np.float32(bnd) - oa) * inv
                if lr < t:
                    t = lr
                key = (
                    (bnd - 1) * sa
                    + np.int64(np.int32(db * t + ob)) * sb
                    + np.int64(np.int32(dc * t + oc)) * sc
                )
                nfree = _visit(mark, free, nfree, key)
    changed = 0
    for j in range(nfree):
        key = free[j]  # traversed, no return in it (returns were marked before: never fresh)
        mark[key] = 0
        old = flat[key]
        new = old + miss
        if new < lmin:
            new = lmin
        flat[key] = new
        if _state(old, thr) != _state(new, thr):
            z = key % nz
            if zlo <= z < zhi:
                pending[key // nz] = True
                changed += 1
    for j in range(occ_keys.size):
        key = occ_keys[j]
        if not (mark[key] & 2):  # a duplicate return, applied already
            continue
        mark[key] = 0
        old = flat[key]
        new = old + hit
        if new > lmax:
            new = lmax
        if new == 0:
            new = np.float32(1e-6)  # 0 means "never observed"
        flat[key] = new
        if _state(old, thr) != _state(new, thr):
            z = key % nz
            if zlo <= z < zhi:
                pending[key // nz] = True
                changed += 1
    return nfree, changed
