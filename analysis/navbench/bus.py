"""Isolated LCM buses: private network namespaces and supervised process groups.

Every run of navbench processes happens on a bus of its own: a private network namespace
whose loopback carries the multicast (docs/isolation.md). Nothing leaves the machine and
parallel runs cannot hear each other. Using the host's bus is an explicit choice
(``--host-bus``), never a silent fallback.

Inside the namespace, :class:`ProcessGroup` starts named processes, watches them and
stops them all: SIGINT, a grace period, then SIGKILL, so no process is left behind.
"""

from __future__ import annotations

import argparse
import functools
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

# LCM's default URL with ttl=0: even if a namespace were missing, packets would not be
# routed off the host. Isolation still comes from the namespace, not from the ttl.
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
# The URL a run's processes get: 4 MB kernel receive buffers (capped by net.core.rmem_max,
# so asking costs nothing where it is lower). The lockstep has no retransmission, and
# with the default 208 kB 2 of 5 runs under hostile traffic lost a SIM_TRUTH or SYNC
# datagram and failed at the deadline; with 4 MB 6 of 6 completed (docs/reliability.md).
RUN_LCM_URL = DEFAULT_LCM_URL + "&recv_buf_size=4194304"
ENV_ISOLATED = "NAVBENCH_ISOLATED"


class IsolationError(RuntimeError):
    """No private network namespace could be made, so nothing is run."""


class ProcessFailure(RuntimeError):
    """A supervised process failed; the message names it and quotes its stderr."""


def interfaces() -> List[str]:
    """Network interfaces of this process's namespace (from /proc/self/net/dev)."""
    names = []
    with open("/proc/self/net/dev", encoding="ascii") as dev:
        for line in dev.readlines()[2:]:
            names.append(line.split(":", 1)[0].strip())
    return names


def in_private_namespace() -> bool:
    """True when loopback is this namespace's only interface, so multicast stays here."""
    return interfaces() == ["lo"]


@functools.lru_cache(maxsize=None)
def namespace_prefix() -> List[str]:
    """The unshare command that makes a private network namespace here.

    Root uses ``unshare --net``; other users need a user namespace as well
    (``unshare --net --map-root-user``). Raises IsolationError when neither works.
    """
    if os.geteuid() == 0:
        candidates = [["unshare", "--net"], ["unshare", "--net", "--map-root-user"]]
    else:
        candidates = [["unshare", "--net", "--map-root-user"]]
    errors = []
    for prefix in candidates:
        try:
            probe = subprocess.run(
                prefix + ["true"], capture_output=True, text=True, timeout=20, check=False
            )
        except (OSError, subprocess.TimeoutExpired) as error:
            errors.append(f"{' '.join(prefix)}: {error}")
            continue
        if probe.returncode == 0:
            return prefix
        errors.append(f"{' '.join(prefix)}: {probe.stderr.strip() or probe.returncode}")
    raise IsolationError(
        "cannot create a private network namespace, so the run would share the host's "
        "network; refusing. Tried: " + "; ".join(errors) + ". Run as root, enable user "
        "namespaces (sysctl kernel.unprivileged_userns_clone=1), or pass --host-bus to "
        "use the host's LCM bus on purpose."
    )


