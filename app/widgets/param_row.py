"""One parameter: its name, a slider on the table's grid, and its value."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.message import Message
from textual.widgets import Label

from physics import ParamSpec

from .slider import Slider


class ParamRow(Horizontal):
    """Generated from one `ParamSpec`; posts `ParamRow.Changed` when the user moves it."""

    class Changed(Message):
        def __init__(self, name: str, value: float | int) -> None:
            super().__init__()
            self.name, self.value = name, value

    class Reset(Message):
        """The user handed the parameter back to the scene (`d`)."""

        def __init__(self, name: str) -> None:
            super().__init__()
            self.name = name

    def __init__(self, spec: ParamSpec, value: float | int) -> None:
        super().__init__(id=f"row-{spec.name}")
        self.spec = spec
        self._value = value

    def compose(self) -> ComposeResult:
        spec = self.spec
        yield Label(spec.name.replace("_", " "), classes="param-name")
        slider = Slider(spec.minimum, spec.maximum, spec.step, self._value,
                        default=spec.default, decimals=spec.decimals, id=f"slider-{spec.name}")
        yield slider
        yield Label(spec.format(self._value), classes="param-value")

    @property
    def slider(self) -> Slider:
        return self.query_one(Slider)

    def show_value(self, value: float | int, default: float | int, mine: bool) -> None:
        """Reflect the value in force, the default the slider's reset goes back
        to (the scene's recommendation) and whether the value is the user's own
        choice, without echoing a Changed."""
        spec, slider = self.spec, self.slider
        slider.default = default
        slider.tooltip = f"{spec.help}\n{spec.describe_range()}, scene default {spec.format(default)}"
        with slider.prevent(Slider.Changed):
            slider.value = value
        self.query_one(".param-value", Label).update(spec.format(value))
        self.set_class(mine, "-modified")

    def on_slider_changed(self, event: Slider.Changed) -> None:
        event.stop()
        value = self.spec.kind(event.value)
        self.query_one(".param-value", Label).update(self.spec.format(value))
        self.add_class("-modified")
        self.post_message(self.Changed(self.spec.name, value))

    def on_slider_reset(self, event: Slider.Reset) -> None:
        event.stop()
        self.query_one(".param-value", Label).update(self.spec.format(event.slider.value))
        self.remove_class("-modified")
        self.post_message(self.Reset(self.spec.name))
