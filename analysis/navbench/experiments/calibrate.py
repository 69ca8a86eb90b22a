"""``navbench calibrate-delay``: the thesis's loop-delay measurement (its figure 18). A
scripted participant commands a square wave of full speed and stop; the delay is the lag
from the last full-speed command to the peak of the speed seen in vision
(analysis/loop_delay.py has the numerics)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from navbench import paths


@dataclass
class DelayCalibration:
    delay_mean_s: float
    delay_std_s: float
    repetitions: int
    log_path: Path


def calibrate_delay(
    out: Path,
    realism: str,
    seed: int,
    actuation_delay_s: float,
    speed_mps: float,
    half_period_s: float,
    repetitions: int,
) -> DelayCalibration:
    """Runs the square-wave session on the current (private) bus and measures its log."""
    from navbench.analysis import log_tables, logs, loop_delay
    from navbench.experiments import session

    scripted = [
        str(paths.binary("navbench-scripted")),
        "--name",
        "square-wave",
        "--pattern",
        "square-wave",
        "--speed",
        str(speed_mps),
        "--half-period-s",
        str(half_period_s),
        "--repetitions",
        str(repetitions),
    ]
    result = session.run_session(
        out,
        ["--realism", realism, "--seed", str(seed), "--actuation-delay-s", str(actuation_delay_s)],
        [("square-wave", scripted)],
        timeout_s=300,
    )
    log = logs.read_log(result.log_path, ["VISION", "COMMANDS_BLUE"])
    cmd = log_tables.commands(log)
    vis = log_tables.vision_robots(log)
    delays = loop_delay.square_wave_delays(
        cmd[cmd["id"] == 0], vis[(vis["team"] == 0) & (vis["id"] == 0)], half_period_s
    )
    if len(delays.delays_s) != repetitions:
        raise RuntimeError(
            f"found {len(delays.delays_s)} repetitions in the log, expected "
            f"{repetitions} ({result.log_path})"
        )
    return DelayCalibration(
        round(delays.mean_s, 4), round(delays.std_s, 4), len(delays.delays_s), result.log_path
    )