def configure_loopback() -> None:
    """Inside a fresh namespace: loopback up, multicast on, 224.0.0.0/4 routed to lo."""
    steps = [
        ["ip", "link", "set", "lo", "up"],
        ["ip", "link", "set", "lo", "multicast", "on"],
        ["ip", "route", "replace", "224.0.0.0/4", "dev", "lo"],
    ]
    for step in steps:
        done = subprocess.run(step, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            raise IsolationError(f"'{' '.join(step)}' failed: {done.stderr.strip()}")


def enter(host_bus: bool = False) -> None:
    """Moves this process onto a private bus (re-exec into a namespace, loopback set up),
    unless the user asked for the host's bus with --host-bus."""
    if host_bus:
        print("navbench: using the HOST's LCM bus (--host-bus)", file=sys.stderr)
        return
    reexec_isolated()
    configure_loopback()


def isolated_argv(argv: Sequence[str]) -> List[str]:
    """argv wrapped so that it runs in a new private namespace with loopback set up."""
    return namespace_prefix() + [sys.executable, "-m", "navbench.bus", "exec", "--", *argv]


def reexec_isolated() -> None:
    """Re-executes the current Python program inside a private namespace.

    Returns only when already inside one. Refuses to loop if the namespace could not be
    made private.
    """
    if in_private_namespace():
        return
    if os.environ.get(ENV_ISOLATED) == "1":
        raise IsolationError(
            "re-executed into a namespace that still has interfaces " + ", ".join(interfaces())
        )
    argv = isolated_argv([sys.executable, *_current_argv()])
    os.environ[ENV_ISOLATED] = "1"
    sys.stdout.flush()
    sys.stderr.flush()
    os.execvp(argv[0], argv)


def _current_argv() -> List[str]:
    """The argv that re-creates this Python process (python -m module keeps its -m)."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    if spec is not None and spec.name:
        return ["-m", spec.name.removesuffix(".__main__"), *sys.argv[1:]]
    return sys.argv


def lcm_bin_dir() -> Path:
    """Where the lcm wheel keeps its real binaries (the .venv/bin ones are wrappers)."""
    import lcm  # imported late: the bus helper itself needs no LCM

    return (Path(lcm.__file__).resolve().parent.parent / "bin").resolve()


@dataclass
class Supervised:
    name: str
    argv: List[str]
    popen: subprocess.Popen
    stderr_path: Path
    started_at: float = field(default_factory=time.monotonic)

    def tail(self, lines: int = 15) -> str:
        try:
            text = self.stderr_path.read_text(errors="replace")
        except OSError:
            return ""
        return "\n".join(text.splitlines()[-lines:])


def process_stat(pid: int) -> Optional[List[str]]:
    """The fields of /proc/PID/stat after the command name (state first, then ppid, pgrp,
    ...), or None when the process is gone. The name is skipped by its closing parenthesis:
    it may contain spaces."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as stat:
            return stat.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None


def process_state(pid: int) -> str:
    """ps's state letter of a process ("" when it is gone; "Z" for a zombie)."""
    fields = process_stat(pid)
    return fields[0] if fields else ""


# Every supervised process gets SIGTERM from the kernel if its supervisor dies (setpriv
# sets the parent-death signal, then execs the command, keeping its pid): a runner killed
# by anything, SIGKILL included, leaves no process of its run behind. Nodes take SIGTERM as
# a request to stop cleanly.
_PARENT_DEATH_PREFIX = ["setpriv", "--pdeathsig", "TERM"] if shutil.which("setpriv") else []


class ProcessGroup:
    """Named processes on one bus, each in its own process group, stopped together.

    Use as a context manager: leaving the block stops whatever still runs.
    """

    def __init__(self, log_dir: Path, env: Optional[Dict[str, str]] = None,
                 lcm_url: str = RUN_LCM_URL):
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env = dict(os.environ if env is None else env)
        self.env["LCM_DEFAULT_URL"] = lcm_url
        self.procs: Dict[str, Supervised] = {}

    def __enter__(self) -> "ProcessGroup":
        return self

    def __exit__(self, *exc) -> None:
        self.stop_all()

    def start(self, name: str, argv: Sequence[str], stdout=None) -> Supervised:
        if name in self.procs:
            raise ValueError(f"process name '{name}' already used in this group")
        stderr_path = self.log_dir / f"{name}.stderr"
        with open(stderr_path, "wb") as stderr:
            popen = subprocess.Popen(
                [*_PARENT_DEATH_PREFIX, *argv],
                stdin=subprocess.DEVNULL,
                stdout=stdout if stdout is not None else stderr,
                stderr=stderr,
                env=self.env,
                start_new_session=True,  # its own process group: we can signal all of it
            )
        proc = Supervised(name, list(argv), popen, stderr_path)
        self.procs[name] = proc
        return proc

    def failed(self) -> List[Supervised]:
        """Processes that have exited with a non-zero status."""
        return [p for p in self.procs.values() if p.popen.poll() not in (None, 0)]

    def wait(self, name: str, timeout_s: float, watch: Sequence[str] = ()) -> int:
        """Waits for `name` to exit; raises ProcessFailure if it or a watched one fails."""
        proc = self.procs[name]
        deadline = time.monotonic() + timeout_s
        while True:
            code = proc.popen.poll()
            if code is not None:
                return code
            for other in watch:
                other_code = self.procs[other].popen.poll()
                if other_code not in (None, 0):
                    # A watched process may only be reacting to the main one failing
                    # (participants leave when the simulator announces FAILED): give the
                    # main one a moment, and name it if it failed too.
                    try:
                        code = proc.popen.wait(timeout=2.0)
                    except subprocess.TimeoutExpired:
                        code = None
                    if code not in (None, 0):
                        raise ProcessFailure(self.describe_failure(proc, code))
                    raise ProcessFailure(self.describe_failure(self.procs[other], other_code))
            if time.monotonic() > deadline:
                raise ProcessFailure(f"{name} did not finish within {timeout_s:.0f} s")
            time.sleep(0.02)

    @staticmethod
    def describe_failure(proc: Supervised, code: int) -> str:
        how = f"was killed by signal {-code}" if code < 0 else f"exited with status {code}"
        tail = proc.tail()
        return f"{proc.name} {how}" + (f"; last lines of its stderr:\n{tail}" if tail else "")

    def stop(self, name: str, grace_s: float = 3.0) -> Optional[int]:
        return self._stop([self.procs[name]], grace_s)[name]

    def stop_all(self, grace_s: float = 3.0) -> Dict[str, Optional[int]]:
        return self._stop(list(self.procs.values()), grace_s)

    def _stop(self, procs: List[Supervised], grace_s: float) -> Dict[str, Optional[int]]:
        for proc in procs:
            if proc.popen.poll() is None:
                _signal_group(proc.popen.pid, signal.SIGINT)
        deadline = time.monotonic() + grace_s
        for proc in procs:
            try:
                proc.popen.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
        for proc in procs:
            # SIGKILL the whole group even after the leader exited: a child it left
            # behind (e.g. a wrapper's real binary) must not outlive the run.
            _signal_group(proc.popen.pid, signal.SIGKILL)
            try:
                proc.popen.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
        return {p.name: p.popen.returncode for p in procs}

    def leftovers(self) -> List[int]:
        """PIDs still alive in any of this group's process groups (should be empty)."""
        alive = []
        pgids = {p.popen.pid for p in self.procs.values()}
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            fields = process_stat(int(entry))
            if fields is None:
                continue
            state, pgid = fields[0], int(fields[2])
            if pgid in pgids and state != "Z":
                alive.append(int(entry))
        return alive


@dataclass(frozen=True)
class Resident:
    """A process of this network namespace other than the caller."""

    pid: int
    argv: str

    def __str__(self) -> str:
        return f"pid {self.pid} ({self.argv[:120]})"


def _netns() -> str:
    return os.readlink("/proc/self/ns/net")


def residents() -> List[Resident]:
    """Every live process that shares this process's network namespace (this process and
    its ancestors aside): on a private bus, whatever could still publish on it."""
    mine, skip = _netns(), set()
    pid = os.getpid()
    while pid > 1:  # this process and its ancestors (pytest, the namespace wrapper)
        skip.add(pid)
        fields = process_stat(pid)
        pid = int(fields[1]) if fields else 0
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) in skip:
            continue
        try:
            if os.readlink(f"/proc/{entry}/ns/net") != mine or process_state(int(entry)) in ("", "Z"):
                continue
            argv = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode(
                errors="replace").strip()
        except OSError:
            continue  # gone meanwhile, or not ours to look at
        found.append(Resident(int(entry), argv))
    return found


