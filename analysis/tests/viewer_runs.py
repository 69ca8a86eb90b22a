"""Runs for the viewer's tests: a synthetic run with a crash written into it, and the
viewer serving it on a thread (imported by test_viewer*.py)."""

from __future__ import annotations

import contextlib
import socket
from pathlib import Path
from typing import Iterator, Tuple

from navbench.analysis import messages, synthetic

nb = messages.nbmsg
# The crash written into the run: when and where (inside task 1 of the synthetic run).
CRASH_UTIME = 2_500_000
CRASH_XY = (0.4, -0.3)


def crash_run(run_dir: Path, tasks: int = 4) -> Path:
    """RUN_DIR/run.lcmlog: write_synthetic_run's tasks with one BOT_CRASH_UNIQUE added."""
    import lcm

    run_dir.mkdir(parents=True, exist_ok=True)
    plain = run_dir / "plain.lcmlog"
    synthetic.write_synthetic_run(plain, tasks=tasks, obstacles=3)
    crash = synthetic.game_event_msg(
        CRASH_UTIME, nb.game_event_t.BOT_CRASH_UNIQUE, (0, 0), (1, 1), crash_speed=1.2
    )
    crash.x, crash.y = CRASH_XY
    log = run_dir / "run.lcmlog"
    source = lcm.EventLog(str(plain), "r")
    out = lcm.EventLog(str(log), "w", overwrite=True)
    written = False
    for event in source:
        if not written and event.timestamp > CRASH_UTIME:
            out.write_event(CRASH_UTIME, "GAME_EVENT", crash.encode())
            written = True
        out.write_event(event.timestamp, event.channel, event.data)
    source.close()
    out.close()
    plain.unlink()
    return log


@contextlib.contextmanager
def serving(viewer) -> Iterator[Tuple[str, socket.socket]]:
    """The viewer on a free loopback port on a thread of its own: (base URL, socket)."""
    from navbench.viewer import server

    sock = server.bind("127.0.0.1", 0)
    background = server.Background(viewer, sock).start()
    try:
        yield server.url_of(sock), sock
    finally:
        background.stop()
        sock.close()
