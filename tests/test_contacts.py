"""Contacts: bodies against bodies and obstacles, the swept test, friction."""

from __future__ import annotations

import math
import random

import pytest

from physics import SCENES, Params, World
from physics.bench import DRAGS, drag_through_pile, mash
from physics.metrics import inside_convex, kinetic_energy, measure, points_inside_other_bodies
from physics.params import SPECS_BY_NAME
from physics.scenes import add_cloth, layout_pile

SETTLED = Params(bounce=0.2, classic_bounce=0)


def add_square(world: World, x: float, y: float, side: float, angle: float = 0.0,
               pinned: bool = False) -> list[int]:
    """A braced square with its first corner at (x, y), turned by `angle`."""
    c, s = math.cos(angle), math.sin(angle)
    points = [world.add_point(x + dx * c - dy * s, y + dx * s + dy * c, pinned=pinned)
              for dx, dy in ((0, 0), (side, 0), (side, side), (0, side))]
    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)):
        world.add_stick(points[a], points[b])
    return points


def centre(world: World, points: list[int]) -> tuple[float, float]:
    return (sum(world.xs[i] for i in points) / len(points), sum(world.ys[i] for i in points) / len(points))


# -- bodies -------------------------------------------------------------------------


def test_bodies_are_the_groups_joined_by_sticks():
    world = World(40, 20)
    add_square(world, 2, 2, 3)
    lone = world.add_point(30, 2)
    add_square(world, 10, 2, 3)
    assert world.bodies() == [0, 0, 0, 0, 1, 2, 2, 2, 2]
    assert world.body_count == 3
    world.add_stick(lone, 5)
    assert world.bodies() == [0, 0, 0, 0, 1, 1, 1, 1, 1]
    assert world.body_count == 2


def test_a_torn_stick_splits_its_body():
    world = World(40, 20, Params(gravity=0.0, tear=0.5))
    pin = world.add_point(10, 10, pinned=True)
    end = world.add_point(14, 10)
    world.add_stick(pin, end)
    assert world.body_count == 1
    world.grab(end)
    world.drag_to(30, 10)
    world.step()
    assert world.broken == 1
    assert world.bodies() == [0, 1]


def test_one_body_and_no_obstacles_adds_nothing_to_the_relaxation():
    # The hot path of the original's square, the cloth and the other first
    # scenes: no contact pass at all, so it costs nothing.
    for name in ("square", "rope", "cloth", "bridge"):
        assert SCENES[name]()._extra_solvers() == []
    assert SCENES["square"](Params(self_collision=1))._extra_solvers() != []


# -- body against body ------------------------------------------------------------------


def test_a_square_dropped_on_another_rests_on_top():
    world = World(40, 20, SETTLED)
    low = add_square(world, 15, 12, 6)
    high = add_square(world, 16, 2, 5)
    for _ in range(600):
        world.step()
    top_of_low = min(world.ys[i] for i in low)
    assert max(world.ys[i] for i in high) < top_of_low
    assert max(world.ys[i] for i in high) == pytest.approx(top_of_low - world.params.radius, abs=0.05)
    assert max(world.strains()) < 0.1


def test_without_collisions_bodies_pass_through_each_other():
    world = World(40, 20, SETTLED.replace(collisions=0))
    low = add_square(world, 15, 12, 6)
    high = add_square(world, 16, 2, 5)
    for _ in range(600):
        world.step()
    assert max(world.ys[i] for i in high) == world.floor
    assert max(world.ys[i] for i in low) == world.floor


# -- bodies against the bounds ----------------------------------------------------------


@pytest.mark.parametrize("kick", [2.0, 5.0])
def test_a_heap_kicked_into_the_wall_stops_against_it_uncrushed(kick: float):
    # The bounds put each point back on its own, and the swept test between
    # bodies saw no crossing, all of them having moved alike: one kick at
    # the defaults flattened the heap's right side onto the wall, 85% strain,
    # a point left inside another body for good.
    world = SCENES["pile"](SCENES["pile"].params().replace(kick=kick))
    for _ in range(200):
        world.step()
    world.kick(1)
    worst = 0.0
    for _ in range(400):
        world.step()
        worst = max(worst, max(world.strains()))
    assert worst < 0.25
    assert max(world.strains()) < 0.1
    assert points_inside_other_bodies(world) == 0


def test_a_stack_kicked_twice_into_the_wall_keeps_its_squares_apart():
    # Before the swept test against the bounds: 72% strain after the kicks.
    world = SCENES["stack"]()
    worst = 0.0
    for frame in range(400):
        if frame in (99, 100):
            world.kick(1)
        world.step()
        worst = max(worst, max(world.strains()))
        assert points_inside_other_bodies(world) == 0
    assert worst < 0.25


def wall_rebound(company: str, kick: float, vertical: bool, bounce: float = 0.5) -> tuple[float, float]:
    """A square of side 4 kicked at the right wall (or, `vertical`, the
    floor) with no gravity, alone or in `company`: "beside" (a second
    square kicked with it, half a cell off its side), "far" (a body at rest
    far away). Its rebound speed over impact speed, and the worst strain."""
    world = World(80, 60, Params(classic_bounce=0, bounce=bounce, wall_bounce=bounce, gravity=0.0, kick=kick,
                                 substeps=2, iterations=10, radius=0.3))
    x, y = (30.0, world.floor - 14) if vertical else (world.right - 14, 30.0)
    square = add_square(world, x, y, 4)
    if company == "beside":
        add_square(world, x + 4.5, y, 4) if vertical else add_square(world, x, y + 4.5, 4)
    world.kick(1, vertical)
    if company == "far":
        place(world, add_square(world, 2, 2, 2)[0], 2, 2)
    position = world.ys if vertical else world.xs
    bound = world.floor if vertical else world.right
    worst = 0.0
    while max(position[i] for i in square) < bound - 0.5:
        world.step()
    for _ in range(3):
        world.step()
    before = centre(world, square)[vertical]
    for _ in range(5):
        world.step()
        worst = max(worst, max(world.strains()))
    after = centre(world, square)[vertical]
    return (before - after) / 5 / kick, worst


@pytest.mark.parametrize("vertical", [False, True], ids=["wall", "floor"])
@pytest.mark.parametrize("kick", [5.0, 10.0])
@pytest.mark.parametrize("bounce", [0.5, 1.0])
def test_a_body_near_others_rebounds_off_a_bound_as_its_bounce_says(bounce: float, kick: float, vertical: bool):
    # The swept test stops a body at the bound it would have crossed; its
    # speed as it hit is kept and bounced, so that it rebounds as a lone
    # point does (`bounce` times its speed, less damping), not dead: stopped
    # and no more, it rebounded at a tenth of that. Alone, with only the
    # bounds, a square rebounds slower still at low speeds, and at kick 10
    # is turned inside out (the bounds flatten it, 78% strain).
    alone, _ = wall_rebound("alone", kick, vertical, bounce)
    lone_point = bounce * Params().damping ** 8
    for company in ("beside", "far"):
        rebound, worst = wall_rebound(company, kick, vertical, bounce)
        assert rebound == pytest.approx(lone_point, rel=0.05), company
        assert rebound >= alone - 0.01, company
        assert worst < 0.05, company


@pytest.mark.parametrize("speed", [20.0, 60.0, World.MAX_SPEED])
@pytest.mark.parametrize("substeps", [1, 4])
def test_a_square_kicked_hard_into_a_pinned_wall_of_sticks_does_not_pass_through(speed: float, substeps: int):
    world = World(60, 20, SETTLED.replace(kick=20.0, substeps=substeps))
    square = add_square(world, 5, 10, 4)
    wall = [world.add_point(30, y, pinned=True) for y in range(2, 19, 2)]
    for a, b in zip(wall, wall[1:]):
        world.add_stick(a, b)
    if speed == 20.0:
        world.kick(1)       # `kick` at its maximum
    else:
        for i in square:
            world.old_xs[i] = world.xs[i] - speed / substeps
    for _ in range(200):
        world.step()
        assert max(world.xs[i] for i in square) <= 30.0 - world.params.radius + 0.01
    assert max(world.strains()) < 0.05  # and it kept its shape


