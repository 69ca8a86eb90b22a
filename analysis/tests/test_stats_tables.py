"""Statistics (CI coverage, test p-values) and the tables' shape and formats."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from navbench.analysis import stats, table_formats, tables


def test_bootstrap_ci_covers_the_true_mean_about_95_percent_of_the_time():
    rng = np.random.default_rng(11)
    hits = 0
    trials = 300
    for k in range(trials):
        sample = rng.gamma(2.0, 1.5, size=60)  # true mean 3.0, skewed like task times
        low, high = stats.bootstrap_ci(sample, resamples=1000, seed=k)
        hits += low <= 3.0 <= high
    # percentile bootstrap slightly under-covers at n = 60; a broken CI lands far outside
    assert 0.88 <= hits / trials <= 0.99


def test_bootstrap_is_seeded_and_brackets_the_mean():
    x = np.arange(20, dtype=float)
    a = stats.bootstrap_ci(x, seed=3)
    assert a == stats.bootstrap_ci(x, seed=3)
    assert a[0] < x.mean() < a[1]
    assert stats.bootstrap_ci(np.array([1.0])) != stats.bootstrap_ci(np.array([1.0]))  # nan


def test_mann_whitney_exact_small_case_and_a_known_shift():
    # U = 0 with 3 + 3 values: exact two-sided p = 2 / C(6, 3) = 0.1
    assert stats.mann_whitney_p([1, 2, 3], [4, 5, 6]) == pytest.approx(0.1)
    rng = np.random.default_rng(5)
    base = rng.normal(0.0, 1.0, 100)
    assert stats.mann_whitney_p(rng.normal(1.0, 1.0, 100), base) < 1e-6
    same = [
        stats.mann_whitney_p(rng.normal(0.0, 1.0, 100), rng.normal(0.0, 1.0, 100))
        for _ in range(200)
    ]
    # under no shift, p is uniform: about 5 % below 0.05
    assert 0.01 <= np.mean(np.array(same) < 0.05) <= 0.10
    assert stats.mann_whitney_p([1.0], base) is None
    assert stats.mann_whitney_p([2.0, 2.0], [2.0, 2.0]) is None


def fake_tasks():
    rows = []
    rng = np.random.default_rng(1)
    for scenario in ("simple-s1", "redirected-s1"):
        for strategy, shift in (("TBB", 0.2), ("VG", 0.0), ("TBBES", -0.3)):
            for k in range(30):
                rows.append(
                    {
                        "run": f"{scenario}-{strategy}",
                        "scenario": scenario,
                        "strategy": strategy,
                        "task_id": k,
                        "counted": k < 28,
                        "halt_cut": k == 28,
                        "outcome": "finish" if k != 29 else "timeout",
                        "dispersion": 5 + shift + rng.normal(0, 0.5),
                        "avg_speed_mps": 1 - shift,
                        "total_time_s": 1.5 + shift + 0.1 * k % 3,
                        "time_over_bound": 2.0 + shift,
                        "rmse_position_m": 0.05,
                        "rmse_time_s": 0.01,
                        "rmse_time_drift_s": 0.005,
                        "collisions": int(k == 3),
                        "crash_speeds": [1.6] if k == 3 else [],
                        "invasions": int(k % 10 == 0),
                        "invasion_depths": [0.01] if k % 10 == 0 else [],
                        "start_utime": 0,
                        "end_utime": 1_500_000,
                        "change_utimes": [],
                        "targets_x": [1.0],
                        "targets_y": [0.0],
                        "robots_x": [0.0],
                        "robots_y": [0.0],
                    }
                )
    return pd.DataFrame(rows)


def test_table2_has_the_thesis_shape_and_tests_against_vg():
    t2 = tables.table2(fake_tasks())
    assert t2[["scenario", "strategy"]].values.tolist() == [
        ["redirected-s1", "VG"],
        ["redirected-s1", "TBB"],
        ["redirected-s1", "TBBES"],
        ["simple-s1", "VG"],
        ["simple-s1", "TBB"],
        ["simple-s1", "TBBES"],
    ]
    assert t2["counted"].tolist() == [28] * 6
    assert t2["halt_cut"].tolist() == [1] * 6 and t2["not_finished"].tolist() == [1] * 6
    vg = t2[t2["strategy"] == "VG"]
    assert vg["dispersion_p"].isna().all()  # the baseline is not tested against itself
    tbbes = t2[t2["strategy"] == "TBBES"].iloc[0]
    assert tbbes["time_over_bound_mean"] == pytest.approx(1.7)
    assert tbbes["time_over_bound_std"] == pytest.approx(0.0, abs=1e-12)
    assert tbbes["dispersion_p"] < 0.05
    shown = table_formats.display("table2", t2)
    assert list(shown.columns) == [
        "test case",
        "strategy",
        "n",
        "dispersion",
        "avg speed (m/s)",
        "total time (s)",
        "time / lower bound",
    ]
    assert shown.iloc[2]["time / lower bound"].startswith("1.70 ± 0.00 [1.70, 1.70] p=")


def test_table4_sums_counts_and_averages_events():
    t4 = tables.table4(fake_tasks()).set_index("strategy")
    assert t4.loc["VG", "collisions"] == 2  # one per scenario among counted tasks
    assert t4.loc["VG", "invasions"] == 6  # k = 0, 10, 20 in each scenario
    assert t4.loc["TBB", "crash_speed_mps_mean"] == pytest.approx(1.6)
    assert t4.loc["TBB", "invasion_depth_m_mean"] == pytest.approx(0.01)


def test_cell_format_and_missing_values():
    row = pd.Series(
        {"m_mean": 8.634, "m_std": 2.3, "m_ci_low": 8.1, "m_ci_high": 9.2, "m_n": 10, "m_p": 0.0123}
    )
    assert table_formats.cell(row, "m", 2) == "8.63 ± 2.30 [8.10, 9.20] p=0.012"
    row["m_n"] = 0
    assert table_formats.cell(row, "m", 2) == "n/a"


def test_markdown_latex_csv_and_json_outputs(tmp_path):
    built = {"table2": tables.table2(fake_tasks())}
    md = table_formats.to_markdown(table_formats.display("table2", built["table2"]))
    assert md.splitlines()[0].startswith("| test case | strategy | n | dispersion")
    assert md.splitlines()[1].startswith("|---|")
    tex = table_formats.to_latex(
        table_formats.display("table2", built["table2"]), "Table 2: performance"
    )
    assert r"\begin{tabular}{lllllll}" in tex and r"$\pm$" in tex and "±" not in tex
    assert r"redirected-s1" in tex
    assert table_formats._tex("a_b & 5%") == r"a\_b \& 5\%"
    out = json.loads(table_formats.to_json(built, {"accounting": {"tasks": 1}}))
    assert out["table2"][0]["dispersion_p"] is None  # NaN becomes null
    assert out["accounting"] == {"tasks": 1}
    written = table_formats.write(built, tmp_path)
    assert sorted(p.name for p in written) == ["table2.csv", "table2.md", "table2.tex"]
    assert pd.read_csv(tmp_path / "table2.csv").shape == (6, 30)


def test_table1_pools_counted_tasks_next_to_the_thesis():
    t1 = tables.table1(fake_tasks()).set_index("parameter")
    assert t1.loc["total_time_s", "n"] == 6 * 28
    assert t1.loc["total_time_s", "mean"] == pytest.approx(1.5)
    assert t1.loc["number_of_changes", "mean"] == 0
    assert t1.loc["change_to_finish_s", "n"] == 0
    assert t1.loc["total_time_s", "thesis_mean"] == 3.95
    assert t1.loc["total_time_s", "ratio"] == pytest.approx(1.5 / 3.95)
    assert t1.loc["number_of_changes", "ratio"] == 0.0
    assert math.isnan(t1.loc["change_to_finish_s", "ratio"])  # no sample
    shown = table_formats.display("table1", t1.reset_index())
    ratio = dict(zip(t1.index, shown["ratio"]))
    assert ratio["total_time_s"] == "0.38" and ratio["change_to_finish_s"] == "n/a"
