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


def square_wave_delays(commands: pd.DataFrame, vision: pd.DataFrame,
                       half_period_s: float) -> DelayResult:
    """Delay of each repetition: sent time of the vision speed peak minus the sim time of
    the last full-speed command. `commands` and `vision` hold one robot's rows."""
    cmd = commands.sort_values("t_s")
    speed_cmd = np.hypot(cmd["vx"].to_numpy(), cmd["vy"].to_numpy())
    times = cmd["t_s"].to_numpy()
    last_full = [times[i] for i in range(len(times) - 1)
                 if speed_cmd[i] > 0.0 and speed_cmd[i + 1] == 0.0]
    speed = vision_speed(vision)
    delays = []
    for t_c in last_full:
        window = speed[(speed["t_s"] > t_c) & (speed["t_s"] <= t_c + half_period_s)]
        if window.empty:
            continue
        peak = window.loc[window["speed_mps"].idxmax(), "t_s"]
        delays.append(float(peak - t_c))
    return DelayResult(delays)
