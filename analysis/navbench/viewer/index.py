"""A log, read once with navbench.analysis's readers, as flat arrays cached beside the run.

Reading a 10-minute log takes seconds; the viewer must answer a seek in milliseconds. So
the log is read once (``logs.read_frames``, the same tables and task segmentation as
``navbench tables``) into numpy arrays and a small JSON of the run, written as ``.npy``
files in ``RUN_DIR/view-index/`` (``LOG.view-index/`` beside a bare log; navbench's cache
when neither is writable). Later opens map the arrays from disk (``mmap``), so opening is
instant and an instant of the run is a binary search over the frame times.

The cache is keyed by the log's size and modification time and by ``INDEX_VERSION``; a
changed log or a new layout rebuilds it.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import struct
import tempfile
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import numpy as np

from navbench.viewer import events as run_events

# Bump when the arrays or meta.json change shape.
INDEX_VERSION = 1
INDEX_DIR = "view-index"
LOG_NAME = "run.lcmlog"
_BALL = struct.Struct(">6d")  # ball_state_t: x, y, z, vx, vy, vz, the tail of SIM_TRUTH


class ViewerError(ValueError):
    """A run or log the viewer cannot show; the message says what and where."""


@dataclass
class RunIndex:
    """The arrays of one log and its meta (the run, its tasks and events)."""

    log_path: Path
    meta: Dict
    arrays: Dict[str, np.ndarray]
    cache_dir: Optional[Path] = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    @property
    def frames(self) -> int:
        return len(self.arrays["frame_utime"])

    def frame_at(self, utime: int) -> int:
        """The last frame at or before `utime` (the first frame before the run starts)."""
        k = int(np.searchsorted(self.arrays["frame_utime"], utime, side="right")) - 1
        return min(max(k, 0), self.frames - 1)

    def robot_rows(self, frame: int) -> slice:
        start = self.arrays["frame_start"]
        return slice(int(start[frame]), int(start[frame + 1]))

    def telemetry_at(self, team: int, robot_id: int, utime: int) -> Optional[int]:
        """The row of the robot's last telemetry cycle at or before `utime`, or None."""
        span = self.meta["telemetry_robots"].get(f"{team}:{robot_id}")
        if span is None:
            return None
        lo, hi = span
        order = self.arrays["tel_by_robot"][lo:hi]
        times = self.arrays["tel_utime_by_robot"][lo:hi]
        k = int(np.searchsorted(times, utime, side="right")) - 1
        return int(order[k]) if k >= 0 else None

    def telemetry_value(self, row: int, name: str) -> float:
        return float(self.arrays["tel_values"][row, self.meta["telemetry_columns"].index(name)])


def run_paths(argument: Path) -> Tuple[Path, Path]:
    """(log, run directory) of a RUN_DIR or a LOG argument; ViewerError when neither."""
    path = Path(argument)
    if path.is_dir():
        log = path / LOG_NAME
        if not log.is_file():
            raise ViewerError(f"{path}: no {LOG_NAME} in this directory (not a run directory)")
        return log, path
    if path.is_file():
        return path, path.parent
    raise ViewerError(f"{path}: no such run directory or log")


def _cache_candidates(log: Path) -> List[Path]:
    beside = (
        log.parent / INDEX_DIR
        if log.name == LOG_NAME
        else log.with_name(log.name + "." + INDEX_DIR)
    )
    from navbench import paths

    digest = hashlib.sha256(str(log.resolve()).encode()).hexdigest()[:16]
    return [beside, paths.cache_dir() / INDEX_DIR / digest]


def _key(log: Path) -> Dict:
    stat = log.stat()
    return {"version": INDEX_VERSION, "size": stat.st_size, "mtime_ns": stat.st_mtime_ns}


def _load(folder: Path, key: Dict) -> Optional[Tuple[Dict, Dict[str, np.ndarray]]]:
    try:
        meta = json.loads((folder / "meta.json").read_text())
        if meta.get("key") != key:
            return None
        # mapped from disk; plain ndarray views (a memmap's indexing is slow per call)
        arrays = {
            name: np.asarray(np.load(folder / f"{name}.npy", mmap_mode="r", allow_pickle=False))
            for name in meta["arrays"]
        }
    except (OSError, ValueError, KeyError):
        return None
    return meta, arrays


