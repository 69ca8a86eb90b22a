"""Where the repository, the build, its programs, the lcm wheel's tools and navbench's
cache are. Shared by every part of the package; imports nothing heavy."""

from __future__ import annotations

import os
from pathlib import Path
from typing import List


def repo_root() -> Path:
    return Path(os.environ.get("NAVBENCH_ROOT", Path(__file__).resolve().parents[2]))


def build_dir() -> Path:
    return Path(os.environ.get("NAVBENCH_BUILD_DIR", repo_root() / "build"))


def binary(name: str) -> Path:
    """A program built by CMake (build/bin/NAME); a clear error if it is missing."""
    path = build_dir() / "bin" / name
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist; run ./navbench build")
    return path


def lcm_bin_dir() -> Path:
    """Where the lcm wheel keeps its real binaries (lcm-gen, lcm-logplayer, lcm-spy; the
    .venv/bin ones are wrappers)."""
    import lcm  # imported late: most callers need no LCM

    return (Path(lcm.__file__).resolve().parent.parent / "bin").resolve()


def cache_dir() -> Path:
    """navbench's own cache (the message types generated from the .lcm files):
    NAVBENCH_CACHE_DIR, else $XDG_CACHE_HOME/navbench, else ~/.cache/navbench."""
    chosen = os.environ.get("NAVBENCH_CACHE_DIR")
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "navbench"


def lcm_sources() -> List[Path]:
    """The .lcm files of the bus contract: the package's own (navbench/analysis/lcmtypes,
    the repository's lcmtypes/ in a checkout), else those under NAVBENCH_ROOT; [] if none."""
    for folder in (
        Path(__file__).resolve().parent / "analysis" / "lcmtypes",
        repo_root() / "lcmtypes",
    ):
        found = sorted(folder.glob("*.lcm"))
        if found:
            return found
    return []
