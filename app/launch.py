"""What a launch asks for, shared by the command line, the recorder and the app.

No Textual and no argparse here: `cli` parses into a `Launch`, and `recorder`
and `tui` take one, so every import points down (cli → recorder/tui → launch).
"""

from __future__ import annotations

from dataclasses import dataclass

FRAME_RATE = 60  # physics frames a second, each painted
# How the picture uses the canvas: scaled to fit it, or the world's own size.
ZOOMS = ("fit", "1:1")


class UsageError(Exception):
    """Bad command-line input: its message is the one line the user sees."""


@dataclass(frozen=True)
class Launch:
    """What the command line asked for, validated."""
    scene: str
    overrides: dict[str, float | int]
    style: str
    world_size: tuple[int, int]
    zoom: str = ZOOMS[0]
    # Compare mode from the start: world B's parameters on top of A's (None: one world).
    compare: dict[str, float | int] | None = None
