"""Experiments: one run = the simulator, both planners, the referee, the coach and the real
navbench-record on one private bus, until the coach ends the scenario. A run leaves
``run.lcmlog``, ``recording.json`` (what the recorder got, by sender), ``manifest.json`` and
one stderr log per process in its directory.

``run_one`` must be called inside a private network namespace (it is what ``navbench run``
does after re-executing itself into one). ``run_isolated`` starts a fresh namespace for the
run, which is what parallel runs use so that they never hear each other. The steps live
in their own modules: prepare (checks and command lines), launch (start and stop),
supervise (the watch and Ctrl-C safety), blame (who failed) and manifest (the record).
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import resource
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Optional

from navbench.experiments import blame, bus, launch, manifest, prepare, processes, supervise
from navbench.experiments.faults import FaultTrigger
from navbench.experiments.spec import RunResult, RunSpec, SpecError

# The hidden CLI command run_isolated's child runs (navbench.cli.internal).
CHILD_COMMAND = "run-child"

# A run directory is run by one process at a time. A dask worker lost mid-run has its run
# re-run on another worker while the first attempt may still be stopping its processes
# (SIGINT from setpriv --pdeathsig); the two must not write the same files. The kernel
# releases an flock when its holder dies, and NFSv4 carries it between machines.
LOCK_NAME = ".navbench.lock"
LOCK_WAIT_S = 120.0


@contextlib.contextmanager
def exclusive(out: Path, wait_s: float = LOCK_WAIT_S):
    """Holds the run directory's lock, waiting up to `wait_s` for an earlier attempt to
    end; raises SpecError after that. A directory that cannot be made is left to the
    preflight, which says why."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        handle = open(out / LOCK_NAME, "a")  # noqa: SIM115 - held for the whole run
    except OSError:
        yield
        return
    with handle:
        deadline = time.monotonic() + wait_s
        while True:
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    raise SpecError(
                        f"{out} is being run by another process (it holds {LOCK_NAME}); "
                        f"waited {wait_s:.0f} s"
                    ) from None
                time.sleep(0.2)
        yield


def _play(prepared: prepare.Prepared) -> manifest.Outcome:
    """Starts the run's processes, watches them until the end, and stops them all, whatever
    happened; the outcome says how it ended."""
    if prepared.lcm_url:
        group = processes.ProcessGroup(prepared.out, lcm_url=prepared.lcm_url)
    else:
        group = processes.ProcessGroup(prepared.out)
        # On the namespace's own bus the uplink's port is free: split it (bus.ENV_UPLINK).
        group.env[bus.ENV_UPLINK] = bus.uplink_url(group.env["LCM_DEFAULT_URL"])
    outcome = manifest.Outcome(
        group, started=time.monotonic(), cpu_before=resource.getrusage(resource.RUSAGE_CHILDREN)
    )
    trigger = None
    with supervise.StopRequests() as stop:
        try:
            launch.start_recorder_and_participants(prepared, group, stop)
            if prepared.fault is not None:
                trigger = FaultTrigger(prepared.fault, group)
            launch.start_sim(prepared, group)
            supervise.supervise(group, prepared.spec, stop, trigger, prepared.log_path)
            supervise.wait_participants_left(group, stop)
        except blame.RunFailure as error:
            outcome.failure = error
        except processes.ProcessFailure as error:  # session.wait_for_recorder
            outcome.failure = blame.recorder_never_joined(group, error)
        except supervise.Interrupted as error:
            outcome.interrupted = str(error)
        except KeyboardInterrupt:  # not the main thread: no handler of ours
            outcome.interrupted = "interrupted by SIGINT (Ctrl-C)"
        finally:
            # The signal flag above keeps a second Ctrl-C from cutting this short.
            outcome.codes, outcome.leftovers = launch.shutdown(group, trigger)
            outcome.stopped = time.monotonic()
            outcome.fault_applied_at = trigger.applied_at if trigger is not None else None
    return outcome


