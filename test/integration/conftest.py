"""Shared fixtures for the cross-process tests. Bus tests need a private network
namespace: ./navbench test runs pytest inside one (python -m navbench bus run -- ...).

Every test here starts and ends on a quiet bus (`quiet_namespace`): no other process in
the namespace, no UDP socket on the LCM port, and (after the test) no multicast traffic. A
test that leaves a process running, an LCM subscriber open or something publishing fails
by name, instead of slowing down or disturbing the tests after it."""

from __future__ import annotations

import gc
import os
import signal
import time

import pytest
from navbench import paths
from navbench.experiments import bus, quiet

# How long the after-test check listens for stray multicast.
LISTEN_S = 0.2
# A process of the test may still be exiting when the test returns.
SETTLE_S = 3.0


# Python's multiprocessing starts one resource tracker per process that uses it (dask's
# local cluster does) and keeps it until that process ends: it is pytest's own helper, holds
# no socket and publishes nothing.
# The viewer's browser tests keep one headless Chromium (and Playwright's driver, which
# started it) for their module: a browser on the page's loopback HTTP server, no LCM.
BENIGN = ("multiprocessing.resource_tracker", "playwright/driver/", "/usr/lib/chromium/")


def _noise() -> list:
    residents = [r for r in quiet.residents() if not any(b in r.argv for b in BENIGN)]
    return [str(r) for r in residents] + quiet.lcm_sockets()


def _settled_noise() -> list:
    deadline = time.monotonic() + SETTLE_S
    while (noise := _noise()) and time.monotonic() < deadline:
        time.sleep(0.05)
    return noise


@pytest.fixture(autouse=True)
def quiet_namespace(request):
    if not bus.in_private_namespace():
        yield  # private_bus fails such a test by itself; the rest touch no bus
        return
    bus.configure_loopback()
    before = _settled_noise()
    if before:
        pytest.fail(
            f"the namespace is not quiet before {request.node.nodeid}: " + "; ".join(before),
            pytrace=False,
        )
    yield
    after = _settled_noise()
    heard = quiet.multicast_heard(LISTEN_S)
    if after or heard:
        left = after + ([f"multicast on {sorted(set(heard))}"] if heard else [])
        # This test fails; the ones after it still start on a quiet bus.
        for resident in quiet.residents():
            if not any(b in resident.argv for b in BENIGN):
                try:
                    os.kill(resident.pid, signal.SIGKILL)
                except OSError:
                    pass
        gc.collect()  # an LCM instance of the test's that only a reference cycle kept
        pytest.fail(
            f"{request.node.nodeid} left the namespace noisy: " + "; ".join(left), pytrace=False
        )


@pytest.fixture
def private_bus():
    """Asserts that this pytest runs on a private bus; tests never touch the host's."""
    if not bus.in_private_namespace():
        pytest.fail(
            "bus tests must run in a private network namespace: use ./navbench test "
            "or python -m navbench bus run -- python -m pytest ..."
        )
    bus.configure_loopback()
    return bus.DEFAULT_LCM_URL


@pytest.fixture
def binary():
    return paths.binary
