"""Pilot tests of the tuner app (issue 3): every key, slider and mouse action,
screenshots, export/load of presets, recovery, the readout and the palette.

The app runs with `realtime=False`: no timers, so nothing moves unless a test
calls `app.advance()`, and every assertion is about state, never timing.
"""

from __future__ import annotations

import copy
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from textual.color import Color
from textual.widgets import Label, Sparkline, Static

from app import presets
from app.launch import Launch
from app.commands import VerletCommands
from app.render import STYLES, classic_frame, row_text
from app.tui import PANEL_WIDTH, READOUT_HEIGHT, VerletApp, canvas_size
from app.widgets.canvas import Canvas
from app.widgets.param_panel import ParamPanel
from app.widgets.param_row import ParamRow
from app.widgets.readout import ENERGY_HISTORY, Readout
from app.widgets.slider import Slider, snap
from physics import PARAM_SPECS, SCENES, SPECS_BY_NAME, Params

SIZE = (80, 24)


def make_app(scene: str = "square", overrides: dict | None = None, style: str = "braille",
             **kwargs) -> VerletApp:
    return VerletApp(Launch(scene, dict(overrides or {}), style, (40, 20)), realtime=False, **kwargs)


def velocities(world) -> tuple[list[float], list[float]]:
    return ([x - ox for x, ox in zip(world.xs, world.old_xs)],
            [y - oy for y, oy in zip(world.ys, world.old_ys)])


def notifications(app: VerletApp, severity: str | None = None) -> list:
    return [n for n in app._notifications if severity is None or n.severity == severity]


def text_of(app: VerletApp, selector: str) -> str:
    return str(app.query_one(selector, Static).render())


def slider(app: VerletApp, name: str) -> Slider:
    return app.query_one(f"#slider-{name}", Slider)


def value_label(app: VerletApp, name: str) -> str:
    return str(app.query_one(f"#row-{name} .param-value", Label).render())


async def focus_slider(app: VerletApp, pilot, name: str) -> Slider:
    widget = slider(app, name)
    widget.focus()
    await pilot.pause()
    assert app.focused is widget
    return widget


# -- launch and keys on the canvas ---------------------------------------------------


async def test_canvas_has_focus_at_launch():
    app = make_app()
    async with app.run_test(size=SIZE):
        assert isinstance(app.focused, Canvas)
        assert app.focused.id == "canvas"


@pytest.mark.parametrize(("key", "direction"), [("right", 1), ("left", -1)])
async def test_arrow_kicks_like_world_kick(key, direction):
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(3):
            app.advance()
        world = app.session.world
        expected = copy.deepcopy(world)
        expected.kick(direction)
        vx_before, vy_before = velocities(world)
        await pilot.press(key)
        assert world.old_xs == expected.old_xs
        assert world.old_ys == expected.old_ys
        vx_after, vy_after = velocities(world)
        kick = app.session.params.kick
        assert [a - b for a, b in zip(vx_after, vx_before)] == pytest.approx([direction * kick] * 4)
        assert vy_after == vy_before
        # ... and the next frame moves the square that way.
        xs = list(world.xs)
        app.advance()
        assert all((x1 - x0) * direction > 0 for x0, x1 in zip(xs, world.xs))


async def test_up_kicks_vertically():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        expected = copy.deepcopy(world)
        expected.kick(-1, vertical=True)
        vx_before, vy_before = velocities(world)
        await pilot.press("up")
        vx_after, vy_after = velocities(world)
        assert world.old_ys == expected.old_ys
        assert vx_after == vx_before
        assert [a - b for a, b in zip(vy_after, vy_before)] == pytest.approx([-app.session.params.kick] * 4)


async def test_kick_respects_the_kick_parameter_and_skips_pinned_points():
    app = make_app("rope", {"kick": 2.0})
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        before = list(world.old_xs)
        await pilot.press("right")
        for i, (old, new) in enumerate(zip(before, world.old_xs)):
            assert new == (old if world.pinned(i) else old - 2.0)


async def test_space_pauses_and_resumes():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        assert app.paused is False
        await pilot.press("space")
        assert app.paused is True
        assert "PAUSED" in text_of(app, "#readout-speed")
        await pilot.press("space")
        assert app.paused is False
        assert "PAUSED" not in text_of(app, "#readout-speed")


async def test_full_stop_steps_one_frame_only_while_paused():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        # Not paused: the binding is not available and nothing happens.
        assert not app.check_action("step_once", ())
        ys = list(world.ys)
        await pilot.press("full_stop")
        assert world.frame == 0
        assert world.ys == ys
        await pilot.press("space")
        assert app.check_action("step_once", ())
        await pilot.press("full_stop")
        assert world.frame == 1
        assert world.ys != ys
        await pilot.press("full_stop", "full_stop")
        assert world.frame == 3
        assert "frame 3" in text_of(app, "#readout-speed")


async def test_r_restarts_the_scene():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        initial = app.session.world.positions()
        await pilot.press("right")
        for _ in range(15):
            app.advance()
        assert app.session.world.positions() != initial
        await pilot.press("r")
        assert app.session.world.positions() == initial
        assert app.session.world.frame == 0
        assert velocities(app.session.world) == ([0.0] * 4, [0.0] * 4)


async def test_r_keeps_the_users_parameters():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        app.session.set_param("gravity", 3.0)
        await pilot.press("r")
        assert app.session.world.params.gravity == 3.0


@pytest.mark.parametrize(("key", "scene"), [(str(n % 10), name) for n, name in enumerate(SCENES, start=1)])
async def test_number_keys_switch_scene(key, scene):
    app = make_app("square" if scene != "square" else "rope")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press(key)
        assert app.session.scene == scene
        world = app.session.world
        fresh = SCENES[scene](SCENES[scene].params(), 40, 20)
        assert world.positions() == fresh.positions()
        assert world.params == SCENES[scene].params()
        # The panel shows the scene's recommendations.
        for spec in PARAM_SPECS:
            assert slider(app, spec.name).value == pytest.approx(getattr(world.params, spec.name))
        assert scene in app.query_one(ParamPanel).border_subtitle


