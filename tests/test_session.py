"""app.session: parameter layering (defaults < scene < user), all-or-nothing
updates, scene switches, restart, and recovery from a non-finite world."""

from __future__ import annotations

import math

import pytest

from app.session import Session
from physics import PARAM_SPECS, SCENES, Params


def test_defaults_for_square():
    session = Session()
    assert session.scene == "square"
    assert session.params == Params()
    assert session.world.params == Params()
    assert session.overrides == {}
    assert session.defaults == Params()
    assert session.world.positions() == SCENES["square"]().positions()


@pytest.mark.parametrize("scene", list(SCENES))
def test_scene_recommendations_apply(scene):
    session = Session(scene)
    expected = Params().replace(**SCENES[scene].overrides)
    assert session.params == expected
    assert session.world.params == expected
    assert session.defaults == expected
    assert session.overrides == {}


def test_cloth_recommends_tearing():
    session = Session("cloth")
    assert session.params.tear == 0.9
    assert session.params.iterations == 10
    assert session.params.classic_bounce == 0


def test_user_overrides_beat_scene_recommendations():
    session = Session("cloth", {"tear": 2.0, "gravity": 5.0})
    assert session.params.tear == 2.0
    assert session.params.gravity == 5.0
    assert session.params.iterations == 10  # still the cloth's
    assert session.overrides == {"tear": 2.0, "gravity": 5.0}
    assert session.world.params == session.params


def test_user_override_survives_scene_switch():
    session = Session("square", {"gravity": 5.0})
    session.set_param("iterations", 40)
    session.switch_scene("cloth")
    assert session.scene == "cloth"
    assert session.params.gravity == 5.0
    assert session.params.iterations == 40
    assert session.params.tear == 0.9
    assert session.world.params == session.params
    session.switch_scene("square")
    assert session.params.gravity == 5.0
    assert session.params.tear == 0.0
    assert session.world.params == session.params


def test_a_choice_equal_to_the_scene_value_is_still_the_users():
    # Issue 8: it used to be dropped, so it did not follow into the next scene.
    session = Session("cloth")
    session.set_param("tear", 0.9)  # what the cloth recommends anyway
    assert session.overrides == {"tear": 0.9}
    session.switch_scene("square")
    assert session.params.tear == 0.9  # it followed
    session.set_param("gravity", 20.0)  # the default
    assert session.overrides == {"tear": 0.9, "gravity": 20.0}


def test_choosing_the_scene_value_after_a_change_keeps_it_as_the_users():
    session = Session("wheel")
    session.set_param("bounce", 1.5)
    session.set_param("bounce", 0.9)
    assert session.overrides == {"bounce": 0.9}
    assert session.params == SCENES["wheel"].params()
    session.switch_scene("cloth")
    assert session.params.bounce == 0.9


def test_an_exported_bridge_preset_follows_into_the_cloth():
    # The issue's own example: iterations 5, substeps 10, tear 0 from a preset.
    session = Session("bridge", {"iterations": 5, "substeps": 10, "tear": 0.0})
    session.switch_scene("cloth")
    assert (session.params.iterations, session.params.substeps, session.params.tear) == (5, 10, 0.0)


def test_overrides_given_at_start_are_kept_even_when_equal_to_the_scene_value():
    session = Session("rope", {"iterations": 20, "gravity": 3.0})
    assert session.overrides == {"iterations": 20, "gravity": 3.0}


def test_reset_param_goes_back_to_scene_value():
    session = Session("cloth", {"tear": 2.0, "gravity": 5.0})
    params = session.reset_param("tear")
    assert params.tear == 0.9
    assert session.params.tear == 0.9
    assert session.world.params.tear == 0.9
    assert session.overrides == {"gravity": 5.0}
    session.reset_param("tear")  # not overridden: no error, no change
    assert session.overrides == {"gravity": 5.0}


def test_reset_all():
    session = Session("wheel", {"tear": 2.0, "gravity": 5.0, "substeps": 4})
    params = session.reset_all()
    assert params == SCENES["wheel"].params()
    assert session.world.params == params
    assert session.overrides == {}


def test_update_takes_effect_on_the_running_world_without_restart():
    session = Session()
    for _ in range(5):
        session.step()
    world = session.world
    positions = world.positions()
    session.update({"gravity": 50.0, "damping": 0.5})
    assert session.world is world
    assert world.positions() == positions
    assert world.frame == 5
    assert world.params.gravity == 50.0
    assert world.params.damping == 0.5


