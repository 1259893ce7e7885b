"""`verlet-tui serve` (issue 13): the app in web pages, one app process per tab,
driven in a real headless browser (Debian's chromium through Playwright), and
a server that ends every app process it started."""

from __future__ import annotations

import os
import re
import select
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterator
from pathlib import Path
from urllib.parse import parse_qs, urlparse

import pytest

from app.cli import build_parser, launch_flags, main, resolve

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = Path("/usr/bin/chromium")
README_SHOT = ROOT / "screenshots" / "browser.png"
# Headless, and kept off the network: without the background-networking
# flags chromium keeps trying to reach Google's hosts.
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
WAIT = 30.0  # seconds: generous, the machine may be busy


def command() -> str:
    found = shutil.which("verlet-tui") or str(Path(sys.executable).parent / "verlet-tui")
    assert Path(found).exists(), "the verlet-tui console script is not installed"
    return found


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def children(pid: int) -> list[int]:
    """The live processes whose parent is pid."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        if int(fields[1]) == pid and fields[0] != "Z":
            found.append(int(entry.name))
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return state[state.rindex(")") + 2] != "Z"


def wait_for(condition: Callable[[], object], what: str, timeout: float = WAIT) -> object:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if result := condition():
            return result
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")


class Served:
    """A `verlet-tui serve` process on a free loopback port."""

    def __init__(self, cwd: Path, flags: list[str], host: str = "127.0.0.1") -> None:
        self.port = free_port()
        self.process = subprocess.Popen(
            [command(), "serve", "--host", host, "--port", str(self.port), *flags],
            cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.url = f"http://127.0.0.1:{self.port}/"
        ready, _, _ = select.select([self.process.stdout], [], [], WAIT)
        self.banner = self.process.stdout.readline() if ready else ""
        if f":{self.port}/" not in self.banner:
            self.clean_up()  # the fixture never sees a server that failed to start
            raise AssertionError(f"no 'serving on' line: {self.banner!r}")

    def apps(self) -> list[int]:
        return children(self.process.pid)

    def stop(self, signum: int = signal.SIGTERM) -> tuple[int, str]:
        self.process.send_signal(signum)
        _, err = self.process.communicate(timeout=WAIT)
        return self.process.returncode, err

    def clean_up(self) -> None:
        leftovers = self.apps()
        if self.process.poll() is None:
            self.process.kill()
            self.process.communicate()
        for pid in leftovers:
            if alive(pid):
                os.kill(pid, signal.SIGKILL)


@pytest.fixture
def serve(tmp_path) -> Iterator[Callable[..., Served]]:
    started: list[Served] = []

    def start(*flags: str, host: str = "127.0.0.1") -> Served:
        started.append(Served(tmp_path, list(flags), host))
        return started[-1]

    yield start
    for served in started:
        served.clean_up()


# -- the browser ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser():
    if not CHROMIUM.exists():
        pytest.skip(f"Debian's chromium is not installed at {CHROMIUM} (.ci/run installs it with apt-get)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()


class Tab:
    """A page on the server, with what crossed its websocket."""

    def __init__(self, browser, served: Served) -> None:
        self.page = browser.new_page(viewport={"width": 1280, "height": 720})
        self.requests: list[str] = []
        self.failed: list[str] = []
        self.packets: list[tuple[float, bytes]] = []
        self.socket_url = ""
        self.page.on("request", lambda request: self.requests.append(request.url))
        self.page.on("requestfailed", lambda request: self.failed.append(request.url))
        self.page.on("websocket", self._watch)
        self.page.goto(served.url)
        self.page.wait_for_selector("body.-first-byte", timeout=WAIT * 1000)

    def _watch(self, websocket) -> None:
        self.socket_url = websocket.url
        websocket.on("framereceived", self._received)

    def _received(self, payload: str | bytes) -> None:
        if isinstance(payload, bytes):  # the app's output; text frames are pongs
            self.packets.append((time.monotonic(), payload))

    def wait(self, seconds: float) -> None:
        # Not time.sleep: Playwright's sync API only hears events while it waits.
        self.page.wait_for_timeout(seconds * 1000)

    def press(self, key: str) -> None:
        self.page.focus(".xterm-helper-textarea")
        self.page.keyboard.press(key)

    def size(self) -> tuple[int, int]:
        """The tab's terminal, in cells."""
        query = parse_qs(urlparse(self.socket_url).query)
        return int(query["width"][0]), int(query["height"][0])

    def canvas_png(self) -> bytes:
        """A screenshot of the simulation's 40×20 cells, top left of the app."""
        cols, rows = self.size()
        box = self.page.locator(".xterm-screen").bounding_box()
        cell_w, cell_h = box["width"] / cols, box["height"] / rows
        clip = {"x": box["x"], "y": box["y"], "width": 40 * cell_w, "height": 20 * cell_h}
        return self.page.screenshot(clip=clip)

    def still_canvas(self) -> bytes:
        """Wait until the canvas has drawn and holds still; return its picture."""
        previous = b""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            self.wait(0.4)
            current = self.canvas_png()
            if current == previous:
                return current
            previous = current
        raise AssertionError("the canvas never held still")

    def wait_quiet(self, seconds: float) -> None:
        """Wait until nothing has arrived for this long."""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            if not self.packets_during(seconds):
                return
        raise AssertionError(f"the page never went {seconds} s without output")

    def packets_during(self, seconds: float) -> list[bytes]:
        start = time.monotonic()
        self.wait(seconds)
        return [payload for when, payload in self.packets if when >= start]


