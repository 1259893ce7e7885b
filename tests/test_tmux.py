"""Smoke test of the installed command in a real terminal: tmux runs it, keys go
in with send-keys, and the screen comes back with capture-pane."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

COMMAND = Path(sys.executable).parent / "verlet-tui"

pytestmark = pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")


# A server of our own, so that no other tmux user (or test run) shares options or windows.
SOCKET = f"verlet-test-{uuid.uuid4().hex[:8]}"


# pytest exports COLUMNS and LINES; the app would take them over the real terminal size.
ENV = {key: value for key, value in os.environ.items() if key not in ("COLUMNS", "LINES")}


def tmux(*args: str) -> str:
    return subprocess.run(["tmux", "-L", SOCKET, *args], check=True, capture_output=True,
                          text=True, env=ENV).stdout


def wait_for(session: str, predicate, timeout: float = 15.0) -> str:
    deadline = time.monotonic() + timeout
    screen = ""
    while time.monotonic() < deadline:
        screen = tmux("capture-pane", "-p", "-t", session)
        if predicate(screen):
            return screen
        time.sleep(0.2)
    size = tmux("display", "-p", "-t", session, "#{window_width}x#{window_height}").strip()
    raise AssertionError(f"timed out; the {size} screen was:\n{screen}")


def canvas_rows(screen: str) -> list[str]:
    """The 40x20 view at the top left: an exported program's whole picture."""
    return [line[:40] for line in screen.splitlines()[:20]]


def app_canvas_rows(screen: str) -> list[str]:
    """The app's canvas at 100x30: all but the panel's 40 columns, the readout's
    3 rows and the footer's one (the classic picture is centred in it)."""
    return [line[:60] for line in screen.splitlines()[:26]]


def x_positions(screen: str) -> list[int]:
    return [col for row in app_canvas_rows(screen) for col, ch in enumerate(row) if ch == "X"]


@pytest.fixture(scope="module", autouse=True)
def server():
    """One server for the module, kept up between tests: when a test kills the
    last session, a server exits, and the next test's new-session can reach it
    while it is going and fail."""
    tmux("new-session", "-d", "-s", "keep", "sleep 3600")
    yield
    subprocess.run(["tmux", "-L", SOCKET, "kill-server"], capture_output=True, env=ENV)


@pytest.fixture
def session(tmp_path):
    name = f"verlet-{uuid.uuid4().hex[:8]}"
    tmux("new-session", "-d", "-x", "100", "-y", "30", "-s", name, "-c", str(tmp_path),
         f"{COMMAND} --style classic; echo EXITED $?; sleep 30")
    yield name
    subprocess.run(["tmux", "-L", SOCKET, "kill-session", "-t", name], capture_output=True, env=ENV)


def test_installed_command_draws_kicks_pauses_and_quits(session):
    screen = wait_for(session, lambda s: "fps" in s and "pause" in s and len(x_positions(s)) == 4)
    assert "parameters" in screen and "damping" in screen and "pause" in screen

    # Pause, note where the square is, kick right and step: it moved right.
    tmux("send-keys", "-t", session, "space")
    paused = wait_for(session, lambda s: "PAUSED" in s)
    before = sum(x_positions(paused))
    tmux("send-keys", "-t", session, "Right")
    for _ in range(3):
        tmux("send-keys", "-t", session, ".")
    after = sum(x_positions(wait_for(session, lambda s: sum(x_positions(s)) != before)))
    assert after > before

    tmux("send-keys", "-t", session, "q")
    final = wait_for(session, lambda s: "EXITED" in s)
    assert "EXITED 0" in final
    assert "Traceback" not in final
    assert "parameters" not in final  # the alternate screen is gone: the terminal is as it was


def test_too_small_terminal_explains_and_recovers(session):
    wait_for(session, lambda s: "fps" in s)
    time.sleep(1)  # a resize while Textual is still starting up can go unseen
    tmux("resize-window", "-t", session, "-x", "60", "-y", "20")
    # The message's last words, so that a half-painted screen is not read.
    small = " ".join(wait_for(session, lambda s: "this one is 60×20" in " ".join(s.split())).split())
    assert "needs a terminal of at least 80×24" in small
    tmux("resize-window", "-t", session, "-x", "100", "-y", "30")
    wait_for(session, lambda s: "parameters" in s and "needs a terminal" not in s)


