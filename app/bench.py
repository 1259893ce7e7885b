"""Benchmark the app's own per-frame work, headless, and its memory over a
long run:

    python -m app.bench [--frames N] [--scene NAME]

For each style it prints the milliseconds per frame spent stepping the
physics, turning the world into rows (`render_rows`), both timed by the app's
own loop, and painting the canvas (Strips built by `render_line` for the rows
that changed); then the live Python objects and the
resident memory after a tenth of the frames and at the end: both must stay
flat, since nothing keeps a growing history.
"""

from __future__ import annotations

import argparse
import asyncio
import gc
import time
from pathlib import Path

from physics import SCENES
from physics.world import PHASES as WORLD_PHASES

from .launch import Launch
from .render import STYLES
from .tui import VerletApp


def _memory() -> tuple[int, int]:
    """(live objects after a collection, resident KB; 0 where /proc is missing)."""
    gc.collect()
    statm = Path("/proc/self/statm")
    resident = int(statm.read_text().split()[1]) * 4 if statm.exists() else 0
    return len(gc.get_objects()), resident


async def _run(scene: str, style: str, frames: int) -> tuple[float, float, float, tuple[int, int], tuple[int, int]]:
    app = VerletApp(Launch(scene, {}, style, (40, 20)), realtime=False)
    async with app.run_test(headless=True, size=(80, 24)) as pilot:
        world_time = render_time = paint_time = 0.0
        for frame in range(frames):
            if frame == frames // 10:  # after the warm-up: caches filled, sparkline full
                start_memory = _memory()
            # The app's own loop, as its worker ticks it; then the canvas
            # builds the Strips of the rows that changed.
            frame_done = app.loop.tick()
            phases = frame_done.phases_ms
            t2 = time.perf_counter()
            canvas = app.canvas
            canvas.show(frame_done.rows[0])
            for y in range(app.session.world_size[1]):
                canvas.render_line(y)
            t3 = time.perf_counter()
            world_time += sum(phases[name] for name in WORLD_PHASES) / 1000.0
            render_time += phases["render"] / 1000.0
            paint_time += t3 - t2
            if frame % 15 == 0:  # the readout's rate at 60 fps
                app._update_readout()
                await pilot.pause()
        end_memory = _memory()
    scale = 1000.0 / frames
    return world_time * scale, render_time * scale, paint_time * scale, start_memory, end_memory


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m app.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=3000, help="frames per style (default 3000)")
    parser.add_argument("--scene", choices=list(SCENES), default="cloth")
    args = parser.parse_args(argv)
    print(f"{args.scene}, {args.frames} frames a style")
    print(f"{'style':<9}{'physics':>9}{'render':>9}{'paint':>9}{'total ms':>10}"
          f"{'objects':>17}{'resident KB':>18}")
    for style in STYLES:
        physics, render, paint, start, end = asyncio.run(_run(args.scene, style, args.frames))
        print(f"{style:<9}{physics:>9.3f}{render:>9.3f}{paint:>9.3f}{physics + render + paint:>10.3f}"
              f"{start[0]:>9} → {end[0]:<6}{start[1]:>9} → {end[1]:<6}")


if __name__ == "__main__":
    main()
