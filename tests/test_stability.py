"""Stability: any parameters from the table, any scene, any input: nothing escapes or blows up.

And the safety net (World.MAX_SPEED, the ceiling) never alters the classic square.
"""

from __future__ import annotations

import math
import random

import pytest
from hypothesis import HealthCheck, Phase, assume, example, given, settings
from hypothesis import strategies as st

from physics import PARAM_SPECS, SCENES, Params, World
from physics.literal import Simulation
from test_shapes import WHEEL_AT_REST, energy_after_kicks, rim_spin

# -- random parameters, straight from the table ----------------------------------------


def _strategy(spec) -> st.SearchStrategy:
    if spec.kind is int:
        return st.integers(spec.minimum, spec.maximum)
    return st.floats(spec.minimum, spec.maximum, allow_nan=False, allow_infinity=False)


PARAMS = st.fixed_dictionaries({spec.name: _strategy(spec) for spec in PARAM_SPECS}).map(lambda d: Params(**d))

# Input events: (frame, action). Coordinates are fractions of the world so
# that one strategy serves every size; drags reach well outside the bounds
# (up to the ceiling and beyond) to exercise the clamping.
ACTION = st.one_of(
    st.tuples(st.just("kick"), st.sampled_from([1, -1]), st.booleans()),
    st.tuples(st.just("grab"), st.floats(0, 1), st.floats(0, 1)),
    st.tuples(st.just("drag"), st.floats(-1, 2), st.floats(-60, 2)),
    st.tuples(st.just("release")),
    st.tuples(st.just("pin"), st.floats(0, 1), st.floats(0, 1), st.booleans()),
    st.tuples(st.just("substeps"), st.integers(1, 20)),
)
MAX_FRAMES = 150
EVENTS = st.lists(st.tuples(st.integers(0, MAX_FRAMES - 1), ACTION), max_size=30)
SIZES = st.sampled_from([(40, 20), (60, 30)])

# Work budget per example, in point-or-stick updates (~0.1 s): keeps the heavy
# corner (cloth at 50 iterations x 20 substeps) to a few frames, light draws
# to 150. A mid-run substeps change can raise the cost; the run then stops
# early, at twice the budget.
BUDGET = 400_000
MIN_FRAMES = 6


def work_per_frame(world: World) -> int:
    return world.params.iterations * world.params.substeps * (world.stick_count + world.point_count)


def frames_for(world: World) -> int:
    return max(MIN_FRAMES, min(MAX_FRAMES, BUDGET // work_per_frame(world)))


def apply(world: World, action: tuple) -> None:
    kind = action[0]
    if kind == "kick":
        world.kick(action[1], vertical=action[2])
    elif kind == "grab":
        i = world.nearest_point(action[1] * world.right, action[2] * world.floor, 1e9)
        assert i is not None
        world.grab(i)
    elif kind == "drag":
        world.drag_to(action[1] * world.right, action[2] * world.height)
    elif kind == "release":
        world.release()
    elif kind == "pin":
        i = world.nearest_point(action[1] * world.right, action[2] * world.floor, 1e9)
        world.set_pinned(i, action[3])
    elif kind == "substeps":
        world.params = world.params.replace(substeps=action[1])


def assert_contained(world: World, sticks: int) -> None:
    isfinite = math.isfinite
    for values in (world.xs, world.ys, world.old_xs, world.old_ys):
        assert all(isfinite(v) for v in values)
    for i, (x, y) in enumerate(world.positions()):
        assert 0.0 <= x <= world.width - 2, (i, x)
        assert world.ceiling <= y <= world.height - 2, (i, y)
    assert world.stick_count + world.broken == sticks
    assert len(world.strains()) == world.stick_count


def run_scripted(name: str, params: Params, size: tuple[int, int], events: list) -> World:
    world = SCENES[name](params, *size)
    frames = frames_for(world)
    sticks = world.stick_count
    by_frame: dict[int, list] = {}
    for frame, action in events:
        by_frame.setdefault(frame % frames, []).append(action)
    assert_contained(world, sticks)
    work = 0
    for frame in range(frames):
        for action in by_frame.get(frame, ()):
            apply(world, action)
        work += work_per_frame(world)
        world.step()
        assert_contained(world, sticks)
        if frame >= MIN_FRAMES and work > 2 * BUDGET:
            break
    return world


@pytest.mark.parametrize("name", list(SCENES))
# Derandomized: the same examples every run (no flaky CI, no example database);
# 10 per scene, 60 in all. No shrinking: each example is up to ~0.2 s of
# stepping, so shrinking a failure could take minutes; the unshrunk falsifying
# example is still printed and replays exactly (the simulation is deterministic).
@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True,
          phases=[Phase.explicit, Phase.generate])
@given(params=PARAMS, size=SIZES, events=EVENTS)
def test_any_params_any_input_stay_finite_and_in_bounds(name: str, params: Params, size, events):
    run_scripted(name, params, size, events)


# -- the wheel's air at any pressure -------------------------------------------------------


# Derandomized, as above; each example is two runs of up to 800 wheel frames.
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True,
          phases=[Phase.explicit, Phase.generate])
@example(pressure=1.05, substeps=10, iterations=10, compliance=0.0, kick=20.0, kicks="right")
@example(pressure=0.5, substeps=4, iterations=5, compliance=0.0005, kick=5.0, kicks="none")
@given(pressure=st.floats(0.0, 2.0), substeps=st.integers(1, 10), iterations=st.integers(1, 20),
       compliance=st.sampled_from([0.0, 1e-5, 0.0005, 0.005]), kick=st.floats(0.0, 20.0),
       kicks=st.sampled_from(["none", "right", "both"]))
