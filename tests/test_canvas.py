"""The canvas repaints only what changed (issue 9): the rows that differ from
the frame before, each Strip built once; focus rebuilds them all."""

from __future__ import annotations

from app.launch import Launch
from app.render import render_rows
from app.tui import VerletApp


async def test_only_changed_rows_get_new_strips_and_an_unchanged_frame_none():
    app = VerletApp(Launch("square", {}, "braille", (40, 20)), realtime=False)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        canvas = app.canvas
        rows = render_rows(app.session.world, "braille")
        canvas.show(rows)
        before = [canvas.render_line(y) for y in range(len(rows))]
        canvas.show([list(row) for row in rows])  # equal rows, new lists
        assert [canvas.render_line(y) for y in range(len(rows))] == before
        assert all(a is b for a, b in zip(before, (canvas.render_line(y) for y in range(len(rows)))))
        changed = [list(row) for row in rows]
        changed[7] = [("x" * 40, None)]
        canvas.show(changed)
        after = [canvas.render_line(y) for y in range(len(rows))]
        assert [y for y in range(len(rows)) if after[y] is not before[y]] == [7]
        assert after[7].text == "x" * 40


async def test_a_focus_change_repaints_every_row_in_the_new_background():
    app = VerletApp(Launch("square", {}, "braille", (40, 20)), realtime=False)
    async with app.run_test(size=(80, 24)) as pilot:
        canvas = app.canvas
        focused = canvas.render_line(0)
        app.query_one("#slider-damping").focus()
        await pilot.pause()
        unfocused = canvas.render_line(0)
        assert unfocused is not focused
        assert unfocused.text == focused.text
        assert {s.style.bgcolor for s in unfocused} != {s.style.bgcolor for s in focused}
