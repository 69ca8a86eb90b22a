#!/usr/bin/env python3
"""Runs a command N times in a row, optionally under a bounded CPU hog, and reports how
many runs passed (docs/reliability.md, "Proof").

    python3 test/reliability/repeat_under_load.py --times 20 --hog -- ./navbench test

The hog is one busy loop per core (os.cpu_count()), each a child process that ends by
itself after --hog-limit-s and is killed when the repetitions end, whichever comes first:
nothing is left running. Each repetition's output goes to --log-dir/NN.log; the summary
line is "PASSED k of N" with the exit status and wall time of every repetition.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import signal
import subprocess
import sys
import time
from pathlib import Path


def _busy(limit_s: float) -> None:
    end = time.monotonic() + limit_s
    while time.monotonic() < end:
        pass


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--times", type=int, default=5, help="repetitions (default 5)")
    parser.add_argument("--hog", action="store_true", help="one busy loop per core meanwhile")
    parser.add_argument(
        "--hog-limit-s",
        type=float,
        default=4 * 3600,
        help="the hog ends by itself after this long (default 4 h)",
    )
    parser.add_argument(
        "--log-dir",
        default="runs/reliability",
        help="where each repetition's output goes (default runs/reliability)",
    )
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND ...")
    args = parser.parse_args(argv)
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command or args.times < 1:
        parser.error("give --times >= 1 and a command after --")
    log_dir = Path(args.log_dir)
    log_dir.mkdir(parents=True, exist_ok=True)
    hogs = []
    if args.hog:
        for _ in range(os.cpu_count() or 1):
            hog = multiprocessing.Process(target=_busy, args=(args.hog_limit_s,), daemon=True)
            hog.start()
            hogs.append(hog)
    results = []
    try:
        for index in range(args.times):
            log = log_dir / f"{index + 1:02d}.log"
            started = time.monotonic()
            with open(log, "wb") as out:
                code = subprocess.call(command, stdout=out, stderr=subprocess.STDOUT)
            wall = time.monotonic() - started
            results.append((code, wall))
            load = os.getloadavg()[0]
            print(
                f"run {index + 1}/{args.times}: exit {code} in {wall:.0f} s "
                f"(load {load:.1f}) -> {log}",
                flush=True,
            )
    finally:
        for hog in hogs:
            if hog.is_alive():
                os.kill(hog.pid, signal.SIGKILL)
            hog.join()
    passed = sum(1 for code, _ in results if code == 0)
    walls = sorted(wall for _, wall in results)
    print(
        f"PASSED {passed} of {len(results)} ({'with' if args.hog else 'without'} a hog of "
        f"{len(hogs)} busy loops); median wall {walls[len(walls) // 2]:.0f} s: "
        f"{' '.join(map(str, [c for c, _ in results]))}"
    )
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
