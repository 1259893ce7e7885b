"""The one table of tunable parameters, and the validated `Params` built from it.

Everything that shows or accepts a parameter (sliders, CLI flags, preset files,
validation) reads `PARAM_SPECS`; adding a parameter is one row here.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


SCALES = ("linear", "log")


@dataclass(frozen=True)
class ParamSpec:
    """One tunable. `step` is the slider's grid step on a linear scale; on a log
    scale (for ranges that span decades) it is the smallest value above the
    minimum that the slider stops at, and the slider moves in equal ratios
    from there to the maximum."""

    name: str
    default: float | int
    minimum: float | int
    maximum: float | int
    step: float | int
    help: str
    scale: str = "linear"

    def __post_init__(self) -> None:
        if self.scale not in SCALES:
            raise ValueError(f"{self.name}: scale must be one of {', '.join(SCALES)}, got {self.scale!r}")
        if self.scale == "log" and not 0 <= self.minimum < self.step < self.maximum:
            raise ValueError(f"{self.name}: a log scale needs 0 <= minimum < step < maximum")

    @property
    def kind(self) -> type:
        """`int` when the default is an int (iterations, substeps), else `float`."""
        return int if isinstance(self.default, int) else float

    @property
    def decimals(self) -> int:
        """Digits after the point needed to show a value on this parameter's grid."""
        if self.kind is int:
            return 0
        text = repr(float(self.step))
        return len(text.split(".")[1].rstrip("0")) if "e" not in text else 6

    def describe_range(self) -> str:
        return f"{self.format(self.minimum)} to {self.format(self.maximum)}"

    def format(self, value: float | int) -> str:
        """The value as the panel shows it: on the grid's digits (0.90, 20) or,
        on a log scale, in the fewest significant digits (0.0005, 1e-06); a
        value off the grid (typed) in full, so what is shown is what is used."""
        text = f"{value:g}" if self.scale == "log" else f"{value:.{self.decimals}f}"
        return text if float(text) == value else repr(value)

    def problem(self, value: Any) -> str | None:
        """What is wrong with `value` for this parameter ("must be ..."), or None."""
        # One wording for all a whole-number row refuses: text, out of range, or 2.5.
        whole = "a whole number " if self.kind is int else ""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"must be {whole or 'a number '}from {self.describe_range()}"
        # Compare before isfinite(): an int too large for a float would overflow.
        if not self.minimum <= value <= self.maximum or not math.isfinite(value) \
                or (self.kind is int and value != int(value)):
            return f"must be {whole}from {self.describe_range()}"
        return None

    def read(self, text: str) -> float | int:
        """A value typed as text (a flag, an inputs file), or ValueError saying
        what is allowed ("must be ..., got '1.5'")."""
        try:
            # Python's own digit groups ("1_0" is 10) are no number a person types.
            value: Any = float(text) if "_" not in text else text
        except ValueError:
            value = text
        problem = self.problem(value)
        if problem is not None:
            raise ValueError(f"{problem}, got {text!r}")
        return self.kind(value)

    def check(self, value: Any) -> float | int:
        """Return `value` as this parameter's type, or raise ValueError saying why not."""
        problem = self.problem(value)
        if problem is not None:
            raise ValueError(f"{self.name} {problem}, got {value!r}")
        return self.kind(value) + 0     # -0.0 is 0: shown as "-0.00" it looked like a value below the range


