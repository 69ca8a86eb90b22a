"""Experiments: one run = the simulator, both planners, the referee, the coach and the real
navbench-record on one private bus, until the coach ends the scenario. A run leaves
``run.lcmlog``, ``recording.json`` (what the recorder got, by sender), ``manifest.json`` and
one stderr log per process in its directory.

``run_one`` must be called inside a private network namespace (it is what the CLI's
``navbench run`` does after re-executing itself into one). ``run_isolated`` starts a fresh
namespace for the run, which is what parallel runs use so that they never hear each other.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import hashlib
import json
import os
import platform
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from navbench import bus, paths, session

MANIFEST = "manifest.json"
LOG_NAME = session.LOG_NAME
# Planner names on the bus; the coach, referee and simulator use their own.
PARTICIPANTS = ("planner-blue", "planner-yellow", "referee", "coach")
# Free disk below this makes a run fail before it starts: a full disk mid-run would cut
# the log (about 1 MB per 10 s of sim time with telemetry).
MIN_FREE_BYTES = 200 * 1024 * 1024
# Less than this free after a failure: the disk filled up during the run.
DISK_FULL_BYTES = 64 * 1024


class RunError(RuntimeError):
    """A run that cannot start (bad input) or that failed; the message says why."""


@dataclass
class RunSpec:
    scenario: Path
    strategy: str
    seed: int
    out_dir: Path
    params: Optional[Path] = None  # strategy parameter YAML
    realism: Optional[str] = None  # overrides the scenario's preset
    deadline_ms: int = 5000  # lockstep deadline per frame, wall clock
    timeout_s: float = 3600.0  # wall clock for the whole run
    # Test hook for the failure handling: "kill:PROCESS@FRAME" SIGKILLs PROCESS's process
    # group, "stop:PROCESS@FRAME" SIGSTOPs it (so it misses its lockstep deadline), once the
    # runner has seen SIM_TRUTH frame FRAME on the bus. None in every real experiment.
    fault: Optional[str] = None
    # Test hook: more lockstep participants the simulator waits for, started by the caller
    # (the fuzz test's pacer, navbench fuzz --lockstep NAME). Empty in every real experiment.
    extra_participants: Tuple[str, ...] = ()

    def key(self) -> str:
        return f"{Path(self.scenario).stem}/{self.strategy}/seed{self.seed}"


# Every process a run starts, by the name used for its stderr log and in the manifest.
PROCESSES = (session.RECORDER, *PARTICIPANTS, "sim")
_FAULT_SIGNALS = {"kill": signal.SIGKILL, "stop": signal.SIGSTOP}
# A fault may also hit the runner itself (kill:runner@FRAME): the run's processes then get
# SIGTERM from the kernel (ProcessGroup's parent-death signal), and run_isolated, the
# runner's own parent, finishes the manifest it left at "running".
RUNNER = "runner"
# The fault trigger's lockstep participant name (only in a run with a fault).
FAULT_PARTICIPANT = "fault-trigger"


@dataclass(frozen=True)
class Fault:
    action: str  # "kill" or "stop"
    process: str
    frame: int


def parse_fault(text: Optional[str]) -> Optional[Fault]:
    """RunSpec.fault -> Fault; RunError on anything but ACTION:PROCESS@FRAME."""
    if text is None:
        return None
    match = re.fullmatch(r"(kill|stop):([a-z-]+)@(\d+)", text.strip())
    if not match:
        raise RunError(f"fault '{text}' is not ACTION:PROCESS@FRAME with ACTION kill or stop "
                       f"(e.g. kill:planner-blue@120)")
    action, process, frame = match.group(1), match.group(2), int(match.group(3))
    if process not in (*PROCESSES, RUNNER):
        raise RunError(f"fault '{text}': unknown process '{process}' "
                       f"(known: {', '.join((*PROCESSES, RUNNER))})")
    return Fault(action, process, frame)


@dataclass
class RunResult:
    spec: RunSpec
    ok: bool
    reason: str = ""
    manifest: Dict = field(default_factory=dict)
    skipped: bool = False


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 16), b""):
            digest.update(block)
    return digest.hexdigest()


def known_strategies() -> List[str]:
    done = subprocess.run([str(paths.binary("navbench-planner")), "--list-strategies"],
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RunError(f"navbench-planner --list-strategies failed: {done.stderr.strip()}")
    return done.stdout.split()


def load_scenario_header(path: Path) -> Dict:
    """The few scenario keys the runner needs; the coach validates the whole file."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError as error:
        raise RunError(f"{path}: not valid YAML: {error}") from None
    if not isinstance(data, dict):
        raise RunError(f"{path}: a scenario is a YAML mapping")
    return data


