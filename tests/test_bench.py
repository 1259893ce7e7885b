"""The benchmark's yardsticks do the work they claim to measure."""

from __future__ import annotations

import pytest

from physics import SCENES, Params, World
from physics import bench
from physics.bench import PILE_POINTS, cloth_world, literal_copy, pile_world, straight_line_frame


def lists(world: World) -> list[list[float]]:
    return [list(world.xs), list(world.ys), list(world.old_xs), list(world.old_ys)]


def thrown(world: World, vx: float) -> World:
    """The world with every free point moving vx cells a frame sideways."""
    world.params = world.params.replace(kick=abs(vx))
    world.kick(1 if vx > 0 else -1)
    return world


def touched(world: World) -> set[str]:
    """Which of the floor and walls some point is on."""
    return {name for name, on in (("floor", max(world.ys) == world.floor),
                                  ("right", max(world.xs) == world.right),
                                  ("left", min(world.xs) == 0.0)) if on}


@pytest.mark.parametrize("build, vx, bounds_hit", [
    (SCENES["square"], 3.0, {"floor", "right"}),
    (SCENES["square"], -3.0, {"floor", "left"}),
    (lambda: cloth_world(10, 8), 6.0, {"left", "right"}),
], ids=["square-right", "square-left", "pinned-cloth"])
def test_straight_line_frame_is_the_worlds_classic_frame_exactly(build, vx, bounds_hit):
    world = thrown(build(), vx)
    frame = straight_line_frame(world)
    state = lists(world)
    hit: set[str] = set()
    for _ in range(300):
        frame(*state)
        world.step()
        assert state == lists(world)
        hit |= touched(world)
    assert hit == bounds_hit


def crumpled_square(iterations: int) -> World:
    world = SCENES["square"](Params(iterations=iterations))
    world.xs[2] = world.old_xs[2] = world.xs[2] + 3.0
    return world


def test_straight_line_frame_runs_the_worlds_iteration_count():
    few, many = crumpled_square(1), crumpled_square(20)
    state_few, state_many = lists(few), lists(many)
    straight_line_frame(few)(*state_few)
    straight_line_frame(many)(*state_many)
    few.step()
    many.step()
    assert (state_few, state_many) == (lists(few), lists(many))
    assert state_few != state_many


@pytest.mark.parametrize("change", [{"substeps": 2}, {"compliance": 0.01}, {"classic_bounce": 0}])
def test_straight_line_frame_refuses_what_it_does_not_model(change):
    with pytest.raises(ValueError, match="classic frame"):
        straight_line_frame(SCENES["square"](Params(**change)))


def test_literal_copy_has_the_worlds_points_pins_sticks_and_bounds():
    world = cloth_world(6, 4)
    port = literal_copy(world)
    index = {id(p): i for i, p in enumerate(port.points)}
    assert [(p.x, p.y) for p in port.points] == world.positions()
    assert [p.is_pinned for p in port.points] == world.pinned_flags()
    assert [(index[id(s.p1)], index[id(s.p2)]) for s in port.sticks] == world.sticks()
    assert (port.width, port.height) == (world.right, world.floor)


def test_the_bench_piles_are_the_pile_scene_widened_to_the_points_asked_for():
    piles = [pile_world(points) for points in PILE_POINTS]
    for points, world in zip(PILE_POINTS, piles):
        assert abs(world.point_count - points) <= 0.05 * points
        assert world.height == SCENES["pile"]().height      # as deep a fall and heap
        assert world.body_count > points / 4 - 1            # squares and triangles
    assert [w.width for w in piles] == sorted(w.width for w in piles)


def test_the_largest_cloth_search_finds_the_last_world_within_the_budget(monkeypatch):
    # A stand-in cost: half a millisecond a row of world, so 60 fps (16.7 ms)
    # holds 33 rows and not 34.
    monkeypatch.setattr(bench, "hanging_cloth", lambda width, height: World(width, height))
    monkeypatch.setattr(bench, "steady_ms", lambda world, frames: (world.height * 0.5,) * 3)
    world, (median, _, _) = bench.largest_cloth_at(60, frames=1)
    assert (world.width, world.height, median) == (66, 33, 16.5)


def test_the_timed_cloth_hangs_untorn_in_one_piece_and_a_torn_one_is_refused():
    world = bench.hanging_cloth(40, 20)
    median, fastest, slowest = bench.steady_ms(world, frames=5, repeats=3)
    assert 0.0 < fastest <= median <= slowest
    assert world.point_count == SCENES["cloth"](width=40, height=20).point_count
    torn = bench.hanging_cloth(40, 20)
    torn.params = torn.params.replace(tear=0.0001)
    with pytest.raises(RuntimeError, match="tore"):
        bench.steady_ms(torn, frames=2, repeats=1)


def test_mash_kicks_up_and_left_as_many_times_as_asked_before_each_frame():
    world = World(400, 400, Params(gravity=0.0, damping=1.0, kick=2.0))
    point = world.add_point(200.0, 200.0)
    seconds = bench.mash(world, frames=2, kicks=3)
    assert len(seconds) == 2
    # 3 kicks of 2 cells a frame each way before the first frame (6 cells a
    # frame), 3 more before the second (12).
    assert world.xs[point] == pytest.approx(200.0 - 6.0 - 12.0)
    assert world.ys[point] == pytest.approx(200.0 - 6.0 - 12.0)
