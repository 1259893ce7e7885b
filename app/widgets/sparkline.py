"""Textual's Sparkline drawn through the line API, repainted only when its
picture changes."""

from __future__ import annotations

from collections.abc import Sequence

from rich.segment import Segment
from textual.reactive import reactive
from textual.renderables.sparkline import Sparkline as SparklinePicture
from textual.strip import Strip
from textual.widgets import Sparkline as TextualSparkline


class Sparkline(TextualSparkline):
    """The same bars and colours as Textual's Sparkline (its renderable draws
    them), kept as Strips.

    Textual's renders a Rich renderable on every repaint, through a console,
    and repaints whenever its data changes. Here new data is drawn at once
    and compared with the picture on screen: the same picture (the data
    scaled, or a settled world's unchanging energy) costs no repaint, and a
    repaint reuses the Strips built for the picture.
    """

    # Whether to repaint is decided by the picture, not by the data.
    data = reactive[Sequence[float] | None](None, repaint=False)

    def __init__(self, data: Sequence[float] | None = None, *, id: str | None = None) -> None:
        self._lines: list[list[Segment]] | None = None  # the picture on screen, by row
        self._strips: list[Strip] = []
        super().__init__(data, id=id)

    def _picture(self) -> list[list[Segment]]:
        """The rows of segments Textual's Sparkline would draw at this size."""
        _, base = self.background_colors
        min_color = base + (self.min_color or self.get_component_styles("sparkline--min-color").color)
        max_color = base + (self.max_color or self.get_component_styles("sparkline--max-color").color)
        width, height = self.size
        picture = SparklinePicture(self.data or [], width=width, height=height,
                                   min_color=min_color.rich_color, max_color=max_color.rich_color,
                                   summary_function=self.summary_function)
        return list(Segment.split_lines(picture.__rich_console__(None, None)))  # type: ignore[arg-type]

    def _draw(self) -> bool:
        """Draw the data: whether that changed the picture."""
        if not self.is_mounted or not self.size.area:
            return False
        lines = self._picture()
        if lines == self._lines:
            return False
        self._lines = lines
        self._strips = [Strip(line, self.size.width).apply_style(self.rich_style) for line in lines]
        return True

    def _redraw(self) -> None:
        if self._draw():
            self.refresh()

    def watch_data(self) -> None:
        self._redraw()

    def on_resize(self) -> None:
        self._redraw()

    def notify_style_update(self) -> None:
        # The colours and the background are baked into the Strips: the next
        # paint (which a new style brings) draws them again.
        super().notify_style_update()
        self._lines = None

    def render_line(self, y: int) -> Strip:
        if self._lines is None:
            self._draw()
        if y < len(self._strips):
            return self._strips[y]
        return Strip.blank(self.size.width, self.rich_style)
