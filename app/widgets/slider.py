"""A one-row float slider widget with keyboard and mouse control."""

from __future__ import annotations

import math
from typing import ClassVar

from rich.text import Text
from textual import events
from textual.binding import Binding, BindingType
from textual.message import Message
from textual.reactive import reactive
from textual.widget import Widget

FILLED = "━"
THUMB = "●"
EMPTY = "─"


def snap(value: float, minimum: float, maximum: float, step: float, decimals: int) -> float:
    """Snap `value` to the grid `minimum + k*step`, clamped to [minimum, maximum].

    The result is computed from the integer step count `k` (not by repeated
    addition), then rounded to `decimals`, so it carries no accumulated float
    error: 0.65 is 0.65, never 0.6500000000000001.
    """
    return LinearScale(minimum, maximum, step, decimals).snap(value)


class Scale:
    """Where a slider stops: positions 0..`positions`, each with its value.

    `position_of` maps any value in range (on a stop or between, as a typed
    value is) to a fractional position, so the thumb sits where the value is.
    """

    positions: int

    def value_at(self, position: int) -> float:
        raise NotImplementedError

    def position_of(self, value: float) -> float:
        raise NotImplementedError

    def snap(self, value: float) -> float:
        return self.value_at(round(self.position_of(value)))

    def stepped(self, value: float, steps: int) -> float:
        """The stop `steps` stops away: the first is the next stop above (or
        below) `value`, whether `value` is on a stop or between two."""
        if steps == 0:
            return value
        position = self.position_of(value)
        # Compared by value: a rounded stop may sit a little off its position.
        if steps > 0:
            k = math.floor(position)
            while k < self.positions and self.value_at(k) <= value:
                k += 1
            k += steps - 1
        else:
            k = math.ceil(position)
            while k > 0 and self.value_at(k) >= value:
                k -= 1
            k += steps + 1
        return self.value_at(min(max(k, 0), self.positions))

    def fraction(self, value: float) -> float:
        """How far along the track `value` sits, 0 to 1."""
        return self.position_of(value) / self.positions

    def at_fraction(self, fraction: float) -> float:
        """The stop nearest to a point `fraction` of the way along the track."""
        return self.value_at(round(min(max(fraction, 0.0), 1.0) * self.positions))


class LinearScale(Scale):
    """Stops every `step` from `minimum`, rounded to `decimals`."""

    def __init__(self, minimum: float, maximum: float, step: float, decimals: int) -> None:
        self.minimum, self.step, self.decimals = minimum, step, decimals
        # The epsilon keeps e.g. 0.1/0.001 == 99.99999999999999 from losing the top step.
        self.positions = math.floor((maximum - minimum) / step + 1e-9)

    def value_at(self, position: int) -> float:
        return round(self.minimum + min(max(position, 0), self.positions) * self.step, self.decimals)

    def position_of(self, value: float) -> float:
        return min(max((value - self.minimum) / self.step, 0.0), float(self.positions))


class LogScale(Scale):
    """For ranges that span decades: `minimum` (0, say), then `low` and on in
    equal ratios, `PER_DECADE` stops a decade, up to `maximum`. Each stop is
    rounded to two significant digits (1, 1.3, 1.6, 2, 2.5, ...), so the value
    shown is the value used."""

    PER_DECADE = 10

    def __init__(self, minimum: float, maximum: float, low: float) -> None:
        if not minimum < low < maximum:
            raise ValueError(f"a log scale needs minimum < low < maximum, got {minimum}, {low}, {maximum}")
        self.minimum, self.maximum, self.low = minimum, maximum, low
        self.positions = 1 + math.ceil(self.PER_DECADE * math.log10(maximum / low) - 1e-9)

    def value_at(self, position: int) -> float:
        if position <= 0:
            return self.minimum
        exact = self.low * 10.0 ** ((position - 1) / self.PER_DECADE)
        return min(float(f"{exact:.2g}"), self.maximum)

    def position_of(self, value: float) -> float:
        if value <= self.minimum:
            return 0.0
        if value < self.low:  # between the minimum and the first ratio stop: linear
            return (value - self.minimum) / (self.low - self.minimum)
        return min(1.0 + self.PER_DECADE * math.log10(value / self.low), float(self.positions))


