"""The uplink of a split bus (docs/lockstep.md, "The uplink"): its URL beside the bus's, and
the Python publisher's routing, which must match node::Bus's (common/node/src/bus.cpp)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from navbench import paths
from navbench.experiments import bus


def test_the_uplink_is_the_next_port_with_the_same_group_and_options():
    assert bus.uplink_url("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304") == (
        "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=4194304"
    )
    assert bus.uplink_url("udpm://239.255.76.67:9000") == "udpm://239.255.76.67:9001"
    assert bus.RUN_UPLINK_URL == bus.uplink_url(bus.RUN_LCM_URL)


@pytest.mark.parametrize("url", ["udpm://239.255.76.67", "memq://", "udpm://host:port?ttl=0"])
def test_a_url_without_a_port_has_no_uplink(url):
    with pytest.raises(ValueError, match="names no UDP port"):
        bus.uplink_url(url)


class _Recorder:
    def __init__(self):
        self.sent = []

    def publish(self, channel, data):
        self.sent.append((channel, data))


def _publisher(split: bool):
    out = bus.Publisher(_Recorder())
    if split:
        out.uplink = _Recorder()
    return out


def test_the_publisher_sends_what_the_simulator_reads_on_the_uplink_and_copies_statuses():
    out = _publisher(split=True)
    for channel in ("SYNC", "COMMANDS_BLUE", "VISION", "PROCESS_STATUS", "SIM_CONTROL"):
        out.publish(channel, channel.encode())
    assert [c for c, _ in out.uplink.sent] == [
        "SYNC",
        "COMMANDS_BLUE",
        "PROCESS_STATUS",
        "SIM_CONTROL",
    ]
    assert [c for c, _ in out.lc.sent] == ["VISION", "PROCESS_STATUS"]


def test_one_bus_gets_everything():
    out = _publisher(split=False)
    for channel in ("SYNC", "VISION", "PROCESS_STATUS"):
        out.publish(channel, b"x")
    assert [c for c, _ in out.lc.sent] == ["SYNC", "VISION", "PROCESS_STATUS"]


def test_python_and_cpp_agree_on_the_uplink_channels():
    source = Path(paths.repo_root(), "common", "node", "src", "bus.cpp").read_text()
    listed = re.search(r"kUplinkChannels = \{([^}]*)\}", source).group(1)
    assert set(re.findall(r'"([A-Z_]+)"', listed)) == bus.UPLINK_CHANNELS