@pytest.mark.parametrize("substeps", [1, 4])
def test_a_square_thrown_diagonally_at_max_speed_into_a_pinned_wall_does_not_pass_through(substeps: int):
    # Thrown at MAX_SPEED each way, the square crosses many grid cells a
    # substep both ways, and the pinned wall, still, moves that far against
    # it: the broad phase must still pair them wherever they meet.
    world = World(400, 400, Params(gravity=0.0, damping=1.0, classic_bounce=0, substeps=substeps))
    square = add_square(world, 100, 100, 4)
    wall = [world.add_point(200 + t, 200 - t, pinned=True) for t in range(-30, 31, 2)]
    for a, b in zip(wall, wall[1:]):
        world.add_stick(a, b)
    for i in square:
        world.old_xs[i] = world.xs[i] - World.MAX_SPEED / substeps
        world.old_ys[i] = world.ys[i] - World.MAX_SPEED / substeps
    crossed = False
    for _ in range(20):
        world.step()
        # The wall is the line x + y = 400: a point a radius short of it has x + y below this.
        assert max(world.xs[i] + world.ys[i] for i in square) <= 400 - world.params.radius * math.sqrt(2) + 0.01
        crossed |= min(world.xs[i] + world.ys[i] for i in square) > 300
    assert crossed     # it did reach the wall
    assert max(world.strains()) < 0.05


def test_a_point_thrown_at_max_speed_at_a_moving_square_is_caught():
    world = World(400, 40, Params(gravity=0.0, damping=1.0, classic_bounce=0))
    square = add_square(world, 200, 10, 6)
    bullet = world.add_point(100, 13)
    world.old_xs[bullet] = 100 - World.MAX_SPEED
    for i in square:
        world.old_xs[i] = world.xs[i] + 3.0   # the square comes to meet it
    for _ in range(5):
        world.step()
        assert world.xs[bullet] < min(world.xs[i] for i in square)


def place(world: World, i: int, x: float, y: float) -> None:
    """Put point i at (x, y), at rest."""
    world.xs[i] = world.old_xs[i] = x
    world.ys[i] = world.old_ys[i] = y


def bar_and_point(x: float, y: float) -> World:
    """A pinned bar from (10, 10) to (20, 10), and a free point of another
    body at (x, y), at rest, with no gravity: only the contact moves it."""
    world = World(40, 20, Params(gravity=0.0, classic_bounce=0))
    world.add_stick(world.add_point(10, 10, pinned=True), world.add_point(20, 10, pinned=True))
    world.add_point(x, y)
    return world


SQUARE = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]


@pytest.mark.parametrize("point, corners, inside", [
    ((2.0, 2.0), SQUARE, True), ((2.0, 2.0), SQUARE[::-1], True), ((5.0, 2.0), SQUARE, False),
    ((2.0, 0.0), SQUARE, False), ((4.0, 4.0), SQUARE, False),
    # A triangle crushed flat on the floor, and points lying on the floor
    # beside it and between its corners: taken as inside, the pile at one
    # pass seemed to keep 242 points inside other bodies after 300 frames; none was.
    ((9.0, 18.0), [(2.0, 18.0), (3.5, 18.0), (8.0, 18.0)], False),
    ((3.0, 18.0), [(2.0, 18.0), (3.5, 18.0), (8.0, 18.0)], False)],
    ids=["inside", "inside-other-way-round", "outside", "on-an-edge", "on-a-corner", "beside-a-flat-body",
         "in-a-flat-body"])
def test_a_point_is_inside_a_body_only_strictly_within_its_outline(point, corners, inside):
    assert inside_convex(point, corners) is inside


@pytest.mark.parametrize("dx, dy", [(2.0, 2.0), (0.5, 2.0), (2.0, 0.4), (3.7, 3.7)],
                         ids=["centre", "near-left", "near-top", "corner"])
def test_a_point_placed_inside_a_square_is_pushed_out_by_its_nearest_side(dx: float, dy: float):
    # Its side of each of the square's sticks was the side it started on,
    # inside: it stayed in for good.
    world = World(40, 20, SETTLED.replace(friction=0.5))
    square = add_square(world, 10, world.floor - 4, 4)
    point = world.add_point(10 + dx, world.floor - 4 + dy)
    for _ in range(100):
        world.step()
    corners = [world.positions()[i] for i in square]
    assert not inside_convex(world.positions()[point], corners)
    x, y = world.positions()[point]
    # Moved out, not thrown out (pushed out at once, it was thrown across
    # the box): it lies by the square.
    assert min(world.xs[i] for i in square) - 1.0 < x < max(world.xs[i] for i in square) + 1.0
    assert y > min(world.ys[i] for i in square) - 1.0
    assert max(world.strains()) < 0.1


def test_bodies_left_inside_each_other_while_collisions_were_off_come_apart():
    # Each point comes out by the edge nearest it: here the top edge of
    # the one below. (Sunk deeper than it is from a side, it comes out by
    # the side, and the two end side by side.)
    world = World(40, 20, SETTLED.replace(collisions=0))
    low = add_square(world, 15, 12, 6)
    high = add_square(world, 16.5, 6, 3)
    while max(world.ys[i] for i in high) < 13.0:        # a cell into the other
        world.step()
    assert points_inside_other_bodies(world) == 2
    world.params = world.params.replace(collisions=1)
    for _ in range(300):
        world.step()
    assert points_inside_other_bodies(world) == 0
    assert max(world.ys[i] for i in high) < min(world.ys[i] for i in low)     # on top of it
    assert max(world.strains()) < 0.1


def test_two_squares_crushed_to_one_spot_stay_finite():
    # Every edge of both outlines of no length: the parting of sunk bodies
    # found no axis, took an infinite depth and made every point NaN (the
    # pile at the table's falling-up corner, radius 3 at one pass).
    world = SCENES["pile"]()
    world.step()
    points = world.body_points()
    # Two bodies crushed onto one spot, and a third sunk into a fourth, so
    # that sunk bodies are parted (`_separate`).
    for p in points[0] + points[1]:
        world.xs[p] = world.old_xs[p] = 10.0
        world.ys[p] = world.old_ys[p] = 10.0
    into, sunk = points[2], points[3]
    dx = sum(world.xs[p] for p in into) / len(into) - sum(world.xs[p] for p in sunk) / len(sunk) + 0.2
    dy = sum(world.ys[p] for p in into) / len(into) - sum(world.ys[p] for p in sunk) / len(sunk) + 0.1
    for p in sunk:
        world.xs[p] += dx
        world.old_xs[p] += dx
        world.ys[p] += dy
        world.old_ys[p] += dy
    assert points_inside_other_bodies(world) > 0
    world.step()
    assert world.is_finite()


@pytest.mark.parametrize("name, off", [("pile", 50), ("pile", 100), ("stack", 100)])
def test_a_heap_that_fell_through_itself_while_collisions_were_off_comes_apart_and_rests(name: str, off: int):
    # Collisions off, the bodies fall through each other onto the same
    # spots; turned on, they used to stay sunk into each other: held point
    # by point to sides that contradicted each other or the floor (a point
    # kept under a square lying on the floor), the pile after 100 frames
    # off ended with 13 points inside other bodies, 28% strain and a
    # kinetic energy of 1e3 for ever; the stack, its squares interlocked
    # like stars, no corner inside, at 25% strain. Parted as whole bodies
    # they come apart and lie still.
    world = SCENES[name]()
    world.params = world.params.replace(collisions=0)
    for _ in range(off):
        world.step()
    assert points_inside_other_bodies(world) > 0
    world.params = world.params.replace(collisions=1)
    for _ in range(300):
        world.step()
    assert points_inside_other_bodies(world) == 0
    assert max(world.strains()) < 0.1
    assert kinetic_energy(world) < 0.01