def _save(folder: Path, meta: Dict, arrays: Dict[str, np.ndarray]) -> bool:
    """Writes the index under a temporary name and renames it into place; False when the
    folder cannot be written."""
    try:
        folder.parent.mkdir(parents=True, exist_ok=True)
        work = Path(tempfile.mkdtemp(prefix=f".{folder.name}-", dir=folder.parent))
    except OSError:
        return False
    try:
        for name, array in arrays.items():
            np.save(work / f"{name}.npy", np.ascontiguousarray(array), allow_pickle=False)
        (work / "meta.json").write_text(json.dumps({**meta, "arrays": sorted(arrays)}))
        if folder.exists():
            shutil.rmtree(folder)
        os.replace(work, folder)
    except OSError:
        return False
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return True


def open_index(argument: Path, rebuild: bool = False) -> RunIndex:
    """The index of a run directory or log: from the cache when it is current, else read
    from the log and cached. ViewerError for a missing, empty or unreadable log."""
    log, _run_dir = run_paths(argument)
    key = _key(log)
    candidates = _cache_candidates(log)
    if not rebuild:
        for folder in candidates:
            found = _load(folder, key)
            if found is not None:
                return RunIndex(log, found[0], found[1], folder)
    meta, arrays = build(log)
    meta["key"] = key
    for folder in candidates:
        if _save(folder, meta, arrays):
            loaded = _load(folder, key)
            if loaded is not None:
                return RunIndex(log, loaded[0], loaded[1], folder)
    warnings.warn(f"{log}: the view index could not be cached (nowhere writable)", stacklevel=2)
    return RunIndex(log, meta, arrays, None)


def _manifest(log: Path) -> Dict:
    from navbench.analysis import discover

    try:
        return discover.discover([str(log)])[0].manifest
    except discover.DiscoveryError as error:
        warnings.warn(str(error), stacklevel=2)
        return {}


def _balls(log: Path) -> Dict[int, Tuple[float, float]]:
    """utime -> ball (x, y) of every well-formed SIM_TRUTH (read_frames keeps no ball)."""
    from navbench.analysis import logs, wire

    balls: Dict[int, Tuple[float, float]] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # read_frames has said it already
        for channel, _recv, data in logs.iter_events(log):
            if channel != "SIM_TRUTH":
                continue
            try:
                utime = wire.decode_truth(data)[0]
            except (struct.error, ValueError):
                continue
            x, y = _BALL.unpack_from(data, len(data) - _BALL.size)[:2]
            balls[int(utime)] = (x, y)
    return balls


def _truth_arrays(truth, balls) -> Dict[str, np.ndarray]:
    truth = truth.sort_values("utime", kind="stable")
    utime = truth["utime"].to_numpy(np.int64)
    starts = (
        np.flatnonzero(np.r_[True, utime[1:] != utime[:-1]]) if len(utime) else np.zeros(0, int)
    )
    frame_utime = utime[starts]
    no_ball = (np.nan, np.nan)
    ball = np.array([balls.get(int(u), no_ball) for u in frame_utime], dtype=np.float64)
    return {
        "frame_utime": frame_utime,
        "frame_number": truth["frame"].to_numpy(np.int64)[starts],
        "frame_start": np.r_[starts, len(utime)].astype(np.int64),
        "robot_team": truth["team"].to_numpy(np.int8),
        "robot_id": truth["id"].to_numpy(np.int16),
        "robot_pose": truth[["x", "y", "theta", "vx", "vy"]].to_numpy(np.float64),
        "ball_xy": ball.reshape(-1, 2),
    }


