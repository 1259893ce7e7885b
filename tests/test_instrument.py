"""Pilot tests of the panel as an instrument (issue 12): undo and redo of every
kind of parameter change, typed values, the log-scale compliance slider,
derived values beside the rows, and the convergence readout.

As in test_app, the app runs with `realtime=False`: nothing moves unless a
test calls `app.advance()`."""

from __future__ import annotations

import copy

import pytest
from textual import events
from textual.widgets import Input, Label, Sparkline

from app.commands import VerletCommands
from app.history import CAPACITY
from app.inputs import SCENE_KEYS, SetParams, SwitchScene
from app.launch import Launch
from app.tui import VerletApp
from app.widgets.convergence import ConvergenceView, percent
from app.widgets.param_panel import ParamPanel
from app.widgets.param_row import ParamRow
from app.widgets.slider import THUMB, LogScale, Slider
from test_footer import footer_row
from physics import SCENES, SPECS_BY_NAME
from physics.metrics import watched_step

SIZE = (80, 24)


def make_app(scene: str = "square", overrides: dict | None = None, **kwargs) -> VerletApp:
    return VerletApp(Launch(scene, dict(overrides or {}), "braille", (40, 20)), realtime=False, **kwargs)


def slider(app: VerletApp, name: str) -> Slider:
    return app.query_one(f"#slider-{name}", Slider)


def value_label(app: VerletApp, name: str) -> str:
    return str(app.query_one(f"#row-{name} .param-value", Label).render())


def panel_title(app: VerletApp) -> str:
    return app.query_one(ParamPanel).border_title


def errors(app: VerletApp) -> list:
    return [n for n in app._notifications if n.severity == "error"]


async def focus_slider(app: VerletApp, pilot, name: str) -> Slider:
    widget = slider(app, name)
    widget.focus()
    await pilot.pause()
    return widget


async def type_value(app: VerletApp, pilot, name: str, text: str) -> None:
    await focus_slider(app, pilot, name)
    await pilot.press("enter")
    await pilot.pause()
    assert isinstance(app.focused, Input)
    await pilot.press("backspace", *text, "enter")  # the old value is selected: replace it
    await pilot.pause()


async def undo(pilot, times: int = 1) -> None:
    for _ in range(times):
        await pilot.press("ctrl+z")
    await pilot.pause()


async def redo(pilot, times: int = 1) -> None:
    for _ in range(times):
        await pilot.press("ctrl+y")
    await pilot.pause()


def shown(app: VerletApp) -> dict:
    """What the panel shows: every slider's value."""
    return {name: slider(app, name).value for name in SPECS_BY_NAME}


# -- undo and redo ---------------------------------------------------------------------


async def test_undo_and_redo_every_kind_of_change(tmp_path):
    preset = tmp_path / "soft.toml"
    preset.write_text("gravity = 5.0\ntear = 0.5\n")
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        states = [(app.session.params, shown(app))]

        def remember() -> None:
            states.append((app.session.params, shown(app)))

        await focus_slider(app, pilot, "gravity")
        await pilot.press("right")  # a slider key
        remember()
        await pilot.mouse_down("#slider-damping", offset=(0, 0))  # one slider drag...
        await pilot.hover("#slider-damping", offset=(3, 0))
        await pilot.mouse_up("#slider-damping", offset=(5, 0))
        remember()
        await type_value(app, pilot, "timestep", "0.123")  # a typed value
        remember()
        await focus_slider(app, pilot, "gravity")
        await pilot.press("d")  # reset one
        remember()
        app.load_preset(preset)  # a preset
        await pilot.pause()
        remember()
        await pilot.press("D")  # reset all
        remember()
        assert [p.gravity for p, _ in states] == [20.0, 21.0, 21.0, 21.0, 20.0, 5.0, 20.0]
        assert states[3][0].timestep == 0.123
        assert app.history.describe() == "undo 6/6" and panel_title(app) == "parameters · undo 6/6"
        assert all(a != b for a, b in zip(states, states[1:]))

        for k in range(len(states) - 2, -1, -1):
            await undo(pilot)
            params, panel = states[k]
            assert app.session.params == params and app.session.world.params == params
            assert shown(app) == panel
            assert panel_title(app) == f"parameters · undo {k}/6"
        await undo(pilot)  # nothing left: says so, changes nothing
        assert app.session.params == states[0][0]
        assert "Nothing to undo" in list(app._notifications)[-1].message
        for k in range(1, len(states)):
            await redo(pilot)
            assert app.session.params == states[k][0]
            assert shown(app) == states[k][1]
        await redo(pilot)
        assert "Nothing to redo" in list(app._notifications)[-1].message