@pytest.mark.parametrize("radius", [0.25, 0.3, 0.4, 0.6, 1.0])
def test_a_pile_crushed_at_one_pass_comes_apart_when_the_passes_are_raised(radius: float):
    # At 1 substep of 1 pass the heap's weight crushes its bodies (a soft
    # solve: that is what one pass does). Given back the scene's 2 x 10,
    # the heap stayed tangled for good: a point left deep past a stick it
    # was kept beside (it had gone round the stick's end) was pushed back
    # the whole way, through other bodies: 40 points inside, 147% strain, a
    # kinetic energy of 2.5e4 at a radius of 0.6, and 5.8e4 at 1. Without
    # the scene's shape keeping, at radii of 0.25 to 0.4 a square stayed
    # crushed flat on the floor (67% to 82% strain), its sticks all along it.
    scene = SCENES["pile"]
    world = scene(params=scene.params().replace(radius=radius, substeps=1, iterations=1))
    for _ in range(250):
        world.step()
    world.params = scene.params().replace(radius=radius)
    for _ in range(400):
        world.step()
    assert points_inside_other_bodies(world) == 0
    assert max(world.strains()) < 0.15
    assert kinetic_energy(world) < 1.0


@pytest.mark.parametrize(("iterations", "substeps"), [(3, 1), (1, 2)])
def test_a_pile_of_wide_points_at_few_passes_without_friction_is_not_thrown_about(iterations: int,
                                                                                   substeps: int):
    # At a radius of 1, a heap crushed at few passes leaves points across
    # other bodies' sticks; pushed back the whole way in one sweep, they
    # threw it about for good: a mean kinetic energy of 5,400 (3 passes) and
    # 8,300 (2 substeps of 1) over frames 400 to 600, the median of 6 runs,
    # points flying a cell or two a frame. Capped (`DEEPEST_PUSH`): 2 and 6.
    scene = SCENES["pile"]
    world = scene(params=scene.params().replace(radius=1.0, friction=0.0, iterations=iterations,
                                                substeps=substeps))
    for _ in range(400):
        world.step()
    energies = []
    for _ in range(200):
        world.step()
        energies.append(kinetic_energy(world))
    assert sum(energies) / len(energies) < 50.0
    assert points_inside_other_bodies(world) == 0


def test_a_pile_of_wide_points_at_five_passes_settles_rather_than_blowing_up():
    # A radius of 3 cells, at 5 passes: one sweep of contacts pushed a
    # point 13 cells (on through the body it was kept out of, to a stick
    # it had gone round), and the heap flew apart in its fourth frame:
    # kinetic energy 8e5, 660% strain, points thrown 20 cells above the view.
    scene = SCENES["pile"]
    world = scene(params=scene.params().replace(radius=3.0, iterations=5))
    for _ in range(300):
        world.step()
    assert points_inside_other_bodies(world) == 0
    assert max(world.strains()) < 0.6
    assert kinetic_energy(world) < 1.0
    assert min(world.ys) > 0.0


def test_a_pile_kicked_about_ninety_times_is_left_with_no_bodies_interlocked():
    # Kicked at random every third frame, 90 times, the pile had three
    # bodies sunk into each other like stars (one point inside another
    # body, 63% strain, a kinetic energy of 96 that stayed) 300 frames
    # after the last kick: found by a point inside another body, they are
    # parted whole.
    rnd = random.Random(6)
    world = SCENES["pile"]()
    for _ in range(60):
        world.step()
    for _ in range(90):
        world.kick(*rnd.choice([(1, False), (-1, False), (-1, True)]))
        for _ in range(3):
            world.step()
    for _ in range(300):
        world.step()
    assert points_inside_other_bodies(world) == 0
    assert max(world.strains()) < 0.15
    assert kinetic_energy(world) < 1.0


def test_a_pile_mashed_up_and_left_thirty_times_a_frame_settles_with_no_bodies_interlocked():
    # Keys mashed in the app: 30 kicks each of Up and Left before a frame,
    # five frames running, throw the heap at 150 cells a frame each way
    # (past MAX_SPEED) into the left wall and up towards the ceiling, the
    # bodies stopped at the wall meeting those still coming at full speed.
    world = SCENES["pile"]()
    for _ in range(100):
        world.step()
    mash(world, frames=5, kicks=30)
    for _ in range(300):
        world.step()
    assert points_inside_other_bodies(world) == 0
    assert max(world.strains()) < 0.15
    assert kinetic_energy(world) < 1.0


def test_a_point_left_across_a_stick_is_pushed_back_out_the_way_it_came():
    # The frame ended with the contact unresolved (the iterations ran out):
    # the point, resting on the bar from above, was left 0.2 below its line.
    # Decided afresh, its side would be below, and it would be pushed on
    # through; it is remembered, and the point goes back on top.
    world = bar_and_point(15, 9.5)
    world.step()
    assert world.ys[2] == pytest.approx(9.5)
    place(world, 2, 15, 10.2)
    world.step()
    assert world.ys[2] == pytest.approx(9.5)


def test_a_point_may_go_round_a_free_end_to_the_other_side():
    # Above the bar, then beyond its free right end (still above its line),
    # then under it: the side beyond a free end is not kept, so under the bar
    # it stays, clear of it, untouched.
    world = bar_and_point(19.5, 9.4)
    for x, y in ((19.5, 9.4), (20.7, 9.9), (19.5, 10.6)):
        place(world, 2, x, y)
        world.step()
        assert (world.xs[2], world.ys[2]) == pytest.approx((x, y))


def test_the_sides_kept_last_only_while_the_pair_does():
    world = bar_and_point(15, 9.5)
    world.step()
    assert list(world.contact_sides.values()) == [-1.0]     # above the bar (y grows down)
    place(world, 2, 15, 2)      # far from the bar: the pair is gone
    world.step()
    assert world.contact_sides == {}
    place(world, 2, 15, 9.5)
    world.step()
    assert world.contact_sides
    world.params = world.params.replace(collisions=0)
    world.step()
    assert world.contact_sides == {}


def test_dragging_one_body_into_another_pushes_it():
    world = World(40, 20, SETTLED)
    pusher = add_square(world, 4, 14, 4)
    pushed = add_square(world, 12, 14, 4)
    start = centre(world, pushed)[0]
    world.grab(pusher[1])
    for k in range(40):
        world.drag_to(8 + k * 0.3, world.ys[pusher[1]])
        world.step()
    assert centre(world, pushed)[0] > start + 5
    assert min(world.xs[i] for i in pushed) >= max(world.xs[i] for i in pusher) + world.params.radius - 0.05


@pytest.mark.parametrize("radius", [0.3, 0.6])
@pytest.mark.parametrize("name", DRAGS)
def test_a_drag_through_the_whole_heap_leaves_no_point_inside_another_body(name: str, radius: float):
    # Held rigidly, pulled through the pile, the held point used to wedge
    # bodies into each other and stick in the heap (along the floor: 241
    # points inside while held, 265 once let go, the held point 8.7 cells
    # from the cursor, bodies strained 189%); moved a radius a substep, it
    # still crushed the bodies jammed against the right wall when pushed
    # slowly into them ("slow": one point 0.3 inside) and trailed the cursor
    # by up to 12.5 cells. Moved HELD_STEP a substep, it trailed by 5.8 to
    # 8 cells; with twice the substeps in frames it has fallen 2 cells
    # behind with bodies in its way, by 1.8 to 2.4 (1.9 to 2.7 since the
    # floor no longer bounces the bodies the heap presses into it).
    result = drag_through_pile(DRAGS[name], SCENES["pile"].params().replace(radius=radius))
    assert (result.held_inside, result.let_go_inside) == (0, 0)
    # Out of the heap, it is on the cursor again, but for bodies carried up
    # with it that wedge between it and the left wall, 4 cells off, and press
    # it off by a little (right to left: 0.0003 at a radius of 0.3, 0.007
    # at 0.65; it was 8.7 when a drag wedged the held point in the heap).
    assert result.miss < 0.01
    assert result.strain < 0.2
    if DRAGS[name].steady:
        assert result.trail < 2.8


def test_a_held_point_follows_the_cursor_exactly_where_nothing_is_near():
    world = SCENES["pile"]()
    for _ in range(100):
        world.step()
    held = world.nearest_point(2, 14, 3.0)
    world.grab(held)
    world.drag_to(2, 2)
    for _ in range(30):
        world.step()                # out of the heap, a radius a frame
    assert world.positions()[held] == (2.0, 2.0)
    for x in (12.0, 25.0, 36.0, 4.0):     # far above the heap, in long jumps
        world.drag_to(x, 2.0)
        world.step()
        assert world.positions()[held] == (x, 2.0)


