"""A log replayed by lcm-logplayer and re-recorded by navbench-record gives the same tables:
the analysis keys everything by sim time, never by receive time."""

from __future__ import annotations

import json
import warnings

from navbench import paths
from navbench.analysis import discover, pipeline, synthetic, table_formats, tables
from navbench.experiments import processes, session


def tables_json(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # no navbench-traj needed: both bounds are NaN
        analysis = pipeline.measure(discover.discover([str(path)]), tool=None)
    built = tables.build_all(analysis.tasks, analysis.planning_us, plan_status=analysis.plan_status)
    return json.loads(table_formats.to_json(built)), analysis


def test_replayed_and_rerecorded_log_gives_the_same_tables(private_bus, tmp_path, monkeypatch):
    monkeypatch.setenv("LCM_DEFAULT_URL", private_bus)
    original = tmp_path / "original.lcmlog"
    synthetic.write_synthetic_run(
        original,
        tasks=4,
        strategy="tbbes",
        scenario="replay",
        obstacles=3,
        samples_per_plan=20,
        seed=9,
    )
    recorded = tmp_path / "recorded.lcmlog"
    with processes.ProcessGroup(tmp_path / "procs", lcm_url=private_bus) as group:
        session.wait_for_recorder(
            recorded, group.start(session.RECORDER, session.recorder_argv(recorded, lockstep=False))
        )
        group.start(
            "player",
            [
                str(paths.lcm_bin_dir() / "lcm-logplayer"),
                "--speed",
                "2",
                "--lcm-url",
                private_bus,
                str(original),
            ],
        )
        assert group.wait("player", 120.0, watch=[session.RECORDER]) == 0
        # everything the player sent is in the recorder's socket: it takes it in on stop
        session.stop_recorder_last(group)
    want, first = tables_json(original)
    got, second = tables_json(recorded)
    assert second.events == first.events
    assert len(second.tasks) == 4
    assert got == want
