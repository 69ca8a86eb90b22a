"""compare-thesis: effects with hand-computed values, each verdict kind from a hand-made
table with a known answer, and the thesis's data file (navbench.analysis.claims,
effects, thesis, thesis_report)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from navbench.analysis import claims, effects, tables, thesis, thesis_report
from navbench.analysis.claims import NO_DATA, NOT_REPRODUCED, REPRODUCED, REVERSED, Claim


def _effect(low, high, p=None, kind="ratio"):
    return effects.Effect(kind, (low + high) / 2, low, high, 10, 10, p)


@pytest.mark.parametrize(
    "kind, low, high, p, expected",
    [
        ("less", 0.7, 0.9, 0.01, REPRODUCED),
        ("less", 1.1, 1.3, 0.01, REVERSED),
        ("less", 0.9, 1.1, 0.5, NOT_REPRODUCED),
        # the CI excludes 1 but the test does not separate them
        ("less", 0.7, 0.95, 0.2, NOT_REPRODUCED),
        ("greater", 1.2, 1.5, None, REPRODUCED),
        ("greater", 0.5, 0.8, None, REVERSED),
        ("less", float("nan"), float("nan"), None, NOT_REPRODUCED),
    ],
)
def test_the_verdict_rule_on_direction_claims(kind, low, high, p, expected):
    assert claims.verdict(kind, _effect(low, high, p)) == expected


def test_the_verdict_rule_on_differences_and_bands():
    assert claims.verdict("less", _effect(-0.05, -0.01, kind="difference")) == REPRODUCED
    assert claims.verdict("less", _effect(-0.01, 0.02, kind="difference")) == NOT_REPRODUCED
    assert claims.verdict("less", _effect(0.01, 0.02, kind="difference")) == REVERSED
    assert claims.verdict("band", _effect(0.8, 1.3), (0.74, 1.43)) == REPRODUCED
    assert claims.verdict("band", _effect(0.8, 1.5), (0.74, 1.43)) == NOT_REPRODUCED
    with pytest.raises(ValueError):
        claims.verdict("sideways", _effect(0.8, 1.3))


def test_a_ratio_is_the_mean_of_the_per_scenario_ratios():
    # constant samples: every bootstrap draw is the point value, so the CI is that value
    one = effects.ratio([[2.0, 2.0, 2.0]], [[1.0, 1.0, 1.0]])
    assert (one.value, one.ci_low, one.ci_high) == (0.5, 0.5, 0.5)
    assert one.p is not None and one.n_a == one.n_b == 3
    # scenario ratios 0.5 and 2.0: their mean 1.25 (not the pooled 5/4.5), no pooled test
    two = effects.ratio([[2.0, 2.0], [1.0, 1.0]], [[1.0, 1.0], [2.0, 2.0]])
    assert two.value == pytest.approx(1.25) and two.ci_low == pytest.approx(1.25)
    assert two.p is None
    assert np.isnan(effects.ratio([[1.0]], [[1.0, 2.0]]).value)
    assert effects.ratio([[1.0, 3.0]], [[4.0, 4.0]]).value == pytest.approx(2.0)


def test_a_difference_of_counts_is_defined_with_no_event_on_one_side():
    d = effects.difference([0, 0, 1, 1], [0, 0, 0, 0])
    assert d.value == pytest.approx(-0.5) and d.null == 0.0
    assert d.ci_low <= -0.5 <= d.ci_high <= 0.0
    assert effects.difference([0, 0], [0, 0]).ci_low == 0.0


def _tasks(times, scenario="demo_simple_scene1", unfinished=0):
    """A hand-made task table: strategy -> total times; `unfinished` TBB tasks time out."""
    rows = []
    for strategy, values in times.items():
        for k, t in enumerate(values):
            finished = not (strategy == "tbb" and k < unfinished)
            rows.append(
                {
                    "scenario": scenario,
                    "strategy": strategy,
                    "total_time_s": t,
                    "counted": finished,
                    "halt_cut": False,
                    "outcome": "finish" if finished else "timeout",
                }
            )
    return pd.DataFrame(rows)


def _claim(kind="less", b="tbbes", band=None):
    return Claim(
        "time", "B faster", "Table 2", kind, "total_time_s", "vg", b, ("simple_scene1",), 0.73, band
    )


SLOW = [2.0, 2.1, 1.9, 2.0, 2.2, 1.8, 2.0, 2.1, 1.9, 2.0]
FAST = [1.0, 1.1, 0.9, 1.0, 1.2, 0.8, 1.0, 1.1, 0.9, 1.0]


@pytest.mark.parametrize(
    "tbbes, expected",
    [(FAST, REPRODUCED), (SLOW, NOT_REPRODUCED), ([2 * t for t in SLOW], REVERSED)],
)
def test_each_verdict_on_a_hand_made_table(tbbes, expected):
    [row] = claims.evaluate([_claim()], _tasks({"vg": SLOW, "tbbes": tbbes}))
    assert row["verdict"] == expected, row
    assert row["navbench"] == pytest.approx(np.mean(tbbes) / np.mean(SLOW))
    assert row["ci"][0] <= row["navbench"] <= row["ci"][1]
    assert row["n"] == [10, 10] and row["thesis"] == 0.73
    json.dumps(row, allow_nan=False)


def test_band_finish_and_missing_data_verdicts():
    table = _tasks({"vg": SLOW, "tbb": [1.1 * t for t in SLOW]}, unfinished=3)
    band = _claim("band", "tbb", (0.74, 1.43))
    finish = Claim(
        "done",
        "every TBB task finishes",
        "4.4",
        "all_finish",
        "outcome",
        "tbb",
        "tbb",
        ("simple_scene1",),
        1.0,
        effect="finished",
    )
    rows = claims.evaluate([band, finish, _claim()], table)
    assert [r["verdict"] for r in rows] == [REPRODUCED, NOT_REPRODUCED, NO_DATA]
    assert rows[1]["detail"] == "7 of 10 tasks finished"
    assert claims.summary(rows) == {REPRODUCED: 1, NOT_REPRODUCED: 1, REVERSED: 0, NO_DATA: 1}


def test_the_data_file_holds_every_cell_of_the_thesis_tables():
    d = thesis.data()
    assert len(d["scenarios"]) == 7
    for key in d["scenarios"]:
        assert set(d["table2"][key]) == {"vg", "tbb", "tbbes"}
        assert set(d["table3"][key]) == {"tbb", "tbbes"}
    # spot checks against the thesis's printed tables (mission.md)
    assert d["table2"]["redirected_scene2"]["vg"]["avg_speed_mps"] == [0.735, 0.19]
    assert d["table3"]["marking"]["tbbes"]["rmse_time_s"] == [0.04, 0.03]
    assert d["table4"]["tbbes"]["mean_collision_speed_mps"] is None
    # Table 1 of the tables is read from the same file
    assert tables.TABLE1["number_of_changes"][1:] == (24, 28)


def test_the_claims_cover_the_issue_and_tables_3_and_4():
    ids = {c.id for c in thesis.claims_from(thesis.data())}
    for wanted in (
        "time.tbbes<vg[mean]",
        "speed.tbbes>vg[mean]",
        "time.tbb~vg[simple_scene1]",
        "dispersion.tbb>tbbes[mean]",
        "dispersion.vg<tbbes[marking]",
        "finished.tbb[marking]",
        "rmse_position_m.tbbes>tbb[mean]",
        "rmse_time_s.tbbes>tbb[mean]",
        "collisions.tbbes<vg",
        "invasions.tbb<vg",
        "invasion_depth.tbbes<vg",
    ):
        assert wanted in ids, wanted
    # the thesis's own ratios: TBBES/VG time in simple scene 1 is 1.09 / 1.49
    by_id = {c.id: c for c in thesis.claims_from(thesis.data())}
    assert by_id["time.tbbes<vg[simple_scene1]"].thesis == pytest.approx(1.09 / 1.49)
    assert by_id["collisions.tbbes<vg"].thesis == pytest.approx(-3 / 700)
    time_claim = by_id["rmse_time_s.tbbes>tbb[mean]"]
    assert time_claim.metric == "rmse_time_drift_s"


def test_cells_put_navbench_beside_the_thesis_with_the_ratio():
    table = _tasks({"vg": SLOW, "tbb": SLOW, "tbbes": FAST})
    for column in ("dispersion", "avg_speed_mps", "rmse_position_m", "rmse_time_drift_s"):
        table[column] = 1.0
    for column in ("collisions", "invasions"):
        table[column] = 0
    table["crash_speeds"] = [[] for _ in range(len(table))]
    table["invasion_depths"] = [[] for _ in range(len(table))]
    comparison = thesis_report.compare(table)
    t2 = comparison.cells["table2"].set_index(["scenario", "strategy", "metric"])
    cell = t2.loc[("simple_scene1", "tbbes", "total_time_s")]
    assert cell["thesis_mean"] == 1.09 and cell["navbench_n"] == 10
    assert cell["ratio"] == pytest.approx(np.mean(FAST) / 1.09)
    assert np.isnan(t2.loc[("marking", "vg", "total_time_s")]["navbench_mean"])
    t3 = comparison.cells["table3"]
    assert set(t3["navbench_column"]) == {"rmse_position_m", "rmse_time_drift_s"}
    text = thesis_report.markdown(comparison)
    assert "time column: `rmse_time_drift_s`" in text and "## Verdicts" in text
    lines = thesis_report.to_json(comparison).splitlines()
    assert len(lines) == len(comparison.verdicts)
    assert all("verdict" in json.loads(line) for line in lines)
