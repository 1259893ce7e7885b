"""app.render: the classic picture exactly as the original draws it, the braille
and strain pictures, and the (text, colour) run model the canvas draws from."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rich.cells import cell_len

from app import render
from app.render import (
    ARROW, BOX_COLOUR, View, CLASSIC_DOT_COLOUR, CLASSIC_POINT_COLOUR, HELD_COLOUR, PINNED_COLOUR, POINT_COLOUR,
    STICK_COLOUR, STRAIN_PALETTE, STYLES, classic_frame, render_rows, row_segments, row_text,
    strain_colour,
)
from app.session import Session
from physics import SCENES, Params, World

# -- an independent transcription of the original's Draw() ------------------------


def original_draw(world) -> list[str]:
    """Straight from shared/reference/original.md, no shortcuts."""
    width, height = world.width, world.height
    screen = [[" " for _ in range(width)] for _ in range(height)]
    points = world.positions()
    for a, b in world.sticks():
        p1x, p1y = points[a]
        p2x, p2y = points[b]
        dx = p2x - p1x
        dy = p2y - p1y
        d = math.sqrt(dx * dx + dy * dy)
        segments = int(d)
        for i in range(1, segments):
            t = i / segments
            x = round(p1x + dx * t)
            y = round(p1y + dy * t)
            if 0 <= x < width and 0 <= y < height:
                screen[y][x] = "."

    def clamp(value, low, high):        # C#'s Math.Clamp
        return low if value < low else high if value > high else value

    for px, py in points:
        screen[int(clamp(py, 0, height - 1))][int(clamp(px, 0, width - 1))] = "X"
    return ["".join(row) for row in screen]


def bare(world, style: str):
    """The picture at 1:1 without the floor and walls: the sticks and points alone."""
    return render_rows(world, style, View.one_to_one(world, box=False))


def braille(bits: int) -> str:
    return chr(0x2800 + bits)


def cell_colours(rows) -> list[list[str | None]]:
    """Per-cell colours of a run model."""
    return [[colour for text, colour in row for _ in text] for row in rows]


def cell_chars(rows) -> list[str]:
    return [row_text(row) for row in rows]


def two_point_world(p, q, width=40, height=20, params=None, pinned=(False, False)) -> World:
    world = World(width, height, params)
    a = world.add_point(*p, pinned=pinned[0])
    b = world.add_point(*q, pinned=pinned[1])
    world.add_stick(a, b)
    return world


# -- classic: exact pictures -------------------------------------------------------


def test_tiny_world_is_the_known_picture():
    world = two_point_world((1, 1), (5, 1))
    frame = classic_frame(world)
    assert len(frame) == 20
    assert all(len(line) == 40 for line in frame)
    assert frame[1] == " X...X" + " " * 34
    assert all(line == " " * 40 for k, line in enumerate(frame) if k != 1)


def test_dots_round_half_to_even():
    # d = 4: samples at x = 1.5, 2.5, 3.5 round to 2, 2, 4 (half-up would give 2, 3, 4).
    world = two_point_world((0.5, 0), (4.5, 0))
    assert classic_frame(world)[0] == "X . X" + " " * 35


def test_short_sticks_draw_no_dots_and_points_truncate():
    world = two_point_world((3.9, 2.99), (5.2, 2.2))     # d < 2: no interior sample
    frame = classic_frame(world)
    assert frame[2] == "   X X" + " " * 34
    assert "." not in "".join(frame)


def test_points_are_drawn_over_dots():
    world = World()
    a = world.add_point(2, 4)
    b = world.add_point(12, 4)
    c = world.add_point(7, 4)           # on the stick a-b
    world.add_stick(a, b)
    world.add_stick(c, b)
    assert classic_frame(world)[4] == "  X....X....X" + " " * 27


def test_off_screen_points_are_clamped_to_the_edge():
    world = World()
    world.add_point(-5, -3)
    world.add_point(100, 50)
    world.add_point(20, -40)
    world.add_point(-0.5, 19.99)
    frame = classic_frame(world)
    assert frame[0][0] == "X"
    assert frame[19][39] == "X"
    assert frame[0][20] == "X"
    assert frame[19][0] == "X"
    assert sum(line.count("X") for line in frame) == 4
    assert frame == original_draw(world)


def test_a_stick_crossing_the_view_from_far_away():
    world = two_point_world((-200, 10.2), (300, 9.8))
    frame = classic_frame(world)
    assert frame == original_draw(world)
    assert frame[10] == "X" + "." * 39
    assert frame[9] == " " * 39 + "X"           # (300, 9.8) clamps to column 39, row 9


# The original's picture has only sticks and points: not obstacles (drawn #)
# nor ropes and struts (sagging, dashed), which tests/test_shapes.py checks.
ORIGINAL_KINDS = sorted(name for name in SCENES if name not in ("drape", "ramp", "ragdoll"))


@pytest.mark.parametrize("name", ORIGINAL_KINDS)
@pytest.mark.parametrize("size", [(40, 20), (60, 30)])
def test_classic_frame_matches_the_original_over_many_kicked_frames(name, size):
    width, height = size
    world = SCENES[name](width=width, height=height)
    checked = 0
    for frame in range(160):
        if frame % 12 == 0:
            world.kick(1 if frame % 24 == 0 else -1)
        if frame % 40 == 20:
            world.kick(-1, vertical=True)
        world.step()
        assert classic_frame(world) == original_draw(world), f"{name} frame {frame}"
        checked += 1
    assert checked == 160


def test_classic_frame_matches_when_the_square_is_flung_far_out_of_view():
    world = SCENES["square"](params=Params(kick=20.0))
    highest = 0.0
    for frame in range(200):
        if frame % 3 == 0:
            world.kick(-1, vertical=True)
        if frame % 7 == 0:
            world.kick(1 if frame % 14 else -1)
        world.step()
        highest = min(highest, min(world.ys))
        assert classic_frame(world) == original_draw(world), f"frame {frame}"
    assert highest < -40          # the clipped path really was exercised


coordinate = st.one_of(
    st.floats(-5, 45, allow_nan=False),
    st.floats(-3000, 3000, allow_nan=False),
    st.integers(-50, 80).map(lambda v: v / 2),         # exact halves: rounding ties
)


@settings(max_examples=300, deadline=None)
@given(
    size=st.tuples(st.integers(3, 50), st.integers(3, 30)),
    points=st.lists(st.tuples(coordinate, coordinate), min_size=2, max_size=8),
    pairs=st.lists(st.tuples(st.integers(0, 7), st.integers(0, 7)), max_size=12),
)
def test_classic_frame_matches_the_original_on_arbitrary_worlds(size, points, pairs):
    world = World(*size)
    for x, y in points:
        world.add_point(x, y)
    for a, b in pairs:
        a %= len(points)
        b %= len(points)
        if a != b:
            world.add_stick(a, b)
    assert classic_frame(world) == original_draw(world)
    assert cell_chars(render_rows(world, "classic")) == original_draw(world)


def test_classic_runs_colour_dots_grey_and_points_bright():
    world = two_point_world((1, 1), (5, 1))
    rows = render_rows(world, "classic")
    assert rows[1] == [(" ", None), ("X", CLASSIC_POINT_COLOUR), ("...", CLASSIC_DOT_COLOUR),
                       ("X", CLASSIC_POINT_COLOUR), (" " * 34, None)]
    assert rows[0] == [(" " * 40, None)]


def test_classic_marks_pinned_and_held_points_by_colour_only():
    world = SCENES["rope"]()
    world.step()
    world.grab(5)
    world.step()
    rows = render_rows(world, "classic")
    assert cell_chars(rows) == classic_frame(world)
    colours = cell_colours(rows)
    cell = lambda i: (int(min(max(world.ys[i], 0), 19)), int(min(max(world.xs[i], 0), 39)))
    r, c = cell(0)
    assert colours[r][c] == PINNED_COLOUR
    r, c = cell(5)
    assert colours[r][c] == HELD_COLOUR
    r, c = cell(9)
    assert colours[r][c] == CLASSIC_POINT_COLOUR


# -- braille ------------------------------------------------------------------------


def test_braille_horizontal_stick_on_the_top_dot_row():
    # Dots x = 2..10 on dot row 4 (row 0 of cell row 1): both columns 0x01|0x08
    # except the last cell (dot 10 alone, left column); points are top blobs.
    world = two_point_world((1, 1), (5, 1))
    rows = bare(world, "braille")
    line = braille(0x01 | 0x08)
    blob = braille(0x1B)
    assert row_text(rows[1]) == " " + blob + line * 3 + blob + " " * 34
    assert rows[1] == [(" ", None), (blob, POINT_COLOUR), (line * 3, STICK_COLOUR),
                       (blob, POINT_COLOUR), (" " * 34, None)]
    assert all(row_text(row) == " " * 40 for k, row in enumerate(rows) if k != 1)


def test_braille_horizontal_stick_mid_cell_uses_the_third_dot_row():
    world = two_point_world((1, 1.5), (5, 1.5))      # dot row 6: row 2 of the cell
    text = row_text(bare(world, "braille")[1])
    assert text == " " + braille(0xE4) + braille(0x04 | 0x20) * 3 + braille(0xE4) + " " * 34


def test_braille_vertical_stick():
    world = two_point_world((1, 1), (1, 3))          # dot column 2, dot rows 4..12
    column = [row_text(row)[1] for row in bare(world, "braille")]
    left = 0x01 | 0x02 | 0x04 | 0x40
    # Points 2 cells apart are closer than BLOB_SPACING: each is its own dot.
    assert column[1] == braille(left)
    assert column[2] == braille(left)
    assert column[3] == braille(0x01)
    assert column[0] == column[4] == " "


def test_braille_points_closer_than_blob_spacing_are_single_dots():
    from app.render import BLOB_SPACING

    near = two_point_world((1, 1), (1 + BLOB_SPACING - 0.5, 1))
    far = two_point_world((1, 1), (1 + BLOB_SPACING, 1))
    assert row_text(bare(near, "braille")[1])[1] == braille(0x01 | 0x08)
    assert row_text(bare(far, "braille")[1])[1] == braille(0x1B)


def lit_dots(rows) -> set[tuple[int, int]]:
    """The (column, row) of every braille dot that is lit."""
    dots = set()
    for cy, text in enumerate(cell_chars(rows)):
        for cx, ch in enumerate(text):
            if ch != " ":
                bits = ord(ch) - 0x2800
                for k, bit in enumerate((0x01, 0x08, 0x02, 0x10, 0x04, 0x20, 0x40, 0x80)):
                    if bits & bit:
                        dots.add((cx * 2 + k % 2, cy * 4 + k // 2))
    return dots


def test_braille_diagonal_stick_dots_touch():
    world = two_point_world((2.1, 2.1), (30.3, 17.7))
    dots = lit_dots(bare(world, "braille"))
    x0, y0, x1, y1 = 4, 8, 60, 70                  # floor of 2x, 4y of the ends
    assert (x0, y0) in dots and (x1, y1) in dots
    # Every dot row between the ends is lit, and no row jumps more than one dot column.
    rows_lit = {}
    for x, y in dots:
        rows_lit.setdefault(y, []).append(x)
    line_rows = [y for y in range(y0 + 2, y1 - 1)]      # away from the point blobs
    assert all(y in rows_lit for y in line_rows)
    for y in line_rows:
        assert min(rows_lit[y + 1]) - max(rows_lit[y]) <= 1


@pytest.mark.parametrize("style", ["braille", "strain"])
def test_nothing_is_drawn_above_the_cloths_pinned_top_edge(style):
    # Issue 8: rounding carried sticks ending on the top edge (y = 1, exactly
    # a dot boundary) one dot up, into row 0: stray ⢀ ⡀ dots.
    world = SCENES["cloth"]()
    for _ in range(120):
        world.step()
        assert row_text(bare(world, style)[0]).strip() == "", world.frame


coordinate = st.floats(min_value=0.0, max_value=37.9) | st.sampled_from([1.0, 2.0, 10.5, 12.25])


@settings(max_examples=300, deadline=None)
@given(coordinate, coordinate, coordinate, coordinate)
def test_a_stick_lights_only_dots_between_its_ends(x0, y0, x1, y1):
    y0, y1 = y0 / 2, y1 / 2
    world = two_point_world((x0, y0), (x1, y1))
    world.rest[0] = 1.0     # under BLOB_SPACING: each point is its own single dot
    dots = lit_dots(bare(world, "braille"))
    ends = [(math.floor(2 * x), math.floor(4 * y)) for x, y in ((x0, y0), (x1, y1))]
    for x, y in dots:
        assert min(e[0] for e in ends) <= x <= max(e[0] for e in ends)
        assert min(e[1] for e in ends) <= y <= max(e[1] for e in ends)


def test_pinned_and_held_points_fill_their_cell():
    world = World()
    a = world.add_point(3, 3, pinned=True)
    b = world.add_point(10.7, 3.2)
    c = world.add_point(20, 9.6)
    world.add_stick(a, b)
    world.add_stick(b, c)
    world.grab(c)
    for style in ("braille", "strain"):
        rows = bare(world, style)
        text, colours = cell_chars(rows), cell_colours(rows)
        assert text[3][3] == braille(0xFF) and colours[3][3] == PINNED_COLOUR
        assert text[9][20] == braille(0xFF) and colours[9][20] == HELD_COLOUR
        assert ord(text[3][10]) - 0x2800 & 0x1B == 0x1B     # the free point's blob
    # A free point is white in braille, but keeps its sticks' tint in strain.
    assert cell_colours(bare(world, "braille"))[3][10] == POINT_COLOUR
    assert cell_colours(bare(world, "strain"))[3][10] in STRAIN_PALETTE


def test_points_outside_the_view_do_not_crash_and_clamp():
    world = World()
    for x, y in ((-1000.0, 5000.0), (1e9, -1e9), (-0.001, -0.001), (45.0, 10.0), (20.0, 19.9999)):
        world.add_point(x, y)
    for a in range(5):
        world.add_stick(a, (a + 1) % 5)
    for style in STYLES:
        rows = bare(world, style)
        assert len(rows) == 20
        assert all(cell_len(row_text(row)) == 40 for row in rows)
    text = cell_chars(bare(world, "braille"))
    assert text[19][0] != " "       # (-1000, 5000) clamps to the bottom-left cell
    assert text[0][39] != " "       # (1e9, -1e9) to the top-right
    assert text[0][0] != " "
    assert text[10][39] != " "


def test_a_stick_entirely_off_screen_draws_nothing_but_its_ends_arrow():
    world = two_point_world((-30, -30), (-10, -50))
    rows = bare(world, "braille")
    lit = [(r, c) for r, text in enumerate(cell_chars(rows)) for c, ch in enumerate(text) if ch != " "]
    assert lit == [(0, 0), (0, 1), (0, 2)]
    assert cell_chars(rows)[0][:3] == ARROW + "50"
    assert cell_colours(rows)[0][0] == POINT_COLOUR


def test_a_stick_crossing_the_view_is_clipped_not_dropped():
    world = two_point_world((-500, 10), (500, 10))
    text = row_text(bare(world, "braille")[10])
    line = braille(0x01 | 0x08)
    assert text[1:39] == line * 38
    assert len(text) == 40


def test_non_finite_coordinates_are_skipped():
    world = World()
    world.add_point(5, 5)
    world.add_point(10, 5)
    world.add_point(15, 5)
    world.add_stick(0, 1)
    world.add_stick(1, 2)
    world.xs[2] = math.nan
    world.ys[1] = math.inf
    for style in STYLES:
        rows = bare(world, style)
        assert len(rows) == 20 and all(cell_len(row_text(row)) == 40 for row in rows)
    assert len(classic_frame(world)) == 20


# -- shape and run model -----------------------------------------------------------


@pytest.mark.parametrize("style", STYLES)
@pytest.mark.parametrize("size", [(40, 20), (60, 30), (3, 3), (97, 13)])
def test_every_style_returns_height_rows_of_width_cells(style, size):
    width, height = size
    for name in SCENES:
        world = SCENES[name](width=width, height=height) if min(size) > 3 else World(width, height)
        if world.point_count == 0:
            world.add_point(1, 1)
            world.add_point(2.5, 2.5)
            world.add_stick(0, 1)
        for frame in range(30):
            if frame % 10 == 0:
                world.kick(1)
            world.step()
        rows = bare(world, style)
        assert len(rows) == height
        for row in rows:
            assert sum(len(text) for text, _ in row) == width
            assert cell_len(row_text(row)) == width
            assert all(text for text, _ in row)                      # no empty runs
            assert all(p[1] != q[1] for p, q in zip(row, row[1:]))    # runs are maximal
            for text, colour in row:
                assert colour is None or (len(colour) == 7 and colour[0] == "#")
                if colour is None:
                    assert text.strip() == ""
        if min(size) == 3:
            break


def test_strain_draws_the_braille_picture():
    world = SCENES["cloth"]()
    for frame in range(40):
        if frame % 5 == 0:
            world.kick(1)
        world.step()
    assert cell_chars(bare(world, "strain")) == cell_chars(bare(world, "braille"))
    assert cell_colours(bare(world, "strain")) != cell_colours(bare(world, "braille"))


def test_styles_and_unknown_style():
    assert STYLES == ("braille", "classic", "strain")
    world = SCENES["square"]()
    with pytest.raises(ValueError) as error:
        render_rows(world, "ascii-art")
    message = str(error.value)
    assert "ascii-art" in message
    assert all(name in message for name in STYLES)
    with pytest.raises(ValueError):
        render_rows(world, None)
    assert render_rows(world) == render_rows(world, "braille")


def test_row_segments_carry_text_and_colour():
    world = two_point_world((1, 1), (5, 1))
    row = render_rows(world, "classic")[1]
    segments = row_segments(row)
    assert "".join(s.text for s in segments) == row_text(row)
    assert [s.style.color.name if s.style.color else None for s in segments] == [
        None, CLASSIC_POINT_COLOUR, CLASSIC_DOT_COLOUR, CLASSIC_POINT_COLOUR, None]
    assert segments[1].style.bold and not segments[2].style.bold


# -- strain colours ----------------------------------------------------------------


def rgb(colour: str) -> tuple[int, int, int]:
    return int(colour[1:3], 16), int(colour[3:5], 16), int(colour[5:7], 16)


def line_colours(world, row: int) -> set[str | None]:
    """Colours of the cells of `row` between the stick's two end cells."""
    colours = cell_colours(bare(world, "strain"))[row]
    ends = sorted(int(x) for x in world.xs[:2])
    return set(colours[ends[0] + 1:ends[1]])


