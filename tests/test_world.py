"""World: the Verlet/PBD/XPBD core, checked against the original program's behaviour."""

from __future__ import annotations

import math
import random

import pytest

from physics import SCENES, Params, World
from physics.literal import Simulation
from physics.metrics import kinetic_energy, measure, potential_energy

A_DT2 = 20 * 0.16 * 0.16  # 0.512: Verlet's first step from rest under the original's gravity


def lone_point(x: float = 10.0, y: float = 5.0, params: Params | None = None,
               width: int = 40, height: int = 20, vx: float = 0.0, vy: float = 0.0) -> World:
    world = World(width, height, params)
    world.add_point(x, y)
    world.old_xs[0] = x - vx
    world.old_ys[0] = y - vy
    return world


def length(world: World, a: int, b: int) -> float:
    return math.hypot(world.xs[b] - world.xs[a], world.ys[b] - world.ys[a])


def state(world: World) -> list[float]:
    return [*world.xs, *world.ys, *world.old_xs, *world.old_ys]


def literal_state(sim: Simulation) -> list[float]:
    pts = sim.points
    return [p.x for p in pts] + [p.y for p in pts] + [p.old_x for p in pts] + [p.old_y for p in pts]


def max_diff(a: list[float], b: list[float]) -> float:
    assert len(a) == len(b)
    return max(abs(p - q) for p, q in zip(a, b))


# -- the original's five checks -------------------------------------------------------


def test_no_forces_and_no_velocity_means_no_movement():
    world = SCENES["square"](Params(gravity=0))
    world.add_point(30, 2)  # and a lone point
    before = state(world)
    for _ in range(200):
        world.step()
    assert state(world) == before


def test_one_step_from_rest_under_gravity_moves_a_dt_squared():
    world = lone_point(10, 5)
    world.step()
    assert world.ys[0] - 5 == pytest.approx(A_DT2, abs=1e-12)
    assert world.ys[0] - 5 == pytest.approx(0.512, abs=1e-12)
    assert world.xs[0] == 10.0
    assert (world.old_xs[0], world.old_ys[0]) == (10.0, 5.0)


def test_lone_stick_relaxed_50_times_keeps_its_length():
    world = World(40, 20, Params(gravity=0, iterations=50))
    a = world.add_point(15, 10)
    b = world.add_point(20, 10)
    world.add_stick(a, b)
    # Opposite, unequal velocities: spinning and stretching; it must stay 5 long.
    world.old_xs[a], world.old_ys[a] = 15.3, 10.4
    world.old_xs[b], world.old_ys[b] = 19.9, 9.5
    for _ in range(30):
        world.step()
        assert length(world, a, b) == pytest.approx(5.0, abs=0.01)
    assert (world.xs[a], world.ys[a]) != (15.0, 10.0)  # it did move


def test_stretched_stick_is_restored_by_relaxation():
    world = World(40, 20, Params(gravity=0, iterations=50))
    a = world.add_point(15, 10)
    b = world.add_point(20, 10)
    world.add_stick(a, b)
    world.xs[b] = world.old_xs[b] = 24.0
    world.ys[b] = world.old_ys[b] = 12.0
    world.step()
    assert length(world, a, b) == pytest.approx(5.0, abs=0.01)
    # Both ends free: each moved half of the correction, so the midpoint stayed.
    assert (world.xs[a] + world.xs[b]) / 2 == pytest.approx((15 + 24) / 2, abs=1e-9)
    assert (world.ys[a] + world.ys[b]) / 2 == pytest.approx((10 + 12) / 2, abs=1e-9)


def test_pinned_point_never_moves():
    world = World(40, 20)
    pin = world.add_point(10, 5, pinned=True)
    free = world.add_point(14, 5)
    other = world.add_point(14, 9)
    world.add_stick(pin, free)
    world.add_stick(free, other)
    world.add_stick(pin, other)
    odd = world.add_point(30, 25, pinned=True)  # even outside the bounds
    for frame in range(400):
        if frame % 9 == 0:
            world.kick(1 if frame % 2 else -1)
        if frame % 13 == 0:
            world.kick(-1, vertical=True)
        if frame == 100:
            world.grab(other)
            world.drag_to(38, 18)  # pull hard on the pin through the sticks
        if frame == 150:
            world.release()
        world.step()
        assert (world.xs[pin], world.ys[pin], world.old_xs[pin], world.old_ys[pin]) == (10.0, 5.0, 10.0, 5.0)
        assert (world.xs[odd], world.ys[odd]) == (30.0, 25.0)
    assert world.pinned(pin) and world.pinned(odd)
    assert (world.xs[free], world.ys[free]) != (14.0, 5.0)


@pytest.mark.parametrize("vy", [0.0, 3.0, -1.0])
def test_point_below_the_floor_is_put_back_on_it(vy: float):
    world = lone_point(10, 25, vy=vy)
    world.step()
    assert world.ys[0] == 20 - 2


def test_point_beyond_the_walls_is_put_back():
    world = World(40, 20, Params(gravity=0))
    right = world.add_point(45, 10)
    left = world.add_point(-3, 10)
    world.step()
    assert world.xs[right] == 38.0
    assert world.xs[left] == 0.0


# -- bounces, as the original ---------------------------------------------------------------


def test_floor_bounce_pops_back_at_bounce_times_the_impact_speed():
    world = lone_point(10, 17.5, params=Params(gravity=0, damping=1.0), vy=2.0)
    world.step()  # 19.5 -> put on the floor, old y rewritten
    assert world.ys[0] == 18.0
    assert world.old_ys[0] == pytest.approx(18.0 + 2.0 * 1.25)
    world.step()
    assert world.ys[0] - world.old_ys[0] == pytest.approx(-2.5)


def test_wall_bounces_return_half_the_impact_speed():
    world = World(40, 20, Params(gravity=0, damping=1.0))
    right = world.add_point(37, 10)
    left = world.add_point(1, 12)
    world.old_xs[right] = 37 - 3.0
    world.old_xs[left] = 1 + 4.0
    world.step()  # 40 and -3 after integration; the impact speeds are 3 and -4
    assert world.xs[right] == 38.0 and world.old_xs[right] == pytest.approx(38 + 3.0 * 0.5)
    assert world.xs[left] == 0.0 and world.old_xs[left] == pytest.approx(-4.0 * 0.5)
    world.step()
    assert world.xs[right] - world.old_xs[right] == pytest.approx(-1.5)
    assert world.xs[left] - world.old_xs[left] == pytest.approx(2.0)