async def test_one_slider_drag_is_one_undo_step():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        width = slider(app, "gravity").content_size.width
        await pilot.mouse_down("#slider-gravity", offset=(0, 0))
        for x in range(1, width, 3):
            await pilot.hover("#slider-gravity", offset=(x, 0))
        await pilot.mouse_up("#slider-gravity", offset=(width - 1, 0))
        assert app.session.params.gravity == 100.0
        assert len(app.history) == 1
        await undo(pilot)
        assert app.session.params.gravity == 20.0


async def test_a_new_change_after_undo_drops_the_redo():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "kick")
        await pilot.press("right", "right")
        await undo(pilot)
        await pilot.press("left")
        assert app.session.params.kick == 5.0
        assert app.history.describe() == "undo 2/2"
        await redo(pilot)
        assert app.session.params.kick == 5.0


async def test_a_hundred_steps_back():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "iterations")
        values = [app.session.params.iterations]
        for key in ["right", "end", "left", "home", "right", "right"] * 22:
            await pilot.press(key)
            values.append(app.session.params.iterations)
        assert len(app.history) == min(len(values) - 1, CAPACITY) >= 100 + 30
        for k in range(1, 101):
            await pilot.press("ctrl+z")
            assert app.session.params.iterations == values[-1 - k], k
        assert app.history.done == len(app.history) - 100
        await redo(pilot, 100)
        assert app.session.params.iterations == values[-1]


async def test_a_scene_switch_starts_the_undo_history_anew_and_keeps_the_choices():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "gravity")
        await pilot.press("end", "left", "left")
        await undo(pilot, 2)
        assert panel_title(app) == "parameters · undo 1/3"
        await pilot.press("escape", "7")
        assert app.session.scene == "stack"
        assert panel_title(app) == "parameters" and app.history.describe() == ""
        assert app.session.params.gravity == 100.0  # the choice followed into the stack
        await undo(pilot)
        assert "Nothing to undo" in list(app._notifications)[-1].message
        await redo(pilot)
        assert "Nothing to redo" in list(app._notifications)[-1].message
        assert app.session.params.gravity == 100.0
        await focus_slider(app, pilot, "tear")
        await pilot.press("right")
        assert panel_title(app) == "parameters · undo 1/1"
        await undo(pilot)
        assert app.session.params == SCENES["stack"].params().replace(gravity=100.0)


async def test_a_scene_switch_and_a_change_applied_in_one_frame_keep_the_change_as_a_step():
    # As a preset naming a scene queues them for the live worker, which
    # applies both at one frame's start.
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "kick")
        await pilot.press("right")
        app.loop.push(SwitchScene("cloth"))
        app.loop.push(SetParams((("gravity", 5.0),)))
        app.advance()
        await pilot.pause()
        assert app.session.scene == "cloth" and app.session.params.gravity == 5.0
        assert panel_title(app) == "parameters · undo 1/1"
        await undo(pilot)
        assert app.session.params == SCENES["cloth"].params().replace(kick=5.5)


async def test_undo_and_redo_are_in_the_footer_and_the_palette():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        footer = {key: active.binding.description for key, active in app.screen.active_bindings.items()
                  if active.binding.show}
        assert footer["ctrl+z"] == "undo" and footer["ctrl+y"] == "redo"
        await focus_slider(app, pilot, "bounce")
        await pilot.press("home")
        provider = VerletCommands(app.screen)
        hits = {hit.text: hit async for hit in provider.search("Undo parameter change")}
        hits["Undo parameter change"].command()
        await pilot.pause()
        assert app.session.params.bounce == 1.25
        hits = {hit.text: hit async for hit in provider.search("Redo parameter change")}
        hits["Redo parameter change"].command()
        await pilot.pause()
        assert app.session.params.bounce == 0.0


# -- typed values ----------------------------------------------------------------------


async def test_enter_opens_a_field_and_a_value_between_steps_is_kept_as_typed():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await type_value(app, pilot, "damping", "0.935")
        assert app.session.params.damping == 0.935
        assert app.session.world.params.damping == 0.935
        assert value_label(app, "damping") == "0.935"
        assert slider(app, "damping").value == 0.935
        assert app.focused is slider(app, "damping")  # back on the slider
        assert not app.query(Input)
        assert app.query_one("#row-damping", ParamRow).has_class("-modified")
        # Keys move on from the typed value to the neighbouring steps.
        await pilot.press("right")
        assert app.session.params.damping == 0.94
        await undo(pilot, 2)
        assert app.session.params.damping == 0.99