def test_update_converts_to_parameter_types():
    session = Session()
    params = session.update({"iterations": 12.0, "gravity": 3})
    assert params.iterations == 12 and type(params.iterations) is int
    assert params.gravity == 3.0 and type(params.gravity) is float


@pytest.mark.parametrize(
    "bad",
    [
        {"gravity": 7.0, "damping": 2.0},
        {"gravity": 7.0, "iterations": 0},
        {"gravity": 7.0, "iterations": 2.5},
        {"gravity": 7.0, "timestep": math.nan},
        {"gravity": 7.0, "damping": "high"},
        {"gravity": 7.0, "classic_bounce": True},
    ],
)
def test_update_is_all_or_nothing(bad):
    session = Session("cloth", {"kick": 3.0})
    before = (session.params, dict(session.overrides), session.world.params)
    with pytest.raises(ValueError):
        session.update(bad)
    assert (session.params, session.overrides, session.world.params) == before
    assert session.params.gravity != 7.0


def test_unknown_names_rejected():
    session = Session()
    with pytest.raises(ValueError, match="gravty"):
        session.update({"gravity": 3.0, "gravty": 3.0})
    assert session.params == Params()
    with pytest.raises(ValueError, match="nope"):
        session.set_param("nope", 1.0)


def test_unknown_scene_rejected():
    with pytest.raises(ValueError, match="nope"):
        Session("nope")
    session = Session("rope")
    with pytest.raises(ValueError, match="square"):
        session.switch_scene("nope")
    assert session.scene == "rope"


def test_switch_scene_builds_the_new_world():
    session = Session()
    session.step()
    session.switch_scene("bridge")
    fresh = SCENES["bridge"]()
    assert session.world.positions() == fresh.positions()
    assert session.world.sticks() == fresh.sticks()
    assert session.world.frame == 0


def test_world_size_is_kept_across_scenes():
    session = Session("square", world_size=(60, 30))
    assert (session.world.width, session.world.height) == (60, 30)
    session.switch_scene("cloth")
    assert (session.world.width, session.world.height) == (60, 30)
    session.restart()
    assert (session.world.width, session.world.height) == (60, 30)


def test_restart_rebuilds_scene_with_params_in_force():
    session = Session("cloth", {"gravity": 4.0})
    initial = session.world.positions()
    for _ in range(20):
        session.step()
    session.world.kick(1)
    assert session.world.positions() != initial
    session.restart()
    assert session.world.positions() == initial
    assert session.world.frame == 0
    assert session.world.broken == 0
    assert session.world.params == session.params
    assert session.params.gravity == 4.0


def test_step_advances_one_frame_and_measures():
    session = Session()
    assert session.step() is True
    assert session.world.frame == 1
    assert session.physics_ms >= 0.0
    assert math.isfinite(session.physics_ms)


@pytest.mark.parametrize("coordinate", ["xs", "ys"])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_step_returns_false_on_non_finite_and_restarts(coordinate, value):
    session = Session("rope", {"gravity": 9.0})
    for _ in range(4):
        session.step()
    getattr(session.world, coordinate)[3] = value
    assert session.step() is False
    assert session.world.is_finite()
    assert session.world.frame == 0
    assert session.world.positions() == SCENES["rope"](session.params).positions()
    assert session.params.gravity == 9.0
    assert session.step() is True


def test_metrics_counts():
    session = Session("cloth")
    metrics = session.metrics()
    assert metrics.points == session.world.point_count
    assert metrics.sticks == session.world.stick_count
    assert metrics.broken == 0


def test_every_parameter_can_be_set_to_its_range_ends():
    session = Session()
    for spec in PARAM_SPECS:
        for value in (spec.minimum, spec.maximum):
            session.set_param(spec.name, value)
            assert getattr(session.params, spec.name) == value
            assert getattr(session.world.params, spec.name) == value


def test_choose_makes_the_given_choices_the_whole_set():
    session = Session("cloth", {"gravity": 5.0, "tear": 2.0})
    session.choose({"iterations": 3})
    assert session.overrides == {"iterations": 3}
    assert session.params == SCENES["cloth"].params().replace(iterations=3)
    assert session.world.params == session.params
    session.choose({})
    assert session.params == SCENES["cloth"].params()
    with pytest.raises(ValueError, match="gravity"):
        session.choose({"gravity": 1e9})
