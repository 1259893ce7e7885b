"""Preset files: a scene and any subset of parameters, in TOML.

    scene = "cloth"
    style = "strain"
    gravity = 12.0
    iterations = 20

Read with the standard library's tomllib and checked against the parameter
table; written by `dump` (a flat file of numbers needs no TOML library).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from physics import PARAM_SPECS, SCENES, SPECS_BY_NAME, ParamSpec, Params, unknown_name

from .render import STYLES


class PresetError(ValueError):
    """A preset that cannot be used; the message names the file and the problem."""


@dataclass(frozen=True)
class Preset:
    scene: str | None = None
    params: dict[str, float | int] = field(default_factory=dict)
    style: str | None = None

    def resolved(self) -> Params:
        """Every parameter as the preset gives it: the scene's (or the
        defaults), then the preset's own values."""
        scene = SCENES[self.scene].params() if self.scene else Params()
        return scene.replace(**self.params)


ALLOWED_KEYS = ("scene", "style", *SPECS_BY_NAME)


def parse(text: str, source: str = "<preset>") -> Preset:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise PresetError(f"{source}: TOML syntax error: {_with_line(str(error), text)}") from None
    return from_mapping(data, source)


def _with_line(message: str, text: str) -> str:
    """tomllib says "(at end of document)" for an error on the last line: name it."""
    last = max(len(text.splitlines()), 1)
    return message.replace("(at end of document)", f"(at line {last}, the last line)")


def from_mapping(data: dict[str, Any], source: str) -> Preset:
    scene = data.get("scene")
    if scene is not None and scene not in SCENES:
        raise PresetError(f"{source}: unknown scene {scene!r}; choose from {', '.join(SCENES)}")
    style = data.get("style")
    if style is not None and style not in STYLES:
        raise PresetError(f"{source}: unknown style {style!r}; choose from {', '.join(STYLES)}")
    params: dict[str, float | int] = {}
    for key, value in data.items():
        if key in ("scene", "style"):
            continue
        if isinstance(value, dict):
            raise PresetError(f"{source}: [{key}] is a table; a preset has none, only lines such as "
                              f"'damping = 0.98' (and scene, style) at the top level")
        spec = SPECS_BY_NAME.get(key)
        if spec is None:
            raise PresetError(f"{source}: {_unknown_key(key)}")
        problem = spec.problem(value)
        if problem is not None:
            raise PresetError(f"{source}: {key} {problem}, got {_as_toml(value, spec)}")
        params[key] = spec.kind(value)
    return Preset(scene, params, style)


def _as_toml(value: object, spec: ParamSpec) -> str:
    """A value as the preset spells it: true, not Python's True; for a switch
    (collisions), the number meant."""
    if not isinstance(value, bool):
        return repr(value)
    switch = spec.kind is int and (spec.minimum, spec.maximum) == (0, 1)
    return str(value).lower() + (f" (write {int(value)})" if switch else "")


def _unknown_key(key: str) -> str:
    return unknown_name(key, ALLOWED_KEYS, kind="key", choose="allowed keys:")


def load(path: str | Path) -> Preset:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise PresetError(f"{path}: no such preset file") from None
    except IsADirectoryError:
        raise PresetError(f"{path}: is a folder, not a preset file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise PresetError(f"{path}: cannot read preset: {error}") from None
    return parse(text, str(path))


def dump(params: Params, scene: str, style: str | None = None) -> str:
    """Every parameter, with repr() floats so that loading gives the same values.

    Only the values that differ from the scene's own are the user's (plain
    keys: they follow the user into other scenes); the others are written as
    comments, to read or to uncomment.
    """
    defaults = SCENES[scene].params()
    lines = ["# verlet-tui preset", f'scene = "{scene}"']
    if style is not None:
        lines.append(f'style = "{style}"')
    mine = [spec for spec in PARAM_SPECS if getattr(params, spec.name) != getattr(defaults, spec.name)]
    theirs = [spec for spec in PARAM_SPECS if spec not in mine]
    if mine:
        lines.append("# Your own values: they follow you into other scenes.")
        lines += [f"{spec.name} = {getattr(params, spec.name)!r}  # {spec.help}" for spec in mine]
    if theirs:
        lines.append(f"# The {scene} scene's own values; uncomment one to make it yours.")
        lines += [f"# {spec.name} = {getattr(params, spec.name)!r}  # {spec.help}" for spec in theirs]
    return "\n".join(lines) + "\n"


def save(path: str | Path, params: Params, scene: str, style: str | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dump(params, scene, style), encoding="utf-8")
    return path
