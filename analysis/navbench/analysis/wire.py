"""The wire layout of the two hot channels, NAV_TELEMETRY and SIM_TRUTH, and their fast
decoders.

The analysis never keeps decoded message objects: every event becomes one row (or a few)
as it is read (logs.read_frames), so memory grows with the rows kept, not with Python
objects. The two hot channels are unpacked from the LCM wire format with struct/numpy
directly; each fast decoder checks itself against the lcm-gen decoder at import and is
switched off (the lcm-gen one is used instead) if the layout ever differs.
"""

from __future__ import annotations

import struct
from collections import Counter
from typing import Tuple

import numpy as np
import pandas as pd

from navbench.analysis import messages, plausible

# nav_telemetry_t fields in wire order (lcmtypes/nav_telemetry_t.lcm), samples excluded.
TELEMETRY_HEAD = ["utime", "vision_frame", "team", "robot_id", "task_id", "state"]
TELEMETRY_BODY = [
    "goal_x",
    "goal_y",
    "distance_to_goal",
    "estimated_time_to_goal",
    "elapsed_time",
    "vision_x",
    "vision_y",
    "vision_vx",
    "vision_vy",
    "filtered_x",
    "filtered_y",
    "filtered_vx",
    "filtered_vy",
    "predicted_x",
    "predicted_y",
    "predicted_vx",
    "predicted_vy",
    "reference_x",
    "reference_y",
    "reference_vx",
    "reference_vy",
    "expected_x",
    "expected_y",
    "position_error",
    "accumulated_position_error",
    "time_error",
    "old_goal_distance",
    "new_goal_distance",
    "command_vx",
    "command_vy",
    "command_omega",
    "planning_time_us",
]
TELEMETRY_COLUMNS = TELEMETRY_HEAD + ["strategy", "plan_status"] + TELEMETRY_BODY
# The nav_telemetry_t before plan_status (logs of 2026-12-17 and earlier): read with the
# same columns, plan_status -1 ("not recorded").
LEGACY_TELEMETRY_FINGERPRINT = struct.pack(">q", -317397069333888977)
PLAN_STATUS_UNRECORDED = -1
SAMPLE_COLUMNS = ["t", "x", "y", "vx", "vy"]
TRUTH_COLUMNS = ["utime", "frame", "team", "id", "x", "y", "theta", "vx", "vy"]

_TELEM_HEAD = struct.Struct(">qqbhqb")
_TELEM_LEN = struct.Struct(">I")
_TELEM_STATUS = struct.Struct(">b")
_TELEM_BODY = struct.Struct(">" + "d" * (len(TELEMETRY_BODY) - 1) + "qh")
_TRUTH_HEAD = struct.Struct(">qqh")
ROBOT_DTYPE = np.dtype(
    [
        ("team", "i1"),
        ("id", ">i2"),
        ("x", ">f8"),
        ("y", ">f8"),
        ("theta", ">f8"),
        ("vx", ">f8"),
        ("vy", ">f8"),
        ("omega", ">f8"),
        ("tilt", ">f8"),
    ]
)
_BALL_BYTES = 6 * 8  # ball_state_t: x, y, z, vx, vy, vz


def _fast_telemetry(data: bytes, legacy: bool = False):
    """(row tuple in TELEMETRY_COLUMNS order, sample count, samples' raw big-endian bytes).
    `legacy`: the layout before plan_status."""
    off = 8
    head = _TELEM_HEAD.unpack_from(data, off)
    off += _TELEM_HEAD.size
    (length,) = _TELEM_LEN.unpack_from(data, off)
    off += 4
    strategy = data[off : off + length - 1].decode("utf-8", "replace")
    off += length
    status = PLAN_STATUS_UNRECORDED
    if not legacy:
        (status,) = _TELEM_STATUS.unpack_from(data, off)
        off += 1
    body = _TELEM_BODY.unpack_from(data, off)
    off += _TELEM_BODY.size
    count = body[-1]
    raw = data[off : off + 40 * count]
    # A negative or too large count (a malformed event) must not shift every later row;
    # nor may a message cut short or padded: a planner's has exactly its declared length.
    if count < 0 or len(data) != off + 40 * count or length < 1:
        raise ValueError(
            f"NAV_TELEMETRY claims {count} samples in {len(data)} bytes, "
            f"which hold {(len(data) - off) / 40:g}"
        )
    return head + (strategy, status) + body[:-1], count, raw


