import numpy as np

from cogexplore.plugins.mapper.raytrace import clip_lengths, traversed_keys

SHAPE = (40, 30, 20)
STRIDES = (30 * 20, 20, 1)


def _reference(start, d, length):
    """Voxels met by dense sampling along the ray (misses only sub-1e-3 corner clips)."""
    t = np.linspace(0.0, length, int(length * 2000) + 2)
    v = np.floor(start[None, :] + d[None, :] * t[:, None]).astype(int)
    return {int(k) for k in v @ np.array(STRIDES)}


def test_traversal_matches_dense_sampling():
    rng = np.random.default_rng(3)
    start = np.array([17.3, 12.6, 9.2])
    d = rng.normal(size=(60, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    lengths = clip_lengths(start, d, rng.uniform(0.5, 25.0, 60), SHAPE)
    start_key = int(np.floor(start) @ np.array(STRIDES))
    for i in range(60):
        got = set(traversed_keys(start, d[i : i + 1], lengths[i : i + 1], STRIDES).tolist()) | {start_key}
        ref = _reference(start, d[i], lengths[i])
        # Dense sampling can skip a voxel the ray only grazes; the exact traversal never misses one.
        assert ref <= got
        assert len(got - ref) <= 1


def test_clip_keeps_segments_inside_the_grid():
    start = np.array([1.5, 1.5, 1.5])
    d = np.array([[1.0, 0, 0], [0, -1.0, 0], [0, 0, 1.0]])
    lengths = clip_lengths(start, d, np.array([100.0, 100.0, 0.7]), SHAPE)
    assert lengths[0] < SHAPE[0] - 1.5 and lengths[0] > SHAPE[0] - 1.6
    assert lengths[1] < 1.5 and lengths[1] > 1.4
    assert lengths[2] == 0.7
    keys = traversed_keys(start, d, lengths, STRIDES)
    assert keys.min() >= 0 and keys.max() < np.prod(SHAPE)
