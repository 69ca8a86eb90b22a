"""Options and defaults shared by the command groups."""

from __future__ import annotations

import os
import time
from pathlib import Path


def add_bus_options(parser) -> None:
    parser.add_argument(
        "--host-bus",
        action="store_true",
        help="use the host's LCM bus instead of a private namespace",
    )


def enter_bus(args) -> None:
    """Moves this process onto a private bus, unless --host-bus says otherwise."""
    from navbench.experiments import bus

    bus.enter(getattr(args, "host_bus", False))


def default_jobs() -> int:
    """Worker processes for reading runs: the cores, at most 4."""
    return max(1, min(4, os.cpu_count() or 1))


def out_dir(args, default_name: str) -> Path:
    """--out, else runs/NAME-TIMESTAMP under the repository."""
    from navbench import paths

    if getattr(args, "out", None):
        return Path(args.out)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    return paths.repo_root() / "runs" / f"{default_name}-{stamp}"
