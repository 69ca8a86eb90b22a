"""`navbench view` (the field viewer of a run or of a live bus), `navbench export --mcap`
(a run for Foxglove), and the viewer of `navbench run --view` (docs/viewer.md)."""

from __future__ import annotations

import contextlib
import os
import socket
import sys
from pathlib import Path
from typing import Iterator, Optional

from navbench.viewer import view_command

# How `navbench run --view` hands the viewer's listening socket, made on the host's
# loopback, to itself inside the run's namespace (a socket keeps the namespace it was
# made in).
ENV_VIEW_FD = "NAVBENCH_VIEW_FD"


def _open_browser(url: str) -> None:
    import webbrowser

    try:
        opened = webbrowser.open(url)
    except Exception:  # noqa: BLE001 - no browser is no error; the URL was printed
        opened = False
    if not opened:
        print("navbench view: no browser could be opened; open the URL yourself", file=sys.stderr)


def _listen(args) -> socket.socket:
    from navbench.viewer import server

    host = args.host or "127.0.0.1"
    port = server.DEFAULT_PORT if args.port is None else args.port
    allow_remote = args.host is not None
    try:
        return server.bind(host, port, allow_remote=allow_remote)
    except server.ViewerError:
        if args.port is not None or not server.is_loopback(host) and not allow_remote:
            raise
        return server.bind(host, 0, allow_remote=allow_remote)  # the default port is taken


def _fragment(args, index) -> str:
    if args.task is not None:
        from navbench.viewer import scene

        try:
            scene.find_task(index, args.task)
        except KeyError:
            raise ValueError(f"--task {args.task}: no such task in {index.log_path}") from None
        return f"#task={args.task}"
    if args.at is not None:
        return f"#t={args.at}"
    return ""


def cmd_view(args) -> int:
    from navbench.viewer import index as run_index
    from navbench.viewer import server

    if args.live:
        return _view_live(args)
    if args.run is None:
        raise ValueError("navbench view needs RUN_DIR or LOG (or --live)")
    index = run_index.open_index(Path(args.run), rebuild=args.rebuild_index)
    viewer = server.Viewer(index=index)
    viewer.view_command = view_command(Path(args.run))
    sock = _listen(args)
    url = server.url_of(sock) + _fragment(args, index)
    tasks = len(index.meta["tasks"])
    print(
        f"navbench view: {index.log_path} ({index.frames} frames, {tasks} tasks) at {url}  "
        "(Ctrl-C stops)",
        flush=True,
    )
    _serve(args, viewer, sock, url)
    return 0


def _serve(args, viewer, sock, url: str) -> None:
    """Opens the page (unless --no-browser) and serves it until Ctrl-C."""
    from navbench.viewer import server

    if not args.no_browser:
        _open_browser(url)
    try:
        server.serve_forever(viewer, sock)
    except KeyboardInterrupt:
        pass


def _view_live(args) -> int:
    from navbench.experiments import bus
    from navbench.viewer import live, server

    if not args.host_bus and not bus.in_private_namespace():
        raise RuntimeError(
            "navbench view --live: this is the host's network, not a private bus; watch a "
            "run with ./navbench run ... --view, or pass --host-bus to watch the host's "
            "LCM bus on purpose"
        )
    state = live.LiveState()
    listener = live.Listener(state).start()
    viewer = server.Viewer(live=state, division=args.division)
    sock = _listen(args)
    url = server.url_of(sock)
    print(f"navbench view --live: the bus at {url}  (Ctrl-C stops)", flush=True)
    try:
        _serve(args, viewer, sock, url)
    finally:
        listener.stop()
    return 0


def cmd_export(args) -> int:
    from navbench.viewer import foxglove
    from navbench.viewer import index as run_index

    index = run_index.open_index(Path(args.run))
    written = foxglove.export(index, Path(args.mcap))
    print(
        f"navbench export: {written['messages']} messages on {len(written['topics'])} topics "
        f"-> {args.mcap}; layout: {foxglove.LAYOUT}"
    )
    return 0