async def test_keys_typed_in_the_same_instant_as_enter_reach_the_field():
    """A fast typist (or a paste, or tmux send-keys) sends enter and the value
    at once: every key is queued before the field exists. They must land in
    the field, not on the slider, where the digit 3 would switch to the cloth."""
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "damping")
        for key in ("enter", *"0.935", "enter"):
            app.post_message(events.Key(key, key if len(key) == 1 else None))
        for _ in range(100):  # until the keys have been handled, however loaded the machine
            await pilot.pause(0.05)
            handled = app.session.params.damping != 0.99 and app.focused is slider(app, "damping")
            if handled or app.session.scene != "square":
                break
        assert app.session.scene == "square"
        assert app.session.params.damping == 0.935
        assert value_label(app, "damping") == "0.935"
        assert app.focused is slider(app, "damping")


def send_burst(app: VerletApp, keys: tuple[str, ...]) -> None:
    """The keys queued at once, as a terminal hands over one read of them."""
    for key in keys:
        character = {"backspace": "\x7f", "tab": "\t", "escape": "\x1b", "full_stop": ".", "minus": "-"}.get(
            key, key if len(key) == 1 else None)
        app.post_message(events.Key(key, character))


async def settle(pilot) -> None:
    for _ in range(10):  # the keys are handled in a few cycles; loaded machines take longer
        await pilot.pause(0.05)


async def test_backspaces_and_characters_in_one_burst_are_applied_in_order():
    # The field's own bindings (backspace) used to run only once the key had
    # bubbled up to the app; "0.5" typed in the same burst went in first and
    # the backspaces then erased it: "got ''".
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "damping")
        await pilot.press("enter")
        await pilot.pause()
        field = app.focused
        assert isinstance(field, Input)
        send_burst(app, ("end", "backspace", "backspace", "backspace", "backspace", *"0.5"))
        await settle(pilot)
        assert field.value == "0.5"
        send_burst(app, ("left", "delete", "7", "5", "enter"))
        await settle(pilot)
        assert not errors(app)
        assert app.focused is slider(app, "damping") and app.session.params.damping == 0.75


@pytest.mark.parametrize(("keys", "name", "value"), [
    (("0", "full_stop", "5"), "damping", 0.5), (("full_stop", "9"), "damping", 0.9),
    (("minus", "4"), "gravity", -4.0), (("7",), "iterations", 7)])
async def test_a_digit_point_or_minus_on_a_slider_begins_a_typed_value_and_keeps_the_scene(keys, name, value):
    # Left to the app, a digit switched scene: "0.5" typed on a slider threw
    # the square away for the tenth scene, then the fifth, past undoing.
    app = make_app(overrides={"gravity": 20.0})
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, name)
        send_burst(app, (*keys, "enter"))
        await settle(pilot)
        assert not errors(app)
        assert app.session.scene == "square"
        assert getattr(app.session.params, name) == value
        assert app.focused is slider(app, name)
        assert panel_title(app).endswith("undo 1/1")


async def test_tab_and_arrows_in_one_burst_reach_the_panel_and_esc_and_arrows_the_canvas():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        assert app.focused is app.canvas
        send_burst(app, ("tab", "down", "down"))
        await settle(pilot)
        assert app.focused is slider(app, "wall_bounce")
        before = app.session.params
        send_burst(app, ("escape", "left"))
        await settle(pilot)
        assert app.focused is app.canvas
        assert app.session.params == before  # the left arrow kicked, it moved no slider


async def test_tab_arrows_enter_and_a_value_in_one_burst_set_the_slider_reached():
    # Enter was a priority binding, resolved as the app took it: before the tab
    # and down ahead of it had moved the focus (those resolve once bubbled
    # back). No field opened and the 5 switched to the wheel scene.
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        send_burst(app, ("tab", "down", "enter", *"0.5", "enter"))
        await settle(pilot)
        assert app.session.scene == "square"
        assert app.session.params.bounce == 0.5
        assert app.focused is slider(app, "bounce")
        assert not errors(app)


async def test_a_screenshot_asked_for_as_a_field_closes_shows_the_slider_back(tmp_path):
    # The screenshot was taken as the s came, before the screen was laid out
    # again: the row's slider was hidden still and the saved SVG showed none;
    # taken a refresh later, the footer had no keys, composed anew for the
    # slider's focus a few messages on.
    shots = tmp_path / "shots"
    app = make_app(screenshot_dir=shots)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        sliders = app.export_screenshot().count(THUMB)
        send_burst(app, ("tab", "down", "enter", *"0.5", "enter", "s"))
        await settle(pilot)
        assert app.session.params.bounce == 0.5
        (saved,) = shots.glob("*.svg")
        svg = saved.read_text().replace("&#160;", " ")
        assert svg.count(THUMB) == sliders
        assert "adjust" in svg  # the footer of the slider that has the focus