def test_palette_runs_from_cool_to_red():
    r, g, b = rgb(STRAIN_PALETTE[0])
    assert b > r and b > 150                    # relaxed: blue
    r, g, b = rgb(STRAIN_PALETTE[-1])
    assert r > 200 and g < 80 and b < 80        # at the threshold: red
    assert strain_colour(-1.0) == STRAIN_PALETTE[0]
    assert strain_colour(0.0) == STRAIN_PALETTE[0]
    assert strain_colour(1.0) == strain_colour(7.0) == STRAIN_PALETTE[-1]
    assert strain_colour(math.nan) == STRAIN_PALETTE[0]
    assert len(set(STRAIN_PALETTE)) == len(STRAIN_PALETTE)


def test_an_unstrained_stick_is_the_relaxed_colour():
    world = two_point_world((5, 5), (15, 5), params=Params(tear=0.5))
    assert world.strains() == [0.0]
    assert line_colours(world, 5) == {STRAIN_PALETTE[0]}


def test_a_stick_near_its_tear_threshold_is_red():
    world = two_point_world((5, 5), (15, 5), params=Params(tear=0.5))
    world.xs[1] = 5 + 10 * 1.48                 # strain 0.48 of a 0.5 threshold
    assert world.strains()[0] == pytest.approx(0.48)
    (colour,) = line_colours(world, 5)
    assert colour == strain_colour(0.96)
    r, g, b = rgb(colour)
    assert r > 200 and g < 90 and b < 90


