"""One parameter: its name, a slider on the table's scale, and its value."""

from __future__ import annotations

from typing import ClassVar

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Horizontal
from textual.message import Message
from textual.widgets import Label

from physics import ParamSpec

from .line import Line, fitted
from .slider import Slider
from .value_input import ValueInput

FOCUS_MARKER = "▸"
# The keys that begin a typed value on a focused slider, with the character
# each puts in the field. (Left to the app, a digit switched scene: typing
# "0.5" on a slider threw the world away for the tenth scene, then the fifth.)
TYPING_KEYS = {**{digit: digit for digit in "0123456789"}, "full_stop": ".", "minus": "-"}
# The other world's value beside its letter, "B 3e-4", in a column of 8 (app.tcss).
OTHER_WIDTH = 5


class ParamRow(Horizontal):
    """Generated from one `ParamSpec`; posts `ParamRow.Changed` when the user moves
    it or types a value (`enter` on the slider opens the field)."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("enter", "edit", "type value"),
        *(Binding(key, f"edit('{character}')", "type value", show=False,
                  tooltip="a digit, point or minus starts typing a value")
          for key, character in TYPING_KEYS.items()),
        # The open field's enter and escape close it here, at once, so that
        # the keys typed after them reach the slider, not the field on its way
        # out (the field's own Submitted, a message later, let "0.5", enter,
        # down, enter, "1" put the 1 in the first field). Enter is priority to
        # come before the field's own enter (`ValueInput.take_key`).
        Binding("enter", "submit", "set value", priority=True, tooltip="in the value field: set the value"),
        Binding("escape", "cancel", "cancel", tooltip="in the value field: leave the value as it was"),
    ]

    class Changed(Message):
        """`gesture` is the slider's (one mouse drag shares one); None for keys and typing."""

        def __init__(self, name: str, value: float | int, gesture: int | None = None) -> None:
            super().__init__()
            self.name, self.value, self.gesture = name, value, gesture

    class Reset(Message):
        """The user handed the parameter back to the scene (`d`)."""

        def __init__(self, name: str) -> None:
            super().__init__()
            self.name = name

    def __init__(self, spec: ParamSpec, value: float | int) -> None:
        super().__init__(id=f"row-{spec.name}")
        self.spec = spec
        self._value = value
        self._field: ValueInput | None = None
        self._shown: tuple | None = None  # show_value's arguments, last time
        self._idle: str | None = None     # what this world lacks for the parameter to act on

    def compose(self) -> ComposeResult:
        spec = self.spec
        # Shown on the focused row (app.tcss): a marker that is not colour alone.
        yield Label(FOCUS_MARKER, classes="param-marker")
        yield Label(spec.name.replace("_", " "), classes="param-name")
        slider = Slider(spec.minimum, spec.maximum, spec.step, self._value, default=spec.default,
                        decimals=spec.decimals, scale=spec.scale, id=f"slider-{spec.name}")
        yield slider
        yield Line(spec.format(self._value), classes="param-value")
        yield Line("", classes="param-other")

    @property
    def slider(self) -> Slider:
        return self.query_one(Slider)

    def show_value(self, value: float | int, default: float | int, mine: bool,
                   other: tuple[str, float | int] | None = None) -> None:
        """Reflect the value in force, the default the slider's reset goes back
        to (the scene's recommendation) and whether the value is the user's own
        choice, without echoing a Changed. `other` is the other world's name
        and value in compare mode: shown beside this one when they differ."""
        if self._shown == (value, default, mine, other):
            return  # the panel shows every row after any change: most stay as they are
        self._shown = (value, default, mine, other)
        slider = self.slider
        slider.default = default
        self._show_tooltip()
        with slider.prevent(Slider.Changed):
            slider.value = value
        self._show(value, mine)
        differs = other is not None and other[1] != value
        self.set_class(differs, "-differs")
        self.query_one(".param-other", Line).show(f"{other[0]} {self._other_text(other[1])}" if differs else "")

    def show_idle(self, missing: str | None) -> None:
        """Dim the row while the world has nothing for the parameter to act
        on (`missing` says what), so that a slider moved without effect is
        known for one; its value stays settable, for the next scene."""
        if missing == self._idle:
            return
        self._idle = missing
        self.set_class(missing is not None, "-idle")
        self._show_tooltip()

    def _show_tooltip(self) -> None:
        spec, slider = self.spec, self.slider
        log = " on a log scale" if spec.scale == "log" else ""
        idle = f"\nno effect in this scene: {self._idle}" if self._idle else ""
        slider.tooltip = (f"{spec.help}{idle}\n{spec.describe_range()}{log}, scene default "
                          f"{spec.format(slider.default)}\nenter, or a digit, types an exact value")

    def _other_text(self, value: float | int) -> str:
        """The other world's value, in at most OTHER_WIDTH characters (app.tcss)."""
        text = self.spec.format(value)
        return text if len(text) <= OTHER_WIDTH else fitted(value, OTHER_WIDTH)

    def _show(self, value: float | int, mine: bool) -> None:
        self.query_one(".param-value", Line).show(self.spec.format(value))  # 8 cells (app.tcss)
        self.set_class(mine, "-modified")

    def on_slider_changed(self, event: Slider.Changed) -> None:
        event.stop()
        value = self.spec.kind(event.value)
        self._shown = None  # the user's move: show_value checks again
        self._show(value, mine=True)
        self.post_message(self.Changed(self.spec.name, value, event.gesture))

    def on_slider_reset(self, event: Slider.Reset) -> None:
        event.stop()
        self._shown = None
        self._show(event.slider.value, mine=False)
        self.post_message(self.Reset(self.spec.name))

    # -- typing a value -----------------------------------------------------------

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        return self._field is not None if action in ("submit", "cancel") else True

    async def action_edit(self, start: str = "") -> None:
        """Open the field for a typed value: the value in force, selected to
        be typed over, or `start` with the cursor after it."""
        # Selected now, not as the focus event comes: the keys typed next are
        # handed to the field at once (`ValueInput.take_key`), and selected
        # on focus after them, the field kept only the last.
        self._field = ValueInput(self.spec.format(self.slider.value), id=f"type-{self.spec.name}",
                                 compact=True, select_on_focus=False)
        # The field in the slider's place. (Hidden by a class, the slider came
        # back with the next restyle: focused before, as `_close_field` does,
        # it could not take the focus, which went to the canvas.)
        self.slider.display = False
        await self.mount(self._field, after=self.slider)
        self.screen.set_focus(self._field)
        if start:
            self._field.value = start
            self._field.cursor_position = len(start)
        else:
            self._field.select_all()

    def typed_value(self, text: str) -> float | int:
        """The typed text as this parameter's value, or ValueError naming the range."""
        try:
            return self.spec.read(text)
        except ValueError as error:
            raise ValueError(f"{self.spec.name} {error}") from None

    def action_submit(self) -> None:
        if not self._field.value.strip():
            # Nothing typed to set: closed as esc closes it, not refused.
            self._close_field()
            return
        try:
            value = self.typed_value(self._field.value)
        except ValueError as error:
            # The field stays open with the text, to be corrected or abandoned.
            self.notify(str(error), title="Value not set", severity="error")
            return
        slider = self.slider
        self._close_field()
        if value == slider.value:
            # The value in force, typed again: no change, and no step to undo.
            return
        with slider.prevent(Slider.Changed):
            slider.value = value
        self._shown = None
        self._show(value, mine=True)
        self.post_message(self.Changed(self.spec.name, value))

    def action_cancel(self) -> None:
        self._close_field()

    @on(ValueInput.Cancelled)
    def _cancelled(self, event: ValueInput.Cancelled) -> None:
        event.stop()
        if event.field is self._field:  # not a field closed already, whose blur comes late
            self._close_field()

    def _close_field(self) -> None:
        field, self._field = self._field, None
        if field is None:
            return
        self.slider.display = True
        if self.screen.focused is field:  # not when the user clicked elsewhere
            self.screen.set_focus(self.slider)  # at once, for keys typed after enter
        field.remove()
