"""The sweep's grid, run plan and outputs (experiments/sweep.py, analysis/sweep_report.py),
on hand-made values. The end-to-end sweep on a real bus is test/integration/test_sweep.py
(this file has another name: pytest collects both folders in one session)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from navbench.analysis import sweep_report
from navbench.experiments import sweep
from navbench.experiments.spec import SpecError

DELAY = sweep.Axis("sim.actuation_delay_s", "sim", "world.actuation_delay_s", ("0", "0.1"))
PREDICTOR = sweep.Axis("tbbes.delay_s", "tbbes", "delay_s", ("0.05", "0.15"))
LOOKAHEAD = sweep.Axis("tbb.command_lookahead_cycles", "tbb", "command_lookahead_cycles", ("1",))


def test_the_grid_is_every_combination_and_a_tied_key_moves_with_the_first():
    grid = sweep.Sweep([DELAY, LOOKAHEAD])
    assert grid.points() == [
        {"sim.actuation_delay_s": "0", "tbb.command_lookahead_cycles": "1"},
        {"sim.actuation_delay_s": "0.1", "tbb.command_lookahead_cycles": "1"},
    ]
    tied = sweep.Sweep([DELAY], [PREDICTOR])
    assert tied.points() == [
        {"sim.actuation_delay_s": "0", "tbbes.delay_s": "0.05"},
        {"sim.actuation_delay_s": "0.1", "tbbes.delay_s": "0.15"},
    ]
    assert tied.keys == ["sim.actuation_delay_s", "tbbes.delay_s"]


def test_a_strategy_runs_once_per_setting_of_what_reaches_it(tmp_path):
    grid = sweep.Sweep([PREDICTOR])
    planned = sweep.plan(grid, [Path("a.yaml")], ["vg", "tbbes"], [1, 2], tmp_path)
    keys = sorted(spec.key() for spec in planned.specs)
    assert keys == [
        "a/tbbes@tbbes.delay_s=0.05/seed1",
        "a/tbbes@tbbes.delay_s=0.05/seed2",
        "a/tbbes@tbbes.delay_s=0.15/seed1",
        "a/tbbes@tbbes.delay_s=0.15/seed2",
        "a/vg/seed1",
        "a/vg/seed2",
    ]
    # VG's one run per seed serves both settings
    assert planned.runs[(0, "vg", "a", 1)] == planned.runs[(1, "vg", "a", 1)] == "a/vg/seed1"
    tbbes = next(s for s in planned.specs if s.key() == "a/tbbes@tbbes.delay_s=0.15/seed2")
    assert tbbes.planner_set == ("delay_s=0.15",) and tbbes.sim_set == ()
    assert tbbes.out_dir == tmp_path / "a" / "tbbes@tbbes.delay_s=0.15" / "seed2"


def test_a_simulator_key_reaches_every_strategy(tmp_path):
    planned = sweep.plan(sweep.Sweep([DELAY]), [Path("a.yaml")], ["vg", "tbb"], [1], tmp_path)
    assert len(planned.specs) == 4
    assert {s.sim_set for s in planned.specs} == {
        ("world.actuation_delay_s=0",),
        ("world.actuation_delay_s=0.1",),
    }
    assert all(s.planner_set == () for s in planned.specs)


@pytest.mark.parametrize(
    "item, message",
    [
        ("tbbes.delay_s", "not KEY=V1,V2"),
        ("tbbes.delay_s=0.1,,0.2", "no empty value"),
        ("tbbes.delay_s=0.1,0.1", "given twice"),
    ],
)
def test_malformed_items_are_refused(item, message):
    with pytest.raises(SpecError, match=message):
        sweep.parse_items([item])


def test_a_value_of_the_wrong_type_is_refused():
    with pytest.raises(SpecError, match="'fast' is not a number"):
        sweep._check_value(sweep.Axis("tbbes.delay_s", "tbbes", "delay_s", ("fast",)), 0.082)
    with pytest.raises(SpecError, match="'1' is not true or false"):
        sweep._check_value(sweep.Axis("tbb.delay_margin", "tbb", "delay_margin", ("1",)), True)


def test_a_key_is_found_by_its_unique_leaf_name_or_refused():
    known = {"world.actuation_delay_s": 0.03, "vision.latency_s": 0.035, "a.x": 1, "b.x": 2}
    assert sweep._node_key("sim.actuation_delay_s", "actuation_delay_s", known) == (
        "world.actuation_delay_s"
    )
    assert sweep._node_key("sim.vision.latency_s", "vision.latency_s", known) == (
        "vision.latency_s"
    )
    with pytest.raises(SpecError, match="ambiguous, say which: a.x, b.x"):
        sweep._node_key("sim.x", "x", known)
    with pytest.raises(SpecError, match="no such parameter"):
        sweep._node_key("sim.delay", "delay", known)


def test_a_tasks_cut_keeps_the_first_tasks_of_each_robot(tmp_path):
    source = tmp_path / "s.yaml"
    source.write_text(
        "name: s\nmeasured:\n  - robot: blue 0\n    tasks:\n"
        + "".join(f"      - {{start: [{i}, 0], target: [{i + 1}, 0]}}\n" for i in range(5))
    )
    (cut,) = sweep.cut_scenarios([source], 2, tmp_path / "out")
    import yaml

    tasks = yaml.safe_load(cut.read_text())["measured"][0]["tasks"]
    assert [t["target"] for t in tasks] == [[1, 0], [2, 0]]
    assert sweep.cut_scenarios([source], None, tmp_path) == [source]
    with pytest.raises(SpecError, match="at least 1"):
        sweep.cut_scenarios([source], 0, tmp_path)


def _tasks(times: dict) -> pd.DataFrame:
    """Analysis rows: times[run key] = the total times of its tasks 0, 1, ..."""
    rows = []
    for run, values in times.items():
        scenario = run.split("/")[0]
        strategy = run.split("/")[1].partition("@")[0]
        for task, time in enumerate(values):
            rows.append(
                dict(
                    run=run,
                    scenario=scenario,
                    strategy=strategy,
                    task_id=task,
                    team=0,
                    robot_id=0,
                    counted=True,
                    total_time_s=time,
                    telemetry_rows=[1, 2],
                )
            )
    return pd.DataFrame(rows)


def test_tidy_rows_and_the_paired_ratio_to_vg_by_hand(tmp_path):
    planned = sweep.plan(sweep.Sweep([PREDICTOR]), [Path("a.yaml")], ["vg", "tbbes"], [1], tmp_path)
    tasks = _tasks(
        {
            "a/vg/seed1": [1.0, 3.0],
            "a/tbbes@tbbes.delay_s=0.05/seed1": [2.0, 4.0],
            "a/tbbes@tbbes.delay_s=0.15/seed1": [1.0, 1.0],
        }
    )
    rows = sweep_report.tidy(planned, tasks)
    assert list(rows.columns[:3]) == ["tbbes.delay_s", "variant", "seed"]
    assert "telemetry_rows" not in rows
    # VG's two tasks appear once per setting; each TBBES run under its own
    assert len(rows) == 8
    assert sorted(rows[rows["strategy"] == "vg"]["tbbes.delay_s"]) == [0.05, 0.05, 0.15, 0.15]
    table = sweep_report.summary(rows, ["tbbes.delay_s"])
    cell = table[(table["scenario"] == "a") & (table["strategy"] == "tbbes")]
    # (2 + 4) / (1 + 3) = 1.5 and (1 + 1) / (1 + 3) = 0.5
    assert cell["ratio_to_vg"].tolist() == [1.5, 0.5]
    assert cell["time_mean_s"].tolist() == [3.0, 1.0]
    low, high = cell.iloc[0][["ratio_ci_low", "ratio_ci_high"]]
    assert 1.0 <= low <= 1.5 <= high <= 2.0  # every resample lies within 1..2 by hand
    assert set(table["scenario"]) == {"a", "all"}
    vg = table[table["strategy"] == "vg"]
    assert vg["ratio_to_vg"].isna().all() and vg["n"].tolist() == [2, 2, 2, 2]
    # a task that is not counted (a timeout) is among the tasks but not in the means
    rows.loc[(rows["strategy"] == "tbbes") & (rows["task_id"] == 1), "counted"] = False
    cell = sweep_report.summary(rows, ["tbbes.delay_s"]).query("strategy == 'tbbes'")
    assert cell["n_tasks"].tolist() == [2, 2, 2, 2] and cell["n"].tolist() == [1, 1, 1, 1]
    assert cell["time_mean_s"].tolist()[:2] == [2.0, 1.0]


def test_the_figures_are_written(tmp_path):
    planned = sweep.plan(sweep.Sweep([DELAY]), [Path("a.yaml")], ["vg", "tbb"], [1], tmp_path)
    tasks = _tasks(
        {
            "a/vg@sim.actuation_delay_s=0/seed1": [1.0, 2.0],
            "a/vg@sim.actuation_delay_s=0.1/seed1": [1.5, 2.5],
            "a/tbb@sim.actuation_delay_s=0/seed1": [2.0, 3.0],
            "a/tbb@sim.actuation_delay_s=0.1/seed1": [np.nan, 4.0],
        }
    )
    table = sweep_report.summary(sweep_report.tidy(planned, tasks), ["sim.actuation_delay_s"])
    for what in ("time", "ratio"):
        path = sweep_report.figure(table, ["sim.actuation_delay_s"], what, tmp_path / f"{what}.png")
        assert path.stat().st_size > 0 and path.with_suffix(".svg").stat().st_size > 0


def test_the_pooled_ratio_pairs_each_task_with_vg_in_its_own_scenario(tmp_path):
    planned = sweep.plan(
        sweep.Sweep([LOOKAHEAD]), [Path("a.yaml"), Path("b.yaml")], ["vg", "tbb"], [1], tmp_path
    )
    tasks = _tasks(
        {
            "a/vg/seed1": [1.0],
            "b/vg/seed1": [3.0],
            "a/tbb@tbb.command_lookahead_cycles=1/seed1": [2.0],
            "b/tbb@tbb.command_lookahead_cycles=1/seed1": [9.0],
        }
    )
    table = sweep_report.summary(sweep_report.tidy(planned, tasks), [LOOKAHEAD.key])
    tbb = table[table["strategy"] == "tbb"].set_index("scenario")
    # task 0 of a with task 0 of a, of b with b: (2 + 9) / (1 + 3), two pairs, not four
    assert tbb.loc["all", "n_paired"] == 2 and tbb.loc["all", "ratio_to_vg"] == 11 / 4
    assert tbb.loc["a", "ratio_to_vg"] == 2.0 and tbb.loc["b", "ratio_to_vg"] == 3.0
    # any strategy may be the baseline: VG over TBB, the same pairs
    other = sweep_report.summary(sweep_report.tidy(planned, tasks), [LOOKAHEAD.key], "tbb")
    vg = other[(other["strategy"] == "vg") & (other["scenario"] == "all")]
    assert vg["ratio_to_tbb"].tolist() == [4 / 11]
