"""Turn a `physics.World` into terminal cells: pure functions, no Textual.

Three styles, `STYLES = ("braille", "classic", "strain")`:

- **classic**: the original program's picture, character for character
  (`classic_frame`): `.` along every stick, `X` at every point.
- **braille**: every cell is a 2×4 grid of braille dots, so a W×H world is
  drawn on a 2W×4H dot grid. Sticks are lines on that grid; free points are a
  2×2 blob, pinned and held points fill their whole cell.
- **strain**: the braille picture with every stick tinted by its strain, from
  blue (relaxed) through green and yellow to red (about to tear).

Data model. `render_rows(world, style)` returns `world.height` rows; a row is a
list of runs `(text, colour)`: consecutive cells sharing one colour, whose
texts add up to exactly `world.width` cells (every character here is one cell
wide). `colour` is a "#rrggbb" string, or None for blank cells. A run is one
Rich `Segment` (`row_segments` builds them with cached styles), so a row is a
handful of segments and a Textual `Strip` is cheap to build from it.

Coordinates. A world unit is one cell. In braille, world (x, y) falls in dot
(floor(2x), floor(4y)): dot k covers [k/2, (k+1)/2) across and [k/4, (k+1)/4)
down, so a point is always in the same cell as its classic `X`. Sticks are
clipped to the view; points outside it are clamped to its edge, as the
original clamps its `X`s, so a body flung off screen still shows where it is.
Non-finite coordinates are skipped rather than drawn.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from functools import lru_cache

from rich.segment import Segment
from rich.style import Style

from physics.constraints import ROPE, STRUT

__all__ = [
    "STYLES", "Run", "Row", "View", "BOX_COLOUR", "ARROW", "OBSTACLE_COLOUR", "OBSTACLE_CHAR",
    "CLASSIC_DOT_COLOUR", "CLASSIC_POINT_COLOUR", "STICK_COLOUR", "POINT_COLOUR",
    "PINNED_COLOUR", "HELD_COLOUR", "STRAIN_LEVELS", "STRAIN_PALETTE", "RELAXED_STRAIN_SCALE",
    "classic_frame", "classic_rows", "braille_rows", "strain_rows", "render_rows",
    "strain_scale", "strain_colour", "row_text", "row_segments",
]

Run = tuple[str, str | None]
Row = list[Run]

# The original's `.` is ConsoleColor.DarkGray (#767676 in the Windows console).
CLASSIC_DOT_COLOUR = "#767676"
CLASSIC_POINT_COLOUR = "#ffffff"
STICK_COLOUR = "#8c9bb0"      # braille sticks: a soft steel grey
POINT_COLOUR = "#f4f4f4"      # free points
PINNED_COLOUR = "#c792ff"     # lavender: outside the strain palette
HELD_COLOUR = "#ff5fd7"       # hot pink: the point under the mouse
BOX_COLOUR = "#3a4252"        # the floor and walls: faint against the canvas
OBSTACLE_COLOUR = "#d9a55b"   # circles and segments: sand, apart from bodies
OBSTACLE_CHAR = "#"           # obstacles in the classic style
CIRCLE_SIDES = 48             # a circle is drawn as this many segments
DASH = 2                      # a strut is dashed: so many samples on, so many off
ARROW = "↑"                   # on the top row, under a point above the view

# Strain 0.10 (10 % stretch or squash) is full red when sticks never tear.
RELAXED_STRAIN_SCALE = 0.10
STRAIN_LEVELS = 32
_STRAIN_STOPS = (
    (0.00, (0x3a, 0x86, 0xff)),   # blue: relaxed
    (0.22, (0x00, 0xc8, 0xd8)),   # cyan
    (0.45, (0x3d, 0xdc, 0x84)),   # green
    (0.68, (0xff, 0xd6, 0x0a)),   # yellow
    (0.85, (0xff, 0x8c, 0x00)),   # orange
    (1.00, (0xff, 0x24, 0x24)),   # red: at the tear threshold
)


def _gradient(f: float) -> str:
    for (f0, c0), (f1, c1) in zip(_STRAIN_STOPS, _STRAIN_STOPS[1:]):
        if f <= f1:
            u = (f - f0) / (f1 - f0)
            r, g, b = (round(p + (q - p) * u) for p, q in zip(c0, c1))
            return f"#{r:02x}{g:02x}{b:02x}"
    r, g, b = _STRAIN_STOPS[-1][1]
    return f"#{r:02x}{g:02x}{b:02x}"


# STRAIN_PALETTE[k] is the colour of strain fraction k / (STRAIN_LEVELS - 1).
STRAIN_PALETTE: tuple[str, ...] = tuple(_gradient(k / (STRAIN_LEVELS - 1)) for k in range(STRAIN_LEVELS))


def strain_scale(world) -> float:
    """The strain that is full red: the tear threshold, or 0.10 if sticks never tear."""
    tear = world.params.tear
    return tear if tear > 0.0 else RELAXED_STRAIN_SCALE


def _level(fraction: float) -> int:
    if not fraction > 0.0:      # also NaN
        return 0
    if fraction >= 1.0:
        return STRAIN_LEVELS - 1
    return int(fraction * (STRAIN_LEVELS - 1) + 0.5)


def strain_colour(fraction: float) -> str:
    """The palette colour of `fraction` = strain / `strain_scale`, clamped to 0..1."""
    return STRAIN_PALETTE[_level(fraction)]


# -- views: where the picture sits on the canvas -------------------------------------


@dataclass(frozen=True)
class View:
    """A canvas of cols×rows cells showing the world with a world unit `scale`
    cells across and down, the picture's top-left corner at cell (left, top).

    `left` is a multiple of 1/2 and `top` of 1/4 cell: whole braille dots.
    `box` draws the floor and walls (braille and strain styles).
    """
    cols: int
    rows: int
    scale: float = 1.0
    left: float = 0.0
    top: float = 0.0
    box: bool = True

    @classmethod
    def one_to_one(cls, world, box: bool = True) -> View:
        return cls(world.width, world.height, box=box)

    @classmethod
    def of(cls, world_size: tuple[int, int], canvas_size: tuple[int, int], style: str, fit: bool) -> View:
        """The world on a canvas: scaled to fit it (braille and strain, when
        `fit`), else at 1:1; centred either way. The classic style is always
        the original's picture at 1:1."""
        (W, H), (cols, rows) = world_size, canvas_size
        if fit and style != "classic":
            scale = min(cols / W, rows / H)
            return cls(cols, rows, scale, math.floor((cols - W * scale)) / 2,
                       math.floor((rows - H * scale) * 2) / 4)
        return cls(cols, rows, 1.0, float((cols - W) // 2), float((rows - H) // 2))

    def world_position(self, col: int, row: int) -> tuple[float, float]:
        """The world point at the centre of a canvas cell."""
        return (col + 0.5 - self.left) / self.scale, (row + 0.5 - self.top) / self.scale


# -- classic ----------------------------------------------------------------------


def _clip(x: float, y: float, dx: float, dy: float, x_lo: float, x_hi: float,
          y_lo: float, y_hi: float) -> tuple[float, float] | None:
    """Liang-Barsky: the range [t0, t1] of t in [0, 1] for which (x, y) + t(dx, dy)
    is inside the box, or None when no part of the segment is."""
    t0, t1 = 0.0, 1.0
    for p, q in ((-dx, x - x_lo), (dx, x_hi - x), (-dy, y - y_lo), (dy, y_hi - y)):
        if p == 0.0:
            if q < 0.0:
                return None
        else:
            r = q / p
            if p < 0.0:
                if r > t0:
                    t0 = r
            elif r < t1:
                t1 = r
    return (t0, t1) if t0 <= t1 else None


# A big world's picture takes the worker a hundred milliseconds and more,
# holding the GIL: with a `give_way` (the loop's), the renderers offer it to
# the UI every so many sticks or rows, a few milliseconds apart, so that a key
# is handled meanwhile at full speed. Without one they run straight through.
GIVE_WAY_STICKS = 2048
GIVE_WAY_ROWS = 32
GiveWay = Callable[[], object] | None


def _giving_way(items: Iterable, give_way: GiveWay, every: int) -> Iterable:
    """`items`, calling `give_way` before each `every`-th (none: `items` as they are)."""
    if give_way is None:
        return items
    return _every(items, give_way, every)


def _every(items: Iterable, give_way: Callable[[], object], every: int) -> Iterator:
    for index, item in enumerate(items):
        if not index % every:
            give_way()
        yield item


def _classic_grid(world, give_way: GiveWay = None) -> list[str]:
    """The original's picture as a flat list of W*H characters."""
    W, H = world.width, world.height
    grid = [" "] * (W * H)
    xs, ys = world.xs, world.ys
    sqrt, isfinite, floor, ceil = math.sqrt, math.isfinite, math.floor, math.ceil
    for x1, y1, x2, y2, _dashed in _obstacle_lines(world):
        _classic_line(grid, W, H, x1, y1, x2, y2, OBSTACLE_CHAR, False)
    kinds = world.stick_kind if any(world.stick_kind) else None
    sticks = _giving_way(enumerate(zip(world.stick_a, world.stick_b)), give_way, GIVE_WAY_STICKS)
    for k, (a, b) in sticks:
        if kinds is not None and kinds[k]:
            continue        # ropes and struts: drawn below
        x1 = xs[a]
        y1 = ys[a]
        dx = xs[b] - x1
        dy = ys[b] - y1
        d = sqrt(dx * dx + dy * dy)
        if not d >= 2.0 or not isfinite(d) or not isfinite(x1) or not isfinite(y1):
            continue            # fewer than 2 segments draws nothing; NaN/inf draws nothing
        segments = int(d)
        first, last = 1, segments - 1
        if not (-1.0 <= x1 <= W and -1.0 <= y1 <= H and -1.0 <= x1 + dx <= W and -1.0 <= y1 + dy <= H):
            # Part of the stick is off screen: only samples with x in
            # [-1, W] and y in [-1, H] can round into the view, so skip the
            # rest (a stick flung far up can be a thousand cells long). The
            # samples themselves are computed and tested exactly as below.
            span = _clip(x1, y1, dx, dy, -1.0, W, -1.0, H)
            if span is None:
                continue
            t0, t1 = span
            first = max(first, floor(t0 * segments) - 1)
            last = min(last, ceil(t1 * segments) + 1)
        for i in range(first, last + 1):
            t = i / segments
            x = round(x1 + dx * t)
            y = round(y1 + dy * t)
            if 0 <= x < W and 0 <= y < H:
                grid[y * W + x] = "."
    for x1, y1, x2, y2, dashed in _one_sided_lines(world):
        _classic_line(grid, W, H, x1, y1, x2, y2, ".", dashed)
    wmax, hmax = W - 1, H - 1
    for x, y in zip(xs, ys):
        if x != x or y != y:    # NaN: nowhere to draw it
            continue
        cx = int(min(max(x, 0), wmax))
        cy = int(min(max(y, 0), hmax))
        grid[cy * W + cx] = "X"
    return grid


def _classic_line(grid: list[str], W: int, H: int, x1: float, y1: float, x2: float, y2: float,
                  char: str, dashed: bool) -> None:
    """`char` along a line, sampled as the original samples a stick (end
    points included); every other pair of samples when dashed."""
    dx, dy = x2 - x1, y2 - y1
    d = math.hypot(dx, dy)
    if not math.isfinite(d):
        return
    segments = max(1, int(d))
    for i in range(segments + 1):
        if dashed and (i // DASH) % 2:
            continue
        x = round(x1 + dx * i / segments)
        y = round(y1 + dy * i / segments)
        if 0 <= x < W and 0 <= y < H:
            grid[y * W + x] = char


def _obstacle_lines(world, inset_x: float = 0.0, inset_y: float = 0.0) -> list[tuple[float, float, float, float, bool]]:
    """The world's circles (as polygons, `inset` in from their edge) and
    segments, as lines in world units."""
    lines = [(x1, y1, x2, y2, False) for x1, y1, x2, y2 in world.segments]
    for cx, cy, r in world.circles:
        rx, ry = r - inset_x, r - inset_y
        ring = [(cx + rx * math.cos(2 * math.pi * k / CIRCLE_SIDES), cy + ry * math.sin(2 * math.pi * k / CIRCLE_SIDES))
                for k in range(CIRCLE_SIDES + 1)]
        lines += [(x1, y1, x2, y2, False) for (x1, y1), (x2, y2) in zip(ring, ring[1:])]
    return lines


def _one_sided_lines(world) -> list[tuple[float, float, float, float, bool]]:
    """Ropes and struts as lines: a strut dashed; a slack rope sagging, down
    from its middle by as much as its spare length allows."""
    lines = []
    xs, ys = world.xs, world.ys
    for a, b, rest, kind in zip(world.stick_a, world.stick_b, world.rest, world.stick_kind):
        if kind == STRUT:
            lines.append((xs[a], ys[a], xs[b], ys[b], True))
        elif kind == ROPE:
            d = math.hypot(xs[b] - xs[a], ys[b] - ys[a])
            sag = math.sqrt(rest * rest - d * d) / 2 if d < rest else 0.0
            mx, my = (xs[a] + xs[b]) / 2, min((ys[a] + ys[b]) / 2 + sag, max(world.floor, ys[a], ys[b]))
            lines += [(xs[a], ys[a], mx, my, False), (mx, my, xs[b], ys[b], False)]
    return lines


def classic_frame(world) -> list[str]:
    """The original's picture: `world.height` strings of `world.width` characters.

    Spaces; `.` along every stick (samples i = 1 … int(d) − 1 at t = i / int(d),
    rounded half-to-even, drawn when in the view); then `X` at every point's
    truncated, clamped position, over the dots.
    """
    W = world.width
    grid = _classic_grid(world)
    return ["".join(grid[r:r + W]) for r in range(0, len(grid), W)]


def classic_rows(world, view: View | None = None, give_way: GiveWay = None) -> list[Row]:
    """`classic_frame` as runs: dots dark grey, `X` white (pinned lavender, held
    pink); on a larger canvas, the same picture at 1:1, centred."""
    W, H = world.width, world.height
    grid = _classic_grid(world, give_way)
    colours = [CLASSIC_DOT_COLOUR if ch == "." else OBSTACLE_COLOUR if ch == OBSTACLE_CHAR else None
               for ch in grid]
    point_colours = (CLASSIC_POINT_COLOUR, PINNED_COLOUR, HELD_COLOUR)
    for kind, x, y in _point_cells(world):
        colours[int(min(max(y, 0), H - 1)) * W + int(min(max(x, 0), W - 1))] = point_colours[kind]
    if view is None or (view.cols, view.rows) == (W, H):
        return _runs(grid, colours, W, H, give_way)
    return _runs(*_centred(grid, colours, W, H, view.cols, view.rows), view.cols, view.rows, give_way)


def _centred(grid: list[str], colours: list[str | None], W: int, H: int,
             cols: int, rows: int) -> tuple[list[str], list[str | None]]:
    """A W×H picture in the middle of a blank cols×rows one (cut if it is smaller)."""
    chars, tints = [" "] * (cols * rows), [None] * (cols * rows)
    left, top = (cols - W) // 2, (rows - H) // 2
    for y in range(max(0, -top), min(H, rows - top)):
        x0, x1 = max(0, -left), min(W, cols - left)
        target = (y + top) * cols + left
        chars[target + x0:target + x1] = grid[y * W + x0:y * W + x1]
        tints[target + x0:target + x1] = colours[y * W + x0:y * W + x1]
    return chars, tints


_FREE, _PINNED, _HELD = 0, 1, 2


def _point_cells(world) -> list[tuple[int, float, float]]:
    """(kind, x, y) of every point with finite-or-infinite (not NaN) coordinates,
    in drawing order: free points, then pinned ones, then the held one on top."""
    xs, ys = world.xs, world.ys
    held = world.held
    free, pinned = [], []
    for i, (x, y, p) in enumerate(zip(xs, ys, world.pinned_flags())):
        if x != x or y != y or i == held:
            continue
        if p:
            pinned.append((_PINNED, x, y))
        else:
            free.append((_FREE, x, y))
    free += pinned
    if held is not None and 0 <= held < len(xs) and xs[held] == xs[held] and ys[held] == ys[held]:
        free.append((_HELD, xs[held], ys[held]))
    return free


# -- braille ----------------------------------------------------------------------

# Bit of the dot in column c (0, 1) and row r (0..3) of a cell, indexed r * 2 + c.
_DOT_BIT = (0x01, 0x08, 0x02, 0x10, 0x04, 0x20, 0x40, 0x80)
_BRAILLE = (" ",) + tuple(chr(0x2800 + b) for b in range(1, 256))
_BLOB_TOP = 0x01 | 0x08 | 0x02 | 0x10      # ⠛: rows 0-1, both columns
_BLOB_BOTTOM = 0x04 | 0x20 | 0x40 | 0x80   # ⣤: rows 2-3, both columns
_FULL = 0xFF                               # ⣿
BLOB_SPACING = 2.5  # cells between points needed for free points to be drawn as blobs
# Lines are stepped in fixed point: dot coordinate * 2**_FIX as an int.
_FIX = 20
_ONE = 1 << _FIX


@lru_cache(maxsize=16)
def _dot_tables(cols: int, rows: int, x_lo: int, x_hi: int, y_lo: int,
                y_hi: int) -> tuple[list[int], list[int], list[int]]:
    """Where each dot of a cols×rows canvas goes, the dots padded by one all
    round: dot (ix, iy) is entry k = row_start[iy + 1] + ix + 1 of `cell` (its
    cell's index) and `bit` (its bit in that cell). One table lookup a dot
    rather than four is most of what a line's dot costs.

    Dots outside the picture (x_lo <= x < x_hi, y_lo <= y < y_hi), including
    the padding (dot -1 and dot 2·cols or 4·rows), send a sample that the clip
    or float rounding left just off the picture to a spare cell, index
    cols * rows.
    """
    spare = cols * rows
    stride = 2 * cols + 2
    cell, bit = [], []
    for iy in range(-1, 4 * rows + 1):
        for ix in range(-1, 2 * cols + 1):
            inside = y_lo <= iy < y_hi and x_lo <= ix < x_hi
            cell.append((iy >> 2) * cols + (ix >> 1) if inside else spare)
            bit.append(_DOT_BIT[((iy & 3) << 1) | (ix & 1)] if inside else 0)
    return [iy * stride for iy in range(4 * rows + 2)], cell, bit


def _braille_grid(world, strain: bool, view: View, give_way: GiveWay) -> tuple[list[str], list[str | None]]:
    G = view.cols
    n = G * view.rows
    kx, ky = 2.0 * view.scale, 4.0 * view.scale     # dots per world unit
    ox, oy = 2.0 * view.left, 4.0 * view.top        # the picture's corner, in dots
    x_lo, y_lo = int(ox), int(oy)
    x_hi = min(math.ceil(ox + kx * world.width), 2 * G)
    y_hi = min(math.ceil(oy + ky * world.height), 4 * view.rows)
    xmin, ymin = float(x_lo), float(y_lo)
    xmax, ymax = ox + kx * world.width, oy + ky * world.height
    bits = [0] * (n + 1)        # cell n is the spare (see _dot_tables)
    level = [-1] * (n + 1)
    row_start, cell, bit = _dot_tables(G, view.rows, x_lo, x_hi, y_lo, y_hi)
    xs, ys = world.xs, world.ys
    # Every point in dots, once, rather than both ends of each of its sticks.
    dot_xs = [x * kx + ox for x in xs]
    dot_ys = [y * ky + oy for y in ys]
    inside = [xmin <= x < xmax and ymin <= y < ymax for x, y in zip(dot_xs, dot_ys)]
    sqrt, isfinite, ceil = math.sqrt, math.isfinite, math.ceil
    fix, one = _FIX, float(_ONE)
    if strain:
        rests = world.rest
        to_level = (STRAIN_LEVELS - 1) / strain_scale(world)
        top = STRAIN_LEVELS - 1
    lv = 0
    kinds = world.stick_kind if any(world.stick_kind) else None
    sticks = _giving_way(enumerate(zip(world.stick_a, world.stick_b)), give_way, GIVE_WAY_STICKS)
    for k, (a, b) in sticks:
        if kinds is not None and kinds[k]:
            continue        # ropes and struts: drawn below
        x0 = dot_xs[a]
        y0 = dot_ys[a]
        ddx = dot_xs[b] - x0
        ddy = dot_ys[b] - y0
        if strain:
            r = rests[k]
            ex = xs[b] - xs[a]
            ey = ys[b] - ys[a]
            s = abs(sqrt(ex * ex + ey * ey) - r) / r if r > 0.0 else 0.0
            s = s * to_level + 0.5
            lv = top if s >= top else (int(s) if s > 0.0 else 0)     # NaN -> 0
        if not (inside[a] and inside[b]):
            x1 = dot_xs[b]
            y1 = dot_ys[b]
            if not (isfinite(x0) and isfinite(y0) and isfinite(x1) and isfinite(y1)):
                continue
            span = _clip(x0, y0, ddx, ddy, xmin, xmax, ymin, ymax)
            if span is None:
                continue
            t0, t1 = span
            x0, y0, x1, y1 = x0 + ddx * t0, y0 + ddy * t0, x0 + ddx * t1, y0 + ddy * t1
            ddx = x1 - x0
            ddy = y1 - y0
        # DDA: at most one dot per step along the major axis, so the dots of
        # a line always touch (8-connected), end points included. Fixed point
        # (offset by one dot for the padded tables) spares two int() calls a dot.
        # Steps truncate toward zero, so rounding never carries a sample past
        # the far end: an end exactly on a dot boundary (the cloth's pinned
        # top edge at y = 1, dot 4) stays on its own side of it.
        span = abs(ddx) if abs(ddx) > abs(ddy) else abs(ddy)
        steps = ceil(span) or 1
        sx = int(ddx * one / steps)
        sy = int(ddy * one / steps)
        x = int((x0 + 1.0) * one)
        y = int((y0 + 1.0) * one)
        if strain:
            for _ in range(steps + 1):
                d = row_start[y >> fix] + (x >> fix)
                c = cell[d]
                bits[c] |= bit[d]
                if lv > level[c]:
                    level[c] = lv
                x += sx
                y += sy
        else:
            for _ in range(steps + 1):
                d = row_start[y >> fix] + (x >> fix)
                bits[cell[d]] |= bit[d]
                x += sx
                y += sy
    del bits[n], level[n]
    if strain:
        palette = STRAIN_PALETTE
        colours = [palette[v] if v >= 0 else None for v in level]
    else:
        colours = [STICK_COLOUR if v else None for v in bits]
    if view.box:
        _draw_box(world, view, bits, colours)
    # A dot covers [i, i + 1): a ring through a circle's extreme edges would
    # light one dot past its right and bottom ends (a lopsided ball). Half a
    # dot in, it lights the dots that cover the circle, alike on every side.
    obstacles = _obstacle_lines(world, 0.5 / kx, 0.5 / ky)
    for lines, colour in ((obstacles, OBSTACLE_COLOUR), (_one_sided_lines(world), STICK_COLOUR)):
        for x1, y1, x2, y2, dashed in lines:
            _dot_line(bits, colours, colour, G, x1 * kx + ox, y1 * ky + oy, x2 * kx + ox, y2 * ky + oy,
                      dashed, (x_lo, x_hi, y_lo, y_hi))
    dmax_x, dmax_y = x_hi - 1, y_hi - 1
    # A blob wider than the gaps between points would smother the sticks
    # (rope, cloth): there a free point is its own dot in a brighter cell.
    blobs = min(world.rest, default=BLOB_SPACING) * view.scale >= BLOB_SPACING
    above: list[tuple[float, int]] = []
    for kind, x, y in _point_cells(world):
        ix = int(min(max(x * kx + ox, xmin), dmax_x))
        if y < 0.0:
            above.append((y, ix >> 1))
            continue
        iy = int(min(max(y * ky + oy, ymin), dmax_y))
        c = (iy >> 2) * G + (ix >> 1)
        if kind == _FREE:
            if blobs:
                bits[c] |= _BLOB_TOP if (iy & 3) < 2 else _BLOB_BOTTOM
            else:
                bits[c] |= _DOT_BIT[((iy & 3) << 1) | (ix & 1)]
            # In the strain style a free point keeps its sticks' tint: white
            # points would hide the very strain the style is there to show.
            if not strain or colours[c] is None:
                colours[c] = POINT_COLOUR
        else:
            bits[c] = _FULL
            colours[c] = PINNED_COLOUR if kind == _PINNED else HELD_COLOUR
    braille = _BRAILLE
    chars = [braille[v] for v in bits]
    if above:
        _draw_arrows(above, (y_lo >> 2) * G, G, chars, colours)
    return chars, colours


def _dot_line(bits: list[int], colours: list[str | None], colour: str, G: int,
              x0: float, y0: float, x1: float, y1: float, dashed: bool,
              limits: tuple[int, int, int, int]) -> None:
    """A line between two dot positions, one dot a step, within the picture's
    dots; cells no stick has tinted take `colour`. Few lines take this path
    (obstacles, ropes, struts), so it is plain rather than fast."""
    x_lo, x_hi, y_lo, y_hi = limits
    if not all(math.isfinite(v) for v in (x0, y0, x1, y1)):
        return
    steps = max(1, math.ceil(max(abs(x1 - x0), abs(y1 - y0))))
    if steps > 4 * (x_hi - x_lo + y_hi - y_lo):
        return      # flung far off the picture
    for i in range(steps + 1):
        if dashed and (i // DASH) % 2:
            continue
        ix = int(x0 + (x1 - x0) * i / steps)
        iy = int(y0 + (y1 - y0) * i / steps)
        if x_lo <= ix < x_hi and y_lo <= iy < y_hi:
            c = (iy >> 2) * G + (ix >> 1)
            bits[c] |= _DOT_BIT[((iy & 3) << 1) | (ix & 1)]
            if colours[c] is None:
                colours[c] = colour


def _draw_box(world, view: View, bits: list[int], colours: list[str | None]) -> None:
    """The floor and the walls the points bounce off, one faint dot line each,
    just outside the space the points can reach."""
    for c, mask in _box_cells(view, world.floor, world.right):
        bits[c] |= mask
        if colours[c] is None:
            colours[c] = BOX_COLOUR


@lru_cache(maxsize=16)
def _box_cells(view: View, floor_y: float, right_x: float) -> tuple[tuple[int, int], ...]:
    G, R = view.cols, view.rows
    kx, ky = 2.0 * view.scale, 4.0 * view.scale
    ox, oy = 2.0 * view.left, 4.0 * view.top
    top = int(oy)
    floor = min(int(floor_y * ky + oy) + 1, 4 * R - 1)
    left = max(int(ox) - 1, 0)
    right = min(int(right_x * kx + ox) + 1, 2 * G - 1)
    dots = [(left, y) for y in range(top, floor + 1)] + [(right, y) for y in range(top, floor + 1)]
    dots += [(x, floor) for x in range(left + 1, right)]
    cells: dict[int, int] = {}
    for x, y in dots:
        c = (y >> 2) * G + (x >> 1)
        cells[c] = cells.get(c, 0) | _DOT_BIT[((y & 3) << 1) | (x & 1)]
    return tuple(cells.items())


def _draw_arrows(above: list[tuple[float, int]], row_start: int, G: int,
                 chars: list[str], colours: list[str | None]) -> None:
    """Points above the view: an arrow on its top row in each column they are
    in, and the height of the highest, in cells above the view, beside its
    arrow, whole, over the arrows of the columns it covers: written round
    them, a heap kicked up read `↑↑3↑0↑`, two numbers or none."""
    for _, column in above:
        chars[row_start + column] = ARROW
        colours[row_start + column] = POINT_COLOUR
    y, column = min(above)
    label = str(math.ceil(-y)) if math.isfinite(y) else "∞"
    start = column + 1 if column + 1 + len(label) <= G else column - len(label)
    for offset, digit in enumerate(label):
        c = row_start + start + offset
        chars[c] = digit
        colours[c] = POINT_COLOUR


def braille_rows(world, view: View | None = None, give_way: GiveWay = None) -> list[Row]:
    """Sticks as braille lines in one grey, points as blobs (pinned/held: full cells)."""
    view = view or View.one_to_one(world)
    chars, colours = _braille_grid(world, False, view, give_way)
    return _runs(chars, colours, view.cols, view.rows, give_way)


def strain_rows(world, view: View | None = None, give_way: GiveWay = None) -> list[Row]:
    """The braille picture, each cell tinted by its most strained stick."""
    view = view or View.one_to_one(world)
    chars, colours = _braille_grid(world, True, view, give_way)
    return _runs(chars, colours, view.cols, view.rows, give_way)


# -- runs and segments ------------------------------------------------------------


def _runs(chars: list[str], colours: list[str | None], W: int, H: int, give_way: GiveWay = None) -> list[Row]:
    rows: list[Row] = []
    join = "".join
    for base in _giving_way(range(0, W * H, W), give_way, GIVE_WAY_ROWS):
        end = base + W
        row: Row = []
        start = base
        current = colours[base]
        for c in range(base + 1, end):
            colour = colours[c]
            if colour != current:
                row.append((join(chars[start:c]), current))
                start = c
                current = colour
        row.append((join(chars[start:end]), current))
        rows.append(row)
    return rows


# In the order `v` cycles through them; the first is the app's default.
_RENDERERS = {"braille": braille_rows, "classic": classic_rows, "strain": strain_rows}
STYLES: tuple[str, ...] = tuple(_RENDERERS)


def render_rows(world, style: str = "braille", view: View | None = None, give_way: GiveWay = None) -> list[Row]:
    """Rows of (text, colour) runs in the named style (one of STYLES): the
    view's rows of its cols cells, by default the world's own size at 1:1.
    `give_way` is called every few milliseconds of the work (see GIVE_WAY_STICKS)."""
    try:
        renderer = _RENDERERS[style]
    except (KeyError, TypeError):
        raise ValueError(f"unknown render style {style!r}; expected one of: {', '.join(STYLES)}") from None
    return renderer(world, view, give_way)


def row_text(row: Row) -> str:
    """The characters of a row, without colours."""
    return "".join(text for text, _ in row)


@lru_cache(maxsize=256)
def _style(colour: str | None) -> Style:
    if colour is None:
        return Style.null()
    bold = colour in (CLASSIC_POINT_COLOUR, POINT_COLOUR, PINNED_COLOUR, HELD_COLOUR)
    return Style(color=colour, bold=bold or None)


@lru_cache(maxsize=8192)
def _segment(text: str, colour: str | None, base: Style | None) -> Segment:
    style = _style(colour)
    return Segment(text, style if base is None else base + style)


def row_segments(row: Row, base: Style | None = None) -> list[Segment]:
    """A row as Rich segments (points bold) over `base` (the widget's own
    style), ready for `textual.strip.Strip(segments, width)`. A big cloth's
    row is hundreds of runs, most of them seen before (a braille cell in a
    colour), so each run's segment, style and all, is made once."""
    segment = _segment
    return [segment(text, colour, base) for text, colour in row]