def run_one(
    spec: RunSpec, force: bool = False, quiet: bool = False, lcm_url: Optional[str] = None
) -> RunResult:
    """Runs one experiment on the current (private) bus, or on `lcm_url` on the host's
    network (--simulator ssl only: it must reach the simulator); never raises for a failed
    run.

    Bad input raises SpecError before any process starts. Once processes run, every way out
    (success, a process failing or missing its deadline, the wall-clock timeout, SIGINT or
    SIGTERM) stops them all (SIGINT, grace, SIGKILL), checks none is left and writes the
    manifest.
    """
    if lcm_url is None and not bus.in_private_namespace():
        raise bus.IsolationError("navbench run must run in a private network namespace")
    if lcm_url is not None and spec.simulator != "ssl":
        raise bus.IsolationError("only --simulator ssl runs on the host's network")
    # checked first, so that bad input leaves no directory behind; again under the lock,
    # where an attempt that finished meanwhile is seen
    prepare.preflight(spec, force)
    with exclusive(Path(spec.out_dir)):
        prepared = prepare.prepare(spec, force)
        prepared.lcm_url = lcm_url
        record = manifest.initial(prepared)
        # Written before anything starts: a runner that is itself killed leaves "running".
        manifest.write(prepared.out, record)
        outcome = _play(prepared)
        # A Ctrl-C from here on waits until the manifest is written (the run's record).
        with supervise.signals_deferred():
            record = manifest.conclude(prepared, record, outcome)
    reason = record["reason"]
    if not quiet:
        status = "ok" if not reason else "FAILED"
        print(
            f"navbench run {spec.key()}: {status} in {record['wall_time_s']:.1f} s wall, "
            f"{(record.get('sim_time_s') or 0):.1f} s sim -> {prepared.out}",
            file=sys.stderr,
        )
    return RunResult(spec, not reason, reason, record)


def run_isolated(spec: RunSpec, force: bool = False) -> RunResult:
    """Runs one experiment in a fresh private namespace (a child process).

    A finished run is skipped unless `force`. Never raises for a failed run: bad input
    found by the child comes back as a failed RunResult with the child's message.
    """
    manifest_path = Path(spec.out_dir) / manifest.MANIFEST
    if manifest.finished(spec.out_dir) and not force:
        return RunResult(spec, True, "", json.loads(manifest_path.read_text()), skipped=True)
    before = manifest_path.stat().st_mtime_ns if manifest_path.exists() else None
    argv = [sys.executable, "-m", "navbench", CHILD_COMMAND, json.dumps(spec.to_json())]
    if force:
        argv.append("--force")
    # If our process dies (a dask worker closed by an interrupted matrix), the child gets
    # SIGINT and still stops its processes and writes its manifest.
    prefix = ["setpriv", "--pdeathsig", "INT"] if shutil.which("setpriv") else []
    child = subprocess.Popen(
        prefix + bus.isolated_argv(argv),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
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
        record = json.loads(manifest_path.read_text())
        if record.get("status") in ("ok", "failed"):
            return RunResult(spec, record["status"] == "ok", record.get("reason", ""), record)
        # The child began the run but never finished its manifest (it died, or raised):
        # the run has failed, and its manifest says so and why, never "running".
        (Path(spec.out_dir) / "runner.stderr").write_text(err or "")
        record.update(
            status="failed",
            ended=manifest.now(),
            reason=f"the runner exited with status {child.returncode} before "
            f"it finished the manifest: {said} (runner.stderr)",
        )
        manifest.write(Path(spec.out_dir), record)
        return RunResult(spec, False, record["reason"], record)
    # No manifest of this attempt: the child failed before the run (bad input).
    return RunResult(spec, False, said)


def mark_abandoned(spec: RunSpec, reason: str) -> None:
    """A run whose runner died with its dask worker: a manifest it left at "running" becomes
    a failed one that says why, once no process holds the run directory (an attempt that
    is still stopping, or the re-run dask started elsewhere, owns it until then)."""
    out = Path(spec.out_dir)
    path = out / manifest.MANIFEST
    if not path.exists():
        return
    try:
        # an attempt still stopping frees it within its shutdown grace; the matrix's
        # client does not wait longer than that
        with exclusive(out, wait_s=30.0):
            record = json.loads(path.read_text())
            if record.get("status") != "running":
                return
            record.update(status="failed", ended=manifest.now(), reason=reason)
            manifest.write(out, record)
    except (SpecError, OSError, ValueError):
        pass  # the directory is busy or unreadable: the next matrix call redoes the run


def run_child(spec_json: str, force: bool) -> int:
    """The child of run_isolated (``navbench run-child SPEC_JSON [--force]``, on the private
    bus the parent made): 0 when the run is ok, 3 when it failed; bad input raises."""
    result = run_one(RunSpec.from_json(json.loads(spec_json)), force=force, quiet=True)
    return 0 if result.ok else 3