def test_half_the_threshold_is_neither_relaxed_nor_red():
    world = two_point_world((5, 5), (15, 5), params=Params(tear=0.5))
    world.xs[1] = 5 + 10 * 1.25
    (colour,) = line_colours(world, 5)
    assert colour == strain_colour(0.5)
    assert colour not in (STRAIN_PALETTE[0], STRAIN_PALETTE[-1])


def test_without_tearing_ten_percent_is_full_red():
    world = two_point_world((5, 5), (15, 5))
    assert world.params.tear == 0
    world.xs[1] = 5 + 10 * 1.10
    assert line_colours(world, 5) == {STRAIN_PALETTE[-1]}
    world.xs[1] = 5 + 10 * 0.95               # squashed 5 %: half way, same as stretched 5 %
    assert line_colours(world, 5) == {strain_colour(0.5)}


def test_a_cell_takes_the_colour_of_its_most_strained_stick():
    world = World(params=Params(tear=1.0))
    c = world.add_point(16, 2)
    d = world.add_point(16, 9)
    a = world.add_point(2, 5)
    b = world.add_point(30, 5)
    world.add_stick(c, d)                       # vertical, crossing the other at (16, 5)
    world.add_stick(a, b)                       # relaxed, horizontal, drawn last
    world.ys[d] = 2 + 7 * 1.9                   # strain 0.9 of 1.0
    colours = cell_colours(bare(world, "strain"))
    assert colours[5][10] == STRAIN_PALETTE[0]
    assert colours[5][16] == strain_colour(0.9)
    assert colours[7][16] == strain_colour(0.9)
    assert colours[5][16] != STRAIN_PALETTE[0]