# Defaults are the original program's constants; ranges are wide enough to play
# with and still stable (see World.MAX_SPEED for the one safety net).
PARAM_SPECS: tuple[ParamSpec, ...] = (
    ParamSpec("damping", 0.99, 0.0, 1.0, 0.01, "Share of velocity kept each frame (1 = frictionless)"),
    ParamSpec("bounce", 1.25, 0.0, 2.0, 0.05, "Floor bounce: rebound speed / impact speed (>1 pops)"),
    ParamSpec("wall_bounce", 0.5, 0.0, 2.0, 0.05, "Side-wall bounce: rebound speed / impact speed"),
    ParamSpec("gravity", 20.0, -50.0, 100.0, 1.0, "Downward acceleration in cells per time unit squared"),
    ParamSpec("iterations", 5, 1, 50, 1, "Constraint passes per (sub)step: more is stiffer"),
    ParamSpec("timestep", 0.16, 0.01, 0.5, 0.01, "Integrator time step per frame"),
    ParamSpec("kick", 5.0, 0.0, 20.0, 0.5, "Arrow-key kick, in cells per frame"),
    ParamSpec("compliance", 0.0, 0.0, 0.1, 1e-6, "XPBD stick compliance: 0 is rigid, more is stretchier", "log"),
    ParamSpec("substeps", 1, 1, 20, 1, "Substeps per frame, each of timestep/substeps"),
    ParamSpec("classic_bounce", 1, 0, 1, 1, "1: bounce on every relaxation pass, as the original (compounds at high iterations); 0: once per contact"),
    ParamSpec("tear", 0.0, 0.0, 3.0, 0.05, "Stretch (fraction of rest length) that snaps a stick; 0 = never"),
    ParamSpec("collisions", 1, 0, 1, 1, "1: bodies collide with each other; 0: they pass through (obstacles stay solid)"),
    ParamSpec("radius", 0.5, 0.1, 3.0, 0.05, "Radius of a point in contacts with other bodies and obstacles, in cells"),
    ParamSpec("friction", 0.0, 0.0, 1.0, 0.05, "Friction at every contact: 0 slides freely, 1 grips"),
    ParamSpec("self_collision", 0, 0, 1, 1, "1: a body collides with itself too (a cloth folding onto itself)"),
    ParamSpec("pressure", 1.0, 0.0, 2.0, 0.05, "Air in a closed loop (the tyre): how hard it holds its area; 0 = none, 2 = hardest"),
    ParamSpec("shape", 0.0, 0.0, 1.0, 0.01, "Share of the way a closed body goes back to the shape it was built in, each frame; 0 = off"),
)

SPECS_BY_NAME: dict[str, ParamSpec] = {spec.name: spec for spec in PARAM_SPECS}


def unknown_name(name: str, choices: Any = SPECS_BY_NAME, kind: str = "parameter",
                 choose: str = "choose from") -> str:
    """The message for a name that is not one of `choices`: the nearest real
    one, if any is near, and every one allowed."""
    near = difflib.get_close_matches(name.replace("-", "_"), list(choices), n=1, cutoff=0.6)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    return f"unknown {kind} {name!r}{hint}; {choose} {', '.join(choices)}"


def _validate(self: Any) -> None:
    for spec in PARAM_SPECS:
        object.__setattr__(self, spec.name, spec.check(getattr(self, spec.name)))


def _replace(self: Any, **changes: Any) -> Any:
    """A copy with some fields changed, validated like a new `Params`."""
    return dataclasses.replace(self, **changes)


def _as_dict(self: Any) -> dict[str, float | int]:
    return {spec.name: getattr(self, spec.name) for spec in PARAM_SPECS}


Params = dataclasses.make_dataclass(
    "Params",
    [(spec.name, spec.kind, dataclasses.field(default=spec.default)) for spec in PARAM_SPECS],
    namespace={
        "__post_init__": _validate,
        "replace": _replace,
        "as_dict": _as_dict,
        "__doc__": "Every tunable of the simulation; defaults are the original's.",
    },
    frozen=True,
    kw_only=True,
)
Params.__module__ = __name__


# -- what the solver makes of the parameters ------------------------------------------


def substep_time(params: Any) -> float:
    """h: the time one substep integrates, as `World.step` computes it."""
    return params.timestep / params.substeps


def alpha_tilde(params: Any) -> float:
    """The time-scaled compliance the XPBD solve uses, compliance / h²."""
    h = substep_time(params)
    return params.compliance / (h * h)


@dataclass(frozen=True)
class Derived:
    """A value the solver derives from parameters, shown beside the row `beside`."""

    name: str
    symbol: str
    formula: str
    beside: str
    value: Callable[[Any], float]


DERIVED: tuple[Derived, ...] = (
    Derived("alpha_tilde", "α~", "compliance / h²", "compliance", alpha_tilde),
    Derived("h", "h", "timestep / substeps", "substeps", substep_time),
)
