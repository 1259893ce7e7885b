"""Benchmark: ms per frame for every scene and for cloths of 200, 800 and 3200
points, against the literal object-per-point port of the original, the
floor that the original's arithmetic alone sets on the 800-point cloth, and
the largest cloth whose physics alone keeps 60 fps on this machine (the
cloth scene in a larger `--world`).

    python -m physics.bench [--frames N]
"""

from __future__ import annotations

import argparse
import math
import random
import statistics
import time
from collections.abc import Callable
from copy import deepcopy
from dataclasses import dataclass

from . import literal
from .metrics import points_inside_other_bodies
from .params import Params
from .scenes import SCENES, add_cloth
from .world import World

CLOTH_SIZES = ((20, 10), (40, 20), (80, 40))
# The cloth of the speed target, one of CLOTH_SIZES: about 800 points.
FLOOR_CLOTH = (40, 20)
# Piles of about these many points, in worlds of the pile scene's own
# height: only the width grows, so the bodies fall as far and heap as deep,
# and only their number changes. They are timed once landed, in the heap.
PILE_POINTS = (200, 800, 3200)
PILE_HEIGHT = 20
PILE_LANDING_FRAMES = 60
PILE_ROUNDS = 5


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


def pile_world(points: int) -> World:
    """The pile scene, as many columns wide as hold about `points` points."""
    def pile(columns: int) -> World:
        # layout_pile fits int((right - 2) / 3) columns, right = width - 2.
        return SCENES["pile"](width=3 * columns + 4, height=PILE_HEIGHT)

    per_column = pile(3).point_count / 3
    return pile(max(1, round(points / per_column)))


def piles_us_per_point(frames: int) -> list[tuple[World, float]]:
    """Each landed pile of PILE_POINTS and its µs per point per frame.

    In this process's CPU time, the best of PILE_ROUNDS rounds that take
    the piles in turn, so that another process's burst of work weighs on
    every size alike rather than on whichever was running."""
    worlds = [pile_world(points) for points in PILE_POINTS]
    for world in worlds:
        for _ in range(PILE_LANDING_FRAMES):
            world.step()
    best = [float("inf")] * len(worlds)
    for _ in range(PILE_ROUNDS):
        for k, world in enumerate(worlds):
            start = time.process_time()
            for _ in range(frames):
                world.step()
            best[k] = min(best[k], (time.process_time() - start) / frames)
    return [(world, seconds * 1e6 / world.point_count) for world, seconds in zip(worlds, best)]


# Keys mashed in the app: MASH_KICKS kicks each of Up and Left queued
# before each of MASH_FRAMES frames of the pile landed for MASH_LANDING
# frames (the app applies every queued kick before the frame's step), then
# MASH_SETTLE_FRAMES to settle.
MASH_KICKS = 30
MASH_FRAMES = 5
MASH_LANDING = 100
MASH_SETTLE_FRAMES = 300


def mash(world: World, frames: int = MASH_FRAMES, kicks: int = MASH_KICKS) -> list[float]:
    """Kick `world` Up and Left `kicks` times each before each of `frames`
    frames, as the app's keys do (`app.session.Session.kick`), stepping
    each; returns the CPU seconds of each of those frames."""
    seconds = []
    for _ in range(frames):
        for _ in range(kicks):
            world.kick(-1, vertical=True)
            world.kick(-1)
        start = time.process_time()
        world.step()
        seconds.append(time.process_time() - start)
    return seconds


# Drags no body can get out of the way of, through the landed pile scene
# (`DRAGS`): the first point within reach of the first target is held,
# pulled along the path a target a frame, then let go to settle.
DRAG_REACH = 6.0
DRAG_SETTLE_FRAMES = 300
# Frames after the grab before the held point's distance from the cursor
# counts: the point grabbed may start a few cells from the first target.
DRAG_GRAB_FRAMES = 20
# Out of the heap at x = 8, to stand above it.
_UP_AND_OUT = [(8.0, 17.5 - k * 0.5) for k in range(20)] + [(8.0, 8.0)] * 60


