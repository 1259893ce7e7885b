"""The app with its frame loop on a worker thread (issue 9): inputs queued and
applied at frame starts, in order and once each; a slow frame does not hold
up keys; slow motion shows its real-time factor.

These run the real clock (`realtime=True`), so they wait for frames to come
rather than stepping them; they assert order and state, and the 100 ms
responsiveness the issue asks for against a step several times slower.
"""

from __future__ import annotations

import asyncio
import itertools
import time

import pytest
from textual._compositor import ChopsUpdate, LayoutUpdate

from app.inputs import Kick, SetParam
from app.launch import Launch
from app.session import Session
from app.tui import VerletApp
from app.widgets import canvas as canvas_module
from app.widgets.slider import Slider

SIZE = (80, 24)


async def wait_until(pilot, condition, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        await pilot.pause(0.01)


async def test_a_kick_and_a_parameter_change_in_one_frame_apply_at_the_next_frames_start_once_each():
    app = VerletApp(Launch("square", {}, "braille", (40, 20)))
    async with app.run_test(size=SIZE) as pilot:
        loop = app.loop
        await wait_until(pilot, lambda: loop.frame >= 3)
        with loop.lock:  # the worker waits at the next frame's start
            loop.log = []
            world = app.session.world
            velocity = [x - ox for x, ox in zip(world.xs, world.old_xs)]
            await pilot.press("right")
            app.query_one("#slider-gravity", Slider).focus()
            await pilot.press("end")
            await pilot.pause()
            # Queued, not applied: the world is the worker's until then.
            assert [x - ox for x, ox in zip(world.xs, world.old_xs)] == velocity
            assert app.session.params.gravity == 20.0
            frame = loop.frame
        await wait_until(pilot, lambda: loop.frame >= frame + 3)
        with loop.lock:
            log = list(loop.log)
            assert [s.input for s in log] == [Kick("right"), SetParam("gravity", 100.0)]
            assert {s.frame for s in log} == {frame + 1}
            # The live world is exactly a headless replay of that log: each
            # input applied once, at that frame's start.
            reference = Session("square")
            for _ in range(frame):
                reference.step()
            reference.kick("right")
            reference.set_param("gravity", 100.0)
            while reference.world.frame < app.session.world.frame:
                reference.step()
            assert app.session.world.positions() == reference.world.positions()


async def test_a_slow_frame_leaves_key_presses_handled_and_painted_within_100_ms(monkeypatch):
    # A real heavy frame: the cloth in a 100x40 world at 50 passes and 20
    # substeps, several hundred milliseconds of pure-Python physics holding
    # the GIL (giving way between passes, as every frame does).
    app = VerletApp(Launch("cloth", {"iterations": 50, "substeps": 20}, "braille", (100, 40)))
    frame_ms: list[float] = []
    hand_over = app._hand_over

    def timed_hand_over(frame) -> None:
        if frame.stepped:
            frame_ms.append(sum(frame.phases_ms.values()))
        hand_over(frame)

    monkeypatch.setattr(app, "_hand_over", timed_hand_over)
    painted = record_paints(app, monkeypatch)
    async with app.run_test(size=(140, 44)) as pilot:
        await wait_until(pilot, lambda: app.loop.frame >= 2)
        app.query_one("#slider-damping", Slider).focus()
        await pilot.pause()
        latencies = []
        for expected in ("0.98", "0.97", "0.96", "0.95", "0.94", "0.93", "0.92", "0.91", "0.90"):
            # The Pilot's press waits for the process to go idle, which a busy
            # worker never does: a key as the terminal sends it, then the clock.
            await asyncio.sleep(0.037)  # somewhere inside a slow frame
            started = time.perf_counter()
            app.simulate_key("left")
            await wait_until_painted(painted, started, expected)
            latencies.append(next(t for t, text in painted if t > started and expected in text) - started)
        frames = app.loop.frame
        await wait_until(pilot, lambda: app.loop.frame > frames)  # the physics kept going
    assert frame_ms and min(frame_ms) > 100, frame_ms
    # A UI that waited for frames would show each key a few hundred ms late.
    # Other processes on a shared machine (7 here on 2 cores) can delay some
    # keys, not most.
    latencies.sort()

    assert latencies[len(latencies) // 2] < 0.1, latencies


def record_paints(app: VerletApp, monkeypatch) -> list[tuple[float, str]]:
    """What each screen update of `app` writes, and when."""
    painted: list[tuple[float, str]] = []
    display = app._display

    def recording_display(screen, renderable) -> None:
        if renderable is not None:
            painted.append((time.perf_counter(), "".join(s.text for s in app.console.render(renderable))))
        display(screen, renderable)

    monkeypatch.setattr(app, "_display", recording_display)
    return painted


async def wait_until_painted(painted: list[tuple[float, str]], since: float, text: str) -> None:
    deadline = time.monotonic() + 5
    while not any(t > since and text in written for t, written in painted):
        assert time.monotonic() < deadline, f"{text} never painted"
        await asyncio.sleep(0.005)


async def test_slow_motion_shows_the_realtime_factor(monkeypatch):
    app = VerletApp(Launch("square", {}, "braille", (40, 20)))
    step = Session.step

    def slow_step(session: Session, give_way=None, measured=True) -> bool:
        time.sleep(0.04)
        return step(session)

    monkeypatch.setattr(Session, "step", slow_step)
    async with app.run_test(size=SIZE) as pilot:
        speed = app.query_one("#readout-speed")
        await wait_until(pilot, lambda: "×" in str(speed.render()))
        factor = float(str(speed.render()).split("×")[1].split()[0])
        assert 0.0 < factor < 0.9  # 40 ms a frame: at most 0.4 of real time


async def test_p_shows_the_profile_with_every_phase_and_the_cpu():
    app = VerletApp(Launch("cloth", {}, "braille", (40, 20)))
    async with app.run_test(size=SIZE) as pilot:
        await wait_until(pilot, lambda: app.loop.frame >= 10)
        await pilot.press("p")
        profile = app.query_one("#profile")
        assert profile.display and not app.query_one("#panel").display
        await wait_until(pilot, lambda: "CPU" in str(profile.render()) and "%" in str(profile.render()))
        text = str(profile.render())
        for phase in ("inputs", "integrate", "sticks", "contacts", "bounds", "tear", "render", "paint", "total"):
            line = next(line for line in text.splitlines() if line.startswith(phase))
            now, average, most = (float(v) for v in line.split()[1:])
            assert 0 <= now <= most and 0 <= average <= most
        sticks = next(line for line in text.splitlines() if line.startswith("sticks"))
        assert float(sticks.split()[2]) > 0  # the cloth's sticks take time
        assert "real time" in text
        await pilot.press("p")
        assert app.query_one("#panel").display and not profile.display


async def test_the_profile_shown_from_a_slider_keeps_the_keys_working_and_gives_the_slider_back():
    # Hidden under the profile, a focused slider left focus nowhere: the
    # arrows neither kicked nor adjusted, then or after `p` again.
    app = VerletApp(Launch("square", {}, "braille", (40, 20)), realtime=False)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("tab")
        damping = app.focused
        assert isinstance(damping, Slider)
        await pilot.press("p")
        assert app.focused is app.canvas
        x = app.session.world.xs[0] - app.session.world.old_xs[0]
        await pilot.press("right")
        await pilot.pause()
        app.advance()
        assert app.session.world.xs[0] - app.session.world.old_xs[0] > x  # kicked
        await pilot.press("p")
        assert app.focused is damping
        before = damping.value
        await pilot.press("left")
        await pilot.pause()
        assert damping.value < before


def slow_paint(monkeypatch, seconds_per_row: float) -> None:
    """Building each row's Strip takes this long, on the UI thread."""
    row_segments = canvas_module.row_segments

    def slow_row_segments(row, base=None):
        time.sleep(seconds_per_row)
        return row_segments(row, base)

    monkeypatch.setattr(canvas_module, "row_segments", slow_row_segments)


def every_row_changing(app: VerletApp, monkeypatch) -> None:
    """Every row of every frame unlike the frame before's (a picture that
    never settles): the last run of each row alternates between two colours."""
    render, frames = app.loop._render, itertools.count()

    def changing(views, give_way=None):
        colour = ("#010101", "#020202")[next(frames) % 2]
        return [[[*row[:-1], (row[-1][0], colour)] for row in rows] for rows in render(views, give_way)]

    monkeypatch.setattr(app.loop, "_render", changing)


async def test_a_key_is_painted_within_100_ms_while_a_big_picture_is_being_painted(monkeypatch):
    # The whole cloth takes 20 rows x 8 ms = 160 ms to paint; the canvas
    # paints a changed frame in slices, and the key's repaint comes between two.
    slow_paint(monkeypatch, 0.008)
    app = VerletApp(Launch("cloth", {}, "braille", (40, 20)))
    every_row_changing(app, monkeypatch)
    painted = record_paints(app, monkeypatch)
    async with app.run_test(size=SIZE) as pilot:
        await wait_until(pilot, lambda: app.loop.frame >= 5)
        latencies = []
        for _ in range(5):
            await asyncio.sleep(0.05)
            started = time.perf_counter()
            app.simulate_key("space")
            await wait_until_painted(painted, started, "PAUSED")
            latencies.append(next(t for t, text in painted if t > started and "PAUSED" in text) - started)
            app.simulate_key("space")
            await wait_until(pilot, lambda: not app.paused)
            frame = app.loop.frame
            await wait_until(pilot, lambda: app.loop.frame > frame + 2)
    latencies.sort()
    assert latencies[len(latencies) // 2] < 0.1, latencies


async def test_a_slow_paint_shows_only_the_newest_frame(monkeypatch):
    # Painting takes longer than several frames: the UI skips to the newest
    # frame the worker has finished, never painting one older than that.
    slow_paint(monkeypatch, 0.01)
    app = VerletApp(Launch("cloth", {}, "braille", (40, 20)))
    every_row_changing(app, monkeypatch)
    shown: list[tuple[int, int]] = []  # (frame shown, newest frame finished by then)
    show = app._show

    def recording_show(frames) -> None:
        show(frames)
        shown.append((frames[-1].frame, app.loop.frame))

    monkeypatch.setattr(app, "_show", recording_show)
    async with app.run_test(size=SIZE) as pilot:
        await wait_until(pilot, lambda: len(shown) >= 15)
    numbers = [number for number, _ in shown]
    assert numbers == sorted(set(numbers))
    assert any(b - a > 1 for a, b in zip(numbers, numbers[1:]))  # frames skipped, not queued
    # The newest finished frame is at most the one being computed meanwhile.
    assert all(newest - number <= 1 for number, newest in shown)


def record_spans(app: VerletApp, monkeypatch) -> list[list[tuple[int, int, int]]]:
    """The (row, first column, end column) spans each screen update of `app`
    writes: a terminal takes in a whole 400x200 picture's megabytes slowly."""
    updates: list[list[tuple[int, int, int]]] = []
    display = app._display

    def recording_display(screen, renderable) -> None:
        if isinstance(renderable, ChopsUpdate):
            updates.append(list(renderable.spans))
        elif isinstance(renderable, LayoutUpdate):
            region = renderable.region
            updates.append([(y, region.x, region.right) for y in region.line_range])
        display(screen, renderable)

    monkeypatch.setattr(app, "_display", recording_display)
    return updates


async def test_space_in_a_big_world_repaints_the_readout_and_the_footer_not_the_picture(monkeypatch):
    app = VerletApp(Launch("cloth", {}, "braille", (160, 60)), realtime=False)
    updates = record_spans(app, monkeypatch)
    async with app.run_test(size=(200, 64)) as pilot:
        for _ in range(3):
            app.advance()
        await pilot.pause()
        updates.clear()
        await pilot.press("space")
        await pilot.pause()
        assert app.paused and "PAUSED" in str(app.query_one("#readout-speed").render())
        rows = {y for update in updates for y, _, _ in update}
        # The picture did not change: only the readout's rows and the footer's.
        assert rows and min(rows) >= app.canvas.region.bottom, sorted(rows)


async def test_the_profile_takes_the_panels_place_and_leaves_the_canvas_as_it_was(monkeypatch):
    app = VerletApp(Launch("cloth", {}, "braille", (40, 20)), realtime=False)
    updates = record_spans(app, monkeypatch)
    async with app.run_test(size=(200, 64)) as pilot:
        app.advance()
        await pilot.pause()
        canvas, panel = app.canvas.region, app.query_one("#panel").region
        updates.clear()
        await pilot.press("p")
        await pilot.pause()
        assert app.profile.region == panel
        assert app.canvas.region == canvas
        # Only the panel's columns are written: the picture is not painted again.
        assert updates and all(x1 >= panel.x for update in updates for _, x1, _ in update)


async def test_a_pause_applied_late_does_not_undo_a_press_made_meanwhile(monkeypatch):
    # In a big world a frame takes a second or more: the worker applies a
    # press long after it was made, and the user may have pressed again.
    app = VerletApp(Launch("square", {}, "braille", (40, 20)))
    held: list = []
    monkeypatch.setattr(app, "_hand_over", held.append)  # the frames wait, unshown
    async with app.run_test(size=SIZE) as pilot:
        await wait_until(pilot, lambda: app.loop.frame >= 2)
        await pilot.press("space", "space")  # pause, run again: both applied...
        await wait_until(pilot, lambda: sum(len(frame.applied) for frame in held) == 2)
        frames = list(held)
        await pilot.press("space")  # ...and paused again before the UI hears of them
        app._show(frames)
        assert app.paused and "PAUSED" in str(app.query_one("#readout-speed").render())
        await wait_until(pilot, lambda: app.loop.paused)
        assert app.paused
