"""A sheet of canvases as one SVG: a grid of pictures from `app.render`, with
headings along the top and the left, and a caption under each picture.

Pure: rows of runs in, SVG text out, integer pixel coordinates only, so the
same pictures always give the same bytes. Braille cells are drawn as their
dots (no font needed for them); any other character (the classic style's `.`
and `X`) as text in a monospace font.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from xml.sax.saxutils import escape

from .render import Row

CELL_W, CELL_H = 8, 16      # pixels a terminal cell, as a terminal shows it
DOT = 4                     # pitch of the braille dots: 2×4 a cell
DOT_SIZE = 3
_SQUARE = f"h{DOT_SIZE}v{DOT_SIZE}h-{DOT_SIZE}z"
GAP = 12                    # between pictures, and between grid cells
MARGIN = 16
LINE = 18                   # one line of heading or caption
CHAR_W = 7                  # width of a 12px monospace character, for layout
BACKGROUND = "#0c0e14"
CANVAS_BACKGROUND = "#10131a"
TEXT = "#c8d0dc"
MUTED = "#8c96a5"
FONT = 'font-family="DejaVu Sans Mono, Menlo, Consolas, monospace" font-size="12"'

# (column, row) of each of the eight dots of a braille cell, by bit.
_BRAILLE_DOTS = tuple((bit, k % 2, k // 2) for k, bit in enumerate((0x01, 0x08, 0x02, 0x10, 0x04, 0x20, 0x40, 0x80)))


@dataclass(frozen=True)
class Picture:
    """One canvas of the sheet: rows from `render_rows`, a label above, a caption below."""
    rows: list[Row]
    label: str
    caption: str


def sheet(title: str, column_heads: Sequence[str], row_heads: Sequence[str],
          cells: Sequence[Sequence[Sequence[Picture]]]) -> str:
    """`cells[r][c]` is the strip of pictures (one or more, left to right) of
    row r and column c; every picture has the same size."""
    first = cells[0][0][0]
    width_cells = sum(len(text) for text, _ in first.rows[0])
    canvas_w, canvas_h = width_cells * CELL_W, len(first.rows) * CELL_H
    per_cell = max(len(strip) for row in cells for strip in row)
    picture_w = max(canvas_w, CHAR_W * max(len(p.caption) for row in cells for s in row for p in s))
    cell_w = per_cell * picture_w + (per_cell - 1) * GAP
    cell_h = LINE + canvas_h + LINE
    head_w = CHAR_W * max((len(head) for head in row_heads), default=0)
    left = MARGIN + (head_w + GAP if head_w else 0)
    top = MARGIN + 2 * LINE
    width = left + len(column_heads) * (cell_w + GAP) - GAP + MARGIN
    height = top + len(row_heads) * (cell_h + GAP) - GAP + MARGIN
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}">',
        f'<rect width="{width}" height="{height}" fill="{BACKGROUND}"/>',
        f'<g {FONT}>',
        _text(MARGIN, MARGIN + 12, title, TEXT, bold=True),
    ]
    for c, head in enumerate(column_heads):
        parts.append(_text(left + c * (cell_w + GAP), MARGIN + LINE + 12, head, TEXT, bold=True))
    for r, head in enumerate(row_heads):
        y = top + r * (cell_h + GAP)
        if head:
            parts.append(_text(MARGIN, y + LINE + canvas_h // 2 + 4, head, TEXT, bold=True))
        for c, strip in enumerate(cells[r]):
            x = left + c * (cell_w + GAP)
            for k, picture in enumerate(strip):
                px = x + k * (picture_w + GAP)
                parts.append(_text(px, y + 12, picture.label, MUTED))
                parts.append(_canvas(px, y + LINE, canvas_w, canvas_h, picture.rows))
                parts.append(_text(px, y + LINE + canvas_h + 13, picture.caption, MUTED))
    parts += ["</g>", "</svg>"]
    return "\n".join(parts) + "\n"


def _text(x: int, y: int, text: str, colour: str, bold: bool = False) -> str:
    weight = ' font-weight="bold"' if bold else ""
    return f'<text x="{x}" y="{y}" fill="{colour}"{weight}>{escape(text)}</text>'


def _canvas(x0: int, y0: int, width: int, height: int, rows: list[Row]) -> str:
    """One picture: its background, a path of square dots per colour, then characters."""
    dots: dict[str, list[str]] = {}
    chars: list[str] = []
    for cy, row in enumerate(rows):
        cx = 0
        for text, colour in row:
            for ch in text:
                code = ord(ch) - 0x2800
                if 0 < code <= 0xFF:
                    bucket = dots.setdefault(colour or TEXT, [])
                    for bit, col, line in _BRAILLE_DOTS:
                        if code & bit:
                            bucket.append(f"M{x0 + cx * CELL_W + col * DOT} {y0 + cy * CELL_H + line * DOT}{_SQUARE}")
                elif ch != " " and code != 0:
                    chars.append(f'<text x="{x0 + cx * CELL_W}" y="{y0 + cy * CELL_H + 12}" '
                                 f'fill="{colour or TEXT}">{escape(ch)}</text>')
                cx += 1
    parts = [f'<rect x="{x0}" y="{y0}" width="{width}" height="{height}" fill="{CANVAS_BACKGROUND}"/>']
    for colour in sorted(dots):
        parts.append(f'<path d="{"".join(dots[colour])}" fill="{colour}"/>')
    parts += chars
    return "\n".join(parts)