async def test_cloth_scene_key_shows_its_recommended_tear_on_the_slider():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        assert slider(app, "tear").value == 0.0
        await pilot.press("3")
        assert app.session.scene == "cloth"
        assert app.session.params.tear == 0.9
        assert slider(app, "tear").value == 0.9
        assert value_label(app, "tear") == "0.90"
        # A scene's recommendation is not a user change, so the row is not "modified".
        assert not app.query_one("#row-tear", ParamRow).has_class("-modified")
        assert slider(app, "tear").default == 0.9


async def test_scene_switch_keeps_user_override_on_panel():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "gravity")
        await pilot.press("end")
        await pilot.press("escape", "4")
        assert app.session.scene == "bridge"
        assert app.session.params.gravity == 100.0
        assert slider(app, "gravity").value == 100.0
        assert app.query_one("#row-gravity", ParamRow).has_class("-modified")


async def test_v_cycles_styles():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        seen = [app.style_name]
        for _ in range(3):
            await pilot.press("v")
            seen.append(app.style_name)
        assert seen == ["braille", "classic", "strain", "braille"]
        assert tuple(seen[:3]) == STYLES


async def test_classic_style_draws_the_classic_frame_on_the_canvas():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("v")
        await pilot.pause()
        canvas = app.canvas
        lines = [canvas.render_line(y).text for y in range(20)]
        assert lines == classic_frame(app.session.world)
        assert "X" in "".join(lines)


# -- focus and the panel -------------------------------------------------------------


async def test_tab_moves_into_panel_and_escape_back():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        panel = app.query_one(ParamPanel)
        await pilot.press("tab")
        assert app.focused is not app.canvas
        assert app.focused in panel.walk_children() or app.focused is panel
        await pilot.press("escape")
        assert app.focused is app.canvas


async def test_first_tab_lands_on_a_slider_so_arrows_adjust_at_once():
    # Issue 3: "Tab moves into the panel ... ←/→ adjust". One Tab from the
    # canvas should reach the first slider; the panel container itself is not
    # a useful stop (←/→ there neither adjust nor kick).
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("tab")
        assert app.focused is slider(app, "damping")
        await pilot.press("left")
        assert app.session.params.damping == 0.98


async def test_tab_from_the_canvas_goes_back_to_the_slider_last_used():
    # A newcomer tuning gravity, back on the canvas to kick, had to walk the
    # panel from damping down to it again with every tab.
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "gravity")
        await pilot.press("down", "escape")
        assert app.focused is app.canvas
        await pilot.press("tab")
        assert app.focused is slider(app, "iterations")
        await pilot.press("tab")
        assert app.focused is slider(app, "timestep")      # on a slider, tab still goes on


async def test_a_slider_focused_at_the_foot_of_a_short_panel_is_scrolled_out_from_under_the_convergence_view():
    from app.widgets.convergence import ConvergenceView

    app = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("tab", *["down"] * (len(PARAM_SPECS) - 1))
        await pilot.pause()
        last = slider(app, PARAM_SPECS[-1].name)
        assert app.focused is last
        panel = app.query_one(ParamPanel).region
        assert panel.contains_region(last.region)
        assert not last.region.overlaps(app.query_one(ConvergenceView).region)


async def test_tab_walks_through_every_slider_in_table_order():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        seen = []
        for _ in range(len(PARAM_SPECS) + 2):
            await pilot.press("tab")
            if isinstance(app.focused, Slider):
                seen.append(app.focused.id)
        assert seen[: len(PARAM_SPECS)] == [f"slider-{spec.name}" for spec in PARAM_SPECS]


async def test_escape_from_a_slider_returns_to_canvas_and_arrows_kick_again():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "damping")
        await pilot.press("escape")
        assert app.focused is app.canvas
        before = list(app.session.world.old_xs)
        await pilot.press("right")
        assert app.session.world.old_xs != before
        assert app.session.params.damping == 0.99


@pytest.mark.parametrize(
    ("name", "keys", "expected"),
    [
        ("gravity", ("end",), 100.0),
        ("gravity", ("home",), -50.0),
        ("gravity", ("right",), 21.0),
        ("gravity", ("left", "left"), 18.0),
        ("gravity", ("pageup",), 30.0),
        ("damping", ("left",), 0.98),
        ("damping", ("right",), 1.0),
        ("timestep", ("right", "right", "right"), 0.19),
        ("iterations", ("end",), 50),
        ("iterations", ("home",), 1),
        ("compliance", ("right",), "one step"),
        ("tear", ("right",), "one step"),
        ("kick", ("left",), "one step down"),
    ],
)
async def test_slider_keys_change_the_parameter(name, keys, expected):
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, name)
        world_before = list(app.session.world.old_xs)
        spec = SPECS_BY_NAME[name]
        if expected == "one step":
            expected = round(getattr(app.session.params, name) + spec.step, spec.decimals)
        elif expected == "one step down":
            expected = round(getattr(app.session.params, name) - spec.step, spec.decimals)
        await pilot.press(*keys)
        value = getattr(app.session.params, name)
        assert value == expected
        assert type(value) is SPECS_BY_NAME[name].kind
        assert app.session.overrides[name] == expected
        assert value_label(app, name) == SPECS_BY_NAME[name].format(expected)
        assert app.query_one(f"#row-{name}", ParamRow).has_class("-modified")
        # ←/→ went to the slider, not to the canvas as kicks.
        assert app.session.world.old_xs == world_before


async def test_d_resets_focused_slider_to_scene_default():
    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "tear")
        await pilot.press("end")
        assert app.session.params.tear == 3.0
        await focus_slider(app, pilot, "gravity")
        await pilot.press("end")
        await focus_slider(app, pilot, "tear")
        await pilot.press("d")
        # The cloth's recommendation (0.9), not the table's default (0.0).
        assert app.session.params.tear == 0.9
        assert slider(app, "tear").value == 0.9
        assert "tear" not in app.session.overrides
        assert not app.query_one("#row-tear", ParamRow).has_class("-modified")
        # Only the focused one.
        assert app.session.params.gravity == 100.0


async def test_preset_values_follow_into_the_next_scene_even_equal_to_its_own():
    # Issue 8: an exported bridge preset, then `3`: the cloth used to come up
    # with iterations 10, substeps 1 and tear 0.90.
    app = make_app("bridge", {"iterations": 5, "substeps": 10, "tear": 0.0})
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("3")
        params = app.session.params
        assert (params.iterations, params.substeps, params.tear) == (5, 10, 0.0)
        for name in ("iterations", "substeps", "tear"):
            assert app.query_one(f"#row-{name}", ParamRow).has_class("-modified")
        assert slider(app, "iterations").value == 5


