"""The canvas repaints only what changed (issue 9): the rows that differ from
the frame before, each Strip built once (from cached segments, without the
ANSI filter); focus rebuilds them all."""

from __future__ import annotations

import gc
import queue
import time
from types import SimpleNamespace

from textual.filter import ANSIToTruecolor, DimFilter, Monochrome
from textual.geometry import Region
from textual.strip import Strip

from app.launch import Launch
from app.render import render_rows, row_segments
from app.tui import VerletApp
from app.widgets import canvas as canvas_module
from test_worker import wait_until


def square_app() -> VerletApp:
    return VerletApp(Launch("square", {}, "braille", (40, 20)), realtime=False)


def with_row(rows: list, y: int, text: str) -> list:
    """A copy of the rows (new lists) with row y replaced by one run of text."""
    changed = [list(row) for row in rows]
    changed[y] = [(text, None)]
    return changed


async def test_only_changed_rows_get_new_strips_and_an_unchanged_frame_none():
    app = square_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        canvas = app.canvas
        rows = render_rows(app.session.world, "braille")
        canvas.show(rows)
        before = [canvas.render_line(y) for y in range(len(rows))]
        canvas.show([list(row) for row in rows])  # equal rows, new lists
        assert [canvas.render_line(y) for y in range(len(rows))] == before
        assert all(a is b for a, b in zip(before, (canvas.render_line(y) for y in range(len(rows)))))
        changed = with_row(rows, 7, "x" * 40)
        canvas.show(changed)
        after = [canvas.render_line(y) for y in range(len(rows))]
        assert [y for y in range(len(rows)) if after[y] is not before[y]] == [7]
        assert after[7].text == "x" * 40


async def test_the_fps_counts_only_frames_that_reached_the_screen():
    # The readout's fps is frames painted a second: a frame replaced by a
    # newer one before the screen painted it was never seen (compare mode's
    # paints once fell behind, 49 a second shown as 59), a frame that changes
    # nothing on the screen is seen at once.
    app = square_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        canvas = app.canvas
        rows = render_rows(app.session.world, "braille")
        canvas.show(rows, canvas.view)
        await pilot.pause()
        painted = canvas.frames_painted
        canvas.show([list(row) for row in rows])  # the same picture: shown as it is
        assert canvas.frames_painted == painted + 1
        for text in "ab":  # two new frames before the next screen update
            changed = with_row(rows, 3, text * 40)
            canvas.show(changed)
        assert canvas.frames_painted == painted + 1  # neither painted yet
        await pilot.pause()
        assert canvas.frames_painted == painted + 2  # only "b" reached the screen
        assert canvas.render_line(3).text == "b" * 40
        canvas.show(changed)  # unchanged again
        assert canvas.frames_painted == painted + 3


async def test_a_focus_change_repaints_every_row_in_the_new_background():
    app = square_app()
    async with app.run_test(size=(80, 24)) as pilot:
        canvas = app.canvas
        focused = canvas.render_line(0)
        app.query_one("#slider-damping").focus()
        await pilot.pause()
        unfocused = canvas.render_line(0)
        assert unfocused is not focused
        assert unfocused.text == focused.text
        assert {s.style.bgcolor for s in unfocused} != {s.style.bgcolor for s in focused}


async def test_a_row_is_painted_in_its_colours_over_the_canvas_style_as_apply_style_would():
    # The segments (style and all) come from a cache: the Strip must be the
    # one Rich's own way of styling gives.
    app = VerletApp(Launch("cloth", {}, "braille", (40, 20)), realtime=False)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        canvas = app.canvas
        rows = render_rows(app.session.world, "braille")
        canvas.show(rows)
        for y in (0, 3, 19):
            expected = Strip(row_segments(rows[y]), 40).apply_style(canvas.rich_style)
            assert list(canvas.render_line(y)) == list(expected)
        assert len({segment.style for y in range(20) for segment in canvas.render_line(y)}) > 2


async def test_the_canvas_skips_only_the_ansi_to_truecolor_filter(monkeypatch):
    # Its colours are all truecolor already; NO_COLOR and dim still apply.
    app = square_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        dim = DimFilter()
        monkeypatch.setattr(app, "_filters", [*app._filters, dim])
        assert any(isinstance(f, ANSIToTruecolor) for f in app.get_line_filters())
        assert list(app.canvas.get_line_filters()) == [dim]
        assert any(isinstance(f, ANSIToTruecolor) for f in app.readout.get_line_filters())