@pytest.mark.parametrize("radius", [0.2, 0.5])
def test_near_another_body_a_held_point_moves_at_most_a_radius_and_held_step_a_substep(radius: float):
    world = World(40, 20, SETTLED.replace(substeps=2, gravity=0.0, radius=radius))
    pusher = add_square(world, 4, 14, 4)
    add_square(world, 12, 14, 4)
    world.grab(pusher[1])
    world.drag_to(9, 14)
    world.step()
    step = min(radius, World.HELD_STEP)
    assert world.xs[pusher[1]] == pytest.approx(8 + 2 * step)
    assert world.old_xs[pusher[1]] == pytest.approx(8 + step)
    # Over PLOW_BEHIND cells behind the hand, a frame takes twice its substeps,
    # each as short; the speed it keeps is measured in the frame's own substeps.
    world.drag_to(20, 14)
    world.step()
    more = 2 * World.PLOW_SUBSTEPS
    assert world.xs[pusher[1]] == pytest.approx(8 + (2 + more) * step)
    assert world.old_xs[pusher[1]] == pytest.approx(8 + (2 + more) * step - World.PLOW_SUBSTEPS * step)


def test_self_collision_keeps_a_body_off_its_own_sticks():
    def bob_height(self_collision: int) -> float:
        world = World(40, 20, SETTLED.replace(self_collision=self_collision))
        left = world.add_point(10, 10, pinned=True)
        right = world.add_point(30, 10, pinned=True)
        top = world.add_point(20, 2, pinned=True)
        bob = world.add_point(20, 6)
        world.add_stick(left, right)   # a bar,
        world.add_stick(left, top)     # joined to the pin the bob hangs from
        world.add_stick(top, bob, "rope", length=10.0)  # by a slack rope: one body
        for _ in range(200):
            world.step()
        return world.ys[bob]

    assert bob_height(0) == pytest.approx(12.0, abs=0.05)  # hangs through its bar
    assert bob_height(1) == pytest.approx(10.0 - 0.5, abs=0.05)  # rests on it


def test_a_cloth_kicked_with_self_collision_does_not_tear():
    # One substep: the kick moves every free point 5 cells in it and swings
    # the sticks by the pins round, till the relaxation puts most of it back.
    # Judged on that motion, the sides of the points near those sticks were
    # wrong once it had, and the contacts pushed them through: 129 sticks torn.
    world = SCENES["cloth"]()
    world.params = world.params.replace(self_collision=1)
    for _ in range(60):
        world.step()
    world.kick(1)
    for _ in range(10):
        world.step()
    assert world.broken == 0


def flap_over_its_own_sheet(self_collision: int) -> tuple[World, list[int], list[int]]:
    """A sheet pinned flat at y = 12 and, one body with it by a slack rope,
    a free flap of cloth above it: one body folded over itself. With a
    little friction: the flap's cells fold flat as it lands, as a cloth's
    do (`World.SELF_REACH`), and without any it slid off the sheet's end."""
    world = World(40, 20, SETTLED.replace(self_collision=self_collision, friction=0.3))
    sheet = [world.add_point(8 + 2 * c, 12, pinned=True) for c in range(10)]
    for a, b in zip(sheet, sheet[1:]):
        world.add_stick(a, b)
    flap = [world.add_point(11 + 1.5 * c, 6 + 1.5 * r) for r in range(2) for c in range(6)]
    for r in range(2):
        for c in range(6):
            i = flap[r * 6 + c]
            if c < 5:
                world.add_stick(i, i + 1)
            if r == 0:
                world.add_stick(i, i + 6)
    world.add_stick(sheet[0], flap[0], "rope", length=20.0)
    return world, sheet, flap


@pytest.mark.parametrize("kick", [0.0, 5.0])
def test_self_collision_keeps_a_flap_of_cloth_on_its_own_sheet(kick: float):
    # Dropped, the flap rests on the sheet; kicked along it, it slides on it
    # and off its end (friction 0.3 takes 0.15 cells a frame off its 5 a
    # frame), never through it: a relative motion of a few cells in a
    # substep is no reason to let it in. (The swept test once stopped the
    # whole flap where its first point met the sheet: braked so, it stayed on.)
    def dropped(self_collision: int) -> tuple[float, bool]:
        """The lowest point of the flap over the sheet at the end, and
        whether one went through the sheet in a frame: from above it to
        below it, between its ends."""
        world, sheet, flap = flap_over_its_own_sheet(self_collision)
        through = False
        for frame in range(200):
            if frame == 100 and kick:
                world.params = world.params.replace(kick=kick)
                world.kick(1)
            above = [i for i in flap if 8 < world.xs[i] < 26 and world.ys[i] < 12]
            world.step()
            through |= any(8 < world.xs[i] < 26 and world.ys[i] > 12 for i in above)
        return max((world.ys[i] for i in flap if 8 < world.xs[i] < 26), default=0.0), through

    lowest, through = dropped(0)
    assert through and lowest > 12.5        # through its own sheet
    lowest, through = dropped(1)
    assert not through
    if not kick:
        assert lowest < 12 - 0.4            # resting on it


@pytest.mark.parametrize("switched_on", [0, 100], ids=["from-the-start", "once-it-lies-on-the-ball"])
def test_the_drape_with_self_collision_comes_to_rest_as_it_drapes_without(switched_on: int):
    # It writhed as a blob for ever once switched on over the draped cloth
    # (strain 150-380%, kinetic energy 500-900), and from the start it lay
    # 43% strained, never still (0.39): every point was pushed off the sticks
    # of its own cells and the next ones, which the drape folds flat.
    world = SCENES["drape"]()
    for frame in range(300):
        if frame == switched_on:
            world.params = world.params.replace(self_collision=1)
        world.step()
    assert kinetic_energy(world) < 0.01
    assert max(world.strains()) < 0.25      # 20% as without self-collision


@pytest.mark.parametrize(("frame", "kicks"), [(60, 2), (60, 4), (200, 4)])
def test_the_drape_kicked_up_as_it_falls_with_self_collision_comes_unknotted(frame: int, kicks: int):
    # Kicked up as it fell, the cloth sheared into a line, landed folded
    # through itself, and lay knotted: each point held off the sticks it had
    # gone through, its own sticks stretched across them. At frame 600:
    # 260%, 281% and 63% strain; kinetic energy 42, 85 and 1e-26; 572, 729
    # and 28 far sticks crossing. Let through where they cross, its sticks
    # pull it back: 20%, 21%, 14%; 0, 0 and 23 crossings.
    world = SCENES["drape"](SCENES["drape"].params().replace(self_collision=1))
    for _ in range(frame):
        world.step()
    for _ in range(kicks):
        world.kick(-1, vertical=True)
    for _ in range(600):
        world.step()
    assert max(world.strains()) < 0.3
    assert kinetic_energy(world) < 0.01


def links_apart(world: World, fewest: int) -> list[tuple[int, int]]:
    """(point, stick) for every point and stick of one body at least
    `fewest` sticks apart."""
    joined: list[list[int]] = [[] for _ in world.xs]
    for a, b in world.sticks():
        joined[a].append(b)
        joined[b].append(a)
    apart = []
    for p in range(world.point_count):
        within = {p}
        edge = [p]
        for _ in range(fewest):
            edge = [q for e in edge for q in joined[e] if q not in within]
            within.update(edge)
        apart += [(p, k) for k, (a, b) in enumerate(world.sticks()) if a not in within and b not in within]
    return apart


def sides_beside(world: World, pairs: list[tuple[int, int]], reach: float) -> dict[tuple[int, int], bool]:
    """For each pair whose point is beside its stick within `reach`, which side."""
    xs, ys = world.xs, world.ys
    sides = {}
    for p, k in pairs:
        a, b = world.stick_a[k], world.stick_b[k]
        ex, ey = xs[b] - xs[a], ys[b] - ys[a]
        length2 = ex * ex + ey * ey
        t = ((xs[p] - xs[a]) * ex + (ys[p] - ys[a]) * ey) / length2
        cross = ex * (ys[p] - ys[a]) - ey * (xs[p] - xs[a])
        if 0.0 < t < 1.0 and cross * cross < reach * reach * length2:
            sides[p, k] = cross > 0.0
    return sides