async def test_a_slider_moved_back_to_the_scene_value_stays_the_users_until_d():
    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "tear")
        await pilot.press("right", "left")
        assert app.session.overrides == {"tear": 0.9}
        assert app.query_one("#row-tear", ParamRow).has_class("-modified")
        await pilot.press("d")
        assert app.session.overrides == {}
        assert not app.query_one("#row-tear", ParamRow).has_class("-modified")
        await pilot.press("escape", "1")
        assert app.session.params.tear == 0.0  # handed back: the square's own


async def test_tooltips_name_the_scene_default_that_d_goes_back_to():
    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        assert "scene default 10" in str(slider(app, "iterations").tooltip)
        assert "scene default 0.90" in str(slider(app, "tear").tooltip)
        await pilot.press("1")
        assert "scene default 5" in str(slider(app, "iterations").tooltip)
        await focus_slider(app, pilot, "iterations")
        await pilot.press("right", "d")
        assert app.session.params.iterations == 5


async def test_shift_d_resets_every_parameter():
    app = make_app("wheel")
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "gravity")
        await pilot.press("home")
        await focus_slider(app, pilot, "compliance")
        await pilot.press("end")
        await focus_slider(app, pilot, "iterations")
        await pilot.press("left")
        assert len(app.session.overrides) == 3
        await pilot.press("D")
        scene_params = SCENES["wheel"].params()
        assert app.session.params == scene_params
        assert app.session.world.params == scene_params
        assert app.session.overrides == {}
        for spec in PARAM_SPECS:
            assert slider(app, spec.name).value == pytest.approx(getattr(scene_params, spec.name))
            assert not app.query_one(f"#row-{spec.name}", ParamRow).has_class("-modified")


async def test_slider_change_takes_effect_on_the_next_frame():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "gravity")
        await pilot.press("end")
        assert app.session.world.params.gravity == 100.0
        app.advance()
        reference = SCENES["square"](Params(gravity=100.0))
        reference.step()
        assert app.session.world.positions() == reference.positions()


async def test_click_on_slider_track_sets_value():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        damping = slider(app, "damping")
        width = damping.content_size.width
        assert width > 2
        await pilot.click("#slider-damping", offset=(0, 0))
        assert app.session.params.damping == 0.0
        await pilot.click("#slider-damping", offset=(width - 1, 0))
        assert app.session.params.damping == 1.0
        middle = width // 2
        await pilot.click("#slider-damping", offset=(middle, 0))
        expected = snap(middle / (width - 1), 0.0, 1.0, 0.01, 2)
        assert app.session.params.damping == expected
        assert app.session.world.params.damping == expected
        assert value_label(app, "damping") == f"{expected:.2f}"


async def test_drag_on_slider_track_follows_the_pointer():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        gravity = slider(app, "gravity")
        width = gravity.content_size.width
        await pilot.mouse_down("#slider-gravity", offset=(0, 0))
        assert app.session.params.gravity == -50.0
        await pilot.hover("#slider-gravity", offset=(width - 1, 0))
        assert app.session.params.gravity == 100.0
        await pilot.mouse_up("#slider-gravity", offset=(width - 1, 0))
        assert app.session.params.gravity == 100.0


# -- the mouse on the canvas -----------------------------------------------------------


def cell_of(world, i: int) -> tuple[int, int]:
    return int(world.xs[i]), int(world.ys[i])


async def test_drag_grabs_moves_and_throws_a_point():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        start = cell_of(world, 0)
        assert start == (10, 5)
        await pilot.mouse_down("#canvas", offset=start)
        assert world.held == 0
        assert app.focused is app.canvas
        target = (16, 9)
        await pilot.hover("#canvas", offset=target)
        assert world.held == 0
        app.advance()
        # The held point is exactly where the pointer is (cell centre).
        assert (world.xs[0], world.ys[0]) == (16.5, 9.5)
        await pilot.mouse_up("#canvas", offset=target)
        assert world.held is None
        assert not world.pinned(0)
        # It keeps the speed of the last frame's move: the throw.
        vx, vy = velocities(world)
        assert vx[0] == pytest.approx(16.5 - 10.0)
        assert vy[0] == pytest.approx(9.5 - 5.0)
        app.advance()
        assert world.xs[0] > 16.5


async def test_drag_with_posted_messages_when_pointer_moves():
    # The same through Canvas messages, for positions the Pilot cannot reach.
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        canvas = app.canvas
        canvas.post_message(Canvas.Pressed(canvas, 20.4, 15.3, 1))
        await pilot.pause()
        assert world.held == 2
        canvas.post_message(Canvas.Dragged(30.0, 3.0))
        await pilot.pause()
        app.advance()
        assert (world.xs[2], world.ys[2]) == (30.0, 3.0)
        canvas.post_message(Canvas.Released())
        await pilot.pause()
        assert world.held is None
        assert velocities(world)[0][2] == pytest.approx(10.0)


async def test_drag_while_paused_moves_the_point_at_once_and_redraws():
    app = make_app(style="classic")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("space")
        world = app.session.world
        frame = world.frame
        await pilot.mouse_down("#canvas", offset=cell_of(world, 0))
        await pilot.hover("#canvas", offset=(3, 2))
        await pilot.pause()
        assert (world.xs[0], world.ys[0]) == (3.5, 2.5)
        assert world.frame == frame  # no time passed
        assert classic_frame(world)[2][3] == "X"
        assert app.canvas.render_line(2).text == classic_frame(world)[2]
        await pilot.mouse_up("#canvas", offset=(3, 2))
        assert velocities(world)[0][0] == 0.0  # placed, not thrown


async def test_press_far_from_every_point_grabs_nothing():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        await pilot.mouse_down("#canvas", offset=(35, 1))
        assert world.held is None
        await pilot.mouse_up("#canvas", offset=(35, 1))
        assert world.held is None


async def test_right_click_toggles_pin():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        await pilot.click("#canvas", offset=cell_of(world, 1), button=3)
        assert world.pinned(1)
        assert world.held is None
        position = (world.xs[1], world.ys[1])
        for _ in range(10):
            app.advance()
        assert (world.xs[1], world.ys[1]) == position
        assert not world.pinned(0)
        await pilot.click("#canvas", offset=cell_of(world, 1), button=3)
        assert not world.pinned(1)
        app.advance()
        assert (world.xs[1], world.ys[1]) != position


