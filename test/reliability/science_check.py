#!/usr/bin/env python3
"""Shows that a change of code left the science alone (issue 13): the same runs give
byte-identical SIM_TRUTH and the same tasks.csv, new columns aside.

    python3 test/reliability/science_check.py fingerprint RUNS_DIR OUT.json
    python3 test/reliability/science_check.py compare BEFORE.json RUNS_DIR

RUNS_DIR is what `./navbench demo --out RUNS_DIR` (or `matrix`) wrote: one directory per
run with its run.lcmlog, and tables/tasks.csv. The fingerprint holds, per run, the SHA-256
of its SIM_TRUTH payloads in log order and the number of frames, and the rows of
tasks.csv. `compare` exits 1 and names every difference; columns the new tasks.csv has
and the old one lacks are listed, not compared.
"""

from __future__ import annotations

import csv
import hashlib
import json
import sys
from pathlib import Path


def _events(log: Path):
    """(channel, payload) of every event of an LCM log, read with LCM's own reader."""
    import lcm

    events = lcm.EventLog(str(log), "r")
    while True:
        event = events.read_next_event()
        if event is None:
            return
        yield event.channel, event.data


def fingerprint(root: Path) -> dict:
    runs = {}
    for log in sorted(root.rglob("run.lcmlog")):
        digest = hashlib.sha256()
        frames = 0
        for channel, data in _events(log):
            if channel == "SIM_TRUTH":
                digest.update(data)
                frames += 1
        runs[str(log.parent.relative_to(root))] = {
            "sim_truth_sha256": digest.hexdigest(),
            "frames": frames,
        }
    tasks_csv = root / "tables" / "tasks.csv"
    with open(tasks_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    return {"runs": runs, "tasks": rows}


def compare(before: dict, after: dict) -> list:
    problems = []
    if before["runs"].keys() != after["runs"].keys():
        problems.append(f"runs differ: {sorted(before['runs'].keys() ^ after['runs'].keys())}")
    for run, old in before["runs"].items():
        new = after["runs"].get(run)
        if new is not None and new != old:
            problems.append(
                f"{run}: SIM_TRUTH differs ({old['frames']} frames before, "
                f"{new['frames']} after)"
            )
    old_rows, new_rows = before["tasks"], after["tasks"]
    old_cols = list(old_rows[0]) if old_rows else []
    new_cols = list(new_rows[0]) if new_rows else []
    missing = [c for c in old_cols if c not in new_cols]
    if missing:
        problems.append(f"tasks.csv lost columns {missing}")
    if len(old_rows) != len(new_rows):
        problems.append(f"tasks.csv has {len(new_rows)} rows, was {len(old_rows)}")
    for i, (old, new) in enumerate(zip(old_rows, new_rows)):
        changed = [c for c in old_cols if c in new and old[c] != new[c]]
        if changed:
            problems.append(
                f"tasks.csv row {i + 1} ({old.get('run')} task {old.get('task_id')}): "
                + ", ".join(f"{c} {old[c]!r} -> {new[c]!r}" for c in changed[:5])
            )
    added = [c for c in new_cols if c not in old_cols]
    if added:
        print(f"new tasks.csv columns (not compared): {', '.join(added)}")
    return problems


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) == 3 and args[0] == "fingerprint":
        Path(args[2]).write_text(json.dumps(fingerprint(Path(args[1])), indent=1) + "\n")
        print(f"fingerprint of {args[1]} -> {args[2]}")
        return 0
    if len(args) == 3 and args[0] == "compare":
        before = json.loads(Path(args[1]).read_text())
        after = fingerprint(Path(args[2]))
        problems = compare(before, after)
        for line in problems:
            print(line)
        print(
            f"{len(after['runs'])} runs, {len(after['tasks'])} tasks: "
            + ("identical science" if not problems else f"{len(problems)} difference(s)")
        )
        return 1 if problems else 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