def _hand_relaxed_bounce(classic: bool, iterations: int = 5, bounce: float = 1.25) -> tuple[float, float]:
    """A free end the stick keeps pushing below the floor, relaxed by hand.

    Pinned A at (10, 21), free B at (13, 18), rest 3 (gravity 0, at rest). Each
    pass the stick pushes B back below the floor; the original (classic) then
    rewrites B's old y on every pass; the once-per-contact mode only while B's
    own motion goes outwards (B is at rest: the stick's push is no impact).
    """
    ax, ay, bx, by, oby, rest = 10.0, 21.0, 13.0, 18.0, 18.0, 3.0
    moved = by
    for _ in range(iterations):
        dx, dy = bx - ax, by - ay
        d = math.sqrt(dx * dx + dy * dy)
        diff = (rest - d) / d
        bx += dx * diff
        by += dy * diff
        if by > 18.0:
            if classic or min(by, moved) > oby:
                oby = 18.0 + (by - oby) * bounce
            by = 18.0
    return by, oby


@pytest.mark.parametrize("classic", [1, 0])
def test_classic_bounce_rebounces_every_pass_and_mode_0_once(classic: int):
    world = World(40, 20, Params(gravity=0, damping=1.0, classic_bounce=classic))
    a = world.add_point(10, 21, pinned=True)
    b = world.add_point(13, 21)
    world.add_stick(a, b)
    world.ys[b] = world.old_ys[b] = 18.0
    world.step()
    by, oby = _hand_relaxed_bounce(bool(classic))
    assert world.ys[b] == by == 18.0
    assert world.old_ys[b] == pytest.approx(oby, abs=1e-12)
    assert _hand_relaxed_bounce(True) != pytest.approx(_hand_relaxed_bounce(False))


def test_bounce_modes_agree_for_a_lone_point():
    # Undamped and walls that keep its speed, so that every impact stays
    # faster than the resting speed, below which only mode 0 stops bouncing.
    worlds = [lone_point(10, 2, params=Params(classic_bounce=c, damping=1.0, wall_bounce=1.0), vx=4.0)
              for c in (0, 1)]
    for _ in range(300):
        for w in worlds:
            w.step()
        assert state(worlds[0]) == state(worlds[1])


# -- the classic square against independent computations -----------------------------


def test_classic_square_matches_the_literal_port_under_random_kicks():
    rng = random.Random(20240611)
    sim = Simulation.square()
    world = SCENES["square"]()
    assert world.params == Params()
    worst = 0.0
    touched = set()
    for frame in range(1000):
        key = rng.choice(["Right", "Left", None, None, None])
        sim.frame(key)
        if key == "Right":
            world.kick(1)
        elif key == "Left":
            world.kick(-1)
        world.step()
        worst = max(worst, max_diff(state(world), literal_state(sim)))
        touched |= {"left" for x in world.xs if x == 0.0} | {"right" for x in world.xs if x == 38.0}
        touched |= {"floor" for y in world.ys if y == 18.0}
    assert worst < 1e-9
    assert touched == {"left", "right", "floor"}  # the sequence exercised every bound


def _hand_square(keys: list[str | None]) -> list[list[tuple[float, float, float, float]]]:
    """The original's frame, written afresh from shared/reference/original.md."""
    pts = [[10.0, 5.0, 10.0, 5.0], [20.0, 5.0, 20.0, 5.0], [20.0, 15.0, 20.0, 15.0], [10.0, 15.0, 10.0, 15.0]]
    pairs = [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)]
    rests = [math.sqrt((pts[b][0] - pts[a][0]) ** 2 + (pts[b][1] - pts[a][1]) ** 2) for a, b in pairs]
    dt = 0.16
    frames = []
    for key in keys:
        for p in pts:  # input
            if key == "Right":
                p[2] -= 5
            elif key == "Left":
                p[2] += 5
        for p in pts:  # integrate
            vx = (p[0] - p[2]) * 0.99
            vy = (p[1] - p[3]) * 0.99
            p[2], p[3] = p[0], p[1]
            p[0] += vx + 0.0 * (dt * dt)
            p[1] += vy + 20.0 * (dt * dt)
        for _ in range(5):  # relax: sticks in order, then bounds
            for (a, b), rest in zip(pairs, rests):
                p1, p2 = pts[a], pts[b]
                dx, dy = p2[0] - p1[0], p2[1] - p1[1]
                d = math.sqrt(dx * dx + dy * dy)
                if d == 0:
                    continue
                difference = (rest - d) / d
                off_x, off_y = dx * difference * 0.5, dy * difference * 0.5
                p1[0] -= off_x
                p1[1] -= off_y
                p2[0] += off_x
                p2[1] += off_y
            for p in pts:
                if p[1] > 18:
                    vy = p[1] - p[3]
                    p[1] = 18
                    p[3] = p[1] + vy * 1.25
                if p[0] > 38:
                    vx = p[0] - p[2]
                    p[0] = 38
                    p[2] = p[0] + vx * 0.5
                elif p[0] < 0:
                    vx = p[0] - p[2]
                    p[0] = 0
                    p[2] = p[0] + vx * 0.5
        frames.append([tuple(p) for p in pts])
    return frames


@pytest.mark.parametrize("keys", [[None, None, None], ["Right", None, "Left"], ["Left", "Left", "Left"]],
                         ids=["still", "right-left", "left-left-left"])
