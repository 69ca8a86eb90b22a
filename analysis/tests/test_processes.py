"""Supervised processes keep their own CPU time (the per-process profile of a run)."""

from __future__ import annotations

import sys

import pytest
from navbench.experiments import processes

# A child that spends some CPU, then prints how much it has spent by its own clock.
BUSY = "import time\nt = time.process_time()\nwhile time.process_time() - t < 0.2: pass\n" + (
    "print(time.process_time())"
)


@pytest.mark.parametrize("reap", ["poll", "wait"])
def test_a_reaped_process_has_at_least_the_cpu_it_counted_itself(tmp_path, reap):
    with processes.ProcessGroup(tmp_path) as group:
        out = open(tmp_path / "out", "w")
        proc = group.start("busy", [sys.executable, "-c", BUSY], stdout=out)
        assert proc.popen.cpu_s is None  # not reaped yet
        if reap == "wait":
            assert proc.popen.wait(timeout=60) == 0
        else:
            while proc.popen.poll() is None:
                pass
        out.close()
    own = float((tmp_path / "out").read_text())
    assert proc.popen.returncode == 0
    # the kernel's account of the whole process covers what it measured of itself
    assert proc.popen.cpu_s >= own >= 0.2


def test_the_e2e_row_divides_each_process_cpu_by_the_sim_time(tmp_path):
    from navbench.experiments import bench

    (tmp_path / "sim_summary.json").write_text('{"wall_time_s": 2.5}')
    manifest = {
        "sim_time_s": 10.0,
        "real_time_factor": 3.2,
        "wall_time_s": 3.125,
        "cpu_s": 4.0,
        "log_bytes": 5_000_000,
        "processes": {"sim": {"cpu_s": 1.25}, "coach": {"cpu_s": 0.05}, "gone": {"cpu_s": None}},
    }
    row = bench._e2e_row(manifest, tmp_path)
    assert row["loop_factor"] == 4.0  # 10 s of sim in the simulator's 2.5 s loop
    assert row["log_mb_per_sim_s"] == 0.5
    assert row["cpu_ms_per_sim_s"] == {"sim": 125.0, "coach": 5.0}
