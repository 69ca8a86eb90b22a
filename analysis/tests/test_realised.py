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
    stats = realised.stats_rows(doc)
    rows = {r.label: (r.n, r.mean, r.std) for r in stats}
    # What the file states, read from it.
    assert rows["distance to goal at Start (m)"] == (2, 3.0, pytest.approx(math.sqrt(8)))
    assert rows["time to first Change Target (s)"][:2] == (1, 0.2)
    assert rows["time between Change Targets (s)"][:2] == (1, 0.4)
    assert rows["number of Change Targets"][:2] == (1, 2.0)
    # What only a robot can realise comes from the generator's robot model (robot.py, its
    # hand-computed cases in test_scenario_table1.py), and says so.
    source = {r.label: r.source for r in stats}
    for label in (
        "total execution time until Finish (s)",
        "time from Change Target to Finish (s)",
        "completion rate toward the goal at Change Target",
        "distance to goal on leaving Change Target (m)",
    ):
        assert source[label] == "model", label
    assert source["distance to goal at Start (m)"] == "file"