def test_pinned_points_are_distinct_from_every_strain_colour():
    assert PINNED_COLOUR not in STRAIN_PALETTE
    assert HELD_COLOUR not in STRAIN_PALETTE
    assert POINT_COLOUR not in STRAIN_PALETTE
    assert len({PINNED_COLOUR, HELD_COLOUR, POINT_COLOUR, STICK_COLOUR}) == 4


def test_module_has_no_textual_dependency():
    source = open(render.__file__, encoding="utf-8").read()
    assert "textual" not in source.replace("textual.strip.Strip", "")


# -- the box and points above the view (issue 8) --------------------------------------


def test_the_floor_and_walls_are_faint_dot_lines_just_outside_where_points_reach():
    world = World(40, 20)
    rows = render_rows(world, "braille")
    floor, right = 4 * 18 + 1, 2 * 38 + 1            # a dot below the floor, right of the right wall
    expected = ({(0, y) for y in range(floor + 1)} | {(right, y) for y in range(floor + 1)}
                | {(x, floor) for x in range(right + 1)})
    assert lit_dots(rows) == expected
    assert {c for row in cell_colours(rows) for c in row} == {BOX_COLOUR, None}


def test_a_point_on_the_floor_is_drawn_over_the_box():
    world = World(40, 20)
    world.add_point(10.2, 18.0)
    colours = cell_colours(render_rows(world, "braille"))
    assert colours[18][10] == POINT_COLOUR