def test_first_three_frames_of_the_square_by_hand(keys: list[str | None]):
    expected = _hand_square(keys)
    world = SCENES["square"]()
    for key, points in zip(keys, expected):
        if key == "Right":
            world.kick(1)
        elif key == "Left":
            world.kick(-1)
        world.step()
        for i, (x, y, ox, oy) in enumerate(points):
            assert world.xs[i] == pytest.approx(x, abs=1e-9)
            assert world.ys[i] == pytest.approx(y, abs=1e-9)
            assert world.old_xs[i] == pytest.approx(ox, abs=1e-9)
            assert world.old_ys[i] == pytest.approx(oy, abs=1e-9)
    if keys == [None, None, None]:
        # Free fall: 0.512, then +0.99*0.512+0.512, then the bottom hits the floor in frame 3.
        assert expected[0][0][1] == pytest.approx(5.512)
        assert expected[1][0][1] == pytest.approx(5.512 + 0.99 * 0.512 + 0.512)
        assert expected[2][2][1] == 18.0


# -- pins ----------------------------------------------------------------------------


@pytest.mark.parametrize("pinned_end", ["a", "b"])
def test_pinned_end_gives_the_free_end_the_whole_correction(pinned_end: str):
    world = World(40, 20, Params(gravity=0, iterations=1))
    a = world.add_point(10, 10, pinned=pinned_end == "a")
    b = world.add_point(14, 13, pinned=pinned_end == "b")  # rest 5
    world.add_stick(a, b)
    free, fixed = (b, a) if pinned_end == "a" else (a, b)
    # Stretch the stick to 10 along the same direction, at rest.
    fx, fy = world.xs[fixed], world.ys[fixed]
    sign = 1 if pinned_end == "a" else -1
    world.xs[free] = world.old_xs[free] = fx + sign * 8.0
    world.ys[free] = world.old_ys[free] = fy + sign * 6.0
    world.step()  # one relaxation pass
    assert (world.xs[fixed], world.ys[fixed]) == (fx, fy)
    assert length(world, a, b) == pytest.approx(5.0, abs=1e-12)
    assert world.xs[free] == pytest.approx(fx + sign * 4.0, abs=1e-12)
    assert world.ys[free] == pytest.approx(fy + sign * 3.0, abs=1e-12)


def test_stick_between_two_pinned_points_is_left_alone():
    world = World(40, 20)
    a = world.add_point(10, 10, pinned=True)
    b = world.add_point(14, 10, pinned=True)
    world.add_stick(a, b)
    world.xs[b] = world.old_xs[b] = 20.0
    for _ in range(10):
        world.step()
    assert world.positions() == [(10.0, 10.0), (20.0, 10.0)]
    assert world.is_finite()


# -- XPBD --------------------------------------------------------------------------------


def hanging_rope(params: Params, links: int = 6, link: float = 1.0) -> World:
    """A vertical chain pinned at the top in a world tall enough never to touch the floor."""
    world = World(40, 60, params)
    previous = world.add_point(20, 1, pinned=True)
    for k in range(1, links + 1):
        current = world.add_point(20, 1 + k * link)
        world.add_stick(previous, current)
        previous = current
    return world


def total_stretch(world: World) -> float:
    return sum(length(world, a, b) for a, b in world.sticks()) / sum(world.rest)


def settled_stretch(frames: int = 300, **changes) -> float:
    world = hanging_rope(Params(damping=0.9, **changes))
    for _ in range(frames):
        world.step()
    assert kinetic_energy(world) < 1e-6, "rope did not settle"
    assert max(world.ys) < world.floor - 10  # never near the floor
    assert max(abs(x - 20) for x in world.xs) < 1e-9  # hangs straight
    return total_stretch(world)


def test_xpbd_stretch_does_not_depend_on_iterations():
    s10 = settled_stretch(compliance=0.01, iterations=10)
    s50 = settled_stretch(compliance=0.01, iterations=50)
    assert s10 == pytest.approx(s50, rel=0.01)
    # Hooke with compliance as inverse stiffness: link k carries the weight of
    # the 7-k points below it, so the extensions sum to alpha*g*(6+5+...+1).
    assert s50 == pytest.approx(1 + 0.01 * 20 * 21 / 6, rel=0.005)


def test_xpbd_stretch_does_not_depend_on_the_time_step():
    coarse = settled_stretch(compliance=0.01, iterations=10, timestep=0.16)
    fine = settled_stretch(compliance=0.01, iterations=10, timestep=0.08)
    assert coarse == pytest.approx(fine, rel=0.03)


def test_xpbd_extension_is_proportional_to_compliance():
    soft = settled_stretch(compliance=0.01, iterations=30)
    softer = settled_stretch(compliance=0.02, iterations=30)
    assert softer - 1 == pytest.approx(2 * (soft - 1), rel=0.02)


def test_plain_pbd_stiffness_depends_on_iterations():
    s10 = settled_stretch(iterations=10)
    s50 = settled_stretch(iterations=50)
    assert s10 > s50 + 0.05  # notes: 1.092 vs 1.003
    assert s50 == pytest.approx(1.003, abs=0.002)
    assert s10 == pytest.approx(1.092, abs=0.002)


@pytest.mark.parametrize("scene, frames", [("square", 300), ("rope", 300), ("bridge", 100)])
def test_xpbd_with_vanishing_compliance_is_plain_pbd(scene: str, frames: int):
    base = SCENES[scene].params()
    plain = SCENES[scene](base.replace(compliance=0.0))
    # The smallest positive float: takes the XPBD path with alpha-tilde ~ 0.
    xpbd = SCENES[scene](base.replace(compliance=5e-324))
    rng = random.Random(7)
    for frame in range(frames):
        if frame % 7 == 0:
            direction = rng.choice([1, -1])
            plain.kick(direction)
            xpbd.kick(direction)
        plain.step()
        xpbd.step()
        # Only rounding differs (XPBD divides in another order). The kicked
        # bridge is chaotic enough to grow that ~10x every 30 frames, so it is
        # compared over fewer frames.
        assert max_diff(state(plain), state(xpbd)) < 1e-7


# -- substeps -----------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 2, 4, 10])
def test_substeps_keep_per_frame_speed_in_free_fall(n: int):
    """Verlet from rest over one frame of n substeps lands at a*dt^2*(n+1)/(2n).

    That is a*dt^2 for n = 1 and tends to the exact 1/2*a*dt^2 as n grows, so
    landings differ by less than half a frame's gravity increment (a*dt^2/2,
    0.256 cells); the per-frame velocity, (y - old_y) * n, is a*dt^2 for all n.
    """
    world = lone_point(10, 5, params=Params(damping=1.0, substeps=n), height=1000)
    world.step()
    fallen = world.ys[0] - 5
    assert fallen == pytest.approx(A_DT2 * (n + 1) / (2 * n), rel=1e-12)
    assert abs(fallen - A_DT2) <= A_DT2 / 2
    assert (world.ys[0] - world.old_ys[0]) * n == pytest.approx(A_DT2, rel=1e-12)