def test_any_pressure_lets_the_kicked_wheel_come_to_rest(pressure, substeps, iterations, compliance, kick, kicks):
    # Where the wheel without air does not come to rest either (one pass of
    # rigid sticks can pump by itself), the air is not to blame. Kicked 200
    # times, it slides to a stop over hundreds of frames, its energy falling
    # at the damping's rate: 600 frames of rest, as the scene's own test, or
    # a slide a little slower to stop (0.105 at frame 300, 0.089 without
    # air; 0.014 at frame 400) is taken for a wheel that does not stop.
    def settled(pressure: float) -> bool:
        params = SCENES["wheel"].params().replace(pressure=pressure, substeps=substeps, iterations=iterations,
                                                  compliance=compliance, kick=kick)
        world = SCENES["wheel"](params)
        energies = energy_after_kicks(world, kicks)
        return max(energies[-100:]) < WHEEL_AT_REST and abs(rim_spin(world)) < 1e-3

    assume(settled(0.0))
    assert settled(pressure)


FALLING_UP = {"gravity", "iterations", "substeps"}  # at their minimum, the rest at maximum

CORNERS = {
    "all-min": lambda spec: spec.minimum,
    "all-max": lambda spec: spec.maximum,
    # Fastest fall upwards (gravity -50, frictionless, longest step), cheap
    # enough for 150 frames: reaches and tests the ceiling.
    "falling-up": lambda spec: spec.minimum if spec.name in FALLING_UP else spec.maximum,
}


@pytest.mark.parametrize("name", list(SCENES))
@pytest.mark.parametrize("corner", list(CORNERS))
def test_extreme_corners_of_the_table_stay_finite_and_in_bounds(name: str, corner: str):
    # The corners hypothesis may not hit together: every parameter at an end.
    params = Params(**{spec.name: CORNERS[corner](spec) for spec in PARAM_SPECS})
    rng = random.Random(name + corner)
    events = [(rng.randrange(MAX_FRAMES), ("kick", rng.choice([1, -1]), rng.random() < 0.5)) for _ in range(20)]
    events += [(3, ("grab", 0.5, 0.5)), (4, ("drag", 2.0, -60.0)), (8, ("drag", -1.0, 2.0)), (12, ("release",))]
    run_scripted(name, params, (40, 20), events)


BOUNCY = Params(damping=1.0, bounce=2.0, wall_bounce=2.0, iterations=50, gravity=100.0, timestep=0.5, kick=20.0)


def _peak_speed(world: World, frames: int, kicks: bool) -> float:
    rng = random.Random(5)
    sticks = world.stick_count
    world.kick(1)
    peak = 0.0
    for frame in range(frames):
        if kicks:
            world.kick(rng.choice([1, -1]), vertical=frame % 3 == 0)
        world.step()
        assert_contained(world, sticks)
        peak = max(peak, max(abs(a - b) for a, b in zip(world.xs + world.ys, world.old_xs + world.old_ys)))
    return peak


@pytest.mark.parametrize("name", ["square", "ragdoll", "cloth"])
@pytest.mark.parametrize("kicks", [False, True], ids=["one-kick", "kicked"])
def test_bounce_above_one_cannot_pump_speed_for_ever(name: str, kicks: bool):
    # Frictionless, bounce 2, and classic_bounce compounding it on each of 50
    # passes: the worst pump in the table. The cap holds every rebound to
    # MAX_SPEED; the sticks' position corrections add at most about a box.
    world = SCENES[name](BOUNCY)
    assert _peak_speed(world, 300, kicks) <= World.MAX_SPEED + world.width + world.height


def test_without_the_cap_the_pump_runs_away():
    # The same run with the cap lifted: this is what MAX_SPEED is for.
    world = SCENES["square"](BOUNCY)
    world.MAX_SPEED = math.inf
    assert _peak_speed(world, 300, kicks=False) > 1e6


# -- the safety net does not touch the classic square ---------------------------------


def _state(world: World) -> list[float]:
    return [*world.xs, *world.ys, *world.old_xs, *world.old_ys]


def _literal_state(sim: Simulation) -> list[float]:
    pts = sim.points
    return [p.x for p in pts] + [p.y for p in pts] + [p.old_x for p in pts] + [p.old_y for p in pts]


def _uncapped_square() -> World:
    world = SCENES["square"]()
    world.MAX_SPEED = math.inf  # instance attribute shadows the class's cap
    return world


@pytest.mark.parametrize("pattern", ["random", "bursts-of-7", "always-right"])
def test_classic_square_kicked_every_frame_never_needs_the_cap(pattern: str):
    rng = random.Random(pattern)
    keys = {
        "random": lambda i: rng.choice(["Right", "Left"]),
        "bursts-of-7": lambda i: "Right" if (i // 7) % 2 else "Left",
        "always-right": lambda i: "Right",
    }[pattern]
    sim = Simulation.square()  # the original: no cap, no ceiling
    capped = SCENES["square"]()
    uncapped = _uncapped_square()
    peak = 0.0
    highest = 0.0
    for frame in range(2000):
        key = keys(frame)
        sim.frame(key)
        for world in (capped, uncapped):
            world.kick(1 if key == "Right" else -1)
            world.step()
        assert _state(capped) == _state(uncapped), frame
        literal = _literal_state(sim)
        assert max(abs(a - b) for a, b in zip(_state(capped), literal)) < 1e-9, frame
        n = len(sim.points)
        speeds = [abs(literal[k] - literal[k + 2 * n]) for k in range(2 * n)]
        peak = max(peak, max(speeds) + 5.0)  # plus the next kick
        highest = min(highest, min(literal[n:2 * n]))
    assert peak < World.MAX_SPEED
    assert highest > capped.ceiling