@pytest.mark.parametrize("style", ["braille", "strain"])
def test_a_point_above_the_view_is_an_arrow_with_its_height(style):
    world = two_point_world((10.2, -7.3), (12.7, -30.2))
    world.add_point(30.0, 5.0)
    top = row_text(render_rows(world, style)[0])
    assert top[10] == ARROW and top[12] == ARROW
    assert top[13:15] == "31"                      # the highest: 30.2 cells above the view
    assert top.count(ARROW) == 2
    # Not stuck on row 0 as blobs any more: only the arrows and the label there.
    assert set(top) - {" ", ARROW, "3", "1"} <= {braille(0x01 | 0x02 | 0x04 | 0x40), braille(0x08 | 0x10 | 0x20 | 0x80)}


def test_the_height_label_is_whole_beside_its_arrow_among_the_arrows_of_a_heap_above():
    world = World(40, 20)
    for column in range(8, 16):
        world.add_point(column + 0.5, -3.0)
    world.add_point(10.5, -30.2)                    # the highest, in column 10
    top = row_text(render_rows(world, "braille")[0])
    assert top[8:16] == ARROW * 3 + "31" + ARROW * 3


def test_a_point_infinitely_far_up_is_labelled_without_a_crash():
    world = World(40, 20)
    world.add_point(5.0, -math.inf)
    assert row_text(bare(world, "braille")[0])[5:7] == ARROW + "∞"


