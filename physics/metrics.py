"""Readouts of a world's state: energy, strain, counts."""

from __future__ import annotations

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
    """Sum of g·(height above the floor) over free points (unit mass)."""
    g = world.params.gravity
    floor = world.floor
    return g * sum(floor - y for y, w in zip(world.ys, world.inv_mass) if w != 0.0)


def measure(world: World) -> Metrics:
    return Metrics(
        kinetic=kinetic_energy(world),
        potential=potential_energy(world),
        max_strain=max(world.strains(), default=0.0),
        points=world.point_count,
        sticks=world.stick_count,
        broken=world.broken,
    )