def test_a_strip_of_cloth_folding_onto_itself_does_not_pass_through_itself():
    # A strip 3 points wide and 16 long, standing tipped on the floor, falls
    # over and folds onto itself: no point goes through a stick of its own
    # far along the strip, and it comes to rest. (Pushed off the sticks of
    # its own cells too, it never did: a kinetic energy of 0.09 after 300
    # frames, 37% strained.)
    world = World(40, 20, Params(bounce=0.1, classic_bounce=0, iterations=10, friction=0.3, self_collision=1))
    add_cloth(world, 3, 16, 1.5, 19.0, -8.0, pin_every=0)
    for i in range(world.point_count):
        world.xs[i] = world.old_xs[i] = world.xs[i] + 0.1 * (world.ys[i] + 8.0)
    far = links_apart(world, 6)         # 9 cells apart: beyond SELF_REACH
    last = sides_beside(world, far, 1.0)
    through = 0
    for _ in range(300):
        world.step()
        now = sides_beside(world, far, 1.0)
        through += sum(1 for pair, side in now.items() if last.get(pair, side) != side)
        last = now
    assert through == 0
    assert max(world.ys) - min(world.ys) < 10      # folded: it stood 22.5 tall
    assert kinetic_energy(world) < 0.01
    assert max(world.strains()) < 0.25


RADII = (SPECS_BY_NAME["radius"].minimum, 1.0, 2.0, SPECS_BY_NAME["radius"].maximum)


@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("raised", [False, True])
def test_a_pile_overlapping_at_its_radius_moves_apart_without_flying_apart(radius: float, raised: bool):
    # Eight bodies three cells apart: at a radius over 1 they overlap as they
    # are spawned (or as the radius is raised under them once they lie in a
    # heap). Pushed apart, that overlap became a speed: thrown, the pile at
    # a radius of 3 flew apart (a kinetic energy of 1e5 in the first frame,
    # 446% strain).
    params = SCENES["pile"].params()
    world = World(40, 20, params if raised else params.replace(radius=radius))
    layout_pile(world, 8)
    falling = 0.0
    if raised:
        for _ in range(100):
            world.step()
        world.params = world.params.replace(radius=radius)
    for _ in range(100):
        falling = max(falling, kinetic_energy(world))
        world.step()
    assert falling < 3000       # what eight bodies have falling into a heap
    assert kinetic_energy(world) < 1.0
    assert measure(world).max_strain < 0.2
    assert points_inside_other_bodies(world) == 0


# -- obstacles ----------------------------------------------------------------------------


def test_obstacles_are_numbered_and_checked():
    world = World(40, 20)
    assert world.add_circle(10, 10, 2) == 0
    assert world.add_circle(20, 10, 1.5) == 1
    assert world.add_segment(0, 5, 10, 6) == 0
    assert world.circles == [(10.0, 10.0, 2.0), (20.0, 10.0, 1.5)]
    for bad in ((1, 1, 0), (1, 1, -2), (math.nan, 1, 1), (1, 1, math.inf)):
        with pytest.raises(ValueError, match="circle"):
            world.add_circle(*bad)
    for bad in ((1, 1, 1, 1), (0, 0, math.nan, 3)):
        with pytest.raises(ValueError, match="segment"):
            world.add_segment(*bad)


def test_a_point_comes_to_rest_on_a_circle_not_in_it():
    world = World(40, 20, SETTLED)
    world.add_circle(20, 12, 3)
    world.add_point(20, 2)
    for _ in range(300):
        world.step()
    assert (world.xs[0], world.ys[0]) == pytest.approx((20, 12 - 3 - 0.5), abs=1e-6)


def test_a_point_bounces_off_a_circle():
    world = World(40, 40, Params(classic_bounce=0, bounce=0.8, gravity=0.0, damping=1.0))
    world.add_circle(20, 20, 3)
    world.add_point(20, 10)
    world.old_ys[0] = 10 - 2.0
    for _ in range(5):
        world.step()
    assert world.ys[0] < 16.5
    assert world.ys[0] - world.old_ys[0] == pytest.approx(-1.6)


@pytest.mark.parametrize("obstacle", ["circle", "segment"])
def test_a_point_at_max_speed_does_not_tunnel_through_an_obstacle(obstacle: str):
    world = World(400, 40, Params(gravity=0.0, damping=1.0, classic_bounce=0, bounce=0.0))
    if obstacle == "circle":
        world.add_circle(200, 20, 1.0)
    else:
        world.add_segment(200, 10, 200, 30)
    head_on = world.add_point(150, 20)
    glancing = world.add_point(150, 20.6)
    for i in (head_on, glancing):
        world.old_xs[i] = 150 - World.MAX_SPEED
    for _ in range(10):
        world.step()
        assert world.xs[head_on] <= 199.5 + 1e-9
        if obstacle == "circle":
            # The glancing one slides round the circle (frictionless), never into it.
            assert math.dist((world.xs[glancing], world.ys[glancing]), (200, 20)) >= 1.5 - 1e-9
        else:
            assert world.xs[glancing] <= 199.5 + 1e-9


def draped(kicks: int, vertical: bool) -> World:
    """The drape at rest over its ball, kicked up or left `kicks` times."""
    world = SCENES["drape"]()
    for _ in range(300):
        world.step()
    for _ in range(kicks):
        world.kick(-1, vertical=vertical)
    return world


@pytest.mark.parametrize("vertical", [True, False], ids=["up", "left"])
def test_a_cloth_kicked_harder_into_an_obstacle_is_not_stopped_dead(vertical: bool):
    # Its points beside the ball hit it at the start of their motion, and
    # the swept test stopped the whole cloth there: kicked once it went on,
    # twice to thirty times it was left 1.25 cells a frame up, 0.15 left.
    def speed(kicks: int) -> float:
        world = draped(kicks, vertical)
        world.step()
        return sum(math.hypot(x - ox, y - oy) for x, y, ox, oy
                   in zip(world.xs, world.ys, world.old_xs, world.old_ys)) / world.point_count
    once = speed(1)
    for kicks in (2, 5, 10, 30):
        assert speed(kicks) >= once


def test_a_cloth_kicked_up_harder_off_its_obstacle_goes_further():
    def risen(kicks: int) -> float:
        world = draped(kicks, vertical=True)
        y0 = sum(world.ys) / world.point_count
        for _ in range(5):
            world.step()
        return y0 - sum(world.ys) / world.point_count
    assert risen(10) >= risen(1) > 0.0


@pytest.mark.parametrize("iterations", [1, 3, 10])
@pytest.mark.parametrize("speed", [5.0, 10.0, 20.0, 50.0, 100.0, World.MAX_SPEED])
def test_a_cloth_thrown_down_onto_a_ball_does_not_go_through_it(speed: float, iterations: int):
    # Its points over the ball stop on it and the rest of it goes on past
    # it: their sticks pull the stopped ones after them, in one pass further
    # than the ball is wide (through it to the floor at 50 cells a frame),
    # or into the skin on its far side; at one pass, strained by its fall,
    # they pulled one resting on top of the ball through it (at 10, 20 and
    # 120 cells a frame). No point's path crosses the ball's core (a radius
    # in from its edge, which no slide round the ball cuts), nor ends a pass
    # inside the ball. Its path: each pass's end and, before a substep's
    # first, where its integration took it, unless that move went into the
    # ball, where the swept test stops it short.
    world = SCENES["drape"]()
    world.params = world.params.replace(iterations=iterations)
    (cx, cy, r), = world.circles
    core = r - world.params.radius
    for i in range(world.point_count):
        world.old_ys[i] = world.ys[i] - speed / world.params.substeps
    last = list(zip(world.xs, world.ys))
    passes = [0]
    through: list[int] = []
    inside: list[int] = []

    def watch() -> None:
        first = passes[0] % iterations == 0
        passes[0] += 1
        for i, (x, y) in enumerate(zip(world.xs, world.ys)):
            lx, ly = last[i]
            if first and not comes_within(lx, ly, world.moved_xs[i], world.moved_ys[i], cx, cy, r):
                lx, ly = world.moved_xs[i], world.moved_ys[i]
            if comes_within(lx, ly, x, y, cx, cy, core):
                through.append(i)
            if math.hypot(x - cx, y - cy) < r - 1e-9:
                inside.append(i)
            last[i] = (x, y)

    for _ in range(30):
        world.step(watch)
    assert not through and not inside


