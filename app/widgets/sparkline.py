"""Textual's Sparkline drawn through the line API, repainted only when its
picture changes, and optionally scaled from zero."""

from __future__ import annotations

from collections.abc import Sequence

from rich.color import Color as RichColor
from rich.segment import Segment
from rich.style import Style
from textual.color import Color
from textual.reactive import reactive
from textual.renderables.sparkline import Sparkline as SparklinePicture
from textual.strip import Strip
from textual.widgets import Sparkline as TextualSparkline

class Sparkline(TextualSparkline):
    """The same bars and colours as Textual's Sparkline, kept as Strips.

    Textual's renders a Rich renderable on every repaint, through a console,
    and repaints whenever its data changes. Here new data is drawn at once
    and compared with the picture on screen: the same picture (the data
    scaled, or a settled world's unchanging energy) costs no repaint, and a
    repaint reuses the Strips built for the picture.

    Textual's stretches the data from its least to its greatest value, which
    shows the shape of a curve (the error falling pass by pass) but draws a
    0.1% wobble as full-height waves. `zero_based` puts the bars' foot at
    zero instead, for a quantity whose size matters (energy).
    """

    # Whether to repaint is decided by the picture, not by the data.
    data = reactive[Sequence[float] | None](None, repaint=False)

    def __init__(self, data: Sequence[float] | None = None, *, zero_based: bool = False,
                 id: str | None = None) -> None:
        self.zero_based = zero_based
        self._lines: list[list[Segment]] | None = None  # the picture on screen, by row
        self._strips: list[Strip] = []
        super().__init__(data, id=id)

    def _picture(self) -> list[list[Segment]]:
        """The rows of segments to draw at this size."""
        _, base = self.background_colors
        min_color = base + (self.min_color or self.get_component_styles("sparkline--min-color").color)
        max_color = base + (self.max_color or self.get_component_styles("sparkline--max-color").color)
        width, height = self.size
        data = list(self.data or ())
        if not data:
            return [[] for _ in range(height - 1)] + [[Segment(BARS[0] * width, Style(color=min_color.rich_color))]]
        low, high = min(data), max(data)
        if self.zero_based:
            low, high = min(low, 0.0), max(high, 0.0)
        return _bars(data, width, height, low, high, min_color, max_color, self.summary_function)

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


BARS = SparklinePicture.BARS


def _bars(data: list[float], width: int, height: int, low: float, high: float,
          low_color: Color, high_color: Color, summary=max) -> list[list[Segment]]:
    """Textual's sparkline picture (its buckets, bars and colour blend, to the
    float), with the bars' foot at `low` and their top at `high`."""
    buckets = list(SparklinePicture._buckets(data, width))
    extent = high - low or 1.0
    levels = len(BARS) * height - 1
    (r1, g1, b1), (r2, g2, b2) = low_color.rgb, high_color.rgb
    rows: list[list[Segment]] = [[] for _ in range(height)]
    index, step = 0.0, len(buckets) / width
    for _ in range(width):
        # One value, Textual draws as a full bar; a flat line, as the foot.
        ratio = 1.0 if len(data) == 1 else (summary(buckets[int(index)]) - low) / extent
        index += step  # summed as Textual sums it: int() of the sum picks the bucket
        level = int(ratio * levels)
        style = Style(color=RichColor.from_rgb(r1 + (r2 - r1) * ratio, g1 + (g2 - g1) * ratio, b1 + (b2 - b1) * ratio))
        for row in range(height):
            foot = (height - 1 - row) * len(BARS)  # row 0 is the top
            if level < foot:
                rows[row].append(Segment(" "))
            elif level >= foot + len(BARS):
                rows[row].append(Segment("█", style))
            else:
                rows[row].append(Segment(BARS[level % len(BARS)], style))
    return rows
