"""The `e` chooser: keep the parameters as a TOML preset, or as a program."""

from __future__ import annotations

from typing import ClassVar

from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.screen import ModalScreen
from textual.widgets import OptionList
from textual.widgets.option_list import Option


class ExportChooser(ModalScreen[str | None]):
    """Dismissed with the chosen format's key ("toml", "python", ...), or None."""

    BINDINGS: ClassVar[list[BindingType]] = [Binding("escape", "dismiss(None)", "cancel")]

    def __init__(self, formats: dict[str, str]) -> None:
        super().__init__()
        self.formats = formats  # key -> label, in the order offered

    def compose(self) -> ComposeResult:
        chooser = OptionList(*(Option(label, id=key) for key, label in self.formats.items()),
                             id="export-chooser")
        chooser.border_title = "Export as"
        chooser.border_subtitle = "enter chooses · esc cancels"  # a modal screen has no footer
        yield chooser

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(event.option.id)
