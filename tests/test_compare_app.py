"""Compare mode in the app (issue 10): every key and palette command, the
panel editing A or B and marking what differs, the readouts and divergence,
lockstep through keys and the mouse, the layouts and the too-small message.

`realtime=False`: nothing moves unless a test calls `app.advance()`.
"""

from __future__ import annotations

import pytest
from textual.widget import Widget
from textual.widgets import Label, Static

from app.commands import VerletCommands
from app.compare import divergence
from app.launch import Launch
from app.tui import VerletApp, canvas_size, compare_canvas_size, compare_sizes
from app.widgets.convergence import ConvergenceView
from app.widgets.param_panel import ParamPanel
from app.widgets.param_row import ParamRow
from app.widgets.sparkline import Sparkline
from physics import SCENES

WIDE = (130, 30)


def make_app(scene: str = "cloth", overrides: dict | None = None, compare: dict | None = None) -> VerletApp:
    return VerletApp(Launch(scene, dict(overrides or {}), "braille", (40, 20), compare=compare), realtime=False)


def positions(app: VerletApp) -> list[list[tuple[float, float]]]:
    return [session.world.positions() for session in app.loop.sessions]


def text_of(app: VerletApp, selector: str) -> str:
    return str(app.query_one(selector, Static).render())


async def palette(app: VerletApp, title: str) -> None:
    provider = VerletCommands(app.screen)
    hits = [hit async for hit in provider.search(title)]
    best = max(hits, key=lambda hit: hit.score)
    assert best.text == title
    best.command()


async def test_c_enters_compare_mode_with_b_a_copy_of_a_and_both_restarted():
    app = make_app(overrides={"gravity": 12.0})
    async with app.run_test(size=WIDE) as pilot:
        for _ in range(10):
            app.advance()
        await pilot.press("c")
        a, b = app.loop.sessions
        assert app.comparing and app.query_one("#left").has_class("-compare")
        assert b.params == a.params and b.params.gravity == 12.0
        assert positions(app) == [SCENES["cloth"]().positions()] * 2
        assert app.query_one("#world-b").display and app.query_one("#divergence").display
        assert [box.border_title for box in app.query(".world")] == ["A", "B"]
        assert app.query_one(ParamPanel).border_title == "parameters · world A"


async def test_c_again_leaves_keeping_the_world_being_edited():
    app = make_app()
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c", "b")
        assert app.editing == 1
        app.query_one("#slider-damping").focus()
        await pilot.press("home")
        b = app.loop.sessions[1]
        assert b.params.damping == 0.0 and app.loop.sessions[0].params.damping == 0.99
        await pilot.press("escape", "c")
        assert app.loop.sessions == [b] and app.session.params.damping == 0.0
        assert not app.comparing and app.editing == 0
        assert not app.query_one("#world-b").display
        assert "world" not in str(app.query_one(ParamPanel).border_title)


async def test_b_toggles_the_edited_world_only_in_compare_mode():
    app = make_app()
    async with app.run_test(size=WIDE) as pilot:
        assert app.check_action("edit_other", ()) is False  # hidden: there is one world
        await pilot.press("b")
        assert app.editing == 0
        await pilot.press("c", "b")
        assert app.editing == 1
        assert app.query_one(ParamPanel).border_title == "parameters · world B"
        assert app.query_one("#world-b").has_class("-editing")
        assert not app.query_one("#world-a").has_class("-editing")
        await pilot.press("b")
        assert app.editing == 0