def finished(out_dir: Path) -> bool:
    manifest = Path(out_dir) / MANIFEST
    if not manifest.exists():
        return False
    try:
        return json.loads(manifest.read_text()).get("status") == "ok"
    except (OSError, json.JSONDecodeError):
        return False


def preflight(spec: RunSpec, force: bool, strategies: Optional[List[str]] = None) -> None:
    """Every check that can fail before a process starts; raises RunError."""
    scenario = Path(spec.scenario)
    if not scenario.is_file():
        raise RunError(f"scenario file {scenario} does not exist")
    names = strategies if strategies is not None else known_strategies()
    if spec.strategy not in names:
        raise RunError(f"unknown strategy '{spec.strategy}' (known: {', '.join(names)})")
    if spec.params is not None and not Path(spec.params).is_file():
        raise RunError(f"parameter file {spec.params} does not exist")
    if not spec.deadline_ms > 0 or not spec.timeout_s > 0:
        raise RunError(f"the lockstep deadline ({spec.deadline_ms} ms) and the run timeout "
                       f"({spec.timeout_s} s) must be positive")
    parse_fault(spec.fault)
    coach = subprocess.run([str(paths.binary("navbench-coach")), "--check", str(scenario)],
                           capture_output=True, text=True, check=False)
    if coach.returncode != 0:
        raise RunError((coach.stderr or coach.stdout).strip() or f"{scenario}: invalid scenario")
    out = Path(spec.out_dir)
    if finished(out) and not force:
        raise RunError(f"{out} holds a finished run; pass --force to run it again")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write-probe"
        probe.write_bytes(b"x")
        probe.unlink()
    except OSError as error:
        raise RunError(f"output directory {out} cannot be written: {error.strerror}") from None
    free = shutil.disk_usage(out).free
    if free < MIN_FREE_BYTES:
        raise RunError(f"only {free // (1024 * 1024)} MB free under {out}; a run needs "
                       f"{MIN_FREE_BYTES // (1024 * 1024)} MB")