def _slow_telemetry(data: bytes):
    msg = messages.nbmsg.nav_telemetry_t.decode(data)
    row = tuple(getattr(msg, name) for name in TELEMETRY_COLUMNS)
    samples = np.array([[s.t, s.x, s.y, s.vx, s.vy] for s in msg.samples], dtype=">f8").reshape(
        -1, 5
    )
    return row, len(samples), samples.tobytes()


def _fast_truth(data: bytes):
    """(utime, frame, count, robots' raw bytes in ROBOT_DTYPE layout) from SIM_TRUTH."""
    utime, frame, count = _TRUTH_HEAD.unpack_from(data, 8)
    start = 8 + _TRUTH_HEAD.size
    raw = data[start : start + count * ROBOT_DTYPE.itemsize]
    # robots, then the ball: a message cut inside the ball is as malformed as one cut
    # inside the robots
    if count < 0 or len(data) != start + count * ROBOT_DTYPE.itemsize + _BALL_BYTES:
        raise ValueError(
            f"SIM_TRUTH claims {count} robots in {len(data)} bytes, which "
            f"hold {(len(data) - start - _BALL_BYTES) / ROBOT_DTYPE.itemsize:g}"
        )
    return utime, frame, count, raw


def _slow_truth(data: bytes):
    msg = messages.nbmsg.sim_truth_t.decode(data)
    robots = np.array(
        [(r.team, r.id, r.x, r.y, r.theta, r.vx, r.vy, r.omega, r.tilt) for r in msg.robots],
        dtype=ROBOT_DTYPE,
    )
    return msg.utime, msg.frame_number, len(robots), robots.tobytes()


def _self_check() -> Tuple[bool, bool]:
    """True for each fast decoder that agrees with lcm-gen on a message with distinct fields."""
    nb = messages.nbmsg
    tel = nb.nav_telemetry_t()
    for k, name in enumerate(TELEMETRY_COLUMNS):
        if name not in ("strategy", "plan_status"):
            setattr(
                tel,
                name,
                k + 1 if name in TELEMETRY_HEAD or name == "planning_time_us" else 0.5 + k,
            )
    tel.strategy = "check"
    tel.plan_status = 3
    sample = nb.trajectory_sample_t()
    sample.t, sample.x, sample.y, sample.vx, sample.vy = 0.1, 0.2, 0.3, 0.4, 0.5
    tel.samples = [sample, sample]
    tel.num_samples = 2
    try:
        fast_ok = _fast_telemetry(tel.encode()) == _slow_telemetry(tel.encode())
    except (struct.error, ValueError):
        fast_ok = False
    truth = nb.sim_truth_t()
    robot = nb.robot_state_t()
    robot.team, robot.id, robot.x, robot.y, robot.theta = 1, 7, 1.5, -2.5, 0.25
    robot.vx, robot.vy, robot.omega, robot.tilt = 0.75, -0.125, 3.0, 0.0625
    truth.utime, truth.frame_number, truth.robots, truth.num_robots = 99, 3, [robot], 1
    try:
        a, b = _fast_truth(truth.encode()), _slow_truth(truth.encode())
        truth_ok = a == b
    except (struct.error, ValueError):
        truth_ok = False
    return fast_ok, truth_ok


FAST_TELEMETRY, FAST_TRUTH = _self_check()
decode_telemetry = _fast_telemetry if FAST_TELEMETRY else _slow_telemetry
decode_truth = _fast_truth if FAST_TRUTH else _slow_truth


