"""Moment-matched draws: the parameters give Table 1's moments exactly."""

from __future__ import annotations

import math

import pytest
from navbench.scenarios import draws, model


def test_matched_moment_parameters_are_exact():
    mu, sigma = draws.lognormal_params(0.06, 0.12)
    mean = math.exp(mu + sigma**2 / 2)
    std = mean * math.sqrt(math.exp(sigma**2) - 1)
    assert mean == pytest.approx(0.06, rel=1e-12)
    assert std == pytest.approx(0.12, rel=1e-12)
    a, b = draws.beta_params(0.89, 0.13)
    assert a / (a + b) == pytest.approx(0.89, rel=1e-12)
    assert math.sqrt(a * b / ((a + b) ** 2 * (a + b + 1))) == pytest.approx(0.13, rel=1e-12)
    n, p = draws.negbin_params(23.0, 28.0)
    assert n * (1 - p) / p == pytest.approx(23.0, rel=1e-12)
    assert math.sqrt(n * (1 - p) / p**2) == pytest.approx(28.0, rel=1e-12)
    mu, sigma = draws.truncated_lognormal_params(0.75, 1.25, 0.02, 8.0)
    m1, sd = draws.truncated_lognormal_moments(mu, sigma, 0.02, 8.0)
    assert float(m1) == pytest.approx(0.75, rel=0.01)
    assert float(sd) == pytest.approx(1.25, rel=0.01)
    with pytest.raises(model.GenerationError, match="no log-normal on"):
        draws.truncated_lognormal_params(1.0, 3.0, 0.5, 1.5)  # std larger than the range allows