@pytest.mark.parametrize("iterations, kicked", [(1, False), (2, False), (5, True)])
def test_no_stick_of_the_drapes_cloth_cuts_into_the_ball(iterations: int, kicked: bool):
    # Only its points were kept out of the ball: at one and two passes its
    # sticks, stretched by the fall, cut into the ball up to its centre
    # (3.9 cells in, 0.8 at two passes) and the cloth slid through to the
    # floor beneath; at five, kicked up twice as it lay there, it fell back
    # through (1.2 in). The floor has the last word in a pass: at one pass
    # a stick pinched between it and the ball's underside was left 0.3 in
    # for a frame.
    world = SCENES["drape"]()
    world.params = world.params.replace(iterations=iterations)
    (cx, cy, r), = world.circles
    deepest = [0.0]

    def watch() -> None:
        xs, ys = world.xs, world.ys
        for a, b in zip(world.stick_a, world.stick_b):
            apart = distance_to_segment(cx, cy, xs[a], ys[a], xs[b], ys[b])
            deepest[0] = max(deepest[0], r - apart)

    for frame in range(300):
        if kicked and frame in (100, 101):
            world.kick(1, vertical=True)
        world.step(watch)
    assert deepest[0] < 0.5


@pytest.mark.parametrize("iterations", [1, 2])
@pytest.mark.parametrize("friction", [0.6, 1.0])
def test_the_drapes_cloth_at_few_passes_stays_over_its_ball_when_friction_holds_it(iterations: int,
                                                                                  friction: float):
    # At one pass its sticks, cutting through the ball, let it through to
    # the floor at any friction. (Below 0.6, stretched as it is, it slides
    # off the ball to one side: nothing holds a loose sheet balanced there.)
    world = SCENES["drape"]()
    world.params = world.params.replace(iterations=iterations, friction=friction)
    (cx, cy, r), = world.circles
    for _ in range(600):
        world.step()
    over = [i for i, (x, y) in enumerate(world.positions()) if abs(x - cx) < r / 2]
    assert over and all(world.ys[i] < cy for i in over)


