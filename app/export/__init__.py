"""Tuned constants handed off as code: one standalone program a language.

`export(scene, params, fmt)` builds the scene's world with the parameters,
reads from it everything a program needs (points, pins, sticks with their rest
lengths, the constants) and fills that language's template. The programs step
exactly as `World.step` does, operation for operation, so `--print N` gives
the same doubles bit for bit.

What the templates cannot express is refused, not approximated: a parameter
away from its neutral default that is not in `SUPPORTED_PARAMS`, or any world
state the exporter does not know (a feature added to `World` later, such as
obstacles), names itself in an `ExportError`. The programs have no contacts:
that is exact for a world of one body that stays one, or with `collisions`
0. With collisions on, a scene of several bodies is refused, and so is
tearing (`tear` above 0): the pieces it splits off would collide in `World`
but not in the programs. An area constraint (the wheel's air) is refused
unless `pressure` is 0.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType

from physics import PARAM_SPECS, SCENES, Params, ParamSpec, World
from physics.constraints import STICK

from . import csharp, javascript, python


class ExportError(ValueError):
    """A scene or parameter the exporter cannot express; the message names it."""


FORMATS: dict[str, ModuleType] = {"python": python, "javascript": javascript, "csharp": csharp}

# The parameters every template implements, as World.step uses them.
SUPPORTED_PARAMS = frozenset({
    "damping", "bounce", "wall_bounce", "gravity", "iterations", "timestep", "kick",
    "compliance", "substeps", "classic_bounce", "tear",
})
# Parameters the programs honour by lacking the feature: contacts, areas
# (see _world_refusals, which refuses a world that would need it).
FEATURE_FREE_PARAMS = frozenset({"collisions", "pressure"})

# Every attribute a freshly built World has that the templates express (or that
# holds nothing before the first step). Anything else a scene fills in is a
# feature the programs would silently leave out.
_KNOWN_WORLD_STATE = frozenset({
    "width", "height", "params", "right", "floor", "ceiling",
    "xs", "ys", "old_xs", "old_ys", "inv_mass", "stick_a", "stick_b", "rest",
    "broken", "frame", "_solver_sticks", "_held", "_held_mass", "_target", "_velocity_substeps",
    "phase_seconds",  # how long the last step took: a measurement, not state
    "moved_xs", "moved_ys",  # where the last integration took the points (the templates' moved_xs)
    "home_xs", "home_ys",  # where the points were added: read only by `shape`, a parameter export refuses
    # Caches of what the sticks make: the one-sided ones and the bodies; and
    # of what a frame reads from the parameters.
    "_one_sided", "_bodies", "_body_count", "_plan",
})


# What the world's state that no template carries is, in the user's words,
# and how to export without it, when a parameter can turn it off.
_WORLD_FEATURES = {
    "stick_kind": ("ropes or struts (sticks that resist one way only)", ""),
    "areas": ("an area held by pressure", "set pressure to 0 to export"),
    "circles": ("circle obstacles", ""),
    "segments": ("segment obstacles", ""),
}


@dataclass(frozen=True)
class Constant:
    name: str           # the parameter's name: wall_bounce
    value: float | int
    help: str


@dataclass(frozen=True)
class Blueprint:
    """Everything a template needs, read from a freshly built world."""
    scene: str
    description: str
    width: int
    height: int
    constants: tuple[Constant, ...]
    params: Params
    max_speed: float
    ceiling_heights: int
    points: tuple[tuple[float, float], ...]
    pinned: tuple[int, ...]
    sticks: tuple[tuple[int, int, float], ...]
    substep_damping: float  # damping ** (1 / substeps), as World computes it with C's pow
    resting_speed: float    # World.resting_speed: a contact slower than this does not bounce

    def fields(self, literal: Callable[[float], str]) -> dict[str, object]:
        """The template fields every language fills the same way, numbers
        written with the language's `literal`."""
        return {
            "scene": self.scene, "description": self.description,
            "width": self.width, "height": self.height,
            "max_speed": literal(self.max_speed), "ceiling_heights": self.ceiling_heights,
            "damping": literal(self.params.damping), "substeps": self.params.substeps,
            "substep_damping": literal(self.substep_damping),
            "resting_speed": literal(self.resting_speed),
        }