async def test_the_screen_gets_the_rows_own_strips_and_one_refresh_a_frame(monkeypatch):
    # Textual's styles cache would copy each changed row into a new Strip and
    # look every other up again; the canvas has no border or padding for it to
    # add. A filter (here NO_COLOR's monochrome) still applies to every row.
    app = square_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        canvas = app.canvas
        width, height = canvas.size
        rows = render_rows(app.session.world, "braille", canvas.view)
        canvas.show(rows, canvas.view)
        lines = canvas.render_lines(Region(0, 0, width, height))
        assert all(line is canvas.render_line(y) for y, line in enumerate(lines))
        assert lines[3].crop(5, 9).text == canvas.render_lines(Region(5, 3, 4, 1))[0].text
        refreshes = []
        monkeypatch.setattr(canvas, "refresh", lambda *regions: refreshes.append(regions))
        canvas.show(with_row(with_row(rows, 2, "a" * width), 9, "b" * width), canvas.view)
        assert [[region.y for region in regions] for regions in refreshes] == [[2, 9]]
        monkeypatch.undo()
        grey = Monochrome()
        monkeypatch.setattr(app, "_filters", [grey])
        filtered = canvas.render_lines(Region(0, 0, width, height))
        assert filtered[2] == canvas.render_line(2).apply_filter(grey, canvas.background_colors[1])
        assert filtered[2] != canvas.render_line(2)


async def test_a_row_replaced_after_the_screen_painted_it_is_freed_without_the_garbage_collector():
    # The screen divides a row's Strip at the canvas's edges, and a Strip
    # divided into itself caches itself: without the canvas letting go of that
    # cache, every changed row left a reference cycle for the collector
    # (18,000 objects a second in compare mode).
    app = square_app()
    async with app.run_test(size=(80, 24)) as pilot:
        canvas = app.canvas
        rows = render_rows(app.session.world, "braille", canvas.view)
        canvas.show(with_row(rows, 4, "a" * canvas.view.cols), canvas.view)
        await pilot.pause()
        painted = canvas.render_line(4)
        assert painted.divide([canvas.view.cols]) == [painted]  # as the screen divides it
        del painted
        gc.disable()
        try:
            gc.collect()
            canvas.show(with_row(rows, 4, "b" * canvas.view.cols), canvas.view)
            assert gc.collect() == 0  # the old row's Strip went at once, by reference counting
        finally:
            gc.enable()


def record_updates(app: VerletApp, monkeypatch) -> list[str]:
    """The text of each screen update the app writes."""
    updates: list[str] = []
    display = app._display

    def recording_display(screen, renderable) -> None:
        if renderable is not None:
            updates.append("".join(segment.text for segment in app.console.render(renderable)))
        display(screen, renderable)

    monkeypatch.setattr(app, "_display", recording_display)
    return updates


async def test_a_slow_picture_is_painted_whole_when_stepped_by_hand_and_in_slices_live(monkeypatch):
    row_segments = canvas_module.row_segments

    def slow_row_segments(row, base=None):
        time.sleep(0.005)  # 20 rows: 100 ms a picture, several slices
        return row_segments(row, base)

    monkeypatch.setattr(canvas_module, "row_segments", slow_row_segments)
    app = square_app()
    updates = record_updates(app, monkeypatch)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        canvas = app.canvas
        # Stepped by hand (recording, snapshots), a frame is painted whole at once.
        canvas.show([[("a" * 40, None)] for _ in range(20)])
        await pilot.pause()
        with_a = [update.count("a" * 40) for update in updates if "a" * 40 in update]
        assert with_a == [20]
        # Live, a slice of rows at each screen update, every row in the end.
        canvas.sliced = True
        canvas.show([[("b" * 40, None)] for _ in range(20)])
        await wait_until(pilot, lambda: sum(update.count("b" * 40) for update in updates) >= 20)
        with_b = [update.count("b" * 40) for update in updates if "b" * 40 in update]
        assert len(with_b) > 2 and sum(with_b) == 20


async def test_a_big_picture_is_painted_a_bounded_slice_at_a_time_as_the_terminal_takes_it(monkeypatch):
    # A slice is at most SLICE_RUNS runs (each a colour change: bytes to
    # write), and the next waits until the terminal has begun to take the
    # one before: a key's repaint never queues behind a whole big picture.
    monkeypatch.setattr(canvas_module, "SLICE_RUNS", 100)  # 3 rows of 40 runs
    # The bound alone, not the time a run took to paint (`PAINT_SLICE`):
    # measured on a loaded machine, that made the first slice 2 rows or fewer.
    monkeypatch.setattr(canvas_module, "PAINT_SLICE", float("inf"))
    app = square_app()
    updates = record_updates(app, monkeypatch)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        output = queue.Queue()  # Textual's Linux driver writes from a thread this feeds
        app._driver._writer_thread = SimpleNamespace(_queue=output)
        output.put("an update the terminal has yet to take")
        canvas = app.canvas
        canvas.sliced = True
        row = [("b", ("#010101", "#020202")[x % 2]) for x in range(40)]
        canvas.show([list(row) for _ in range(20)])
        # The first slice, however loaded the machine; then no more while
        # the terminal has not taken it.
        await wait_until(pilot, lambda: sum(update.count("b" * 40) for update in updates) >= 3)
        for _ in range(10):
            await pilot.pause(0.01)
        assert sum(update.count("b" * 40) for update in updates) == 3
        output.get()  # taken
        # However long a loaded machine takes to paint them all (a fixed half
        # second was not always enough while other work ran beside it).
        await wait_until(pilot, lambda: sum(update.count("b" * 40) for update in updates) >= 20)
        painted = [update.count("b" * 40) for update in updates if "b" * 40 in update]
        assert sum(painted) == 20 and max(painted) == 3
