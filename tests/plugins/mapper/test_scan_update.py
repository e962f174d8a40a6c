"""The scan update paths of mapper=voxel agree with a per-ray reference and with each other, and the
incremental 2D view always equals a recompute from the whole 3D map."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogexplore.core.types import LidarScan
from cogexplore.plugins.mapper import synthetic
from cogexplore.plugins.mapper.raytrace import clip_lengths, traversed_keys
from cogexplore.plugins.mapper.traversability import classify
from cogexplore.plugins.mapper.voxel import HIT_BACKOFF, VoxelMapper, VoxelMapperConfig, _scan_kernel

OFFSET = np.array([0.037, 0.021, 0.013] * 2)


def world():
    w = synthetic.room_world(9.0, 7.0)
    extra = [synthetic.box(2.0, 2.0, 0.0, 3.0, 2.8, 0.8), synthetic.box(6.0, 4.0, 0.0, 6.5, 4.6, 2.0)]
    return np.vstack([w, extra]) + OFFSET


def random_scans(n, seed, beams=8, azimuths=180):
    """Scans from random poses (some rays dropped, some without a return), with range noise."""
    rng = np.random.default_rng(seed)
    w = world()
    out = []
    for _ in range(n):
        origin = np.array([rng.uniform(0.8, 8.2), rng.uniform(0.8, 6.2), rng.uniform(0.3, 1.2)])
        s = synthetic.scan(w, origin, beams=beams, azimuths=azimuths, max_range=rng.uniform(4.0, 12.0),
                           noise_m=0.02, rng=rng)  # fmt: skip
        r = s.ranges.copy()
        r[rng.random(r.size) < 0.03] = np.nan
        r[rng.random(r.size) < 0.03] = np.inf
        out.append(LidarScan(s.origin, s.directions, r, s.max_range, s.shape))
    return out


def per_ray_reference(m: VoxelMapper, scan: LidarScan, L: np.ndarray) -> None:
    """OctoMap's per-scan rule, one ray at a time: the voxels each ray passes are collected into a
    set (the start voxel included), returns into another; each voxel is then updated once, returns
    winning over free space. ``L`` must have ``m``'s current extent (no growth in this scan)."""
    cfg, res = m.config, m._res
    o = np.asarray(scan.origin, float)
    r = scan.ranges.reshape(-1)
    d = scan.directions.reshape(-1, 3)
    start = o / res - np.array([m._ix0, m._iy0, m._iz0], float)
    shape = (m._nx, m._ny, m._nz)
    free_len = min(cfg.max_free_range_m, scan.max_range)
    sx, sy, sz = m._strides
    free, occ = {int(start[0]) * sx + int(start[1]) * sy + int(start[2]) * sz}, set()
    for i in range(r.size):
        if not r[i] > 0:
            continue
        hit = r[i] <= scan.max_range
        lv = np.array([(r[i] - HIT_BACKOFF * res if hit else free_len) / res])
        lc = clip_lengths(start, d[i : i + 1], lv, shape)
        free.update(traversed_keys(start, d[i : i + 1], lc, m._strides).tolist())
        if hit and lc[0] >= lv[0] - 1e-9:
            e = np.floor(start + d[i] * lc[0]).astype(int)
            occ.add(int(e[0] * sx + e[1] * sy + e[2] * sz))
    flat = L.reshape(-1)
    f = np.array(sorted(free - occ), dtype=np.int64)
    flat[f] = np.maximum(flat[f] + m._miss, m._lmin)
    o_ = np.array(sorted(occ), dtype=np.int64)
    v = np.minimum(flat[o_] + m._hit, m._lmax)
    v[v == 0] = np.float32(1e-6)
    flat[o_] = v


def full_view(m: VoxelMapper) -> np.ndarray:
    """The 2D cells recomputed from the whole 3D map (no incremental state)."""
    occ, known = m._read_columns(0, m._ny, 0, m._nx)
    return classify(occ, known | m._cols.visited, m._cols.radius_cells)


def require_kernel() -> None:
    """numba is a dependency (pyproject.toml): its absence is a broken install, not a reason to skip."""
    assert _scan_kernel() is not None, "the compiled scan update is unavailable: numba is not importable"