def export(scene: str, params: Params, fmt: str, world_size: tuple[int, int] = (40, 20)) -> str:
    """The program text, or ExportError naming what cannot be expressed."""
    if fmt not in FORMATS:
        raise ExportError(f"unknown format {fmt!r}; choose from {', '.join(FORMATS)}")
    return FORMATS[fmt].render(blueprint(scene, params, world_size))


def refusal(scene: str, params: Params, world_size: tuple[int, int] = (40, 20)) -> str | None:
    """Why the scene with these parameters cannot be exported as a program, or None."""
    try:
        blueprint(scene, params, world_size)
    except ExportError as error:
        return str(error)
    return None


def blueprint(scene: str, params: Params, world_size: tuple[int, int] = (40, 20)) -> Blueprint:
    if scene not in SCENES:
        raise ExportError(f"unknown scene {scene!r}; choose from {', '.join(SCENES)}")
    world = SCENES[scene](params, *world_size)
    # Every reason at once: a user fixing one at a time would meet the next only after.
    refusals = _param_refusals(params) + _world_refusals(world, scene)
    if refusals:
        raise ExportError("; and ".join(refusals))
    n = params.substeps
    return Blueprint(
        scene=scene,
        description=SCENES[scene].description,
        width=world.width,
        height=world.height,
        constants=tuple(Constant(spec.name, getattr(params, spec.name), spec.help)
                        for spec in PARAM_SPECS if spec.name in SUPPORTED_PARAMS),
        params=params,
        max_speed=World.MAX_SPEED,
        ceiling_heights=World.CEILING_HEIGHTS,
        points=tuple(zip(world.xs, world.ys)),
        pinned=tuple(i for i, w in enumerate(world.inv_mass) if w == 0.0),
        sticks=tuple(zip(world.stick_a, world.stick_b, world.rest)),
        substep_damping=params.damping if n == 1 else params.damping ** (1.0 / n),
        resting_speed=world.resting_speed,
    )


def unsupported_params(params: Params) -> list[ParamSpec]:
    """Parameters away from their neutral default that no template expresses."""
    return [spec for spec in PARAM_SPECS
            if spec.name not in SUPPORTED_PARAMS | FEATURE_FREE_PARAMS
            and getattr(params, spec.name) != spec.default]


def _param_refusals(params: Params) -> list[str]:
    refused = unsupported_params(params)
    if not refused:
        return []
    named = ", ".join(f"{spec.name} = {getattr(params, spec.name)!r} (neutral: {spec.default!r})"
                      for spec in refused)
    them = "it to its neutral value" if len(refused) == 1 else "them to their neutral values"
    return [f"export cannot express {named} yet; set {them} to export"]


def _world_refusals(world: World, scene: str) -> list[str]:
    refusals = []
    state = dict(vars(world))
    # Two-way sticks are what the templates draw; ropes and struts are not.
    state["stick_kind"] = [kind for kind in world.stick_kind if kind != STICK]
    if world.params.pressure == 0.0:
        state.pop("areas")      # held at no area: no constraint at all
    unknown = sorted(name for name, value in state.items()
                     if name not in _KNOWN_WORLD_STATE and value)
    if unknown:
        described = [_WORLD_FEATURES.get(name, (name, "")) for name in unknown]
        refusals.append(f"scene {scene!r} has {' and '.join(what for what, _ in described)}, "
                        "which export cannot express yet" + "".join(f"; {way}" for _, way in described if way))
    if world.params.collisions == 1:
        if world.body_count > 1:
            refusals.append(f"scene {scene!r} has bodies that collide, which export cannot express yet; "
                            "set collisions to 0 to export")
        elif world.params.tear > 0.0:
            refusals.append(f"scene {scene!r} tears (tear = {world.params.tear!r}) with collisions = 1: "
                            "the pieces torn off would collide, which export cannot express yet; "
                            "set collisions or tear to 0 to export")
    if world.held is not None:
        refusals.append("export cannot express a held point")
    if world.old_xs != world.xs or world.old_ys != world.ys:
        refusals.append(f"scene {scene!r} starts its points moving, which export cannot express yet")
    return refusals
