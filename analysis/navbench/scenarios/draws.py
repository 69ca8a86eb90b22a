"""Moment-matched random draws: distributions with the mean and std of a Table 1 row
(generate.py's docstring says which distribution serves which row, and why)."""

from __future__ import annotations

import functools
import math
from typing import Tuple

import numpy as np

from navbench.scenarios.model import GenerationError


def lognormal_params(mean: float, std: float) -> Tuple[float, float]:
    """(mu, sigma) of the log-normal with this mean and std."""
    if mean <= 0 or std <= 0:
        raise ValueError(f"log-normal needs mean > 0 and std > 0, got {mean}, {std}")
    sigma2 = math.log1p((std / mean) ** 2)
    return math.log(mean) - sigma2 / 2, math.sqrt(sigma2)


def beta_params(mean: float, std: float) -> Tuple[float, float]:
    """(a, b) of the beta distribution with this mean and std."""
    var = std * std
    if not 0 < mean < 1 or var >= mean * (1 - mean):
        raise ValueError(f"no beta distribution has mean {mean} and std {std}")
    k = mean * (1 - mean) / var - 1
    return mean * k, (1 - mean) * k


def _phi(z: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.vectorize(math.erf)(z / math.sqrt(2.0)))


def truncated_lognormal_moments(mu, sigma, lo: float, hi: float):
    """Mean and std of log-normal(mu, sigma) restricted to [lo, hi] (arrays allowed)."""
    a, b = math.log(lo), math.log(hi)

    def partial(k: int):
        shift = k * sigma * sigma
        return np.exp(k * mu + k * k * sigma * sigma / 2) * (
            _phi((b - mu - shift) / sigma) - _phi((a - mu - shift) / sigma)
        )

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        mass = partial(0)
        m1 = partial(1) / mass
        m2 = partial(2) / mass
        return m1, np.sqrt(np.maximum(m2 - m1 * m1, 0.0))


@functools.lru_cache(maxsize=None)
def truncated_lognormal_params(
    mean: float, std: float, lo: float, hi: float
) -> Tuple[float, float]:
    """(mu, sigma) whose log-normal restricted to [lo, hi] has this mean and std.

    A refined grid search on the closed-form truncated moments; raises GenerationError
    when no log-normal comes within 1 % (the bounds are too tight for these moments).
    """
    mu_c, sigma_c, mu_span, sigma_span = math.log(mean), 2.5, 5.0, 2.45
    best = (mu_c, sigma_c)
    for _ in range(7):
        mus, sigmas = np.meshgrid(
            np.linspace(mu_c - mu_span, mu_c + mu_span, 81),
            np.linspace(max(0.02, sigma_c - sigma_span), sigma_c + sigma_span, 81),
        )
        m1, sd = truncated_lognormal_moments(mus, sigmas, lo, hi)
        err = ((m1 - mean) / mean) ** 2 + ((sd - std) / std) ** 2
        err = np.where(np.isfinite(err), err, np.inf)
        i = np.unravel_index(int(np.argmin(err)), err.shape)
        mu_c, sigma_c = float(mus[i]), float(sigmas[i])
        best = (mu_c, sigma_c)
        mu_span /= 8
        sigma_span /= 8
    m1, sd = truncated_lognormal_moments(best[0], best[1], lo, hi)
    if abs(m1 - mean) > 0.01 * mean or abs(sd - std) > 0.01 * std:
        raise GenerationError(
            f"no log-normal on [{lo}, {hi}] has mean {mean} and std {std} "
            f"(closest: {float(m1):.3f}, {float(sd):.3f})"
        )
    return best


def negbin_params(mean: float, std: float) -> Tuple[float, float]:
    """(n, p) of numpy's negative binomial with this mean and std (needs var > mean)."""
    var = std * std
    if mean <= 0 or var <= mean:
        raise ValueError(f"negative binomial needs var > mean > 0, got mean {mean}, std {std}")
    n = mean * mean / (var - mean)
    return n, n / (n + mean)


def draw_lognormal(rng: np.random.Generator, mean: float, std: float) -> float:
    mu, sigma = lognormal_params(mean, std)
    return float(rng.lognormal(mu, sigma))


def draw_bounded(
    rng: np.random.Generator, mean: float, std: float, bounds: Tuple[float, float]
) -> float:
    """A draw of the truncated log-normal on `bounds` with this (truncated) mean and std."""
    mu, sigma = truncated_lognormal_params(mean, std, float(bounds[0]), float(bounds[1]))
    for _ in range(10000):
        value = float(rng.lognormal(mu, sigma))
        if bounds[0] <= value <= bounds[1]:
            return value
    raise GenerationError(f"no draw of log-normal({mean}, {std}) within {bounds} in 10000 tries")


