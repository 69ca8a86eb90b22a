"""Flat tables of a decoded Log (logs.read_log): the robots SIM_TRUTH and VISION show, and
the commands sent, one row per robot per message. Pure functions over a Log's messages."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pandas as pd

if TYPE_CHECKING:
    from navbench.analysis.logs import Log


def truth_robots(log: Log) -> pd.DataFrame:
    """One row per robot per SIM_TRUTH frame: t_s, frame, team, id, x, y, theta, vx, vy..."""
    rows = []
    for msg in log.channel("SIM_TRUTH"):
        for r in msg.robots:
            rows.append(
                (
                    msg.utime * 1e-6,
                    msg.frame_number,
                    r.team,
                    r.id,
                    r.x,
                    r.y,
                    r.theta,
                    r.vx,
                    r.vy,
                    r.omega,
                    r.tilt,
                )
            )
    return pd.DataFrame(
        rows, columns=["t_s", "frame", "team", "id", "x", "y", "theta", "vx", "vy", "omega", "tilt"]
    )


def vision_robots(log: Log) -> pd.DataFrame:
    """One row per robot detection: t_s (sent), capture_t_s (stamped), frame, team, id..."""
    rows = []
    for msg in log.channel("VISION"):
        for r in msg.robots:
            rows.append(
                (
                    msg.utime * 1e-6,
                    msg.capture_utime * 1e-6,
                    msg.frame_number,
                    r.team,
                    r.id,
                    r.x,
                    r.y,
                    r.theta,
                    r.confidence,
                )
            )
    return pd.DataFrame(
        rows, columns=["t_s", "capture_t_s", "frame", "team", "id", "x", "y", "theta", "confidence"]
    )


def commands(log: Log) -> pd.DataFrame:
    """One row per robot command: t_s (of the answered vision frame), team, id, vx, vy..."""
    rows = []
    for channel in ("COMMANDS_BLUE", "COMMANDS_YELLOW"):
        for msg in log.channel(channel):
            for c in msg.commands:
                rows.append(
                    (
                        msg.utime * 1e-6,
                        msg.vision_frame,
                        msg.team,
                        c.id,
                        c.frame,
                        c.vx,
                        c.vy,
                        c.omega,
                    )
                )
    frame = pd.DataFrame(
        rows, columns=["t_s", "vision_frame", "team", "id", "frame", "vx", "vy", "omega"]
    )
    return frame.sort_values("t_s", kind="stable").reset_index(drop=True)
