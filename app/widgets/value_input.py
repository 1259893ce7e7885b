"""A one-row text field for typing a parameter's exact value."""

from __future__ import annotations

from textual import events
from textual.message import Message
from textual.widgets import Input


class ValueInput(Input):
    """An Input that says when focus leaves it (its row takes enter and escape)."""

    class Cancelled(Message):
        """Focus left `field` (as the user clicked elsewhere, or as its row
        closed it and focused the slider)."""

        def __init__(self, field: ValueInput) -> None:
            super().__init__()
            self.field = field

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

    def on_blur(self) -> None:
        self.post_message(self.Cancelled(self))