def test_substeps_free_fall_converges_over_frames():
    one = lone_point(10, 5, params=Params(substeps=1), height=1000)
    four = lone_point(10, 5, params=Params(substeps=4), height=1000)
    for _ in range(40):
        one.step()
        four.step()
    # Verlet's start-up offset is a constant velocity difference of under a*dt^2/2
    # per frame, so relative to the distance fallen it shrinks like 1/frames.
    assert four.ys[0] - 5 == pytest.approx(one.ys[0] - 5, rel=0.03)
    assert (four.ys[0] - four.old_ys[0]) * 4 == pytest.approx(one.ys[0] - one.old_ys[0], rel=0.01)


def test_substeps_stiffen_a_rope_more_than_iterations():
    substepped = settled_stretch(substeps=5, iterations=1)
    iterated = settled_stretch(substeps=1, iterations=5)
    assert substepped < iterated - 0.1
    assert substepped == pytest.approx(1.051, abs=0.003)
    assert iterated == pytest.approx(1.223, abs=0.003)


def test_changing_substeps_between_frames_keeps_per_frame_velocity():
    steady = lone_point(100, 10, params=Params(), width=400, height=4000, vx=3.0)
    switched = lone_point(100, 10, params=Params(), width=400, height=4000, vx=3.0)
    for n in [1] * 3 + [5] * 4 + [2] * 4 + [20] * 3 + [1] * 3:
        switched.params = switched.params.replace(substeps=n)
        steady.step()
        switched.step()
        ux = switched.xs[0] - switched.old_xs[0]
        uy = switched.ys[0] - switched.old_ys[0]
        assert ux * n == pytest.approx(steady.xs[0] - steady.old_xs[0], rel=1e-9)
        assert uy * n == pytest.approx(steady.ys[0] - steady.old_ys[0], rel=0.01)


def test_changing_substeps_without_forces_keeps_the_exact_speed():
    world = lone_point(10, 10, params=Params(gravity=0, damping=1.0), width=400, vx=3.0, vy=-0.5)
    for frame, n in enumerate([1, 5, 5, 2, 20, 3, 1]):
        world.params = world.params.replace(substeps=n)
        x0, y0 = world.xs[0], world.ys[0]
        world.step()
        assert world.xs[0] - x0 == pytest.approx(3.0, rel=1e-9), frame
        assert world.ys[0] - y0 == pytest.approx(-0.5, rel=1e-9), frame


# -- kicks --------------------------------------------------------------------------


def kick_world(params: Params | None = None) -> World:
    world = World(40, 20, params)
    world.add_point(10, 10)
    world.add_point(14, 10)
    world.add_point(20, 3, pinned=True)
    world.add_stick(0, 1)
    world.old_xs[1] = 13.5  # a point already moving
    return world


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("vertical", [False, True])
def test_kick_moves_free_old_positions_back_by_kick(direction: int, vertical: bool):
    world = kick_world(Params(kick=2.5))
    before = state(world)
    world.kick(direction, vertical=vertical)
    moved = world.old_ys if vertical else world.old_xs
    untouched = world.old_xs if vertical else world.old_ys
    old_moved = before[3 * 3:] if vertical else before[2 * 3:3 * 3]
    old_untouched = before[2 * 3:3 * 3] if vertical else before[3 * 3:]
    assert moved[0] == old_moved[0] - direction * 2.5
    assert moved[1] == old_moved[1] - direction * 2.5
    assert moved[2] == old_moved[2]  # pinned
    assert untouched == old_untouched
    assert world.xs == before[:3] and world.ys == before[3:6]


def test_kick_is_cells_per_frame_whatever_the_substeps():
    for n in (1, 3, 8):
        world = lone_point(10, 10, params=Params(gravity=0, damping=1.0, substeps=n, kick=4.0))
        world.kick(1)
        assert world.old_xs[0] == pytest.approx(10 - 4.0 / n)
        world.step()
        assert world.xs[0] == pytest.approx(14.0)
        world.kick(-1, vertical=True)
        world.step()
        assert world.xs[0] == pytest.approx(18.0)
        assert world.ys[0] == pytest.approx(6.0)


@pytest.mark.parametrize("n", [1, 4])
def test_kicks_take_a_point_no_faster_than_max_speed_along_their_axis(n: int):
    world = lone_point(10, 10, params=Params(gravity=0, damping=1.0, substeps=n, kick=20.0))
    for _ in range(30):             # 600 cells a frame asked, right and up
        world.kick(1)
        world.kick(-1, vertical=True)
    assert world.xs[0] - world.old_xs[0] == World.MAX_SPEED / n
    assert world.ys[0] - world.old_ys[0] == -World.MAX_SPEED / n
    for _ in range(3):
        world.kick(-1)              # kicked back, it slows at once
    assert world.xs[0] - world.old_xs[0] == pytest.approx((World.MAX_SPEED - 60.0) / n)


def test_kick_leaves_a_held_point_alone():
    world = kick_world()
    world.grab(0)
    world.kick(1)
    assert world.old_xs[0] == 10.0
    assert world.old_xs[1] == 13.5 - 5.0


# -- velocity cap and ceiling -----------------------------------------------------------


