"""Constraints that keep shapes (ropes, struts, areas) and the scenes that use
them and the contacts: wheel, ragdoll, stack, drape, ramp, pile."""

from __future__ import annotations

import math
import random

import pytest
from hypothesis import HealthCheck, Phase, assume, example, given, settings
from hypothesis import strategies as st

from physics import SCENES, Params, World
from physics.constraints import ROPE, STRUT, signed_area, solve_shapes
from physics.metrics import inside_convex, points_inside_other_bodies
from physics.metrics import kinetic_energy
from physics.scenes import RAGDOLL_BONES, RAGDOLL_JOINTS, RAMP_SLOPE, add_square, layout_pile

NEW_SCENES = ["stack", "drape", "ramp", "pile"]


def length(world: World, a: int, b: int) -> float:
    return math.hypot(world.xs[b] - world.xs[a], world.ys[b] - world.ys[a])


# -- ropes, struts, areas -------------------------------------------------------------


def test_a_rope_resists_stretching_only_and_a_strut_squashing_only():
    world = World(40, 20, Params(gravity=0.0, iterations=20))
    a, b = world.add_point(10, 10), world.add_point(14, 10)
    c, d = world.add_point(10, 15), world.add_point(14, 15)
    world.add_stick(a, b, "rope")
    world.add_stick(c, d, "strut")
    def place(right_x: float) -> None:
        """Both pairs at rest, from x = 10 to right_x."""
        for left, right in ((a, b), (c, d)):
            world.xs[left] = world.old_xs[left] = 10.0
            world.xs[right] = world.old_xs[right] = right_x

    place(12.0)     # both squashed to 2
    world.step()
    assert length(world, a, b) == pytest.approx(2.0)      # the rope is slack
    assert length(world, c, d) == pytest.approx(4.0)      # the strut pushed back
    place(20.0)     # both stretched to 10
    world.step()
    assert length(world, a, b) == pytest.approx(4.0)
    assert length(world, c, d) == pytest.approx(10.0)
    assert world.stick_kind == [ROPE, STRUT]
    assert world.strains() == [0.0, 0.0]    # a slack rope, a stretched strut: no strain


def test_stick_kind_and_length_are_checked():
    world = World(40, 20)
    world.add_point(1, 1)
    world.add_point(2, 2)
    with pytest.raises(ValueError, match="kind"):
        world.add_stick(0, 1, "spring")
    with pytest.raises(ValueError, match="length"):
        world.add_stick(0, 1, "rope", 0.0)
    with pytest.raises(ValueError, match="area"):
        world.add_area([0, 1])


def test_the_air_pushes_a_squashed_loop_back_to_its_area_at_every_pressure():
    for pressure in (0.05, 1.0, 2.0):
        world = World(40, 20, Params(gravity=0.0, iterations=10, pressure=pressure))
        loop = [world.add_point(10 + 4 * math.cos(k * math.pi / 4), 10 + 4 * math.sin(k * math.pi / 4))
                for k in range(8)]
        for k in range(8):
            world.add_stick(loop[k], loop[(k + 1) % 8], "rope")
        world.add_area(loop)
        rest = signed_area(world.xs, world.ys, loop)
        assert world.areas == [(loop, rest)]
        for i in loop:      # squash it flat
            world.ys[i] = world.old_ys[i] = 10 + (world.ys[i] - 10) * 0.1
        for _ in range(20):
            world.step()
        assert signed_area(world.xs, world.ys, loop) == pytest.approx(rest, rel=0.02)


def test_pressure_zero_turns_the_area_off():
    world = SCENES["wheel"](SCENES["wheel"].params().replace(pressure=0.0))
    assert world.areas
    assert world._air() is None
    world.params = world.params.replace(pressure=0.01)
    assert world._air() is not None


