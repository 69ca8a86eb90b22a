"""Robot positions and speeds from VISION, for logs without SIM_TRUTH: an SSL log converted
with ``navbench convert --to lcm``, or a run on an external simulator (``navbench run
--simulator ssl``). Such a log says plainly that it has no truth (NO_TRUTH_NOTE), and is
measured on what vision allows: time, positions, speeds (docs/metrics.md, "Without
SIM_TRUTH").

Positions are the detections at their capture time; speeds are central differences over
SPEED_SPAN_S of capture time (about 6 frames at 60 Hz), which keeps the vision noise of a
few millimetres from turning into speeds of a metre per second.
"""

from __future__ import annotations

from typing import List

import numpy as np
import pandas as pd

from navbench.analysis import messages, wire

# speeds: positions this far apart in capture time, s
SPEED_SPAN_S = 0.1
NO_TRUTH_NOTE = (
    "no SIM_TRUTH in the log (a converted SSL log, or a run on an external simulator): "
    "positions and speeds are measured from VISION (noisy, delayed by the vision latency); "
    "precision and collision times against the truth cannot be"
)


def vision_rows(datas: List[bytes], skipped) -> List[tuple]:
    """(capture_utime, frame, team, id, x, y, theta) per robot per VISION message; an
    undecodable message is counted in `skipped`."""
    rows: List[tuple] = []
    cls = messages.nbmsg.vision_frame_t
    for data in datas:
        try:
            msg = cls.decode(data)
        except (ValueError, IndexError, TypeError, OverflowError):
            skipped["malformed:VISION"] += 1
            continue
        for robot in msg.robots:
            if not (np.isfinite(robot.x) and np.isfinite(robot.y)):
                skipped["implausible:VISION"] += 1
                continue
            rows.append(
                (
                    msg.capture_utime,
                    msg.frame_number,
                    robot.team,
                    robot.id,
                    robot.x,
                    robot.y,
                    robot.theta,
                )
            )
    return rows


def _speeds(t_s: np.ndarray, values: np.ndarray) -> np.ndarray:
    """d values / dt over about SPEED_SPAN_S around each sample (one robot, time order)."""
    if len(t_s) < 2:
        return np.zeros(len(t_s))
    half = SPEED_SPAN_S / 2.0
    lo = np.searchsorted(t_s, t_s - half, side="left")
    hi = np.searchsorted(t_s, t_s + half, side="right") - 1
    lo = np.minimum(lo, np.arange(len(t_s)))
    hi = np.maximum(hi, np.arange(len(t_s)))
    span = t_s[hi] - t_s[lo]
    out = np.zeros(len(t_s))
    ok = span > 0
    out[ok] = (values[hi[ok]] - values[lo[ok]]) / span[ok]
    return out


def truth_from_vision(rows: List[tuple]) -> pd.DataFrame:
    """A table in the layout of the truth table (wire.TRUTH_COLUMNS) from vision_rows."""
    columns = ["utime", "frame", "team", "id", "x", "y", "theta"]
    frame = pd.DataFrame(rows, columns=columns)
    if frame.empty:
        return pd.DataFrame(columns=wire.TRUTH_COLUMNS)
    # one detection per robot per capture time (a repeated frame is the same sighting)
    frame = frame.drop_duplicates(["utime", "team", "id"]).sort_values(
        ["team", "id", "utime"], kind="stable"
    )
    parts = []
    for _, robot in frame.groupby(["team", "id"], sort=False):
        t_s = robot["utime"].to_numpy() / 1e6
        robot = robot.assign(
            vx=_speeds(t_s, robot["x"].to_numpy()), vy=_speeds(t_s, robot["y"].to_numpy())
        )
        parts.append(robot)
    table = pd.concat(parts, ignore_index=True)
    table = table.sort_values(["utime", "team", "id"], kind="stable").reset_index(drop=True)
    return table[wire.TRUTH_COLUMNS]


def robot_summary(truth: pd.DataFrame) -> pd.DataFrame:
    """One row per robot: how long it was seen, how far it went (its speeds integrated), its
    mean and top speed."""
    rows = []
    for (team, robot_id), robot in truth.groupby(["team", "id"]):
        t_s = robot["utime"].to_numpy() / 1e6
        speed = np.hypot(robot["vx"].to_numpy(), robot["vy"].to_numpy())
        seen_s = float(t_s[-1] - t_s[0]) if len(t_s) else 0.0
        # the smoothed speeds integrated: summing frame-to-frame steps would add the noise
        distance = float((speed[1:] * np.diff(t_s)).sum()) if len(t_s) > 1 else 0.0
        rows.append(
            {
                "team": "blue" if int(team) == messages.nbmsg.team_t.BLUE else "yellow",
                "id": int(robot_id),
                "seen_s": round(seen_s, 3),
                "frames": len(robot),
                "distance_m": round(distance, 3),
                "mean_speed_mps": round(distance / seen_s, 3) if seen_s > 0 else 0.0,
                "max_speed_mps": round(float(speed.max()) if len(speed) else 0.0, 3),
            }
        )
    return pd.DataFrame(rows)


def report(arguments) -> str:
    """`navbench tables` on logs without tasks and without SIM_TRUTH (a converted SSL log):
    each robot's time seen, distance and speeds from VISION, as Markdown. Raises
    ValueError when a log has SIM_TRUTH (its missing tasks are then the problem)."""
    import warnings

    from navbench.analysis import discover, logs, table_formats

    parts = []
    for run in discover.discover([str(a) for a in arguments]):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            frames = logs.read_frames(run.log_path)
        if frames.truth_source != "VISION":
            raise ValueError(f"{run.log_path}: has SIM_TRUTH but no measured task")
        summary = robot_summary(frames.truth)
        parts.append(
            f"## {run.log_path}\n\n{NO_TRUTH_NOTE}; no TASK_EVENT either, so no task "
            f"tables. Robots seen in VISION:\n\n"
            + (table_formats.to_markdown(summary) if len(summary) else "(none)")
        )
    return "\n\n".join(parts) + "\n"