@pytest.mark.parametrize("n", [1, 4])
def test_no_bounce_speeds_a_point_up_beyond_max_speed(n: int):
    # Stored velocities are per substep: x - old_x = speed / n.
    params = Params(gravity=0, damping=1.0, substeps=n, bounce=2.0, wall_bounce=2.0)
    world = World(400, 20, params)
    down = world.add_point(10, 10)
    right = world.add_point(390, 5)
    world.old_ys[down] = 10 - 200.0 / n  # 200 cells a frame into the floor
    world.old_xs[right] = 390 - 100.0 / n  # 100 into the right wall
    world.step()
    if n == 1:
        assert world.ys[down] == 18.0 and world.xs[right] == 398.0
    assert (world.ys[down] - world.old_ys[down]) * n == pytest.approx(-World.MAX_SPEED)
    assert (world.xs[right] - world.old_xs[right]) * n == pytest.approx(-World.MAX_SPEED)
    # With classic_bounce 0, faster than MAX_SPEED in is no faster out, not
    # MAX_SPEED (every point of a fast body left at the cap alike).
    once = World(400, 20, params.replace(classic_bounce=0))
    down = once.add_point(10, 10)
    once.old_ys[down] = 10 - 200.0 / n
    once.step()
    assert (once.ys[down] - once.old_ys[down]) * n == pytest.approx(-200.0)
    # A slow impact is not capped: it rebounds at bounce times its speed.
    slow = World(40, 20, params)
    slow.add_point(10, 17)
    slow.old_ys[0] = 17 - 3.0 / n
    slow.step()
    assert (slow.ys[0] - slow.old_ys[0]) * n == pytest.approx(-2.0 * 3.0)


def test_ceiling_catches_what_falls_up():
    world = lone_point(10, 5, params=Params(gravity=-50))
    assert world.ceiling == -20 * World.CEILING_HEIGHTS
    for _ in range(300):
        world.step()
    assert world.ys[0] == world.ceiling
    assert world.is_finite()


# -- drag, pin toggles ------------------------------------------------------------------


def test_nearest_point_within_radius_or_none():
    world = World(40, 20)
    world.add_point(10, 10)
    world.add_point(12, 10)
    world.add_point(30, 15)
    assert world.nearest_point(11.8, 10.1, 1.0) == 1
    assert world.nearest_point(10.2, 9.5, 1.0) == 0
    assert world.nearest_point(29, 15, 1.5) == 2
    assert world.nearest_point(20, 5, 3.0) is None
    assert world.nearest_point(29, 15, 0.5) is None
    assert World(40, 20).nearest_point(1, 1, 100) is None


@pytest.mark.parametrize("n", [1, 3])
def test_grab_and_drag_moves_the_held_point_to_the_target(n: int):
    world = SCENES["square"](Params(substeps=n))
    world.grab(0)
    assert world.held == 0
    world.drag_to(14, 2)
    world.step()
    assert (world.xs[0], world.ys[0]) == pytest.approx((14, 2))
    for _ in range(40):  # held like a pin: gravity and sticks cannot move it
        world.step()
        assert (world.xs[0], world.ys[0]) == pytest.approx((14, 2))
    assert length(world, 0, 1) == pytest.approx(10.0, abs=0.5)


@pytest.mark.parametrize("target, expected", [((100, 100), (38, 18)), ((-5, 7), (0, 7)),
                                              ((20, -5000), (20, -1000))])
def test_drag_target_is_clamped_to_the_bounds(target, expected):
    world = lone_point(10, 10)
    world.grab(0)
    world.drag_to(*target)
    world.step()
    assert (world.xs[0], world.ys[0]) == pytest.approx(expected)


def test_held_point_dragged_beyond_a_bound_ends_the_frame_on_it_not_past_it():
    # drag_to clamps a target beyond a bound onto it ("where the held point
    # should be at the end of the next frame"), so the held point must end
    # inside the bounds, not a rounding error past them, whatever the substeps.
    rng = random.Random(11)
    escaped = []
    for n in range(1, 21):
        for _ in range(25):
            start = (rng.uniform(0, 38), rng.uniform(-5, 18))
            for target in [(100, 5), (-100, 5), (5, 100), (5, -5000)]:
                world = lone_point(*start, params=Params(substeps=n))
                world.grab(0)
                world.drag_to(*target)
                world.step()
                x, y = world.xs[0], world.ys[0]
                if not (0.0 <= x <= world.right and world.ceiling <= y <= world.floor):
                    escaped.append((n, start, target, (x, y)))
    assert escaped == []


@pytest.mark.parametrize("n", [1, 3, 19])
def test_held_point_ends_the_frame_on_an_inside_target(n: int):
    for start in [(3.3, 7.7), (19.0, 9.0), (37.1, -0.3)]:
        world = lone_point(*start, params=Params(substeps=n))
        world.grab(0)
        world.drag_to(12.345, 6.789)
        world.step()
        assert (world.xs[0], world.ys[0]) == pytest.approx((12.345, 6.789), abs=1e-12)


@pytest.mark.parametrize("n", [1, 3])
def test_release_keeps_the_last_frames_speed(n: int):
    world = lone_point(10, 10, params=Params(gravity=0, damping=1.0, substeps=n))
    world.grab(0)
    world.drag_to(12, 10)
    world.step()
    world.drag_to(14, 9)
    world.step()
    world.release()
    assert world.held is None
    assert not world.pinned(0)
    world.step()
    assert (world.xs[0], world.ys[0]) == pytest.approx((16, 8))
    world.step()
    assert (world.xs[0], world.ys[0]) == pytest.approx((18, 7))


def test_set_pinned_toggles_and_pins_at_rest():
    world = lone_point(10, 5, vx=2.0)
    world.step()
    world.set_pinned(0, True)
    assert world.pinned(0) and world.pinned_flags() == [True]
    where = (world.xs[0], world.ys[0])
    for _ in range(20):
        world.step()
    assert (world.xs[0], world.ys[0]) == where
    world.set_pinned(0, False)
    assert not world.pinned(0) and world.pinned_flags() == [False]
    world.step()  # released at rest: only gravity's a*dt^2
    assert world.xs[0] == where[0]
    assert world.ys[0] - where[1] == pytest.approx(A_DT2)


def test_pinned_point_can_be_grabbed_moved_and_stays_pinned_there():
    world = World(40, 20)
    pin = world.add_point(10, 3, pinned=True)
    bob = world.add_point(10, 7)
    world.add_stick(pin, bob)
    world.grab(pin)
    assert world.pinned(pin) and world.pinned_flags() == [True, False]
    for k in range(1, 6):
        world.drag_to(10 + 2 * k, 3 + k)
        world.step()
    world.release()
    assert world.pinned(pin)
    assert (world.old_xs[pin], world.old_ys[pin]) == (world.xs[pin], world.ys[pin])
    assert (world.xs[pin], world.ys[pin]) == pytest.approx((20, 8))
    place = (world.xs[pin], world.ys[pin])
    for _ in range(100):
        world.step()
    assert (world.xs[pin], world.ys[pin]) == place
    assert length(world, pin, bob) == pytest.approx(4.0, abs=0.05)


