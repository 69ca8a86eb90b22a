"""Loop-delay calibration (thesis figure 18): a square-wave speed command, repeated, and
the lag from the last full-speed command to the peak of the speed seen in vision."""

from __future__ import annotations

from dataclasses import dataclass
from typing import List

import numpy as np
import pandas as pd


@dataclass
class DelayResult:
    delays_s: List[float]

    @property
    def mean_s(self) -> float:
        return float(np.mean(self.delays_s)) if self.delays_s else float("nan")

    @property
    def std_s(self) -> float:
        return float(np.std(self.delays_s, ddof=1)) if len(self.delays_s) > 1 else 0.0


def vision_speed(vision: pd.DataFrame) -> pd.DataFrame:
    """Speed from vision by a central difference over the stamped capture times.

    A central difference is centred on its frame, so its peak is not shifted by half a
    frame as a backward difference would be. Returns columns t_s (sent), speed_mps.
    """
    v = vision.sort_values("frame")
    x, y, t = v["x"].to_numpy(), v["y"].to_numpy(), v["capture_t_s"].to_numpy()
    if len(v) < 3:
        return pd.DataFrame({"t_s": [], "speed_mps": []})
    dt = t[2:] - t[:-2]
    speed = np.hypot(x[2:] - x[:-2], y[2:] - y[:-2]) / dt
    return pd.DataFrame({"t_s": v["t_s"].to_numpy()[1:-1], "speed_mps": speed})


def hinge_peak_time(t: np.ndarray, speed: np.ndarray, step_s: float = 0.0005) -> float:
    """Time of the corner of the best continuous two-line fit (rise, then fall).

    Under constant acceleration and braking the speed is a tent; fitting it uses every
    frame of the repetition, so the peak time is found to well under a frame even when
    vision noise makes the single highest sample jump by a frame or two.
    """
    best_time, best_residual = float(t[np.argmax(speed)]), np.inf
    for corner in np.arange(t.min(), t.max() + step_s / 2, step_s):
        basis = np.column_stack(
            [np.ones_like(t), np.minimum(t - corner, 0.0), np.maximum(t - corner, 0.0)]
        )
        coef, *_ = np.linalg.lstsq(basis, speed, rcond=None)
        residual = float(np.sum((basis @ coef - speed) ** 2))
        if residual < best_residual:
            best_time, best_residual = float(corner), residual
    return best_time


def square_wave_delays(
    commands: pd.DataFrame, vision: pd.DataFrame, half_period_s: float
) -> DelayResult:
    """Delay of each repetition: the vision speed peak (sent time) minus the sim time of
    the last full-speed command. `commands` and `vision` hold one robot's rows.

    The peak is the corner of a tent fitted to the speed from half a half-period before
    the last full command to a half-period after it (hinge_peak_time)."""
    cmd = commands.sort_values("t_s")
    speed_cmd = np.hypot(cmd["vx"].to_numpy(), cmd["vy"].to_numpy())
    times = cmd["t_s"].to_numpy()
    last_full = [
        times[i] for i in range(len(times) - 1) if speed_cmd[i] > 0.0 and speed_cmd[i + 1] == 0.0
    ]
    speed = vision_speed(vision)
    delays = []
    for t_c in last_full:
        window = speed[
            (speed["t_s"] > t_c - half_period_s / 2) & (speed["t_s"] <= t_c + half_period_s)
        ]
        if len(window) < 4:
            continue
        peak = hinge_peak_time(window["t_s"].to_numpy(), window["speed_mps"].to_numpy())
        delays.append(peak - t_c)
    return DelayResult(delays)
