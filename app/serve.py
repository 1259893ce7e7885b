"""`verlet-tui serve`: the app in a web page, through textual-serve.

Each browser tab gets its own app process, started with the same flags. The
page and everything it loads (script, styles, font) come from this server, so
it works with no internet. The server keeps track of the app processes it
started and ends every one of them when it stops, which textual-serve as it
comes does not do; on Linux the kernel ends them too should the server be
killed outright. Tested on Linux only.
"""

from __future__ import annotations

import asyncio
import ctypes
import errno
import ipaddress
import logging
import signal
import socket
import sys
from pathlib import Path
from typing import Any

import aiohttp_jinja2
from aiohttp import web
from textual_serve.app_service import AppService
from textual_serve.server import Server, to_int

from .launch import UsageError

# Seconds an app process gets to quit when asked, before it is killed.
QUIT_GRACE = 3.0
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
PR_SET_PDEATHSIG = 1  # prctl(2): the signal a process gets when its parent dies


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def listen(host: str, port: int) -> socket.socket:
    """A listening socket on host:port, or a UsageError saying what stands in the way."""
    try:
        family = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0][0]
    except socket.gaierror:
        raise UsageError(f"argument --host: no such host or address, got {host!r}") from None
    try:
        return socket.create_server((host, port), family=family)
    except OSError as error:
        if error.errno == errno.EADDRINUSE:
            raise UsageError(f"argument --port: port {port} is in use on {host}; "
                             "pick another with --port") from None
        raise UsageError(f"cannot listen on {host}:{port}: {error.strerror or error}") from None


def _end_with_the_server() -> None:
    """Run in the app process before it starts: the kernel sends it SIGTERM
    (which makes a Textual app quit) should the server die without ending it,
    even by SIGKILL."""
    ctypes.CDLL(None).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


class AppProcess(AppService):
    """One tab's app: started without a shell, in a session of its own, so a
    ctrl+c in the server's terminal reaches the server alone, which then ends
    the app in order."""

    def __init__(self, argv: list[str], **kwargs: Any) -> None:
        super().__init__(" ".join(argv), **kwargs)
        self.argv = argv

    def _build_environment(self, width: int = 80, height: int = 24) -> dict[str, str]:
        environment = super()._build_environment(width, height)
        # The app sets its own repaint rate (see cli._run_app): textual-serve's
        # 60 would merge frames that land in one repaint slot.
        del environment["TEXTUAL_FPS"]
        return environment

    async def _open_app_process(self, width: int = 80, height: int = 24) -> asyncio.subprocess.Process:
        pipe = asyncio.subprocess.PIPE
        self._process = await asyncio.create_subprocess_exec(
            *self.argv, stdin=pipe, stdout=pipe, stderr=pipe,
            env=self._build_environment(width, height), start_new_session=True,
            preexec_fn=_end_with_the_server if sys.platform == "linux" else None)
        self._stdin = self._process.stdin
        return self._process

    async def end(self) -> None:
        """Ask the app to quit; kill it if it has not within QUIT_GRACE. Safe to call twice."""
        await self._download_manager.cancel_app_downloads(app_service_id=self.app_service_id)
        process = self._process
        if process is not None and process.returncode is None:
            await self.send_meta({"type": "quit"})
            try:
                await asyncio.wait_for(process.wait(), QUIT_GRACE)
            except TimeoutError:
                process.kill()
                await process.wait()
        if self._task is not None:
            await self._task


class VerletServer(Server):
    """textual-serve's server with our page, app processes that end with it,
    and URLs taken from each request, so the page works under any address
    the server is reached by."""

    def __init__(self, app_argv: list[str], sock: socket.socket) -> None:
        host, port = sock.getsockname()[:2]
        super().__init__(" ".join(app_argv), host=host, port=port, title="verlet-tui",
                         templates_path=Path(__file__).parent)
        self.app_argv = app_argv
        self.sock = sock
        self.sessions: dict[AppProcess, web.WebSocketResponse] = {}
        self.stopping = False

    def serve(self, debug: bool = False) -> None:
        """Serve until ctrl+c or SIGTERM, then end every app process."""
        logging.basicConfig(level=logging.WARNING, format="verlet-tui serve: %(message)s")
        self.loop = asyncio.new_event_loop()
        for signum in STOP_SIGNALS:
            self.loop.add_signal_handler(signum, self.request_exit)
        web.run_app(self._make_app(), sock=self.sock, handle_signals=False, loop=self.loop,
                    print=None, access_log=None)

    def request_exit(self) -> None:
        # A second ctrl+c must not cut short the ending of the app processes
        # (which takes at most QUIT_GRACE), nor, arriving after the loop has
        # closed and handed SIGINT back to Python, end the server with a
        # KeyboardInterrupt (exit status -2): both signals are ignored from
        # now on, outside the loop's keeping. Signals that came before that
        # may already have queued more calls of this; those do nothing, since
        # the GracefulExit they would raise lands in aiohttp's shutdown, and
        # ends the server with its exit status 1.
        if self.stopping:
            return
        self.stopping = True
        for signum in STOP_SIGNALS:
            self.loop.remove_signal_handler(signum)
            signal.signal(signum, signal.SIG_IGN)
        super().request_exit()

    async def on_startup(self, app: web.Application) -> None:
        host = f"[{self.host}]" if ":" in self.host else self.host
        print(f"verlet-tui: serving on http://{host}:{self.port}/ "
              "(each browser tab runs its own app; ctrl+c stops)", flush=True)

    async def on_shutdown(self, app: web.Application) -> None:
        sessions = list(self.sessions.items())
        await asyncio.gather(*(session.end() for session, _ in sessions))
        # The tabs still open are told the session ended.
        await asyncio.gather(*(websocket.close() for _, websocket in sessions))

    @aiohttp_jinja2.template("serve.html")
    async def handle_index(self, request: web.Request) -> dict[str, Any]:
        scheme = "wss" if request.secure else "ws"
        return {
            "font_size": to_int(request.query.get("fontsize", "16"), 16),
            "websocket_url": f"{scheme}://{request.host}/ws",
        }

    async def handle_websocket(self, request: web.Request) -> web.WebSocketResponse:
        websocket = web.WebSocketResponse(heartbeat=15)
        await websocket.prepare(request)
        session = AppProcess(self.app_argv, write_bytes=websocket.send_bytes,
                             write_str=websocket.send_str, close=websocket.close,
                             download_manager=self.download_manager)
        self.sessions[session] = websocket
        try:
            await session.start(to_int(request.query.get("width", "80"), 80),
                                to_int(request.query.get("height", "24"), 24))
            await self._process_messages(websocket, session)
        finally:
            # The tab closed, or the server is stopping: either way the app ends.
            await session.end()
            del self.sessions[session]
        return websocket


def warn_if_exposed(host: str) -> None:
    if not is_loopback(host):
        print(f"verlet-tui: warning: serving on {host}: anyone who can reach that address can "
              "use the app, and through it save files on this machine", file=sys.stderr)


def serve(app_argv: list[str], host: str, port: int) -> None:
    """Serve the app started by `app_argv` on host:port until ctrl+c or SIGTERM."""
    sock = listen(host, port)
    warn_if_exposed(host)
    VerletServer(app_argv, sock).serve()

