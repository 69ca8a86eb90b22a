"""Finding recorded runs: a run directory is ``run.lcmlog`` + ``manifest.json``; a bare
``.lcmlog`` works too.

The manifest (issue 6) says what the run was (scenario, strategy, seed, limits...). Without
one, the strategy comes from the telemetry's ``strategy`` field and the scenario from
``task_event_t.scenario``, so a log recorded by hand is analysed the same way.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Sequence

LOG_NAME = "run.lcmlog"
MANIFEST_NAME = "manifest.json"


class DiscoveryError(ValueError):
    """RUNS arguments that name nothing analysable."""


@dataclass
class Run:
    log_path: Path
    manifest: Dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        """Unique within a matrix: runs live in SCENARIO/STRATEGY/seedN directories, so the
        last directory alone ("seed1") would name many runs the same."""
        if self.log_path.name == LOG_NAME:
            parts = self.log_path.parent.parts
            if len(parts) >= 3 and parts[-1].startswith("seed"):
                return "/".join(parts[-3:])
            return parts[-1]
        return self.log_path.stem


def _manifest_for(log_path: Path) -> Dict:
    candidate = log_path.parent / MANIFEST_NAME
    if log_path.name != LOG_NAME or not candidate.exists():
        return {}
    try:
        manifest = json.loads(candidate.read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise DiscoveryError(f"{candidate}: not a readable JSON manifest ({error})") from error
    if not isinstance(manifest, dict):
        raise DiscoveryError(f"{candidate}: the manifest must be a JSON object")
    return manifest


def discover(arguments: Sequence[str]) -> List[Run]:
    """Runs named by `arguments`: run dirs, .lcmlog files, or directories holding either."""
    found: List[Path] = []
    for argument in arguments:
        path = Path(argument)
        if not path.exists():
            raise DiscoveryError(f"{path}: no such run directory or log")
        if path.is_file():
            found.append(path)
        elif (path / LOG_NAME).exists():
            found.append(path / LOG_NAME)
        else:
            logs = sorted(p for p in path.rglob("*.lcmlog") if p.is_file())
            if not logs:
                raise DiscoveryError(f"{path}: holds no run directory and no .lcmlog file")
            found.extend(logs)
    unique = list(dict.fromkeys(p.resolve() for p in found))
    return [Run(p, _manifest_for(p)) for p in unique]
