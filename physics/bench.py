"""Benchmark: ms per frame for every scene and for cloths of 200, 800 and 3200
points, against the literal object-per-point port of the original.

    python -m physics.bench [--frames N]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

from . import literal
from .scenes import SCENES, add_cloth
from .world import World

CLOTH_SIZES = ((20, 10), (40, 20), (80, 40))


def cloth_world(cols: int, rows: int) -> World:
    world = World(cols + 6, rows + 10)
    add_cloth(world, cols, rows, 1.0, 2.0, 1.0)
    return world


def literal_copy(world: World) -> literal.Simulation:
    """The same points and sticks as `world`, as the original's objects."""
    points = [
        literal.Point(x, y, pinned=pinned)
        for (x, y), pinned in zip(world.positions(), world.pinned_flags())
    ]
    sticks = [literal.Stick(points[a], points[b]) for a, b in world.sticks()]
    return literal.Simulation(points, sticks, world.right, world.floor)


def ms_per_frame(step: Callable[[], None], frames: int) -> float:
    """Best of three runs, to keep the other core's noise out of the number."""
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(frames):
            step()
        best = min(best, (time.perf_counter() - start) / frames)
    return best * 1000.0


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m physics.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60, help="frames per timing run (default 60)")
    frames = parser.parse_args(argv).frames

    print(f"{'scene':<10}{'points':>8}{'sticks':>8}{'ms/frame':>10}")
    for name, scene in SCENES.items():
        world = scene()
        print(f"{name:<10}{world.point_count:>8}{world.stick_count:>8}{ms_per_frame(world.step, frames * 4):>10.3f}")

    print()
    print(f"{'cloth':<10}{'points':>8}{'sticks':>8}{'ms/frame':>10}{'us/elem':>9}"
          f"{'literal':>10}{'speed-up':>10}")
    for cols, rows in CLOTH_SIZES:
        world = cloth_world(cols, rows)
        port = literal_copy(world)
        elements = world.point_count + world.stick_count
        ours = ms_per_frame(world.step, frames)
        theirs = ms_per_frame(port.frame, frames)
        print(f"{cols}x{rows:<7}{world.point_count:>8}{world.stick_count:>8}{ours:>10.3f}"
              f"{ours * 1000 / elements:>9.3f}{theirs:>10.3f}{theirs / ours:>9.2f}x")


if __name__ == "__main__":
    main()