def test_pinning_a_held_point_pins_it_where_it_is_released():
    world = lone_point(10, 10)
    world.grab(0)
    world.drag_to(20, 12)
    world.step()
    world.set_pinned(0, True)
    world.release()
    assert world.pinned(0)
    for _ in range(30):
        world.step()
    assert (world.xs[0], world.ys[0]) == pytest.approx((20, 12))
    # And unpinning while held lets it fall after release.
    world.grab(0)
    world.set_pinned(0, False)
    world.release()
    assert not world.pinned(0)
    for _ in range(3):
        world.step()
    assert world.ys[0] > 12.5


def test_grabbing_another_point_releases_the_first():
    world = World(40, 20)
    world.add_point(10, 5)
    world.add_point(20, 5)
    world.grab(0)
    world.grab(1)
    assert world.held == 1
    for _ in range(10):
        world.step()
    assert world.ys[0] > 5.5  # the first one fell
    assert world.ys[1] == 5.0  # the held one did not


# -- breakable sticks ----------------------------------------------------------------


def tear_rig(tear: float) -> World:
    world = World(60, 40, Params(gravity=0, tear=tear))
    pin = world.add_point(10, 10, pinned=True)
    end = world.add_point(14, 10)  # rest 4
    world.add_stick(pin, end)
    world.add_point(30, 30)
    world.add_point(34, 30)
    world.add_stick(2, 3)  # a bystander stick
    return world


def test_stick_snaps_beyond_the_tear_threshold_only():
    world = tear_rig(0.5)
    world.grab(1)
    world.drag_to(10 + 4 * 1.4, 10)  # 40 % stretch: holds
    world.step()
    assert world.strains()[0] == pytest.approx(0.4)
    assert (world.stick_count, world.broken) == (2, 0)
    world.drag_to(10 + 4 * 1.6, 10)  # 60 %: snaps
    world.step()
    assert (world.stick_count, world.broken) == (1, 1)
    assert world.sticks() == [(2, 3)]
    assert world.strains() == [pytest.approx(0.0)]
    world.release()
    for _ in range(20):
        world.step()
    assert world.is_finite()


def test_dragging_far_snaps_sticks_and_tear_zero_never_does():
    torn = SCENES["rope"](SCENES["rope"].params().replace(tear=0.5))
    kept = SCENES["rope"](SCENES["rope"].params().replace(tear=0.0))
    for world in (torn, kept):
        before = world.stick_count
        end = world.point_count - 1
        world.grab(end)
        for k in range(30):
            world.drag_to(38 if k % 2 else 0, 18)
            world.step()
        world.release()
        if world is torn:
            assert world.broken > 0
            assert world.stick_count == before - world.broken
        else:
            assert world.broken == 0
            assert world.stick_count == before
            assert max(world.strains()) > 0.5  # it was stretched that far, and held


# -- metrics -------------------------------------------------------------------------


def test_kinetic_energy_is_zero_at_rest_and_half_v_squared():
    world = SCENES["square"]()
    assert kinetic_energy(world) == 0.0
    one = lone_point(10, 10, vx=2.0, vy=-1.0)
    one.add_point(20, 10, pinned=True)
    assert kinetic_energy(one) == pytest.approx(0.5 * (4 + 1) / 0.16**2)
    sub = lone_point(10, 10, params=Params(substeps=2), vx=2.0, vy=-1.0)
    assert kinetic_energy(sub) == pytest.approx(0.5 * (4 + 1) / 0.08**2)


def test_potential_energy_is_g_times_height_above_floor():
    world = World(40, 20, Params(gravity=7))
    world.add_point(3, 10)
    world.add_point(5, 15)
    world.add_point(8, 2, pinned=True)  # pinned: not counted
    assert potential_energy(world) == pytest.approx(7 * ((18 - 10) + (18 - 15)))
    assert potential_energy(SCENES["square"]()) == pytest.approx(20 * (13 + 13 + 3 + 3))


def test_under_negative_gravity_potential_energy_is_height_below_the_ceiling():
    """Measured from the floor, bodies falling up read ever more negative
    energy (E -609.5k beside its sparkline's max 409 in the stack)."""
    world = World(40, 20, Params(gravity=-7))
    world.add_point(3, 10)
    assert potential_energy(world) == pytest.approx(7 * (10 - world.ceiling))
    stack = SCENES["stack"]()
    stack.params = stack.params.replace(gravity=-50.0)
    energies = []
    for _ in range(900):
        stack.step()
        energies.append(measure(stack).energy)
    assert min(energies) >= 0.0
    assert energies[-1] < 0.01 * energies[0]     # at rest against the ceiling


def test_measure_reports_strain_and_counts():
    world = tear_rig(0.0)
    world.xs[1] = world.old_xs[1] = 15.0  # the 4-long stick is now 5: strain 0.25
    m = measure(world)
    assert m.max_strain == pytest.approx(0.25)
    assert (m.points, m.sticks, m.broken) == (4, 2, 0)
    assert m.kinetic == 0.0
    assert m.energy == m.kinetic + m.potential
    rest = measure(SCENES["cloth"]())
    assert rest.max_strain == pytest.approx(0.0, abs=1e-12)
    assert rest.points == SCENES["cloth"]().point_count


def test_energy_of_a_damped_dead_bounce_square_only_decreases():
    world = SCENES["square"](Params(damping=0.95, bounce=0.0))
    world.kick(1)
    energies = []
    for _ in range(300):
        energies.append(measure(world).energy)
        world.step()
    energies.append(measure(world).energy)
    for before, after in zip(energies, energies[1:]):
        assert after <= before + 1e-9 * abs(before)
    assert energies[-1] < 0.2 * energies[0]
    assert kinetic_energy(world) < 1e-6  # come to rest
    # At rest on the floor: two corners on it, two ten cells above.
    assert energies[-1] == pytest.approx(20 * (10 + 10), rel=0.02)