async def test_dragging_cloth_hard_tears_it():
    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        world = app.session.world
        assert world.broken == 0
        # A free point in the bottom row, in the middle.
        bottom = max(world.ys)
        row = [i for i in range(world.point_count) if world.ys[i] == bottom]
        i = row[len(row) // 2]
        await pilot.mouse_down("#canvas", offset=cell_of(world, i))
        assert world.held == i
        await pilot.hover("#canvas", offset=(1, 18))
        for _ in range(30):
            app.advance()
        assert world.broken > 0
        assert world.stick_count < SCENES["cloth"]().stick_count
        await pilot.mouse_up("#canvas", offset=(1, 18))
        assert world.held is None
        await pilot.pause()
        assert f"{world.broken} torn" in text_of(app, "#readout-counts")


# -- screenshots and presets -----------------------------------------------------------


async def test_s_saves_svg_screenshot(tmp_path):
    shots = tmp_path / "shots" / "deeper"
    app = make_app("rope", screenshot_dir=shots)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("s")
        files = list(shots.glob("*.svg"))
        assert len(files) == 1
        assert "rope" in files[0].name
        root = ET.parse(files[0]).getroot()
        assert root.tag.endswith("svg")
        saved = [n for n in notifications(app) if str(files[0]) in str(n.message)]
        assert saved and saved[0].severity == "information"
        await pilot.press("s")
        assert len(list(shots.glob("*.svg"))) == 2  # never overwrites


async def test_s_notification_gives_the_absolute_path(tmp_path, monkeypatch):
    # So a browser tab of `verlet-tui serve` says where on the server it went.
    monkeypatch.chdir(tmp_path)
    app = make_app(screenshot_dir=Path("shots"))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("s")
        (saved,) = (tmp_path / "shots").glob("*.svg")
        assert [n.message for n in notifications(app)] == [str(saved)]


async def test_s_into_unwritable_folder_notifies_error_and_carries_on(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    app = make_app(screenshot_dir=blocker / "shots")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("s")
        errors = notifications(app, "error")
        assert len(errors) == 1
        assert str(blocker / "shots") in errors[0].message
        assert app.is_running
        before = list(app.session.world.old_xs)
        await pilot.press("right")
        assert app.session.world.old_xs != before


async def test_e_exports_params_that_load_back_identically(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "timestep")
        await pilot.press("right", "right", "right")  # 0.19: not exactly representable sums
        await focus_slider(app, pilot, "compliance")
        await pilot.press("right", "right", "right")
        await pilot.press("escape", "e", "enter")  # the chooser's first entry: TOML preset
        files = list(tmp_path.glob("*.toml"))
        assert len(files) == 1
        assert "cloth" in files[0].name
        preset = presets.load(files[0])
        assert preset.scene == "cloth"
        assert preset.style == "braille"
        assert preset.resolved() == app.session.params
        # Only what differs from the cloth's own values is the user's.
        assert preset.params == {"timestep": 0.19, "compliance": 1.6e-06}  # three log-scale stops
        assert any(str(files[0]) in str(n.message) for n in notifications(app, "information"))


async def test_export_saves_the_style_and_loading_brings_it_back(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app("wheel", style="strain")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("e", "enter")
        files = list(tmp_path.glob("*.toml"))
        await pilot.press("v")
        assert app.style_name != "strain"
        app.load_preset(files[0])
        await pilot.pause()
        assert app.style_name == "strain"


@pytest.mark.parametrize("width", [80, 100])
async def test_the_export_toast_shows_the_whole_path_on_one_line(tmp_path, monkeypatch, width):
    # Issue 8: the toast broke the file name across lines (".to" / "ml").
    from textual.widgets._toast import Toast

    import tempfile

    with tempfile.TemporaryDirectory(prefix="verlet-toast-", dir="/tmp") as scratch:
        monkeypatch.chdir(scratch)
        app = make_app("cloth")
        async with app.run_test(size=(width, 24), notifications=True) as pilot:
            await pilot.press("e", "enter")
            await pilot.pause()
            path = str(next(Path(scratch).glob("*.toml")))
            assert width // 2 < len(path) < width - 6      # wider than a default toast
            toast = app.query_one(Toast)
            lines = [strip.text for strip in toast.render_lines(toast.region.reset_offset)]
            assert any(path in line for line in lines), lines


async def test_load_bad_preset_notifies_and_changes_nothing(tmp_path):
    bad_files = {
        "syntax.toml": "gravity = = 3\n",
        "unknown.toml": "gravty = 3.0\n",
        "range.toml": 'scene = "rope"\ngravity = 1e9\n',
        "scene.toml": 'scene = "nope"\n',
        "type.toml": 'damping = "high"\n',
    }
    app = make_app("cloth", {"gravity": 7.0})
    async with app.run_test(size=SIZE) as pilot:
        before = (app.session.scene, app.session.params, dict(app.session.overrides))
        for count, (name, text) in enumerate(bad_files.items(), start=1):
            path = tmp_path / name
            path.write_text(text)
            app.load_preset(path)
            await pilot.pause()
            errors = notifications(app, "error")
            assert len(errors) == count, name
            assert name in errors[-1].message
            assert (app.session.scene, app.session.params, app.session.overrides) == before
            assert app.session.world.params == before[1]
            assert slider(app, "gravity").value == 7.0
        app.load_preset(tmp_path / "missing.toml")
        await pilot.pause()
        assert "missing.toml" in notifications(app, "error")[-1].message
        assert app.session.params == before[1]


async def test_load_good_preset_applies_and_updates_panel(tmp_path):
    path = tmp_path / "good.toml"
    path.write_text('scene = "rope"\ngravity = 12\niterations = 7\n')
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        app.load_preset(path)
        await pilot.pause()
        assert app.session.scene == "rope"
        assert app.session.params.gravity == 12.0
        assert app.session.params.iterations == 7
        assert app.session.world.params == app.session.params
        assert slider(app, "gravity").value == 12.0
        assert value_label(app, "gravity") == "12"
        assert slider(app, "iterations").value == 7
        assert app.query_one("#row-gravity", ParamRow).has_class("-modified")
        assert not notifications(app, "error")


# -- robustness ------------------------------------------------------------------------


async def test_non_finite_world_warns_and_resets():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(5):
            app.advance()
        app.session.world.xs[0] = math.nan
        app.advance()
        await pilot.pause()
        warnings = notifications(app, "warning")
        assert len(warnings) == 1
        world = app.session.world
        assert world.is_finite()
        assert world.frame == 0
        assert world.positions() == SCENES["square"]().positions()
        assert app.is_running
        app.advance()
        assert app.session.world.frame == 1


async def test_too_small_terminal_shows_needed_size_then_recovers():
    app = make_app()
    async with app.run_test(size=(60, 20)) as pilot:
        await pilot.pause()
        assert app.screen.has_class("-too-small")
        message = text_of(app, "#too-small")
        assert "80×24" in message
        assert "60×20" in message
        assert app.query_one("#too-small").display
        assert app.query_one("#too-small").region.width > 0
        assert app.query_one("#main").region.area == 0
        await pilot.resize_terminal(80, 24)
        await pilot.pause()
        assert not app.screen.has_class("-too-small")
        assert app.query_one("#too-small").region.area == 0
        assert app.canvas.region.width == 40 and app.canvas.region.height == 20


@pytest.mark.parametrize("terminal", [(80, 24), (100, 30), (143, 41)])
async def test_the_layout_gives_the_canvas_what_the_size_arithmetic_says(terminal):
    # needed_size and the recorder's terminal sizes rest on canvas_size.
    app = make_app()
    async with app.run_test(size=terminal) as pilot:
        await pilot.pause()
        assert app.query_one("#panel").outer_size.width == PANEL_WIDTH
        assert app.query_one(Readout).outer_size.height == READOUT_HEIGHT
        assert tuple(app.canvas.size) == canvas_size(terminal)


async def test_the_panel_made_larger_is_the_panel_launched_at_that_size():
    # At 80x24 the panel scrolls; its scrollbar, two columns, must not stay
    # (the key help wrapped beside it, then too tall for the larger panel).
    async def panel_at(size: tuple[int, int], launched: tuple[int, int]) -> tuple:
        app = make_app()
        async with app.run_test(size=launched) as pilot:
            await pilot.resize_terminal(*size)
            await pilot.pause()
            panel = app.query_one("#panel")
            return panel.show_vertical_scrollbar, app.query_one("#keys-help").outer_size

    assert await panel_at((100, 30), launched=(80, 24)) == await panel_at((100, 30), launched=(100, 30))


@pytest.mark.parametrize("terminal", [(80, 24), (100, 27)])
async def test_every_line_of_the_key_help_fits_beside_the_panels_scrollbar(terminal):
    # The panel scrolls at both sizes; a line wider than what the scrollbar
    # leaves was cut with an ellipsis ("? he…").
    from app.widgets.param_panel import KEYS_HELP
    from rich.cells import cell_len
    app = make_app()
    async with app.run_test(size=terminal) as pilot:
        await pilot.pause()
        assert app.query_one("#panel").show_vertical_scrollbar
        width = app.query_one("#keys-help").content_size.width
        assert max(cell_len(line) for line in KEYS_HELP.splitlines()) <= width


@pytest.mark.parametrize("terminal", [(80, 24), (100, 30)])
async def test_the_key_help_names_the_scene_keys_as_the_canvass(terminal):
    # It read "1-9 0 scenes" beside the sliders, where a digit begins a typed value.
    from app.inputs import SCENE_KEYS_TEXT
    app = make_app()
    async with app.run_test(size=terminal) as pilot:
        panel = app.query_one("#panel")
        panel.scroll_end(animate=False)
        await pilot.pause()
        rows = ["".join(segment.text for segment in line) for line in app.screen._compositor.render_strips()]
        (scenes,) = [row for row in rows if f"{SCENE_KEYS_TEXT} scenes" in row]
        assert f"canvas: {SCENE_KEYS_TEXT} scenes" in scenes
        await pilot.press("5")
        await pilot.pause()
        assert app.session.scene == "wheel"  # true on the canvas


async def test_at_100x30_the_panel_shows_every_row_and_the_whole_key_help_unscrolled():
    # Its last key-help line, "right-click pins  e export", was behind the scrollbar.
    from app.widgets.param_panel import KEYS_HELP
    app = make_app()
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        assert not app.query_one("#panel").show_vertical_scrollbar
        rows = ["".join(segment.text for segment in line) for line in app.screen._compositor.render_strips()]
        assert all(any(line in row for row in rows) for line in KEYS_HELP.splitlines())


@pytest.mark.parametrize("terminal", [(80, 24), (100, 30), (120, 40)])
async def test_a_toast_leaves_the_error_it_may_have_changed_in_view(terminal):
    # A scene's toast stood over the panel's error line and its curve of passes.
    app = make_app()
    async with app.run_test(size=terminal, notifications=True) as pilot:
        await pilot.press("0")
        await pilot.pause()
        (toast,) = app.query("Toast")
        for shown in ("#error-figures", "#error-passes"):
            assert not toast.region.overlaps(app.query_one(shown).region)


@pytest.mark.parametrize("terminal", [(80, 24), (100, 27)])
async def test_a_free_column_parts_the_panels_scrollbar_from_what_the_panel_shows(terminal):
    # At 80x24 the thumb was drawn right after a value ("0.60▂"), as one more digit.
    app = make_app()
    async with app.run_test(size=terminal) as pilot:
        await pilot.pause()
        panel = app.query_one("#panel")
        assert panel.show_vertical_scrollbar
        bar = panel.vertical_scrollbar.region
        for scrolled in (0, panel.max_scroll_y):  # the thumb at the top, then at the foot
            panel.scroll_to(y=scrolled, animate=False)
            await pilot.pause()
            shown = [child for child in panel.children if child.region.area]
            assert shown and all(child.region.right < bar.x for child in shown)
            lines = app.screen._compositor.render_strips()
            beside = ["".join(segment.text for segment in lines[y])[bar.x - 1] for y in bar.line_range]
            assert beside == [" "] * bar.height


async def test_the_panel_is_outlined_while_focus_is_in_it():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        panel = app.query_one("#panel")
        await pilot.pause()
        accent = Color.parse(app.current_theme.accent)

        def outlined() -> bool:
            colour = panel.styles.border_top[1]
            return max(abs(colour.r - accent.r), abs(colour.g - accent.g), abs(colour.b - accent.b)) <= 2

        assert not outlined()
        await pilot.press("tab", "down", "down")
        await pilot.pause()
        assert outlined()
        await pilot.press("escape")
        await pilot.pause()
        assert not outlined()


async def test_shrinking_terminal_shows_the_message():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        assert not app.screen.has_class("-too-small")
        await pilot.resize_terminal(70, 24)
        await pilot.pause()
        assert app.screen.has_class("-too-small")
        assert "this one is 70×24" in text_of(app, "#too-small")


async def test_larger_world_needs_a_larger_terminal():
    app = VerletApp(Launch("square", {}, "braille", (60, 30)), realtime=False)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        assert app.screen.has_class("-too-small")
        assert "100×34" in text_of(app, "#too-small")


# -- command palette -------------------------------------------------------------------


async def search(app: VerletApp, query: str) -> list:
    provider = VerletCommands(app.screen)
    return [hit async for hit in provider.search(query)]


async def test_palette_provider_offers_scenes_and_styles(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        provider = VerletCommands(app.screen)
        titles = [hit.text async for hit in provider.discover()]
        for name in SCENES:
            assert f"Scene: {name}" in titles
        for style in STYLES:
            assert f"Style: {style}" in titles
        hits = await search(app, "Scene: bridge")
        best = max(hits, key=lambda hit: hit.score)
        assert best.text == "Scene: bridge"
        best.command()
        await pilot.pause()
        assert app.session.scene == "bridge"
        hits = await search(app, "Style: strain")
        max(hits, key=lambda hit: hit.score).command()
        assert app.style_name == "strain"


async def test_palette_offers_presets_in_cwd(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "soft.toml").write_text("gravity = 5\n")
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        hits = await search(app, "Load preset: soft")
        best = max(hits, key=lambda hit: hit.score)
        assert best.text == "Load preset: soft.toml"
        best.command()
        await pilot.pause()
        assert app.session.params.gravity == 5.0


async def test_palette_says_when_there_is_no_preset_to_load(tmp_path, monkeypatch):
    # A search for "load" said only "No matches found".
    monkeypatch.chdir(tmp_path)
    app = make_app()
    async with app.run_test(size=SIZE, notifications=True) as pilot:
        best = max(await search(app, "load"), key=lambda hit: hit.score)
        assert best.text == "Load preset: none here"
        best.command()
        await pilot.pause()
        (note,) = app._notifications
        assert str(tmp_path) in note.message and "--params FILE" in note.message


async def test_command_palette_ui_switches_scene():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("ctrl+p")
        await pilot.pause()
        await pilot.press(*"Scene: ragdoll")
        for _ in range(20):
            await pilot.pause(0.05)
        await pilot.press("down", "enter")
        for _ in range(10):
            await pilot.pause(0.05)
            if app.session.scene == "ragdoll":
                break
        assert app.session.scene == "ragdoll"


# -- quitting --------------------------------------------------------------------------


async def test_q_quits():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("q")
        await pilot.pause()
    assert not app.is_running
    assert app.return_code == 0


# -- the readout -----------------------------------------------------------------------


async def test_readout_shows_frame_strain_and_counts():
    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(7):
            app.advance()
        await pilot.pause()
        world = app.session.world
        metrics = app.session.metrics()
        speed = text_of(app, "#readout-speed")
        assert "frame 7" in speed
        assert f"strain {metrics.max_strain * 100:.1f}%" in speed
        counts = text_of(app, "#readout-counts")
        assert f"{world.point_count} pts" in counts
        assert f"{world.stick_count} sticks" in counts
        assert "0 torn" in counts
        assert app.readout.frame == 7


async def test_a_frame_like_the_one_on_screen_is_not_repainted(monkeypatch):
    # Nothing is written for an unchanged picture: in a browser tab every
    # repaint crosses the network. With no gravity the square hangs still.
    app = make_app(overrides={"gravity": 0})
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        canvas = app.canvas
        refreshed = []
        for widget in (canvas, app.query_one(ParamPanel)):
            monkeypatch.setattr(widget, "refresh", lambda *args, w=widget, **kwargs: refreshed.append(w.id))
        painted = canvas.frames_painted
        for _ in range(5):
            app.advance()  # the readout too, as it updates with the frame here
        assert refreshed == []
        assert canvas.frames_painted == painted + 5  # the screen shows them all the same
        app.action_kick(1)
        app.advance()
        assert set(refreshed) == {"canvas"}  # once for each row the square moved in


async def test_energy_history_is_bounded():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(ENERGY_HISTORY * 3):
            app.advance()
        await pilot.pause()
        readout = app.query_one(Readout)
        assert len(readout._energy) == ENERGY_HISTORY
        data = readout.query_one(Sparkline).data  # the energy's, not the error passes'
        assert len(data) == ENERGY_HISTORY
        assert data[-1] == pytest.approx(app.session.metrics().energy, rel=1e-3)  # 3 digits kept


async def test_a_world_at_rest_draws_a_level_line():
    """Equal metrics frame after frame were no change to the readout, so the
    sparkline stood still on the last spike instead of running flat."""
    app = make_app(overrides={"gravity": 0.0})
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(10):
            app.advance()
        await pilot.pause()
        data = app.query_one(Readout).query_one(Sparkline).data
        assert len(data) == 11 and len(set(data)) == 1     # the launch's sample and ten more, all equal


async def test_scene_switch_clears_energy_history():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(10):
            app.advance()
        await pilot.press("2")
        readout = app.query_one(Readout)
        assert len(readout._energy) <= 1


# -- panel navigation (issue 8) ----------------------------------------------------------


async def test_up_and_down_move_between_sliders_like_tab():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "gravity")
        await pilot.press("down")
        assert app.focused is slider(app, "iterations")
        await pilot.press("down", "down")
        assert app.focused is slider(app, "kick")
        await pilot.press("up")
        assert app.focused is slider(app, "timestep")
        assert app.session.overrides == {}          # moving changes nothing


async def test_up_on_the_first_slider_and_down_on_the_last_stay_in_the_panel():
    """Leaving the column silently turned the next arrow across into a kick."""
    first, last = PARAM_SPECS[0].name, PARAM_SPECS[-1].name
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, first)
        await pilot.press("up")
        assert app.focused is slider(app, first)
        await focus_slider(app, pilot, last)
        await pilot.press("down", "right")
        assert app.focused is slider(app, last)
        assert set(app.session.overrides) == {last}      # "right" moved it: no kick
        assert not app.query_one(Canvas).has_focus


async def test_arrows_arriving_together_each_move_one_slider_on():
    """Keys typed fast (or pasted by tmux) arrive in one read; each Down asked
    the slider still focused for its neighbour, because focus() only takes
    effect later, so 17 Downs moved one row."""
    from textual import events

    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, PARAM_SPECS[0].name)
        for _ in range(5):
            app.post_message(events.Key("down", None))
        await pilot.pause()
        assert app.focused is slider(app, PARAM_SPECS[5].name)
        for _ in range(3):
            app.post_message(events.Key("up", None))
        await pilot.pause()
        assert app.focused is slider(app, PARAM_SPECS[2].name)


async def test_the_focused_row_has_a_marker_that_is_not_colour_alone():
    from app.widgets.param_row import FOCUS_MARKER

    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "bounce")

        def shown() -> list[str]:
            return [row.spec.name for row in app.query(ParamRow)
                    if row.query_one(".param-marker").styles.visibility == "visible"]

        assert shown() == ["bounce"]
        assert str(app.query_one("#row-bounce .param-marker", Label).render()) == FOCUS_MARKER
        await pilot.press("down")
        assert shown() == ["wall_bounce"]
        await pilot.press("escape")
        assert shown() == []


