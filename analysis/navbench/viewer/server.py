"""The viewer's web server (aiohttp): the page and its assets, the run's API, the live
WebSocket.

It serves only its own assets (``static/``, no CDN) and, in log mode, files inside the
run's directory: a path with ``..``, an absolute path, or a symlink that leads outside is
answered 404, as is anything missing. It binds 127.0.0.1 unless told otherwise
(``bind``); the CLI allows another address only with an explicit ``--host``.
"""

from __future__ import annotations

import asyncio
import contextlib
import ipaddress
import json
import socket
import threading
from pathlib import Path
from typing import Callable, Optional

from aiohttp import WSMsgType, web

from navbench.viewer import scene
from navbench.viewer.index import RunIndex, ViewerError

STATIC = Path(__file__).resolve().parent / "static"
DEFAULT_PORT = 8765
# A page's trail asks for at most this much history, s.
MAX_TRAIL_S = 60.0
_CONTENT_TYPES = {
    ".html": "text/html",
    ".js": "text/javascript",
    ".css": "text/css",
    ".json": "application/json",
    ".png": "image/png",
    ".svg": "image/svg+xml",
    ".md": "text/plain",
    ".txt": "text/plain",
    ".csv": "text/plain",
}


def safe_file(root: Path, relative: str) -> Optional[Path]:
    """`relative` inside `root` as an existing regular file, or None: no absolute path, no
    ``..``, and after following every symlink still inside `root`."""
    if not relative or "\0" in relative or "\\" in relative:
        return None
    candidate = Path(relative)
    if candidate.is_absolute() or ".." in candidate.parts:
        return None
    try:
        resolved = (root / candidate).resolve(strict=True)
        inside = resolved.is_relative_to(root.resolve(strict=True))
    except (OSError, RuntimeError):  # missing, or a symlink loop
        return None
    return resolved if inside and resolved.is_file() else None


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _error(status: int, message: str) -> web.Response:
    return web.json_response({"error": message}, status=status)


def _file_response(path: Path) -> web.Response:
    kind = _CONTENT_TYPES.get(path.suffix.lower(), "application/octet-stream")
    headers = {"Cache-Control": "no-cache", "X-Content-Type-Options": "nosniff"}
    return web.Response(body=path.read_bytes(), content_type=kind, headers=headers)


class Viewer:
    """One viewer: of a recorded run (`index`) or of a live bus (`live`, a LiveState)."""

    def __init__(self, index: Optional[RunIndex] = None, live=None, division: str = "B"):
        if (index is None) == (live is None):
            raise ValueError("a viewer shows either a recorded run or a live bus")
        self.index = index
        self.live = live
        self.division = division
        self.view_command = ""
        self.live_clients = 0  # open live WebSockets (run --view lets them hear the end)
        self.run_dir = Path(index.log_path).parent if index is not None else None

    def app(self) -> web.Application:
        app = web.Application()
        app.add_routes(
            [
                web.get("/", self._page),
                web.get("/static/{path:.*}", self._static),
                web.get("/files/{path:.*}", self._run_file),
                web.get("/api/run", self._run),
                web.get("/api/state", self._state),
                web.get("/api/dispersion", self._dispersion),
                web.get("/api/live", self._websocket),
            ]
        )
        return app

    async def _page(self, request: web.Request) -> web.Response:
        return _file_response(STATIC / "index.html")

    async def _static(self, request: web.Request) -> web.Response:
        path = safe_file(STATIC, request.match_info["path"])
        return _file_response(path) if path else _error(404, "no such asset")

    async def _run_file(self, request: web.Request) -> web.Response:
        if self.run_dir is None:
            return _error(404, "a live view has no run directory")
        path = safe_file(self.run_dir, request.match_info["path"])
        return _file_response(path) if path else _error(404, "not a file of this run")

    async def _run(self, request: web.Request) -> web.Response:
        if self.index is not None:
            return web.json_response(scene.run_info(self.index, self.view_command))
        from navbench.analysis import field

        return web.json_response(
            {
                "mode": "live",
                "division": self.division,
                "field": field.geometry(self.division),
                "robot_radius_m": field.ROBOT_RADIUS_M,
                "tasks": [],
                "problems": [],
                "view_command": self.view_command,
            }
        )

    async def _state(self, request: web.Request) -> web.Response:
        if self.index is None:
            return _error(404, "a live view has no recorded states; use /api/live")
        query = request.query
        try:
            utime = int(query.get("t", self.index.meta["first_utime"]))
            trail_s = min(max(float(query.get("trail", 0)), 0.0), MAX_TRAIL_S)
            robot = None
            if query.get("robot"):
                team, rid = query["robot"].split(":")
                robot = (int(team), int(rid))
        except ValueError:
            return _error(400, "t must be sim time in us, robot TEAM:ID, trail seconds")
        return web.json_response(scene.state_at(self.index, utime, robot, trail_s))

    async def _dispersion(self, request: web.Request) -> web.Response:
        if self.index is None:
            return _error(404, "a live view has no finished tasks")
        try:
            task_id = int(request.query["task"])
        except (KeyError, ValueError):
            return _error(400, "task must be a task id")
        loop = asyncio.get_running_loop()
        try:
            grid = await loop.run_in_executor(None, scene.dispersion_grid, self.index, task_id)
        except KeyError as error:
            return _error(404, str(error.args[0]))
        return web.json_response(grid)

    async def _websocket(self, request: web.Request) -> web.StreamResponse:
        """Live frames: one state per "ready" from the page, always the newest, so a slow
        page is sent fewer frames and never falls behind."""
        if self.live is None:
            return _error(404, "this viewer shows a recorded run")
        ws = web.WebSocketResponse(heartbeat=10.0)
        await ws.prepare(request)
        self.live_clients += 1
        try:
            return await self._stream(ws)
        finally:
            self.live_clients -= 1

    async def _stream(self, ws: web.WebSocketResponse) -> web.WebSocketResponse:
        loop = asyncio.get_running_loop()
        sent_version, game_from, task_from = 0, 0, 0
        async for message in ws:
            if message.type != WSMsgType.TEXT:
                break
            if json.loads(message.data).get("type") != "ready":
                continue
            while not ws.closed:
                version = await loop.run_in_executor(None, self.live.wait_newer, sent_version, 0.5)
                if self.live.ended:
                    with contextlib.suppress(ConnectionResetError):
                        await ws.send_json({"type": "ended", "view_command": self.view_command})
                    await ws.close()
                    return ws
                if version > sent_version:
                    break
            state = self.live.snapshot(game_from, task_from)
            if state is None or ws.closed:
                continue
            sent_version = state["version"]
            game_from += len(state["new_game_events"])
            task_from += len(state["new_task_events"])
            try:
                await ws.send_json({"type": "state", **state})
            except ConnectionResetError:  # the page went away mid-send
                break
        return ws