@pytest.mark.parametrize("name, params", [
    ("ragdoll", None),                                           # 7.87 for ever, before
    ("stack", None),                                             # 0.011
    ("wheel", None),                                             # 0.79
    ("square", Params(classic_bounce=0, bounce=0.5)),            # 0.93
], ids=["ragdoll", "stack", "wheel", "square"])
def test_a_body_lying_still_on_the_floor_settles_to_no_kinetic_energy(name: str, params: Params | None):
    # A resting point sinks g·h² into the floor every substep; bounced back
    # out at `bounce` times that, it kept the body jittering for ever. (The
    # stack, its squares bounced off the floor whole as they land since the
    # swept test against the bounds, rocks a little longer: 1.2e-6 at frame
    # 600, 3e-8 at 800.)
    world = SCENES[name](params)
    for _ in range(900):
        world.step()
    assert kinetic_energy(world) < 1e-6


@pytest.mark.parametrize("name, iterations", [("stack", 1), ("stack", 2), ("stack", 3), ("square", 1), ("square", 2)])
def test_bodies_lying_still_settle_at_the_fewest_iterations(name: str, iterations: int):
    # At one pass a resting square sags, and its sticks pushed its lower
    # corners into the floor faster than the resting speed, which bounced
    # them as impacts: the square at bounce 1.25 kept 3.98 of kinetic energy
    # for ever, the stack 1.3 to 1.5. The bounds bounce a point's own
    # motion, not the sticks' push.
    world = SCENES[name](SCENES[name].params().replace(iterations=iterations, classic_bounce=0))
    for _ in range(900):
        world.step()
    assert kinetic_energy(world) < 1e-6


@pytest.mark.parametrize("height, rises", [(16.0, True), (2.0, True), (1.0, False)])
def test_a_dropped_point_bounces_unless_it_falls_slower_than_the_resting_speed(height: float, rises: bool):
    world = World(40, 20, Params(classic_bounce=0, bounce=0.5))
    world.add_point(10, world.floor - height)
    heights = []
    for _ in range(40):
        world.step()
        heights.append(world.ys[0])
    landed = heights.index(world.floor)
    assert (min(heights[landed:]) < world.floor - 0.2) == rises


def test_the_classic_square_keeps_popping_on_the_floor_as_the_original():
    world = SCENES["square"]()
    for _ in range(600):
        world.step()
    # The original's 1.25 rebound on every pass, however slow: never at rest.
    assert kinetic_energy(world) > 1.0


def test_energy_in_undamped_free_fall_follows_verlets_exact_budget():
    # From rest, damping 1: after k frames the step is k*g*dt^2, so the measured
    # (backward-difference) kinetic energy is (k*g*dt)^2/2 while the fall is
    # g*dt^2*k(k+1)/2: kinetic + potential = start - g^2*dt^2*k/2, exactly.
    world = lone_point(100, 10, params=Params(damping=1.0), width=1000, height=3000, vx=0.3)
    start = measure(world).energy
    for k in range(1, 61):
        world.step()
        assert measure(world).energy == pytest.approx(start - 0.5 * 20**2 * 0.16**2 * k, rel=1e-9)


# -- determinism ---------------------------------------------------------------------


def _scripted_run(name: str, frames: int = 500) -> World:
    world = SCENES[name]()
    rng = random.Random(name)
    for frame in range(frames):
        roll = rng.random()
        if roll < 0.05:
            world.kick(rng.choice([1, -1]), vertical=rng.random() < 0.3)
        elif roll < 0.08:
            i = world.nearest_point(rng.uniform(0, world.right), rng.uniform(0, world.floor), 4.0)
            if i is not None:
                world.grab(i)
        elif roll < 0.2 and world.held is not None:
            world.drag_to(rng.uniform(-5, world.right + 5), rng.uniform(-5, world.floor + 5))
        elif roll < 0.23:
            world.release()
        world.step()
    return world


@pytest.mark.parametrize("name", list(SCENES))
def test_same_inputs_give_identical_worlds(name: str):
    first = _scripted_run(name)
    second = _scripted_run(name)
    assert first.xs == second.xs
    assert first.ys == second.ys
    assert first.old_xs == second.old_xs
    assert first.old_ys == second.old_ys
    assert (first.broken, first.stick_count) == (second.broken, second.stick_count)
    assert first.positions() != SCENES[name]().positions()


# -- construction errors --------------------------------------------------------------


def test_an_empty_world_steps():
    world = World(40, 20)
    for _ in range(3):
        world.step()
    assert world.frame == 3
    assert world.is_finite() and world.positions() == []
    assert measure(world).points == 0 and measure(world).max_strain == 0.0


def test_bad_construction_is_rejected():
    with pytest.raises(ValueError):
        World(2, 20)
    with pytest.raises(ValueError):
        World(40, 2)
    world = World(40, 20)
    world.add_point(1, 1)
    world.add_point(2, 2)
    with pytest.raises(ValueError):
        world.add_stick(0, 0)
    with pytest.raises(ValueError):
        world.add_stick(0, 2)
    with pytest.raises(ValueError):
        world.add_stick(-1, 1)
    assert world.stick_count == 0


def test_place_held_moves_the_held_point_at_once_and_at_rest():
    world = World(40, 20, Params(gravity=0.0))
    i = world.add_point(10, 10)
    world.place_held()  # nothing held: nothing happens
    assert world.positions() == [(10.0, 10.0)]
    world.grab(i)
    world.drag_to(15, 12)
    world.place_held()
    assert world.positions() == [(15.0, 12.0)]
    assert (world.old_xs[i], world.old_ys[i]) == (15.0, 12.0)
    world.release()
    world.step()
    assert world.positions() == [(15.0, 12.0)]


# -- the frame's plan, cached while nothing it reads changes ------------------------------

def _pin_first(world: World) -> None:
    world.set_pinned(0, True)


def _grab_and_drag(world: World) -> None:
    world.grab(1)
    world.drag_to(5.0, 3.0)


def _circle_below(world: World) -> None:
    world.add_circle(world.xs[0], world.floor - 1.0, 1.5)


