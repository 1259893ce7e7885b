"""Tests for app.widgets.slider."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st
from textual.app import App, ComposeResult
from textual.widgets import Button

from app.widgets.slider import EMPTY, FILLED, THUMB, LinearScale, LogScale, Slider, make_scale, snap


class SliderApp(App):
    """Hosts one slider of a fixed width and records its Changed messages."""

    def __init__(self, width: int = 21, **slider_kwargs) -> None:
        super().__init__()
        self.slider_width = width
        self.slider_kwargs = slider_kwargs
        self.messages: list[Slider.Changed] = []

    def compose(self) -> ComposeResult:
        slider = Slider(**slider_kwargs_with_defaults(self.slider_kwargs))
        slider.styles.width = self.slider_width
        yield slider

    def on_slider_changed(self, event: Slider.Changed) -> None:
        self.messages.append(event)

    @property
    def changes(self) -> list[float]:
        return [message.value for message in self.messages]


def slider_kwargs_with_defaults(kwargs: dict) -> dict:
    return {"minimum": 0, "maximum": 100, "step": 1, "value": 50, "decimals": 0} | kwargs


async def press(pilot, *keys: str) -> None:
    await pilot.press(*keys)
    await pilot.pause()


# --- keyboard ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("keys", "expected"),
    [
        (("right",), 51),
        (("left",), 49),
        (("right", "right", "right"), 53),
        (("shift+right",), 60),
        (("pageup",), 60),
        (("shift+left",), 40),
        (("pagedown",), 40),
        (("home",), 0),
        (("end",), 100),
        (("end", "d"), 50),
    ],
)
async def test_keys(keys: tuple[str, ...], expected: float) -> None:
    app = SliderApp()
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await press(pilot, *keys)
        assert slider.value == expected


async def test_reset_uses_explicit_default() -> None:
    app = SliderApp(value=10, default=75)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await press(pilot, "d")
        assert slider.value == 75


async def test_clamps_at_both_ends() -> None:
    app = SliderApp(minimum=-50, maximum=100, value=95)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await press(pilot, "pageup")
        assert slider.value == 100
        await press(pilot, "right")
        assert slider.value == 100
        slider.value = -45
        await press(pilot, "pagedown")
        assert slider.value == -50
        await press(pilot, "left", "shift+left")
        assert slider.value == -50
        slider.value = 1e9
        assert slider.value == 100
        slider.value = -1e9
        assert slider.value == -50


async def test_float_steps_have_no_float_error() -> None:
    app = SliderApp(minimum=0.0, maximum=1.0, step=0.01, value=0.99, decimals=2)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await press(pilot, "right")
        assert slider.value == 1.0
        await press(pilot, "left", "left", "left")
        assert slider.value == 0.97
        await press(pilot, "left")
        assert slider.value == 0.96
        # Plain float addition would drift here: 0.6 + 0.05 == 0.6499999999999999.
        slider.value = 0.6
        await press(pilot, "shift+right", "shift+left", "right", "right", "right", "right", "right")
        assert slider.value == 0.65
        assert slider.format_value() == "0.65"
        # 35 * 0.01 == 0.35000000000000003 unless rounded.
        await press(pilot, "home", "pageup", "pageup", "pageup", *["right"] * 5)
        assert slider.value == 0.35


async def test_small_float_range() -> None:
    app = SliderApp(minimum=0.0, maximum=0.1, step=0.001, value=0.0, decimals=3)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        # 72 * 0.001 == 0.07200000000000001 unless rounded.
        await press(pilot, *["pageup"] * 7, "right", "right")
        assert slider.value == 0.072
        assert slider.format_value() == "0.072"
        await press(pilot, "end")
        assert slider.value == 0.1
        await press(pilot, "right")
        assert slider.value == 0.1


def test_constructor_keeps_a_value_between_steps_and_validates() -> None:
    # A typed value lies between the stops; the slider keeps it as it is.
    slider = Slider(1, 50, 1, 7.4, decimals=0)
    assert slider.value == 7.4
    assert slider.default == 7.4
    assert Slider(1, 50, 1, 99, decimals=0).value == 50
    assert Slider(0, 1, 0.01, 0.5, default=2).default == 1.0
    with pytest.raises(ValueError):
        Slider(1, 1, 1, 1)
    with pytest.raises(ValueError):
        Slider(0, 1, 0, 0.5)


# --- mouse ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("x", "expected"),
    [(0, -50), (10, 0), (15, 25), (29, 95), (30, 100)],
)
async def test_click_sets_value_from_x(x: int, expected: float) -> None:
    # Width 31 over -50..100: each column is 5 units.
    app = SliderApp(width=31, minimum=-50, maximum=100, value=60)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        await pilot.click(Slider, offset=(x, 0))
        assert slider.value == expected


async def test_click_snaps_to_float_grid() -> None:
    # Width 8 over 0..1: column 3 is 3/7 = 0.428571..., snapped to 0.43.
    app = SliderApp(width=8, minimum=0.0, maximum=1.0, step=0.01, value=0.0, decimals=2)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        await pilot.click(Slider, offset=(3, 0))
        assert slider.value == 0.43


async def test_press_drag_release() -> None:
    app = SliderApp(width=21)  # 0..100, 5 units a column
    async with app.run_test(size=(80, 5)) as pilot:
        slider = app.query_one(Slider)
        await pilot.mouse_down(Slider, offset=(2, 0))
        assert slider.value == 10
        assert app.mouse_captured is slider
        await pilot.hover(Slider, offset=(8, 0))
        assert slider.value == 40
        # Captured: moving past the right end (and off the row) clamps to maximum.
        await pilot.hover(Slider, offset=(40, 2))
        assert slider.value == 100
        await pilot.hover(Slider, offset=(13, 0))
        assert slider.value == 65
        await pilot.mouse_up(Slider, offset=(12, 0))
        assert slider.value == 60
        assert app.mouse_captured is None
        # Moving after release no longer drags.
        await pilot.hover(Slider, offset=(3, 0))
        assert slider.value == 60
        assert app.changes == [10, 40, 100, 65, 60]


async def test_hover_without_press_does_nothing() -> None:
    app = SliderApp()
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        await pilot.hover(Slider, offset=(0, 0))
        await pilot.hover(Slider, offset=(20, 0))
        assert slider.value == 50
        assert app.changes == []


async def test_disabled_ignores_keys_and_mouse() -> None:
    app = SliderApp(disabled=True)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await press(pilot, "right", "end", "pageup")
        await pilot.click(Slider, offset=(0, 0))
        await pilot.mouse_down(Slider, offset=(20, 0))
        await pilot.hover(Slider, offset=(5, 0))
        assert app.mouse_captured is None
        slider.action_step(1)
        slider.action_to_max()
        assert slider.value == 50
        assert app.changes == []


# --- Changed message ---------------------------------------------------------


async def test_changed_posted_only_on_change() -> None:
    app = SliderApp(value=99)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await pilot.pause()
        assert app.changes == []  # not for the initial value
        await press(pilot, "right")
        assert app.changes == [100]
        await press(pilot, "right", "end")  # already at maximum
        slider.value = 100
        slider.value = 100.3  # snaps to the current value
        await pilot.pause()
        assert app.changes == [100]
        await press(pilot, "home")
        assert app.changes == [100, 0]
        assert all(m.slider is slider and m.control is slider for m in app.messages)


# --- rendering ---------------------------------------------------------------


async def test_render_track_fills_width() -> None:
    app = SliderApp(width=21)
    async with app.run_test() as pilot:
        slider = app.query_one(Slider)
        assert slider.size.height == 1
        assert slider.render().plain == FILLED * 10 + THUMB + EMPTY * 10
        slider.focus()
        await press(pilot, "home")
        assert slider.render().plain == THUMB + EMPTY * 20
        await press(pilot, "end")
        assert slider.render().plain == FILLED * 20 + THUMB


class TwoSliders(App):
    def compose(self) -> ComposeResult:
        yield Slider(0, 1, 0.1, 0.5, id="a")
        yield Slider(0, 1, 0.1, 0.5, id="b")
        yield Button("x")


async def test_focused_slider_looks_different() -> None:
    app = TwoSliders()
    async with app.run_test() as pilot:
        a, b = app.query_one("#a", Slider), app.query_one("#b", Slider)

        def styles(slider: Slider) -> list:
            return [span.style for span in slider.render().spans]

        a.focus()
        await pilot.pause()
        focused, blurred = styles(a), styles(b)
        assert focused != blurred
        b.focus()
        await pilot.pause()
        assert styles(a) == blurred
        assert styles(b) == focused


async def test_default_binding_shown_in_footer() -> None:
    app = SliderApp()
    async with app.run_test() as pilot:
        app.query_one(Slider).focus()
        await pilot.pause()
        shown = {
            key: active.binding.description
            for key, active in app.screen.active_bindings.items()
            if active.binding.show
        }
        assert shown["d"] == "default"
        assert "left" in shown and "right" in shown


# --- snap (pure) -------------------------------------------------------------


def test_snap_examples() -> None:
    assert snap(0.6 + 0.05, 0.0, 1.0, 0.05, 2) == 0.65
    assert snap(0.333, 0.0, 1.0, 0.01, 2) == 0.33
    assert snap(-7, 1, 50, 1, 0) == 1
    assert snap(99, 1, 50, 1, 0) == 50
    # A maximum off the grid clamps to the last grid point below it.
    assert snap(10, 0, 9.5, 2, 0) == 8


@st.composite
def grids(draw):
    decimals = draw(st.integers(0, 4))
    unit = 10.0**-decimals
    minimum = round(draw(st.integers(-100_000, 100_000)) * unit, decimals)
    step = round(draw(st.integers(1, 1000)) * unit, decimals)
    maximum = round(minimum + draw(st.integers(1, 1000)) * step, decimals)
    return minimum, maximum, step, decimals


@given(grids(), st.floats(-1e8, 1e8, allow_nan=False))
def test_snap_properties(grid, value: float) -> None:
    minimum, maximum, step, decimals = grid
    result = snap(value, minimum, maximum, step, decimals)

    assert minimum <= result <= maximum
    # On the grid, and exactly the rounded grid value (no float error).
    k = round((result - minimum) / step)
    assert result == round(minimum + k * step, decimals)
    assert result == round(result, decimals)
    # Idempotent.
    assert snap(result, minimum, maximum, step, decimals) == result
    # Nearest grid point for in-range values.
    if minimum <= value <= maximum:
        assert abs(result - value) <= step / 2 + 1e-9 * max(1.0, abs(value))


# --- scales: where the stops are, both ways ------------------------------------


def test_log_scale_stops_from_zero_through_the_decades():
    scale = LogScale(0.0, 0.1, 1e-6)
    assert scale.positions == 51  # 0, then 5 decades of 10 stops, ending on 0.1
    values = [scale.value_at(k) for k in range(scale.positions + 1)]
    assert values[:4] == [0.0, 1e-6, 1.3e-6, 1.6e-6]
    assert values[11] == 1e-5 and values[28] == 0.0005 and values[-1] == 0.1
    assert values == sorted(set(values))  # strictly increasing
    # Every stop has two significant digits, so what is shown is what is used.
    assert all(float(f"{v:.2g}") == v for v in values)


@given(st.integers(0, 51))
def test_log_scale_maps_stops_to_positions_and_back(k: int):
    scale = LogScale(0.0, 0.1, 1e-6)
    value = scale.value_at(k)
    assert round(scale.position_of(value)) == k
    assert scale.snap(value) == value
    assert scale.at_fraction(scale.fraction(value)) == value


@given(st.floats(0.0, 0.1))
def test_log_scale_positions_grow_with_the_value_and_snap_nearby(value: float):
    scale = LogScale(0.0, 0.1, 1e-6)
    position = scale.position_of(value)
    assert 0.0 <= position <= scale.positions
    assert scale.position_of(min(value * 1.01 + 1e-9, 0.1)) >= position
    snapped = scale.snap(value)
    # Half a stop, plus what rounding a stop to two digits moves it (at most 0.21).
    assert abs(scale.position_of(snapped) - position) <= 0.5 + 0.21


def test_steps_from_between_two_stops_go_to_the_neighbour_that_way():
    linear = LinearScale(0.0, 1.0, 0.01, 2)
    assert linear.stepped(0.935, 1) == 0.94
    assert linear.stepped(0.935, -1) == 0.93
    assert linear.stepped(0.94, 1) == 0.95
    assert linear.stepped(0.94, -10) == 0.84
    log = LogScale(0.0, 0.1, 1e-6)
    assert log.stepped(0.00045, 1) == 0.0005
    assert log.stepped(0.00045, -1) == 0.0004
    assert log.stepped(0.0, -1) == 0.0 and log.stepped(0.1, 1) == 0.1
    assert log.stepped(5e-7, 1) == 1e-6 and log.stepped(5e-7, -1) == 0.0


def test_snap_is_the_linear_scales():
    assert snap(0.37, 0.0, 1.0, 0.05, 2) == LinearScale(0.0, 1.0, 0.05, 2).snap(0.37) == 0.35
    assert make_scale(0.0, 1.0, 0.05, 2).snap(0.37) == 0.35
    assert isinstance(make_scale(0.0, 0.1, 1e-6, 6, "log"), LogScale)


async def test_log_slider_keys_and_mouse_move_along_the_decades():
    app = SliderApp(width=52, minimum=0.0, maximum=0.1, step=1e-6, value=0.0, decimals=6, scale="log")
    async with app.run_test(size=(80, 5)) as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await press(pilot, "right")
        assert slider.value == 1e-6
        await press(pilot, "pageup")
        assert slider.value == 1e-5  # ten stops: one decade
        await press(pilot, "pageup", *["right"] * 7)
        assert slider.value == 0.0005
        await press(pilot, "end")
        assert slider.value == 0.1
        await press(pilot, "home")
        assert slider.value == 0.0  # zero stays reachable
        # Each of the 52 columns is one stop: the thumb is where the value is, and back.
        await pilot.click(Slider, offset=(28, 0))
        assert slider.value == 0.0005
        assert slider.render().plain.index(THUMB) == 28
        await pilot.click(Slider, offset=(51, 0))
        assert slider.value == 0.1
        await pilot.click(Slider, offset=(0, 0))
        assert slider.value == 0.0
        slider.value = 0.000137  # typed: between stops, kept, thumb in between
        assert slider.value == 0.000137
        assert slider.render().plain.index(THUMB) == round(LogScale(0.0, 0.1, 1e-6).position_of(0.000137))


async def test_a_drag_is_one_gesture_and_keys_are_none():
    app = SliderApp(width=21)
    async with app.run_test(size=(80, 5)) as pilot:
        slider = app.query_one(Slider)
        slider.focus()
        await press(pilot, "right")
        await pilot.mouse_down(Slider, offset=(2, 0))
        await pilot.hover(Slider, offset=(8, 0))
        await pilot.mouse_up(Slider, offset=(9, 0))
        await pilot.mouse_down(Slider, offset=(12, 0))
        await pilot.mouse_up(Slider, offset=(12, 0))
        await press(pilot, "left")
        gestures = [m.gesture for m in app.messages]
        assert gestures[0] is None and gestures[-1] is None
        first, second = gestures[1], gestures[-2]
        assert first is not None and second is not None and first != second
        assert gestures[1:-1] == [first] * (len(gestures) - 3) + [second]


@given(st.integers(0, 51), st.integers(-60, 60))
def test_steps_from_a_stop_count_stops(k: int, steps: int):
    for scale in (LogScale(0.0, 0.1, 1e-6), LinearScale(-50.0, 1.0, 1.0, 0), LinearScale(0.0, 0.1, 0.002, 3)):
        start = min(k, scale.positions)
        expected = scale.value_at(min(max(start + steps, 0), scale.positions))
        assert scale.stepped(scale.value_at(start), steps) == expected
