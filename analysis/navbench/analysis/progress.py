"""Progress of the long analysis calls (`tables`, `plot`, the end of `matrix`): one line
per stage and a bar over the runs, on stderr, only for a person watching (stderr is a
terminal, no --quiet), so that logs and pipes get the results alone."""

from __future__ import annotations

import sys
import time
from typing import Iterable, Optional


class Progress:
    def __init__(self, label: str, shown: bool):
        self.label = label
        self.shown = shown
        self._start = time.monotonic()

    @classmethod
    def for_terminal(cls, label: str, quiet: bool = False) -> "Progress":
        """Shown when stderr is a terminal and not `quiet`."""
        return cls(label, not quiet and sys.stderr.isatty())

    def stage(self, text: str) -> None:
        """`label: text (T s)`, T the seconds since the call began."""
        if self.shown:
            elapsed = time.monotonic() - self._start
            print(f"{self.label}: {text} ({elapsed:.0f} s)", file=sys.stderr, flush=True)

    def bar(self, items: Iterable, total: Optional[int], unit: str) -> Iterable:
        if not self.shown:
            return items
        from tqdm import tqdm

        return tqdm(items, total=total, desc=self.label, unit=unit, file=sys.stderr)


QUIET = Progress("", False)


def of(progress, label: str = "navbench") -> Progress:
    """A Progress from what callers pass: one already made, True (shown on a terminal) or
    False (never shown)."""
    if isinstance(progress, Progress):
        return progress
    return Progress.for_terminal(label) if progress else QUIET
