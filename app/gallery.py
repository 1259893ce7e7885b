"""Regenerate the README's screenshots with the recorder:

    python -m app.gallery [DIR [NAME ...]]   (default: screenshots/, every shot)

Each shot is `verlet-tui record` of one scene and style, stopped at a frame
chosen to show it at its best; the file is named after the shot. The
flip-books are animated SVGs of every `every`-th frame. The compare shots
record compare mode; the sweep sheets are `verlet-tui sweep`.
"""

from __future__ import annotations

import sys
import tempfile
from collections.abc import Callable
from functools import partial
from pathlib import Path

from . import sweep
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


# name, scene, style, frames, keys, world B's changes
COMPARE_SHOTS = (
    # The cloth against itself with too few iterations, kicked twice.
    ("compare-cloth", "cloth", "strain", 50, "1:b,10:right,11:right", {"iterations": 3}),
)

# name, scene, style, frames, keys, the values that vary
SWEEPS = (
    ("cloth-sweep", "cloth", "strain", 45, "10:right,11:right",
     (sweep.Vary("damping", (0.9, 0.97, 1.0)), sweep.Vary("iterations", (2, 5, 20)))),
)


def shoot(scene: str, style: str, frames: int, keys: str, every: int,
          compare: dict[str, float | int] | None = None) -> str:
    """The SVG text of one shot."""
    with tempfile.TemporaryDirectory() as scratch:
        written = record(Launch(scene, {}, style, (40, 20), compare=compare), frames, every or frames,
                         Path(scratch), parse_keys(keys, frames))
        pictures = [path.read_text(encoding="utf-8") for path in written]
    return flipbook(pictures, every / FRAME_RATE) if every else pictures[-1]


def sheet(scene: str, style: str, frames: int, keys: str, varies: tuple[sweep.Vary, ...]) -> str:
    plan = sweep.Sweep(Launch(scene, {}, style, (40, 20)), varies, frames,
                       inputs=tuple(sweep.key_inputs(keys, frames)))
    return sweep.sheet_svg(plan, sweep.run(plan))


def shots() -> dict[str, Callable[[], str]]:
    """Every shot by name, as a function that makes its SVG text."""
    made = {name: partial(shoot, *shot) for name, *shot in SHOTS}
    made.update({name: partial(shoot, scene, style, frames, keys, 0, compare)
                 for name, scene, style, frames, keys, compare in COMPARE_SHOTS})
    made.update({name: partial(sheet, *shot) for name, *shot in SWEEPS})
    return made


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    out = Path(args[0] if args else "screenshots")
    out.mkdir(parents=True, exist_ok=True)
    made = shots()
    names = args[1:] or list(made)
    unknown = [name for name in names if name not in made]
    if unknown:
        raise SystemExit(f"unknown shot {unknown[0]!r}; choose from {', '.join(made)}")
    for name in names:
        target = out / f"{name}.svg"
        target.write_text(made[name](), encoding="utf-8")
        print(target)


if __name__ == "__main__":
    main()
