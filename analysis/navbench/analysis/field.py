"""SSL field sizes per division (common/src/field.cpp), m: shared by the figures (plots.py)
and the viewer, which must not import matplotlib to know them."""

from __future__ import annotations

from typing import Dict

FIELDS: Dict[str, Dict[str, float]] = {
    "B": {
        "length": 9.0,
        "width": 6.0,
        "defense_width": 2.0,
        "defense_depth": 1.0,
        "goal_width": 1.0,
        "goal_depth": 0.18,
        "boundary": 0.3,
        "circle": 0.5,
    },
    "A": {
        "length": 12.0,
        "width": 9.0,
        "defense_width": 3.6,
        "defense_depth": 1.8,
        "goal_width": 1.8,
        "goal_depth": 0.18,
        "boundary": 0.3,
        "circle": 0.5,
    },
}
ROBOT_RADIUS_M = 0.09


def geometry(division: str) -> Dict[str, float]:
    """The sizes of `division` ("A" or "B"); ValueError for any other."""
    try:
        return dict(FIELDS[str(division).upper()])
    except KeyError:
        raise ValueError(f"unknown field division {division!r} (expected A or B)") from None
