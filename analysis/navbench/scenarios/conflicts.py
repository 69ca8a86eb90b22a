"""Table 1 against itself: where its means cannot all hold at once, with the formulas
behind the numbers in scenarios/README.md ("Where Table 1 conflicts with itself";
`navbench scenarios conflicts` prints them, a test checks the README against them).

1. **Timing.** For a task with N >= 1 changes, T = t_first + (the N - 1 gaps) + t_cf, so
   the pooled means obey E[T] = E[t_first] + (E[N] - 1) E[gap] + E[t_cf] exactly (the
   pooled mean gap is the total gap time over the number of gaps, whatever the
   correlations). Table 1 gives 2.71 s for 3.95 s. The generator scales the count and the
   gap by the factor that leaves them and the total equally far from the table.
2. **Completion.** During a gap the robot gets at most vmax * gap closer to the target,
   so the completion of a change is at most min(1, vmax * gap / d), d the distance when
   that target was set. With the table's gaps and distances this caps the mean
   completion far below 0.89; completing 89 % instead needs gaps of about a second.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Tuple

import numpy as np

from navbench.scenarios import draws
from navbench.scenarios.model import TABLE1, Params
from navbench.scenarios.robot import RobotModel


def _mean(table, key: str) -> float:
    return float(table[key][0])


def timing_identity_s(table=TABLE1, scale: float = 1.0) -> float:
    """Mean total time the timing rows imply, the count and the gap scaled by `scale`."""
    first, gap = _mean(table, "first_change_s"), _mean(table, "between_changes_s")
    count, last = _mean(table, "num_changes"), _mean(table, "change_to_finish_s")
    return first + (scale * count - 1.0) * scale * gap + last


def balanced_timing_scale(table=TABLE1) -> float:
    """The factor g on the count of changes and the gap between them (the two rows that
    make up 85 % of the implied total) that leaves both g - 1 above the table and the
    implied total time as far below it, the first change and the last change to Finish
    kept on the table (they are too short to help): the positive root of
    count*gap g^2 + (T - gap) g + first + last - 2T = 0."""
    first, gap = _mean(table, "first_change_s"), _mean(table, "between_changes_s")
    count, last = _mean(table, "num_changes"), _mean(table, "change_to_finish_s")
    total = _mean(table, "total_time_s")
    a, b, c = count * gap, total - gap, first + last - 2.0 * total
    return (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)


def _distance_grid(mean: float, std: float, bounds: Tuple[float, float], points: int = 4000):
    """Grid and weights of the truncated log-normal the generator draws distances from."""
    from scipy.stats import lognorm

    mu, sigma = draws.truncated_lognormal_params(mean, std, float(bounds[0]), float(bounds[1]))
    edges = np.geomspace(bounds[0], bounds[1], points + 1)
    cdf = lognorm.cdf(edges, s=sigma, scale=math.exp(mu))
    return np.sqrt(edges[1:] * edges[:-1]), np.diff(cdf) / (cdf[-1] - cdf[0])


def _gap_pmf(mean: float, std: float, frame_s: float):
    """Gap in seconds (whole frames) and its probabilities, as the generator draws it."""
    mu, sigma = draws.frame_lognormal_params(mean, std, frame_s)
    survival = np.concatenate([[1.0], draws._frame_survival(mu, sigma, frame_s, 120.0)])
    pmf = survival[:-1] - survival[1:]
    return np.arange(1, len(pmf) + 1) * frame_s, pmf


def completion_bounds(params: Params, scale: float = 1.0) -> Dict[str, float]:
    """Upper bounds on the mean completion at a change, given the generator's gaps and
    distances after a change: `independent` (gap and distance drawn apart, as the
    generator does) and `any_pairing` (the best pairing of distances with completions:
    completion 1 on the shortest distances until their progress uses up vmax * mean gap)."""
    gap_mean, gap_std = params.stat("between_changes_s")
    gaps, pmf = _gap_pmf(scale * gap_mean, scale * gap_std, params.frame_s)
    d_mean, d_std = params.stat("change_distance_m")
    d, w = _distance_grid(d_mean, d_std, params.change_distance_bounds_m)
    reach = params.vmax_mps * gaps  # the most the robot can close in each gap
    independent = float(pmf @ (np.minimum(1.0, reach[:, None] / d[None, :]) @ w))
    budget = params.vmax_mps * float(pmf @ gaps)
    spent = np.cumsum(w * d)
    full = int(np.searchsorted(spent, budget))
    any_pairing = float(w[:full].sum())
    if full < len(d):
        any_pairing += (budget - (spent[full - 1] if full else 0.0)) / d[full]
    return {"independent": independent, "any_pairing": min(1.0, any_pairing), "budget_m": budget}


def time_to_cover_s(model: RobotModel, distance_m: float, fraction: float) -> float:
    """From rest, the model's time to cover `fraction` of a straight move of `distance_m`
    (accelerate, cruise at vmax, brake to stop at the target), plus its response time."""
    a, b, vmax = model.accel_mps2, model.brake_mps2, model.vmax_mps
    peak = min(vmax, math.sqrt(2.0 * a * b * distance_m / (a + b)))
    up_m, down_m = peak * peak / (2.0 * a), peak * peak / (2.0 * b)
    x = fraction * distance_m
    if x <= up_m:
        t = math.sqrt(2.0 * x / a)
    elif x <= distance_m - down_m:
        t = peak / a + (x - up_m) / peak
    else:
        left = distance_m - x  # still to go while braking: left = v^2 / (2 b)
        t = peak / a + (distance_m - down_m - up_m) / peak + (peak - math.sqrt(2 * b * left)) / b
    return model.response_s + t


@dataclass(frozen=True)
class CompletionTriggered:
    """What the timing rows become if every change waited for the table's completion."""

    first_change_s: float
    between_changes_s: float
    total_s: float


