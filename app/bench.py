"""Benchmark the app's own per-frame work, headless, and its memory over a
long run:

    python -m app.bench [--frames N] [--scene NAME] [--tmux SECONDS]

For each style it prints the milliseconds per frame spent stepping the
physics, turning the world into rows (`render_rows`), both timed by the app's
own loop, and painting the canvas (Strips built by `render_line` for the rows
that changed); then the live Python objects and the
resident memory after a tenth of the frames and at the end: both must stay
flat, since nothing keeps a growing history. A last row does the same for
compare mode (worlds A and B). `--tmux` then runs the real app in tmux, one
world and compare mode, and prints the fps its readout shows and its CPU.
"""

from __future__ import annotations

import argparse
import asyncio
import gc
import os
import time
from pathlib import Path

from physics import SCENES
from physics.world import PHASES as WORLD_PHASES

from . import livebench
from .launch import Launch
from .render import STYLES
from .tui import VerletApp, compare_sizes


def _memory() -> tuple[int, int]:
    """(live objects after a collection, resident KB; 0 where /proc is missing)."""
    gc.collect()
    statm = Path("/proc/self/statm")
    resident = int(statm.read_text().split()[1]) * 4 if statm.exists() else 0
    return len(gc.get_objects()), resident


async def _run(scene: str, style: str, frames: int,
               compare: bool = False) -> tuple[float, float, float, tuple[int, int], tuple[int, int]]:
    """Per-frame cost of one world, or of A and B in compare mode (B with 3 iterations)."""
    launch = Launch(scene, {}, style, (40, 20), compare={"iterations": 3} if compare else None)
    app = VerletApp(launch, realtime=False)
    async with app.run_test(headless=True, size=compare_sizes(launch.world_size)[0] if compare else (80, 24)) as pilot:
        world_time = render_time = paint_time = 0.0
        sessions = app.loop.sessions
        canvases = app.canvases[:len(sessions)]
        for frame in range(frames):
            if frame == frames // 10:  # after the warm-up: caches filled, sparkline full
                start_memory = _memory()
            # The app's own loop, as its worker ticks it; then the canvases
            # build the Strips of the rows that changed.
            frame_done = app.loop.tick()
            phases = frame_done.phases_ms
            t2 = time.perf_counter()
            for canvas, rows in zip(canvases, frame_done.rows):
                canvas.show(rows)
                for y in range(len(rows)):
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
    parser.add_argument("--tmux", type=float, default=0.0, metavar="SECONDS",
                        help="also run the app in tmux for SECONDS, one world (100x30) and compare mode "
                             "(130x30), and print the fps it shows and its CPU use")
    args = parser.parse_args(argv)
    print(f"{args.scene}, {args.frames} frames a style")
    print(f"{'style':<9}{'physics':>9}{'render':>9}{'paint':>9}{'total ms':>10}"
          f"{'objects':>17}{'resident KB':>18}")
    for style in STYLES:
        physics, render, paint, start, end = asyncio.run(_run(args.scene, style, args.frames))
        print(f"{style:<9}{physics:>9.3f}{render:>9.3f}{paint:>9.3f}{physics + render + paint:>10.3f}"
              f"{start[0]:>9} → {end[0]:<6}{start[1]:>9} → {end[1]:<6}")
    physics, render, paint, start, end = asyncio.run(_run(args.scene, STYLES[0], args.frames, compare=True))
    print(f"{'A and B':<9}{physics:>9.3f}{render:>9.3f}{paint:>9.3f}{physics + render + paint:>10.3f}"
          f"{start[0]:>9} → {end[0]:<6}{start[1]:>9} → {end[1]:<6}   (compare mode, {STYLES[0]})")
    if args.tmux:
        print(f"\nin tmux, {args.tmux:.0f} s each (load average {os.getloadavg()[0]:.2f} at the start)")
        for name, compare, size in (("one world", [], "100x30"), ("compare", ["iterations=3"], "130x30")):
            shown = livebench.measure(args.scene, "40x20", size, args.tmux, 3.0, [], compare)
            fps = sorted(shown["fps"]) or [0]
            print(f"{name:<10} {size}: {fps[0]}-{fps[-1]} fps shown, median {fps[len(fps) // 2]}; "
                  f"CPU {shown['cpu']:.0f}% of a core")


if __name__ == "__main__":
    main()
