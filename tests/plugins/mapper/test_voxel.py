import math

import numpy as np
import pytest
from omegaconf import OmegaConf
from scipy import ndimage

from cogexplore.core.errors import ConfigError
from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN
from cogexplore.core.registry import registry
from cogexplore.core.types import LidarScan
from cogexplore.plugins.mapper import synthetic
from cogexplore.plugins.mapper.voxel import VoxelMapper, VoxelMapperConfig
from cogexplore.testing.contracts import MapperContract, box_room_scan


def one_ray(origin, direction, rng, max_range=20.0):
    d = np.asarray(direction, float)
    return LidarScan(np.asarray(origin, float), (d / np.linalg.norm(d))[None, :], np.array([rng]), max_range)


def test_single_ray_free_then_occupied_then_unknown():
    m = VoxelMapper()
    m.integrate(one_ray([0.05, 0.05, 0.55], [1, 0, 0], 2.0))
    xs = np.arange(0.05, 3.0, 0.1)
    states = m.query(np.stack([xs, np.full_like(xs, 0.05), np.full_like(xs, 0.55)], axis=1))
    hit = int(math.floor(2.05 / 0.1))  # voxel holding the return
    assert (states[:hit] == 0).all()
    assert states[hit] == 1
    assert (states[hit + 1 :] == -1).all()
    assert m.query(np.array([[0.05, 0.55, 0.55]]))[0] == -1  # off the ray


def test_log_odds_update_and_clamping_match_octomap_rules():
    m = VoxelMapper()
    ray = one_ray([0.05, 0.05, 0.55], [1, 0, 0], 1.0)
    m.integrate(ray)
    v = m._L.reshape(-1)
    hit_val = math.log(0.7 / 0.3)
    assert np.isclose(v.max(), hit_val, atol=1e-5)
    assert np.isclose(v[v < 0].max(), math.log(0.4 / 0.6), atol=1e-5)
    for _ in range(30):
        m.integrate(ray)
    assert np.isclose(v.max() if v.base is None else m._L.max(), math.log(0.971 / 0.029), atol=1e-4)
    assert np.isclose(m._L.min(), math.log(0.1192 / 0.8808), atol=1e-4)
    # A return in a voxel that was free flips it only after enough hits (log-odds, not overwrite).
    m2 = VoxelMapper()
    for _ in range(4):
        m2.integrate(one_ray([0.05, 0.05, 0.55], [1, 0, 0], 2.0))
    m2.integrate(one_ray([0.05, 0.05, 0.55], [1, 0, 0], 1.0))
    assert m2.query(np.array([[1.05, 0.05, 0.55]]))[0] == 0


def test_no_return_clears_up_to_max_free_range():
    m = VoxelMapper(VoxelMapperConfig(max_free_range_m=3.0))
    m.integrate(one_ray([0.05, 0.05, 0.55], [1, 0, 0], np.inf, max_range=20.0))
    assert (m.query(np.array([[x, 0.05, 0.55] for x in (0.5, 1.5, 2.85)])) == 0).all()
    assert m.query(np.array([[3.25, 0.05, 0.55]]))[0] == -1
    assert (m._L <= 0).all()  # nothing occupied


def test_traversability_of_a_room(room, room_scans, offset):
    m = VoxelMapper()
    for s in room_scans:
        m.integrate(s)
    g = m.traversability()
    assert g is m.traversability()  # cached until the next scan
    val = lambda x, y: int(g.value_at(np.array([x, y]) + offset[:2]))  # noqa: E731
    assert val(1.5, 1.5) == FREE and val(4.0, 3.0) == FREE and val(6.5, 2.5) == FREE
    assert val(2.1, 2.4) == OCCUPIED  # the low box
    assert val(1.8, 2.4) == OCCUPIED  # within the robot radius of the box
    assert val(0.2, 3.0) == OCCUPIED  # inflated wall
    assert val(5.6, 4.0) == FREE  # under the shelf, which is above the body band
    assert val(-1.0, 3.0) == UNKNOWN and val(9.0, 3.0) == UNKNOWN  # behind the walls
    # The robot's free component (a box's unseen inside may read free, but is unreachable) never
    # overlaps a box.
    labels, _ = ndimage.label(g.cells == FREE)
    iy, ix = g.world_to_index(np.array([1.5, 1.5]) + offset[:2])
    free = labels == labels[iy, ix]
    truth = synthetic.free_floor_mask(
        room, (g.origin[0], g.origin[1], g.origin[0] + g.shape[1] * 0.1, g.origin[1] + g.shape[0] * 0.1), 0.1
    )
    assert not (free & ~truth).any()  # nothing free where a box stands
    m.integrate(room_scans[0])
    assert m.traversability() is not g


