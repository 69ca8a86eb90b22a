"""Shared fixtures of the analysis tests."""

from __future__ import annotations

import pytest


@pytest.fixture
def script():
    """A hand-made log under construction (logscript.Script)."""
    from logscript import Script

    return Script()