async def test_the_panel_edits_one_world_and_marks_each_value_that_differs():
    app = make_app()
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c", "b")
        app.query_one("#slider-damping").focus()
        await pilot.press("left", "left")
        app.query_one("#slider-gravity").focus()
        await pilot.press("pageup")
        a, b = app.loop.sessions
        assert (b.params.damping, b.params.gravity) == (0.97, 30.0)
        assert (a.params.damping, a.params.gravity) == (0.99, 20.0)
        rows = {row.spec.name: row for row in app.query(ParamRow)}
        differing = {name for name, row in rows.items() if row.has_class("-differs")}
        assert differing == {"damping", "gravity"}
        assert str(rows["damping"].query_one(".param-other", Label).render()) == "A 0.99"
        assert str(rows["gravity"].query_one(".param-other", Label).render()) == "A 20"
        await pilot.press("escape", "b")  # now editing A: B's values are the other ones
        assert str(rows["damping"].query_one(".param-other", Label).render()) == "B 0.97"
        assert rows["damping"].slider.value == 0.99


@pytest.mark.parametrize("size", [WIDE, compare_sizes((40, 20))[0]])
async def test_a_differing_value_as_wide_as_its_column_stands_apart_from_slider_and_other(size):
    # B's 0.00033 was cut to "B 0.0003", touching A's value; in the record's
    # smallest terminal, beside the scrollbar, the other value was cut off.
    app = make_app("square", compare={"compliance": 0.00033})
    async with app.run_test(size=size) as pilot:
        await pilot.pause()
        row = next(row for row in app.query(ParamRow) if row.spec.name == "compliance")
        assert row.has_class("-differs")
        for shown in (("0", "B 3e-4"), ("0.00033", "A 0")):  # editing A, then B
            value, other = row.query_one(".param-value", Label), row.query_one(".param-other", Label)
            assert (str(value.render()), str(other.render())) == shown
            # Each is right-aligned in its column, with a free column before it.
            assert row.slider.region.right < value.region.right - len(shown[0])
            assert value.region.right < other.region.right - len(shown[1])
            assert other.region.right <= row.region.right  # nothing cut off
            await pilot.press("b")
            await pilot.pause()


async def test_clicking_a_canvas_picks_its_world_for_the_panel():
    app = make_app("square")
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c")
        await pilot.click("#canvas-b", offset=(1, 1))
        assert app.editing == 1
        await pilot.click("#canvas", offset=(1, 1))
        assert app.editing == 0


async def test_every_input_reaches_both_worlds_at_the_same_frame():
    app = make_app("cloth")
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c")
        for frame in range(1, 40):
            if frame == 3:
                await pilot.press("right")
            if frame == 6:
                await pilot.press("up")
            if frame == 10:  # a drag on B's canvas drags the same point in A
                world = app.loop.sessions[1].world
                await pilot.mouse_down("#canvas-b", offset=(int(world.xs[5]), int(world.ys[5])))
                assert app.loop.sessions[0].world.held == world.held is not None
            if frame == 12:
                await pilot.hover("#canvas-b", offset=(35, 18))
            if frame == 15:
                await pilot.mouse_up("#canvas-b", offset=(35, 18))
            if frame == 20:
                await pilot.press("r")
            if frame == 25:
                await pilot.press("space", "full_stop", "full_stop", "space")
            app.advance()
            a, b = positions(app)
            assert a == b, frame
        await pilot.press("2")  # the rope, in both
        assert [session.scene for session in app.loop.sessions] == ["rope", "rope"]


async def test_the_divergence_line_fits_a_narrow_stacked_layout_whole():
    app = make_app("square")
    async with app.run_test(size=(80, 50)) as pilot:
        await pilot.press("c", "b")
        app.query_one("#slider-gravity").focus()
        await pilot.press("end")
        for _ in range(30):
            app.advance()
        await pilot.pause()
        apart = divergence(*(session.world for session in app.loop.sessions))
        line = app.query_one("#divergence")
        assert apart.max > 10.0  # two digits before the point: the widest it gets here
        assert text_of(app, "#divergence") == f"divergence mean {apart.mean:.3f} max {apart.max:.3f} cells"
        assert len(text_of(app, "#divergence")) <= line.content_size.width