def distance_to_segment(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0.0 else min(max(((px - ax) * dx + (py - ay) * dy) / length2, 0.0), 1.0)
    return math.hypot(ax + dx * t - px, ay + dy * t - py)


def comes_within(ax: float, ay: float, bx: float, by: float, cx: float, cy: float, reach: float) -> bool:
    """Whether the straight move from (ax, ay) to (bx, by) comes closer than
    `reach` to (cx, cy)."""
    return distance_to_segment(cx, cy, ax, ay, bx, by) < reach


def test_a_point_whose_move_ends_past_a_circles_centre_stops_at_it_not_through_it():
    # Its move ended inside the circle, which the swept test left to the
    # solve, and the solve's nearest way out was on through the far side.
    world = World(40, 20, Params(classic_bounce=0, gravity=0.0, damping=1.0, bounce=0.0))
    world.add_circle(20, 10, 3)
    p = world.add_point(12, 10)
    world.old_xs[p] = 12 - 9.0           # to 21 this frame: a cell past the centre
    for _ in range(10):
        world.step()
        assert world.xs[p] <= 20 - 3 - world.params.radius + 1e-9
        assert clear_of_obstacles(world, p)


@pytest.mark.parametrize("iterations", [1, 5])
def test_a_point_resting_on_a_circle_is_not_pulled_through_it_by_a_strained_stick(iterations: int):
    # A pass's sticks can move a point further than it moves itself: the
    # drape at one pass, strained by its fall, pulled a point resting on
    # top of the ball 8.4 cells through it to its far side in one pass.
    # The swept test looked only at the points' own motions, none moving.
    # Now it slides off round the ball's side, as a rope would.
    world = World(40, 20, Params(classic_bounce=0, gravity=0.0, damping=1.0, bounce=0.0, iterations=iterations))
    world.add_circle(20, 10, 3)
    top = world.add_point(20.2, 10 - 3 - world.params.radius)
    below = world.add_point(20.6, 19, pinned=True)
    world.add_stick(top, below, length=1.0)   # stretched 11.5 times over, across the ball
    path = [(world.xs[top], world.ys[top])]
    for _ in range(20):
        world.step(lambda: path.append((world.xs[top], world.ys[top])))
    assert len(path) == 1 + 20 * iterations
    for (ax, ay), (bx, by) in zip(path, path[1:]):
        assert not comes_within(ax, ay, bx, by, 20, 10, 3), (ax, ay, bx, by)
    assert clear_of_obstacles(world, top)
    assert world.ys[top] > 10 + 3       # round the ball and down to where it is pulled


def test_a_point_its_stick_pulls_into_a_circle_is_pushed_out_not_bounced_off():
    # Each frame the stick pulls the point a cell into the ball, and the
    # push out bounced it back at half that speed: still for ever, at a
    # speed of half a cell a frame it never moved with.
    world = World(40, 20, Params(classic_bounce=0, gravity=0.0, damping=1.0, bounce=0.5, iterations=1))
    world.add_circle(20, 10, 3)
    top = world.add_point(20, 10 - 3 - world.params.radius)
    world.add_stick(top, world.add_point(20, 12, pinned=True), length=4.5)
    for _ in range(20):
        world.step()
        assert world.ys[top] == pytest.approx(10 - 3 - world.params.radius)
    assert kinetic_energy(world) == pytest.approx(0.0, abs=1e-12)


def test_a_point_falling_onto_a_circle_still_bounces():
    world = World(40, 20, Params(classic_bounce=0, gravity=0.0, damping=1.0, bounce=0.5))
    world.add_circle(20, 10, 3)
    p = world.add_point(20, 5)
    world.old_ys[p] = 5 - 1.0           # falling a cell a frame
    for _ in range(4):
        world.step()
    assert world.ys[p] < world.old_ys[p]  # on its way back up
    assert world.old_ys[p] - world.ys[p] == pytest.approx(0.5)


def clear_of_obstacles(world: World, i: int) -> bool:
    """Whether point i is outside every circle and segment by its radius
    (less a hair for the solve's rounding)."""
    radius = world.params.radius - 1e-9
    x, y = world.xs[i], world.ys[i]
    for cx, cy, r in world.circles:
        if math.dist((x, y), (cx, cy)) < r + radius:
            return False
    for x1, y1, x2, y2 in world.segments:
        ex, ey = x2 - x1, y2 - y1
        t = min(max(((x - x1) * ex + (y - y1) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
        if math.dist((x, y), (x1 + t * ex, y1 + t * ey)) < radius:
            return False
    return True


@pytest.mark.parametrize("paused", [False, True], ids=["running", "paused"])
@pytest.mark.parametrize("step", [0.3, 2.0, 30.0], ids=["slow", "fast", "jump"])
def test_a_held_point_cannot_be_dragged_into_an_obstacle(step: float, paused: bool):
    # A held point has infinite mass, so no pass of the solve moved it:
    # dragged onto a circle or a segment, it went right in, or through.
    world = World(40, 20, SETTLED)
    world.add_circle(20, 8, 3)
    world.add_segment(2, 13, 36, 13)
    square = add_square(world, 4, 2, 2)
    held = square[2]
    world.grab(held)
    path = ([(6 + k * step, 8.0) for k in range(int(28 / step) + 1)]      # through the circle
            + [(34.0, 8 + k * step) for k in range(int(10 / step) + 1)]   # down through the segment
            + [(20.0, 8.0), (20.0, 17.0), (20.0, 8.0)])                  # jumps into both
    for x, y in path:
        world.drag_to(x, y)
        if paused:
            world.place_held()
        else:
            world.step()
        assert clear_of_obstacles(world, held)
        assert world.ys[held] < 13.0                    # still above the segment


def test_an_obstacle_does_not_push_a_held_point_out_of_the_box():
    world = World(40, 20, SETTLED)
    world.add_circle(30, 17, 2)
    held = world.add_point(33, 18)
    world.grab(held)
    world.drag_to(30.5, 18)     # into the circle, whose way out is down through the floor
    world.step()
    assert world.ys[held] <= world.floor


@pytest.mark.parametrize("iterations", [2, 5, 20])     # 5: the scene's own
def test_the_ramps_square_stops_at_its_lower_end_not_under_it(iterations: int):
    # Only 1 cell between the ramp's lower end and the wall: the square slid
    # into it, its sticks straddling the end, and went on under the ramp.
    world = SCENES["ramp"](SCENES["ramp"].params().replace(iterations=iterations, friction=0.1))
    x1, y1, x2, y2 = world.segments[0]
    for _ in range(300):
        world.step()
        assert all((x2 - x1) * (y - y1) - (y2 - y1) * (x - x1) < 0.0 for x, y in world.positions())
    assert max(world.xs) > x2                       # it got to the end


@pytest.mark.parametrize("friction", [0.0, 1.0])
def test_a_segments_end_keeps_a_stick_off_it(friction: float):
    # A bar falling onto a segment, one end over it, the other beyond its
    # end: it comes to lie across the end, which holds it up; with friction
    # it stays there, without it slides off, and never through it.
    world = World(40, 20, SETTLED.replace(friction=friction))
    world.add_segment(20, 10, 30, 10)
    a, b = world.add_point(14, 4), world.add_point(28, 8)
    world.add_stick(a, b)
    for _ in range(200):
        world.step()
        if world.xs[b] > 20.0:
            # Beside the end, the bar is above it.
            t = (20.0 - world.xs[a]) / (world.xs[b] - world.xs[a])
            assert world.ys[a] + t * (world.ys[b] - world.ys[a]) < 10.0 - 0.45
    resting = world.ys[a] < 10.0
    assert resting == (friction == 1.0)


def test_a_point_slides_down_a_segment_and_off_its_end():
    world = World(40, 20, SETTLED.replace(bounce=0.0))
    world.add_segment(5, 5, 25, 10)
    world.add_point(8, 2)
    for _ in range(200):
        world.step()
        x, y = world.xs[0], world.ys[0]
        if x > 25:
            break
        # On the segment's top side (y grows downward), never below it.
        assert y <= 5 + (x - 5) * 0.25 - 0.5 + 1e-6
    for _ in range(50):
        world.step()
    assert world.ys[0] == world.floor


# -- friction ----------------------------------------------------------------------------


def ramp_square(friction: float, iterations: int = SETTLED.iterations) -> tuple[World, list[int]]:
    """A square resting on a ramp of slope 0.2."""
    world = World(40, 20, SETTLED.replace(bounce=0.0, friction=friction, iterations=iterations))
    world.add_segment(1, 8, 37, 8 + 0.2 * 36)
    angle = math.atan(0.2)
    side = 4.0
    reach = side + world.params.radius
    foot_x = 8.0
    foot_y = 8 + 0.2 * (foot_x - 1)
    square = add_square(world, foot_x + math.sin(angle) * reach, foot_y - math.cos(angle) * reach, side, angle)
    return world, square


def test_a_square_on_a_gentle_ramp_stays_put_with_friction_1_and_slides_with_0():
    travelled = {}
    for friction in (1.0, 0.0):
        world, square = ramp_square(friction)
        x0 = centre(world, square)[0]
        for _ in range(200):
            world.step()
        travelled[friction] = centre(world, square)[0] - x0
    assert abs(travelled[1.0]) < 0.1
    assert travelled[0.0] > 15


@pytest.mark.parametrize("iterations", [2, 5, 20])
def test_on_the_ramp_friction_holds_the_square_above_the_slope_and_lets_it_slide_below(iterations):
    # Coulomb's law: a body holds still on a slope of 0.2 where friction is
    # over 0.2, and slides where it is under. Friction held pass by pass to
    # each pass's push let the square creep down at friction 0.25 to 0.5 (5
    # to 14 cells in 600 frames), and the more passes, the more it crept.
    travelled = {}
    for friction in (0.15, 0.25, 0.3, 0.5):
        world, square = ramp_square(friction, iterations)
        x0 = centre(world, square)[0]
        for _ in range(600):
            world.step()
        travelled[friction] = centre(world, square)[0] - x0
    assert travelled[0.15] > 15, travelled
    assert all(abs(travelled[friction]) < 0.5 for friction in (0.25, 0.3, 0.5)), travelled


@pytest.mark.parametrize("friction", [0.0, 0.5, 1.0])
def test_a_square_kicked_up_the_ramp_goes_up_it(friction: float):
    # The swept test stopped the square whole as its lower corners, resting
    # on the slope, hit it: rewound to where it was, with no speed left, it
    # moved 0.01 cells, at friction 0 too.
    world, square = ramp_square(friction)
    for _ in range(100):  # at friction 0, slid down to rest on the ramp's lower end
        world.step()
    x0, y0 = centre(world, square)
    world.kick(-1)
    for _ in range(4):
        world.step()
    x, y = centre(world, square)
    assert x0 - x > 4
    assert y < y0  # up the slope (friction 1 tips it over its lower corner)


def thrown_onto_a_slab(friction: float) -> list[float]:
    """The centre's x, frame by frame, of a square thrown right at 5 cells a
    frame as it falls onto a wide slab lying on the floor (a body, not an
    obstacle): its corners hit the slab's top edge at speed, and the swept
    test stops it."""
    world = World(60, 20, Params(bounce=0.0, classic_bounce=0, friction=friction))
    slab = [world.add_point(x, y) for x, y in ((1, 12), (58, 12), (58, 17.5), (1, 17.5))]
    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)):
        world.add_stick(slab[a], slab[b])
    square = add_square(world, 5, 0, 3.0)
    world.kick(1)
    xs = []
    for _ in range(40):
        world.step()
        xs.append(centre(world, square)[0])
    assert min(world.ys[p] for p in square) < 12.0 < max(world.ys[p] for p in square) + 1.0  # on the slab
    return xs


def test_a_square_thrown_onto_another_body_slides_on_it_as_friction_allows():
    # Rewound and no more, it stopped where it landed, at any friction: at
    # 33.5 cells across by frame 10, 33.9 by frame 40 (onto the floor it
    # slides on to the wall, 53.8 by frame 10).
    slides = {friction: thrown_onto_a_slab(friction) for friction in (0.0, 0.3, 1.0)}
    assert slides[0.0][9] > 50  # at the right wall by frame 10, and back off it
    assert slides[0.3][-1] > 45
    assert slides[1.0][-1] < slides[0.3][-1] - 5 and slides[1.0][-1] > 36


@pytest.mark.parametrize("substeps", [1, 4])
@pytest.mark.parametrize("speed", [2.0, 5.0])
def test_a_square_thrown_at_another_gives_it_half_its_speed(substeps: int, speed: float):
    # Bodies meet without bounce: the two go on together at half the speed,
    # as the contacts leave them at 4 substeps. At 1 the swept test stopped
    # both, and they lost all of it (0.006 cells a frame each way).
    world = World(800, 20, Params(gravity=0.0, damping=1.0, classic_bounce=0, substeps=substeps))
    thrown, hit = add_square(world, 10, 8, 4), add_square(world, 40, 8.5, 4)
    for p in thrown:
        world.old_xs[p] = world.xs[p] - speed / substeps
    for _ in range(40):
        world.step()

    def speed_of(square: list[int]) -> float:
        return sum(world.xs[p] - world.old_xs[p] for p in square) / len(square) * substeps

    assert min(world.xs[p] for p in hit) > 45  # struck
    assert speed_of(thrown) == pytest.approx(speed / 2, abs=0.05)
    assert speed_of(hit) == pytest.approx(speed / 2, abs=0.05)


@pytest.mark.parametrize("offset", [0.0, 3.9])
@pytest.mark.parametrize("speed", [5.0, 10.0])
def test_squares_meeting_corner_to_corner_go_on_together(offset: float, speed: float):
    # Corners level, or the thrown one's top corner just under the other's
    # bottom one: the swept test stops a corner short of the other's brace
    # before its edges, and the brace has no one surface to push off. Both
    # stopped dead (0.14 and 0.15 cells a frame of 5; 0.20 and 0.20 with the
    # corners 3.9 apart).
    world = World(800, 20, Params(gravity=0.0, damping=1.0, classic_bounce=0, substeps=1))
    thrown, hit = add_square(world, 10, 8, 4), add_square(world, 40, 8 + offset, 4)
    for p in thrown:
        world.old_xs[p] = world.xs[p] - speed
    for _ in range(40):
        world.step()
    for square in (thrown, hit):
        assert sum(world.xs[p] - world.old_xs[p] for p in square) / 4 == pytest.approx(speed / 2, abs=0.1)


def thrown_at_a_rope(substeps: int, speed: float) -> tuple[float, float, float]:
    """A square thrown right at `speed` cells a frame, in zero gravity, at a
    rope of 12 points pinned at its top: the furthest right the rope swung
    over 20 frames, and the square's speed and centre's x after them."""
    world = World(100, 20, Params(gravity=0.0, bounce=0.0, classic_bounce=0, substeps=substeps))
    rope = [world.add_point(30, 2 + i, pinned=i == 0) for i in range(12)]
    for a, b in zip(rope, rope[1:]):
        world.add_stick(a, b)
    square = add_square(world, 10, 8, 3)
    for p in square:
        world.old_xs[p] = world.xs[p] - speed / substeps
    swung = 30.0
    for _ in range(20):
        world.step()
        swung = max(swung, *(world.xs[p] for p in rope))
    speed_after = sum(world.xs[p] - world.old_xs[p] for p in square) / 4 * substeps
    return swung, speed_after, centre(world, square)[0]


@pytest.mark.parametrize("substeps", [1, 2, 4])
@pytest.mark.parametrize("speed", [5.0, 10.0])
def test_a_square_thrown_at_a_hanging_rope_swings_it_and_goes_on(substeps: int, speed: float):
    # The rope is pushed at the points struck, by their own masses, and its
    # sticks carry the push on. Pushed as a whole, it is held by its pin; so
    # the square stopped dead against it, and the rope did not swing (its
    # furthest right 30.0, the square's speed 0.00 after).
    swung, speed_after, x = thrown_at_a_rope(substeps, speed)
    assert swung > 35
    assert 0.1 * speed < speed_after < 0.6 * speed
    assert x > 35   # past where the rope hung


def test_the_ramp_scene_holds_its_square_from_friction_0_23_as_the_readme_says():
    def travel(friction: float) -> float:
        world = SCENES["ramp"](SCENES["ramp"].params().replace(friction=friction))
        for _ in range(300):
            world.step()
        x0 = centre(world, range(4))[0]
        for _ in range(1500):
            world.step()
        return centre(world, range(4))[0] - x0

    assert abs(travel(0.23)) < 0.05
    assert travel(0.2) > 5


def test_a_kicked_square_slides_less_far_on_the_floor_with_friction():
    def travel(friction: float) -> float:
        world = SCENES["square"](Params(bounce=0.0, classic_bounce=0, friction=friction, kick=1.0), width=100)
        for _ in range(40):
            world.step()       # down onto the floor
        x0 = centre(world, range(4))[0]
        world.kick(1)
        for _ in range(60):
            world.step()
        return centre(world, range(4))[0] - x0

    free, rubbed, gripped = travel(0.0), travel(0.2), travel(1.0)
    assert free > 40                # nothing stopped it but damping
    assert free > 2 * rubbed > 2 * gripped > 0.0


def test_friction_at_the_walls_slows_a_sliding_point():
    def fall(friction: float) -> float:
        world = World(40, 20, Params(classic_bounce=0, wall_bounce=0.0, friction=friction))
        world.add_point(36, 0)
        world.old_xs[0] = 36 - 3.0   # thrown at the right wall
        for _ in range(8):
            world.step()
        return world.ys[0]

    assert fall(0.0) > fall(0.5) > 0.0


# -- the passes skip the pairs that are clear ----------------------------------------

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import physics.contacts as contacts  # noqa: E402

COORD = st.floats(-6.0, 6.0)
MOVE = st.tuples(st.floats(0.0, 0.4999), st.floats(0.0, 2 * math.pi))


@settings(max_examples=3000, deadline=None, derandomize=True)
@given(radius=st.floats(0.1, 3.0), skin=st.floats(0.05, 3.0), side=st.sampled_from([1.0, -1.0]),
       points=st.tuples(COORD, COORD, COORD, COORD, COORD, COORD), moves=st.tuples(MOVE, MOVE, MOVE),
       friction=st.sampled_from([0.0, 1.0]))
def test_a_pair_noted_clear_stays_clear_while_no_point_moves_half_a_skin(radius, skin, side, points, moves,
                                                                        friction):
    xs, ys = list(points[::2]), list(points[1::2])
    pairs = [(0, 1, 2, side, 0)]
    if contacts._near(xs, ys, pairs, radius, skin):
        return
    for q, (fraction, angle) in enumerate(moves):
        xs[q] += fraction * skin * math.cos(angle)
        ys[q] += fraction * skin * math.sin(angle)
    moved_xs, moved_ys = xs[:], ys[:]
    contacts._solve_sticks(xs, ys, moved_xs[:], moved_ys[:], [1.0] * 3, pairs, radius, friction, [True] * 3, [0.0] * 3,
                           math.inf)
    assert (xs, ys) == (moved_xs, moved_ys)


@pytest.mark.parametrize("scene, changes, kicks", [
    ("pile", {"radius": 1.2}, 0), ("pile", {"radius": 3.0, "iterations": 1}, 0), ("pile", {}, 2),
    ("pile", {"radius": 0.8, "friction": 0.6, "substeps": 4, "iterations": 3}, 2),
    ("stack", {"radius": 1.5, "friction": 1.0}, 2), ("drape", {"self_collision": 1}, 2)])
def test_the_passes_solve_each_pair_as_a_sweep_over_every_pair_would(monkeypatch, scene, changes, kicks):
    def run() -> tuple[list[float], list[float]]:
        world = SCENES[scene](SCENES[scene].params().replace(**changes))
        for frame in range(160):
            if frame in (60, 100):
                for _ in range(kicks):
                    world.kick(-1, vertical=True)
                    world.kick(1)
            world.step()
        return world.xs, world.ys

    looked = []
    noted = contacts._near

    def counted(xs, ys, pairs, radius, skin):
        near = noted(xs, ys, pairs, radius, skin)
        looked.append((len(near), len(pairs)))
        return near

    monkeypatch.setattr(contacts, "_near", counted)
    skipping = run()
    monkeypatch.setattr(contacts, "_near", lambda xs, ys, pairs, radius, skin: pairs)
    assert run() == skipping
    # And pairs were skipped: else this compares a sweep over every pair with itself.
    assert sum(near for near, _ in looked) < 0.8 * sum(pairs for _, pairs in looked)


def test_the_pile_at_a_large_radius_looks_at_few_of_its_pairs(monkeypatch):
    looked, every = [], []
    solve, sweep = contacts._solve_sticks, contacts._Sweeps.sweep

    def counted_solve(xs, ys, oxs, oys, w, pairs, *rest):
        looked.append(len(pairs))
        return solve(xs, ys, oxs, oys, w, pairs, *rest)

    def counted_sweep(self):
        every.append(len(self.pairs))
        sweep(self)

    monkeypatch.setattr(contacts, "_solve_sticks", counted_solve)
    monkeypatch.setattr(contacts._Sweeps, "sweep", counted_sweep)
    world = SCENES["pile"](SCENES["pile"].params().replace(radius=1.2))
    for _ in range(100):
        world.step()
    looked.clear()
    every.clear()
    for _ in range(100):
        world.step()
    assert sum(looked) < 0.35 * sum(every)


def test_the_classic_square_with_self_collision_moves_as_without():
    # Its bounce of 1.25 is the original's, pass by pass; given to the whole
    # body as a restitution at the floor, the square flew up out of the view,
    # faster at every landing.
    runs = []
    for self_collision in (0, 1):
        world = SCENES["square"](SCENES["square"].params().replace(self_collision=self_collision))
        for _ in range(600):
            world.step()
        runs.append(world.positions())
    assert runs[0] == runs[1]
