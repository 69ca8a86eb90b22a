"""`navbench sweep` end to end (issue 14 §3): a tiny two-axis sweep on real buses (each run
on its own, made by the matrix engine), its runs, the --set items each process was given,
the tidy CSV's columns, the figures, and skip-finished on a second call. Bad keys and
values fail before any process starts. Nothing here asserts a wall-clock time."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
import pytest
from navbench import paths
from navbench.experiments import prepare, sweep
from navbench.experiments.manifest import MANIFEST
from navbench.experiments.spec import SpecError

ROOT = paths.repo_root()
TINY = ROOT / "scenarios" / "e2e" / "three_tasks.yaml"


def _sweep(out, *extra):
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "navbench",
            "sweep",
            "--scenarios",
            str(TINY),
            "--strategies",
            "vg,tbbes",
            "--set",
            "sim.actuation_delay_s=0,0.06",
            "--set",
            "tbbes.delay_s=0.05,0.1",
            "--tasks",
            "1",
            "--jobs",
            "2",
            "--out",
            str(out),
            "--quiet",
            *extra,
        ],
        capture_output=True,
        text=True,
        check=False,
        timeout=900,
    )


def test_a_two_axis_sweep_runs_each_setting_once_and_writes_its_csv_and_figures(
    private_bus, tmp_path
):
    out = tmp_path / "sweep"
    done = _sweep(out)
    assert done.returncode == 0, done.stderr
    # VG: one run per actuation delay; TBBES: one per (delay, delay_s)
    assert "4 settings of sim.actuation_delay_s, tbbes.delay_s" in done.stderr
    assert "= 6 distinct runs" in done.stderr
    run = out / "runs" / "three_tasks" / "tbbes@sim.actuation_delay_s=0.06,tbbes.delay_s=0.1"
    record = json.loads((run / "seed1" / MANIFEST).read_text())
    assert record["status"] == "ok"
    assert record["sim_set"] == ["world.actuation_delay_s=0.06"]
    assert record["planner_set"] == ["delay_s=0.1"]
    sim_argv = record["argv"]["sim"]
    assert sim_argv[sim_argv.index("--set") + 1] == "world.actuation_delay_s=0.06"
    planner = record["argv"]["planner-blue"]
    assert planner[planner.index("--set") + 1] == "delay_s=0.1"

    rows = pd.read_csv(out / "sweep.csv")
    assert list(rows.columns[:4]) == ["sim.actuation_delay_s", "tbbes.delay_s", "variant", "seed"]
    assert {"strategy", "task_id", "counted", "total_time_s", "time_over_bound"} <= set(rows)
    # one task per run (--tasks 1), one row per (setting, strategy): VG's run is shared
    assert len(rows) == 8
    vg = rows[rows["strategy"] == "vg"]
    assert vg.groupby("sim.actuation_delay_s")["run"].nunique().tolist() == [1, 1]
    assert sorted(vg["tbbes.delay_s"]) == [0.05, 0.05, 0.1, 0.1]
    summary = pd.read_csv(out / "sweep_summary.csv")
    assert {"time_mean_s", "time_ci_low_s", "ratio_to_vg", "ratio_ci_high"} <= set(summary)
    for name in ("time_vs_sim_actuation_delay_s", "ratio_vs_sim_actuation_delay_s"):
        for suffix in (".png", ".svg"):
            assert (out / "figures" / f"{name}{suffix}").stat().st_size > 0

    again = _sweep(out)
    assert again.returncode == 0, again.stderr
    assert "6 ok (6 already finished, skipped), 0 failed" in again.stderr
    # another cut of the scenario is another scenario: the finished runs are not reused
    other = _sweep(out, "--tasks", "2")
    assert other.returncode == 1
    assert "holds a finished run of another version of three_tasks.yaml" in other.stderr


@pytest.mark.parametrize(
    "sets, ties, message",
    [
        (["sim.actuation_delay=0.1"], [], "no such parameter"),
        (["tbbes.delay=0.1"], [], "no such parameter"),
        (["ompl.foo=1"], [], "'ompl' is not in --strategies"),
        (["planner.foo=1"], [], "'planner' is unknown"),
        (["sim.actuation_delay_s=-0.1"], [], "must be >= 0"),
        (["tbb.command_lookahead_cycles=-1"], [], "must be >= 0"),
        (["tbbes.delay_s=0,2"], [], "must be in"),
        (["tbb.command_lookahead_cycles=many"], [], "'many' is not a number"),
        (["sim.actuation_delay_s=0,0.1"], ["tbbes.delay_s=0.05"], "one value per value"),
        (["sim.a=1", "sim.b=2", "sim.c=3"], [], "one or two --set"),
    ],
)
def test_bad_keys_and_values_fail_before_any_process_starts(sets, ties, message):
    with pytest.raises(SpecError, match=message):
        sweep.resolve(sets, ties, ["vg", "tbb", "tbbes"], prepare.known_strategies())


def test_keys_resolve_to_the_nodes_own_names():
    grid = sweep.resolve(
        ["sim.actuation_delay_s=0,0.1", "tbb.command_lookahead_cycles=1,6"],
        ["sim.vision.latency_s=0.02,0.05"],
        ["vg", "tbb"],
        prepare.known_strategies(),
    )
    assert [(a.target, a.node_key) for a in (*grid.axes, *grid.tied)] == [
        ("sim", "world.actuation_delay_s"),
        ("tbb", "command_lookahead_cycles"),
        ("sim", "vision.latency_s"),
    ]
