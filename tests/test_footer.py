"""The footer (app/widgets/footer.py): every key where they fit, the
important ones at 80 columns, step dimmed or lit without composing anew,
and compare mode's key only in compare mode."""

from __future__ import annotations

import pytest
from textual.widgets._footer import FooterKey

from app.launch import Launch
from app.tui import FOOTER_DROP, VerletApp
from app.widgets.footer import Footer

IMPORTANT = ("←→ kick", "space pause", "c compare", "? help", "q quit")


def make_app(compare: bool = False) -> VerletApp:
    return VerletApp(Launch("cloth", {}, "braille", (40, 20), compare={"iterations": 3} if compare else None),
                     realtime=False)


def footer_row(app: VerletApp) -> str:
    """The footer's row as the terminal shows it."""
    footer = app.query_one(Footer)
    lines = app.screen._compositor.render_strips()
    return "".join(segment.text for segment in lines[footer.region.y])


def shown_keys(app: VerletApp) -> list[FooterKey]:
    return [key for key in app.query_one(Footer).query(FooterKey) if key.display and key.parent.display]


@pytest.mark.parametrize("size, compare", [((80, 24), False), ((80, 50), True), ((100, 30), False),
                                           ((130, 30), True)])
async def test_the_important_keys_are_shown_whole_and_the_rest_where_they_fit(size, compare):
    app = make_app(compare)
    async with app.run_test(size=size) as pilot:
        await pilot.press("space")  # paused: every key the footer can show is enabled
        await pilot.pause()
        row = footer_row(app)
        for key in IMPORTANT:
            assert key in row, (key, row)
        assert ("b edit A/B" in row) == compare  # there is a world to choose only in compare mode
        footer = app.query_one(Footer)
        assert footer.max_scroll_x == 0  # nothing runs off the end
        # Every key is there, or only keys of the drop list are left out.
        shown = {key.action for key in shown_keys(app)}
        every = {key.action for key in footer.query(FooterKey)}
        assert every - shown <= {*FOOTER_DROP, "redo"}  # redo: in undo's group
        if size[0] >= 100:
            assert shown == every and "v style s svg" in row and "^p palette" in row
        else:
            assert shown != every


@pytest.mark.parametrize("size, compare", [((80, 24), False), ((80, 50), True)])
async def test_the_screenshot_key_is_shown_wherever_it_works_at_80_columns(size, compare):
    app = make_app(compare)
    async with app.run_test(size=size) as pilot:
        await pilot.pause()
        assert "s svg" in footer_row(app)  # the canvas
        await pilot.press("tab")
        await pilot.pause()
        row = footer_row(app)
        assert "←→ adjust" in row and "⏎ type value" in row and "s svg" in row  # a slider
        await pilot.press("enter")
        await pilot.pause()
        assert "s svg" not in footer_row(app)  # a value field, which the s is typed into


async def test_pausing_lights_step_without_a_new_footer():
    app = make_app()
    async with app.run_test(size=(130, 30)) as pilot:
        await pilot.pause()
        keys = list(app.query_one(Footer).query(FooterKey))
        step = next(key for key in keys if key.action == "step_once")
        assert step.has_class("-disabled")
        await pilot.press("space")
        await pilot.pause()
        assert not step.has_class("-disabled")
        await pilot.press("space")
        await pilot.pause()
        assert step.has_class("-disabled")
        assert list(app.query_one(Footer).query(FooterKey)) == keys  # the same widgets


async def test_the_key_choosing_the_world_to_edit_is_in_the_footer_only_in_compare_mode():
    app = make_app()
    async with app.run_test(size=(130, 30)) as pilot:
        await pilot.pause()
        assert "edit A/B" not in footer_row(app)
        await pilot.press("c")
        await pilot.pause()
        assert app.comparing and "b edit A/B" in footer_row(app)
        await pilot.press("c")
        await pilot.pause()
        assert not app.comparing and "edit A/B" not in footer_row(app)


async def test_other_keys_compose_the_footer_anew():
    app = make_app()
    async with app.run_test(size=(130, 30)) as pilot:
        await pilot.pause()
        before = list(app.query_one(Footer).query(FooterKey))
        await pilot.press("tab")  # into the panel: a slider's keys
        await pilot.pause()
        row = footer_row(app)
        assert "d default" in row and "kick" not in row
        assert not set(app.query_one(Footer).query(FooterKey)) & set(before)
