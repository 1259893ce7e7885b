"""Regenerate the README's screenshots with the recorder:

    python -m app.gallery [DIR]      (default: screenshots/)

Each shot is `verlet-tui record` of one scene and style, stopped at a frame
chosen to show it at its best; the file is named after the shot. The
flip-books are animated SVGs of every `every`-th frame.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from .launch import FRAME_RATE, Launch
from .recorder import flipbook, parse_keys, record

# name, scene, style, frames, keys (pressed before the given frame), every
# (a flip-book of every so many frames; 0 for one picture of the last frame)
SHOTS = (
    ("cloth-flipbook", "cloth", "strain", 120, "20:right,21:right,70:left,71:left", 6),
    ("square-braille", "square", "braille", 24, "", 0),
    ("square-classic", "square", "classic", 24, "", 0),
    ("square-kicked-strain", "square", "strain", 40, "12:right,13:right", 0),
    ("rope-braille", "rope", "braille", 30, "", 0),
    ("cloth-strain", "cloth", "strain", 80, "", 0),
    ("cloth-classic", "cloth", "classic", 80, "", 0),
    ("bridge-strain", "bridge", "strain", 120, "", 0),
    ("wheel-braille", "wheel", "braille", 28, "", 0),
    ("ragdoll-braille", "ragdoll", "braille", 40, "10:right", 0),
    ("stack-braille", "stack", "braille", 90, "", 0),
    ("drape-braille", "drape", "braille", 90, "", 0),
    ("ramp-classic", "ramp", "classic", 60, "", 0),
    ("pile-strain", "pile", "strain", 120, "", 0),
    # The panel mid-tuning: wall bounce focused and turned down, then gravity focused.
    ("panel-tuning", "square", "braille", 30, "2:tab,2:tab,2:tab,3:home,4:right,4:right,5:tab", 0),
)


def shoot(scene: str, style: str, frames: int, keys: str, every: int) -> str:
    """The SVG text of one shot."""
    with tempfile.TemporaryDirectory() as scratch:
        written = record(Launch(scene, {}, style, (40, 20)), frames, every or frames,
                         Path(scratch), parse_keys(keys, frames))
        pictures = [path.read_text(encoding="utf-8") for path in written]
    return flipbook(pictures, every / FRAME_RATE) if every else pictures[-1]


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    out = Path(args[0] if args else "screenshots")
    out.mkdir(parents=True, exist_ok=True)
    for name, *shot in SHOTS:
        target = out / f"{name}.svg"
        target.write_text(shoot(*shot), encoding="utf-8")
        print(target)


if __name__ == "__main__":
    main()
