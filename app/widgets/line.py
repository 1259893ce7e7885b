"""A line of text whose size CSS fixes (one row; its width from the layout),
so that showing a new text needs no layout of the screen (a layout of this
app costs tens of milliseconds) and an unchanged text not even a repaint."""

from __future__ import annotations

from textual.widgets import Label


class Line(Label):
    DEFAULT_CSS = """
    Line {
        width: 1fr;
        height: 1;
        text-wrap: nowrap;
    }
    """

    def show(self, text: str) -> None:
        if self.content != text:
            self.update(text, layout=False)
