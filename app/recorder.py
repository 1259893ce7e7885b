"""`verlet-tui record`: the real app, headless, stepped frame by frame, with
its own SVG screenshots written every K-th frame. No terminal, no clock: the
same command writes the same pictures.
"""

from __future__ import annotations

import asyncio
import re
from collections.abc import Callable, Sequence
from pathlib import Path

from .inputs import CompareOn, Stamped
from .launch import Launch, UsageError, frame_keys
from .tui import VerletApp, compare_sizes, needed_size
from .widgets.canvas import Canvas
from .widgets.slider import Slider

# Every key something in the app is bound to, plus focus movement; not those
# that would end the recording early or write files of their own.
KNOWN_KEYS = frozenset(
    key.strip()
    for widget in (VerletApp, Canvas, Slider)
    for binding in widget.BINDINGS
    if binding.action not in ("quit", "screenshot", "export")
    for key in binding.key.split(",")
) | {"tab", "shift+tab"}


def parse_keys(text: str, frames: int) -> dict[int, list[str]]:
    """'10:right,40:space' -> {10: ['right'], 40: ['space']}: keys pressed
    before the given frame is stepped."""
    script: dict[int, list[str]] = {}
    for item, frame, key in frame_keys(text, frames):
        if key not in KNOWN_KEYS:
            raise UsageError(f"argument --keys: unknown key {key!r} in {item!r}; "
                             f"known keys: {', '.join(sorted(KNOWN_KEYS))}")
        script.setdefault(frame, []).append(key)
    return script


def record(launch: Launch, frames: int, every: int, out: Path,
           keys: dict[int, list[str]], size: tuple[int, int] | None = None, *,
           written: list[Path] | None = None, stepped: Callable[[], None] | None = None,
           inputs: Sequence[Stamped] = ()) -> list[Path]:
    """Write the SVGs; `size` is the terminal's, by default just what the world
    needs (both worlds side by side in compare mode).

    The paths go into `written` as each file is made, so a caller that is
    interrupted knows what was kept; `stepped` is called after every frame.
    `inputs` are replayed, each at the start of its frame.
    """
    # Compare mode, from the launch or from an inputs file's 'compare on', needs room for two worlds.
    comparing = launch.compare is not None or any(isinstance(stamped.input, CompareOn) for stamped in inputs)
    if size is None:
        size = compare_sizes(launch.world_size)[0] if comparing else needed_size(launch.world_size)
    else:
        _check_size(size, launch.world_size, comparing)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"argument --out: cannot create {out}: {error.strerror or error}") from None
    written = [] if written is None else written
    asyncio.run(_record(launch, frames, every, out, keys, size, written, stepped or (lambda: None), inputs))
    return written


def _check_size(size: tuple[int, int], world_size: tuple[int, int], comparing: bool) -> None:
    """The terminal must show the world, or in compare mode both worlds, side
    by side or one above the other, as the app would at that size."""
    layouts = compare_sizes(world_size) if comparing else (needed_size(world_size),)
    if any(size[0] >= width and size[1] >= height for width, height in layouts):
        return
    width, height = world_size
    if comparing:
        (side_w, side_h), (stacked_w, stacked_h) = layouts
        needs = (f"at least {side_w}x{side_h} to show two {width}x{height} worlds side by side beside the panel, "
                 f"or {stacked_w}x{stacked_h} to show them one above the other")
    else:
        needs = f"at least {layouts[0][0]}x{layouts[0][1]} to show a {width}x{height} world beside the panel"
    raise UsageError(f"argument --size: must be {needs}, got {size[0]}x{size[1]}")


async def _record(launch: Launch, frames: int, every: int, out: Path, keys: dict[int, list[str]],
                  size: tuple[int, int], written: list[Path], stepped: Callable[[], None],
                  inputs: Sequence[Stamped]) -> None:
    app = VerletApp(launch, screenshot_dir=out, realtime=False)
    async with app.run_test(headless=True, size=size) as pilot:
        # Each input is pushed at its own frame, as a hand would give it: the
        # panel follows the parameters only once no pushed input still waits.
        due = iter(sorted(inputs, key=lambda stamped: stamped.frame))
        waiting = next(due, None)
        for frame in range(1, frames + 1):
            for key in keys.get(frame, ()):
                await pilot.press(key)
            while waiting is not None and waiting.frame <= frame:
                app.loop.push(waiting)
                waiting = next(due, None)
            app.advance()
            if frame % every == 0:
                await pilot.pause()
                path = out / f"{app.session.scene}-{app.style_name}-{frame:04d}.svg"
                path.write_text(app.export_screenshot(), encoding="utf-8")
                written.append(path)
            stepped()
            # Lets ctrl+c (which cancels this task at its next await) stop a
            # run that would otherwise await nothing between written frames.
            await asyncio.sleep(0)


def write_flipbook(paths: list[Path], seconds_per_frame: float) -> Path:
    """`flipbook.svg` beside the recorded frames."""
    target = paths[0].parent / "flipbook.svg"
    frames = [path.read_text(encoding="utf-8") for path in paths]
    target.write_text(flipbook(frames, seconds_per_frame), encoding="utf-8")
    return target


def flipbook(frames: list[str], seconds_per_frame: float) -> str:
    """One animated SVG that shows the recorded SVGs in turn, for ever.

    Each frame is the app's own screenshot, nested whole; a CSS animation
    shows one at a time (browsers run it, in an <img> too; static renderers
    show the first frame).
    """
    if not frames:
        raise ValueError("a flip-book needs at least one frame")
    view_box = re.search(r'viewBox="([^"]+)"', frames[0])
    width, height = view_box.group(1).split()[2:] if view_box else ("994", "635.6")
    total = seconds_per_frame * len(frames)
    visible = 100.0 / len(frames)
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}">',
        "<style>",
        f"  .flip-frame {{ opacity: 0; animation: flip {total:.3f}s step-end infinite; }}",
        f"  @keyframes flip {{ 0% {{ opacity: 1; }} {visible:.4f}% {{ opacity: 0; }} 100% {{ opacity: 0; }} }}",
        "  .flip-frame:first-of-type { opacity: 1; }",
        "</style>",
    ]
    for index, frame in enumerate(frames):
        parts.append(f'<g class="flip-frame" style="animation-delay: {index * seconds_per_frame:.3f}s">')
        parts.append(frame)
        parts.append("</g>")
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
