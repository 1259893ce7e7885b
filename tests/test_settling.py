"""Bodies at rest on obstacles come to rest: nothing the contacts do keeps them
moving for ever."""

from __future__ import annotations

import math

import pytest

from physics import SCENES, Params, World
from physics.metrics import kinetic_energy


def moved_in(world: World, frames: int) -> float:
    """The farthest any point moves in one of the next `frames` frames."""
    farthest = 0.0
    for _ in range(frames):
        xs, ys = list(world.xs), list(world.ys)
        world.step()
        farthest = max(farthest, max(math.hypot(x - a, y - b) for x, y, a, b in zip(xs, ys, world.xs, world.ys)))
    return farthest


@pytest.mark.parametrize("friction", [0.0, 0.3, 0.5, 1.0])
@pytest.mark.parametrize("iterations", [1, 2, 3, 5, 7, 10, 18, 25, 50])
def test_the_drape_settles_at_any_iterations_and_friction(iterations: int, friction: float):
    # It jittered for ever: at 5 iterations (friction 0.3, the scene's own)
    # with a kinetic energy of 35.8, 8 points cycling about 0.1 cell a frame
    # where the cloth meets the floor and the ball; at 10 with friction 0,
    # 19.3; 28 of 72 ropes and cloths over the ball did. A point sliding
    # round the ball grazed the skin a radius round it, which the swept test
    # took for a pass right through, rewinding the whole cloth every other
    # frame; and a point its sticks pulled into the ball after its own move
    # had ended just outside the ball's box was not in contact that frame.
    # At 2 and 3 passes and friction 0.5 it lay still with a kinetic energy
    # of 1.0 and 0.4: the sticks pulled points on the ball into it each
    # frame, and the push out bounced them off as if they had fallen on it.
    world = SCENES["drape"]()
    world.params = world.params.replace(iterations=iterations, friction=friction)
    for _ in range(600):
        world.step()
    # At 2 iterations and friction 1 the cloth lies stretched 235%, still
    # (it moves 2e-5 cells in 10 frames), the solve undoing a small speed
    # the contacts give it each frame: 0.04 of kinetic energy.
    assert kinetic_energy(world) < 0.1
    assert moved_in(world, 10) < 0.01


def test_a_point_sliding_round_a_circle_grazes_it_and_its_body_moves_on():
    # The swept test stopped the body of a point whose straight move from
    # just above the ball's side to just below it cut 0.01 into the skin a
    # radius round the ball: the whole rope went back to where the frame
    # began, every other frame.
    world = World(40, 20, Params(classic_bounce=0, gravity=0.0, damping=1.0))
    world.add_circle(19, 13, 4.0)
    reach = 4.0 + world.params.radius
    a = world.add_point(19 + reach, 12.7)
    b = world.add_point(19 + reach + 1.5, 12.7)
    world.add_stick(a, b)
    for i in (a, b):
        world.old_ys[i] = world.ys[i] - 0.6   # moving down, past the ball's side
    world.step()
    assert world.ys[a] == pytest.approx(12.7 + 0.6)
    assert world.ys[b] == pytest.approx(12.7 + 0.6)
    assert math.dist((world.xs[a], world.ys[a]), (19, 13)) >= reach - 1e-9
