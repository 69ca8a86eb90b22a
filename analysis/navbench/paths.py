"""Where the repository, the build and its programs are."""

from __future__ import annotations

import os
from pathlib import Path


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
