"""``navbench soak --minutes N``: demo runs with new seeds, back to back, until the time is
up.

After each run it records the run's outcome, the peak resident memory (VmHWM) of every
process of the run, the soak process's own open file descriptors and resident memory, and
any process of the run still alive. A failed run, a leftover process, a growing number of
open files or a per-process peak memory that grows from run to run is a failure.

Memory growth is judged per process name, comparing the median peak of the first third of
the runs with that of the last third: more than GROWTH_FRACTION and GROWTH_MIN_KB more is a
failure. Peaks differ a little between seeds (other paths, other obstacle sets), hence the
margin; a leak of a few kB per run would need a longer soak to show.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

GROWTH_FRACTION = 0.10
GROWTH_MIN_KB = 4096
SAMPLE_PERIOD_S = 0.05
# The processes of a run, by the name _proc_name gives them. Short-lived helpers (the
# runner's `navbench-coach --print-sim-args`, forks of this Python before their exec) are
# not tracked: a fork briefly shows this process's own memory.
RUN_PROCESSES = frozenset(
    {
        "navbench-record",
        "navbench-sim",
        "planner-blue",
        "planner-yellow",
        "referee",
        "navbench-coach",
    }
)


def _proc_name(pid: int) -> Optional[str]:
    """A stable name for one of the run's processes (planner-blue, navbench-sim, ...)."""
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return None
    argv = [a.decode(errors="replace") for a in argv if a]
    if not argv:
        return None
    for flag in ("--name", "--participant-name"):
        if flag in argv[:-1]:
            return argv[argv.index(flag) + 1]
    return Path(argv[0]).name


def _status_kb(pid: int, key: str) -> Optional[int]:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return int(line.split()[1])
    except (OSError, ValueError):
        return None
    return None


def _descendants(root: int) -> List[int]:
    """Every live process below `root` (by PPid), read from /proc."""
    parents: Dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            for line in Path(f"/proc/{entry}/status").read_text().splitlines():
                if line.startswith("PPid:"):
                    parents[int(entry)] = int(line.split()[1])
                    break
        except OSError:
            continue
    out, frontier = [], [root]
    while frontier:
        parent = frontier.pop()
        kids = [pid for pid, ppid in parents.items() if ppid == parent]
        out.extend(kids)
        frontier.extend(kids)
    return out


class PeakSampler:
    """Samples VmHWM (the kernel's peak RSS) of every descendant while a run goes on."""

    def __init__(self, root: int):
        self.root = root
        self.peaks_kb: Dict[str, int] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def __enter__(self) -> "PeakSampler":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()

    def _loop(self) -> None:
        while not self._stop.is_set():
            for pid in _descendants(self.root):
                name = _proc_name(pid)
                hwm = _status_kb(pid, "VmHWM")
                if name in RUN_PROCESSES and hwm is not None:
                    self.peaks_kb[name] = max(self.peaks_kb.get(name, 0), hwm)
            self._stop.wait(SAMPLE_PERIOD_S)


@dataclass
class RunRecord:
    seed: int
    ok: bool
    reason: str
    wall_s: float
    peaks_kb: Dict[str, int]
    open_fds: int
    soak_rss_kb: int
    leftovers: List[int] = field(default_factory=list)


def _median(values: Sequence[int]) -> float:
    return float(statistics.median(values)) if values else 0.0


def growth(records: Sequence[RunRecord]) -> Dict[str, Dict[str, float]]:
    """Per process: the median peak of the first and the last third of the runs."""
    third = max(1, len(records) // 3)
    names = sorted({n for r in records for n in r.peaks_kb} | {"soak (this process)"})
    out = {}
    for name in names:

        def peak(r: RunRecord, name: str = name) -> Optional[int]:
            return r.soak_rss_kb if name == "soak (this process)" else r.peaks_kb.get(name)

        first = [p for p in (peak(r) for r in records[:third]) if p is not None]
        last = [p for p in (peak(r) for r in records[-third:]) if p is not None]
        if first and last:
            out[name] = {
                "first_kb": _median(first),
                "last_kb": _median(last),
                "max_kb": float(max(first + last)),
            }
    return out


def judge(records: Sequence[RunRecord]) -> List[str]:
    """The soak's failures, one line each (empty: the soak passed)."""
    problems = [
        f"run seed {r.seed}: {r.reason.splitlines()[0] if r.reason else 'failed'}"
        for r in records
        if not r.ok
    ]
    problems += [f"run seed {r.seed}: processes left {r.leftovers}" for r in records if r.leftovers]
    if len(records) >= 3:
        for name, g in growth(records).items():
            grew = g["last_kb"] - g["first_kb"]
            if grew > GROWTH_MIN_KB and grew > GROWTH_FRACTION * g["first_kb"]:
                problems.append(
                    f"{name}: peak memory grew from {g['first_kb']:.0f} kB to "
                    f"{g['last_kb']:.0f} kB over the soak"
                )
        fds = [r.open_fds for r in records]
        if fds[-1] > fds[0] + 2:
            problems.append(f"open files of the soak process grew from {fds[0]} to {fds[-1]}")
    return problems


def soak(
    minutes: float,
    out_root: Path,
    scenario: Path,
    strategy: str,
    first_seed: int,
    max_runs: Optional[int] = None,
    progress: bool = True,
) -> Dict:
    from navbench.experiments import runner
    from navbench.experiments.spec import RunSpec

    out_root = Path(out_root)
    out_root.mkdir(parents=True, exist_ok=True)
    records: List[RunRecord] = []
    end = time.monotonic() + minutes * 60.0
    seed = first_seed
    me = os.getpid()
    while time.monotonic() < end and (max_runs is None or len(records) < max_runs):
        started = time.monotonic()
        with PeakSampler(me) as sampler:
            spec = RunSpec(Path(scenario), strategy, seed, out_root / f"seed{seed}")
            result = runner.run_one(spec, force=True, quiet=True)
        leftovers = sorted(set(result.manifest.get("leftover_pids", [])) | set(_descendants(me)))
        record = RunRecord(
            seed=seed,
            ok=result.ok,
            reason=result.reason,
            wall_s=round(time.monotonic() - started, 3),
            peaks_kb=dict(sorted(sampler.peaks_kb.items())),
            open_fds=len(os.listdir("/proc/self/fd")),
            soak_rss_kb=_status_kb(me, "VmRSS") or 0,
            leftovers=leftovers,
        )
        records.append(record)
        if progress:
            print(
                f"soak run {len(records)} seed {seed}: {'ok' if record.ok else 'FAILED'} "
                f"{record.wall_s:.1f} s, fds {record.open_fds}, peaks "
                + ", ".join(f"{k} {v // 1024} MB" for k, v in record.peaks_kb.items()),
                file=sys.stderr,
            )
        seed += 1
    problems = judge(records)
    summary = {
        "minutes": minutes,
        "scenario": str(scenario),
        "strategy": strategy,
        "runs": len(records),
        "failures": sum(not r.ok for r in records),
        "problems": problems,
        "growth": growth(records),
        "runs_detail": [asdict(r) for r in records],
    }
    (out_root / "soak.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    return summary
