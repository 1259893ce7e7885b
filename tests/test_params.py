"""Params: the one table of tunables, its defaults (the original's constants) and validation."""

from __future__ import annotations

import dataclasses
import math

import pytest

from physics.params import DERIVED, PARAM_SPECS, SPECS_BY_NAME, ParamSpec, Params, alpha_tilde, substep_time

SPEC_IDS = [spec.name for spec in PARAM_SPECS]

# The original C# program's constants (shared/reference/original.md), plus the
# neutral values of the parameters it did not have.
ORIGINAL = {
    "damping": 0.99,
    "bounce": 1.25,
    "wall_bounce": 0.5,
    "gravity": 20.0,
    "iterations": 5,
    "timestep": 0.16,
    "kick": 5.0,
    "compliance": 0.0,
    "substeps": 1,
    "tear": 0.0,
    "classic_bounce": 1,
    # Contacts between bodies change nothing in a world of one body; friction
    # and self-collision are off; pressure acts only on areas, which the
    # square has none of; shape keeping is off.
    "collisions": 1,
    "radius": 0.5,
    "friction": 0.0,
    "self_collision": 0,
    "pressure": 1.0,
    "shape": 0.0,
}


def assert_names_field_and_range(message: str, spec: ParamSpec) -> None:
    assert spec.name in message
    assert spec.format(spec.minimum) in message
    assert spec.format(spec.maximum) in message


# -- defaults -------------------------------------------------------------------


def test_defaults_are_the_originals_constants():
    params = Params()
    assert params.as_dict() == ORIGINAL
    for name, value in ORIGINAL.items():
        assert type(getattr(params, name)) is type(value), name


def test_table_and_dataclass_have_the_same_fields_in_order():
    assert [f.name for f in dataclasses.fields(Params)] == SPEC_IDS
    assert list(SPECS_BY_NAME) == SPEC_IDS
    assert len(set(SPEC_IDS)) == len(SPEC_IDS)


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=SPEC_IDS)
def test_every_spec_is_complete_and_its_default_is_in_range(spec: ParamSpec):
    assert isinstance(spec.name, str) and spec.name.isidentifier()
    for value in (spec.default, spec.minimum, spec.maximum, spec.step):
        assert isinstance(value, (int, float)) and not isinstance(value, bool)
        assert math.isfinite(value)
    assert spec.minimum < spec.maximum
    assert spec.minimum <= spec.default <= spec.maximum
    assert 0 < spec.step <= spec.maximum - spec.minimum
    assert isinstance(spec.help, str) and spec.help.strip()
    if spec.kind is int:
        for value in (spec.default, spec.minimum, spec.maximum, spec.step):
            assert isinstance(value, int)
    assert spec.check(spec.default) == spec.default


def test_ranges_allow_exploring():
    assert SPECS_BY_NAME["gravity"].minimum < 0 < SPECS_BY_NAME["gravity"].maximum
    assert (SPECS_BY_NAME["iterations"].minimum, SPECS_BY_NAME["iterations"].maximum) == (1, 50)
    assert SPECS_BY_NAME["compliance"].minimum == 0
    assert SPECS_BY_NAME["compliance"].maximum >= 0.05
    assert (SPECS_BY_NAME["substeps"].minimum, SPECS_BY_NAME["substeps"].maximum) == (1, 20)
    assert SPECS_BY_NAME["damping"].maximum == 1.0
    assert SPECS_BY_NAME["bounce"].minimum == 0 and SPECS_BY_NAME["bounce"].maximum > 1.25
    assert SPECS_BY_NAME["tear"].minimum == 0


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=SPEC_IDS)
def test_range_ends_are_accepted(spec: ParamSpec):
    for value in (spec.minimum, spec.maximum):
        params = Params(**{spec.name: value})
        assert getattr(params, spec.name) == value
        assert type(getattr(params, spec.name)) is spec.kind


def test_values_are_coerced_to_the_fields_type():
    params = Params(gravity=7, iterations=12.0, substeps=3.0, classic_bounce=0.0)
    assert params.gravity == 7.0 and type(params.gravity) is float
    assert params.iterations == 12 and type(params.iterations) is int
    assert params.substeps == 3 and type(params.substeps) is int
    assert params.classic_bounce == 0 and type(params.classic_bounce) is int


# -- rejection --------------------------------------------------------------------


def _out_of_range(spec: ParamSpec) -> list[float | int]:
    span = spec.maximum - spec.minimum
    below = spec.minimum - spec.step
    above = spec.maximum + spec.step
    values = [below, above, spec.minimum - 1000 * span, spec.maximum + 1000 * span]
    if spec.kind is float:
        values += [spec.minimum - 1e-9, spec.maximum + 1e-9]
    return values


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=SPEC_IDS)
def test_out_of_range_is_rejected_naming_field_and_range(spec: ParamSpec):
    for value in _out_of_range(spec):
        with pytest.raises(ValueError) as caught:
            Params(**{spec.name: value})
        assert_names_field_and_range(str(caught.value), spec)


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=SPEC_IDS)
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_is_rejected_naming_field_and_range(spec: ParamSpec, value: float):
    with pytest.raises(ValueError) as caught:
        Params(**{spec.name: value})
    assert_names_field_and_range(str(caught.value), spec)


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=SPEC_IDS)
def test_huge_integer_is_rejected_naming_field_and_range(spec: ParamSpec):
    # An int too big for a float (a pasted CLI value, a preset file typo).
    with pytest.raises(ValueError) as caught:
        Params(**{spec.name: 10**400})
    assert_names_field_and_range(str(caught.value), spec)


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=SPEC_IDS)
@pytest.mark.parametrize("value", ["1", "", True, False, None, [1], 1j], ids=repr)
def test_wrong_type_is_rejected_naming_field_and_range(spec: ParamSpec, value: object):
    with pytest.raises(ValueError) as caught:
        Params(**{spec.name: value})
    assert_names_field_and_range(str(caught.value), spec)


