"""Compare mode without Textual (issue 10): worlds A and B in one loop, fed
one queue; entering, leaving, copying and swapping; lockstep; the divergence."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app import compare
from app.compare import Divergence, divergence
from app.inputs import (CompareOff, CompareOn, CopyParams, Drag, FromWorld, Grab, Kick, Pause, Pin, Release,
                        ResetAll, Restart, SetParam, Stamped, Step, Swap, SwitchScene, read, write)
from app.loop import Loop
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


def compare_loop(scene: str = "cloth", overrides: dict | None = None) -> Loop:
    """A loop in compare mode, entered as the app enters it: B joins, both restart."""
    loop = Loop([Session(scene, overrides)], record=True)
    loop.push(CompareOn())
    loop.push(Restart())
    loop.tick(step=False)
    return loop


def positions(loop: Loop) -> list[list[tuple[float, float]]]:
    return [session.world.positions() for session in loop.sessions]


def test_compare_on_adds_b_with_as_parameters_in_lockstep():
    loop = Loop([Session("cloth", {"gravity": 12.0})])
    for _ in range(5):
        loop.tick()
    loop.push(CompareOn())
    loop.push(Restart())
    loop.tick(step=False)
    a, b = loop.sessions
    assert b.scene == "cloth" and b.params == a.params and b.overrides == {"gravity": 12.0}
    assert a.world.positions() == b.world.positions() == SCENES["cloth"]().positions()
    assert len(loop.tick().rows) == 2


def test_equal_parameters_stay_bit_identical_through_every_input():
    loop = compare_loop("cloth")
    script = {
        3: [Kick("right")], 5: [Kick("up")], 8: [Grab(10.5, 5.5)], 9: [Drag(30.0, 15.0)],
        12: [Drag(35.0, 18.0)], 14: [Release()], 16: [Pin(20.5, 5.5)], 18: [FromWorld(1, Pin(20.5, 5.5))],
        20: [Pause()], 21: [FromWorld(1, Grab(12.5, 8.5)), Drag(5.0, 5.0), Step()], 22: [Release(), Pause(False)],
        25: [Restart()], 30: [Kick("left")], 35: [SwitchScene("rope")], 38: [Kick("right")],
        40: [SetParam("gravity", 40.0)],
    }
    for frame in range(1, 50):
        for item in script.get(frame, ()):
            loop.push(item)
        loop.tick()
        a, b = positions(loop)
        assert a == b, frame
        assert loop.sessions[0].world.held == loop.sessions[1].world.held
        assert loop.sessions[0].world.pinned_flags() == loop.sessions[1].world.pinned_flags()
    assert divergence(loop.sessions[0].world, loop.sessions[1].world) == Divergence(0.0, 0.0)
    assert loop.sessions[1].scene == "rope" and loop.sessions[1].params.gravity == 40.0


def test_a_grab_on_b_holds_the_point_nearest_in_b_in_both_worlds():
    loop = compare_loop("rope")
    loop.push(FromWorld(1, SetParam("gravity", 80.0)))
    for _ in range(15):
        loop.tick()
    a, b = loop.sessions
    end = len(b.world.xs) - 1  # the rope's free end has fallen further in B
    x, y = b.world.xs[end], b.world.ys[end]
    assert a.nearest(x, y) != end
    loop.push(FromWorld(1, Grab(x, y)))
    loop.tick(step=False)
    assert a.world.held == b.world.held == end


def test_a_parameter_from_one_world_changes_only_that_world():
    loop = compare_loop("square")
    loop.push(FromWorld(1, SetParam("damping", 0.5)))
    loop.push(FromWorld(0, SetParam("bounce", 0.5)))
    loop.tick(step=False)
    a, b = loop.sessions
    assert (a.params.damping, a.params.bounce) == (0.99, 0.5)
    assert (b.params.damping, b.params.bounce) == (0.5, 1.25)
    loop.push(FromWorld(1, ResetAll()))
    loop.tick(step=False)
    assert b.overrides == {} and a.overrides == {"bounce": 0.5}


def test_copy_gives_the_other_world_every_parameter_without_a_restart():
    loop = compare_loop("rope")
    loop.push(FromWorld(1, SetParam("damping", 0.9)))
    loop.push(FromWorld(0, SetParam("gravity", 12.0)))
    for _ in range(10):
        loop.tick()
    moved = positions(loop)
    loop.push(CopyParams(0))
    loop.tick(step=False)
    a, b = loop.sessions
    assert b.params == a.params and b.overrides == {"gravity": 12.0}
    assert positions(loop) == moved
    loop.push(FromWorld(1, SetParam("bounce", 0.5)))
    loop.push(CopyParams(1))
    loop.tick(step=False)
    assert a.overrides == {"gravity": 12.0, "bounce": 0.5}


def test_swap_exchanges_worlds_and_parameters():
    loop = compare_loop("square")
    loop.push(FromWorld(1, SetParam("gravity", 50.0)))
    loop.tick()
    a, b = loop.sessions
    loop.push(Swap())
    loop.tick(step=False)
    assert loop.sessions == [b, a]
    assert loop.sessions[0].params.gravity == 50.0


@pytest.mark.parametrize("keep", [0, 1])
def test_compare_off_keeps_the_world_asked_for(keep):
    loop = compare_loop("square")
    loop.push(FromWorld(1, SetParam("gravity", 50.0)))
    loop.tick()
    kept = loop.sessions[keep]
    loop.push(CompareOff(keep))
    frame = loop.tick()
    assert loop.sessions == [kept] and len(frame.rows) == 1


def test_the_compare_inputs_read_back_from_their_text():
    loop = compare_loop("square")
    for item in (FromWorld(1, SetParam("damping", 0.5)), FromWorld(1, Grab(10.5, 5.25)), Release(),
                 FromWorld(0, Pin(20.0, 5.0)), CopyParams(1), Swap(), CompareOff(1)):
        loop.push(item)
        loop.tick()
    text = write(loop.log)
    assert text.startswith("1 compare on\n1 restart\n1 B param damping 0.5\n2 B grab 10.5 5.25\n")
    assert "4 A pin 20.0 5.0\n5 copy B\n6 swap\n7 compare off B\n" in text
    assert read(text) == loop.log


def test_different_gravity_diverges_by_what_a_direct_computation_says():
    loop = compare_loop("square")
    loop.push(FromWorld(1, SetParam("gravity", 50.0)))
    for _ in range(6):  # still falling: B ahead by more than a cell
        loop.tick()
    a, b = loop.sessions
    result = divergence(a.world, b.world)
    distances = [math.dist(p, q) for p, q in zip(a.world.positions(), b.world.positions())]
    assert result.max == max(distances) > 1.0
    assert result.mean == pytest.approx(sum(distances) / 4, rel=1e-12)


def test_enter_leave_copy_and_swap_do_nothing_out_of_place():
    sessions = [Session("square")]
    compare.copy(sessions, 0)
    compare.swap(sessions)
    compare.leave(sessions, 1)
    assert len(sessions) == 1
    compare.enter(sessions)
    compare.enter(sessions)
    assert len(sessions) == 2