def make_scale(minimum: float, maximum: float, step: float, decimals: int, kind: str = "linear") -> Scale:
    """The scale a parameter table row declares: "linear" or "log"."""
    return LogScale(minimum, maximum, step) if kind == "log" else LinearScale(minimum, maximum, step, decimals)


class Slider(Widget, can_focus=True):
    """A horizontal slider for a float value. Keys and the mouse move it between
    the stops of its scale (a linear grid or a log scale); a value set by the
    program may lie between stops (a typed value), and is kept as it is."""

    _ADJUST = Binding.Group("adjust", compact=True)

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("left", "step(-1)", "less", group=_ADJUST, tooltip="one step less / more"),
        Binding("right", "step(1)", "more", group=_ADJUST, tooltip="one step less / more"),
        Binding("shift+left,pagedown", "step(-10)", "-10 steps", show=False, tooltip="ten steps less"),
        Binding("shift+right,pageup", "step(10)", "+10 steps", show=False, tooltip="ten steps more"),
        Binding("home", "to_min", "minimum", show=False, tooltip="the minimum / the maximum"),
        Binding("end", "to_max", "maximum", show=False, tooltip="the minimum / the maximum"),
        Binding("d", "reset", "default", tooltip="hand the value back to the default"),
        # In a column of sliders, the arrows across adjust and the arrows up
        # and down move between them; unlike tab, never out of the column,
        # where the arrows across would kick the world instead.
        Binding("up", "neighbour(-1)", "previous", show=False, tooltip="previous / next slider"),
        Binding("down", "neighbour(1)", "next", show=False, tooltip="previous / next slider"),
    ]

    HELP_TITLE = "On a slider (tab to reach one)"
    MOUSE_ACTIONS: ClassVar[tuple[tuple[str, str], ...]] = (
        ("click, drag", "set the value"),
        ("wheel", "one step up or down"),
    )

    COMPONENT_CLASSES: ClassVar[set[str]] = {
        "slider--filled",
        "slider--thumb",
        "slider--empty",
    }

    DEFAULT_CSS = """
    Slider {
        height: 1;
        width: 1fr;
        min-width: 3;
        & > .slider--filled { color: $primary; }
        & > .slider--thumb { color: $foreground-muted; }
        & > .slider--empty { color: $foreground 30%; }
        &:focus {
            background-tint: $foreground 5%;
            & > .slider--filled { color: $accent; }
            & > .slider--thumb { color: $accent; text-style: bold; }
        }
    }
    """

    value: reactive[float] = reactive(0.0, init=False)
    """The current value, always within range."""

    class Changed(Message):
        """Posted when the slider's value changes. `gesture` numbers one press,
        drag and release of the mouse (all its changes share it); None for keys."""

        def __init__(self, slider: Slider, value: float, gesture: int | None = None) -> None:
            super().__init__()
            self.slider = slider
            self.value = value
            self.gesture = gesture

        @property
        def control(self) -> Slider:
            """Alias for self.slider."""
            return self.slider

    class Reset(Message):
        """Posted when the user asks for the default back (`d`), instead of a
        Changed: the owner may hand the value back to whoever set the default."""

        def __init__(self, slider: Slider) -> None:
            super().__init__()
            self.slider = slider

        @property
        def control(self) -> Slider:
            return self.slider

    def __init__(
        self,
        minimum: float,
        maximum: float,
        step: float,
        value: float,
        default: float | None = None,
        decimals: int = 2,
        *,
        scale: str = "linear",
        name: str | None = None,
        id: str | None = None,
        classes: str | None = None,
        disabled: bool = False,
    ) -> None:
        if not maximum > minimum:
            raise ValueError(f"maximum ({maximum}) must be greater than minimum ({minimum})")
        if not step > 0:
            raise ValueError(f"step ({step}) must be positive")
        super().__init__(name=name, id=id, classes=classes, disabled=disabled)
        self.minimum = minimum
        self.maximum = maximum
        self.decimals = decimals
        self.scale = make_scale(minimum, maximum, step, decimals, scale)
        initial = self.validate_value(value)
        self.default = initial if default is None else self.validate_value(default)
        self._dragging = False
        self._gesture: int | None = None
        self._gestures = 0
        # No Changed message for the initial value.
        self.set_reactive(Slider.value, initial)

    def validate_value(self, value: float) -> float:
        return min(max(value, self.minimum), self.maximum)

    def watch_value(self, value: float) -> None:
        self.post_message(self.Changed(self, value, self._gesture))

    def format_value(self) -> str:
        """The value as text with `decimals` digits after the point."""
        return f"{self.value:.{self.decimals}f}"

    def render(self) -> Text:
        width = self.content_size.width
        if width <= 0:
            return Text()
        fraction = self.scale.fraction(self.value)
        thumb = min(max(round(fraction * (width - 1)), 0), width - 1)
        return Text.assemble(
            (FILLED * thumb, self.get_component_rich_style("slider--filled")),
            (THUMB, self.get_component_rich_style("slider--thumb")),
            (EMPTY * (width - thumb - 1), self.get_component_rich_style("slider--empty")),
            no_wrap=True,
            end="",
        )

    def _user_set(self, value: float) -> None:
        # Keys and mouse go through here; programmatic `slider.value = ...` does not.
        if not self.disabled:
            self.value = value

    def action_step(self, steps: int) -> None:
        """Move the value by `steps` stops of the scale (negative for down)."""
        self._user_set(self.scale.stepped(self.value, steps))

    def action_neighbour(self, delta: int) -> None:
        """Focus the slider `delta` places away in this one's column (the
        nearest container holding other sliders); at either end, stay and
        ring the bell."""
        column = [self]
        for container in self.ancestors:
            column = [slider for slider in container.query(Slider) if slider.focusable]
            if len(column) > 1:
                break
        place = column.index(self) + delta
        if 0 <= place < len(column):
            # Now, not `focus()`'s later: keys read together are handled
            # before a later would run, and each must start from the last.
            self.screen.set_focus(column[place])
        else:
            self.app.bell()

    def action_to_min(self) -> None:
        self._user_set(self.scale.value_at(0))

    def action_to_max(self) -> None:
        self._user_set(self.scale.value_at(self.scale.positions))

    def action_reset(self) -> None:
        if self.disabled:
            return
        with self.prevent(self.Changed):
            self.value = self.default
        self.post_message(self.Reset(self))

    def _set_from_mouse(self, event: events.MouseEvent) -> None:
        # Positions, not deltas: the capture offset also works outside the widget.
        x = event.get_content_offset_capture(self).x
        width = self.content_size.width
        self._user_set(self.scale.at_fraction(x / (width - 1) if width > 1 else 0.0))

    def _on_hide(self, event: events.Hide) -> None:
        # Textual blurs a widget as its Hide comes, which is as the screen is
        # next laid out. The field typing this slider's value stands in its
        # place, and the keys sent with it (enter, "0.5", enter, down) show the
        # slider again and focus it before that Hide comes: blurred then, it
        # sent the down to the canvas, a kick.
        if all(node.display for node in self.ancestors_with_self if isinstance(node, Widget)):
            event.prevent_default()

    def on_mouse_down(self, event: events.MouseDown) -> None:
        if event.button != 1 or self.disabled:
            return
        event.stop()
        self._dragging = True
        self._gestures += 1
        self._gesture = self._gestures
        self.capture_mouse()
        self._set_from_mouse(event)

    def on_mouse_move(self, event: events.MouseMove) -> None:
        if self._dragging and self.app.mouse_captured is self:
            event.stop()
            self._set_from_mouse(event)

    def on_mouse_up(self, event: events.MouseUp) -> None:
        if self._dragging:
            event.stop()
            self._set_from_mouse(event)
            self._dragging = False
            self._gesture = None
            self.release_mouse()

    def on_mouse_scroll_up(self, event: events.MouseScrollUp) -> None:
        event.stop()
        self.action_step(1)

    def on_mouse_scroll_down(self, event: events.MouseScrollDown) -> None:
        event.stop()
        self.action_step(-1)

    def on_mouse_release(self, event: events.MouseRelease) -> None:
        # Capture was taken away (or released): stop dragging.
        self._dragging = False
        self._gesture = None
