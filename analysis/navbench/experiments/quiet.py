"""Who else is on this bus: the processes sharing the network namespace, the sockets
bound to the LCM port, and any multicast heard. The tests use them to start and end on a
quiet bus (test/integration/conftest.py)."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import List

from navbench.experiments.processes import process_stat, process_state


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
            if os.readlink(f"/proc/{entry}/ns/net") != mine or process_state(int(entry)) in (
                "",
                "Z",
            ):
                continue
            argv = (
                Path(f"/proc/{entry}/cmdline")
                .read_bytes()
                .replace(b"\0", b" ")
                .decode(errors="replace")
                .strip()
            )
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
        owner = (
            "no process"
            if pid is None
            else ("this process" if pid == os.getpid() else f"pid {pid}")
        )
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
        sock.setsockopt(
            socket.IPPROTO_IP,
            socket.IP_ADD_MEMBERSHIP,
            struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton("0.0.0.0")),
        )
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