def _telemetry_arrays(telemetry, samples, obstacles) -> Tuple[Dict[str, np.ndarray], Dict]:
    numeric = [
        c for c in telemetry.columns if c != "strategy" and telemetry[c].dtype.kind in "biuf"
    ]
    team = telemetry["team"].to_numpy(np.int64)
    robot = telemetry["robot_id"].to_numpy(np.int64)
    utime = telemetry["utime"].to_numpy(np.int64)
    order = np.lexsort((np.arange(len(utime)), utime, robot, team))
    spans: Dict[str, List[int]] = {}
    keys = team[order] * 1000 + robot[order]
    for start in np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]]) if len(keys) else []:
        end = int(np.searchsorted(keys, keys[start], side="right"))
        spans[f"{team[order][start]}:{robot[order][start]}"] = [int(start), end]
    strategies = sorted(set(telemetry["strategy"].astype(str))) if len(telemetry) else []
    code = {name: k for k, name in enumerate(strategies)}
    arrays = {
        "tel_values": telemetry[numeric].to_numpy(np.float64).reshape(len(telemetry), -1),
        "tel_strategy": telemetry["strategy"].astype(str).map(code).to_numpy(np.int16),
        "tel_by_robot": order.astype(np.int64),
        "tel_utime_by_robot": utime[order],
        "samples": np.asarray(samples, dtype=np.float64).reshape(-1, 5),
    }
    arrays.update(_obstacle_arrays(obstacles, len(telemetry)))
    meta = {"telemetry_columns": numeric, "telemetry_robots": spans, "strategies": strategies}
    return arrays, meta


OBSTACLE_COLUMNS = ["kind", "x", "y", "max_x", "max_y", "vx", "vy", "radius"]


def _obstacle_arrays(obstacles, rows: int) -> Dict[str, np.ndarray]:
    """The obstacles each cycle planned around (Frames.obstacles, logs after issue 17), by
    telemetry row: ``obstacle_start`` has rows + 1 entries."""
    if obstacles is None or not len(obstacles):
        return {
            "obstacles": np.zeros((0, len(OBSTACLE_COLUMNS))),
            "obstacle_start": np.zeros(rows + 1, dtype=np.int64),
        }
    obstacles = obstacles.sort_values("telemetry_row", kind="stable")
    owner = obstacles["telemetry_row"].to_numpy(np.int64)
    start = np.searchsorted(owner, np.arange(rows + 1), side="left").astype(np.int64)
    return {
        "obstacles": obstacles[OBSTACLE_COLUMNS].to_numpy(np.float64),
        "obstacle_start": start,
    }


def build(log: Path) -> Tuple[Dict, Dict[str, np.ndarray]]:
    """Reads `log` once: (meta, arrays). ViewerError when it cannot be read or holds no
    SIM_TRUTH frame (nothing to draw)."""
    from navbench.analysis import field, logs

    manifest = _manifest(log)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            frames = logs.read_frames(log)
        except logs.LogError as error:
            raise ViewerError(str(error)) from None
        balls = _balls(log)
    problems = list(dict.fromkeys(str(w.message) for w in caught))
    if not len(frames.truth):
        raise ViewerError(
            f"{log}: no SIM_TRUTH frame in {frames.events} events: nothing to draw "
            f"(skipped: {dict(frames.skipped) or 'none'})"
        )
    arrays = _truth_arrays(frames.truth, balls)
    tel_arrays, tel_meta = _telemetry_arrays(
        frames.telemetry, frames.samples, getattr(frames, "obstacles", None)
    )
    arrays.update(tel_arrays)
    division = str(manifest.get("division", "B"))
    tasks, task_rows, task_problems = run_events.tasks(frames, manifest, log)
    arrays["task_rows"] = task_rows
    meta = {
        "log": str(log),
        "run": {k: manifest.get(k) for k in ("scenario", "strategy", "seed", "status")},
        "division": division,
        "field": field.geometry(division),
        "robot_radius_m": field.ROBOT_RADIUS_M,
        "first_utime": int(arrays["frame_utime"][0]),
        "last_utime": int(arrays["frame_utime"][-1]),
        "obstacles_recorded": getattr(frames, "obstacles", None) is not None,
        "tasks": tasks,
        "task_events": run_events.task_events(frames.task_events),
        "game_events": run_events.game_events(frames.game_events),
        "referee": run_events.referee_changes(frames.referee),
        "problems": problems + task_problems,
        "skipped": {k: int(v) for k, v in frames.skipped.items()},
        **tel_meta,
    }
    return meta, arrays
