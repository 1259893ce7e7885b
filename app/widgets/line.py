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


def fitted(value: float, width: int) -> str:
    """`value` in three significant digits (14.1, 0.0312) or, where that needs
    an exponent or more than `width` characters, in two with a short exponent
    (3.3e-4, 1.2e3), or one (3e-4): a figure for a column of fixed width."""
    text = f"{value:.3g}"
    if "e" not in text and len(text) <= width:
        return text
    for digits in (1, 0):
        mantissa, exponent = f"{value:.{digits}e}".split("e")
        text = f"{mantissa}e{int(exponent)}"
        if len(text) <= width:
            break
    return text