def completion_triggered(params: Params) -> CompletionTriggered:
    """Changes when the robot has covered the mean completion of the way from rest: the
    first after the distance at Start, the others after a distance on leaving Change
    Target, the total with the table's count and last change to Finish."""
    model = params.robot_model()
    fraction = params.stat("completion_at_change")[0]
    out = []
    for key, bounds in (
        ("start_distance_m", params.start_distance_bounds_m),
        ("change_distance_m", params.change_distance_bounds_m),
    ):
        d, w = _distance_grid(*params.stat(key), bounds, points=400)
        out.append(float(sum(wi * time_to_cover_s(model, di, fraction) for di, wi in zip(d, w))))
    count, last = params.stat("num_changes")[0], params.stat("change_to_finish_s")[0]
    return CompletionTriggered(out[0], out[1], out[0] + (count - 1.0) * out[1] + last)


TOLERANCE = 0.15  # the brief's "within 15 % of the thesis's mean"


def _percent(value: float, thesis: float) -> str:
    return f"{100.0 * (value / thesis - 1.0):+.1f} %"


def report(params: Params) -> str:
    """The conflicts with their numbers (`navbench scenarios conflicts`; the block in
    scenarios/README.md is this text, and a test keeps it so)."""
    stat = params.stat
    g = balanced_timing_scale(params.table1 or TABLE1)
    total = stat("total_time_s")[0]
    implied = timing_identity_s(params.table1 or TABLE1, g)
    bounds = completion_bounds(params, g)
    waited = completion_triggered(params)
    first, gap = stat("first_change_s")[0], stat("between_changes_s")[0]
    done = stat("completion_at_change")[0]
    off_gaps = ["completion"] if bounds["any_pairing"] < (1.0 - TOLERANCE) * done else []
    waited_rows = (
        ("first change", waited.first_change_s, first),
        ("gap", waited.between_changes_s, gap),
        ("total", waited.total_s, total),
    )
    off_waiting = [
        name for name, value, thesis in waited_rows if abs(value / thesis - 1.0) > TOLERANCE
    ]
    lines = [
        "1. timing: first change + (count - 1) x gap + last change to Finish = total",
        f"   table: {first:g} + ({stat('num_changes')[0]:g} - 1) x {gap:g} + "
        f"{stat('change_to_finish_s')[0]:g} = {timing_identity_s(params.table1 or TABLE1):.2f} s"
        f" against {total:g} s ({_percent(timing_identity_s(params.table1 or TABLE1), total)})",
        f"   balanced factor on the count and the gap: {g:.4f}: both {_percent(g, 1.0)}, "
        f"total {implied:.2f} s ({_percent(implied, total)})",
        "2. completion at a change: the robot closes at most vmax x gap in a gap",
        f"   mean closing budget {bounds['budget_m']:.3f} m (3 m/s x the generator's "
        f"{g * gap:.3f} s) against a mean distance of "
        f"{stat('change_distance_m')[0]:g} m after a change",
        f"   mean completion at most {bounds['independent']:.3f} (gap and distance drawn "
        f"apart), {bounds['any_pairing']:.3f} (best pairing) against {done:g}",
        f"   waiting for {done:g} instead: first change "
        f"{waited.first_change_s:.2f} s ({first:g}), gap {waited.between_changes_s:.2f} s "
        f"({gap:g}), total {waited.total_s:.1f} s ({total:g})",
        f"   rows within 15 %: {8 - len(off_gaps)} of 8 with the table's gaps (off: "
        f"{', '.join(off_gaps) or 'none'}); {8 - len(off_waiting)} of 8 waiting for "
        f"completion (off: {', '.join(off_waiting)})",
    ]
    return "\n".join(lines)