@pytest.mark.parametrize("realtime", [False, True])
async def test_a_screenshot_asked_for_with_a_value_shows_what_the_value_changed(tmp_path, realtime):
    # The s ran as the app took it, before the row's Changed had come up
    # to the app: the value was not yet even pushed to the world, and the
    # SVG showed the title's undo count and the substep's length one change
    # behind (no "undo 1/1", h = 1/60 / 2 still).
    shots = tmp_path / "shots"
    app = VerletApp(Launch("square", {}, "braille", (40, 20)), realtime=realtime, screenshot_dir=shots)
    async with app.run_test(size=(100, 30)) as pilot:
        await focus_slider(app, pilot, "substeps")
        send_burst(app, ("enter", "backspace", "4", "enter", "s"))
        for _ in range(40):
            await pilot.pause(0.05)
            if list(shots.glob("*.svg")):
                break
        assert app.session.params.substeps == 4
        (saved,) = shots.glob("*.svg")
        svg = saved.read_text().replace("&#160;", " ")
        assert "undo 1/1" in svg
        assert "h = timestep / substeps = 0.04" in svg   # 0.16 in 4 substeps


async def until(pilot, done) -> None:
    """Let the app run (its worker too) until `done()`, for a few seconds at most."""
    for _ in range(60):
        if done():
            return
        await pilot.pause(0.05)


@pytest.mark.parametrize("realtime", [False, True])
@pytest.mark.parametrize(("first", "key", "bounce", "title", "said"), [
    # Undone as the key came, before the value had even been pushed to the
    # world: the bounce step was undone, then 0.9 set ("undo 1/1", bounce
    # back at 1.25, the bounce step lost for redo).
    ((), "ctrl+z", 1.3, "undo 1/2", "Undid: damping"),
    # Redone first: bounce 1.3 came back, then 0.9 ("undo 2/2").
    (("ctrl+z",), "ctrl+y", 1.25, "undo 1/1", "Nothing to redo"),
])
async def test_undo_and_redo_with_a_value_in_one_burst_act_after_it(realtime, first, key, bounce, title, said):
    app = VerletApp(Launch("square", {}, "braille", (40, 20)), realtime=realtime)
    async with app.run_test(size=(100, 30)) as pilot:
        await focus_slider(app, pilot, "bounce")
        await pilot.press("right", *first)
        await until(pilot, lambda: app.history.describe() == ("undo 0/1" if first else "undo 1/1"))
        await focus_slider(app, pilot, "damping")
        send_burst(app, ("enter", "backspace", *"0.9", "enter", key))
        damping = 0.99 if key == "ctrl+z" else 0.9
        # In real time the undo's values are queued for the next frame's
        # start, so the title can show before the session has them.
        await until(pilot, lambda: title in panel_title(app)
                    and any(said in n.message for n in app._notifications)
                    and app.session.params.damping == damping and app.session.params.bounce == bounce)
        assert title in panel_title(app)
        assert any(said in n.message for n in app._notifications)
        assert app.session.params.bounce == bounce
        assert app.session.params.damping == damping


@pytest.mark.parametrize(("keys", "values"), [
    # The field's enter was its own binding, run once the key reached it, and
    # the row closed the field a message later: the keys after it had gone
    # to the field already. The 1 went into damping's field (0.51).
    (("enter", *"0.5", "enter", "down", "enter", "1", "enter"), {"damping": 0.5, "bounce": 1.0}),
    (("enter", *"0.6", "enter", "down", "enter", *"0.9", "enter"), {"damping": 0.6, "bounce": 0.9}),
    (("enter", "escape", "down", "enter", *"0.7", "enter"), {"damping": 0.99, "bounce": 0.7}),
])
async def test_values_typed_into_two_fields_in_one_burst_each_set_their_own(keys, values):
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "damping")
        send_burst(app, keys)
        await settle(pilot)
        assert not errors(app)
        assert {name: getattr(app.session.params, name) for name in values} == values
        assert app.focused is slider(app, "bounce")


async def test_a_value_typed_twice_into_one_row_in_one_burst_sets_the_second():
    # The first field's blur, which comes after the second field has opened,
    # must not close the second one.
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "damping")
        send_burst(app, ("enter", *"0.5", "enter", "enter", *"0.7", "enter"))
        await settle(pilot)
        assert not errors(app)
        assert app.session.params.damping == 0.7
        assert app.focused is slider(app, "damping")


