"""Dispersion (thesis Algorithm 1): hand-worked grids."""

from __future__ import annotations

import numpy as np
import pytest
from navbench.analysis import dispersion

# One 100 mm path: cells 0..100 get gamma**floor(s / 20 mm), s = 0..100 mm.
ONE_PATH = 20 * (1 + 0.95 + 0.95**2 + 0.95**3 + 0.95**4) + 0.95**5  # 91.2614059375


def paths(*polylines):
    xy = np.vstack([np.asarray(p, dtype=float) for p in polylines])
    starts = np.cumsum([0] + [len(p) for p in polylines[:-1]])
    return xy, starts


def test_one_path_writes_the_decaying_alpha_along_it():
    xy, starts = paths([[0.0005, 0.0005], [0.1005, 0.0005]])
    grid = dispersion.raster(xy, starts)
    assert len(grid.alpha) == 101
    assert grid.total == pytest.approx(ONE_PATH, abs=1e-9)
    assert dispersion.dispersion(xy, starts, 0.1) == pytest.approx(ONE_PATH / 100, abs=1e-12)


def test_vertical_segments_are_walked_like_horizontal_ones():
    xy, starts = paths([[0.0005, 0.0005], [0.0005, 0.1005]])
    assert dispersion.raster(xy, starts).total == pytest.approx(ONE_PATH, abs=1e-9)
    assert sorted(set(dispersion.raster(xy, starts).ix)) == [0]


def test_a_path_that_never_changes_scores_about_one():
    # robot on y = 0.5 mm from x = 0 to 1 m, replanning every 10 mm along the same line
    polylines = [[[x0, 0.0005], [1.0005, 0.0005]] for x0 in np.arange(0, 1.0, 0.01) + 0.0005]
    xy, starts = paths(*polylines)
    # 1001 cells, each last written within 10 mm of its path's start: alpha 1
    assert dispersion.dispersion(xy, starts, 1.0) == pytest.approx(1.001, abs=1e-12)


def test_two_disjoint_paths_add_up():
    xy, starts = paths([[0.0005, 0.0005], [0.1005, 0.0005]], [[0.0005, 0.0105], [0.1005, 0.0105]])
    assert dispersion.dispersion(xy, starts, 0.1) == pytest.approx(2 * ONE_PATH / 100, abs=1e-12)


def test_a_later_cycle_overwrites_the_cells_it_shares():
    # cycle 2 replans from x = 50 mm: cells 50..100 now hold its alphas (s from 0 to 50 mm)
    xy, starts = paths([[0.0005, 0.0005], [0.1005, 0.0005]], [[0.0505, 0.0005], [0.1005, 0.0005]])
    kept = 20 * 1 + 20 * 0.95 + 10 * 0.95**2  # cells 0..49 from cycle 1
    rewritten = 20 * 1 + 20 * 0.95 + 11 * 0.95**2  # cells 50..100 from cycle 2
    assert dispersion.dispersion(xy, starts, 0.1) == pytest.approx(
        (kept + rewritten) / 100, abs=1e-12
    )  # 0.969525


def test_sparse_and_dense_grids_agree(monkeypatch):
    rng = np.random.default_rng(7)
    polylines = [
        np.column_stack([np.linspace(0, 2, 20), rng.normal(0, 0.02, 20)]) for _ in range(40)
    ]
    xy, starts = paths(*polylines)
    dense = dispersion.raster(xy, starts)
    monkeypatch.setattr(dispersion, "_DENSE_LIMIT_CELLS", 0)
    sparse = dispersion.raster(xy, starts)
    assert sparse.total == pytest.approx(dense.total, rel=1e-12)
    assert len(sparse.alpha) == len(dense.alpha)


def test_no_travel_or_no_path_is_nan():
    xy, starts = paths([[0.0, 0.0], [1.0, 0.0]])
    assert np.isnan(dispersion.dispersion(xy, starts, 0.0))
    assert np.isnan(dispersion.dispersion(np.zeros((0, 2)), np.zeros(0, dtype=int), 1.0))


@pytest.mark.parametrize("angle_deg, cells", [(45, 708), (60, 867), (90, 1001), (15, 966)])
def test_an_unchanged_line_gives_the_same_cells_from_every_cycle(angle_deg, cells):
    # 1 m at angle a from (0.37, 0.37) mm, replanned every 10 mm: one cell per mm of the
    # major axis, all last written less than 20 mm from their path's start (alpha 1)
    u = np.array([np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))])
    polylines = [np.array([u * s0, u * 1.0]) + 0.00037 for s0 in np.arange(0, 1, 0.01)]
    xy, starts = paths(*polylines)
    grid = dispersion.raster(xy, starts)
    # rounding can tip a cycle's line into the neighbouring cell where it grazes a border
    assert len(grid.alpha) == pytest.approx(cells, rel=0.01)
    assert np.all(grid.alpha == 1.0)
    assert dispersion.dispersion(xy, starts, 1.0) == pytest.approx(cells / 1000, rel=0.01)


def test_steep_segments_leave_no_gaps():
    xy, starts = paths([[0.0005, 0.0005], [0.0105, 0.1005]])  # 10 mm across, 100 mm up
    grid = dispersion.raster(xy, starts)
    assert sorted(grid.iy.tolist()) == list(range(101))  # one cell in every row
    assert set(grid.ix.tolist()) <= set(range(11))


def test_a_single_sample_path_writes_one_cell():
    grid = dispersion.raster(np.array([[0.0015, -0.0025]]), np.array([0]))
    assert (grid.ix.tolist(), grid.iy.tolist(), grid.alpha.tolist()) == ([1], [-3], [1.0])


def test_non_finite_samples_are_dropped_not_rasterised():
    clean_xy, clean_starts = paths(
        [[0.0005, 0.0005], [0.1005, 0.0005]], [[0.0505, 0.0005], [0.1005, 0.0005]]
    )
    dirty_xy, dirty_starts = paths(
        [[0.0005, 0.0005], [np.nan, 1.0], [0.1005, 0.0005]],
        [[np.inf, 0.0]],
        [[0.0505, 0.0005], [0.1005, 0.0005]],
    )
    assert dispersion.raster(dirty_xy, dirty_starts).total == pytest.approx(
        dispersion.raster(clean_xy, clean_starts).total, abs=1e-12
    )
