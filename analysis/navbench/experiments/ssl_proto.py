"""The league's messages in Python (ssl/proto, the same files the gateway is built from), for
test clients and tools that speak the protocols without the C++ gateway.

They come from the build (``BUILD/python-ssl``, written by ``protoc --python_out`` as part of
``./navbench build``), or, without a build, from the Debian ``protoc`` run on ``ssl/proto``
into navbench's cache (``paths.cache_dir()``), once per content of the files. protoc writes
modules that import each other by their bare names, so their folder goes on ``sys.path``.

    from navbench.experiments import ssl_proto
    pb = ssl_proto.load()
    packet = pb.ssl_vision_wrapper_pb2.SSL_WrapperPacket()
"""

from __future__ import annotations

import hashlib
import importlib
import os
import shutil
import subprocess
import sys
import tempfile
import types
from pathlib import Path
from typing import List, Optional

from navbench import paths

# Every module of ssl/proto, by the name protoc gives it.
MODULES = (
    "ssl_gc_common_pb2",
    "ssl_gc_geometry_pb2",
    "ssl_gc_game_event_pb2",
    "ssl_gc_referee_message_pb2",
    "ssl_simulation_config_pb2",
    "ssl_simulation_control_pb2",
    "ssl_simulation_error_pb2",
    "ssl_simulation_robot_control_pb2",
    "ssl_simulation_robot_feedback_pb2",
    "ssl_vision_detection_pb2",
    "ssl_vision_geometry_pb2",
    "ssl_vision_wrapper_pb2",
    "navbench_tasks_pb2",
)


class MissingProtoError(ImportError):
    """The Python modules can be neither found in a build nor generated."""


def proto_sources() -> List[Path]:
    return sorted((paths.repo_root() / "ssl" / "proto").glob("*.proto"))


def build_modules_dir() -> Optional[Path]:
    """BUILD/python-ssl when the build wrote every module there, else None."""
    folder = paths.build_dir() / "python-ssl"
    if all((folder / f"{name}.py").is_file() for name in MODULES):
        return folder
    return None


def generated_modules_dir() -> Path:
    """A cache folder with the modules protoc made from proto_sources(), made on first use
    (under a temporary name, then renamed: a concurrent caller never sees half of it)."""
    sources = proto_sources()
    protoc = shutil.which("protoc")
    if not sources or protoc is None:
        raise MissingProtoError(
            "no Python modules of ssl/proto in the build and "
            + ("no ssl/proto/*.proto" if not sources else "no protoc")
            + "; run ./navbench build (or apt-get install protobuf-compiler)"
        )
    digest = hashlib.sha256()
    for source in sources:
        digest.update(source.name.encode() + b"\0" + source.read_bytes() + b"\0")
    cache = paths.cache_dir()
    target = cache / f"sslproto-{digest.hexdigest()[:16]}"
    if all((target / f"{name}.py").is_file() for name in MODULES):
        return target
    cache.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".sslproto-", dir=cache))
    try:
        done = subprocess.run(
            [protoc, f"-I{sources[0].parent}", f"--python_out={work}", *map(str, sources)],
            capture_output=True,
            text=True,
            check=False,
        )
        if done.returncode != 0:
            raise MissingProtoError(f"protoc failed on ssl/proto: {done.stderr.strip()[-500:]}")
        try:
            os.rename(work, target)
        except OSError:
            if not (target / f"{MODULES[0]}.py").is_file():
                raise
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


_LOADED: Optional[types.SimpleNamespace] = None


def load() -> types.SimpleNamespace:
    """Every module of MODULES as an attribute (``load().ssl_vision_wrapper_pb2``)."""
    global _LOADED
    if _LOADED is None:
        folder = build_modules_dir() or generated_modules_dir()
        if str(folder) not in sys.path:
            sys.path.insert(0, str(folder))
        _LOADED = types.SimpleNamespace(**{name: importlib.import_module(name) for name in MODULES})
    return _LOADED