def bounded_at(quantile: float, mean: float, std: float, bounds: Tuple[float, float]) -> float:
    """draw_bounded's value at this quantile of its truncated log-normal."""
    from scipy.special import ndtr, ndtri

    lo, hi = float(bounds[0]), float(bounds[1])
    mu, sigma = truncated_lognormal_params(mean, std, lo, hi)
    low, high = ndtr((math.log(lo) - mu) / sigma), ndtr((math.log(hi) - mu) / sigma)
    z = float(ndtri(low + quantile * (high - low)))
    return min(hi, max(lo, math.exp(mu + sigma * z)))


def _frame_survival(mu, sigma, frame_s: float, max_s: float) -> np.ndarray:
    """P(X > k * frame) for k = 1 .. max_s / frame, X log-normal(mu, sigma)."""
    from scipy.special import ndtr

    k = np.arange(1, int(max_s / frame_s) + 1, dtype=float)
    return ndtr(-(np.log(k * frame_s) - mu) / sigma)


def frame_lognormal_moments(mu: float, sigma: float, frame_s: float, max_s: float = 120.0):
    """Mean and std of K * frame, K = max(1, ceil(X / frame)) frames: a log-normal time
    as the coach plays it (on the first frame at or after it, one frame at least)."""
    surv = _frame_survival(mu, sigma, frame_s, max_s)
    k = np.arange(1, len(surv) + 1, dtype=float)
    mean_k = 1.0 + surv.sum()
    square_k = 1.0 + ((2.0 * k + 1.0) * surv).sum()
    return mean_k * frame_s, math.sqrt(max(square_k - mean_k * mean_k, 0.0)) * frame_s


@functools.lru_cache(maxsize=None)
def frame_lognormal_params(mean: float, std: float, frame_s: float) -> Tuple[float, float]:
    """(mu, sigma) of the log-normal whose whole-frame version (frame_lognormal_moments)
    has this mean and std; raises GenerationError when none comes within 0.5 %."""
    from scipy.optimize import least_squares

    if mean <= frame_s:
        raise GenerationError(f"a mean of {mean} s is not above one frame ({frame_s:.4f} s)")

    def error(x):
        m1, sd = frame_lognormal_moments(x[0], math.exp(x[1]), frame_s)
        return [(m1 - mean) / mean, (sd - std) / std]

    mu0, sigma0 = lognormal_params(max(mean - frame_s / 2, frame_s / 2), std)
    fit = least_squares(error, [mu0, math.log(sigma0)], xtol=1e-12, ftol=1e-12)
    mu, sigma = float(fit.x[0]), math.exp(float(fit.x[1]))
    m1, sd = frame_lognormal_moments(mu, sigma, frame_s)
    if abs(m1 - mean) > 0.005 * mean or abs(sd - std) > 0.005 * std:
        raise GenerationError(
            f"no log-normal in whole frames of {frame_s:.4f} s has mean {mean} and std {std} "
            f"(closest: {m1:.4f}, {sd:.4f})"
        )
    return mu, sigma


def frames_at(quantile: float, mean: float, std: float, frame_s: float) -> int:
    """draw_frames' value at this quantile of its log-normal (for stratified draws)."""
    from scipy.special import ndtri

    mu, sigma = frame_lognormal_params(mean, std, frame_s)
    seconds = math.exp(mu + sigma * float(ndtri(quantile)))
    return max(1, int(math.ceil(seconds / frame_s - 1e-9)))


def change_count_at(quantile: float, mean: float, std: float, cap: int) -> int:
    """draw_change_count's value at this quantile of its negative binomial."""
    from scipy.stats import nbinom

    n, p = negbin_params(mean - 1.0, std)
    return min(cap, 1 + int(nbinom.ppf(quantile, n, p)))


def stratified_quantiles(rng: np.random.Generator, count: int) -> np.ndarray:
    """The middle of each of `count` equal strata of (0, 1), in random order: a file's
    draws then follow their distribution closely even over 10 or 100 tasks (a plain
    sample of a row whose std is twice its mean misses by 20 % at 100; a random point
    in each stratum still leaves the top one's long tail to chance)."""
    return (rng.permutation(count) + 0.5) / count
