import numpy as np
from scipy import ndimage

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN
from cogexplore.plugins.mapper.traversability import ColumnMap, classify, disk, disk_count, inflate


def test_rectangle_inflation_equals_disk_dilation():
    occ = np.random.default_rng(0).random((80, 120)) < 0.02
    for radius in (1.0, 3.5, 4.0, 4.5, 7.3):
        assert (inflate(occ, radius) == ndimage.binary_dilation(occ, structure=disk(radius))).all()


def test_classify_rule():
    occ = np.zeros((9, 9), dtype=bool)
    occ[4, 4] = True
    known = np.zeros_like(occ)
    known[:, :6] = True
    cells = classify(occ, known, 2.0)
    assert cells[4, 6] == OCCUPIED and cells[4, 7] == UNKNOWN  # inflation reaches unknown cells too
    assert cells[0, 0] == FREE and cells[0, 8] == UNKNOWN


def test_window_refresh_matches_a_full_recompute():
    rng = np.random.default_rng(2)
    cm = ColumnMap(0.1, 0.4)
    cm.resize(-50, -40, 50, 40)
    occ = rng.random((80, 100)) < 0.01
    known = rng.random((80, 100)) < 0.7
    cm.mark_all_dirty()
    cm.refresh(lambda y0, y1, x0, x1: (occ[y0:y1, x0:x1], known[y0:y1, x0:x1]))
    occ2, known2 = occ.copy(), known.copy()
    occ2[30:35, 40:42] = True
    known2[60:70, 10:20] = True
    cm.mark_dirty(30, 35, 40, 42)
    cm.mark_dirty(60, 70, 10, 20)
    cm.refresh(lambda y0, y1, x0, x1: (occ2[y0:y1, x0:x1], known2[y0:y1, x0:x1]))
    assert (cm.cells == classify(occ2, known2, 4.0)).all()
    g = cm.grid()
    assert g.origin == (-5.0, -4.0) and g.cells is not cm.cells


def test_disk_count_is_positive_exactly_where_inflation_reaches():
    occ = np.random.default_rng(1).random((60, 90)) < 0.03
    for radius in (1.0, 4.0, 4.5):
        assert ((disk_count(occ, radius) > 0) == inflate(occ, radius)).all()


def test_column_updates_and_resize_match_a_full_recompute():
    """Random column flips through both re-read paths, then a growth of the raster: the cells always
    equal classify() of the whole evidence."""
    rng = np.random.default_rng(5)
    cm = ColumnMap(0.1, 0.4)
    cm.resize(0, 0, 70, 50)
    occ = rng.random((50, 70)) < 0.02
    known = rng.random((50, 70)) < 0.6
    window = lambda y0, y1, x0, x1: (occ[y0:y1, x0:x1], known[y0:y1, x0:x1])  # noqa: E731
    columns = lambda flat: (occ.reshape(-1)[flat], known.reshape(-1)[flat])  # noqa: E731
    cm.mark_all_dirty()
    cm.refresh(window, columns)
    for step in range(12):
        flat = rng.choice(occ.size, size=40, replace=False)
        occ.reshape(-1)[flat[:20]] ^= True
        known.reshape(-1)[flat[20:]] ^= True
        if step % 3 == 0:  # a window covering some of them, columns for the rest
            ys, xs = np.divmod(flat, 70)
            cm.mark_dirty(int(ys.min()), int(ys.max()) + 1, 0, 35)
            cm.mark_columns(flat[xs >= 35])
        else:
            cm.mark_columns(flat)
        cm.refresh(window, columns)
        assert (cm.cells == classify(occ, known, 4.0)).all()
    cm.resize(-10, -5, 80, 60)  # grows on every side: footprints at the old border reach out
    big_occ = np.zeros((65, 90), dtype=bool)
    big_known = np.zeros_like(big_occ)
    big_occ[5:55, 10:80], big_known[5:55, 10:80] = occ, known
    cm.refresh(window, columns)
    assert (cm.cells == classify(big_occ, big_known, 4.0)).all()