async def test_readouts_show_each_world_and_the_divergence_between_them():
    app = make_app("square")
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c", "b")
        app.query_one("#slider-gravity").focus()
        await pilot.press("end")
        for _ in range(6):
            app.advance()
        a, b = app.loop.sessions
        apart = divergence(a.world, b.world)
        assert apart.max > 1.0
        assert text_of(app, "#divergence") == (
            f"divergence A↔B: mean {apart.mean:.3f} · max {apart.max:.3f} cells")
        readout_a, readout_b = app.readouts
        assert readout_a.metrics == a.metrics() and readout_b.metrics == b.metrics()
        assert readout_a.metrics.energy != readout_b.metrics.energy
        assert "strain" in text_of(app, "#readout-b #readout-speed")
        assert "torn" in text_of(app, "#readout-b #readout-counts")


async def test_new_readout_and_divergence_figures_cost_no_layout(monkeypatch):
    # A layout of this screen costs milliseconds; the readouts change four
    # times a second, so every figure sits in a box of a fixed size.
    app = make_app(compare={"iterations": 3})
    async with app.run_test(size=WIDE) as pilot:
        app.advance()
        await pilot.pause()
        layouts = []
        refresh = Widget.refresh

        def spy(widget, *regions, layout=False, **kwargs):
            if layout:
                layouts.append(widget)
            return refresh(widget, *regions, layout=layout, **kwargs)

        monkeypatch.setattr(Widget, "refresh", spy)
        selectors = ("#divergence", "#readout #energy-max", "#readout-b #energy-max", "#readout #readout-speed",
                     "#readout-b #readout-counts", "#error-figures")
        before = [text_of(app, selector) for selector in selectors]
        for _ in range(8):
            app.action_kick_up()  # the energy's maximum goes up
            app.advance()
            await pilot.pause()
        after = [text_of(app, selector) for selector in selectors]
        assert all(old != new for old, new in zip(before, after)), (before, after)
        assert layouts == []
        assert app.readouts[1].query_one(Sparkline).data != []


async def test_palette_copies_and_swaps():
    app = make_app("square")
    async with app.run_test(size=WIDE) as pilot:
        provider = VerletCommands(app.screen)
        assert "Compare: swap A and B" not in [hit.text async for hit in provider.discover()]
        await palette(app, "Compare mode: enter")
        await pilot.pause()
        assert app.comparing
        await pilot.press("b")
        app.query_one("#slider-bounce").focus()
        await pilot.press("home")
        a, b = app.loop.sessions
        await palette(app, "Compare: swap A and B")
        await pilot.pause()
        assert app.loop.sessions == [b, a] and app.loop.sessions[0].params.bounce == 0.0
        await palette(app, "Compare: copy A → B")
        await pilot.pause()
        assert a.params.bounce == 0.0
        a.update({"gravity": 5.0})  # as if edited
        await palette(app, "Compare: copy B → A")
        await pilot.pause()
        assert b.params == a.params
        await palette(app, "Compare: edit the other world")
        await pilot.pause()
        assert app.editing == 0
        await palette(app, "Compare mode: leave")
        await pilot.pause()
        assert not app.comparing


async def test_launch_in_compare_mode_b_is_a_plus_the_changes():
    app = make_app("cloth", {"gravity": 12.0}, compare={"damping": 0.9})
    async with app.run_test(size=WIDE):
        a, b = app.loop.sessions
        assert app.comparing
        assert a.params.damping == 0.99 and b.params.damping == 0.9
        assert b.params.gravity == 12.0
        assert positions(app)[0] == positions(app)[1]


async def test_side_by_side_when_wide_one_above_the_other_when_tall():
    side, stacked = compare_sizes((40, 20))
    assert side == (124, 27) and stacked == (80, 50)
    app = make_app("square", compare={})
    async with app.run_test(size=side) as pilot:
        a, b = app.canvases
        assert not app.screen.has_class("-too-small")
        assert b.region.x >= a.region.right and b.region.y == a.region.y
        assert a.size == b.size == (40, 20)  # at the smallest, each canvas is the world's size
        await pilot.resize_terminal(*stacked)
        await pilot.pause()
        assert app.query_one("#worlds").has_class("-stacked")
        assert not app.screen.has_class("-too-small")
        assert b.region.y >= a.region.bottom and b.region.x == a.region.x
        assert a.size == b.size == (40, 20)


