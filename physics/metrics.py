"""Readouts of a world's state: energy, strain, counts, and how far the solve converged."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

from .world import World


@dataclass(frozen=True)
class Metrics:
    kinetic: float
    potential: float
    max_strain: float
    points: int
    sticks: int
    broken: int

    @property
    def energy(self) -> float:
        return self.kinetic + self.potential


def kinetic_energy(world: World) -> float:
    """Sum of ½v² over free points (unit mass), v in cells per time unit."""
    h = world.substep_time
    total = 0.0
    for x, y, ox, oy, w in zip(world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass):
        if w != 0.0:
            total += (x - ox) ** 2 + (y - oy) ** 2
    return 0.5 * total / (h * h)


def potential_energy(world: World) -> float:
    """Sum of |g|·(height above the bound gravity pulls towards) over free
    points (unit mass): the floor, or under negative gravity the ceiling. So
    it is never negative and 0 at rest on that bound, as the readout's
    sparkline (drawn from zero) assumes."""
    g = world.params.gravity
    free = [y for y, w in zip(world.ys, world.inv_mass) if w != 0.0]
    if g >= 0.0:
        return g * sum(world.floor - y for y in free)
    return -g * sum(y - world.ceiling for y in free)


def inside_convex(point: tuple[float, float], corners: list[tuple[float, float]]) -> bool:
    """Whether `point` is inside the convex polygon `corners` (in order
    round it, either way): strictly, so not on the line of an edge. (Taken
    as inside, every point lying on the floor was inside each body crushed
    flat on it, all its corners on the floor's line: of the 123 points the
    pile at 2 passes a frame seemed to keep inside other bodies, 123.)"""
    left = right = False
    for (x1, y1), (x2, y2) in zip(corners, corners[1:] + corners[:1]):
        c = (x2 - x1) * (point[1] - y1) - (y2 - y1) * (point[0] - x1)
        if c > 0.0:
            left = True
        elif c < 0.0:
            right = True
        else:
            return False
    return left != right


def points_inside_other_bodies(world: World) -> int:
    """How many points lie inside a body not their own: each body of three
    or more points taken as the polygon of its points in index order, as the
    scenes build their squares and triangles."""
    positions = world.positions()
    body_of = world.bodies()
    return sum(
        inside_convex(point, [positions[k] for k in points])
        for body, points in world.body_points().items() if len(points) >= 3
        for point, own in zip(positions, body_of) if own != body
    )


def measure(world: World) -> Metrics:
    return Metrics(
        kinetic=kinetic_energy(world),
        potential=potential_energy(world),
        max_strain=max(world.strains(), default=0.0),
        points=world.point_count,
        sticks=world.stick_count,
        broken=world.broken,
    )


@dataclass(frozen=True)
class Convergence:
    """How close the sticks came to their rest lengths in one frame.

    An error is |length - rest| / rest. `mean` and `worst` are over the sticks
    standing after the frame; `passes` holds the worst error after each
    relaxation pass of the frame, in order (substeps × iterations of them), so
    it shows where more iterations stop helping.
    """

    mean: float
    worst: float
    passes: tuple[float, ...]
    # False when the passes left stiff sticks out of shape (`OUT_OF_SHAPE`,
    # `CRUSHED`); compliant sticks (XPBD) stretch as asked, so they are held.
    held: bool
    frame: int          # the world's, as measured


# A mean error above this is bodies visibly out of shape (a pile's 2-cell
# square 0.24 cells off). Every scene at its defaults stays under it, the
# rope's 20 passes nearest at 9.6%, and so does every scene kicked but for a
# moment; the pile at one pass a frame lies crushed at 35%, the stack at one
# pass at 24%, the rope at 5 passes at 28%.
OUT_OF_SHAPE = 0.12
# A closed body's stick off by more than this is the body crushed, whatever
# the mean: the pile crushed at one pass, then given 3 substeps, lay crushed
# for good at a mean of 9.8% to 10.2% and a worst of 37% to 66% (a
# newcomer's report; at 4, 3.2% and 13%). An open body's stretch is left to
# the mean: a cloth yanked or kicked stretches half again for seconds,
# tearing as asked at `tear`.
CRUSHED = 0.3


def stick_errors(world: World) -> Convergence:
    """The mean and worst error of the world as it stands, with no passes."""
    errors = world.strains()
    mean = math.fsum(errors) / len(errors) if errors else 0.0
    return Convergence(mean, max(errors, default=0.0), (), _held(world, errors, mean), world.frame)


def _held(world: World, errors: list[float], mean: float) -> bool:
    # A hand may pull a body further than its sticks reach: a rope's end held
    # out of its reach lay 34% off at 1, 4 and 20 substeps alike.
    if world.params.compliance > 0.0 or world.held is not None:
        return True
    if mean > OUT_OF_SHAPE:
        return False
    closed = world.closed_points()
    return all(error <= CRUSHED or not closed[a] for error, a in zip(errors, world.stick_a))


def watched_step(world: World, on_pass: Callable[[], object] | None = None) -> Convergence:
    """Step `world` one frame, measuring the worst error after every pass.

    Run on a copy of a world taken as a frame began, it replays that frame
    exactly: the real frame's figures at the cost of one more frame, paid only
    when someone looks, so `World.step` itself stays as fast as it was.
    """
    passes: list[float] = []

    def watch() -> None:
        passes.append(max(world.strains(), default=0.0))
        if on_pass is not None:
            on_pass()

    world.step(on_pass=watch)
    after = stick_errors(world)
    return dataclasses.replace(after, passes=tuple(passes))
