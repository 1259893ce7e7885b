"""app.compare (issue 10): the A/B pair, copying and swapping parameters,
lockstep, and the divergence between the two worlds."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.compare import Divergence, Pair, divergence
from app.session import Session
from physics import SCENES, World


def world_at(points: list[tuple[float, float]]) -> World:
    world = World(40, 20)
    for x, y in points:
        world.add_point(x, y)
    return world


def test_divergence_of_known_points():
    a = world_at([(0, 0), (10, 10), (5, 5)])
    b = world_at([(3, 4), (10, 10), (5, 7)])
    # distances 5, 0 and 2
    assert divergence(a, b) == Divergence(mean=7 / 3, max=5.0)


def test_divergence_of_a_world_with_itself_and_with_no_points():
    world = SCENES["cloth"]()
    assert divergence(world, world) == Divergence(0.0, 0.0)
    assert divergence(World(), World()) == Divergence(0.0, 0.0)


coordinate = st.floats(-50, 50, allow_nan=False)


@given(st.lists(st.tuples(coordinate, coordinate, coordinate, coordinate), min_size=1, max_size=30))
def test_divergence_matches_a_direct_computation(quads):
    a = world_at([(xa, ya) for xa, ya, _, _ in quads])
    b = world_at([(xb, yb) for _, _, xb, yb in quads])
    distances = [math.hypot(xa - xb, ya - yb) for xa, ya, xb, yb in quads]
    result = divergence(a, b)
    assert result.max == pytest.approx(max(distances), rel=1e-12, abs=1e-12)
    assert result.mean == pytest.approx(sum(distances) / len(distances), rel=1e-12, abs=1e-12)
    assert divergence(b, a) == result


def test_pair_starts_with_b_a_copy_of_a():
    pair = Pair(Session("cloth", {"gravity": 12.0}))
    assert pair.b.scene == "cloth"
    assert pair.b.params == pair.a.params
    assert pair.b.world.positions() == pair.a.world.positions()
    assert pair.sessions == (pair.a, pair.b)
    assert pair.session("A") is pair.a and pair.session("B") is pair.b


def test_copy_gives_the_other_world_every_parameter():
    pair = Pair(Session("rope", {"gravity": 12.0}))
    pair.b.update({"damping": 0.9, "iterations": 30})
    pair.copy("A")
    assert pair.b.params == pair.a.params
    assert pair.b.overrides == {"gravity": 12.0}
    pair.b.update({"bounce": 0.5})
    pair.copy("B")
    assert pair.a.params == pair.b.params
    assert pair.a.overrides == {"gravity": 12.0, "bounce": 0.5}


def test_copy_does_not_restart_the_world_it_changes():
    pair = Pair(Session("square"))
    for _ in range(10):
        pair.b.step()
    moved = pair.b.world.positions()
    pair.a.update({"damping": 0.5})
    pair.copy("A")
    assert pair.b.world.positions() == moved
    assert pair.b.world.params.damping == 0.5


def test_swap_exchanges_worlds_and_parameters():
    pair = Pair(Session("square"))
    pair.b.update({"gravity": 50.0})
    a, b = pair.sessions
    pair.swap()
    assert pair.sessions == (b, a)
    assert pair.a.params.gravity == 50.0 and pair.b.params.gravity == 20.0


def test_lockstep_copies_a_and_restarts_both():
    pair = Pair(Session("cloth"))
    pair.b.update({"damping": 0.5})
    for session in pair.sessions:
        for _ in range(5):
            session.step()
    pair.lockstep()
    assert pair.b.params == pair.a.params
    assert pair.a.world.frame == pair.b.world.frame == 0
    assert pair.a.world.positions() == pair.b.world.positions() == SCENES["cloth"]().positions()


def test_different_gravity_diverges():
    pair = Pair(Session("square"))
    pair.b.update({"gravity": 50.0})
    for _ in range(6):  # still falling: B ahead by more than a cell
        for session in pair.sessions:
            session.step()
    assert pair.divergence().max > 1.0
    assert pair.divergence() == divergence(pair.a.world, pair.b.world)