def rows_written(packets: list[bytes]) -> set[int]:
    """The screen rows (1 at the top) the app wrote to: where it moved the
    cursor to write, not where it parks it at the end of a packet."""
    move = re.compile(rb"\x1b\[(\d+);\d+H(?=.)", re.DOTALL)
    return {int(row) for packet in packets for row in move.findall(packet)}


def readout_fps(packets: list[bytes]) -> list[int]:
    """The fps readout's values, as the app wrote them to the page."""
    text = b"".join(packets).decode("utf-8", "replace")
    return [int(value) for value in re.findall(r"(\d+) fps", text)]


def test_a_browser_tab_runs_the_app_with_the_servers_flags(browser, serve, tmp_path):
    served = serve("--scene", "cloth", "--style", "strain", "--gravity", "0")
    tab = Tab(browser, served)

    # One app process for the tab, started with the server's flags.
    (app_pid,) = wait_for(served.apps, "the tab's app process")
    argv = Path(f"/proc/{app_pid}/cmdline").read_bytes().split(b"\0")
    assert [b"--scene", b"cloth"] == argv[argv.index(b"--scene"):][:2]
    assert b"--gravity" in argv

    # With no gravity the cloth hangs still until Right kicks it.
    before = tab.still_canvas()
    tab.press("ArrowRight")
    wait_for(lambda: tab.canvas_png() != before, "the picture to change after Right")

    # D gives gravity back (every parameter to the scene's default), r
    # restarts: the cloth falls into its pins; kicked, it swings and strains.
    tab.press("D")
    tab.press("r")
    tab.wait(1.5)
    tab.press("ArrowRight")
    tab.wait(0.3)

    # Screenshots and exports are written on the server, where the terminal
    # would write them: ./screenshots and the current folder; the
    # notification in the page says where.
    tab.press("s")
    (svg,) = wait_for(lambda: list((tmp_path / "screenshots").glob("verlet-cloth-*.svg")), "the screenshot")
    assert ET.parse(svg).getroot().tag.endswith("svg")
    tab.wait(0.3)
    shot = tmp_path / "browser.png"
    tab.page.screenshot(path=str(shot))
    assert shot.read_bytes().startswith(b"\x89PNG")
    if os.environ.get("UPDATE_README_SHOT"):
        shutil.copyfile(shot, README_SHOT)

    # Moving, the page receives the picture; the readout says how fast.
    moving = tab.packets_during(3)
    fps = readout_fps(moving)
    assert fps, "no fps readout reached the page"
    print(f"\nbrowser tab, cloth swinging: readout fps {fps} (median {statistics.median(fps)}), "
          f"{len(moving) / 3:.0f} packets/s, {sum(map(len, moving)) / 3 / 1000:.0f} kB/s")

    tab.press("e")
    tab.wait(0.5)
    tab.press("Enter")  # takes the first choice where `e` offers several
    wait_for(lambda: list(tmp_path.glob("verlet-cloth-*.toml")), "the exported preset")

    # Everything came from this server.
    assert tab.failed == []
    assert all(url.startswith(served.url) for url in tab.requests), tab.requests

    tab.page.close()
    wait_for(lambda: not alive(app_pid), "the closed tab's app process to end")
    assert served.process.poll() is None