def test_the_height_label_stays_on_the_canvas_at_the_right_edge():
    world = World(40, 20)
    world.add_point(39.5, -120.0)
    top = row_text(render_rows(world, "braille", View.one_to_one(world, box=False))[0])
    assert top.rstrip().endswith("120" + ARROW) and len(top) == 40


# -- zoom to fit (issue 8) ---------------------------------------------------------------


def test_fit_scales_uniformly_and_centres():
    view = View.of((40, 20), (60, 26), "braille", fit=True)
    assert view.scale == pytest.approx(1.3)
    assert (view.left, view.top) == (4.0, 0.0)
    view = View.of((40, 20), (100, 30), "strain", fit=True)
    assert view.scale == 1.5 and (view.left, view.top) == (20.0, 0.0)
    view = View.of((40, 20), (80, 46), "braille", fit=True)
    assert view.scale == 2.0 and (view.left, view.top) == (0.0, 3.0)


def test_one_to_one_and_classic_are_centred_at_scale_one():
    for style, fit in (("braille", False), ("classic", True), ("classic", False)):
        view = View.of((40, 20), (61, 27), style, fit)
        assert (view.scale, view.left, view.top) == (1.0, 10.0, 3.0)


def test_a_view_maps_cells_back_to_world_positions():
    view = View.of((40, 20), (80, 40), "braille", fit=True)
    assert view.world_position(0, 0) == (0.25, 0.25)
    assert view.world_position(79, 39) == (39.75, 19.75)
    assert View(40, 20).world_position(3, 4) == (3.5, 4.5)


