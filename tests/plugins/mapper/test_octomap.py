import sys

import numpy as np
import pytest

from cogexplore.core.errors import MissingExtraError
from cogexplore.plugins.mapper import synthetic
from cogexplore.plugins.mapper.voxel import VoxelMapper
from cogexplore.testing.contracts import MapperContract, box_room_scan

pytest.importorskip("pyoctomap")
from cogexplore.plugins.mapper.octomap import OctoMapMapper  # noqa: E402


def voxel_centres(x0, y0, x1, y1, z0=-0.3, z1=3.0, res=0.1):
    axes = [np.arange(a, b - 1e-9, res) + res / 2 for a, b in ((x0, x1), (y0, y1), (z0, z1))]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def agreement(a, b):
    observed = (a >= 0) | (b >= 0)
    return float((a[observed] == b[observed]).mean()), int(observed.sum())


def test_same_scans_same_map(room, room_scans):
    vm, om = VoxelMapper(), OctoMapMapper()
    # The last scan has a short max range: its far rays return nothing and only clear free space.
    scans = room_scans + [synthetic.scan(room, np.array([4.0, 3.0, 0.5]), max_range=3.0)]
    for s in scans:
        assert (~s.hit_mask).any() or s is not scans[-1]
        vm.integrate(s)
        om.integrate(s)
    pts = voxel_centres(-0.5, -0.5, 8.5, 6.5)
    a, b = vm.query(pts), om.query(pts)
    agree, observed = agreement(a, b)
    assert observed > 50_000
    assert agree >= 0.98
    for state in (0, 1):  # both classes are present and agree
        assert ((a == state) & (b == state)).sum() > 1000
    ga, gb = vm.traversability(), om.traversability()
    assert ga.shape == gb.shape and ga.origin == gb.origin
    assert (ga.cells == gb.cells).mean() >= 0.98


def test_office_scans_agree(offset):
    world = synthetic.office_world(width=26.0, depth=20.0) + offset
    vm, om = VoxelMapper(), OctoMapMapper()
    rng = np.random.default_rng(1)
    for o in ([3.0, 10.0, 0.5], [12.0, 10.2, 0.5], [9.7, 4.0, 0.5]):
        s = synthetic.scan(world, np.array(o), max_range=12.0, noise_m=0.01, rng=rng)
        vm.integrate(s)
        om.integrate(s)
    pts = voxel_centres(-0.5, -0.5, 26.5, 20.5, z0=-0.2, z1=1.2)
    agree, observed = agreement(vm.query(pts), om.query(pts))
    assert observed > 20_000 and agree >= 0.98


def test_missing_pyoctomap_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "pyoctomap", None)  # makes `import pyoctomap` fail
    with pytest.raises(MissingExtraError, match=r"mapper=octomap.*cogexplore\[octomap\]"):
        OctoMapMapper()


class TestOctoMapContract(MapperContract):
    plugin_name = "octomap"

    def sample_scan(self):
        # A true 3D map only knows voxels a ray reached: with an odd beam count one beam is level
        # with the contract's probe points at z = 0.5 (the default 8 beams straddle them).
        return box_room_scan(beams=9)