def test_a_still_picture_is_not_sent_again(browser, serve):
    served = serve("--gravity", "0")
    tab = Tab(browser, served)
    tab.still_canvas()
    at_rest = tab.packets_during(2)
    tab.press("Space")
    tab.wait_quiet(1)
    paused = tab.packets_during(2)
    tab.press("Space")
    tab.press("ArrowUp")
    moving = tab.packets_during(2)
    print(f"\nbrowser tab, square: at rest {sum(map(len, at_rest)) / 2000:.1f} kB/s, "
          f"moving {sum(map(len, moving)) / 2000:.1f} kB/s, paused {len(paused)} packets")
    # At rest only the readout (the three rows above the footer, under the
    # canvas, which takes the rest of the height) is written; paused, nothing.
    rows = tab.size()[1]
    assert rows_written(at_rest) <= {rows - 3, rows - 2, rows - 1}
    assert rows_written(moving) & set(range(1, rows - 3))
    assert paused == []


@pytest.mark.parametrize("signals", [[signal.SIGTERM], [signal.SIGINT], [signal.SIGINT] * 3],
                         ids=["SIGTERM", "ctrl+c", "ctrl+c three times"])
def test_stopping_the_server_ends_every_app_process(browser, serve, signals):
    served = serve("--scene", "rope")
    tabs = [Tab(browser, served) for _ in range(2)]
    apps = wait_for(lambda: len(served.apps()) == 2 and served.apps(), "two app processes")
    for signum in signals[1:]:
        served.process.send_signal(signum)
        time.sleep(0.05)
    status, err = served.stop(signals[0])
    assert status == 0
    assert "Traceback" not in err, err
    assert [pid for pid in apps if alive(pid)] == []
    for tab in tabs:  # each open page says its session ended
        tab.page.wait_for_selector("body.-closed", timeout=WAIT * 1000)
        tab.page.close()


def test_ctrl_c_held_down_through_the_whole_shutdown_still_exits_cleanly(serve):
    # Some of these arrive after the event loop has closed, when Python's own
    # SIGINT handler would be back and raise KeyboardInterrupt.
    served = serve()
    deadline = time.monotonic() + WAIT
    while served.process.poll() is None and time.monotonic() < deadline:
        served.process.send_signal(signal.SIGINT)
        time.sleep(0.002)
    _, err = served.process.communicate(timeout=WAIT)
    assert served.process.returncode == 0, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err


def test_only_the_first_stop_request_ends_the_server(monkeypatch):
    # Two ctrl+c in one turn of the loop queue two calls; a second GracefulExit
    # would land in aiohttp's shutdown and end the server with exit status 1.
    import asyncio

    from aiohttp.web_runner import GracefulExit

    from app.serve import VerletServer

    # request_exit ignores ctrl+c and SIGTERM from then on; the test process must not.
    monkeypatch.setattr(signal, "signal", lambda *_: None)
    with socket.create_server(("127.0.0.1", 0)) as sock:
        server = VerletServer(["true"], sock)
        server.loop = asyncio.new_event_loop()
        try:
            with pytest.raises(GracefulExit):
                server.request_exit()
            assert server.request_exit() is None
        finally:
            server.loop.close()