@pytest.mark.parametrize("typed", ["", "  ", "0.99", "0.990"])
async def test_enter_on_an_empty_value_field_closes_it_and_leaves_the_value(typed):
    # It said "damping must be a number from 0.00 to 1.00, got ''", and stayed
    # open. The value in force typed again was a step to undo that undid nothing.
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await type_value(app, pilot, "damping", typed)
        assert not errors(app)
        assert app.focused is slider(app, "damping") and not app.query(Input)
        assert app.session.params.damping == 0.99 and value_label(app, "damping") == "0.99"
        assert app.history.describe() == ""  # no step to undo


async def test_ctrl_z_in_a_value_field_takes_back_its_typing_not_a_parameter_change():
    # Textual's Input has no undo: ctrl+z went on to the app and undid the
    # bounce behind the field, the "0.5" typed staying as it was.
    app = make_app()
    async with app.run_test(size=(100, 30)) as pilot:
        await focus_slider(app, pilot, "bounce")
        await pilot.press("right")
        await focus_slider(app, pilot, "damping")
        await pilot.press("enter", "backspace", *"0.5")
        await pilot.pause()
        field = app.focused
        assert "^z^y undo typing" in footer_row(app)
        await undo(pilot)
        assert field.value == "0."
        await undo(pilot, 3)
        assert field.value == "0.99"  # as it opened: nothing left to take back
        await redo(pilot, 4)
        assert field.value == "0.5"
        assert app.session.params.bounce == 1.3 and panel_title(app).endswith("undo 1/1")
        await pilot.press("enter")
        await pilot.pause()
        assert app.session.params.damping == 0.5
        await undo(pilot)  # back on the slider: the history's
        assert app.session.params.damping == 0.99 and app.session.params.bounce == 1.3


async def test_a_step_then_a_move_in_one_burst_steps_the_slider_left():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await focus_slider(app, pilot, "damping")
        before = app.session.params
        send_burst(app, ("left", "down"))
        await settle(pilot)
        assert app.focused is slider(app, "bounce")
        assert app.session.params.damping < before.damping
        assert app.session.params.bounce == before.bounce


async def test_a_key_bound_nowhere_as_it_came_is_not_bound_by_the_focus_later_keys_move():
    # d is the slider's reset; on the canvas it is nothing, and tab, read with
    # it, focuses a slider before the d has bubbled back up.
    app = make_app(overrides={"damping": 0.9})
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        assert app.focused is app.canvas
        send_burst(app, ("d", "tab"))
        await settle(pilot)
        assert app.focused is slider(app, "damping")
        assert app.session.params.damping == 0.9


async def test_typed_whole_numbers_and_log_values():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await type_value(app, pilot, "iterations", "12")
        assert app.session.params.iterations == 12 and type(app.session.params.iterations) is int
        await type_value(app, pilot, "compliance", "0.000137")
        assert app.session.params.compliance == 0.000137
        assert value_label(app, "compliance") == "0.000137"


@pytest.mark.parametrize(("name", "text", "message"), [
    ("damping", "1.5", "damping must be from 0.00 to 1.00, got '1.5'"),
    ("gravity", "-1e9", "gravity must be from -50 to 100, got '-1e9'"),
    ("damping", "abc", "damping must be a number from 0.00 to 1.00, got 'abc'"),
    ("iterations", "2.5", "iterations must be a whole number from 1 to 50, got '2.5'"),
    ("compliance", "nan", "compliance must be from 0 to 0.1, got 'nan'"),
])
async def test_a_bad_typed_value_says_the_range_and_the_old_value_stays(name, text, message):
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        before = app.session.params
        label = value_label(app, name)
        await type_value(app, pilot, name, text)
        assert [n.message for n in errors(app)] == [message]
        assert app.session.params == before
        assert value_label(app, name) == label
        assert len(app.history) == 0
        # The field stays open with the text, to correct; escape leaves it.
        field = app.query_one(Input)
        assert app.focused is field and field.value == text
        await pilot.press("escape")
        await pilot.pause()
        assert not app.query(Input)
        assert app.focused is slider(app, name)
        assert app.session.params == before


async def test_a_typed_field_can_be_corrected_after_an_error():
    app = make_app()
    async with app.run_test(size=SIZE) as pilot:
        await type_value(app, pilot, "gravity", "900")
        await pilot.press("ctrl+u", *"9.81", "enter")
        await pilot.pause()
        assert app.session.params.gravity == 9.81
        assert value_label(app, "gravity") == "9.81"


# -- the log slider in the panel ----------------------------------------------------------


