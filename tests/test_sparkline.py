"""The readout's sparkline (app/widgets/sparkline.py): Textual's picture,
drawn once per picture and repainted only when the picture changes, or
scaled from zero."""

from __future__ import annotations

from textual.app import App, ComposeResult
from textual.widgets import Sparkline as TextualSparkline

from app.widgets.sparkline import Sparkline

CSS = """
Sparkline { width: 24; }
Sparkline > .sparkline--max-color { color: red; }
Sparkline > .sparkline--min-color { color: green; }
"""


class Sparklines(App):
    CSS = CSS

    def compose(self) -> ComposeResult:
        yield Sparkline([], id="ours")
        yield TextualSparkline([], id="textual")
        yield Sparkline([], zero_based=True, id="zero")


def picture(widget) -> list[tuple[str, object]]:
    """Each cell's character and colour as the widget paints its one row."""
    return [(char, segment.style.color if segment.style else None)
            for segment in widget.render_line(0) for char in segment.text]


async def test_it_draws_what_textuals_sparkline_draws():
    app = Sparklines()
    async with app.run_test(size=(40, 4)) as pilot:
        ours, textual = app.query_one("#ours", Sparkline), app.query_one("#textual", TextualSparkline)
        for data in ([], [5.0], [1.0, 2.0, 3.0, 2.5], [float(i % 7) for i in range(48)], [3.0, 3.0, 3.0]):
            ours.data = textual.data = data
            await pilot.pause()
            assert picture(ours) == picture(textual), data
            assert len(picture(ours)) == 24


async def test_the_same_picture_is_not_repainted_and_its_strip_is_reused(monkeypatch):
    app = Sparklines()
    async with app.run_test(size=(40, 4)) as pilot:
        ours = app.query_one("#ours", Sparkline)
        ours.data = [1.0, 2.0, 3.0, 2.0]
        await pilot.pause()
        strip, before = ours.render_line(0), picture(ours)
        refreshed = []
        monkeypatch.setattr(ours, "refresh", lambda *args, **kwargs: refreshed.append(kwargs))
        # Stretched to full height, ten times the data is the same picture.
        ours.data = [10.0, 20.0, 30.0, 20.0]
        ours.data = [10.0, 20.0, 30.0, 20.0]
        assert refreshed == []
        assert ours.render_line(0) is strip
        ours.data = [3.0, 2.0, 1.0, 2.0]
        assert refreshed == [{}]  # a repaint, no layout
        assert ours.render_line(0) is not strip and picture(ours) != before


async def test_a_new_width_or_style_draws_it_again():
    app = Sparklines()
    async with app.run_test(size=(40, 4)) as pilot:
        ours, textual = app.query_one("#ours", Sparkline), app.query_one("#textual", TextualSparkline)
        ours.data = textual.data = [1.0, 4.0, 2.0, 8.0, 3.0]
        await pilot.pause()
        ours.styles.width = textual.styles.width = 30
        await pilot.pause()
        assert picture(ours) == picture(textual) and len(picture(ours)) == 30
        app.stylesheet.add_source("Sparkline > .sparkline--max-color { color: blue; }")
        app.refresh_css()
        await pilot.pause()
        assert picture(ours) == picture(textual)
        assert (0, 0, 255) in {color.triplet for _, color in picture(ours) if color is not None}


async def test_scaled_from_zero_a_small_wobble_is_a_flat_row_and_a_fall_its_height():
    # Stretched from least to greatest, 723 to 725 drew full-height waves.
    app = Sparklines()
    async with app.run_test(size=(40, 4)) as pilot:
        zero = app.query_one("#zero", Sparkline)
        zero.data = [723.0, 725.0, 724.0, 723.0] * 6
        await pilot.pause()
        assert {char for char, _ in picture(zero)} <= {"▇", "█"}  # a level at most, not the full height
        zero.data = [800.0] * 12 + [400.0] * 12  # lost half its energy: bars half as high
        await pilot.pause()
        chars = [char for char, _ in picture(zero)]
        assert set(chars[:12]) == {"█"} and set(chars[12:]) == {"▄"}
        zero.data = [-200.0, 0.0, 0.0, 200.0]  # below zero too: the scale takes it in
        await pilot.pause()
        chars = [char for char, _ in picture(zero)]
        assert chars[0] == "▁" and chars[-1] == "█"