def test_the_zoomed_picture_has_the_same_points_scaled():
    world = SCENES["cloth"]()
    for _ in range(40):
        world.step()
    for scale, canvas in ((1.0, (40, 20)), (2.0, (80, 40)), (1.5, (60, 30)), (1.3, (60, 26))):
        view = View.of((40, 20), canvas, "braille", fit=True)
        assert view.scale == pytest.approx(scale)
        rows = render_rows(world, "braille", view)
        assert len(rows) == canvas[1] and all(len(row_text(r)) == canvas[0] for r in rows)
        colours = cell_colours(rows)
        for x, y, pinned in zip(world.xs, world.ys, world.pinned_flags()):
            col = int((x * 2 * view.scale + 2 * view.left)) >> 1
            row = int((y * 4 * view.scale + 4 * view.top)) >> 2
            assert colours[row][col] == (PINNED_COLOUR if pinned else POINT_COLOUR), (scale, x, y)


@pytest.mark.parametrize("scale", [1.0, 1.3, 2.0, 3.0])
def test_zoomed_lines_stay_one_dot_thick(scale):
    world = two_point_world((3.0, 5.1), (33.0, 5.1))
    world.rest[0] = 0.5                                  # single-dot points, even at scale 3
    cols, rows = int(40 * scale), int(20 * scale)
    view = View(cols, rows, scale, box=False)
    dots = lit_dots(render_rows(world, "braille", view))
    assert len({y for _, y in dots}) == 1                # one dot row
    xs = sorted(x for x, _ in dots)
    assert xs == list(range(xs[0], xs[-1] + 1))          # unbroken
    assert xs[0] == int(3.0 * 2 * scale) and xs[-1] == int(33.0 * 2 * scale)