async def test_compliance_moves_on_a_log_scale_and_zero_stays_reachable():
    app = make_app("wheel")
    async with app.run_test(size=SIZE) as pilot:
        compliance = await focus_slider(app, pilot, "compliance")
        assert compliance.value == 0.0005
        assert value_label(app, "compliance") == "0.0005"
        await pilot.press("pageup")
        assert app.session.params.compliance == 0.005  # ten stops: a decade
        await pilot.press("left")
        assert app.session.params.compliance == 0.004
        assert value_label(app, "compliance") == "0.004"
        await pilot.press("home")
        assert app.session.params.compliance == 0.0
        await pilot.press("right")
        assert app.session.params.compliance == 1e-6
        assert value_label(app, "compliance") == "1e-06"
        # The thumb sits where the value is on the log track, and a click there gives it back.
        width = compliance.content_size.width
        scale = LogScale(0.0, 0.1, 1e-6)
        column = round(scale.fraction(0.001) * (width - 1))
        await pilot.click("#slider-compliance", offset=(column, 0))
        assert app.session.params.compliance == scale.at_fraction(column / (width - 1))
        assert compliance.render().plain.index("●") == column


# -- derived values ----------------------------------------------------------------------


def derived(app: VerletApp, name: str) -> str:
    return str(app.query_one(f"#derived-{name}", Label).render())


async def test_derived_values_follow_the_sliders():
    app = make_app("wheel")
    async with app.run_test(size=SIZE) as pilot:
        assert derived(app, "h") == "h = timestep / substeps = 0.04"
        assert derived(app, "alpha_tilde") == "α~ = compliance / h² = 0.3125"
        await focus_slider(app, pilot, "substeps")
        await pilot.press("right")  # 5 substeps
        assert derived(app, "h") == "h = timestep / substeps = 0.032"
        assert derived(app, "alpha_tilde") == f"α~ = compliance / h² = {0.0005 / 0.032 ** 2:.4g}"
        await type_value(app, pilot, "compliance", "0")
        assert derived(app, "alpha_tilde") == "α~ = compliance / h² = 0"
        await undo(pilot, 2)
        assert derived(app, "h") == "h = timestep / substeps = 0.04"


# -- the convergence readout ----------------------------------------------------------------


@pytest.mark.parametrize("fraction, shown", [
    (0.141, "14.1%"), (3.12e-4, "0.0312%"), (1.0, "100%"), (12.34, "1.2e3%"),
    (2.14e-9, "2.1e-7%"), (5e-7, "5.0e-5%"), (1e-10, "1.0e-8%"),
    (8.88e-17, "0%"), (3.55e-13, "0%"), (0.0, "0%"),
])
def test_an_error_is_shown_short_enough_for_the_panel_and_rounding_as_0(fraction, shown):
    assert percent(fraction) == shown
    # Both figures of the line fit the panel beside its scrollbar.
    assert len(f"error  mean {shown}  worst {shown}") <= 34


async def test_passes_left_at_rounding_draw_no_bars():
    # The wheel's first frames: its sticks at rest length to the float's
    # rounding, each pass's worst error 1e-15 or so, stretched from least to
    # greatest into full bars beside "worst 0%".
    app = make_app("wheel")
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(3):
            app.advance()
        await pilot.pause()
        view = app.query_one(ConvergenceView)
        assert 0.0 < max(view.convergence.passes) < 1e-10
        assert app.query_one("#error-sparkline", Sparkline).data == [0.0] * len(view.convergence.passes)
        line = app.query_one("#error-sparkline", Sparkline).render_line(0).text
        assert set(line) <= {"▁"}


async def test_at_one_pass_a_frame_the_passes_row_says_so_instead_of_one_full_bar():
    # One pass's one bar, stretched from least to greatest, filled the row
    # whatever the error (a newcomer's report).
    app = make_app("drape")
    async with app.run_test(size=SIZE) as pilot:
        caption = app.query_one("#error-passes .caption", Label)
        sparkline = app.query_one("#error-sparkline", Sparkline)
        for iterations, single in ((1, True), (2, False)):
            await type_value(app, pilot, "iterations", str(iterations))
            for _ in range(3):
                app.advance()
            await pilot.pause()
            assert len(app.query_one(ConvergenceView).convergence.passes) == iterations
            assert (str(caption.render()) == "one pass a frame: no curve") is single
            assert sparkline.display is not single


