"""Textual's Footer, fitted to the terminal's width and cheap to update."""

from __future__ import annotations

from collections.abc import Sequence

from textual import events
from textual.geometry import Size
from textual.message import Message
from textual.screen import Screen
from textual.widget import Widget
from textual.widgets import Footer as TextualFooter
from textual.widgets._footer import FooterKey, FooterLabel, KeyGroup

FAR = Size(10_000, 1)  # room enough to measure a key's own width


class Footer(TextualFooter):
    """The keys of the bindings in force, compact, every one in full.

    Where they do not all fit, the footer leaves out whole keys, the least
    important first (`drop`: their actions, in that order), rather than cut
    the last ones off; the keys themselves still work, and the help screen
    lists them.

    Textual's footer composes its keys anew whenever the bindings may have
    changed (a key pressed, the focus moved): a layout of the screen and a
    hundred milliseconds or so here. When the same keys are shown and only
    which of them are enabled changed (step while paused, b in compare
    mode), this one dims or lights the keys it has instead.
    """

    # Textual's compact footer leaves no space after a group's description.
    DEFAULT_CSS = """
    Footer.-compact FooterLabel {
        margin: 0 1 0 0;
    }
    """

    class Composed(Message):
        """The footer shows the keys in force now."""

    def __init__(self, drop: Sequence[str] = ()) -> None:
        super().__init__(compact=True)
        self.drop = tuple(drop)
        self._shown: tuple[tuple[str, str, str], ...] | None = None  # (key, action, description)
        # How many compositions of changed keys are still to come (a screenshot waits for them).
        self._pending = 0

    def bindings_changed(self, screen: Screen) -> None:
        bindings = [(binding, enabled) for _, binding, enabled, _ in screen.active_bindings.values()
                    if binding.show]
        shown = tuple((binding.key, binding.action, binding.description) for binding, _ in bindings)
        if shown != self._shown or not self.is_attached:
            self._shown = shown
            super().bindings_changed(screen)
            # Textual's condition for composing them anew, after the next refresh.
            if self.is_attached and screen is self.screen and screen.app.app_focus:
                self._pending += 1
            return
        enabled = {binding.key: on for binding, on in bindings}
        # FooterKey keeps its enabled state in `_disabled` and has no public
        # setter: Textual itself only ever composes a new one.
        for key in self.query(FooterKey):
            if key.key in enabled and key._disabled == enabled[key.key]:
                key._disabled = not enabled[key.key]
                key.set_class(key._disabled, "-disabled")

    async def recompose(self) -> None:
        await super().recompose()
        self._fit()
        # Not below 0: Textual also recomposes it of its own accord (its `compact`).
        self._pending = max(0, self._pending - 1)
        if not self._pending:
            self.post_message(self.Composed())

    @property
    def composing(self) -> bool:
        """Whether keys changed are still to be shown."""
        return self._pending > 0

    def on_resize(self, event: events.Resize) -> None:
        self._fit()

    def _fit(self) -> None:
        """Every key; where they do not fit, the others and then, the most
        important first, each of the `drop` keys that still fits."""
        width = self.size.width
        if not width or not self.children:
            return
        items = self._items()
        droppable = [item for action in self.drop for item in items if action in item[0]]
        _show(items, True)
        if _width(items) <= width:
            return
        _show(droppable, False)
        for item in reversed(droppable):
            _show([item], True)
            if _width(items) > width:
                _show([item], False)

    def _items(self) -> list[tuple[set[str], list[Widget]]]:
        """What is shown or left out as one: a key, or a group of keys with its label."""
        items: list[tuple[set[str], list[Widget]]] = []
        for child in self.children:
            if isinstance(child, KeyGroup):
                items.append(({key.action for key in child.query(FooterKey)}, [child]))
            elif isinstance(child, FooterLabel) and items:
                items[-1][1].append(child)  # a group's description follows it
            elif isinstance(child, FooterKey):
                items.append(({child.action}, [child]))
        return items


def _show(items: list[tuple[set[str], list[Widget]]], shown: bool) -> None:
    for _, widgets in items:
        for widget in widgets:
            widget.display = shown


def _width(items: list[tuple[set[str], list[Widget]]]) -> int:
    """Columns the shown items take, margins and all (measured, not laid out)."""
    total = 0
    for _, widgets in items:
        for widget in widgets:
            if widget.display:
                total += (widget.get_content_width(FAR, FAR) + widget.styles.gutter.width
                          + widget.styles.margin.width)
    return total
