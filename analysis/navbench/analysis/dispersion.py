"""Path dispersion, thesis Algorithm 1, vectorised.

Each Path Execution cycle walks its planned path (the trajectory samples, in order) and
writes ``alpha`` into every 1 mm cell along it, overwriting what earlier cycles (and earlier
points of the same cycle) wrote. ``alpha = gamma ** floor(s / step)`` where ``s`` is the arc
length from the path's first sample, ``gamma = 0.95`` and ``step = 20 mm``. The score is the
sum of the grid divided by the distance the robot actually travelled, in mm; a path that
never changes covers one cell per mm of its major axis and scores about 1 (about
max(|cos θ|, |sin θ|) for a straight path at angle θ: 1 along an axis, 0.71 diagonally).

Differences from the thesis's code, all on purpose:

- Segments are walked one cell at a time along their major axis (x for shallow segments,
  as the thesis evaluates its fitted line at each x; y for steep ones), so vertical
  segments (infinite slope) and steep ones leave no gaps. The line is evaluated at cell
  centres, so an unchanged line gives the same cells from every cycle. The arc length s
  is the true Euclidean length along the segment.
- The grid is sparse: only the cells written are stored (a dense window around the task's
  cells when small enough, else a sort over cell keys), never a field-sized matrix.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

GAMMA = 0.95
DECAY_STEP_MM = 20.0
CELL_MM = 1.0
# Above this many cells (a window larger than any field) the grid is a sort over cell keys;
# below it int32 indices are safe.
_DENSE_LIMIT_CELLS = 150_000_000


@dataclass
class Raster:
    """The written cells of a dispersion grid: integer cell indices and their final alpha."""

    ix: np.ndarray
    iy: np.ndarray
    alpha: np.ndarray

    @property
    def total(self) -> float:
        return float(self.alpha.sum())


def _segments(xy_mm: np.ndarray, starts: np.ndarray):
    """Per sample: whether it is its path's last, the segment to the next sample (dx, dy,
    length; zero from a path's last sample), and the arc length, mm, from its own path's
    first sample."""
    n = len(xy_mm)
    x, y = xy_mm[:, 0], xy_mm[:, 1]
    last = np.zeros(n, dtype=bool)
    ends = np.append(starts[1:], n) - 1
    last[ends[ends >= starts]] = True
    dx = np.zeros(n)
    dy = np.zeros(n)
    dx[:-1] = x[1:] - x[:-1]
    dy[:-1] = y[1:] - y[:-1]
    dx[last] = 0.0
    dy[last] = 0.0
    length = np.hypot(dx, dy)
    cum = np.cumsum(length) - length
    cum -= np.repeat(cum[starts], np.diff(np.append(starts, n)))
    return last, dx, dy, length, cum


def _walk(xy_mm: np.ndarray, starts: np.ndarray):
    """The cells every path writes, in write order.

    `xy_mm` (n, 2) holds all paths' samples back to back; path k is
    xy_mm[starts[k]:starts[k+1]]. Each segment is walked along its major axis (x when
    |dx| >= |dy|, else y) one cell at a time: the line is evaluated at the centre of each
    major-axis cell it spans, as the thesis evaluates its fitted line at each x. The same
    line therefore always gives the same cells, wherever a cycle's path starts on it.
    Returns (ix, iy, arc): int32 cell indices of every point, and arc(p) giving the arc
    length, mm, of chosen points from their own path's first sample (computed only for the
    cells that win, to save time).
    """
    n = len(xy_mm)
    x, y = xy_mm[:, 0], xy_mm[:, 1]
    last, dx, dy, length, cum = _segments(xy_mm, starts)
    along_x = np.abs(dx) >= np.abs(dy)
    a0 = np.where(along_x, x, y) / CELL_MM
    da = np.where(along_x, dx, dy) / CELL_MM
    b0 = np.where(along_x, y, x) / CELL_MM
    db = np.where(along_x, dy, dx) / CELL_MM
    first_cell = np.floor(a0)
    steps = (np.abs(np.floor(a0 + da) - first_cell) + 1).astype(np.int64)
    # a path's last sample is the end cell of its last segment; a one-sample path is a point
    path_sizes = np.diff(np.append(starts, n))
    single = last & np.repeat(path_sizes == 1, path_sizes)
    steps[last & ~single] = 0
    direction = np.where(da < 0, -1.0, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.where(da != 0.0, db / da, 0.0)
    # the minor coordinate at the centre of major-axis cell c is intercept + c * slope
    intercept = b0 + (0.5 - a0) * slope
    segment_first = np.cumsum(steps) - steps
    k = np.arange(int(steps.sum()), dtype=np.float64)
    k -= np.repeat(segment_first.astype(np.float64), steps)
    column = np.repeat(first_cell, steps)
    column += k * np.repeat(direction, steps)
    other = np.repeat(intercept, steps)
    other += column * np.repeat(slope, steps)
    np.floor(other, out=other)
    along = np.repeat(along_x, steps)
    ix = np.where(along, column, other).astype(np.int32)
    iy = np.where(along, other, column).astype(np.int32)
    ends_of = np.cumsum(steps)

    def arc(points: np.ndarray) -> np.ndarray:
        owner = np.searchsorted(ends_of, points, side="right")
        centre = first_cell[owner] + direction[owner] * (points - segment_first[owner]) + 0.5
        with np.errstate(divide="ignore", invalid="ignore"):
            fraction = np.where(da[owner] != 0.0, (centre - a0[owner]) / da[owner], 0.0)
        return cum[owner] + np.clip(fraction, 0.0, 1.0) * length[owner]

    return ix, iy, arc


def raster(
    xy_m: np.ndarray, starts: np.ndarray, gamma: float = GAMMA, decay_step_mm: float = DECAY_STEP_MM
) -> Raster:
    """The final grid after every path has been written, in order (last write wins)."""
    xy_m = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    starts = np.asarray(starts, dtype=np.int64)
    # paths without samples write nothing
    starts = starts[np.diff(np.append(starts, len(xy_m))) > 0]
    finite = np.isfinite(xy_m).all(axis=1)
    if len(starts) and not finite.all():
        # a sample with NaN or inf is no place on the field: drop it, keep the rest
        kept = np.add.reduceat(finite.astype(np.int64), starts)
        xy_m = xy_m[finite]
        kept = kept[kept > 0]
        starts = np.cumsum(kept) - kept
    if len(xy_m) == 0 or len(starts) == 0:
        empty = np.zeros(0)
        return Raster(empty.astype(np.int64), empty.astype(np.int64), empty)
    ix, iy, arc = _walk(xy_m * 1000.0, starts)
    x0, y0 = ix.min(), iy.min()
    span_x, span_y = int(ix.max()) - int(x0) + 1, int(iy.max()) - int(y0) + 1
    if span_x * span_y <= _DENSE_LIMIT_CELLS:
        linear = (ix - x0) * np.int32(span_y) + (iy - y0)
        # np.zeros maps untouched pages lazily, so only the cells near the paths cost memory;
        # ufunc.at is unbuffered, so each cell ends with its latest write's order exactly
        order = np.arange(1, len(linear) + 1, dtype=np.int32)
        winner = np.zeros(span_x * span_y, dtype=np.int32)
        np.maximum.at(winner, linear, order)
        last = np.flatnonzero(winner[linear] == order)
    else:
        linear = (ix - x0).astype(np.int64) * span_y + (iy - y0)
        _, first_in_reverse = np.unique(linear[::-1], return_index=True)
        last = np.sort(len(linear) - 1 - first_in_reverse)
    alpha = gamma ** np.floor(arc(last) / decay_step_mm)
    return Raster(ix[last].astype(np.int64), iy[last].astype(np.int64), alpha)


def dispersion(
    xy_m: np.ndarray,
    starts: np.ndarray,
    distance_travelled_m: float,
    gamma: float = GAMMA,
    decay_step_mm: float = DECAY_STEP_MM,
) -> float:
    """Sum of the final grid / distance travelled in mm (dimensionless). NaN without travel
    or without any path."""
    if not distance_travelled_m > 0.0 or len(starts) == 0:
        return float("nan")
    return raster(xy_m, starts, gamma, decay_step_mm).total / (distance_travelled_m * 1000.0)


def heatmap(r: Raster, pad_cells: int = 50) -> Optional[tuple]:
    """(image, extent_m) of a raster for imshow; None when empty. image[row=y, col=x]."""
    if len(r.alpha) == 0:
        return None
    x0, y0 = r.ix.min() - pad_cells, r.iy.min() - pad_cells
    w, h = r.ix.max() - x0 + 1 + pad_cells, r.iy.max() - y0 + 1 + pad_cells
    image = np.zeros((h, w))
    image[r.iy - y0, r.ix - x0] = r.alpha
    extent = (
        x0 * CELL_MM / 1000,
        (x0 + w) * CELL_MM / 1000,
        y0 * CELL_MM / 1000,
        (y0 + h) * CELL_MM / 1000,
    )
    return image, extent