async def test_the_readout_shows_the_last_frames_errors_and_its_passes():
    app = make_app("cloth")
    async with app.run_test(size=SIZE) as pilot:
        for _ in range(20):
            app.advance()
        before = copy.deepcopy(app.session.world)
        app.advance()
        await pilot.pause()
        expected = watched_step(before)
        view = app.query_one(ConvergenceView)
        assert view.convergence == expected
        text = str(app.query_one("#error-figures", Label).render())
        assert text == f"error  mean {percent(expected.mean)}  worst {percent(expected.worst)}"
        assert f"{expected.worst * 100:.3g}%" in text  # the cloth's errors are no rounding
        assert app.query_one("#error-sparkline", Sparkline).data == list(expected.passes)
        assert len(expected.passes) == app.session.params.iterations
        # On screen at 80×24, however long the panel grows (it stays at the panel's foot).
        screen = app.export_screenshot().replace("&#160;", " ")
        assert "error  mean" in screen and "per pass" in screen
        assert app.screen.region.contains_region(view.region)


async def test_the_worst_error_and_the_readouts_strain_are_of_one_frame_while_it_runs_and_steps():
    # Both are the most strained stick's |length - rest| / rest. The error
    # was watched on the frame after the readout asked, the strain measured
    # a quarter of a second on: the falling pile showed "strain 0.1%" beside
    # "worst 12.8%".
    app = VerletApp(Launch("pile", {}, "braille", (40, 20)))
    async with app.run_test(size=(100, 30)) as pilot:
        readout, view = app.readouts[0], app.query_one(ConvergenceView)
        pairs = []

        def sample() -> bool:
            if readout.metrics is not None and view.convergence is not None and view.convergence.passes:
                pair = (readout.metrics.max_strain, view.convergence.worst)
                if not pairs or pair != pairs[-1]:
                    pairs.append(pair)
            return len(pairs) >= 6

        await until(pilot, sample)
        assert len(pairs) >= 6
        assert len({strain for strain, _ in pairs}) > 1  # the pile was moving
        assert all(strain == worst for strain, worst in pairs), pairs
        await pilot.press("space")
        await pilot.press("full_stop")  # a step while paused
        await until(pilot, lambda: readout.frame > 0 and view.convergence.worst == readout.metrics.max_strain)
        assert view.convergence.worst == readout.metrics.max_strain


async def test_the_advice_to_raise_substeps_shows_after_a_second_out_of_shape_and_goes_after_a_second_held():
    from app.widgets import convergence
    app = make_app("pile", {"iterations": 1, "substeps": 1})
    async with app.run_test(size=(100, 30)) as pilot:
        view, advice = app.query_one(ConvergenceView), app.query_one("#error-advice", Label)

        async def advance(frames: int = 1) -> None:
            for _ in range(frames):
                app.advance()
            await pilot.pause()

        async def advance_until(held: bool) -> int:
            for _ in range(300):
                await advance()
                if view.convergence.held is held:
                    return view.convergence.frame
            raise AssertionError(f"never held={held}")

        since = await advance_until(held=False)          # the heap landed, crushed
        assert not advice.display
        for _ in range(convergence.SETTLE_FRAMES - 1):    # a second of frames, less one
            await advance()
            assert not view.convergence.held and not advice.display
        assert view.convergence.frame == since + convergence.SETTLE_FRAMES - 1
        await advance()
        assert advice.display and str(advice.render()) == convergence.ADVICE
        assert app.screen.region.contains_region(advice.region)
        # In place of the row of passes: the panel neither grows nor scrolls.
        assert not app.query_one("#error-passes").display
        assert not app.query_one(ParamPanel).show_vertical_scrollbar
        await type_value(app, pilot, "substeps", "4")
        await type_value(app, pilot, "iterations", "10")
        since = await advance_until(held=True)
        await advance(convergence.SETTLE_FRAMES - 1)
        assert view.convergence.held and advice.display   # held for less than a second, so far
        await advance()
        assert view.convergence.frame == since + convergence.SETTLE_FRAMES
        assert not advice.display and app.query_one("#error-passes").display


def test_a_kicked_cloth_stretched_half_again_is_held_and_a_crushed_square_is_not():
    # The cloth flipbook showed the advice in 8 of 20 frames: kicked, the
    # cloth's sticks stretch up to 85%, tearing at its 0.9 as asked, while
    # their mean stays under 6%.
    from physics import World
    from physics.metrics import CRUSHED, OUT_OF_SHAPE, stick_errors
    from app.widgets.convergence import SETTLE_FRAMES
    world = SCENES["cloth"]()
    worst, unheld, longest = 0.0, 0, 0
    for frame in range(200):
        if frame in (40, 41, 100, 101):
            world.kick(1 if frame < 100 else -1)
        world.step()
        errors = stick_errors(world)
        worst = max(worst, errors.worst)
        unheld = 0 if errors.held else unheld + 1
        longest = max(longest, unheld)
    assert worst > CRUSHED
    assert longest < SETTLE_FRAMES / 2     # a kick's moment: a few frames over the mean
    # A square with one side squashed by a third: closed, so crushed.
    square = World(40, 20)
    corners = [square.add_point(x, y) for x, y in ((5, 5), (9, 5), (9, 9), (5, 9))]
    for a, b in zip(corners, corners[1:] + corners[:1]):
        square.add_stick(a, b)
    square.add_stick(corners[0], corners[2])
    square.xs[corners[1]] = 7.6
    errors = stick_errors(square)
    assert errors.mean < OUT_OF_SHAPE < errors.worst and not errors.held