def lcm_sockets(port: int = 7667) -> List[str]:
    """The UDP sockets of this namespace bound to the LCM port, each with the process that
    holds it: a subscriber left open (an lcm.LCM of a test, say) keeps receiving, and a
    process holding one can still publish."""
    inodes = {}
    with open("/proc/self/net/udp", encoding="ascii") as table:
        for line in table.readlines()[1:]:
            fields = line.split()
            if len(fields) > 9 and int(fields[1].split(":")[1], 16) == port:
                inodes[fields[9]] = None
    if not inodes:
        return []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            for fd in os.listdir(f"/proc/{entry}/fd"):
                target = os.readlink(f"/proc/{entry}/fd/{fd}")
                if target.startswith("socket:[") and target[8:-1] in inodes:
                    inodes[target[8:-1]] = int(entry)
        except OSError:
            continue
    out = []
    for inode, pid in sorted(inodes.items()):
        owner = "no process" if pid is None else (
            "this process" if pid == os.getpid() else f"pid {pid}")
        out.append(f"UDP socket {inode} on port {port}, held by {owner}")
    return out


def multicast_heard(seconds: float, group: str = "239.255.76.67", port: int = 7667) -> List[str]:
    """Listens on the LCM group for `seconds`; the channels of whatever was heard (an LCM
    datagram names its channel after an 8-byte header)."""
    import socket
    import struct

    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((group, port))
        sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                        struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton("0.0.0.0")))
        heard = []
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            sock.settimeout(left)
            try:
                data = sock.recv(65536)
            except socket.timeout:
                break
            heard.append(data[8:].split(b"\0", 1)[0].decode(errors="replace")[:64])
        return heard
    finally:
        sock.close()


def _signal_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m navbench.bus",
        description="Run a command on a private LCM bus (a new network namespace).",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="make a private namespace and run COMMAND in it")
    run.add_argument("argv", nargs=argparse.REMAINDER)
    inner = sub.add_parser("exec", help="(inside a new namespace) set up lo, then exec")
    inner.add_argument("argv", nargs=argparse.REMAINDER)
    sub.add_parser("check", help="say whether a private namespace can be made here")
    args = parser.parse_args(argv)
    command = list(getattr(args, "argv", []))
    if command[:1] == ["--"]:
        command = command[1:]
    try:
        if args.command == "check":
            print("private namespaces via: " + " ".join(namespace_prefix()))
            return 0
        if not command:
            parser.error("no command given")
        if args.command == "run":
            wrapped = isolated_argv(command)
            os.execvp(wrapped[0], wrapped)
        if not in_private_namespace():
            raise IsolationError("'exec' must run inside a new network namespace; use 'run'")
        configure_loopback()
        os.environ[ENV_ISOLATED] = "1"
        os.environ.setdefault("LCM_DEFAULT_URL", DEFAULT_LCM_URL)
        os.execvp(command[0], command)
    except IsolationError as error:
        print(f"navbench: {error}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