def mappers():
    cfg = VoxelMapperConfig(bounds_m=[-0.5, -0.5, 9.5, 7.5])  # fixed extent: the reference needs it
    a = VoxelMapper(cfg)
    a.use_kernel = False
    return {"numpy": a, "compiled": VoxelMapper(cfg)}


@pytest.mark.parametrize("path", ["numpy", "compiled"])
def test_scan_update_equals_the_per_ray_reference(path):
    if path == "compiled":
        require_kernel()
    m = mappers()[path]
    L = m._L.copy()
    for s in random_scans(6, seed=1):
        per_ray_reference(m, s, L)
        m.integrate(s)
        assert np.array_equal(m._L, L)  # bit for bit


def test_compiled_and_numpy_paths_give_the_same_map_and_view():
    require_kernel()
    a, b = VoxelMapper(), VoxelMapper()  # growing maps, default settings
    a.use_kernel = False
    w = world()
    rng = np.random.default_rng(7)
    for k in range(8):
        origin = np.array([rng.uniform(0.8, 8.2), rng.uniform(0.8, 6.2), 0.5])
        s = synthetic.scan(w, origin, beams=16, azimuths=300, max_range=30.0, noise_m=0.01, rng=rng)
        a.integrate(s)
        b.integrate(s)
        assert np.array_equal(a._L, b._L)
        if k % 2:
            assert np.array_equal(a.traversability().cells, b.traversability().cells)


@pytest.mark.parametrize("path", ["numpy", "compiled"])
def test_incremental_view_equals_a_full_recompute(path, monkeypatch):
    m = VoxelMapper(VoxelMapperConfig(grow_margin_m=2.0))
    if path == "numpy":
        m.use_kernel = False
        monkeypatch.setattr(VoxelMapper, "WATCH_LIMIT", 3000)  # exercise both the column and window re-reads
    else:
        require_kernel()
    scans = random_scans(10, seed=3, beams=12, azimuths=240)
    for k, s in enumerate(scans):
        m.integrate(s)
        if k % 3 != 1:  # sometimes two scans between views
            assert np.array_equal(m.traversability().cells, full_view(m))
    # A fresh area far away grows the map; the view stays exact across the resize.
    far = synthetic.room_world(4, 4) + np.array([20.0, -9.0, 0.0] * 2) + OFFSET
    m.integrate(synthetic.scan(far, np.array([22.0, -7.0, 0.5]), beams=12, azimuths=240, max_range=20.0))
    m.integrate(scans[0])
    assert np.array_equal(m.traversability().cells, full_view(m))


def test_threshold_below_zero_still_exact():
    """With a negative occupancy threshold a free update can make a voxel occupied->free only via
    values the watch covers; the view must still match a recompute."""
    cfg = VoxelMapperConfig(occupancy_threshold=0.45, bounds_m=[-0.5, -0.5, 9.5, 7.5])
    for use_kernel in (False, True):
        if use_kernel and _scan_kernel() is None:
            continue
        m = VoxelMapper(cfg)
        m.use_kernel = use_kernel
        for s in random_scans(5, seed=5):
            m.integrate(s)
            assert np.array_equal(m.traversability().cells, full_view(m))
    assert math.log(0.45 / 0.55) < 0


def test_numpy_fallback_warns_when_numba_is_missing(monkeypatch, caplog):
    """Without numba the mapper still maps (numpy path, same map) but says so at warning level."""
    import sys

    from cogexplore.plugins.mapper import voxel

    monkeypatch.setattr(voxel, "_KERNEL", None)  # forget the kernel found earlier in this process
    monkeypatch.delitem(sys.modules, "cogexplore.plugins.mapper.scan_kernel", raising=False)
    monkeypatch.setitem(sys.modules, "numba", None)  # `import numba` now raises ImportError
    scan = random_scans(1, seed=5)[0]
    with caplog.at_level("WARNING", logger="cogexplore.plugins.mapper.voxel"):
        m = VoxelMapper()
        m.integrate(scan)
        VoxelMapper().integrate(scan)
    warnings = [r for r in caplog.records if r.levelname == "WARNING" and "numpy scan update" in r.getMessage()]
    assert len(warnings) == 1, caplog.text  # once per process, not once per scan
    assert "numba" in warnings[0].getMessage()
    ref = VoxelMapper()
    ref.use_kernel = False
    ref.integrate(scan)
    assert np.array_equal(m._L, ref._L)