async def test_the_mouse_wheel_over_a_slider_steps_it():
    from textual import events

    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot._post_mouse_events([events.MouseScrollUp], "#slider-gravity", times=1)
        await pilot._post_mouse_events([events.MouseScrollUp], "#slider-gravity", times=1)
        await pilot.pause()
        assert app.session.params.gravity == 22.0
        await pilot._post_mouse_events([events.MouseScrollDown], "#slider-kick")
        await pilot.pause()
        assert app.session.params.kick == 4.5


# -- help (issue 8) -----------------------------------------------------------------------


def every_binding() -> list[tuple[str, str]]:
    """(key as shown, what it does) for every binding the help must list."""
    from app.tui import help_owners
    from app.widgets.help_screen import key_label

    return [(key_label(key.strip()), binding.tooltip or binding.description)
            for _, owner in help_owners() for binding in owner.BINDINGS
            for key in binding.key.split(",")]


async def test_question_mark_opens_the_help_generated_from_the_bindings_and_esc_closes_it():
    from app.widgets.help_screen import HelpScreen

    app = make_app()
    async with app.run_test(size=(100, 40)) as pilot:
        await pilot.press("question_mark")
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen)
        text = str(app.screen.query_one("#help Static", Static).render())
        for key, what in every_binding():
            line = next((line for line in text.splitlines() if f"  {what}" in line), None)
            shown = line.split(f"  {what}")[0] if line is not None else ""
            # Every digit on one line shows as one "0-9" (a digit on a slider begins a value).
            assert key in shown or (key.isdigit() and "0-9" in shown), (key, what)
        for widget in (Canvas, Slider):
            for action, what in widget.MOUSE_ACTIONS:
                assert action in text and what in text
        for keys, what in VerletApp.TEXTUAL_KEYS:  # ctrl+p and tab: Textual's own
            assert f"{keys}  " in text and what in text
        await pilot.press("escape")
        await pilot.pause()
        assert not isinstance(app.screen, HelpScreen)
        assert isinstance(app.focused, Canvas)


