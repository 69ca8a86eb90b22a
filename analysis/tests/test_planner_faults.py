"""Planner faults: a well-formed cycle of the run's own planner that breaks a physical bound
is kept, flagged and counted per strategy, apart from hostile input (navbench.analysis
.faults, plausible, wire, pipeline)."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest
from logscript import E, S
from navbench.analysis import faults, logs, pipeline, report, tables
from navbench.analysis.discover import Run

# the full matrix's case (issue 14): a TBB sample 5.2 s into the plan at x = 10.07 m, 2.3 m/s
OFF_FIELD = [(0.0, 0.5, 0.0, 1.0, 0.0), (5.2, 10.07, 0.0, 2.3, 0.0)]
PATH = [(0.0, 0.0, 0.0, 1.0, 0.0), (0.5, 0.5, 0.0, 1.0, 0.0)]
MANIFEST = {
    "strategy": "tbb",
    "argv": {
        "planner-blue": ["/b/navbench-planner", "--team", "blue", "--strategy", "tbb"],
        "planner-yellow": ["/b/navbench-planner", "--team", "yellow", "--strategy", "vg"],
        "sim": ["/b/navbench-sim", "--team", "blue", "--strategy", "ompl"],
    },
}


def test_the_run_planners_come_from_the_manifest():
    assert faults.own_planners(MANIFEST) == {(0, "tbb"), (1, "vg")}
    assert faults.own_planners({}) is None


def _log(script, tmp_path):
    """A task of blue 0: Start, three cycles (the middle one off the field), Finish, plus
    the same off-field cycle from a foreign strategy and one with a NaN."""
    script.event(0, 1, E.EVENT_START, robot=(0.0, 0.0), target=(1.0, 0.0))
    for k, (u, x) in enumerate([(16_667, 0.0), (33_333, 0.5), (50_000, 1.0)]):
        script.truth(u, [(0, 0, x, 0.0, 0.0, 0.0)])
        samples = OFF_FIELD if k == 1 else PATH
        script.telemetry(u, 1, S.STATE_PATH_EXECUTION, samples, goal=(1.0, 0.0), position=(x, 0))
    script.telemetry(40_000, 1, S.STATE_PATH_EXECUTION, OFF_FIELD, strategy="fuzz")
    script.telemetry(41_000, 1, S.STATE_PATH_EXECUTION, PATH, goal=(math.nan, 0.0))
    script.event(50_000, 1, E.EVENT_FINISH, robot=(1.0, 0.0), target=(1.0, 0.0))
    return script.write(tmp_path / "run.lcmlog")


def test_a_planner_fault_is_kept_flagged_and_warned_about(script, tmp_path):
    path = _log(script, tmp_path)
    with pytest.warns(UserWarning, match=r"planner fault.*\(10\.07, 0\.00\) m, 2\.30 m/s"):
        frames = logs.read_frames(path, faults.own_planners(MANIFEST))
    assert frames.skipped["planner_fault:NAV_TELEMETRY"] == 1
    # the foreign strategy's copy and the NaN row are hostile input, dropped
    assert frames.skipped["implausible:NAV_TELEMETRY"] == 2
    assert frames.telemetry["utime"].tolist() == [16_667, 33_333, 50_000]
    assert frames.telemetry["planner_fault"].tolist() == [False, True, False]
    np.testing.assert_array_equal(frames.samples[2:4], np.array(OFF_FIELD))


def test_without_the_manifest_an_out_of_bounds_cycle_stays_implausible(script, tmp_path):
    path = _log(script, tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        frames = logs.read_frames(path)
    assert frames.skipped["implausible:NAV_TELEMETRY"] == 3
    assert "planner_fault:NAV_TELEMETRY" not in frames.skipped
    assert not frames.telemetry["planner_fault"].any()


def test_the_tables_count_planner_faults_per_strategy_apart_from_hostile_input(script, tmp_path):
    path = _log(script, tmp_path)
    (tmp_path / "manifest.json").write_text(json.dumps(MANIFEST))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        analysis = pipeline.measure([Run(path, MANIFEST)])
    assert analysis.planner_fault["tbb"].tolist() == [False, True, False]
    assert analysis.hostile_dropped == {"implausible:NAV_TELEMETRY": 2}
    assert analysis.tasks["planner_faults"].tolist() == [1]
    built = tables.build_all(
        analysis.tasks, analysis.planning_us, planner_fault=analysis.planner_fault
    )
    [row] = built["planner_faults"].to_dict(orient="records")
    assert row["strategy"] == "tbb" and row["cycles"] == 3 and row["planner_faults"] == 1
    assert row["per_1000_cycles"] == pytest.approx(1000 / 3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        made = report.build([tmp_path], tmp_path / "t", jobs=1, progress=False, figures=False)
    assert made.accounting["hostile_dropped"] == {"implausible:NAV_TELEMETRY": 2}
    assert "planner_faults" in made.tables
    assert (tmp_path / "t" / "planner_faults.md").exists()