def test_a_heap_crushed_at_one_pass_is_not_held_at_three_substeps_but_is_at_four():
    # At three the newcomer saw the advice go, the heap still crushed: a mean
    # of 9.8%, a worst of 66%.
    from physics.metrics import stick_errors
    for substeps, held in ((3, False), (4, True)):
        world = SCENES["pile"](SCENES["pile"].params().replace(iterations=1, substeps=1))
        for _ in range(300):
            world.step()
        world.params = world.params.replace(substeps=substeps)
        for _ in range(600):
            world.step()
        assert stick_errors(world).held is held, substeps


@pytest.mark.parametrize("scene", ["cloth", "stack"])
async def test_a_new_scene_not_yet_stepped_is_not_said_to_have_one_pass(scene):
    # Paused, a switch to the cloth (10 passes) said "one pass a frame: no curve".
    from app.widgets import convergence
    app = make_app("square")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("space", next(key for key, name in SCENE_KEYS.items() if name == scene))
        await pilot.pause()
        caption = str(app.query_one("#error-passes .caption", Label).render())
        assert caption != convergence.ONE_PASS and caption == convergence.PER_PASS
        await pilot.press(".")
        await pilot.pause()
        assert len(app.query_one(ConvergenceView).convergence.passes) == app.session.params.iterations
        assert app.query_one("#error-sparkline", Sparkline).display


async def test_the_rows_of_parameters_a_scene_has_nothing_for_are_dimmed_and_say_why():
    # A newcomer moved pressure in the pile, and self collision there, and
    # nothing changed, nor did anything say why.
    app = make_app("pile")
    async with app.run_test(size=(100, 30)) as pilot:
        app.advance()
        await pilot.pause()

        def idle() -> set[str]:
            return {row.spec.name for row in app.query(ParamRow) if row.has_class("-idle")}

        assert idle() == {"pressure", "self_collision"}
        tooltip = str(slider(app, "pressure").tooltip)
        assert "no effect in this scene: no closed loop here has air" in tooltip
        assert "no effect" not in str(slider(app, "friction").tooltip)
        await pilot.press("5")                # the wheel has air, and a rim that folds
        app.advance()
        await pilot.pause()
        assert idle() == set()
        assert "no effect" not in str(slider(app, "pressure").tooltip)
        await type_value(app, pilot, "pressure", "0.5")   # settable all the same, dimmed or not
        await pilot.press("escape", "9")          # the ramp: one square, a segment
        app.advance()
        await pilot.pause()
        assert idle() == {"pressure", "self_collision", "collisions"}
        assert app.session.params.pressure == 0.5


async def test_the_advice_is_forgotten_with_its_world():
    # Restarted with the defaults, paused, a new heap standing at frame 1 kept
    # "too few passes" for good: the advice was of the crushed world.
    from app.widgets import convergence
    app = make_app("pile", {"iterations": 1, "substeps": 1})
    async with app.run_test(size=(100, 30)) as pilot:
        advice = app.query_one("#error-advice", Label)
        for _ in range(60):
            app.advance()
        for _ in range(convergence.SETTLE_FRAMES + 5):
            app.advance()
            await pilot.pause()
        assert advice.display
        await pilot.press("space", "D", "r", ".")
        await pilot.pause()
        assert app.session.world.frame <= 1 and app.query_one(ConvergenceView).convergence.held
        assert not advice.display and app.query_one("#error-passes").display


def test_a_body_held_out_of_its_reach_is_not_judged():
    # No number of passes holds a rope whose end the hand holds out of reach
    # (34% off at 1, 4 and 20 substeps alike): "raise substeps" never went.
    from physics.metrics import OUT_OF_SHAPE, stick_errors
    world = SCENES["rope"]()
    free = max(range(world.point_count), key=lambda p: world.ys[p] if world.inv_mass[p] else -1.0)
    world.grab(free)
    world.drag_to(0.5, 17.5)
    for _ in range(120):
        world.step()
    errors = stick_errors(world)
    assert errors.mean > OUT_OF_SHAPE and errors.held
    world.release()
    for _ in range(300):
        world.step()
    assert stick_errors(world).held