@pytest.mark.parametrize(("terminal", "canvas"), [((130, 30), (43, 23)), ((100, 50), (60, 20)),
                                                  ((100, 51), (60, 20)), ((160, 60), (58, 53))])
async def test_each_world_gets_its_own_canvas_and_its_picture_fits_it(terminal, canvas):
    app = make_app("cloth", compare={})
    async with app.run_test(size=terminal) as pilot:
        await pilot.pause()
        a, b = app.canvases
        # Both pictures are drawn for the smaller canvas when the space does not halve evenly.
        assert min(a.size.width, b.size.width) == canvas[0] and min(a.size.height, b.size.height) == canvas[1]
        assert abs(a.size.width - b.size.width) + abs(a.size.height - b.size.height) <= 1
        assert compare_canvas_size(terminal, stacked=app.query_one("#worlds").has_class("-stacked")) == canvas
        app.advance()
        await pilot.pause()
        scale = min(canvas[0] / 40, canvas[1] / 20)
        assert [canvas.view.scale for canvas in app.canvases] == [scale, scale]
        assert [len(canvas._rows) for canvas in app.canvases] == [canvas[1]] * 2
        await pilot.press("c")  # back to one world: it takes the whole canvas again
        await pilot.pause()
        assert a.size == canvas_size(terminal)


async def test_too_small_for_compare_mode_names_both_sizes_and_c_leaves():
    app = make_app("square")
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.press("c")
        assert app.screen.has_class("-too-small")
        message = text_of(app, "#too-small")
        assert "124×27 (A and B side by side)" in message
        assert "80×50 (one above the other)" in message
        assert "this one is 100×30" in message
        await pilot.press("c")
        assert not app.screen.has_class("-too-small")


# -- snapshots ---------------------------------------------------------------------------


def advancing(frames: int, keys: dict[int, tuple[str, ...]] | None = None):
    keys = keys or {}

    async def run_before(pilot) -> None:
        for frame in range(1, frames + 1):
            if frame in keys:
                await pilot.press(*keys[frame])
            pilot.app.advance()
        await pilot.pause()

    return run_before


def test_snapshot_side_by_side(snap_compare):
    """The cloth against B with 3 iterations, kicked twice; the panel edits B."""
    app = make_app("cloth", compare={"iterations": 3})
    assert snap_compare(app, terminal_size=WIDE, run_before=advancing(40, {1: ("b",), 10: ("right", "right")}))


def test_snapshot_one_above_the_other(snap_compare):
    app = make_app("square", compare={"gravity": 50.0, "bounce": 0.5})
    assert snap_compare(app, terminal_size=(100, 50), run_before=advancing(12))


def test_snapshot_too_small_for_compare_mode(snap_compare):
    assert snap_compare(make_app("square", compare={}), terminal_size=(100, 30), run_before=advancing(0))


async def test_tab_goes_from_the_canvas_into_the_panel_in_compare_mode():
    app = make_app("square")
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c", "tab")
        assert app.focused.id == "slider-damping"
        app.query_one("#slider-gravity").focus()
        await pilot.click("#canvas-b", offset=(2, 2))
        assert app.focused is app.canvas and app.editing == 1


async def test_the_panels_convergence_readout_is_of_the_world_it_edits():
    app = make_app("cloth", compare={"iterations": 3})
    async with app.run_test(size=WIDE) as pilot:
        view = app.query_one(ConvergenceView)
        for _ in range(3):
            app.advance()
        assert len(view.convergence.passes) == 10  # A's: 10 iterations
        await pilot.press("b")
        for _ in range(3):
            app.advance()
        await pilot.pause()
        assert view.convergence is app.loop.sessions[1].convergence
        assert len(view.convergence.passes) == 3