def test_classic_on_a_larger_canvas_is_the_original_picture_centred():
    world = SCENES["square"]()
    for _ in range(10):
        world.step()
    view = View.of((40, 20), (60, 26), "classic", fit=True)
    text = cell_chars(render_rows(world, "classic", view))
    assert len(text) == 26 and all(len(line) == 60 for line in text)
    assert [line[10:50] for line in text[3:23]] == classic_frame(world)
    assert "".join(text[:3] + text[23:]).strip() == ""
    assert all((line[:10] + line[50:]).strip() == "" for line in text)


@pytest.mark.parametrize("style", STYLES)
def test_a_big_picture_gives_way_every_so_many_sticks_and_rows_and_is_the_same_picture(style):
    world = Session("cloth", {}, (160, 60)).world  # 4001 sticks, 60 rows
    view = render.View.of((160, 60), (160, 60), style, True)
    calls = []
    rows = render_rows(world, style, view, give_way=lambda: calls.append(1))
    assert rows == render_rows(world, style, view)
    sticks = math.ceil(len(world.stick_a) / render.GIVE_WAY_STICKS)
    assert len(calls) == sticks + math.ceil(60 / render.GIVE_WAY_ROWS)


def lit_dots(rows) -> set[tuple[int, int]]:
    """Every dot a braille picture lights, as (x, y) in dots."""
    dots = set()
    for row_y, row in enumerate(rows):
        for col, ch in enumerate(row_text(row)):
            bits = ord(ch) - 0x2800 if ch != " " else 0
            for i, bit in enumerate((0x01, 0x08, 0x02, 0x10, 0x04, 0x20, 0x40, 0x80)):
                if bits & bit:
                    dots.add((2 * col + (i & 1), 4 * row_y + (i >> 1)))
    return dots


@pytest.mark.parametrize("circle", [(19, 13, 4), (10, 8, 2.5), (20.25, 9.75, 3)])
def test_a_circle_lights_the_dots_it_covers_alike_on_every_side(circle):
    cx, cy, r = circle
    world = World(40, 20)
    world.add_circle(cx, cy, r)
    dots = lit_dots(bare(world, "braille"))
    xs = [x for x, _ in dots]
    ys = [y for _, y in dots]
    # Dot x covers [x, x + 1): the ring lights, at each extreme, the dot whose
    # centre lies within the circle, not the next one its edge just touches.
    assert min(xs) == math.floor(2 * (cx - r) + 0.5) and max(xs) == math.floor(2 * (cx + r) - 0.5)
    assert min(ys) == math.floor(4 * (cy - r) + 0.5) and max(ys) == math.floor(4 * (cy + r) - 0.5)
    if 2 * cx == int(2 * cx) and 4 * cy == int(4 * cy):    # centred on a dot corner: a mirror image
        mx, my = int(2 * cx), int(4 * cy)
        assert dots == {(2 * mx - 1 - x, y) for x, y in dots}
        assert dots == {(x, 2 * my - 1 - y) for x, y in dots}