async def test_at_80_columns_the_help_wraps_a_long_description_under_its_column():
    from app.widgets.help_screen import HelpScreen

    app = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("question_mark")
        await pilot.pause()
        help_static = app.screen.query_one("#help Static", Static)
        text = str(help_static.render())
        assert isinstance(app.screen, HelpScreen)
        assert max(map(len, text.splitlines())) <= help_static.size.width
        words = " ".join(text.split())
        for _, what in every_binding() + list(VerletApp.TEXTUAL_KEYS):
            assert " ".join(what.split()) in words, what
        continued = next(line for line in text.splitlines() if line.strip() == "back to one world)")
        assert continued.index("back") == text.splitlines()[1].index("pause")


async def test_a_new_binding_shows_up_in_the_help_by_itself(monkeypatch):
    from textual.binding import Binding

    from app.widgets.help_screen import help_text
    from app.tui import help_owners

    monkeypatch.setattr(Canvas, "BINDINGS", [*Canvas.BINDINGS, Binding("w", "app.bell", "ring", tooltip="ring a bell")])
    assert "w  " in help_text(help_owners()) and "ring a bell" in help_text(help_owners())


def test_the_help_says_a_focused_sliders_keys_come_before_the_apps():
    # It listed the digits' scenes and "." under "Anywhere", while on a
    # focused slider they begin a typed value.
    from app.widgets.help_screen import help_sections
    from app.tui import help_owners

    sections = dict(help_sections(help_owners()))
    anywhere = next(title for title in sections if title.startswith("Anywhere"))
    assert "slider" in anywhere
    assert ("1", "scene: square") in sections[anywhere]


