"""The field viewer (``navbench view``, ``navbench export --mcap``): a local web app that
draws a recorded run or a live bus on the field.

- ``index``: a log read once with navbench.analysis's readers into arrays, cached beside
  the run, so that any instant of a long log is found by a binary search;
- ``scene``: what the page asks for (the run, the state at an instant, a task's
  dispersion grid), as JSON-ready dicts;
- ``live``: the state of a running bus, kept up to date from LCM;
- ``server``: the aiohttp app (every asset served by itself, never a file outside the
  run's directory);
- ``foxglove``: a run as MCAP with Foxglove's published schemas.

The page is plain ES modules and canvas (``static/``); docs/viewer.md.
"""

from __future__ import annotations

import shlex
from pathlib import Path
from typing import Optional


def view_command(run: Path, task_id: Optional[int] = None) -> str:
    """The command that opens `run` in the viewer (at a task's start): tables' tasks.csv
    and tasks.md carry one per task."""
    words = ["./navbench", "view", str(run)]
    if task_id is not None:
        words += ["--task", str(task_id)]
    return " ".join(shlex.quote(w) for w in words)