def _third_of_a_cell_a_frame() -> list[tuple[float, float]]:
    """Along the floor to the bodies jammed against the right wall, back, and
    up out of the heap, a third of a cell a frame (three frames a cell, as a
    slow mouse drag in the app moves it)."""
    path: list[tuple[float, float]] = []
    for c in range(2, 35):
        path += [(c + 0.5, 16.5)] * 3
    for c in range(34, 7, -1):
        path += [(c + 0.5, 17.5)] * 3
    for r in range(17, 7, -1):
        path += [(8.5, r + 0.5)] * 3
    return path + [(8.5, 8.5)] * 120


def _jumps(count: int, seed: int) -> list[tuple[float, float]]:
    rng = random.Random(seed)
    return [(rng.uniform(0.0, 38.0), rng.uniform(10.0, 18.0)) for _ in range(count)]


def _catching_up(step: float) -> list[tuple[float, float]]:
    """Along the floor to the far wall and back, `step` cells a frame: a
    steady mouse drag as the app delivers it at a few frames a second."""
    path: list[tuple[float, float]] = []
    x = 2.0
    while x < 37.0:
        path.append((x, 16.5))
        x += step
    while x > 3.0:
        path.append((x, 17.5))
        x -= step
    return path


@dataclass(frozen=True)
class Drag:
    """A path the cursor takes, a target a frame, after `landing` frames;
    `steady`: whether it moves a short way each frame (so how far the held
    point trails the cursor says how hard the heap holds it back)."""

    path: list[tuple[float, float]]
    landing: int = 100
    steady: bool = True