def test_dash_dash_help_lists_the_keys(capsys):
    from app.cli import main

    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for key, what in every_binding():
        assert what in out and key in out


def test_every_section_of_the_help_starts_its_descriptions_in_one_column():
    from app.tui import help_owners
    from app.widgets.help_screen import help_sections, help_text

    lines = help_text(help_owners()).splitlines()
    starts = set()
    for _, entries in help_sections(help_owners()):
        for keys, what in entries:
            line = next(line for line in lines if line.startswith(f"  {keys} ") and line.endswith(what))
            starts.add(line.index(what, 2 + len(keys)))
    assert len(starts) == 1


def test_an_energy_under_ten_shows_its_tenths():
    from app.widgets.readout import _compact

    # "max 0" read as nothing above a sparkline that was not flat (a cloth lying still, E 0.3).
    assert [_compact(v) for v in (0.3, 4.27, -0.01, 0.0, 9.96, 812.0, 20_040.0, -3.1e6)] == \
        ["0.3", "4.3", "0.0", "0.0", "10", "812", "20.0k", "-3.1M"]


async def test_the_energy_sparkline_shows_its_max():
    from app.widgets.readout import _compact

    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        energies = [float(f"{app.session.metrics().energy:.3g}")]   # the first sample, at launch
        for _ in range(10):
            app.advance()
            energies.append(float(f"{app.session.metrics().energy:.3g}"))
        await pilot.pause()
        shown = str(app.query_one("#energy-max", Static).render())
        assert shown == f"max {_compact(max(energies))}"
        await pilot.press("r")
        await pilot.pause()
        assert str(app.query_one("#energy-max", Static).render()).startswith("max")


