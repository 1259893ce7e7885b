"""The `?` help screen: every key and mouse action, read from the bindings.

Nothing here is written by hand: the keys come from the `BINDINGS` of the app
and of each of its widget classes (anything bound later shows up by itself),
the mouse actions from the widgets' `MOUSE_ACTIONS`, the keys Textual itself
handles from `TEXTUAL_KEYS`. `help_sections` is pure, so `--help` prints the
same list.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable
from typing import ClassVar

from textual import events
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

# Textual's names for keys that are not their own character.
_KEY_NAMES = {
    "left": "←", "right": "→", "up": "↑", "down": "↓", "space": "space",
    "full_stop": ".", "minus": "-", "question_mark": "?", "escape": "esc", "pageup": "pgup", "pagedown": "pgdn",
}
DIGITS = [str(digit) for digit in range(10)]


def key_label(key: str) -> str:
    """'shift+left' -> 'shift+←', 'full_stop' -> '.', 'ctrl+c' -> 'ctrl+c'."""
    *modifiers, name = key.split("+")
    return "+".join([*modifiers, _KEY_NAMES.get(name, name)])


def help_sections(owners: Iterable[tuple[str, type]]) -> list[tuple[str, list[tuple[str, str]]]]:
    """(section title, [(keys, what they do)]) for each title given (classes
    under one title share its section): their bindings (keys with the same description share a line; the binding's
    tooltip, when it has one, says more than its footer description), then
    its `TEXTUAL_KEYS` and `MOUSE_ACTIONS`."""
    sections: dict[str, dict[str, list[str]]] = {}
    unbound: dict[str, list[tuple[str, str]]] = {}  # what no binding of ours says
    for title, owner in owners:
        lines = sections.setdefault(title, {})
        for binding in owner.BINDINGS:
            binding = binding if isinstance(binding, Binding) else Binding(*binding)
            what = binding.tooltip or binding.description or binding.action
            keys = lines.setdefault(what, [])
            keys += [key_label(key.strip()) for key in binding.key.split(",") if key_label(key.strip()) not in keys]
        unbound.setdefault(title, []).extend((*getattr(owner, "TEXTUAL_KEYS", ()),
                                              *getattr(owner, "MOUSE_ACTIONS", ())))
    return [(title, [(" ".join(_digits_as_range(keys)), what) for what, keys in lines.items()] + unbound[title])
            for title, lines in sections.items() if lines or unbound[title]]


def _digits_as_range(keys: list[str]) -> list[str]:
    """Every digit among `keys` as one "0-9", where the first stood."""
    if not set(DIGITS) <= set(keys):
        return keys
    first = min(keys.index(digit) for digit in DIGITS)
    rest = [key for key in keys if key not in DIGITS]
    return [*rest[:first], "0-9", *rest[first:]]


def help_text(owners: Iterable[tuple[str, type]], width: int | None = None) -> str:
    """The sections as plain lines: the title, then keys padded to one column
    for all sections; given a width, a longer description wraps under it."""
    out = []
    sections = help_sections(owners)
    keys_width = max(len(keys) for _, entries in sections for keys, _ in entries)
    indent = " " * (keys_width + 4)
    for title, entries in sections:
        out.append(title)
        for keys, what in entries:
            line = f"  {keys:<{keys_width}}  {what}"
            out += [line] if width is None else textwrap.wrap(line, width, subsequent_indent=indent)
        out.append("")
    return "\n".join(out).rstrip() + "\n"


HELP_CHROME = 6  # columns of #help's border, padding and scrollbar (app.tcss)


class HelpScreen(ModalScreen[None]):
    """Every key and mouse action; `esc` (or `?`, or `q`) closes it."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("escape,question_mark,q", "dismiss(None)", "close"),
    ]

    def __init__(self, owners: Iterable[tuple[str, type]]) -> None:
        super().__init__()
        self.owners = list(owners)

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help") as scroll:
            scroll.border_title = "Help: keys and mouse"
            scroll.border_subtitle = "esc closes"
            yield Static(self._text(self.app.size.width), markup=False)

    def on_resize(self, event: events.Resize) -> None:
        self.query_one("#help Static", Static).update(self._text(event.size.width))

    def _text(self, screen_width: int) -> str:
        return help_text(self.owners, width=screen_width - HELP_CHROME)