def kicked_wheel(**changes) -> tuple[World, list[int]]:
    """The wheel after 200 kicks to the right, one a frame, and 600 frames of rest."""
    world = SCENES["wheel"](SCENES["wheel"].params().replace(**changes))
    for _ in range(200):
        world.kick(1)
        world.step()
    for _ in range(600):
        world.step()
    return world, world.areas[0][0]


@pytest.mark.parametrize("kick", [5.0, 20.0])
def test_the_wheel_springs_back_after_200_hard_kicks(kick: float):
    world, rim = kicked_wheel(kick=kick)
    assert max(world.strains()) < 0.15
    assert signed_area(world.xs, world.ys, rim) == pytest.approx(world.areas[0][1], rel=0.05)


def test_without_its_air_the_kicked_wheel_stays_flat():
    # What the area constraint is for (the tyre turned into a line), and
    # shape keeping too.
    world, rim = kicked_wheel(kick=20.0, pressure=0.0, shape=0.0)
    assert abs(signed_area(world.xs, world.ys, rim)) < 0.2 * world.areas[0][1]


def randomly_kicked_wheel(seed: int, **changes) -> World:
    """The wheel after 200 kicks, one a frame, each left, right or up at
    random, and 600 frames of rest."""
    rng = random.Random(seed)
    world = SCENES["wheel"](SCENES["wheel"].params().replace(**changes))
    for _ in range(200):
        direction = rng.choice("lru")
        world.kick(-1 if direction != "r" else 1, vertical=direction == "u")
        world.step()
    for _ in range(600):
        world.step()
    return world


# Seeds whose kicks left the wheel without shape keeping folded (one rim
# point over its neighbour) and driven round by its air for good, or stuck.
@pytest.mark.parametrize("seed, pressure", [(101, 1.0), (102, 1.0), (111, 1.0), (107, 0.5), (110, 0.5)])
def test_the_wheel_springs_back_after_200_kicks_in_random_directions(seed: int, pressure: float):
    world = randomly_kicked_wheel(seed, pressure=pressure)
    assert max(world.strains()) < 0.15
    assert kinetic_energy(world) < WHEEL_AT_REST


def test_shape_keeping_turned_on_under_a_folded_wheel_unfolds_it():
    # Its outline was read from where it lay, folded: open, so nothing kept it.
    world = randomly_kicked_wheel(101, shape=0.0)
    assert max(world.strains()) > 0.3
    world.params = world.params.replace(shape=0.3)
    for _ in range(600):
        world.step()
    assert max(world.strains()) < 0.15
    assert kinetic_energy(world) < WHEEL_AT_REST


@pytest.mark.parametrize("speed, pressure", [(40, 0.5), (120, 0.5), (80, 1.0), (120, 1.0)])
def test_the_wheel_dropped_hard_springs_back(speed: float, pressure: float):
    world = SCENES["wheel"](SCENES["wheel"].params().replace(pressure=pressure))
    for i in range(world.point_count):
        world.old_ys[i] = world.ys[i] - speed / world.params.substeps
    for _ in range(600):
        world.step()
    assert max(world.strains()) < 0.15
    assert kinetic_energy(world) < WHEEL_AT_REST


# -- shape keeping ------------------------------------------------------------------