async def test_the_energy_label_stays_when_a_world_at_rest_starts_its_sparkline_anew():
    # Leaving compare mode blanked "max …" until the world moved again.
    app = make_app("stack")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("space", "c")
        await pilot.pause()
        await pilot.press("c")
        await pilot.pause()
        assert not app.comparing and app.paused
        assert str(app.query_one("#energy-max", Static).render()).startswith("max ")


# -- the palette's own entries (issue 8) ------------------------------------------------


async def test_one_screenshot_command_ours_saving_where_s_saves(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app(screenshot_dir=tmp_path / "shots")
    async with app.run_test(size=SIZE) as pilot:
        system = [command for command in app.get_system_commands(app.screen)]
        ours = [hit.text async for hit in VerletCommands(app.screen).discover()]
        titles = [command.title for command in system] + ours
        assert [t for t in titles if "creenshot" in t] == ["Screenshot"]
        next(c for c in system if c.title == "Screenshot").callback()
        await pilot.pause()
        assert len(list((tmp_path / "shots").glob("*.svg"))) == 1


async def test_the_palettes_keys_entry_is_the_help_screen_and_esc_closes_it():
    from app.widgets.help_screen import HelpScreen

    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        keys = next(c for c in app.get_system_commands(app.screen) if c.title == "Keys")
        keys.callback()
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen)
        assert not app.screen.query("HelpPanel") and not app.query("HelpPanel")
        await pilot.press("escape")
        await pilot.pause()
        assert not isinstance(app.screen, HelpScreen)
        app.action_show_help_panel()                 # Textual's own way in: the same screen
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen)


# -- focus after the too-small message, one scene toast, zoom (issue 8) -------------------


async def test_focus_comes_back_after_the_too_small_message():
    # It used to be lost: the arrows no longer kicked until esc.
    app = make_app("wheel")
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.resize_terminal(30, 10)
        await pilot.pause()
        assert app.screen.has_class("-too-small")
        await pilot.resize_terminal(100, 30)
        await pilot.pause()
        assert isinstance(app.focused, Canvas)
        # The footer's "←→ kick" is back: the canvas's bindings are active.
        assert any(active.binding.action == "app.kick(1)" for active in app.active_bindings.values())
        before = velocities(app.session.world)[0]
        await pilot.press("right")
        assert velocities(app.session.world)[0] != before


async def test_a_focused_slider_keeps_focus_through_the_too_small_message():
    app = make_app()
    async with app.run_test(size=(100, 30)) as pilot:
        gravity = await focus_slider(app, pilot, "gravity")
        await pilot.resize_terminal(60, 20)
        await pilot.pause()
        await pilot.resize_terminal(100, 30)
        await pilot.pause()
        assert app.focused is gravity


async def test_a_focus_given_while_too_small_is_the_one_kept():
    """Launched too small (compare mode at 100×30), Textual's auto focus lands
    on the first slider and the launch's own focus on the canvas after it;
    leaving compare mode then kicked nothing: the arrows moved damping."""
    app = make_app()
    async with app.run_test(size=(100, 30)) as pilot:
        await focus_slider(app, pilot, "gravity")
        await pilot.resize_terminal(60, 20)
        await pilot.pause()
        app.canvas.focus()
        await pilot.pause()
        await pilot.resize_terminal(100, 30)
        await pilot.pause()
        assert isinstance(app.focused, Canvas)


async def test_scene_keys_pressed_quickly_show_one_toast_replaced_by_the_next():
    app = make_app()
    async with app.run_test(size=SIZE, notifications=True) as pilot:
        await pilot.press("1", "2", "3", "4", "5", "6", "2")
        await pilot.pause()
        scene_toasts = [n for n in app._notifications if n.title.startswith("Scene:")]
        assert [n.title for n in scene_toasts] == ["Scene: rope"]
        await pilot.pause(0.2)
        from textual.widgets._toast import Toast
        assert len(app.query(Toast)) == 1


def canvas_rows(app: VerletApp) -> list[str]:
    return [row_text(row) for row in app.canvas._rows]


async def test_the_picture_fits_the_canvas_and_z_toggles_one_to_one():
    app = make_app("square")
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        assert app.canvas.size == (60, 26)
        assert app.canvas.view.scale == pytest.approx(1.3)
        rows = canvas_rows(app)
        assert len(rows) == 26 and {len(row) for row in rows} == {60}
        await pilot.press("z")
        assert (app.canvas.view.scale, app.canvas.view.left, app.canvas.view.top) == (1.0, 10.0, 3.0)
        await pilot.press("z")
        assert app.canvas.view.scale == pytest.approx(1.3)
        await pilot.press("v")                       # classic: the original's picture, 1:1, centred
        assert app.style_name == "classic"
        assert app.canvas.view.scale == 1.0
        assert [row[10:50] for row in canvas_rows(app)[3:23]] == classic_frame(app.session.world)


async def test_a_click_on_the_zoomed_picture_grabs_the_point_under_it():
    app = make_app("square")
    async with app.run_test(size=(160, 50)) as pilot:
        await pilot.pause()
        view = app.canvas.view
        assert view.scale > 2
        world = app.session.world
        x, y = world.xs[2], world.ys[2]
        col, row = int(view.left + x * view.scale), int(view.top + y * view.scale)
        await pilot.mouse_down(Canvas, offset=(col, row))
        await pilot.pause()
        assert world.held == 2
        await pilot.mouse_up(Canvas, offset=(col, row))


async def test_stepped_by_hand_at_one_to_one_the_picture_is_centred():
    app = VerletApp(Launch("square", {}, "braille", (40, 20), "1:1"), realtime=False)
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        assert (app.canvas.view.scale, app.canvas.view.left) == (1.0, 10.0)
