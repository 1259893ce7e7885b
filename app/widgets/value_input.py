"""A one-row text field for typing a parameter's exact value."""

from __future__ import annotations

from typing import ClassVar

from textual import events
from textual.binding import Binding, BindingType
from textual.message import Message
from textual.widgets import Input


class ValueInput(Input):
    """An Input that says when the user gives up on it: escape, or focus leaving."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("escape", "cancel", "cancel"),
    ]

    class Cancelled(Message):
        """The user left without submitting."""

    async def _on_key(self, event: events.Key) -> None:
        # Textual runs a focused widget's bindings once the key has bubbled up
        # to the app, a message a level, while the field takes a character at
        # once: keys sent in one burst (tmux send-keys, a fast typist) were
        # applied out of order, backspace x4 then "0.5" leaving "". So the
        # field runs its own bindings as each key arrives.
        for binding in self._bindings.key_to_bindings.get(event.key, ()):
            if not binding.priority and await self.app.run_action(binding.action, self):
                event.stop()
                event.prevent_default()
                return
        await super()._on_key(event)

    def action_cancel(self) -> None:
        self.post_message(self.Cancelled())

    def on_blur(self) -> None:
        self.post_message(self.Cancelled())