def _git_revision() -> str:
    try:
        rev = subprocess.run(["git", "-C", str(paths.repo_root()), "rev-parse", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(paths.repo_root()), "status", "--porcelain",
                                "--untracked-files=no"], capture_output=True, text=True,
                               check=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _tool_versions() -> Dict[str, str]:
    """Python packages the run and its analysis depend on; the nodes' own versions come
    from their PROCESS_STATUS messages (see _node_versions)."""
    from importlib import metadata

    versions = {"python": platform.python_version()}
    for package in ("lcm", "numpy", "pandas", "dask", "distributed", "PyYAML"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            pass
    return versions


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def scenario_sim_options(scenario: Path) -> Dict[str, str]:
    """The simulator options matching the scenario (navbench-coach --print-sim-args)."""
    done = subprocess.run([str(paths.binary("navbench-coach")), "--scenario", str(scenario),
                           "--print-sim-args"], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RunError((done.stderr or done.stdout).strip() or f"{scenario}: invalid scenario")
    words = done.stdout.split()
    return {words[i].lstrip("-"): words[i + 1] for i in range(0, len(words) - 1, 2)}


def _argv(spec: RunSpec, sim_options: Dict[str, str]) -> Dict[str, List[str]]:
    division = ["--division", sim_options.get("division", "B")]
    limit_args: List[str] = []
    for key in ("vmax", "accel", "brake"):
        if key in sim_options:
            limit_args += [f"--{key}", sim_options[key]]
    planner_extra = ["--strategy", spec.strategy, "--seed", str(spec.seed), *division,
                     *limit_args]
    if spec.params is not None:
        planner_extra += ["--params", str(spec.params)]
    coach = [str(paths.binary("navbench-coach")), "--scenario", str(spec.scenario),
             "--seed", str(spec.seed), "--quiet"]
    if spec.realism:
        coach += ["--realism", spec.realism]
    return {
        "planner-blue": [str(paths.binary("navbench-planner")), "--team", "blue",
                         "--name", "planner-blue", *planner_extra],
        "planner-yellow": [str(paths.binary("navbench-planner")), "--team", "yellow",
                           "--name", "planner-yellow", *planner_extra],
        "referee": [str(paths.binary("navbench-referee")), "--participant-name", "referee",
                    *division],
        "coach": coach,
    }


def _sim_args(spec: RunSpec, sim_options: Dict[str, str]) -> List[str]:
    options = dict(sim_options)
    # The run's seed drives the vision noise; the scenario's seed made the scenario.
    options["seed"] = str(spec.seed)
    if spec.realism:
        options["realism"] = spec.realism
    args: List[str] = []
    for key, value in options.items():
        args += [f"--{key}", value]
    # The coach stops the simulator when the scenario is done; this is only a guard.
    return args + ["--duration-s", "100000", "--deadline-ms", str(spec.deadline_ms)]


class _Failure(bus.ProcessFailure):
    """A run-ending failure: the process to blame, what happened to it (`cause`), who
    noticed (`detected_by`: the process itself when it died, "sim" when the simulator's
    deadlines caught it, "runner" for the runner's own watchdogs) and the stderr tail."""

    def __init__(self, message: str, process: str = "", tail: str = "", cause: str = "",
                 detected_by: str = ""):
        super().__init__(message)
        self.process = process
        self.tail = tail
        self.cause = cause
        self.detected_by = detected_by


class _Interrupted(Exception):
    """SIGINT (Ctrl-C) or SIGTERM reached the runner."""


@contextlib.contextmanager
def _signals_deferred():
    """SIGINT and SIGTERM wait (blocked, pending) until the block is done, then act as
    usual: the manifest is never left half-made by a Ctrl-C."""
    blocked = {signal.SIGINT, signal.SIGTERM}
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, blocked)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class _StopRequests:
    """SIGINT and SIGTERM set a flag instead of raising at a random bytecode: the runner
    checks it between steps, so it is never interrupted between starting a process and
    recording it, and always gets to stop everything and write the manifest."""

    def __init__(self):
        self.signum: Optional[int] = None
        self._old: Dict[int, object] = {}

    def __enter__(self) -> "_StopRequests":
        # Signal handlers can only be set from the main thread; elsewhere (a thread of
        # some caller) KeyboardInterrupt is caught instead.
        if threading.current_thread() is threading.main_thread():
            for signum in (signal.SIGINT, signal.SIGTERM):
                self._old[signum] = signal.signal(signum, self._on_signal)
        return self

    def _on_signal(self, signum, _frame) -> None:
        self.signum = signum

    def check(self) -> None:
        if self.signum is not None:
            raise _Interrupted(f"interrupted by {signal.Signals(self.signum).name}"
                               + (" (Ctrl-C)" if self.signum == signal.SIGINT else ""))

    def __exit__(self, *exc) -> None:
        for signum, old in self._old.items():
            signal.signal(signum, old)


_FAILURE_WORDS = re.compile(r"error|fail|missed|deadline|abort|fatal|cannot|invalid", re.I)


# Exit statuses with a meaning for the blame (simulator/node/sim_node.cpp, common/node
# lockstep.hpp): the simulator names the process it caught, a participant's 2 says that the
# simulator failed or went silent, i.e. it is a consequence and not the cause.
SIM_DEADLINE_MISSED = 3
SIM_NOT_READY = 4
PARTICIPANT_SIM_GONE = 2
# The runner's own watchdog on the simulator, the one process nobody else watches: the
# simulator is silent for at most its lockstep deadline (waiting for SYNCs, the recorder's
# among them) before it fails by itself. A log that does not grow for twice that plus this
# grace means the simulator is hung.
HANG_GRACE_S = 5.0


def hang_after_s(spec: RunSpec) -> float:
    return 2 * spec.deadline_ms / 1000.0 + HANG_GRACE_S


def _how(code: int) -> str:
    if code < 0:
        try:
            return f"was killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"was killed by signal {-code}"
    return f"exited with status {code}"


def _telling_line(tail: str) -> str:
    """The line that says why: the last one that reports a failure (a node prints its
    summary after it), else the last line."""
    lines = [line.strip() for line in tail.splitlines() if line.strip()]
    verdicts = [line for line in lines if "run failed:" in line]  # navbench-sim's own
    telling = verdicts or [line for line in lines if _FAILURE_WORDS.search(line)]
    return (telling or lines or [""])[-1]


def _tails(*procs: bus.Supervised) -> str:
    out = ""
    for proc in procs:
        tail = proc.tail()
        if tail:
            out += f"\nlast lines of {proc.stderr_path.name}:\n{tail}"
    return out


def _describe(proc: bus.Supervised, code: int) -> _Failure:
    """`proc` ended by itself (or by a signal): it is the one to blame."""
    tail = proc.tail()
    last = _telling_line(tail)
    message = f"{proc.name} {_how(code)}" + (f": {last}" if last else " (its stderr is empty)")
    return _Failure(message + _tails(proc), proc.name, tail, _how(code).replace("was ", ""),
                    proc.name)


def _stopped_note(proc: bus.Supervised) -> str:
    # A hung process is usually blocked or spinning; one in state T was stopped by a
    # signal (SIGSTOP, Ctrl-Z): worth saying, it is the first thing to look for.
    return " (it is stopped: process state T)" if bus.process_state(proc.popen.pid) in ("T", "t") else ""


def _blame_sim(group: bus.ProcessGroup, code: int) -> _Failure:
    """The simulator failed. When it failed because it caught another process (a late
    participant, the recorder among them), that process is to blame; the
    simulator's own line follows as the evidence."""
    sim = group.procs["sim"]
    tail = sim.tail()
    said = f"sim {_how(code)}: {_telling_line(tail)}"
    # (culprit, cause: a fixed phrase a script can group by, detail for the message)
    culprit, cause, detail, alias = "", "", "", ""
    if code == SIM_DEADLINE_MISSED:
        found = re.search(r"participant\(s\) (.+?) missed the (\d+) ms deadline for frame (\d+)",
                          tail)
        if found:
            culprit, cause = found.group(1).split(", ")[0], "missed its lockstep deadline"
            detail = f" ({found.group(2)} ms, frame {found.group(3)}): hung or too slow"
    elif code == SIM_NOT_READY:
        found = re.search(r"participants not ready after \d+ ms: (.+)", tail)
        if found:
            culprit, cause = found.group(1).split(", ")[0].strip(), "never announced READY"
    proc = group.procs.get(culprit)
    if proc is None:  # the simulator's own failure (or one it did not explain)
        return _describe(sim, code)
    own = proc.popen.poll()
    if own not in (None, 0, PARTICIPANT_SIM_GONE):
        # It died, which is more precise than the simulator's "late".
        cause, first = _how(own).replace("was ", ""), f"{proc.name}{alias} {_how(own)}"
    else:
        first = f"{proc.name}{alias} {cause}{detail}{_stopped_note(proc)}"
    tails = _tails(sim, proc)
    return _Failure(f"{first}; {said}" + tails, proc.name, tails.strip(), cause, "sim")


def _sim_hung(group: bus.ProcessGroup, evidence: str) -> _Failure:
    sim = group.procs["sim"]
    others = [p for n, p in group.procs.items() if n != "sim"]
    return _Failure(f"sim hung: no progress{_stopped_note(sim)}: {evidence}"
                    + _tails(sim, *others), "sim", sim.tail(), "hung: no progress", "runner")


class _FaultTrigger:
    """Applies a RunSpec.fault at SIM_TRUTH frame `fault.frame`, exactly there: the trigger
    is a lockstep participant of the faulted run (FAULT_PARTICIPANT), so the simulator
    cannot run past the frame before the fault is applied, however slow this process is.
    It keeps syncing after the fault, so the only failure the run sees is the fault's."""

    def __init__(self, fault: Fault, group: bus.ProcessGroup):
        import lcm

        from navbench import msgs

        self.fault = fault
        self.group = group
        self.applied_at: Optional[int] = None
        self.started = False
        self.last_ready = 0.0
        self.nb = msgs.nbmsg
        self.lc = lcm.LCM(group.env["LCM_DEFAULT_URL"])
        self.subscription = self.lc.subscribe("SIM_TRUTH", self._on_truth)
        self.subscription.set_queue_capacity(0)

    def _on_truth(self, _channel: str, data: bytes) -> None:
        if len(data) < 24:
            return
        utime, frame = struct.unpack_from(">qq", data, 8)
        self.started = True
        if self.applied_at is None and frame >= self.fault.frame:
            self.applied_at = frame
            if self.fault.process == RUNNER:
                os.kill(os.getpid(), _FAULT_SIGNALS[self.fault.action])
            target = self.group.procs[self.fault.process]
            try:
                os.killpg(target.popen.pid, _FAULT_SIGNALS[self.fault.action])
            except ProcessLookupError:
                pass
        sync = self.nb.sync_t()
        sync.utime, sync.frame_number, sync.participant = utime, frame, FAULT_PARTICIPANT
        self.lc.publish("SYNC", sync.encode())

    def wait(self, timeout_s: float) -> None:
        """Handles every frame queued (announcing READY until the first one)."""
        if not self.started and time.monotonic() - self.last_ready > 0.1:
            ready = self.nb.process_status_t()
            ready.participant, ready.state = FAULT_PARTICIPANT, ready.STATE_READY
            ready.version, ready.config_hash, ready.detail = "", "", "fault trigger"
            self.lc.publish("PROCESS_STATUS", ready.encode())
            self.last_ready = time.monotonic()
        if self.lc.handle_timeout(max(1, int(timeout_s * 1000))) > 0:
            while self.lc.handle_timeout(0) > 0:
                pass

    def close(self) -> None:
        # Drop the LCM instance itself: an open subscriber keeps receiving every datagram
        # of the bus (its read thread wakes for each), and the subscription's handler (a
        # bound method) makes a cycle that only the garbage collector would break.
        self.lc.unsubscribe(self.subscription)
        self.subscription = None
        self.lc = None


def _supervise(group: bus.ProcessGroup, spec: RunSpec, stop: _StopRequests,
               trigger: Optional[_FaultTrigger], log_path: Path) -> None:
    """Returns when the simulator has exited 0; raises _Failure naming the process to
    blame, or _Interrupted.

    The simulator watches every participant (lockstep deadline), the recorder among them;
    the runner watches the simulator: it must exit, or keep the log growing.
    """
    sim = group.procs["sim"]
    watched = [p for n, p in group.procs.items() if n != "sim"]
    deadline = time.monotonic() + spec.timeout_s
    hang_s = hang_after_s(spec)
    last_size, last_growth = -1, time.monotonic()
    while True:
        stop.check()
        code = sim.popen.poll()
        if code is not None:
            if code != 0:
                raise _blame_sim(group, code)
            return
        for proc in watched:
            other = proc.popen.poll()
            # A participant exits 0 only once the simulator says STOPPING; the recorder
            # never leaves by itself.
            if other is None or (other == 0 and proc.name != session.RECORDER):
                continue
            if other < 0:
                # Killed by a signal (a crash, the OOM killer, an injected fault): no node
                # reacts to the simulator's failure that way, it exits with a status. The
                # first to die is blamed, even if the simulator fails right after it.
                raise _describe(proc, other)
            # An exit status may be a reaction to the simulator failing (a participant
            # leaves on its FAILED, the coach says the scenario is incomplete) or to it
            # going silent: give the simulator a moment, and blame it if it failed too.
            try:
                code = sim.popen.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                code = None
            if code not in (None, 0):
                raise _blame_sim(group, code)
            if code is None and proc.name != session.RECORDER and other == PARTICIPANT_SIM_GONE:
                waited = re.search(r"no frame from the simulator for (\d+) ms", proc.tail())
                raise _sim_hung(group, (
                    f"no SIM_TRUTH frame for {waited.group(1)} ms ({proc.name} stopped "
                    f"waiting and left with status {other}) and the simulator did not exit"
                    if waited else f"{proc.name} left with status {other}: "
                                   f"{_telling_line(proc.tail())}"))
            raise _describe(proc, other)
        now = time.monotonic()
        try:
            size = log_path.stat().st_size
        except OSError:
            size = -1
        if size != last_size:
            last_size, last_growth = size, now
        elif now - last_growth > hang_s:
            raise _sim_hung(group, f"the log did not grow for {hang_s:.1f} s (twice the "
                                   f"{spec.deadline_ms} ms lockstep deadline plus "
                                   f"{HANG_GRACE_S:.0f} s) and the simulator did not exit")
        if now > deadline:
            raise _Failure(f"the run did not finish within {spec.timeout_s:.0f} s of wall "
                           f"time (timeout_s); it was stopped at that point",
                           cause="timeout", detected_by="runner")
        if trigger is not None:
            trigger.wait(0.02)
        else:
            time.sleep(0.02)


def _continue_stopped(group: bus.ProcessGroup) -> None:
    """A stopped process (SIGSTOP, Ctrl-Z) would sit on the SIGINT of stop_all until the
    SIGKILL; continued first, it handles the SIGINT and closes its files (the recorder its
    log)."""
    for proc in group.procs.values():
        if proc.popen.poll() is None and bus.process_state(proc.popen.pid) in ("T", "t"):
            try:
                os.killpg(proc.popen.pid, signal.SIGCONT)
            except (ProcessLookupError, PermissionError):
                pass


def _inspect_log(log_path: Path, pids: Sequence[int]) -> Dict:
    """One pass over the log: events per channel, SIM_TRUTH frame numbers, and the version
    and config hash each of our processes (by pid) announced in PROCESS_STATUS."""
    import warnings

    from navbench import logs, msgs

    channels: Dict[str, int] = {}
    frames = set()
    nodes: Dict[str, Dict] = {}
    problems: List[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            for channel, _utime, data in logs.iter_events(log_path):
                channels[channel] = channels.get(channel, 0) + 1
                if channel == "SIM_TRUTH" and len(data) >= 24:
                    frames.add(struct.unpack_from(">q", data, 16)[0])
                elif channel == "PROCESS_STATUS":
                    status = msgs.decode(data)
                    # Anything decodable may arrive on the channel (a fuzzer's wrong type):
                    # only a process_status_t from one of this run's pids counts.
                    if (status is not None and type(status).__name__ == "process_status_t"
                            and status.pid in pids):
                        nodes.setdefault(status.participant, {}).update(
                            version=status.version, config_hash=status.config_hash,
                            pid=status.pid)
        except logs.LogError as error:
            problems.append(str(error))
    problems.extend(str(w.message) for w in caught)
    return {"channels": channels, "frames": frames, "nodes": nodes, "problems": problems}


def _strategy_defaults(strategy: str) -> Optional[str]:
    done = subprocess.run([str(paths.binary("navbench-planner")), "--strategy", strategy,
                           "--print-defaults"], capture_output=True, text=True, check=False)
    return done.stdout if done.returncode == 0 else None


def _write_manifest(out: Path, manifest: Dict) -> None:
    tmp = out / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, out / MANIFEST)  # a reader never sees half a manifest


def run_one(spec: RunSpec, force: bool = False, quiet: bool = False) -> RunResult:
    """Runs one experiment on the current (private) bus; never raises for a failed run.

    Bad input raises RunError before any process starts. Once processes run, every way out
    (success, a process failing or missing its deadline, the wall-clock timeout, SIGINT or
    SIGTERM) stops them all (SIGINT, grace, SIGKILL), checks none is left and writes the
    manifest.
    """
    if not bus.in_private_namespace():
        raise bus.IsolationError("navbench run must run in a private network namespace")
    preflight(spec, force)
    fault = parse_fault(spec.fault)
    out = Path(spec.out_dir)
    header = load_scenario_header(Path(spec.scenario))
    log_path = out / LOG_NAME
    summary_path = out / "sim_summary.json"
    recording_path = out / session.RECORDING_NAME
    for stale in (log_path, summary_path, recording_path, out / MANIFEST,
                  *(out / f"{name}.stderr" for name in PROCESSES)):
        stale.unlink(missing_ok=True)
    sim_options = scenario_sim_options(Path(spec.scenario))
    argv = _argv(spec, sim_options)
    sim_argv = [str(paths.binary("navbench-sim")), "--participants",
                ",".join([*PARTICIPANTS, session.RECORDER, *spec.extra_participants,
                          *([FAULT_PARTICIPANT] if fault is not None else [])]),
                "--summary-json", str(summary_path),
                *_sim_args(spec, sim_options)]
    recorder_argv = session.recorder_argv(log_path, recording_path)
    argv = {session.RECORDER: recorder_argv, **argv, "sim": sim_argv}
    manifest: Dict = {
        "status": "running",
        "reason": "",
        "scenario": str(header.get("name", Path(spec.scenario).stem)),
        "scenario_file": str(spec.scenario),
        "scenario_sha256": _sha256(Path(spec.scenario)),
        "strategy": spec.strategy,
        "strategy_params_file": str(spec.params) if spec.params else None,
        "strategy_params": Path(spec.params).read_text() if spec.params else None,
        "strategy_defaults": _strategy_defaults(spec.strategy),
        "seed": spec.seed,
        "scenario_seed": header.get("seed"),
        "realism": spec.realism or sim_options.get("realism") or header.get("realism"),
        "division": sim_options.get("division", "B"),
        # the lower-bound metric's limits (metrics.DEFAULT_LIMITS keys)
        "limits": {"vmax": float(sim_options.get("vmax", 3.0)),
                   "amax": float(sim_options.get("accel", 3.0)),
                   "brake": float(sim_options.get("brake", 3.0))},
        "deadline_ms": spec.deadline_ms,
        "timeout_s": spec.timeout_s,
        "fault": spec.fault,
        "git_revision": _git_revision(),
        "tools": _tool_versions(),
        "host": platform.node(),
        "started": _now(),
        "log": LOG_NAME,
        "argv": argv,
    }
    # Written before anything starts: a runner that is itself killed leaves "running".
    _write_manifest(out, manifest)
    started = time.monotonic()
    cpu_before = resource.getrusage(resource.RUSAGE_CHILDREN)
    failure: Optional[_Failure] = None
    interrupted = ""
    trigger: Optional[_FaultTrigger] = None
    group = bus.ProcessGroup(out)
    with _StopRequests() as stop:
        try:
            session.wait_for_recorder(log_path, group.start(session.RECORDER, recorder_argv))
            stop.check()
            for name in PARTICIPANTS:
                group.start(name, argv[name])
            stop.check()
            if fault is not None:
                trigger = _FaultTrigger(fault, group)
            group.start("sim", sim_argv)
            _supervise(group, spec, stop, trigger, log_path)
            # The simulator has stopped; the participants leave on its STOPPING.
            leave_by = time.monotonic() + 20.0
            for name in PARTICIPANTS:
                proc = group.procs[name]
                while proc.popen.poll() is None and time.monotonic() < leave_by:
                    stop.check()
                    time.sleep(0.02)
                code = proc.popen.poll()
                if code is None:
                    raise _Failure(f"{name} did not exit within 20 s after the simulator "
                                   f"stopped", name, proc.tail(), "hung", "runner")
                if code != 0:
                    raise _describe(proc, code)
        except _Failure as error:
            failure = error
        except bus.ProcessFailure as error:  # wait_for_recorder
            recorder = group.procs.get(session.RECORDER)
            failure = _Failure(str(error), session.RECORDER,
                               recorder.tail() if recorder else "", "never joined the bus",
                               "runner")
        except _Interrupted as error:
            interrupted = str(error)
        except KeyboardInterrupt:  # not the main thread: no handler of ours
            interrupted = "interrupted by SIGINT (Ctrl-C)"
        finally:
            if trigger is not None:
                trigger.close()
            # The recorder is stopped last and takes in the others' final PROCESS_STATUS
            # before it closes the log; the signal flag above keeps a second Ctrl-C from
            # cutting this short.
            _continue_stopped(group)
            codes = session.stop_recorder_last(group)
            leftovers = group.leftovers()
    # A Ctrl-C from here on waits until the manifest is written (it is the run's record).
    with _signals_deferred():
        try:
            reason = interrupted or (str(failure) if failure else "")
            if failure is not None:
                try:
                    free = shutil.disk_usage(out).free
                except OSError:
                    free = None
                if free is not None and free < DISK_FULL_BYTES:
                    # the failed process's own stderr may be empty: it is on the same full disk
                    first, _, rest = reason.partition("\n")
                    reason = (f"{first}: the disk under {out} is full ({free // 1024} kB free, "
                              f"No space left on device)" + (f"\n{rest}" if rest else ""))
            summary = {}
            if summary_path.exists():
                try:
                    summary = json.loads(summary_path.read_text())
                except (OSError, json.JSONDecodeError):
                    summary = {}
            if leftovers and not reason:
                reason = f"processes left after the run: {leftovers}"
            pids = [proc.popen.pid for proc in group.procs.values()]
            seen = _inspect_log(log_path, pids) if log_path.exists() else {
                "channels": {}, "frames": set(), "nodes": {}, "problems": [f"{log_path}: no log"]}
            published = int(summary.get("frames") or (max(seen["frames"]) + 1 if seen["frames"] else 0))
            missing = [k for k in range(published) if k not in seen["frames"]]
            recording = session.account(
                session.read_recording(recording_path) or {},
                {proc.popen.pid: name for name, proc in group.procs.items()},
                ended_cleanly=[name for name, code in codes.items() if code == 0])
            if not reason and (recording.problems or missing):
                # The record is the run's result: a run whose own messages are not all in it
                # has no result, however cleanly its processes ended.
                reason = ("the recording lacks messages of the run's own processes: "
                          + "; ".join(recording.problems or
                                      [f"{len(missing)} SIM_TRUTH frame(s), first {missing[:5]}"]))
            wall = time.monotonic() - started
            cpu_after = resource.getrusage(resource.RUSAGE_CHILDREN)
            # CPU of every process of the run (the reaped children of this runner): against the
            # wall time it says whether the run was CPU-bound.
            cpu_s = (cpu_after.ru_utime - cpu_before.ru_utime) + (cpu_after.ru_stime - cpu_before.ru_stime)
            sim_time = summary.get("sim_time_s")
            manifest.update({
                "status": "failed" if reason else "ok",
                "reason": reason,
                "interrupted": bool(interrupted),
                # who is to blame, what happened to it, and who noticed (see _Failure)
                "failed_process": failure.process if failure else None,
                "failure_cause": failure.cause if failure else None,
                "detected_by": failure.detected_by if failure else None,
                "stderr_tail": failure.tail if failure else None,
                "ended": _now(),
                "wall_time_s": round(wall, 3),
                "sim_time_s": sim_time,
                "real_time_factor": round(sim_time / wall, 2) if sim_time and wall > 0 else None,
                "cpu_s": round(cpu_s, 3),
                "log_bytes": log_path.stat().st_size if log_path.exists() else 0,
                "frames": summary.get("frames"),
                "exit_codes": codes,
                "processes": {name: {"pid": proc.popen.pid, "exit_code": codes.get(name),
                                     "stderr": proc.stderr_path.name}
                              for name, proc in group.procs.items()},
                "leftover_pids": leftovers,
                "fault_applied_at_frame": trigger.applied_at if trigger is not None else None,
                "channels": seen["channels"],
                "node_versions": seen["nodes"],
                "log_problems": seen["problems"],
                "missing_truth_frames": len(missing),
                "recording": recording.as_dict(),
                "rejected_inputs": summary.get("rejected", {}),
            })
            try:
                _write_manifest(out, manifest)
            except OSError as error:
                # A full disk: the run has failed already (or fails now); keep the reason rather
                # than lose it to a traceback. The previous manifest says "running", not "done".
                (out / (MANIFEST + ".tmp")).unlink(missing_ok=True)
                reason = (reason + "\n" if reason else "") + \
                    f"{out / MANIFEST} could not be written: {error.strerror}"
                manifest.update({"status": "failed", "reason": reason})
                print(f"navbench run {spec.key()}: {reason}", file=sys.stderr)
        except Exception as error:
            # A bug of the runner's own bookkeeping must not leave "running" behind.
            manifest.update(status="failed", ended=_now(),
                            reason=f"the runner failed while concluding the run: "
                                   f"{type(error).__name__}: {error}")
            _write_manifest(out, manifest)
            raise
    if not quiet:
        status = "ok" if not reason else "FAILED"
        print(f"navbench run {spec.key()}: {status} in {manifest['wall_time_s']:.1f} s wall, "
              f"{(sim_time or 0):.1f} s sim -> {out}", file=sys.stderr)
    return RunResult(spec, not reason, reason, manifest)


def run_isolated(spec: RunSpec, force: bool = False) -> RunResult:
    """Runs one experiment in a fresh private namespace (a child process).

    A finished run is skipped unless `force`. Never raises for a failed run: bad input
    found by the child comes back as a failed RunResult with the child's message.
    """
    manifest_path = Path(spec.out_dir) / MANIFEST
    if finished(spec.out_dir) and not force:
        manifest = json.loads(manifest_path.read_text())
        return RunResult(spec, True, "", manifest, skipped=True)
    before = manifest_path.stat().st_mtime_ns if manifest_path.exists() else None
    argv = [sys.executable, "-m", "navbench.runner", json.dumps(_spec_json(spec))]
    if force:
        argv.append("--force")
    # If our process dies (a dask worker closed by an interrupted matrix), the child gets
    # SIGINT and still stops its processes and writes its manifest.
    prefix = ["setpriv", "--pdeathsig", "INT"] if shutil.which("setpriv") else []
    child = subprocess.Popen(prefix + bus.isolated_argv(argv), stdin=subprocess.DEVNULL,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = child.communicate()
    except BaseException:
        # Our own caller is going away (Ctrl-C, a dask worker shutting down): the child
        # stops its processes and writes its manifest on SIGINT; wait for that.
        child.send_signal(signal.SIGINT)
        try:
            child.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            child.kill()
        raise
    message = (err or out).strip().splitlines()
    said = message[-1] if message else f"exit status {child.returncode}"
    if manifest_path.exists() and manifest_path.stat().st_mtime_ns != before:
        manifest = json.loads(manifest_path.read_text())
        if manifest.get("status") in ("ok", "failed"):
            return RunResult(spec, manifest["status"] == "ok", manifest.get("reason", ""),
                             manifest)
        # The child began the run but never finished its manifest (it died, or raised):
        # the run has failed, and its manifest says so and why, never "running".
        (Path(spec.out_dir) / "runner.stderr").write_text(err or "")
        manifest.update(status="failed", ended=_now(),
                        reason=f"the runner exited with status {child.returncode} before "
                               f"it finished the manifest: {said} (runner.stderr)")
        _write_manifest(Path(spec.out_dir), manifest)
        return RunResult(spec, False, manifest["reason"], manifest)
    # No manifest of this attempt: the child failed before the run (bad input).
    return RunResult(spec, False, said)


def _spec_json(spec: RunSpec) -> Dict:
    data = asdict(spec)
    return {k: (str(v) if isinstance(v, Path) else v) for k, v in data.items()}


def _spec_from_json(data: Dict) -> RunSpec:
    spec = RunSpec(**data)
    spec.scenario = Path(spec.scenario)
    spec.out_dir = Path(spec.out_dir)
    spec.params = Path(spec.params) if spec.params else None
    spec.extra_participants = tuple(spec.extra_participants)
    return spec


def main(argv: Optional[List[str]] = None) -> int:
    """Child entry of run_isolated: python -m navbench.runner SPEC_JSON [--force]."""
    args = list(sys.argv[1:] if argv is None else argv)
    force = "--force" in args
    args = [a for a in args if a != "--force"]
    spec = _spec_from_json(json.loads(args[0]))
    try:
        result = run_one(spec, force=force, quiet=True)
    except (RunError, bus.IsolationError, FileNotFoundError) as error:
        print(f"navbench run: error: {error}", file=sys.stderr)
        return 1
    return 0 if result.ok else 3


if __name__ == "__main__":
    sys.exit(main())