def test_a_killed_server_leaves_no_app_process_behind(browser, serve):
    # SIGKILL gives the server no chance to end them: the kernel tells them.
    served = serve()
    tab = Tab(browser, served)
    (app_pid,) = wait_for(served.apps, "the tab's app process")
    served.process.kill()
    served.process.communicate(timeout=WAIT)
    wait_for(lambda: not alive(app_pid), "the app process to end after its server")
    tab.page.close()


# -- the server without a browser -------------------------------------------------------


def test_a_host_other_than_loopback_is_warned_about(serve):
    served = serve(host="0.0.0.0")
    assert "serving on http://0.0.0.0:" in served.banner
    status, err = served.stop()
    assert status == 0
    assert "warning: serving on 0.0.0.0: anyone who can reach that address can use the app" in err


def test_loopback_gives_no_warning(serve):
    served = serve()
    assert served.stop() == (0, "")


def usage_error(capsys, argv: list[str]) -> str:
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1, err
    assert err.startswith("verlet-tui: error: ")
    return err


@pytest.mark.parametrize("port", ["0", "65536", "-1", "http", "80.5"])
def test_port_out_of_range(capsys, port):
    assert f"argument --port: must be a port number from 1 to 65535, got '{port}'" in usage_error(
        capsys, ["serve", f"--port={port}"])


def test_port_in_use(capsys):
    with socket.create_server(("127.0.0.1", 0)) as taken:
        port = taken.getsockname()[1]
        err = usage_error(capsys, ["serve", "--port", str(port)])
    assert f"argument --port: port {port} is in use on 127.0.0.1; pick another with --port" in err


def test_unknown_host(capsys):
    assert "argument --host: no such host or address, got 'nowhere.invalid'" in usage_error(
        capsys, ["serve", "--host", "nowhere.invalid"])


def test_bad_app_flag_stops_serve_before_it_listens(capsys):
    assert "argument --gravity: must be from -50 to 100" in usage_error(capsys, ["serve", "--gravity", "1e9"])


@pytest.mark.parametrize("missing", [["textual_serve", "textual_serve.app_service", "textual_serve.server"],
                                     ["aiohttp_jinja2"], ["aiohttp", "aiohttp.web"]])
def test_without_the_web_extra_serve_names_it(capsys, monkeypatch, missing):
    # Without the extra, app.serve's first import fails (aiohttp_jinja2, as
    # it happens), whichever of the extra's modules that is.
    import app

    monkeypatch.delitem(sys.modules, "app.serve", raising=False)
    monkeypatch.delattr(app, "serve", raising=False)
    for name in missing:
        monkeypatch.setitem(sys.modules, name, None)  # as if not installed
    assert "serve needs textual-serve, from the 'web' extra: pip install -e '.[web]'" in usage_error(
        capsys, ["serve"])


@pytest.mark.parametrize("argv", [
    [],
    ["--scene", "bridge", "--style", "classic", "--world", "60x30", "--gravity", "-3.25", "--iterations", "7"],
    ["--timestep", "0.1", "--damping", "0.95", "--tear", "0.3"],
    ["--scene", "cloth", "--compare", "damping=0.9", "--compare", "iterations=3"],
])
def test_launch_flags_ask_for_the_same_launch_again(argv, tmp_path):
    launch = resolve(build_parser().parse_args(argv))
    again = build_parser().parse_args(launch_flags(launch, tmp_path / "shots"))
    assert resolve(again) == launch
    assert again.screenshot_dir == tmp_path / "shots"


def test_serve_takes_the_screenshot_folder_after_the_subcommand(tmp_path):
    args = build_parser().parse_args(["serve", "--screenshot-dir", str(tmp_path), "--scene", "rope"])
    assert args.screenshot_dir == tmp_path
    assert args.host == "127.0.0.1" and args.port == 8000
