"""The `e` chooser: keep the parameters as a TOML preset, or as a program."""

from __future__ import annotations

from typing import ClassVar

from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.screen import ModalScreen
from textual.widgets import OptionList, Static
from textual.widgets.option_list import Option


class ExportChooser(ModalScreen[str | None]):
    """Dismissed with the chosen format's key ("toml", "python", ...), or None.
    The `programs`, when `refused` says why they cannot be written, are shown
    greyed out with the reason beneath: offered, they were refused only once
    chosen (every contact scene)."""

    BINDINGS: ClassVar[list[BindingType]] = [Binding("escape", "dismiss(None)", "cancel")]

    def __init__(self, formats: dict[str, str], programs: frozenset[str] = frozenset(),
                 refused: str | None = None) -> None:
        super().__init__()
        self.formats = formats  # key -> label, in the order offered
        self.programs = programs
        self.refused = refused

    def compose(self) -> ComposeResult:
        chooser = OptionList(*(Option(label, id=key, disabled=self.refused is not None and key in self.programs)
                               for key, label in self.formats.items()),
                             id="export-chooser")
        chooser.border_title = "Export as"
        chooser.border_subtitle = "enter chooses · esc cancels"  # a modal screen has no footer
        yield chooser
        if self.refused is not None:
            reason = Static(f"{self.refused}.", id="export-refused")
            reason.border_title = "No program"
            yield reason

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(event.option.id)