def square_marks(screen: str) -> list[tuple[int, int]]:
    return [(row, col) for row, line in enumerate(canvas_rows(screen)) for col, ch in enumerate(line) if ch == "X"]


EXPORT_RUNNERS = {
    "python": pytest.param("python", id="python"),
    "javascript": pytest.param("javascript", id="javascript", marks=pytest.mark.skipif(
        shutil.which("node") is None, reason="node is not on PATH")),
    "csharp": pytest.param("csharp", id="csharp", marks=pytest.mark.skipif(
        not (shutil.which("mcs") and shutil.which("mono")), reason="mcs and mono are not installed")),
}


@pytest.mark.parametrize("fmt", EXPORT_RUNNERS.values())
def test_an_exported_program_animates_kicks_and_quits(fmt, tmp_path):
    """With no arguments, each exported program draws the original's picture
    in the terminal, the arrow keys kick, q quits with status 0."""
    from app.export import FORMATS, export
    from physics import Params

    path = tmp_path / f"sim.{FORMATS[fmt].SUFFIX}"
    path.write_text(export("square", Params(), fmt))
    if fmt == "csharp":
        subprocess.run(["mcs", "-nologo", "-r:System.Numerics", f"-out:{tmp_path / 'sim.exe'}", str(path)], check=True)
    command = {"python": f"{sys.executable} {path}", "javascript": f"{shutil.which('node')} {path}",
               "csharp": f"mono {tmp_path / 'sim.exe'}"}[fmt]
    name = f"sim-{uuid.uuid4().hex[:8]}"
    tmux("new-session", "-d", "-x", "60", "-y", "24", "-s", name, f"{command}; echo EXITED $?; sleep 30")
    try:
        # The square lands on the floor (row 18), its four corners drawn as X.
        screen = wait_for(name, lambda s: len(square_marks(s)) == 4 and max(square_marks(s))[0] == 18)
        assert "square: arrow keys kick, q quits" in screen
        resting = min(col for _, col in square_marks(screen))
        tmux("send-keys", "-t", name, "Right", "Right")
        wait_for(name, lambda s: len(square_marks(s)) == 4 and min(col for _, col in square_marks(s)) > resting + 5)
        tmux("send-keys", "-t", name, "q")
        assert "EXITED 0" in wait_for(name, lambda s: "EXITED" in s)
    finally:
        subprocess.run(["tmux", "-L", SOCKET, "kill-session", "-t", name], capture_output=True, env=ENV)


def test_a_heavy_world_runs_in_slow_motion_and_keys_still_work(tmp_path):
    """The cloth in the largest view a 200x64 terminal holds: its physics takes
    longer than a frame, so the readout shows the real-time factor, and the
    keys (profile, pause, quit) still get through."""
    name = f"verlet-heavy-{uuid.uuid4().hex[:8]}"
    tmux("new-session", "-d", "-x", "200", "-y", "64", "-s", name, "-c", str(tmp_path),
         f"{COMMAND} --scene cloth --world 160x60; echo EXITED $?; sleep 30")
    try:
        wait_for(name, lambda s: re.search(r"\d+ fps ×0\.\d\d", s) is not None, timeout=60)
        tmux("send-keys", "-t", name, "p")
        profile = wait_for(name, lambda s: "profile" in s and "sticks" in s and "CPU" in s, timeout=30)
        assert "real time" in profile and "×0." in profile
        tmux("send-keys", "-t", name, "space")
        wait_for(name, lambda s: "PAUSED" in s, timeout=30)
        tmux("send-keys", "-t", name, "q")
        final = wait_for(name, lambda s: "EXITED" in s, timeout=30)
        assert "EXITED 0" in final and "Traceback" not in final
    finally:
        subprocess.run(["tmux", "-L", SOCKET, "kill-session", "-t", name], capture_output=True, env=ENV)
