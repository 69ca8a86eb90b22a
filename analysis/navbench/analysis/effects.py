"""Effect sizes between two strategies with bootstrap CIs, for compare-thesis (claims.py).

An effect compares strategy B with strategy A over one or more scenarios:

- **ratio**: mean(B) / mean(A) per scenario (a time, a speed, a dispersion, an RMSE); over
  several scenarios, the mean of the per-scenario ratios (each scenario weighs the same, as
  the thesis averages its per-scenario gains);
- **difference**: mean(B) - mean(A) of a per-task count (collisions per task), which stays
  defined when one side has no event at all; over several scenarios the values are pooled.

The CI is a percentile bootstrap: the tasks of each (scenario, strategy) are resampled
independently, with one seeded generator, so the same tables give the same CI.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from navbench.analysis import stats

_NAN = float("nan")


@dataclass
class Effect:
    kind: str  # "ratio" or "difference"
    value: float
    ci_low: float
    ci_high: float
    n_a: int
    n_b: int
    # Mann-Whitney p of B against A: for one scenario (or pooled events) only
    p: Optional[float] = None

    @property
    def null(self) -> float:
        """The value of no effect."""
        return 1.0 if self.kind == "ratio" else 0.0


def _finite(values) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    return values[np.isfinite(values)]


def _boot_means(values: np.ndarray, rng: np.random.Generator, resamples: int) -> np.ndarray:
    return values[rng.integers(0, len(values), size=(resamples, len(values)))].mean(axis=1)


def _percentiles(draws: np.ndarray, confidence: float) -> tuple:
    draws = draws[np.isfinite(draws)]
    if not len(draws):
        return _NAN, _NAN
    tail = (1.0 - confidence) / 2.0
    low, high = np.quantile(draws, [tail, 1.0 - tail])
    return float(low), float(high)


def ratio(
    a_groups: Sequence,
    b_groups: Sequence,
    seed: int = stats.SEED,
    resamples: int = stats.BOOTSTRAP_RESAMPLES,
    confidence: float = stats.CONFIDENCE,
) -> Effect:
    """Mean over the groups (scenarios) of mean(B) / mean(A); a_groups[k] and b_groups[k]
    are the per-task values of scenario k. NaN when a group has fewer than 2 values."""
    a_groups = [_finite(g) for g in a_groups]
    b_groups = [_finite(g) for g in b_groups]
    n_a, n_b = sum(map(len, a_groups)), sum(map(len, b_groups))
    # a test pooled over scenarios would mix their scales: one scenario only
    p = stats.mann_whitney_p(b_groups[0], a_groups[0]) if len(a_groups) == 1 else None
    if not a_groups or min(len(g) for g in [*a_groups, *b_groups]) < 2:
        return Effect("ratio", _NAN, _NAN, _NAN, n_a, n_b, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = float(np.mean([b.mean() / a.mean() for a, b in zip(a_groups, b_groups)]))
        rng = np.random.default_rng(seed)
        draws = np.zeros(resamples)
        for a, b in zip(a_groups, b_groups):
            draws += _boot_means(b, rng, resamples) / _boot_means(a, rng, resamples)
        draws /= len(a_groups)
    low, high = _percentiles(draws, confidence)
    return Effect("ratio", value, low, high, n_a, n_b, p)


def difference(
    a_values,
    b_values,
    seed: int = stats.SEED,
    resamples: int = stats.BOOTSTRAP_RESAMPLES,
    confidence: float = stats.CONFIDENCE,
) -> Effect:
    """mean(B) - mean(A) of pooled per-task values; NaN with fewer than 2 values a side."""
    a, b = _finite(a_values), _finite(b_values)
    p = stats.mann_whitney_p(b, a)
    if len(a) < 2 or len(b) < 2:
        return Effect("difference", _NAN, _NAN, _NAN, len(a), len(b), p)
    rng = np.random.default_rng(seed)
    draws = _boot_means(b, rng, resamples) - _boot_means(a, rng, resamples)
    low, high = _percentiles(draws, confidence)
    return Effect("difference", float(b.mean() - a.mean()), low, high, len(a), len(b), p)