def bind(host: str, port: int, allow_remote: bool = False) -> socket.socket:
    """A listening TCP socket on host:port (port 0: any free one). A non-loopback host is
    refused unless `allow_remote` (the CLI's explicit --host)."""
    if not is_loopback(host) and not allow_remote:
        raise ViewerError(
            f"refusing to serve on {host}: the viewer binds loopback only unless --host "
            "is given explicitly"
        )
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as error:
        sock.close()
        raise ViewerError(f"cannot listen on {host}:{port} ({error.strerror})") from None
    sock.listen(64)
    return sock


def url_of(sock: socket.socket) -> str:
    host, port = sock.getsockname()[:2]
    shown = f"[{host}]" if ":" in host else host
    return f"http://{shown}:{port}/"


async def _serve(viewer: Viewer, sock: socket.socket, stop: asyncio.Event) -> None:
    runner = web.AppRunner(viewer.app(), handle_signals=False, access_log=None)
    await runner.setup()
    await web.SockSite(runner, sock).start()
    try:
        await stop.wait()
    finally:
        await runner.cleanup()


def serve_forever(viewer: Viewer, sock: socket.socket) -> None:
    """Serves until Ctrl-C (KeyboardInterrupt reaches the caller)."""
    asyncio.run(_serve(viewer, sock, asyncio.Event()))


class Background:
    """The server on a thread of its own (``navbench run --view``: the run owns the main
    thread and its signals)."""

    def __init__(self, viewer: Viewer, sock: socket.socket):
        self._loop = asyncio.new_event_loop()
        self._stop: Optional[asyncio.Event] = None
        self._ready = threading.Event()
        self._thread = threading.Thread(
            target=self._main, args=(viewer, sock), name="viewer-http", daemon=True
        )

    def _main(self, viewer: Viewer, sock: socket.socket) -> None:
        asyncio.set_event_loop(self._loop)
        self._stop = asyncio.Event()
        self._ready.set()
        self._loop.run_until_complete(_serve(viewer, sock, self._stop))

    def start(self) -> "Background":
        self._thread.start()
        self._ready.wait(5.0)
        return self

    def call(self, function: Callable) -> None:
        self._loop.call_soon_threadsafe(function)

    def stop(self, timeout_s: float = 5.0) -> None:
        if self._stop is not None:
            self._loop.call_soon_threadsafe(self._stop.set)
        self._thread.join(timeout_s)