def test_a_shape_fitted_at_once_is_its_rest_shape_moved_and_turned_or_mirrored():
    rest = [(0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (1.0, 3.0)]
    loop = [0, 1, 2, 3]
    cx, cy = sum(x for x, _ in rest) / 4, sum(y for _, y in rest) / 4
    shape = (loop, [x - cx for x, _ in rest], [y - cy for _, y in rest])
    area = signed_area(*zip(*rest), loop)
    rng = random.Random(5)
    for trial in range(60):
        if trial < 20:      # anywhere
            xs = [rng.uniform(-10, 10) for _ in rest]
            ys = [rng.uniform(-10, 10) for _ in rest]
        else:               # the shape turned, mirrored in half the trials, and nudged
            turn, flip = rng.uniform(-3, 3), -1.0 if trial % 2 else 1.0
            xs = [flip * (x * math.cos(turn) - y * math.sin(turn)) + rng.uniform(-0.3, 0.3) for x, y in rest]
            ys = [x * math.sin(turn) + y * math.cos(turn) + rng.uniform(-0.3, 0.3) for x, y in rest]
        mean = (sum(xs) / 4, sum(ys) / 4)
        side = signed_area(xs, ys, loop) > 0
        solve_shapes(xs, ys, [1.0] * 4, [shape], 1.0)
        assert (sum(xs) / 4, sum(ys) / 4) == pytest.approx(mean)
        for a in range(4):
            for b in range(a):
                assert math.hypot(xs[a] - xs[b], ys[a] - ys[b]) == pytest.approx(math.dist(rest[a], rest[b]))
        assert abs(signed_area(xs, ys, loop)) == pytest.approx(area)
        if trial >= 20:
            assert (signed_area(xs, ys, loop) > 0) == side


def test_shape_keeping_leaves_pinned_points_and_bodies_at_their_shape_alone():
    rest_x, rest_y = [-1.0, 1.0, 0.0], [-1.0, -1.0, 2.0]     # about their centroid
    shape = ([0, 1, 2], rest_x, rest_y)
    turn = 0.7
    xs = [5 + x * math.cos(turn) - y * math.sin(turn) for x, y in zip(rest_x, rest_y)]
    ys = [3 + x * math.sin(turn) + y * math.cos(turn) for x, y in zip(rest_x, rest_y)]
    at_rest = (list(xs), list(ys))
    solve_shapes(xs, ys, [1.0] * 3, [shape], 0.5)
    assert xs == pytest.approx(at_rest[0]) and ys == pytest.approx(at_rest[1])
    xs[2] += 3.0
    moved = xs[2]
    solve_shapes(xs, ys, [1.0, 1.0, 0.0], [shape], 0.5)
    assert xs[2] == moved


def test_a_square_lying_mirrored_is_kept_in_its_mirror_image_and_still():
    # Pulled to its own shape, which its sticks put it back from every
    # pass, it spun round and round.
    world = World(params=Params(gravity=0.0, classic_bounce=0, shape=0.3))
    corners = add_square(world, 15.0, 6.0, 4.0, angle=0.3)
    for i in corners:
        world.xs[i] = world.old_xs[i] = 40.0 - world.xs[i]
    start = world.xs + world.ys
    for _ in range(100):
        world.step()
    assert world.xs + world.ys == pytest.approx(start, abs=1e-9)
    assert max(world.strains()) < 1e-9


# -- the wheel's air, over the whole range of pressure ------------------------------


def rim_spin(world: World) -> float:
    """The rim's mean angular speed round the hub, in radians a frame."""
    hub, rim = 0, world.areas[0][0]
    hx, hy = world.xs[hub], world.ys[hub]
    hvx, hvy = hx - world.old_xs[hub], hy - world.old_ys[hub]
    total = 0.0
    for i in rim:
        rx, ry = world.xs[i] - hx, world.ys[i] - hy
        vx = world.xs[i] - world.old_xs[i] - hvx
        vy = world.ys[i] - world.old_ys[i] - hvy
        total += (rx * vy - ry * vx) / (rx * rx + ry * ry)
    return total / len(rim) * world.params.substeps


def energy_after_kicks(world: World, kicks: str, frames: int = 600) -> list[float]:
    """Kinetic energy, a frame, over `frames` frames of rest after 200 frames
    of `kicks` ("none"; "right"; "both": ten right, ten left, and so on)."""
    for frame in range(200 if kicks != "none" else 0):
        world.kick(1 if kicks == "right" or frame // 10 % 2 else -1)
        world.step()
    energies = []
    for _ in range(frames):
        world.step()
        energies.append(kinetic_energy(world))
    return energies


WHEEL_AT_REST = 0.1     # kinetic energy; a wheel the air fights keeps ~1e3-1e5


@pytest.mark.parametrize("pressure", [0.0, 0.05, 0.3, 0.5, 1.0, 1.5, 2.0])
@pytest.mark.parametrize("kicks, kick", [("none", 5.0), ("right", 20.0), ("both", 10.0)])
def test_the_wheel_comes_to_rest_at_every_pressure(pressure: float, kicks: str, kick: float):
    world = SCENES["wheel"](SCENES["wheel"].params().replace(pressure=pressure, kick=kick))
    energies = energy_after_kicks(world, kicks)
    assert max(energies[-100:]) < WHEEL_AT_REST
    assert max(energies[-100:]) <= max(energies[-200:-100])      # still falling
    assert abs(rim_spin(world)) < 1e-3
    if pressure > 0.0:      # pushed back round, its sticks at their lengths
        assert max(world.strains()) < 0.15
        assert signed_area(world.xs, world.ys, world.areas[0][0]) == pytest.approx(world.areas[0][1], rel=0.05)


def landing_squash(pressure: float) -> float:
    """How much of its height the dropped wheel loses at its first landing."""
    world = SCENES["wheel"](SCENES["wheel"].params().replace(pressure=pressure))
    rim = world.areas[0][0]

    def height() -> float:
        return max(world.ys[i] for i in rim) - min(world.ys[i] for i in rim)

    built = height()
    lowest = built
    for _ in range(150):
        world.step()
        lowest = min(lowest, height())
    return 1.0 - lowest / built


def test_a_softer_tyre_squashes_more_on_landing():
    squash = [landing_squash(pressure) for pressure in (0.0, 0.5, 1.0, 1.5, 2.0)]
    assert squash == sorted(squash, reverse=True) and len(set(squash)) == len(squash), squash
    assert squash[0] - squash[-1] > 0.02, squash        # a cell's quarter or more


def _crosses(p1, p2, q1, q2) -> bool:
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    return (cross(p1, p2, q1) * cross(p1, p2, q2) < 0) and (cross(q1, q2, p1) * cross(q1, q2, p2) < 0)


JOINT = {name: k for k, name in enumerate(RAGDOLL_JOINTS)}
TORSO = (("head", "neck"), ("neck", "hip"))
LIMBS = [bone for bone in RAGDOLL_BONES if bone not in TORSO]


def figure_faults(world: World) -> list[str]:
    """What keeps the ragdoll, lying still, from looking like a figure: a
    joint folded past its limit (10% slack) or a bone squashed or stretched
    10%, a limb through the torso or the neck, a head inside the torso, a
    figure sitting or standing rather than lying, or collapsed into less
    than two thirds of its height (12 cells), or still moving."""
    p = world.positions()
    faults = []
    for a, b, rest, kind in zip(world.stick_a, world.stick_b, world.rest, world.stick_kind):
        d = length(world, a, b)
        if (d < 0.9 * rest) if kind == STRUT else (d > 1.1 * rest) if kind == ROPE else abs(d - rest) > 0.1 * rest:
            faults.append(f"{RAGDOLL_JOINTS_LIST[a]}-{RAGDOLL_JOINTS_LIST[b]} at {d:.2f} for {rest:.2f}")
    for limb in LIMBS:
        for part in TORSO:
            if _crosses(*(p[JOINT[name]] for name in limb + part)):
                faults.append(f"{'-'.join(limb)} through {'-'.join(part)}")
    (nx, ny), (hx, hy) = p[JOINT["neck"]], p[JOINT["hip"]]
    if abs(ny - hy) > abs(nx - hx):
        faults.append("the torso is upright")
    span = max(math.dist(q, r) for q in p for r in p)
    if span < 8.0:
        faults.append(f"collapsed into {span:.1f} cells")
    if kinetic_energy(world) > 1e-3:
        faults.append(f"still moving (kinetic energy {kinetic_energy(world):.3g})")
    return faults


RAGDOLL_JOINTS_LIST = list(RAGDOLL_JOINTS)


def shaken_ragdoll(inputs: str, seed: int) -> World:
    """The ragdoll after `inputs` in its first 200 frames and 1000 frames
    more: "kicks" alternating left and right, up and down, one a frame for 40
    frames; "random kicks" 200 of them, each way at random; "drag" its hand
    held and swung round the box, then let go."""
    world = SCENES["ragdoll"]()
    rng = random.Random(seed)
    hand = JOINT["left_hand"]
    for frame in range(1200):
        if inputs == "kicks" and frame < 40:
            world.kick(1 if frame % 10 < 5 else -1, vertical=frame % 3 == 0)
        elif inputs == "random kicks" and frame < 200:
            world.kick(rng.choice((1, -1)), vertical=rng.random() < 0.4)
        elif inputs == "drag" and 50 <= frame < 200:
            if frame == 50:
                world.grab(hand)
            angle = (frame - 50) * 0.08 + seed
            world.drag_to(19 + 12 * math.cos(angle), 10 + 6 * math.sin(angle))
        elif inputs == "drag" and frame == 200:
            world.release()
        world.step()
    return world


@pytest.mark.parametrize("inputs, seed", [("none", 0), ("kicks", 0), ("random kicks", 1), ("random kicks", 2),
                                          ("random kicks", 3), ("drag", 0), ("drag", 2)])
def test_the_ragdoll_falls_and_lies_like_a_figure(inputs: str, seed: int):
    world = shaken_ragdoll(inputs, seed)
    assert figure_faults(world) == []


@pytest.mark.parametrize("kicks, frames", [(60, 1), (100, 1), (200, 1), (10, 30)])
@pytest.mark.parametrize("direction, vertical", [(-1, True), (1, True), (-1, False), (1, False)])
def test_the_ragdoll_kicked_many_times_in_a_frame_still_lies_like_a_figure(kicks: int, frames: int,
                                                                            direction: int, vertical: bool):
    # Up pressed 60 times while paused: the figure, flung far faster than
    # World.MAX_SPEED, hit the ceiling flattened and, every point bounced
    # off at MAX_SPEED alike, fell as an exact line that lay on the floor
    # for good (96% strain).
    world = SCENES["ragdoll"]()
    for _ in range(60):
        world.step()
    for _ in range(frames):
        for _ in range(kicks):
            world.kick(direction, vertical)
        world.step()
    for _ in range(840):
        world.step()
    assert max(world.strains()) < 0.15
    assert figure_faults(world) == []


def test_a_ragdoll_sitting_on_the_splits_or_folded_through_itself_is_not_a_figure_lying():
    world = SCENES["ragdoll"]()
    # Where the ragdoll came to rest before its stride was limited: sitting
    # upright on the splits, propped up by its hips, its neck squashed 18%.
    sat = [(18.96, 11.17), (19.04, 12.80), (19.01, 17.99), (18.02, 17.85), (17.15, 15.00), (19.94, 17.85),
           (20.88, 15.02), (16.05, 18.00), (13.52, 18.00), (21.95, 18.00), (24.48, 18.00)]
    world.xs[:], world.ys[:] = (list(c) for c in zip(*sat))
    world.old_xs[:], world.old_ys[:] = world.xs, world.ys
    faults = figure_faults(world)
    assert "the torso is upright" in faults and "head-neck at 1.63 for 2.00" in faults
    # Its left forearm folded through its belly.
    world.xs[JOINT["neck"]], world.ys[JOINT["neck"]] = 12.0, 18.0
    world.xs[JOINT["hip"]], world.ys[JOINT["hip"]] = 17.0, 18.0
    world.xs[JOINT["left_elbow"]], world.ys[JOINT["left_elbow"]] = 14.5, 16.3
    world.xs[JOINT["left_hand"]], world.ys[JOINT["left_hand"]] = 15.5, 19.0
    assert "left_elbow-left_hand through neck-hip" in figure_faults(world)


# -- the new scenes -----------------------------------------------------------------------


def shells(world: World) -> dict[int, list[int]]:
    """The points of each body, in order round it (its boxes and triangles)."""
    bodies: dict[int, list[int]] = {}
    for i, body in enumerate(world.bodies()):
        bodies.setdefault(body, []).append(i)
    return bodies


def segment_side_and_distance(point, segment) -> tuple[bool, float]:
    """Whether the point is left of the segment's line, and how far it is from the segment."""
    (x, y), (x1, y1, x2, y2) = point, segment
    ex, ey = x2 - x1, y2 - y1
    t = min(max(((x - x1) * ex + (y - y1) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
    return ex * (y - y1) - ey * (x - x1) > 0, math.dist((x, y), (x1 + t * ex, y1 + t * ey))


@pytest.mark.parametrize("name", NEW_SCENES)
def test_no_point_ends_inside_a_circle_or_another_body(name: str):
    world = SCENES[name]()
    start = world.positions()
    for _ in range(300):
        world.step()
    r = world.params.radius
    for x, y in world.positions():
        for cx, cy, cr in world.circles:
            assert math.dist((x, y), (cx, cy)) >= cr + r - 0.05
    for segment in world.segments:     # the ramp: each point still on its side, not in it
        for before, after in zip(start, world.positions()):
            side_before, _ = segment_side_and_distance(before, segment)
            side_after, distance = segment_side_and_distance(after, segment)
            assert side_after == side_before and distance >= r - 0.05
    bodies = shells(world)
    for i, (x, y) in enumerate(world.positions()):
        for body, points in bodies.items():
            if body != world.bodies()[i] and len(points) >= 3:
                assert not inside_convex((x, y), [world.positions()[k] for k in points]), (name, i, body)
    assert world.is_finite()
    # The drape's cloth lands stretched, and friction 0.3 at the ball's top
    # holds up to about 20% of it (friction times the g·h² a point sinks a
    # substep, against half a stick's correction): dropped a fraction of a
    # cell to either side, it settles at 19-26%.
    assert max(world.strains()) < (0.3 if name == "drape" else 0.2)


def drop_square_on_square(radius: float, friction: float, bounce: float, iterations: int, substeps: int,
                          self_collision: int, offset: float) -> tuple[bool, bool]:
    """Drop a 5-square onto a 6-square, `offset` cells off centre, for 200
    frames: whether a point of one ends inside the other, and whether both
    kept their shape all along (never crushed below half their area, which
    takes in being turned inside out)."""
    world = World(40, 20, Params(radius=radius, friction=friction, bounce=bounce, iterations=iterations,
                                 substeps=substeps, self_collision=self_collision, classic_bounce=0))
    squares = (add_square(world, 15, 12, 6), add_square(world, 16 + offset, 2, 5))
    built = [signed_area(world.xs, world.ys, square) for square in squares]
    kept_shape = True
    for _ in range(200):
        world.step()
        kept_shape = kept_shape and all(signed_area(world.xs, world.ys, square) / area > 0.5
                                        for square, area in zip(squares, built))
    assert world.is_finite()
    positions = world.positions()
    inside = any(inside_convex(positions[i], [positions[k] for k in other])
                 for points, other in (squares, squares[::-1]) for i in points)
    return inside, kept_shape


DROP_SETTINGS = settings(max_examples=12, deadline=None, derandomize=True, phases=[Phase.explicit, Phase.generate],
                         suppress_health_check=[HealthCheck.too_slow])


# Over every allowed radius, friction, substep count and self_collision, and
# every iteration count but a frame of one pass (one iteration, one substep):
# a point of the dropped square never ends inside the other, nor of the other
# inside it. Bounces over 1 and radii over 1.5 are in the next test.
@DROP_SETTINGS
@example(radius=0.1, friction=0.0, bounce=0.0, iterations=5, substeps=1, self_collision=0, offset=-0.5)
@example(radius=0.5, friction=0.0, bounce=0.0, iterations=3, substeps=1, self_collision=0, offset=0.0)
@example(radius=0.1, friction=0.0, bounce=0.0, iterations=1, substeps=2, self_collision=0, offset=1.0)
@example(radius=1.5, friction=1.0, bounce=1.0, iterations=50, substeps=20, self_collision=1, offset=4.0)
@given(radius=st.floats(0.1, 1.5), friction=st.floats(0.0, 1.0), bounce=st.floats(0.0, 1.0),
       iterations=st.integers(1, 50), substeps=st.integers(1, 20), self_collision=st.integers(0, 1),
       offset=st.floats(-4.0, 4.0))
def test_a_square_dropped_on_another_never_ends_inside_it(radius, friction, bounce, iterations, substeps,
                                                           self_collision, offset):
    assume(iterations * substeps > 1)
    inside, _ = drop_square_on_square(radius, friction, bounce, iterations, substeps, self_collision, offset)
    assert not inside


# The whole of every range: where a point does end inside, a square lost its
# shape first. Measured, 12 drops a setting: with one pass a frame a landing
# crushes a square (alone on the floor it is strained 17%) and may turn it
# inside out; bounces over 1 pump energy in until squares of 5 and 6 cells
# with points of radius 2 or 3 hit hard enough to turn each other inside out
# (7 of 12 drops at radius 2, bounce 1.5, 3 iterations, while every slow
# contact bounced too; 1 of 17 offsets from -4 to 4 since contacts slower
# than the resting speed do not). A body turned inside out has no inside to
# keep a point out of.
@DROP_SETTINGS
@example(radius=1.5, friction=0.0, bounce=0.0, iterations=1, substeps=1, self_collision=0, offset=-0.5)
@example(radius=2.0, friction=0.0, bounce=1.5, iterations=3, substeps=1, self_collision=0, offset=4.0)
@given(radius=st.floats(0.1, 3.0), friction=st.floats(0.0, 1.0), bounce=st.floats(0.0, 2.0),
       iterations=st.integers(1, 50), substeps=st.integers(1, 20), self_collision=st.integers(0, 1),
       offset=st.floats(-4.0, 4.0))
def test_a_dropped_square_ends_inside_another_only_if_one_lost_its_shape(radius, friction, bounce, iterations,
                                                                        substeps, self_collision, offset):
    inside, kept_shape = drop_square_on_square(radius, friction, bounce, iterations, substeps, self_collision,
                                               offset)
    assert not (inside and kept_shape)


def test_where_a_point_ends_inside_a_square_was_turned_inside_out():
    # The first corner above, as measured: a square loses its shape, though
    # no point is left inside (pushed out of a body it ends in, since
    # `contacts._way_out`); and one more pass a frame, and the same drop
    # keeps its shape.
    assert drop_square_on_square(1.5, 0.0, 0.0, 1, 1, 0, -0.5) == (False, False)
    assert drop_square_on_square(1.5, 0.0, 0.0, 2, 1, 0, -0.5) == (False, True)
    # The second lost its shape while the floor bounced what the sticks
    # pushed into it as impacts, at 1.5 times; now it bounces only the
    # points' own motion, and the drop keeps its shape.
    assert drop_square_on_square(2.0, 0.0, 1.5, 3, 1, 0, 4.0) == (False, True)


def test_the_stack_stands():
    world = SCENES["stack"]()
    boxes = list(shells(world).values())
    for _ in range(600):
        world.step()
    tops = sorted(boxes, key=lambda box: min(world.ys[i] for i in box), reverse=True)
    for lower, upper in zip(tops, tops[1:]):
        assert max(world.ys[i] for i in upper) < min(world.ys[i] for i in lower)
    assert max(world.ys[i] for i in tops[0]) == world.floor


@pytest.mark.parametrize("friction, moves", [(1.0, False), (0.5, False), (0.0, True)])
def test_the_ramp_holds_its_square_with_friction_and_lets_it_slide_without(friction: float, moves: bool):
    world = SCENES["ramp"](SCENES["ramp"].params().replace(friction=friction))
    x0 = sum(world.xs) / 4
    for _ in range(150):
        world.step()
    travelled = sum(world.xs) / 4 - x0
    assert (travelled > 10) if moves else abs(travelled) < 0.2
    assert RAMP_SLOPE == 0.2


def test_the_drape_hangs_over_its_ball():
    world = SCENES["drape"]()
    (cx, cy, r), = world.circles
    for _ in range(300):
        world.step()
    over = [i for i, (x, y) in enumerate(world.positions()) if abs(x - cx) < r / 2]
    assert over and all(world.ys[i] < cy for i in over)      # resting on top
    assert max(world.ys) > cy                                  # its sides hang down


def test_the_pile_comes_to_rest_in_a_heap():
    world = SCENES["pile"]()
    assert world.body_count > 10
    for _ in range(300):
        world.step()
    assert max(abs(x - ox) + abs(y - oy) for x, y, ox, oy
               in zip(world.xs, world.ys, world.old_xs, world.old_ys)) < 0.1
    assert min(world.ys) < world.floor - 3       # heaped, not all on the floor


def test_a_pile_three_times_the_scenes_bodies_lands_with_no_point_inside_another_body():
    # Its rows start far above the view; the heap is three times as deep.
    # Before sides were kept, a point of this pile ended 0.43 cells inside
    # another body; four times the bodies, five points.
    scene = SCENES["pile"]
    world = World(40, 20, scene.params())
    layout_pile(world, 3 * scene().body_count)
    assert min(world.ys) < 0
    for _ in range(150):
        world.step()
    assert points_inside_other_bodies(world) == 0
    assert world.is_finite()


# -- drawing them ---------------------------------------------------------------------------


def test_every_style_draws_obstacles_in_their_own_colour():
    from app.render import OBSTACLE_COLOUR, classic_frame, render_rows
    world = World(40, 20)
    world.add_segment(2, 15, 30, 15)
    world.add_circle(30, 6, 3)
    rows = classic_frame(world)
    assert rows[15][2:31] == "#" * 29
    assert rows[3][30] == "#" and rows[9][30] == "#" and rows[6][30] == " "   # a ring, hollow
    for style in ("braille", "classic", "strain"):
        colours = {colour for row in render_rows(world, style) for _, colour in row}
        assert OBSTACLE_COLOUR in colours, style


def test_a_strut_is_dashed_and_a_slack_rope_sags():
    from app.render import classic_frame
    world = World(40, 20, Params(gravity=0.0))
    a, b = world.add_point(2, 5), world.add_point(30, 5)
    world.add_stick(a, b, "strut")
    c, d = world.add_point(2, 10), world.add_point(30, 10)
    world.add_stick(c, d, "rope", 40.0)
    rows = classic_frame(world)
    dots = [x for x, ch in enumerate(rows[5]) if ch == "."]
    assert 8 <= len(dots) <= 20 and any(x + 1 not in dots for x in dots[:-1])     # gaps
    assert rows[10].count(".") < 5                                   # not straight across...
    assert any("." in row for row in rows[11:19])                    # ...it hangs below
    taut = World(40, 20, Params(gravity=0.0))
    taut.add_point(2, 10)
    taut.add_point(30, 10)
    taut.add_stick(0, 1, "rope")
    assert classic_frame(taut)[10].count(".") >= 27                  # taut: straight
