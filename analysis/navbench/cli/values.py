"""argparse types for the values the commands take: a bad one (``--seed -1``, ``--jobs 0``,
``--speed nan``) is refused by the parser with the option's name, before any process
starts or any file is written."""

from __future__ import annotations

import argparse
import math
from typing import List

# The planner and the simulator take a seed as a signed 64-bit integer >= 0
# (experiments/prepare.py checks it again for callers of the Python API).
MAX_SEED = 2**63 - 1


def _integer(text: str) -> int:
    try:
        return int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def seed(text: str) -> int:
    """A seed: a whole number in [0, 2^63 - 1]."""
    value = _integer(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"a seed must be in [0, {MAX_SEED}], got {text}")
    return value


def seeds(text: str) -> List[int]:
    """Comma-separated seeds, e.g. 1,2,3."""
    parts = [p.strip() for p in text.split(",")]
    if not text.strip() or any(not p for p in parts):
        raise argparse.ArgumentTypeError(f"expected comma-separated seeds, got {text!r}")
    return [seed(p) for p in parts]


def count(text: str) -> int:
    """A whole number >= 1 (jobs, repetitions, tasks)."""
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text}")
    return value


def non_negative_int(text: str) -> int:
    """A whole number >= 0 (0 often meaning "no limit")."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def positive(text: str) -> float:
    """A finite number > 0 (a speed, a duration)."""
    value = _number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def non_negative(text: str) -> float:
    """A finite number >= 0."""
    value = _number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value