@pytest.mark.parametrize("spec", [s for s in PARAM_SPECS if s.kind is int], ids=lambda s: s.name)
def test_non_whole_values_of_int_params_are_rejected(spec: ParamSpec):
    for value in (spec.minimum + 0.5, spec.maximum - 0.25, spec.minimum + 1e-9):
        with pytest.raises(ValueError) as caught:
            Params(**{spec.name: value})
        message = str(caught.value)
        assert_names_field_and_range(message, spec)
        assert "whole" in message


def test_messages_show_the_range_readably():
    with pytest.raises(ValueError, match=r"iterations .*1 to 50"):
        Params(iterations=0)
    with pytest.raises(ValueError, match=r"damping .*0\.00 to 1\.00"):
        Params(damping=1.5)
    with pytest.raises(ValueError, match=r"substeps .*1 to 20"):
        Params(substeps=21)


def test_unknown_field_is_rejected():
    with pytest.raises(TypeError):
        Params(gravitee=3.0)


# -- replace / frozen -----------------------------------------------------------------


def test_replace_changes_only_the_given_fields():
    base = Params()
    changed = base.replace(gravity=-5, iterations=30)
    assert changed.gravity == -5.0 and changed.iterations == 30
    assert {k: v for k, v in changed.as_dict().items() if k not in ("gravity", "iterations")} == {
        k: v for k, v in base.as_dict().items() if k not in ("gravity", "iterations")
    }
    assert base == Params()


@pytest.mark.parametrize(
    "change", [{"gravity": 1000.0}, {"iterations": 0}, {"iterations": 2.5}, {"damping": math.nan}, {"kick": "5"}]
)
def test_replace_validates(change: dict):
    with pytest.raises(ValueError):
        Params().replace(**change)


def test_params_are_frozen():
    params = Params()
    with pytest.raises(dataclasses.FrozenInstanceError):
        params.gravity = 3.0  # type: ignore[misc]
    assert params.gravity == 20.0


def test_params_are_values():
    assert Params() == Params()
    assert hash(Params()) == hash(Params())
    assert Params(gravity=3) != Params()


# -- scales, shown values and derived values ---------------------------------------------


def test_compliance_spans_decades_so_it_is_declared_on_a_log_scale():
    spec = SPECS_BY_NAME["compliance"]
    assert spec.scale == "log"
    assert spec.minimum == 0.0  # rigid stays reachable
    assert spec.maximum / spec.step >= 1e4
    assert {s.scale for s in PARAM_SPECS} <= {"linear", "log"}


def test_a_scale_must_be_one_the_slider_knows_and_a_log_scale_must_fit():
    with pytest.raises(ValueError, match="scale must be one of linear, log"):
        ParamSpec("x", 1.0, 0.0, 2.0, 0.1, "help", "cubic")
    with pytest.raises(ValueError, match="log scale needs"):
        ParamSpec("x", 1.0, 0.0, 2.0, 5.0, "help", "log")


@pytest.mark.parametrize(("name", "value", "text"), [
    ("damping", 0.99, "0.99"),
    ("damping", 0.9, "0.90"),
    ("damping", 0.935, "0.935"),  # typed between the steps: shown as typed
    ("gravity", 20.0, "20"),
    ("gravity", 9.81, "9.81"),
    ("iterations", 7, "7"),
    ("compliance", 0.0, "0"),
    ("compliance", 0.0005, "0.0005"),
    ("compliance", 1.3e-05, "1.3e-05"),
    ("compliance", 0.000137, "0.000137"),
])
def test_the_value_shown_reads_back_as_the_value_used(name, value, text):
    spec = SPECS_BY_NAME[name]
    assert spec.format(value) == text
    assert float(text) == value


def test_derived_values_are_the_solvers_own():
    params = Params(timestep=0.2, substeps=4, compliance=0.001)
    assert substep_time(params) == 0.2 / 4
    assert alpha_tilde(params) == 0.001 / (0.05 * 0.05)
    assert {d.beside for d in DERIVED} <= set(SPECS_BY_NAME)
    assert {d.symbol for d in DERIVED} == {"h", "α~"}


def test_minus_zero_is_zero():
    """`--pressure -0` started the app with its slider reading -0.00."""
    params = Params(pressure=-0.0, gravity=-0.0, compliance=-0.0)
    assert all(math.copysign(1.0, getattr(params, name)) == 1.0 for name in ("pressure", "gravity", "compliance"))
