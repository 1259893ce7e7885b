"""A one-row text field for typing a parameter's exact value."""

from __future__ import annotations

from typing import ClassVar

from textual import events
from textual.binding import Binding, BindingType
from textual.message import Message
from textual.widgets import Input

TYPING = Binding.Group("undo typing", compact=True)


class ValueInput(Input):
    """An Input that says when focus leaves it (its row takes enter and escape),
    with an undo of its own typing.

    Textual's Input has no undo, so ctrl+z in the field went on to the app:
    it took back a parameter change behind the field, the text typed staying
    as it was. Here it takes back the field's own last edit, and the
    parameter history waits until the field is closed."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("ctrl+z", "undo_typing", "undo", group=TYPING,
                tooltip="in the value field: undo the last edit of its text, not a parameter"),
        Binding("ctrl+y", "redo_typing", "redo", group=TYPING,
                tooltip="in the value field: redo the edit of its text undone"),
    ]

    class Cancelled(Message):
        """Focus left `field` (as the user clicked elsewhere, or as its row
        closed it and focused the slider)."""

        def __init__(self, field: ValueInput) -> None:
            super().__init__()
            self.field = field

    def __init__(self, *args, **kwargs) -> None:
        self._edits: list[str] = []    # the texts before each edit, oldest first
        self._undone: list[str] = []   # the texts edits taken back left, for redo
        self._travelling = True        # the text it opens with is no edit to take back
        super().__init__(*args, **kwargs)
        self._travelling = False

    async def take_key(self, event: events.Key) -> bool:
        """Handle the key now, not from the queue: by one of the field's own
        bindings, or as a character typed. False if it is neither.

        The app hands each key over this way while the field is focused
        (`VerletApp`), so that the enter closing the field, resolved as the
        app takes it, finds every character typed before it in the field.
        From the queue, Textual runs the field's bindings only once the key
        has bubbled back up to the app, while a character goes in at once:
        backspace x4 then "0.5" left ""."""
        for binding in self._bindings.key_to_bindings.get(event.key, ()):
            if not binding.priority and await self.app.run_action(binding.action, self):
                return True
        await super()._on_key(event)
        return event.is_printable

    def watch_value(self, old: str, new: str) -> None:
        if not self._travelling:
            self._edits.append(old)
            self._undone.clear()

    def action_undo_typing(self) -> None:
        if self._edits:
            self._undone.append(self.value)
            self._set_text(self._edits.pop())

    def action_redo_typing(self) -> None:
        if self._undone:
            self._edits.append(self.value)
            self._set_text(self._undone.pop())

    def _set_text(self, text: str) -> None:
        self._travelling = True
        try:
            self.value = text
        finally:
            self._travelling = False
        self.cursor_position = len(text)

    def on_blur(self) -> None:
        self.post_message(self.Cancelled(self))
