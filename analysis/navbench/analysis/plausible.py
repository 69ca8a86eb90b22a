"""What a process of a run could have sent: plausibility masks for the analysed channels.

LCM messages carry no sender, and a recorder takes everything on the bus, so a log can hold
messages no process of the run sent (a fuzzer, a stray tool). The nodes drop such input
when they receive it (docs/reliability.md); the analysis must drop it too, or hostile
traffic changes the science. A row is kept only if every value is one a navbench process
writes: a known team and robot id, a state and a plan status of their enums, non-negative
times, finite numbers and positions near the field. These are pure functions over the
decoded tables; logs.py applies them and counts what they drop as ``implausible:CHANNEL``.

One exception: a well-formed NAV_TELEMETRY row whose team and strategy are those of one of
the run's own planners (the manifest says which) and that only breaks a physical bound (a
plan sample off the field, a planned speed no robot has) is that planner's fault. It is
kept, flagged ``planner_fault`` and counted as ``planner_fault:NAV_TELEMETRY``, and the
tables count it per strategy (faults.py). Messages carry no sender, so a foreign sender
that forges a run planner's team and strategy name would be counted there too: counted and
shown, never silently.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

# Teams on the wire: team_t.BLUE = 0, team_t.YELLOW = 1.
TEAMS = (0, 1)
# SSL robot ids are 0..15 in either division.
MAX_ROBOT_ID = 15
# Division A's field with its run-off is 12.6 m x 9.6 m; nothing a run's processes send
# (robots, goals, planned paths, which may leave the field around a defense area) is 10 m
# from the centre.
POSITION_LIMIT_M = 10.0
# Robots are limited to a few m/s; a velocity above this is no robot's.
SPEED_LIMIT_MPS = 20.0
# nav_telemetry_t.STATE_IDLE .. STATE_HALT
TELEMETRY_STATES = range(0, 6)
# nav_telemetry_t.PLAN_OK .. PLAN_TIMED_OUT, and -1: the reader's value for a log from
# before the field (wire.PLAN_STATUS_UNRECORDED)
PLAN_STATUSES = range(-1, 5)
# referee_state_t.GAME_HALT .. GAME_RUNNING
GAME_STATES = range(0, 3)

TELEMETRY_POSITIONS = (
    "goal_x",
    "goal_y",
    "vision_x",
    "vision_y",
    "filtered_x",
    "filtered_y",
    "predicted_x",
    "predicted_y",
    "reference_x",
    "reference_y",
    "expected_x",
    "expected_y",
)


def _robot_ok(team: np.ndarray, robot_id: np.ndarray) -> np.ndarray:
    return np.isin(team, TEAMS) & (robot_id >= 0) & (robot_id <= MAX_ROBOT_ID)


def _near_field(*coordinates: np.ndarray) -> np.ndarray:
    ok = np.ones(len(coordinates[0]), dtype=bool)
    for values in coordinates:
        ok &= np.abs(values) <= POSITION_LIMIT_M  # False for NaN
    return ok


def _rows_with(bad_sample: np.ndarray, telemetry: pd.DataFrame) -> np.ndarray:
    """Per telemetry row: whether any of its samples is flagged in `bad_sample`."""
    counts = telemetry["num_samples"].to_numpy()
    has_bad = np.zeros(len(telemetry), dtype=bool)
    if len(bad_sample) and (counts > 0).any():
        per_row = np.add.reduceat(
            bad_sample.astype(np.int64), telemetry["sample_start"].to_numpy()[counts > 0]
        )
        has_bad[counts > 0] = per_row > 0
    return has_bad


def telemetry_form_mask(telemetry: pd.DataFrame, samples: np.ndarray) -> np.ndarray:
    """True for each NAV_TELEMETRY row that is well-formed: a known team and robot, a state
    and plan status of their enums, non-negative times, a strategy name, finite numbers
    (samples too). A row that fails this no planner sent.

    `telemetry` has wire.TELEMETRY_COLUMNS plus ``sample_start`` and ``num_samples``
    indexing `samples` ((n, 5): t, x, y, vx, vy)."""
    if len(telemetry) == 0:
        return np.zeros(0, dtype=bool)
    ok = _robot_ok(telemetry["team"].to_numpy(), telemetry["robot_id"].to_numpy())
    ok &= np.isin(telemetry["state"].to_numpy(), TELEMETRY_STATES)
    ok &= np.isin(telemetry["plan_status"].to_numpy(), PLAN_STATUSES)
    ok &= telemetry["utime"].to_numpy() >= 0
    ok &= telemetry["vision_frame"].to_numpy() >= 0
    ok &= telemetry["task_id"].to_numpy() >= -1
    numbers = telemetry.select_dtypes(include="floating").to_numpy()
    ok &= np.isfinite(numbers).all(axis=1)
    ok &= (telemetry["strategy"].str.len() > 0).to_numpy()
    if len(samples):
        bad = ~np.isfinite(samples).all(axis=1) | ~(samples[:, 0] >= 0.0)
        ok &= ~_rows_with(bad, telemetry)
    return ok


def telemetry_bounds_mask(telemetry: pd.DataFrame, samples: np.ndarray) -> np.ndarray:
    """True for each NAV_TELEMETRY row within the physical bounds: every position (and
    planned sample) within POSITION_LIMIT_M of the centre, every planned speed at most
    SPEED_LIMIT_MPS. A well-formed row of the run's own planner that breaks them is a
    planner fault (wire.telemetry_table), not hostile input."""
    if len(telemetry) == 0:
        return np.zeros(0, dtype=bool)
    ok = _near_field(*(telemetry[name].to_numpy() for name in TELEMETRY_POSITIONS))
    if len(samples):
        bad = ~_near_field(samples[:, 1], samples[:, 2])
        bad |= ~(np.hypot(samples[:, 3], samples[:, 4]) <= SPEED_LIMIT_MPS)
        ok &= ~_rows_with(bad, telemetry)
    return ok


def telemetry_mask(telemetry: pd.DataFrame, samples: np.ndarray) -> np.ndarray:
    """True for each NAV_TELEMETRY row a planner could have sent within the bounds."""
    return telemetry_form_mask(telemetry, samples) & telemetry_bounds_mask(telemetry, samples)


def truth_frame_mask(
    frame_utime: np.ndarray,
    frame_number: np.ndarray,
    robot_counts: np.ndarray,
    robots: pd.DataFrame,
) -> np.ndarray:
    """True for each SIM_TRUTH frame the simulator could have sent: non-negative time and
    frame number, and every robot (rows of `robots`, frame after frame, `robot_counts` per
    frame) a known team and id with finite state near the field."""
    ok = (frame_utime >= 0) & (frame_number >= 0)
    if len(robots):
        good = _robot_ok(robots["team"].to_numpy(), robots["id"].to_numpy())
        good &= np.isfinite(robots[["x", "y", "theta", "vx", "vy"]].to_numpy()).all(axis=1)
        good &= _near_field(robots["x"].to_numpy(), robots["y"].to_numpy())
        good &= np.hypot(robots["vx"].to_numpy(), robots["vy"].to_numpy()) <= SPEED_LIMIT_MPS
        frame_of_robot = np.repeat(np.arange(len(robot_counts)), robot_counts)
        bad_frames = np.zeros(len(robot_counts), dtype=bool)
        bad_frames[frame_of_robot[~good]] = True
        ok &= ~bad_frames
    return ok


def truth_message_ok(msg) -> bool:
    """truth_frame_mask's rules for one decoded sim_truth_t, in plain Python: the fuzzer
    runs it on every frame it hears and must keep up with the simulator."""
    # Python's decoder reads a negative array length as an empty array (C++ rejects it).
    if msg.utime < 0 or msg.frame_number < 0 or msg.num_robots != len(msg.robots):
        return False
    for r in msg.robots:
        if r.team not in TEAMS or not 0 <= r.id <= MAX_ROBOT_ID:
            return False
        if not all(math.isfinite(v) for v in (r.x, r.y, r.theta, r.vx, r.vy)):
            return False
        if max(abs(r.x), abs(r.y)) > POSITION_LIMIT_M or math.hypot(r.vx, r.vy) > SPEED_LIMIT_MPS:
            return False
    return True


def referee_ok(utime: int, game_state: int, state_since_utime: int, counters) -> bool:
    """True for a REFEREE state the referee could have sent."""
    return (
        utime >= 0
        and game_state in GAME_STATES
        and 0 <= state_since_utime <= utime
        and all(value >= 0 for value in counters)
    )
