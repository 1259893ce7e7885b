"""Preset files (issue 4): dump/parse round trips, subsets, the scene key, and
errors that name the file."""

from __future__ import annotations

import tomllib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app import presets
from app.presets import Preset, PresetError, dump, load, parse, save
from physics import PARAM_SPECS, SCENES, SPECS_BY_NAME, Params


def value_strategy(spec):
    if spec.kind is int:
        return st.integers(spec.minimum, spec.maximum)
    return st.floats(spec.minimum, spec.maximum, allow_nan=False, allow_infinity=False)


def grid_strategy(spec):
    steps = round((spec.maximum - spec.minimum) / spec.step)
    return st.integers(0, steps).map(lambda k: spec.kind(round(spec.minimum + k * spec.step, spec.decimals)))


params_strategy = st.fixed_dictionaries({spec.name: value_strategy(spec) for spec in PARAM_SPECS}).map(
    lambda values: Params(**values))
grid_params_strategy = st.fixed_dictionaries({spec.name: grid_strategy(spec) for spec in PARAM_SPECS}).map(
    lambda values: Params(**values))


# -- round trips ------------------------------------------------------------------------


@pytest.mark.parametrize("scene", list(SCENES))
def test_defaults_round_trip(scene):
    params = SCENES[scene].params()
    preset = parse(dump(params, scene))
    assert preset.scene == scene
    assert preset.resolved() == params
    # Nothing differs from the scene's own values: nothing is the user's.
    assert preset.params == {}


@settings(max_examples=200, deadline=None)
@given(params=params_strategy, scene=st.sampled_from(list(SCENES)))
def test_any_params_round_trip_exactly(params, scene):
    preset = parse(dump(params, scene))
    assert preset.scene == scene
    assert preset.resolved() == params
    # Bit for bit, not just close: repr() floats.
    for spec in PARAM_SPECS:
        assert repr(getattr(preset.resolved(), spec.name)) == repr(getattr(params, spec.name))
    for name, value in preset.params.items():
        assert type(value) is SPECS_BY_NAME[name].kind


@settings(max_examples=100, deadline=None)
@given(params=grid_params_strategy)
def test_slider_grid_params_round_trip(params):
    assert parse(dump(params, "square")).resolved() == params


def test_dump_writes_every_parameter_and_marks_only_the_changed_ones_as_the_users():
    # Issue 8: every value was written as the user's own, so an exported,
    # untouched bridge carried its 10 substeps into every other scene.
    params = SCENES["cloth"].params().replace(gravity=12.0)
    text = dump(params, "cloth", "strain")
    data = tomllib.loads(text)
    assert data == {"scene": "cloth", "style": "strain", "gravity": 12.0}
    for spec in PARAM_SPECS:
        if spec.name != "gravity":
            assert f"# {spec.name} = {getattr(params, spec.name)!r}" in text
    assert parse(text) == Preset("cloth", {"gravity": 12.0}, "strain")


def test_style_is_checked():
    with pytest.raises(PresetError, match="unknown style 'ascii'; choose from braille, classic, strain"):
        parse('style = "ascii"\n', "my.toml")


def test_save_then_load_round_trip(tmp_path):
    params = Params(gravity=12.5, iterations=17, timestep=0.07, compliance=0.0015, tear=1.35)
    path = save(tmp_path / "deep" / "mine.toml", params, "wheel")
    assert path.exists()
    preset = load(path)
    assert preset.scene == "wheel" and preset.style is None
    assert preset.resolved() == params


# -- subsets and the scene -----------------------------------------------------------


def test_subset_preset():
    preset = parse("gravity = 12\niterations = 20\n")
    assert preset.scene is None
    assert preset.params == {"gravity": 12.0, "iterations": 20}
    assert type(preset.params["gravity"]) is float
    assert type(preset.params["iterations"]) is int


def test_empty_preset():
    assert parse("") == Preset(None, {})
    assert parse("# nothing\n") == Preset(None, {})


def test_scene_only_preset():
    assert parse('scene = "bridge"\n') == Preset("bridge", {})


def test_whole_float_accepted_for_integer_parameter():
    assert parse("iterations = 7.0\n").params == {"iterations": 7}
    assert type(parse("iterations = 7.0\n").params["iterations"]) is int


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=lambda spec: spec.name)
def test_range_ends_accepted(spec):
    for value in (spec.minimum, spec.maximum):
        assert parse(f"{spec.name} = {value!r}\n").params == {spec.name: value}


# -- rejections -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("classic_bounce = true\n", ["classic_bounce", "must be a whole number", "got true (write 1)"]),
        ("iterations = false\n", ["iterations", "must be a whole number", "got false"]),
        ('damping = "0.5"\n', ["damping", "must be a number"]),
        ("gravity = [1, 2]\n", ["gravity", "must be a number"]),
        ("iterations = 2.5\n", ["iterations", "whole number"]),
        ("damping = 1.5\n", ["damping", "0.00 to 1.00"]),
        ("gravity = -51\n", ["gravity", "-50 to 100"]),
        ("timestep = nan\n", ["timestep", "0.01 to 0.50"]),
        ("timestep = inf\n", ["timestep", "0.01 to 0.50"]),
        ("gravty = 3\n", ["'gravty'", "did you mean 'gravity'"]),
        ("wall-bounce = 1\n", ["'wall-bounce'", "did you mean 'wall_bounce'"]),
        ("scnee = \"rope\"\n", ["'scnee'", "did you mean 'scene'"]),
        ("[physics]\ngravity = 3\n", ["[physics] is a table"]),
        ('scene = "nope"\n', ["'nope'", *SCENES]),
        ("scene = 3\n", ["scene", *SCENES]),
        ("gravity = = 3\n", ["TOML", "line 1"]),
    ],
)
def test_bad_values_are_rejected_naming_the_file(text, words):
    with pytest.raises(PresetError) as error:
        parse(text, "my.toml")
    message = str(error.value)
    assert message.startswith("my.toml: ")
    for word in words:
        assert word in message
    assert "\n" not in message


def test_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text('scene = "cloth"\n\ngravity = 12.0\ntear = \n')
    with pytest.raises(PresetError) as error:
        load(path)
    assert str(path) in str(error.value)
    assert "line 4" in str(error.value)


@pytest.mark.parametrize("text", ['scene = "cloth"\ngravity = ', 'scene = "cloth"\ngravity', "a = [1,\n2,\n3"])
def test_syntax_error_at_the_end_of_the_file_names_the_last_line(text):
    # tomllib only says "(at end of document)" there.
    with pytest.raises(PresetError) as error:
        parse(text, "my.toml")
    last = len(text.splitlines())
    assert f"line {last}" in str(error.value)
    assert "end of document" not in str(error.value)


def test_load_names_the_file_for_every_problem(tmp_path):
    missing = tmp_path / "missing.toml"
    with pytest.raises(PresetError, match="missing.toml: no such preset file"):
        load(missing)
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    with pytest.raises(PresetError) as error:
        load(folder)
    assert str(error.value) == f"{folder}: is a folder, not a preset file"  # not "[Errno 21] ..."
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00gravity")
    with pytest.raises(PresetError) as error:
        load(binary)
    assert str(binary) in str(error.value)
    bad_value = tmp_path / "range.toml"
    bad_value.write_text("kick = 99\n")
    with pytest.raises(PresetError) as error:
        load(bad_value)
    assert str(error.value).startswith(f"{bad_value}: kick")


def test_preset_error_is_a_value_error():
    assert issubclass(PresetError, ValueError)
    assert presets.ALLOWED_KEYS[0] == "scene"
