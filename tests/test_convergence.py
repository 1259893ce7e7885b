"""The convergence readout's figures (physics.metrics.watched_step and the
session's watched frames) against a direct computation from World itself."""

from __future__ import annotations

import copy
import math

import pytest

from app.session import Session
from physics import SCENES, Params, World
from physics.constraints import ROPE, STRUT
from physics.metrics import OUT_OF_SHAPE, stick_errors, watched_step


def scene_world(name: str, frames: int, **changes) -> World:
    """A scene after some frames, with a kick so that nothing is at rest."""
    world = SCENES[name](SCENES[name].params().replace(**changes))
    for frame in range(frames):
        if frame == 3:
            world.kick(1)
        world.step()
    return world


def direct_errors(world: World) -> tuple[float, float]:
    # A rope only errs stretched, a strut only squashed (the ragdoll's limits).
    errors = []
    for a, b, rest, kind in zip(world.stick_a, world.stick_b, world.rest, world.stick_kind):
        error = (math.hypot(world.xs[b] - world.xs[a], world.ys[b] - world.ys[a]) - rest) / rest
        errors.append(max(error, 0.0) if kind == ROPE else max(-error, 0.0) if kind == STRUT else abs(error))
    return math.fsum(errors) / len(errors), max(errors)


CASES = [
    ("square", {}),  # classic: bounce on every pass
    ("cloth", {"tear": 0.0}),
    ("rope", {}),
    ("wheel", {"substeps": 1}),  # XPBD
    ("wheel", {}),  # XPBD, 4 substeps
    ("bridge", {}),  # 10 substeps
    ("ragdoll", {}),
]


@pytest.mark.parametrize(("scene", "changes"), CASES)
def test_a_watched_replay_is_the_real_frame_and_its_figures_are_the_errors_after_it(scene, changes):
    world = scene_world(scene, 12, **changes)
    replay = copy.deepcopy(world)
    world.step()
    convergence = watched_step(replay)
    # The replay computed exactly the frame the world took.
    assert (replay.xs, replay.ys, replay.old_xs, replay.old_ys) == (world.xs, world.ys, world.old_xs, world.old_ys)
    mean, worst = direct_errors(world)
    assert convergence.mean == pytest.approx(mean, rel=1e-12)
    assert convergence.worst == worst
    assert worst > 0.0


ONE_SUBSTEP = [(scene, changes) for scene, changes in CASES
               if SCENES[scene].params().replace(**changes).substeps == 1]


@pytest.mark.parametrize(("scene", "changes"), ONE_SUBSTEP)
def test_the_worst_error_after_pass_j_is_that_of_a_frame_of_j_iterations(scene, changes):
    # With one substep, the first j passes of a frame are a whole frame of j
    # iterations (tearing comes after the passes, so it is left out here).
    before = scene_world(scene, 12, **changes)
    iterations = before.params.iterations
    passes = watched_step(copy.deepcopy(before)).passes
    assert len(passes) == iterations
    for j in range(1, iterations + 1):
        direct = copy.deepcopy(before)
        direct.params = before.params.replace(iterations=j, tear=0.0)
        direct.step()
        assert passes[j - 1] == direct_errors(direct)[1], j
    # More passes help here: the last pass is better than the first.
    assert passes[-1] < passes[0]


@pytest.mark.parametrize("scene", ["bridge", "wheel"])
def test_with_substeps_every_pass_of_every_substep_is_measured(scene):
    before = scene_world(scene, 12)
    params = before.params
    after = copy.deepcopy(before)
    after.step()
    convergence = watched_step(copy.deepcopy(before))
    assert len(convergence.passes) == params.substeps * params.iterations
    # Nothing tears, so the last pass leaves the frame's own worst error.
    assert convergence.passes[-1] == direct_errors(after)[1]


def test_a_world_without_sticks_has_no_error():
    world = World()
    world.add_point(5.0, 5.0)
    convergence = watched_step(world)
    assert (convergence.mean, convergence.worst) == (0.0, 0.0)
    assert convergence.passes == (0.0,) * Params().iterations


def test_the_session_watches_its_measured_frames_only_while_watched():
    watched, plain = Session("cloth"), Session("cloth")
    built = watched.convergence
    assert built.passes == () and built == stick_errors(watched.world)
    watched.step()
    assert watched.convergence is built  # not watched: no replay
    watched.watched = True
    watched.step(measured=False)
    assert watched.convergence is built  # its metrics not taken: no replay
    before = copy.deepcopy(watched.world)
    watched.step()
    plain.step(), plain.step(), plain.step()
    measured = watched.convergence
    assert measured == watched_step(before)
    assert len(measured.passes) == watched.params.iterations
    # Watching does not disturb the real world.
    assert watched.world.positions() == plain.world.positions()
    watched.watched = False
    watched.step()
    assert watched.convergence is measured


def test_restart_and_scene_switch_forget_the_last_frames_passes():
    session = Session("rope")
    session.watched = True
    session.step()
    assert session.convergence.passes
    session.restart()
    assert session.convergence.passes == ()
    session.step()
    session.switch_scene("cloth")
    assert session.convergence == stick_errors(session.world)


def settled(name: str, frames: int = 300, **changes) -> World:
    world = SCENES[name](SCENES[name].params().replace(**changes))
    for _ in range(frames):
        world.step()
    return world


@pytest.mark.parametrize("scene", list(SCENES))
def test_every_scene_at_its_defaults_holds_its_shapes(scene):
    assert watched_step(settled(scene)).held


@pytest.mark.parametrize(("scene", "changes"), [
    ("pile", {"iterations": 1, "substeps": 1}),     # crushed flat on the floor
    ("stack", {"iterations": 1}),                   # the lower squares squashed
    ("rope", {"iterations": 5}),                    # stretched a quarter long
])
def test_too_few_passes_leave_stiff_sticks_not_held(scene, changes):
    world = settled(scene, **changes)
    convergence = watched_step(world)
    assert convergence.mean > OUT_OF_SHAPE and not convergence.held


def test_compliant_sticks_stretched_as_asked_are_held():
    # The rope at 5 passes is as stretched when it is soft: by design then.
    world = settled("rope", iterations=5, compliance=0.01)
    convergence = watched_step(world)
    assert convergence.mean > OUT_OF_SHAPE and convergence.held
