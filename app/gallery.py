"""Regenerate the README's screenshots with the recorder:

    python -m app.gallery [DIR]      (default: screenshots/)

Each shot is `verlet-tui record` of one scene and style, stopped at a frame
chosen to show it at its best; the file is named after the shot.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from .cli import Launch
from .recorder import parse_keys, record

# name, scene, style, frames, keys (pressed before the given frame)
SHOTS = (
    ("square-braille", "square", "braille", 24, ""),
    ("square-classic", "square", "classic", 24, ""),
    ("square-kicked-strain", "square", "strain", 40, "12:right,13:right"),
    ("rope-braille", "rope", "braille", 30, ""),
    ("cloth-strain", "cloth", "strain", 80, ""),
    ("cloth-classic", "cloth", "classic", 80, ""),
    ("bridge-strain", "bridge", "strain", 120, ""),
    ("wheel-braille", "wheel", "braille", 28, ""),
    ("ragdoll-braille", "ragdoll", "braille", 40, "10:right"),
    # The panel mid-tuning: gravity focused and turned down, then damping lowered.
    ("panel-tuning", "square", "braille", 30, "2:tab,2:tab,2:tab,2:tab,3:home,4:right,4:right,5:tab"),
)


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    out = Path(args[0] if args else "screenshots")
    out.mkdir(parents=True, exist_ok=True)
    for name, scene, style, frames, keys in SHOTS:
        with tempfile.TemporaryDirectory() as scratch:
            (written,) = record(Launch(scene, {}, style, (40, 20)), frames, frames, Path(scratch),
                                parse_keys(keys, frames), (80, 24))
            target = out / f"{name}.svg"
            target.write_text(written.read_text(encoding="utf-8"), encoding="utf-8")
        print(target)


if __name__ == "__main__":
    main()
