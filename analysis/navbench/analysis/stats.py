"""Statistics for the tables: mean ± std, percentile bootstrap CI of the mean, and the
Mann-Whitney U test of a strategy against the baseline (VG)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np
from scipy import stats as sps

BOOTSTRAP_RESAMPLES = 2000
CONFIDENCE = 0.95
SEED = 20240601


@dataclass
class Summary:
    n: int
    mean: float
    std: float
    ci_low: float
    ci_high: float


def bootstrap_ci(
    values: np.ndarray,
    confidence: float = CONFIDENCE,
    resamples: int = BOOTSTRAP_RESAMPLES,
    seed: int = SEED,
) -> tuple:
    """Percentile bootstrap CI of the mean; (nan, nan) for fewer than 2 values."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if len(values) < 2:
        return float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, len(values), size=(resamples, len(values)))].mean(axis=1)
    tail = (1.0 - confidence) / 2.0
    low, high = np.quantile(means, [tail, 1.0 - tail])
    return float(low), float(high)


def summarise(values: np.ndarray, seed: int = SEED) -> Summary:
    """n, mean, sample std (ddof 1) and bootstrap CI of the finite values."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    n = len(values)
    mean = float(values.mean()) if n else float("nan")
    std = float(values.std(ddof=1)) if n > 1 else float("nan")
    low, high = bootstrap_ci(values, seed=seed)
    return Summary(n, mean, std, low, high)


def mann_whitney_p(values: np.ndarray, baseline: np.ndarray) -> Optional[float]:
    """Two-sided Mann-Whitney U p-value of `values` against `baseline`; None when either
    has fewer than 2 finite values or every value is the same."""
    a = np.asarray(values, dtype=float)
    b = np.asarray(baseline, dtype=float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if len(a) < 2 or len(b) < 2:
        return None
    if np.all(np.concatenate([a, b]) == a[0]):
        return None
    return float(sps.mannwhitneyu(a, b, alternative="two-sided").pvalue)
