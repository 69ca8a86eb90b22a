"""The statistics a scenario file realises, on a hand-made scenario."""

from __future__ import annotations

import math

import pytest
from navbench.scenarios import realised


def test_stats_of_a_hand_made_scenario():
    doc = {
        "measured": [
            {
                "tasks": [
                    {"start": [0, 0], "target": [3, 4]},
                    {
                        "start": [3, 4],
                        "target": [3, 5],
                        "changes": [
                            {
                                "after_s": 0.2,
                                "completion": 0.5,
                                "target": [3, 7.5],
                            },  # robot at (3, 4.5)
                            {
                                "after_s": 0.4,
                                "completion": 1.0,
                                "target": [0, 7.5],
                            },  # robot at (3, 7.5)
                        ],
                    },
                ]
            }
        ]
    }
    rows = {label: (n, mean, std) for label, n, mean, std, _, _ in realised.stats_rows(doc)}
    assert rows["distance to goal at Start (m)"] == (2, 3.0, pytest.approx(math.sqrt(8)))
    n, mean, std = rows["distance to goal on leaving Change Target (m)"]
    assert (n, mean, std) == (2, 3.0, 0.0)
    assert rows["time to first Change Target (s)"][:2] == (1, 0.2)
    assert rows["time between Change Targets (s)"][:2] == (1, 0.4)
    assert rows["number of Change Targets"][:2] == (1, 2.0)
    assert rows["completion rate toward the goal at Change Target"][1] == pytest.approx(0.75)
    assert rows["total execution time until Finish (s)"] == (0, None, None)