DRAGS: dict[str, Drag] = {
    # Half a cell a frame along the floor through the whole heap to the far
    # wall and back, then up out of the heap.
    "floor": Drag([(3.0 + k * 0.5, 16.5) for k in range(60)] + [(33.0 - k * 0.5, 17.5) for k in range(50)]
                  + _UP_AND_OUT),
    # Slowly into the bodies jammed against the right wall, once landed and
    # once long settled.
    "slow": Drag(_third_of_a_cell_a_frame()),
    "slow-settled": Drag(_third_of_a_cell_a_frame(), landing=300),
    "right-to-left": Drag([(36.0 - k * 0.4, 16.8) for k in range(80)] + [(4.0, 16.8 - k * 0.4) for k in range(25)]
                          + [(4.0, 6.0)] * 100, landing=150),
    # Through the middle of the heap, then a jump to the way out.
    "middle": Drag([(3.0 + k * 0.3, 15.0) for k in range(60)] + _UP_AND_OUT, steady=False),
    "zigzag": Drag([(3 + (k % 20) * 1.7 if (k // 20) % 2 == 0 else 37 - (k % 20) * 1.7, 17.0 - k % 7)
                    for k in range(80)] + _UP_AND_OUT, steady=False),
    "jumps": Drag(_jumps(40, 1) + _UP_AND_OUT + [(8.0, 8.0)] * 60, steady=False),
    # Before bodies sunk into each other were parted whole
    # (`contacts._separate`), a jam the held point pressed sank deeper
    # substep after substep, each overlap let keep nearly all the depth it
    # began the substep with: these forty jumps ended 0.16 cells off the
    # cursor, bodies strained 36%, at radius 0.3, and four cells a frame
    # along the floor (a drag as the app delivers it at a few frames a
    # second) left 29 points inside other bodies, 195% strain, at 0.6.
    "jumps-8": Drag(_jumps(40, 8) + _UP_AND_OUT + [(8.0, 8.0)] * 60, steady=False),
    "catch-up": Drag(_catching_up(4.0) + _UP_AND_OUT + [(8.0, 8.0)] * 60, steady=False),
}


@dataclass(frozen=True)
class DragResult:
    held_inside: int        # points inside another body at the path's end, still held
    let_go_inside: int      # the same once let go and settled
    trail: float            # the farthest the held point was from the cursor, after the grab
    miss: float             # how far from the cursor it ended
    strain: float           # the worst strain, settled


def drag_through_pile(drag: Drag = DRAGS["floor"], params: Params | None = None) -> DragResult:
    """`drag` through the pile scene (with `params`, by default its own)."""
    world = SCENES["pile"](params)
    for _ in range(drag.landing):
        world.step()
    held = world.nearest_point(*drag.path[0], DRAG_REACH)
    world.grab(held)
    trail = 0.0
    for frame, (x, y) in enumerate(drag.path):
        world.drag_to(x, y)
        world.step()
        if frame >= DRAG_GRAB_FRAMES:
            trail = max(trail, math.dist((world.xs[held], world.ys[held]), (x, y)))
    held_inside = points_inside_other_bodies(world)
    miss = math.dist((world.xs[held], world.ys[held]), drag.path[-1])
    world.release()
    for _ in range(DRAG_SETTLE_FRAMES):
        world.step()
    return DragResult(held_inside, points_inside_other_bodies(world), trail, miss, max(world.strains()))


Lists = list[float]


def straight_line_frame(world: World) -> Callable[[Lists, Lists, Lists, Lists], None]:
    """The classic frame of this world, generated as straight-line code over local
    variables: the original's float operations, term for term as `World` does
    them, and nothing else: no lists, no loops, no unpacking, and no ceiling,
    speed cap or zero-length guard. Call it with xs, ys, old_xs, old_ys.

    It is the fastest pure Python we know for the original's arithmetic, so the
    literal port's time over its time bounds what any exact implementation can
    gain. It is built for one topology and compiles slowly, so it is only a
    yardstick.
    """
    p = world.params
    if (p.substeps, p.compliance, p.classic_bounce) != (1, 0.0, 1):
        raise ValueError("straight_line_frame models the classic frame: substeps=1, compliance=0, classic_bounce=1")
    pinned = world.pinned_flags()
    free = [i for i, flag in enumerate(pinned) if not flag]
    damping, gravity_step = repr(p.damping), repr(p.gravity * (p.timestep * p.timestep))
    floor, right, bounce, wall = repr(world.floor), repr(world.right), repr(p.bounce), repr(p.wall_bounce)
    integrate = [
        line for i in free for line in (
            f"ox{i}, x{i} = x{i}, x{i} + (x{i} - ox{i}) * {damping}",
            f"oy{i}, y{i} = y{i}, y{i} + ((y{i} - oy{i}) * {damping} + {gravity_step})",
        )
    ]
    sticks = []
    for a, b, rest in zip(world.stick_a, world.stick_b, world.rest):
        if pinned[a] and pinned[b]:
            continue
        sticks.append(f"dx = x{b} - x{a}; dy = y{b} - y{a}; d = sqrt(dx * dx + dy * dy); "
                      f"half = ({rest!r} - d) / d * 0.5; off_x = dx * half; off_y = dy * half")
        if pinned[a]:
            sticks.append(f"x{b} = x{b} + off_x + off_x; y{b} = y{b} + off_y + off_y")
        elif pinned[b]:
            sticks.append(f"x{a} = x{a} - off_x - off_x; y{a} = y{a} - off_y - off_y")
        else:
            sticks.append(f"x{a} -= off_x; y{a} -= off_y; x{b} += off_x; y{b} += off_y")
    bounds = [
        line for i in free for line in (
            f"if y{i} > {floor}: y{i}, oy{i} = {floor}, {floor} + (y{i} - oy{i}) * {bounce}",
            f"if x{i} > {right}: x{i}, ox{i} = {right}, {right} + (x{i} - ox{i}) * {wall}",
            f"elif x{i} < 0.0: x{i}, ox{i} = 0.0, (x{i} - ox{i}) * {wall}",
        )
    ]
    lists = {prefix: ", ".join(f"{prefix}{i}" for i in range(world.point_count)) for prefix in ("x", "y", "ox", "oy")}
    body = [f"{names}, = {prefix}s" for prefix, names in lists.items()]
    body += integrate + (sticks + bounds) * p.iterations
    body += [f"{prefix}s[:] = {names}," for prefix, names in lists.items()]
    namespace = {"math": math}
    exec("def frame(xs, ys, oxs, oys, sqrt=math.sqrt):\n    " + "\n    ".join(body), namespace)
    return namespace["frame"]


def ms_per_frame(step: Callable[[], None], frames: int) -> float:
    """Best of three runs, to keep the other core's noise out of the number."""
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(frames):
            step()
        best = min(best, (time.perf_counter() - start) / frames)
    return best * 1000.0


# Frames the cloth falls and swings before it is timed: the first frames
# stretch it most and cost the most passes' worth of movement.
SETTLE_FRAMES = 60
# The largest tear threshold allowed: every stick is still checked every frame,
# as in the cloth scene, but none snaps, so the cloth stays one body and no
# contacts between torn pieces (their cost grows with the pieces) come in.
UNTORN = 3.0


def hanging_cloth(width: int, height: int) -> World:
    """The cloth scene as `--world WIDTHxHEIGHT` lays it out, with its
    parameters but a tear threshold it never reaches, after its first fall."""
    scene = SCENES["cloth"]
    world = scene(scene.params().replace(tear=UNTORN), width, height)
    for _ in range(SETTLE_FRAMES):
        world.step()
    return world


def steady_ms(world: World, frames: int, repeats: int = 5) -> tuple[float, float, float]:
    """(median, fastest, slowest) ms/frame over `repeats` runs of `frames`
    frames, each from the same state (a copy of `world`), so every run does
    the same work. In CPU time: the other processes of a shared machine
    delay a run but do not add to it."""
    runs = []
    for _ in range(repeats):
        copy = deepcopy(world)
        start = time.process_time()
        for _ in range(frames):
            copy.step()
        runs.append((time.process_time() - start) / frames * 1000.0)
        if copy.broken or copy.body_count != 1:
            raise RuntimeError(f"the {world.width}x{world.height} cloth tore while it was timed")
    return statistics.median(runs), min(runs), max(runs)


def largest_cloth_at(fps: float, frames: int) -> tuple[World, tuple[float, float, float]]:
    """The largest 2:1 world (at least the default 40x20) whose hanging cloth's
    physics alone steps within 1/fps of a second (by the median of five runs),
    and its (median, fastest, slowest) ms/frame."""
    budget = 1000.0 / fps
    timed: dict[int, tuple[World, tuple[float, float, float]]] = {}

    def fits(height: int) -> bool:
        world = hanging_cloth(2 * height, height)
        timed[height] = world, steady_ms(world, frames)
        return timed[height][1][0] <= budget

    low, high = 20, 40  # grow high until it does not fit
    if not fits(low):
        return timed[low]
    while fits(high):
        low, high = high, high * 2
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (middle, high) if fits(middle) else (low, middle)
    return timed[low]


# Scenes timed again with self_collision on: a cloth hanging, one draping.
SELF_COLLIDING = ("cloth", "drape")

# Radii the pile is timed again at: its broad phase pairs each point with
# every stick within two radii of it, most of them clear in every pass.
PILE_RADII = (1.2, 3.0)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m physics.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60, help="frames per timing run (default 60)")
    frames = parser.parse_args(argv).frames

    print(f"{'scene':<10}{'points':>8}{'sticks':>8}{'ms/frame':>10}")
    for name, scene in SCENES.items():
        world = scene()
        print(f"{name:<10}{world.point_count:>8}{world.stick_count:>8}{ms_per_frame(world.step, frames * 4):>10.3f}")
    for name in SELF_COLLIDING:
        scene = SCENES[name]
        world = scene(scene.params().replace(self_collision=1))
        print(f"{name + '+self':<10}{world.point_count:>8}{world.stick_count:>8}"
              f"{ms_per_frame(world.step, frames * 4):>10.3f}   (self_collision 1)")
    for radius in PILE_RADII:
        world = SCENES["pile"](SCENES["pile"].params().replace(radius=radius))
        print(f"{'pile':<10}{world.point_count:>8}{world.stick_count:>8}"
              f"{ms_per_frame(world.step, frames * 4):>10.3f}   (radius {radius:g})")

    print()
    print(f"{'cloth':<10}{'points':>8}{'sticks':>8}{'ms/frame':>10}{'us/elem':>9}"
          f"{'literal':>10}{'speed-up':>10}")
    literal_ms = {}
    for cols, rows in CLOTH_SIZES:
        world = cloth_world(cols, rows)
        port = literal_copy(world)
        elements = world.point_count + world.stick_count
        ours = ms_per_frame(world.step, frames)
        theirs = literal_ms[cols, rows] = ms_per_frame(port.frame, frames)
        print(f"{cols}x{rows:<7}{world.point_count:>8}{world.stick_count:>8}{ours:>10.3f}"
              f"{ours * 1000 / elements:>9.3f}{theirs:>10.3f}{theirs / ours:>9.2f}x")

    world = cloth_world(*FLOOR_CLOTH)
    frame, state = straight_line_frame(world), (world.xs, world.ys, world.old_xs, world.old_ys)
    floor = ms_per_frame(lambda: frame(*state), frames)
    theirs = literal_ms[FLOOR_CLOTH]
    print()
    print(f"The same {world.point_count}-point cloth as straight-line code over local variables, the")
    print(f"original's arithmetic and nothing else: {floor:.3f} ms/frame. The literal port takes")
    print(f"{theirs / floor:.2f}x as long: the most that the fastest form we know of the")
    print("original's arithmetic in Python can gain over it.")

    print()
    print(f"{'pile':<10}{'points':>8}{'bodies':>8}{'world':>10}{'us/point':>10}   (CPU time, landed)")
    piles = piles_us_per_point(max(frames // 15, 2))
    for world, cost in piles:
        print(f"{'':<10}{world.point_count:>8}{world.body_count:>8}{f'{world.width}x{world.height}':>10}{cost:>10.1f}")
    (small, small_cost), (big, big_cost) = piles[0], piles[-1]
    print(f"Per point, the pile of {big.point_count} costs {big_cost / small_cost:.2f}x what the pile of "
          f"{small.point_count} does: contact cost grows with the points, not their square.")

    print()
    world = SCENES["pile"]()
    for _ in range(MASH_LANDING):
        world.step()
    start = time.process_time()
    for _ in range(frames):
        world.step()
    landed = (time.process_time() - start) / frames * 1000.0
    mashed = mash(world)
    for _ in range(MASH_SETTLE_FRAMES):
        world.step()
    print(f"The landed pile mashed: {MASH_KICKS} kicks each of Up and Left before each of {MASH_FRAMES} frames, "
          f"then {MASH_SETTLE_FRAMES} to settle")
    print("(ms of CPU a frame, landed and mashed; settled, the points inside other bodies and the worst strain):")
    print(f"{'landed':>10}{'mashed':>10}{'worst':>10}{'inside':>10}{'strain':>10}")
    print(f"{landed:>10.1f}{statistics.mean(mashed) * 1000:>10.1f}{max(mashed) * 1000:>10.1f}"
          f"{points_inside_other_bodies(world):>10}{max(world.strains()):>10.1%}")

    print()
    print("A point of the pile dragged through the heap and out (physics.bench.DRAGS):")
    print(f"{'drag':<15}{'inside held':>12}{'let go':>8}{'trails':>8}{'ends off':>10}{'strain':>8}")
    for name, drag in DRAGS.items():
        result = drag_through_pile(drag)
        trail = f"{result.trail:.2f}" if drag.steady else "jumps"
        print(f"{name:<15}{result.held_inside:>12}{result.let_go_inside:>8}{trail:>8}{result.miss:>10.3f}"
              f"{result.strain:>8.1%}")

    world, (median, fastest, slowest) = largest_cloth_at(60, max(frames // 2, 10))
    print()
    print("The largest cloth whose physics alone runs at 60 fps here: the cloth scene")
    print(f"in --world {world.width}x{world.height}, {world.point_count} points and {world.stick_count} sticks, "
          f"hanging untorn: {median:.2f} ms of CPU a frame")
    print(f"(median of five runs of the same frames; {fastest:.2f} to {slowest:.2f}).")


if __name__ == "__main__":
    main()