# ---- navbench run --view --------------------------------------------------------------


def run_view_socket(args) -> Optional[socket.socket]:
    """`run --view`: the listening socket on the host's loopback, made before the run
    enters its namespace (then inherited through the re-exec: ENV_VIEW_FD), or adopted
    after it; None without --view."""
    if not getattr(args, "view", False):
        return None
    inherited = os.environ.pop(ENV_VIEW_FD, None)
    if inherited is not None:
        return socket.socket(fileno=int(inherited))
    sock = _listen(args)
    os.set_inheritable(sock.fileno(), True)
    os.environ[ENV_VIEW_FD] = str(sock.fileno())
    from navbench.viewer import server

    if not args.no_browser:
        # opened here, on the host: a browser started inside the namespace could not
        # reach the host's loopback; its connection waits in the socket's backlog
        _open_browser(server.url_of(sock))
    return sock


def _wait_clients_told(viewer, timeout_s: float = 2.0) -> None:
    """Gives the open pages a moment to hear that the run ended (and where to see it)."""
    import time

    deadline = time.monotonic() + timeout_s
    while viewer.live_clients and time.monotonic() < deadline:
        time.sleep(0.05)


def _division(scenario: Path) -> str:
    import yaml

    try:
        data = yaml.safe_load(Path(scenario).read_text()) or {}
        return str((data.get("field") or {}).get("division", "B"))
    except (OSError, yaml.YAMLError, AttributeError):
        return "B"


@contextlib.contextmanager
def run_view(sock: Optional[socket.socket], spec) -> Iterator[None]:
    """The live viewer of a run on its bus while the body runs the run; says where the
    finished run can be seen."""
    if sock is None:
        yield
        return
    from navbench.viewer import live, server

    # inherited once, through the re-exec; the run's own processes get neither
    os.environ.pop(ENV_VIEW_FD, None)
    os.set_inheritable(sock.fileno(), False)
    state = live.LiveState()
    listener = live.Listener(state).start()
    viewer = server.Viewer(live=state, division=_division(spec.scenario))
    viewer.view_command = view_command(Path(spec.out_dir))
    background = server.Background(viewer, sock).start()
    print(f"navbench run --view: the run live at {server.url_of(sock)}", file=sys.stderr)
    try:
        yield
    finally:
        listener.stop()
        _wait_clients_told(viewer)
        background.stop()
        print(f"navbench run --view: the run again: {viewer.view_command}", file=sys.stderr)


def add_view_options(parser, live_only: bool = False) -> None:
    parser.add_argument("--port", type=int, help="TCP port (default 8765, else a free one)")
    parser.add_argument(
        "--host",
        help="address to listen on (default 127.0.0.1; anything but loopback only when "
        "given here)",
    )
    parser.add_argument("--no-browser", action="store_true", help="only print the URL")


def configure_view(p) -> None:
    p.add_argument("run", nargs="?", metavar="RUN_DIR|LOG", help="a run directory or .lcmlog")
    add_view_options(p)
    p.add_argument("--task", type=int, help="open at this task's start (its task id)")
    p.add_argument("--at", type=float, metavar="SECONDS", help="open at this sim time, s")
    p.add_argument("--rebuild-index", action="store_true", help="read the log again")
    p.add_argument("--live", action="store_true", help="the bus this runs on, over a WebSocket")
    p.add_argument("--division", default="B", choices=["A", "B"], help="--live: the field")
    p.add_argument("--host-bus", action="store_true", help="--live: the host's LCM bus")
    p.set_defaults(func=cmd_view)


def configure_export(p) -> None:
    p.add_argument("run", metavar="RUN", help="a run directory or .lcmlog")
    p.add_argument("--mcap", required=True, metavar="OUT.mcap", help="the MCAP file to write")
    p.set_defaults(func=cmd_export)


CONFIGURE = {"view": configure_view, "export": configure_export}
