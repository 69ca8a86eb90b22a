"""The bus contract's Python types (package ``nbmsg``), with or without a C++ build.

The C++ build generates them into ``BUILD/python``; the analysis must also work where
there is only this package and a log. So the types come from:

1. the build (``NAVBENCH_BUILD_DIR``, default ``build/``) when it has them: the binaries
   and the types of one build speak the same contract;
2. otherwise the lcm wheel's own ``lcm-gen --python`` run on the package's ``.lcm`` files
   (``navbench/analysis/lcmtypes``, the repository's ``lcmtypes/``) into navbench's cache
   (``paths.cache_dir()``), once per content of those files and lcm version.

Importing this module puts the chosen folder first on ``sys.path``, so a plain
``import nbmsg`` after it gets the same types. It also maps fingerprints to types and
decodes any message.
"""

from __future__ import annotations

import hashlib
import importlib
import os
import pkgutil
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Dict, List, Optional, Type

from navbench import paths


class MissingTypesError(ImportError):
    """The message types can be neither found in a build nor generated."""


def build_types_dir() -> Optional[Path]:
    """BUILD/python when the build generated the types there, else None."""
    folder = paths.build_dir() / "python"
    return folder if (folder / "nbmsg").is_dir() else None


def _sources_key(sources: List[Path]) -> str:
    from importlib import metadata

    digest = hashlib.sha256(metadata.version("lcm").encode())
    for source in sources:
        digest.update(source.name.encode() + b"\0" + source.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def generated_types_dir() -> Path:
    """A folder holding nbmsg generated from lcm_sources(), made on first use.

    Generated under a temporary name and renamed into place, so a concurrent caller
    (parallel analysis workers) never sees half a package."""
    sources = paths.lcm_sources()
    if not sources:
        raise MissingTypesError(
            "no .lcm files in the package (navbench/analysis/lcmtypes) "
            f"or under {paths.repo_root() / 'lcmtypes'}"
        )
    cache = paths.cache_dir()
    target = cache / f"lcmtypes-{_sources_key(sources)}"
    if (target / "nbmsg" / "__init__.py").is_file():
        return target
    try:
        cache.mkdir(parents=True, exist_ok=True)
        work = Path(tempfile.mkdtemp(prefix=".lcmtypes-", dir=cache))
    except OSError as error:
        raise MissingTypesError(
            f"cannot write the generated message types under {cache} "
            f"({error.strerror}); set NAVBENCH_CACHE_DIR"
        ) from None
    try:
        done = subprocess.run(
            [
                str(paths.lcm_bin_dir() / "lcm-gen"),
                "--python",
                "--ppath",
                str(work),
                *map(str, sources),
            ],
            capture_output=True,
            text=True,
            check=False,
        )
        if done.returncode != 0:
            raise MissingTypesError(
                "lcm-gen --python failed on " f"{sources[0].parent}: {done.stderr.strip()[-500:]}"
            )
        try:
            os.rename(work, target)
        except OSError:
            if not (target / "nbmsg" / "__init__.py").is_file():
                raise
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


def _import_nbmsg():
    folder = build_types_dir() or generated_types_dir()
    sys.path.insert(0, str(folder))
    return importlib.import_module("nbmsg")


nbmsg = _import_nbmsg()


def all_types() -> Dict[str, Type]:
    """Type name -> generated class, for every type of the bus contract."""
    types = {}
    for info in pkgutil.iter_modules(nbmsg.__path__):
        module = importlib.import_module(f"nbmsg.{info.name}")
        cls = getattr(module, info.name, None)
        if cls is not None and hasattr(cls, "_get_packed_fingerprint"):
            types[info.name] = cls
    return types


_BY_FINGERPRINT: Dict[bytes, Type] = {
    cls._get_packed_fingerprint(): cls for cls in all_types().values()
}


def decode(data: bytes) -> Optional[object]:
    """Decodes a message of any contract type; None for unknown or malformed bytes."""
    cls = _BY_FINGERPRINT.get(bytes(data[:8]))
    if cls is None:
        return None
    try:
        return cls.decode(data)
    except Exception:  # lcm-gen decoders raise ValueError or struct.error on bad bytes
        return None
