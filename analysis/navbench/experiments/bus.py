"""Isolated LCM buses: private network namespaces and supervised process groups.

Every run of navbench processes happens on a bus of its own: a private network namespace
whose loopback carries the multicast (docs/isolation.md). Nothing leaves the machine and
parallel runs cannot hear each other. Using the host's bus is an explicit choice
(``--host-bus``), never a silent fallback.

Inside the namespace, ``processes.ProcessGroup`` starts the run's processes, and
``quiet`` says who else is on the bus.
"""

from __future__ import annotations

import functools
import os
import subprocess
import sys
from typing import List, Sequence

# LCM's default URL with ttl=0: even if a namespace were missing, packets would not be
# routed off the host. Isolation still comes from the namespace, not from the ttl.
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
# The URL a run's processes get: 4 MB kernel receive buffers (capped by net.core.rmem_max,
# so asking costs nothing where it is lower). The lockstep has no retransmission, and
# with the default 208 kB 2 of 5 runs under hostile traffic lost a SIM_TRUTH or SYNC
# datagram and failed at the deadline; with 4 MB 6 of 6 completed (docs/reliability.md).
RUN_LCM_URL = DEFAULT_LCM_URL + "&recv_buf_size=4194304"
ENV_ISOLATED = "NAVBENCH_ISOLATED"
# A run's bus is split in two (docs/lockstep.md, "The uplink"): the channels only the
# simulator reads travel on a second URL, named by this variable, so the participants'
# sockets never wake for each other's SYNCs and commands. common/node's Bus routes them.
ENV_UPLINK = "NAVBENCH_UPLINK_URL"
UPLINK_CHANNELS = frozenset(("SYNC", "COMMANDS_BLUE", "COMMANDS_YELLOW", "SIM_CONTROL"))


def uplink_url(url: str) -> str:
    """The uplink beside a bus: the same group and options, the next UDP port. Only for a
    private namespace's bus, where nothing else holds that port."""
    head, sep, query = url.partition("?")
    host, colon, port = head.rpartition(":")
    if not colon or not port.isdigit():
        raise ValueError(f"'{url}' names no UDP port")
    return f"{host}:{int(port) + 1}{sep}{query}"


# The uplink of every run on a namespace's own bus (runner: RUN_LCM_URL split in two).
RUN_UPLINK_URL = uplink_url(RUN_LCM_URL)


class Publisher:
    """Publishes raw LCM messages on a bus, and on its uplink (`uplink`, an LCM URL; empty:
    the bus is not split) the channels that travel there: what node::Bus does for the C++
    processes."""

    def __init__(self, lc, uplink: str = ""):
        import lcm

        self.lc = lc
        self.uplink = lcm.LCM(uplink) if uplink else None

    def publish(self, channel: str, data: bytes) -> None:
        if self.uplink is not None and channel == "PROCESS_STATUS":
            # node::Bus does the same: the simulator reads statuses from the uplink, and the
            # recorder learns whose the uplink sender is from them.
            self.uplink.publish(channel, data)
        on_uplink = self.uplink is not None and channel in UPLINK_CHANNELS
        (self.uplink if on_uplink else self.lc).publish(channel, data)


class IsolationError(RuntimeError):
    """No private network namespace could be made, so nothing is run."""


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
    return namespace_prefix() + [sys.executable, "-m", "navbench", "bus", "exec", "--", *argv]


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


def run_in_new_namespace(command: Sequence[str]) -> None:
    """Replaces this process by `command` on a private bus of its own (``bus run``)."""
    wrapped = isolated_argv(command)
    os.execvp(wrapped[0], wrapped)


def exec_inside(command: Sequence[str]) -> None:
    """In the namespace isolated_argv made: loopback set up, then `command` replaces this
    process (``bus exec``, internal)."""
    if not in_private_namespace():
        raise IsolationError("'exec' must run inside a new network namespace; use 'run'")
    configure_loopback()
    os.environ[ENV_ISOLATED] = "1"
    os.environ.setdefault("LCM_DEFAULT_URL", DEFAULT_LCM_URL)
    os.execvp(command[0], command)