def decode_legacy_telemetry(data: bytes):
    """decode_telemetry for a NAV_TELEMETRY of the layout before plan_status (always the
    fast decoder: lcm-gen has no type for the old layout)."""
    return _fast_telemetry(data, legacy=True)


# ---- the decoded rows as tables (logs.read_frames) ----------------------------------


def with_sample_index(telemetry: pd.DataFrame, counts: np.ndarray) -> pd.DataFrame:
    telemetry["num_samples"] = counts
    telemetry["sample_start"] = (
        np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
        if len(counts)
        else np.zeros(0, dtype=np.int64)
    )
    return telemetry


def telemetry_table(
    rows: list, counts: list, raw: list, skipped: Counter, own_planners=None
) -> Tuple[pd.DataFrame, np.ndarray]:
    """The telemetry table and its samples, without the rows no planner could have sent.

    `own_planners`: the run's planners as (team, strategy) pairs (faults.own_planners), or
    None. A well-formed row of one of them that breaks a physical bound is kept with
    ``planner_fault`` True and counted as ``planner_fault:NAV_TELEMETRY``; without
    `own_planners` it is dropped as implausible, like every other such row."""
    telemetry = with_sample_index(
        pd.DataFrame(rows, columns=TELEMETRY_COLUMNS), np.array(counts, dtype=np.int64)
    )
    samples = np.frombuffer(b"".join(raw), dtype=">f8").astype(np.float64).reshape(-1, 5)
    form = plausible.telemetry_form_mask(telemetry, samples)
    bounded = plausible.telemetry_bounds_mask(telemetry, samples)
    fault = form & ~bounded
    if own_planners and fault.any():
        pairs = zip(telemetry["team"].to_numpy(), telemetry["strategy"].to_numpy())
        fault &= np.array([(int(t), str(s)) in own_planners for t, s in pairs])
    else:
        fault[:] = False
    telemetry["planner_fault"] = fault
    keep = (form & bounded) | fault
    if fault.any():
        skipped["planner_fault:NAV_TELEMETRY"] += int(fault.sum())
    if keep.all():
        return telemetry, samples
    skipped["implausible:NAV_TELEMETRY"] += int((~keep).sum())
    kept = telemetry[keep]
    sample_rows = np.concatenate(
        [
            np.arange(start, start + count)
            for start, count in zip(kept["sample_start"].to_numpy(), kept["num_samples"].to_numpy())
        ]
        or [np.zeros(0, dtype=np.int64)]
    )
    telemetry = with_sample_index(kept.reset_index(drop=True), kept["num_samples"].to_numpy())
    return telemetry, samples[sample_rows]


def truth_table(head_rows: list, raw: list, skipped: Counter) -> pd.DataFrame:
    """One row per robot per SIM_TRUTH frame, without the frames the simulator could not
    have sent."""
    if not raw:
        return pd.DataFrame({name: pd.Series(dtype=float) for name in TRUTH_COLUMNS})
    robots = np.frombuffer(b"".join(raw), dtype=ROBOT_DTYPE)
    head = np.array(head_rows, dtype=np.int64).reshape(-1, 3)
    truth = pd.DataFrame(
        {
            "utime": np.repeat(head[:, 0], head[:, 2]),
            "frame": np.repeat(head[:, 1], head[:, 2]),
            "team": robots["team"].astype(np.int8),
            "id": robots["id"].astype(np.int16),
            **{name: robots[name].astype(np.float64) for name in ("x", "y", "theta", "vx", "vy")},
        }
    )
    keep = plausible.truth_frame_mask(head[:, 0], head[:, 1], head[:, 2], truth)
    if keep.all():
        return truth
    skipped["implausible:SIM_TRUTH"] += int((~keep).sum())
    return truth[np.repeat(keep, head[:, 2])].reset_index(drop=True)