def _segment_below(world: World) -> None:
    world.add_segment(0.0, world.floor - 0.3, world.right, world.floor - 0.3)  # at the resting points


def _second_body(world: World) -> None:
    a = world.add_point(world.xs[0] + 0.3, world.ys[0] + 2.0)
    b = world.add_point(world.xs[0] + 2.3, world.ys[0] + 2.0)
    world.add_stick(a, b)


def _a_rope(world: World) -> None:
    world.add_stick(0, 2, kind="rope", length=1.0)


def _air(world: World) -> None:
    world.add_area([0, 1, 2, 3])


def _new_constants(world: World) -> None:
    world.params = world.params.replace(substeps=3, compliance=0.001, gravity=-5.0, friction=0.5, classic_bounce=0)


def _tear_all(world: World) -> None:
    world.params = world.params.replace(tear=0.01)
    world.kick(1)


@pytest.mark.parametrize("change", [_pin_first, _grab_and_drag, _circle_below, _segment_below, _second_body,
                                    _a_rope, _air, _new_constants, _tear_all])
def test_a_change_after_the_first_frames_steps_as_if_the_frame_were_planned_afresh(change):
    """`World.step` keeps what it reads from the parameters and the world's
    make-up between frames; any change must drop it. Against a twin whose
    plan is thrown away before every frame, bit for bit."""
    cached, fresh = SCENES["square"](), SCENES["square"]()
    for world in (cached, fresh):
        world.kick(1)
    for frame in range(120):
        if frame == 30:
            for world in (cached, fresh):
                change(world)
        fresh._plan = None
        cached.step()
        fresh.step()
        assert state(cached) == state(fresh), frame
    assert cached.stick_count == fresh.stick_count


def test_a_bounce_mode_switched_mid_run_bounces_as_a_world_made_in_that_mode():
    """The plan holds the bounds function `classic_bounce` picks: switched
    after frames of the other mode, the world steps as one built in the
    new mode from the same positions, and not as one left in the old."""
    switched, kept = SCENES["square"](), SCENES["square"]()
    for world in (switched, kept):
        world.kick(1)
        for _ in range(30):
            world.step()
    switched.params = switched.params.replace(classic_bounce=0)
    made = SCENES["square"](switched.params)
    for mine, theirs in ((made.xs, switched.xs), (made.ys, switched.ys),
                         (made.old_xs, switched.old_xs), (made.old_ys, switched.old_ys)):
        mine[:] = theirs
    for frame in range(90):
        for world in (switched, made, kept):
            world.step()
        assert state(switched) == state(made), frame
    assert state(switched) != state(kept)


# Another value for each parameter a scene may have nothing for (World.idle_params).
OTHER_VALUES = {"pressure": 0.0, "shape": 0.8, "self_collision": 1, "collisions": 0, "radius": 2.0}


def kicked_positions(name: str, **changes) -> list:
    world = SCENES[name](SCENES[name].params().replace(**changes))
    for frame in range(150):
        if frame in (40, 41, 90):
            world.kick(1 if frame < 90 else -1, vertical=frame == 90)
        world.step()
    return world.positions()


@pytest.mark.parametrize("name", list(SCENES))
def test_a_parameter_a_scene_has_nothing_for_changes_nothing_in_it(name):
    idle = SCENES[name]().idle_params()
    assert set(idle) <= set(OTHER_VALUES)
    plain = kicked_positions(name)
    for param in idle:
        assert kicked_positions(name, **{param: OTHER_VALUES[param]}) == plain, param


@pytest.mark.parametrize(("name", "idle"), [
    ("square", {"pressure"}),          # a square 10 cells wide may fold onto itself
    ("rope", {"pressure", "shape"}),
    ("wheel", set()),
    ("stack", {"pressure", "self_collision"}),
    ("drape", {"pressure", "shape"}),
    ("ramp", {"pressure", "self_collision", "collisions"}),
    ("pile", {"pressure", "self_collision"}),
])
def test_the_parameters_each_scene_has_nothing_for(name, idle):
    assert set(SCENES[name]().idle_params()) == idle


def lone_square(params: Params) -> World:
    world = World(40, 20, params)
    corners = [world.add_point(x, y) for x, y in ((5, 5), (7, 5), (7, 7), (5, 7))]
    for a, b in zip(corners, corners[1:] + corners[:1]):
        world.add_stick(a, b)
    world.add_stick(corners[0], corners[2])
    return world


def test_a_lone_square_away_from_obstacles_has_no_use_for_collisions_or_a_radius():
    def kicked(**changes) -> list:
        world = lone_square(Params(classic_bounce=0, **changes))
        for frame in range(150):
            if frame in (30, 31, 80):
                world.kick(1 if frame < 80 else -1, vertical=frame == 80)
            world.step()
        return world.positions()

    idle = lone_square(Params()).idle_params()
    assert set(idle) == {"collisions", "radius", "self_collision", "pressure"}
    plain = kicked()
    for param in idle:
        assert kicked(**{param: OTHER_VALUES[param]}) == plain, param
    world = lone_square(Params())
    world.add_circle(20, 15, 2)
    assert "radius" not in world.idle_params()


def test_a_tear_that_parts_a_body_in_two_gives_collisions_something_to_do():
    # Two squares joined by one stick are one body: nothing to meet.
    world = World(40, 20, Params(classic_bounce=0, tear=0.5, gravity=0.0, iterations=1))
    squares = [[world.add_point(x, y) for x, y in ((left, 5), (left + 2, 5), (left + 2, 7), (left, 7))]
               for left in (5.0, 8.0)]
    # Solved first in the pass, the link is left the most strained.
    world.add_stick(squares[0][1], squares[1][0])
    for corners in squares:
        for a, b in zip(corners, corners[1:] + corners[:1]):
            world.add_stick(a, b)
        world.add_stick(corners[0], corners[2])
    assert "collisions" in world.idle_params()
    for p in squares[1]:                # the second square two cells further off, at rest
        world.xs[p] += 2.0
        world.old_xs[p] += 2.0
    world.step()
    assert world.broken == 1 and world.stick_count == 10 and world.body_count == 2   # the link went
    assert "collisions" not in world.idle_params()