def test_grows_and_keeps_what_it_mapped(room, room_scans, offset):
    m = VoxelMapper(VoxelMapperConfig(grow_margin_m=1.0))
    m.integrate(room_scans[0])
    before = m.query(np.array([[1.0, 1.0, 0.5], [7.9, 5.9, 0.5]]) + offset[:3])
    far = synthetic.room_world(4, 4) + np.array([30.0, -20.0, 0.0] * 2) + offset
    m.integrate(synthetic.scan(far, np.array([32.0, -18.0, 0.5]), max_range=20.0))
    after = m.query(np.array([[1.0, 1.0, 0.5], [7.9, 5.9, 0.5]]) + offset[:3])
    assert (before == after).all()
    g = m.traversability()
    assert g.value_at(np.array([32.0, -18.0]) + offset[:2]) == FREE
    assert g.value_at(np.array([1.5, 1.5]) + offset[:2]) == FREE


def test_bounded_extent_clips_rays(room_scans):
    m = VoxelMapper(VoxelMapperConfig(bounds_m=[0.0, 0.0, 4.0, 3.0]))
    for s in room_scans[:2]:
        m.integrate(s)
    g = m.traversability()
    assert g.shape == (30, 40) and g.origin == (0.0, 0.0)
    assert m.query(np.array([[5.0, 1.0, 0.5]]))[0] == -1
    assert (g.cells == FREE).sum() > 100


def test_config_from_yaml_and_errors():
    cfg = OmegaConf.to_container(OmegaConf.load("conf/mapper/voxel.yaml"))
    m = registry.build("mapper", cfg)
    assert isinstance(m, VoxelMapper) and m.config == VoxelMapperConfig()
    with pytest.raises(ConfigError, match="resolution_m"):
        registry.build("mapper", {"name": "voxel", "resolution_m": 0.0})
    with pytest.raises(ConfigError, match="nonsense"):
        registry.build("mapper", {"name": "voxel", "nonsense": 1})


class TestVoxelContract(MapperContract):
    plugin_name = "voxel"

    def sample_scan(self):
        # A true 3D map only knows voxels a ray reached: with an odd beam count one beam is level
        # with the contract's probe points at z = 0.5 (the default 8 beams straddle them).
        return box_room_scan(beams=9)


def test_only_low_observations_vouch_for_the_floor():
    """A ray passing above free_max_z_m (e.g. over a desk top level with the lidar) proves nothing
    about the floor under it; one passing below does."""
    m = VoxelMapper()
    m.integrate(one_ray([0.05, 0.05, 0.9], [1, 0, 0], 5.0))
    m.integrate(one_ray([0.05, 2.05, 0.5], [1, 0, 0], 5.0))
    g = m.traversability()
    assert g.value_at(np.array([3.0, 0.05])) == UNKNOWN
    assert g.value_at(np.array([3.0, 2.05])) == FREE


def test_free_cells_keep_the_robot_radius_from_every_surface(room, room_scans):
    cfg = VoxelMapperConfig()
    m = VoxelMapper(cfg)
    for s in room_scans:
        m.integrate(s)
    g = m.traversability()
    iy, ix = np.nonzero(g.cells == FREE)
    c = g.index_to_world(iy, ix)
    band = room[(room[:, 2] < cfg.body_max_z_m) & (room[:, 5] > cfg.body_min_z_m)]
    dx = np.maximum(np.maximum(band[None, :, 0] - c[:, None, 0], c[:, None, 0] - band[None, :, 3]), 0.0)
    dy = np.maximum(np.maximum(band[None, :, 1] - c[:, None, 1], c[:, None, 1] - band[None, :, 4]), 0.0)
    clearance = np.hypot(dx, dy).min(axis=1)
    inside = clearance == 0.0  # the unseen inside of the low box is an unreachable island
    labels, _ = ndimage.label(g.cells == FREE)
    start = labels[g.world_to_index(np.array([1.5, 1.5]) + 0.03)]
    reachable = labels[iy, ix] == start
    assert not (inside & reachable).any()
    # Cell centres keep the radius; the margin covers the cell's extent.
    assert (
        cfg.robot_radius_m - 1e-6
        <= clearance[reachable].min()
        < cfg.robot_radius_m + cfg.inflation_margin_m + 0.1
    )
