"""Plan status counts (plan_status.py): per strategy over every cycle, per task over its
cycles, in the tables and in tasks.csv; hand-computed."""

from __future__ import annotations

import csv
import io
import json
import warnings

import numpy as np
import pandas as pd
from logscript import E, S
from navbench.analysis import discover, pipeline, plan_status, table_formats, tables

OK, NO_PATH, START_BLOCKED, GOAL_MOVED, TIMED_OUT = (
    S.PLAN_OK,
    S.PLAN_NO_PATH,
    S.PLAN_START_BLOCKED,
    S.PLAN_GOAL_MOVED,
    S.PLAN_TIMED_OUT,
)


def test_counts_name_every_status_zeros_included():
    assert plan_status.counts([OK, OK, NO_PATH, TIMED_OUT, -1]) == {
        "ok": 2,
        "no_path": 1,
        "start_blocked": 0,
        "goal_moved": 0,
        "timed_out": 1,
        "unrecorded": 1,
    }
    assert plan_status.counts([]) == dict.fromkeys(plan_status.NAMES, 0)


def test_task_counts_use_each_tasks_own_cycles():
    telemetry = pd.DataFrame({"plan_status": [OK, NO_PATH, OK, GOAL_MOVED, TIMED_OUT, OK]})
    tasks = pd.DataFrame(
        {"task_id": [0, 1], "telemetry_rows": [np.array([0, 1, 2]), np.array([3, 4])]}
    )
    out = plan_status.with_task_counts(tasks, telemetry)
    assert out["plan_ok"].tolist() == [2, 0]
    assert out["plan_no_path"].tolist() == [1, 0]
    assert out["plan_goal_moved"].tolist() == [0, 1]
    assert out["plan_timed_out"].tolist() == [0, 1]
    assert out["plan_start_blocked"].tolist() == [0, 0]
    assert "plan_ok" not in tasks  # a new table, the input is left alone


def test_table_per_strategy_in_the_tables_order():
    table = tables.plan_status_table(
        {"tbbes": np.array([OK, START_BLOCKED]), "vg": np.array([OK, OK, NO_PATH])}
    )
    assert table["strategy"].tolist() == ["vg", "tbbes"]
    assert table.columns.tolist() == [
        "strategy",
        "cycles",
        "ok",
        "no_path",
        "start_blocked",
        "goal_moved",
        "timed_out",
        "unrecorded",
    ]
    assert table.iloc[0][["cycles", "ok", "no_path"]].tolist() == [3, 2, 1]
    assert table.iloc[1][["cycles", "ok", "start_blocked"]].tolist() == [2, 1, 1]


def _task(script, task_id, t0_us, statuses):
    """A task of robot blue 0 with one telemetry cycle per status, 0.1 s apart."""
    end_us = t0_us + (len(statuses) - 1) * 100_000
    script.event(t0_us, task_id, E.EVENT_START, (0.0, 0.0), (1.0, 0.0), scenario="hand")
    for k, status in enumerate(statuses):
        u = t0_us + k * 100_000
        script.truth(u, [(0, 0, 0.1 * k, 0.0, 1.0, 0.0)])
        script.telemetry(
            u,
            task_id,
            S.STATE_START if k == 0 else S.STATE_PATH_EXECUTION,
            [(0.0, 0.1 * k, 0.0, 1.0, 0.0), (1.0, 1.0, 0.0, 0.0, 0.0)],
            plan_status=status,
        )
    script.event(end_us, task_id, E.EVENT_FINISH, (1.0, 0.0), scenario="hand")


def test_a_run_counts_every_cycle_per_strategy_and_each_tasks_in_tasks_csv(script, tmp_path):
    _task(script, 0, 0, [OK, OK, NO_PATH, TIMED_OUT])
    _task(script, 1, 1_000_000, [START_BLOCKED, GOAL_MOVED, OK])
    # an idle cycle (no task): counted for the strategy, in no task
    script.telemetry(2_000_000, -1, S.STATE_IDLE, [], plan_status=NO_PATH)
    log = script.write(tmp_path / "a.lcmlog")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # no navbench-traj: the lower bound is NaN
        analysis = pipeline.measure(discover.discover([str(log)]))
    table = tables.build_all(
        analysis.tasks, analysis.planning_us, plan_status=analysis.plan_status
    )["plan_status"]
    assert table.to_dict(orient="records") == [
        {
            "strategy": "tbb",
            "cycles": 8,
            "ok": 3,
            "no_path": 2,
            "start_blocked": 1,
            "goal_moved": 1,
            "timed_out": 1,
            "unrecorded": 0,
        }
    ]
    rows = list(csv.DictReader(io.StringIO(table_formats.task_csv(analysis.tasks))))
    # the counts are the last columns, after every column tasks.csv had before them
    assert list(rows[0])[-6:] == list(plan_status.TASK_COLUMNS)
    assert [
        (
            r["plan_ok"],
            r["plan_no_path"],
            r["plan_start_blocked"],
            r["plan_goal_moved"],
            r["plan_timed_out"],
            r["plan_unrecorded"],
        )
        for r in rows
    ] == [("2", "1", "0", "0", "1", "0"), ("1", "0", "1", "1", "0", "0")]
    assert [int(r["n_cycles"]) for r in rows] == [4, 3]


def test_the_plan_status_table_is_written_with_the_others(script, tmp_path):
    _task(script, 0, 0, [OK, NO_PATH])
    run = tmp_path / "run"
    run.mkdir()
    script.write(run / "run.lcmlog")
    (run / "manifest.json").write_text(json.dumps({"strategy": "vg", "scenario": "hand"}))
    from navbench.analysis import report

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        built = report.build([run], tmp_path / "out", jobs=1, progress=False, figures=False)
    for suffix in ("csv", "md", "tex"):
        assert (tmp_path / "out" / f"plan_status.{suffix}").is_file()
    assert "| vg | 2 | 1 | 1 | 0 | 0 | 0 | 0 |" in (tmp_path / "out" / "plan_status.md").read_text()
    assert json.loads(table_formats.to_json(built.tables))["plan_status"][0]["no_path"] == 1
