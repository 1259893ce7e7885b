"""Snapshot tests (pytest-textual-snapshot) of each canvas style and of the
panel mid-tuning, on a frozen world.

`realtime=False` means no timers: the world only moves when `run_before`
calls `app.advance()`, a fixed number of times, so every run draws the same
picture. Regenerate with `pytest tests/test_snapshots.py --snapshot-update`
and look at the SVGs in tests/__snapshots__/ before committing them.
"""

from __future__ import annotations

import pytest

from app.launch import Launch
from app.render import STYLES
from app.tui import VerletApp

SIZE = (80, 24)


def frozen_app(scene: str, style: str) -> VerletApp:
    return VerletApp(Launch(scene, {}, style, (40, 20)), realtime=False)


def advancing(frames: int, keys: dict[int, tuple[str, ...]] | None = None):
    """A run_before that steps `frames` frames, pressing `keys[frame]` first."""
    keys = keys or {}

    async def run_before(pilot) -> None:
        app = pilot.app
        for frame in range(1, frames + 1):
            if frame in keys:
                await pilot.press(*keys[frame])
            app.advance()
        await pilot.pause()

    return run_before


@pytest.mark.parametrize("style", STYLES)
def test_cloth(snap_compare, style):
    assert snap_compare(frozen_app("cloth", style), terminal_size=SIZE,
                        run_before=advancing(30, {5: ("right",)}))


def test_square_classic(snap_compare):
    # The original's picture: the braced square falling, after a kick.
    assert snap_compare(frozen_app("square", "classic"), terminal_size=SIZE,
                        run_before=advancing(12, {3: ("right",)}))


def test_bridge_strain(snap_compare):
    assert snap_compare(frozen_app("bridge", "strain"), terminal_size=SIZE, run_before=advancing(40))


def test_panel_mid_tuning(snap_compare):
    """The gravity slider focused and moved, compliance changed, the cloth
    sagging under the new values, paused."""

    async def run_before(pilot) -> None:
        app = pilot.app
        for _ in range(5):
            app.advance()
        app.query_one("#slider-compliance").focus()
        await pilot.press("right", "right", "right")
        app.query_one("#slider-gravity").focus()
        await pilot.press("pageup", "pageup", "pageup", "right")
        for _ in range(20):
            app.advance()
        await pilot.press("space")
        await pilot.pause()

    assert snap_compare(frozen_app("cloth", "braille"), terminal_size=SIZE, run_before=run_before)


def test_too_small_terminal(snap_compare):
    assert snap_compare(frozen_app("square", "braille"), terminal_size=(60, 20),
                        run_before=advancing(0))
