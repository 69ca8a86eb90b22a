"""CLI smoke tests for the analysis commands (cli/analysis.py) and `bench analysis`, the
lower bound's one-process batching, and the clear one-line errors of cli.main."""

from __future__ import annotations

import json
import stat
import sys
import warnings

import numpy as np
import pytest
from navbench.analysis import discover, lower_bound, synthetic
from navbench.cli.main import main


@pytest.fixture
def run_dir(tmp_path):
    run = tmp_path / "runs" / "simple-vg"
    run.mkdir(parents=True)
    synthetic.write_synthetic_run(
        run / "run.lcmlog", tasks=6, strategy="vg", scenario="simple", obstacles=2, seed=3
    )
    (run / "manifest.json").write_text(
        json.dumps({"scenario": "simple-s1", "strategy": "VG", "seed": 3})
    )
    other = tmp_path / "runs" / "simple-tbbes"
    other.mkdir()
    synthetic.write_synthetic_run(
        other / "run.lcmlog", tasks=6, strategy="tbbes", seed=4, obstacles=2, wobble_m=0.03
    )
    (other / "manifest.json").write_text(json.dumps({"scenario": "simple-s1", "strategy": "TBBES"}))
    return tmp_path / "runs"


@pytest.fixture
def fake_traj(tmp_path, monkeypatch):
    """A stand-in navbench-traj: duration = straight distance / 2 m/s; counts its starts."""
    build = tmp_path / "build"
    (build / "bin").mkdir(parents=True)
    tool = build / "bin" / "navbench-traj"
    calls = tmp_path / "calls.txt"
    tool.write_text(f"""#!{sys.executable}
import json, math, sys
open({str(calls)!r}, "a").write("call\\n")
for line in sys.stdin:
    q = json.loads(line)
    (x0, y0), (x1, y1) = q["start"]["p"], q["target"]["p"]
    print(json.dumps({{"duration": math.hypot(x1 - x0, y1 - y0) / 2.0, "samples": []}}))
""")
    tool.chmod(tool.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("NAVBENCH_BUILD_DIR", str(build))
    return tool, calls


def test_tables_prints_markdown_and_writes_every_format(run_dir, tmp_path, capsys, fake_traj):
    out = tmp_path / "tables"
    assert main(["tables", str(run_dir), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "## Table 2: performance" in text and "| simple-s1 | VG | 6 |" in text
    assert "12 measured tasks in 2 runs: 12 counted" in text
    names = sorted(p.name for p in out.iterdir())
    for table in ("table1", "table2", "table3", "table4", "planning", "plan_status"):
        assert {f"{table}.csv", f"{table}.md", f"{table}.tex"} <= set(names)
    assert "tasks.csv" in names
    # one navbench-traj process for all 12 tasks of both runs
    assert fake_traj[1].read_text() == "call\n"


def test_tables_json_is_one_object(run_dir, tmp_path, capsys, fake_traj):
    assert (
        main(
            [
                "tables",
                str(run_dir / "simple-vg"),
                str(run_dir / "simple-tbbes"),
                "--json",
                "--out",
                str(tmp_path / "t"),
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {
        "table1",
        "table2",
        "table3",
        "table4",
        "planning",
        "plan_status",
        "planner_faults",
        "accounting",
    }
    rows = {r["strategy"]: r for r in out["table2"]}
    assert rows["VG"]["time_over_bound_mean"] > 1.0  # the fake bound is a 2 m/s straight line
    assert rows["TBBES"]["dispersion_p"] is not None
    assert out["accounting"]["tasks"] == 12


def test_compare_thesis_prints_one_json_object_per_claim(tmp_path, capsys, fake_traj):
    runs = tmp_path / "thesis-runs"
    for strategy, seed in (("vg", 3), ("tbbes", 4)):
        run = runs / strategy
        run.mkdir(parents=True)
        synthetic.write_synthetic_run(
            run / "run.lcmlog", tasks=6, strategy=strategy, seed=seed, obstacles=2
        )
        manifest = {"scenario": "demo_simple_scene1", "strategy": strategy}
        (run / "manifest.json").write_text(json.dumps(manifest))
    out = tmp_path / "compared"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["compare-thesis", str(runs), "--json", "--out", str(out)]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    by_id = {r["claim"]: r for r in rows}
    measured = by_id["time.tbbes<vg[simple_scene1]"]
    assert measured["verdict"] in ("reproduced", "not reproduced", "reversed")
    assert measured["thesis"] == pytest.approx(1.09 / 1.49) and measured["n"] == [6, 6]
    # TBB ran nowhere, and the mean over scenarios needs them all
    assert by_id["time.tbb~vg[simple_scene1]"]["verdict"] == "no data"
    assert by_id["time.tbbes<vg[mean]"]["verdict"] == "no data"
    for name in ("verdicts.jsonl", "comparison.md", "thesis_table2.csv", "forest.png"):
        assert (out / name).stat().st_size > 0, name


def test_lower_bound_is_nan_with_a_warning_without_the_tool(tmp_path):
    queries = [{"start": {"p": [0, 0], "v": [0, 0]}, "target": {"p": [1, 0], "v": [0, 0]}}]
    with pytest.warns(UserWarning, match="navbench-traj not found"):
        out = lower_bound.lower_bounds(queries, tmp_path / "missing")
    assert np.isnan(out).all()


def test_lower_bounds_come_from_one_process_in_order(fake_traj):
    tool, calls = fake_traj
    queries = [
        {"start": {"p": [0, 0], "v": [0, 0]}, "target": {"p": [d, 0], "v": [0, 0]}}
        for d in (1.0, 4.0, 2.0)
    ]
    assert lower_bound.lower_bounds(queries, tool).tolist() == [0.5, 2.0, 1.0]
    assert calls.read_text() == "call\n"


def test_plot_writes_png_and_svg_with_predictable_names(run_dir, tmp_path, capsys):
    out = tmp_path / "plots"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["plot", str(run_dir), "--out", str(out), "--task", "0"]) == 0
    names = {p.name for p in out.iterdir()}
    for stem in (
        "distribution_total_time",
        "distribution_avg_speed",
        "distribution_dispersion",
        "planning_time",
        "trajectory_simple-tbbes_task0",
        "heatmap_simple-tbbes_task0",
        "settle_split",
        "settle_vg",
    ):
        assert {f"{stem}.png", f"{stem}.svg"} <= names
    assert (out / "planning_time.png").stat().st_size > 1000
    # without --task the figure shows one chosen task, named by run and task id
    default = tmp_path / "default"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["plot", str(run_dir), "--out", str(default)]) == 0
    chosen = sorted(p.name for p in default.iterdir() if p.name.startswith("trajectory_"))
    assert len(chosen) == 2 and chosen[0].startswith("trajectory_simple-")


def test_bench_analysis_json(capsys):
    assert main(["bench", "analysis", "--json", "--tasks", "6", "--repetitions", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["tasks"] == 6 and out["events_per_s"] > 0 and out["mb_per_s"] > 0


def test_errors_are_one_clear_line_and_a_nonzero_exit(tmp_path, capsys):
    assert main(["tables", str(tmp_path / "nothing"), "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err.strip()
    assert err == f"navbench: error: {tmp_path / 'nothing'}: no such run directory or log"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["tables", str(empty), "--out", str(tmp_path)]) == 1
    assert "holds no run directory" in capsys.readouterr().err
    with synthetic.LogWriter(tmp_path / "notasks.lcmlog") as log:
        log.write(0, "SIM_TRUTH", synthetic.truth_msg(0, [(0, 0, 0.0, 0.0, 0.0, 0.0)]))
    assert main(["tables", str(tmp_path / "notasks.lcmlog"), "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no measured navigation task" in err[0]
    assert main(["bench", "nothing"]) == 1
    assert "unknown benchmark" in capsys.readouterr().err


def test_random_bytes_are_not_an_lcm_log_named_by_the_file(tmp_path, capsys):
    run = tmp_path / "r"
    run.mkdir()
    log = run / "run.lcmlog"
    log.write_bytes(np.random.default_rng(17).bytes(4096))
    assert main(["tables", str(run), "--out", str(tmp_path / "t")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"navbench: error: not an LCM log: {log}"]
    # the first event's sync word, then garbage
    log.write_bytes(bytes.fromhex("eda1da01") + np.random.default_rng(18).bytes(4096))
    assert main(["tables", str(run), "--out", str(tmp_path / "t")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"navbench: error: not an LCM log: {log} (")


def test_discover_accepts_run_dirs_logs_and_folders(run_dir):
    found = discover.discover([str(run_dir)])
    assert [r.name for r in found] == ["simple-tbbes", "simple-vg"]
    assert found[1].manifest["strategy"] == "VG"
    single = discover.discover([str(run_dir / "simple-vg" / "run.lcmlog")])
    assert single[0].manifest["strategy"] == "VG"
