"""What a launch asks for, shared by the command line, the recorder and the app.

No Textual and no argparse here: `cli` parses into a `Launch`, and `recorder`
and `tui` take one, so every import points down (cli → recorder/tui → launch).
"""

from __future__ import annotations

from collections.abc import Collection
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


def frame_keys(text: str, frames: int, known: Collection[str] | None = None) -> list[tuple[str, int, str]]:
    """'10:right,40:r' -> [(item, 10, 'right'), (item, 40, 'r')], the `--keys` of
    record and sweep. UsageError for a frame outside 1..frames or no key, and,
    given the `known` keys, for any other (the message lists them)."""
    allowed = "" if known is None else f" and KEY one of {', '.join(known)}"
    parsed = []
    for item in filter(None, (part.strip() for part in text.split(","))):
        frame_text, _, key = item.partition(":")
        try:
            frame = int(frame_text)
        except ValueError:
            frame = 0
        if not 1 <= frame <= frames or not key or (known is not None and key not in known):
            raise UsageError(f"argument --keys: {item!r} must be FRAME:KEY with FRAME from 1 to {frames}{allowed}")
        parsed.append((item, frame, key))
    return parsed
