"""Shared fixtures for the cross-process tests. Bus tests need a private network
namespace: ./navbench test runs pytest inside one (python -m navbench.bus run -- ...)."""

from __future__ import annotations

import pytest

from navbench import bus, paths


@pytest.fixture
def private_bus():
    """Asserts that this pytest runs on a private bus; tests never touch the host's."""
    if not bus.in_private_namespace():
        pytest.fail("bus tests must run in a private network namespace: use ./navbench test "
                    "or python -m navbench.bus run -- python -m pytest ...")
    bus.configure_loopback()
    return bus.DEFAULT_LCM_URL


@pytest.fixture
def binary():
    return paths.binary
