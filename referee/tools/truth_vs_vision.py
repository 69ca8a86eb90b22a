"""Measures how navbench-referee's truth and vision inputs differ on the same runs: the
numbers of docs/referee.md, "Truth and vision input".

Runs small lockstep sessions (simulator + navbench-scripted, real lcm-logger) and judges
each log with `navbench-referee --replay` in both modes. Run it on a private bus:

    python -m navbench bus run -- python referee/tools/truth_vs_vision.py OUT_DIR
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

from navbench import paths
from navbench.analysis import logs
from navbench.experiments import session


def scripted(name, team, position, velocity):
    return (
        name,
        [
            str(paths.binary("navbench-scripted")),
            "--name",
            name,
            "--team",
            team,
            "--pattern",
            "constant",
            f"--positions={position}",
            f"--velocities={velocity}",
        ],
    )


def replay(log_path, input_mode, *extra):
    done = subprocess.run(
        [
            str(paths.binary("navbench-referee")),
            "--replay",
            str(log_path),
            "--json-lines",
            "--input",
            input_mode,
            *extra,
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    return [json.loads(line) for line in done.stdout.splitlines()]


def current_frame_crash_speed(log_path):
    """What a crash rule judging only the first contact frame's velocities would see."""
    for m in logs.read_log(log_path, ["SIM_TRUTH"]).channel("SIM_TRUTH"):
        if len(m.robots) < 2:
            continue
        a, b = m.robots
        dx, dy = b.x - a.x, b.y - a.y
        d = math.hypot(dx, dy)
        if d <= 0.198:
            return abs(((a.vx - b.vx) * dx + (a.vy - b.vy) * dy) / d)
    return None


def main(out_dir: Path) -> None:
    print("head-on at 2 m/s each (start offset, current-frame speed, truth, vision):")
    for i, x0 in enumerate([1.50, 1.51, 1.52, 1.53, 1.54, 1.55, 1.56, 1.57]):
        run = session.run_session(
            out_dir / f"head_on_{i}",
            ["--duration-s", "4", "--realism", "realistic", "--seed", str(10 + i)],
            [scripted("b", "blue", f"-{x0}:1", "2:0"), scripted("y", "yellow", f"{x0}:1", "-2:0")],
        )
        truth = [
            (e["type"], round(e["crash_speed_mps"], 3), e["t_s"])
            for e in replay(run.log_path, "truth")
        ]
        vision = [
            (e["type"], round(e["crash_speed_mps"], 3), e["t_s"])
            for e in replay(run.log_path, "vision")
        ]
        print(f"  {x0:.2f} m  {current_frame_crash_speed(run.log_path):.3f}  {truth}  {vision}")
    hysteresis = out_dir / "hysteresis.yaml"
    hysteresis.write_text("rules:\n  defense_area_invasion:\n    exit_hysteresis_m: 0.005\n")
    print("parked near the blue area line for 5 s (centre x, mode: invasions, depths mm):")
    for x in ("-3.500", "-3.411", "-3.408", "-3.405"):
        run = session.run_session(
            out_dir / f"parked_{x}",
            ["--duration-s", "5", "--realism", "realistic"],
            [scripted("b", "blue", f"{x}:0", "0:0")],
        )
        for mode in ("truth", "vision"):
            for label, extra in (("", ()), (" +5 mm hysteresis", ("--config", str(hysteresis)))):
                events = replay(run.log_path, mode, *extra)
                depths = [round(e["invasion_depth_m"] * 1000, 1) for e in events][:6]
                print(f"  {x} {mode}{label}: {len(events)} {depths}")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "truth_vs_vision"))
