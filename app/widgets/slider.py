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
    # The epsilon keeps e.g. 0.1/0.001 == 99.99999999999999 from losing the top step.
    k_max = math.floor((maximum - minimum) / step + 1e-9)
    k = min(max(round((value - minimum) / step), 0), k_max)
    return round(minimum + k * step, decimals)


class Slider(Widget, can_focus=True):
    """A horizontal slider for a float value on a fixed step grid."""

    _ADJUST = Binding.Group("adjust", compact=True)

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("left", "step(-1)", "less", group=_ADJUST),
        Binding("right", "step(1)", "more", group=_ADJUST),
        Binding("shift+left,pagedown", "step(-10)", "-10 steps", show=False),
        Binding("shift+right,pageup", "step(10)", "+10 steps", show=False),
        Binding("home", "to_min", "minimum", show=False),
        Binding("end", "to_max", "maximum", show=False),
        Binding("d", "reset", "default"),
    ]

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
    """The current value, always on the step grid and within range."""

    class Changed(Message):
        """Posted when the slider's value changes."""

        def __init__(self, slider: Slider, value: float) -> None:
            super().__init__()
            self.slider = slider
            self.value = value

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
        self.step = step
        self.decimals = decimals
        initial = self.validate_value(value)
        self.default = initial if default is None else self.validate_value(default)
        self._dragging = False
        # No Changed message for the initial value.
        self.set_reactive(Slider.value, initial)

    def validate_value(self, value: float) -> float:
        return snap(value, self.minimum, self.maximum, self.step, self.decimals)

    def watch_value(self, value: float) -> None:
        self.post_message(self.Changed(self, value))

    def format_value(self) -> str:
        """The value as text with `decimals` digits after the point."""
        return f"{self.value:.{self.decimals}f}"

    def render(self) -> Text:
        width = self.content_size.width
        if width <= 0:
            return Text()
        fraction = (self.value - self.minimum) / (self.maximum - self.minimum)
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
        """Move the value by `steps` grid steps (negative for down)."""
        self._user_set(self.value + steps * self.step)

    def action_to_min(self) -> None:
        self._user_set(self.minimum)

    def action_to_max(self) -> None:
        self._user_set(self.maximum)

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
        fraction = x / (width - 1) if width > 1 else 0.0
        fraction = min(max(fraction, 0.0), 1.0)
        self._user_set(self.minimum + fraction * (self.maximum - self.minimum))

    def on_mouse_down(self, event: events.MouseDown) -> None:
        if event.button != 1 or self.disabled:
            return
        event.stop()
        self._dragging = True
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
            self.release_mouse()

    def on_mouse_release(self, event: events.MouseRelease) -> None:
        # Capture was taken away (or released): stop dragging.
        self._dragging = False
