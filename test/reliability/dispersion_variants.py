"""Where dispersion scores come from: an independent, one-point-at-a-time implementation of
docs/metrics.md's major-axis rasterisation, and variants of each of its choices, against
navbench.analysis.dispersion on real plans (docs/metrics.md, "Rasterisation").

    .venv/bin/python test/reliability/dispersion_variants.py RUNS...

Per counted task (the first 4 of each run): the grid's sum from each variant against the
package's, in %. Slow on purpose (plain Python loops): it is a cross-check, not a tool.
"""

import math
import sys
import warnings

import numpy as np
from navbench.analysis import discover, dispersion, logs, messages
from navbench.analysis import tasks as tasks_mod

warnings.simplefilter("ignore")
PE = messages.nbmsg.nav_telemetry_t.STATE_PATH_EXECUTION


def total(paths, centre=True, minor="floor", arc="euclid_point", end_inclusive=True):
    """The grid's sum for paths (lists of (x, y) in mm), one point at a time; the keyword
    arguments are the choices docs/metrics.md makes and their alternatives."""
    grid = {}
    for path in paths:
        s_start = 0.0
        n = len(path)
        if n == 1:
            x, y = path[0]
            grid[(math.floor(x), math.floor(y))] = 1.0
            continue
        for j in range(n - 1):
            (x0, y0), (x1, y1) = path[j], path[j + 1]
            dx, dy = x1 - x0, y1 - y0
            L = math.hypot(dx, dy)
            along_x = abs(dx) >= abs(dy)
            a0, da, b0, db = (x0, dx, y0, dy) if along_x else (y0, dy, x0, dx)
            c0, c1 = math.floor(a0), math.floor(a0 + da)
            step = 1 if c1 >= c0 else -1
            cells = list(range(c0, c1 + step, step))
            last_segment = j == n - 2
            if not end_inclusive and not last_segment:
                cells = cells[:-1]
            for c in cells:
                a = c + 0.5 if centre else float(c)
                f = (a - a0) / da if da != 0 else 0.0
                b = b0 + f * db if da != 0 else b0
                mb = math.floor(b) if minor == "floor" else math.floor(b + 0.5)
                fc = min(max(f, 0.0), 1.0)
                if arc == "euclid_point":
                    s = s_start + fc * L
                elif arc == "segment_start":
                    s = s_start
                alpha = 0.95 ** math.floor(s / 20.0)
                grid[(c, mb) if along_x else (mb, c)] = alpha
            s_start += L
    return sum(grid.values())


def total_major(paths):
    """As documented, but the arc length is the sum of the major-axis lengths."""
    grid = {}
    for path in paths:
        s_start = 0.0
        n = len(path)
        for j in range(n - 1):
            (x0, y0), (x1, y1) = path[j], path[j + 1]
            dx, dy = x1 - x0, y1 - y0
            along_x = abs(dx) >= abs(dy)
            a0, da, b0, db = (x0, dx, y0, dy) if along_x else (y0, dy, x0, dx)
            c0, c1 = math.floor(a0), math.floor(a0 + da)
            step = 1 if c1 >= c0 else -1
            for c in range(c0, c1 + step, step):
                f = (c + 0.5 - a0) / da if da != 0 else 0.0
                b = b0 + f * db if da != 0 else b0
                fc = min(max(f, 0.0), 1.0)
                alpha = 0.95 ** math.floor((s_start + fc * abs(da)) / 20.0)
                grid[(c, math.floor(b)) if along_x else (math.floor(b), c)] = alpha
            s_start += abs(da)
    return sum(grid.values())


def total_supercover(paths):
    """Every cell each segment passes through (grid traversal), alpha at the entry point."""
    grid = {}
    for path in paths:
        s_start = 0.0
        for j in range(len(path) - 1):
            (x0, y0), (x1, y1) = path[j], path[j + 1]
            dx, dy = x1 - x0, y1 - y0
            L = math.hypot(dx, dy)
            cx, cy = math.floor(x0), math.floor(y0)
            ex, ey = math.floor(x1), math.floor(y1)
            sx, sy = (1 if dx > 0 else -1), (1 if dy > 0 else -1)
            tx = ((cx + (sx > 0)) - x0) / dx if dx else math.inf
            ty = ((cy + (sy > 0)) - y0) / dy if dy else math.inf
            ddx = abs(1 / dx) if dx else math.inf
            ddy = abs(1 / dy) if dy else math.inf
            f = 0.0
            for _ in range(abs(ex - cx) + abs(ey - cy) + 1):
                grid[(cx, cy)] = 0.95 ** math.floor((s_start + f * L) / 20.0)
                if (cx, cy) == (ex, ey):
                    break
                if tx < ty:
                    f, tx, cx = tx, tx + ddx, cx + sx
                else:
                    f, ty, cy = ty, ty + ddy, cy + sy
            s_start += L
    return sum(grid.values())


VARIANTS = {
    "as documented": dict(),
    "line at cell corner (no +0.5)": dict(centre=False),
    "minor rounded, not floored": dict(minor="round"),
    "alpha at the segment's start": dict(arc="segment_start"),
    "segments half-open": dict(end_inclusive=False),
}


def _task_paths(runs):
    """(paths in mm, the same as (xy m, path starts)) of each run's first 4 counted tasks."""
    for run in runs:
        frames = logs.read_frames(run.log_path)
        table = tasks_mod.segment(frames.task_events, frames.telemetry, run.manifest, run.name)
        tel, samples = frames.telemetry, frames.samples
        for _, t in table[table["counted"]].head(4).iterrows():
            part = tel.iloc[np.asarray(t["telemetry_rows"], dtype=np.int64)]
            part = part[
                (part["utime"] >= t["start_utime"])
                & (part["utime"] <= t["end_utime"])
                & (part["state"] == PE)
                & (part["num_samples"] > 0)
            ]
            paths = [
                samples[s : s + c, 1:3] for s, c in zip(part["sample_start"], part["num_samples"])
            ]
            if paths:
                sizes = np.array([len(p) for p in paths])
                yield (
                    [(p * 1000.0).tolist() for p in paths],
                    np.concatenate(paths),
                    (np.cumsum(sizes) - sizes),
                )


def main() -> int:
    runs = discover.discover(sys.argv[1:])
    others = {
        "arc along the major axis": total_major,
        "supercover (every cell crossed)": total_supercover,
    }
    diffs = {k: [] for k in [*VARIANTS, *others]}
    ntasks = 0
    for paths, xy, starts in _task_paths(runs):
        ref = dispersion.raster(xy, starts).total
        ntasks += 1
        for name, kw in VARIANTS.items():
            diffs[name].append(100.0 * (total(paths, **kw) / ref - 1.0))
        for name, fn in others.items():
            diffs[name].append(100.0 * (fn(paths) / ref - 1.0))
    print(f"{ntasks} tasks of {len(runs)} runs; per-task difference to the package's dispersion, %")
    print(f"{'variant':34s} {'median':>8s} {'median |.|':>10s} {'max |.|':>8s}")
    for name, d in diffs.items():
        d = np.array(d)
        print(
            f"{name:34s} {np.median(d):8.2f} {np.median(np.abs(d)):10.2f} {np.max(np.abs(d)):8.2f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
