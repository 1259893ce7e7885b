"""Everything a user does to a world, as records stamped with the frame they
apply to, and the text format that stores them (recordings, replays, tests).

The text format is one input a line, `FRAME INPUT ARGUMENTS`, in frame order;
blank lines and `#` comments (whole lines, or after an input) are ignored.
This example is a valid file as it stands:

    # verlet-tui inputs
    120 kick right          # kick left | right | up
    121 grab 12.5 8.0       # press at world (x, y): hold the nearest point
    122 drag 14 7.5         # pull the held point towards (x, y)
    123 release             # let go of it (it keeps its speed)
    124 pin 3.5 2.5         # pin or unpin the point nearest (x, y)
    130 param damping 0.95  # set a parameter (checked against physics.params)
    130 params gravity=5.0 tear=0.5   # several at once, all or none (a preset)
    131 choose gravity=5.0  # make these the user's only choices (undo, redo)
    131 reset damping       # back to the scene's value
    132 reset all           # every parameter back to the scene's values
    140 restart             # the scene from its start
    150 scene cloth         # switch scene (the user's parameters follow)
    160 pause               # time stands still (drags then place the point)
    160 step                # one frame while paused
    170 resume
    200 compare on          # compare mode: world B joins, a copy of A's parameters
    200 restart             # (entering compare mode restarts both: lockstep)
    210 B param damping 0.9 # A or B first: the input came from that world's panel
    211 B grab 12.5 8.0     # or canvas: a parameter changes that world only; a
                            # grab or pin picks the point nearest in that world
                            # and holds or pins the same point in both
    220 copy A              # the other world takes A's (or B's) parameters
    230 swap                # A and B change places, worlds and parameters
    240 compare off B       # back to one world, keeping B (or A)

Frames count from 1: `F kick right` is applied at the start of frame F,
before frame F is stepped, exactly the original's input → update → render
order. Coordinates are world units (a cell is one unit, its centre at +0.5).

To add a kind of input: write a frozen dataclass here deriving from `Input`
with its `word`, `apply(session, paused)` (or `LoopInput` if it changes the
loop rather than a world: see `app/loop.py`), `arguments()` for the writer and
a `parse(words)` classmethod that raises `ValueError` saying what is allowed;
add it to `KINDS`; then have the app push it with `Loop.push`. It is recorded,
replayed and fed to every session of a comparison with no other change.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

from physics import SCENES, SPECS_BY_NAME, unknown_name

from . import compare

if TYPE_CHECKING:
    from .session import Session


class InputError(ValueError):
    """A bad line in an inputs file: the message names the line and what is allowed."""


class Input:
    """One thing the user did. Subclasses are frozen dataclasses."""

    word: ClassVar[str]
    usage: ClassVar[str]
    # Physical inputs are the user's hand (kicks, drags, pins, restarts,
    # scenes, pause): what `--inputs-only` replays under other constants.
    physical: ClassVar[bool] = True
    # Whether the input can come from one world of a comparison (`B param ...`).
    targetable: ClassVar[bool] = False

    def apply(self, session: Session, paused: bool) -> None:
        raise NotImplementedError

    def apply_all(self, sessions: list[Session], paused: bool) -> None:
        """What the loop calls: every session gets the input (compare mode
        keeps A and B in lockstep so)."""
        for session in sessions:
            self.apply(session, paused)

    def apply_from(self, world: int, sessions: list[Session], paused: bool) -> None:
        """The input came from world `world`'s panel: only that world changes."""
        if world < len(sessions):
            self.apply(sessions[world], paused)

    def arguments(self) -> list[str]:
        return []

    @classmethod
    def parse(cls, words: list[str]) -> Input:
        _expect(words, 0, cls.usage)
        return cls()

    def text(self) -> str:
        return " ".join([self.word, *self.arguments()])


class LoopInput(Input):
    """An input that changes how the loop runs (pause, step), not a world."""

    def apply(self, session: Session, paused: bool) -> None:
        pass


def _expect(words: list[str], count: int, usage: str) -> None:
    if len(words) != count:
        raise ValueError(f"expected {usage}")


def _coordinates(words: list[str], usage: str) -> tuple[float, float]:
    _expect(words, 2, usage)
    try:
        x, y = float(words[0]), float(words[1])
    except ValueError:
        raise ValueError(f"expected {usage} with X and Y numbers, got {' '.join(words)!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"X and Y must be finite numbers, got {' '.join(words)!r}")
    return x, y


def _number(value: float) -> str:
    return repr(float(value))


DIRECTIONS = ("left", "right", "up")


@dataclass(frozen=True)
class Kick(Input):
    direction: str
    word: ClassVar[str] = "kick"
    usage: ClassVar[str] = "kick left|right|up"

    def apply(self, session: Session, paused: bool) -> None:
        session.kick(self.direction)

    def arguments(self) -> list[str]:
        return [self.direction]

    @classmethod
    def parse(cls, words: list[str]) -> Kick:
        _expect(words, 1, cls.usage)
        if words[0] not in DIRECTIONS:
            raise ValueError(f"unknown direction {words[0]!r}; expected {cls.usage}")
        return cls(words[0])


@dataclass(frozen=True)
class _AtPoint(Input):
    """An input at a world position (x, y)."""
    x: float
    y: float

    def arguments(self) -> list[str]:
        return [_number(self.x), _number(self.y)]

    @classmethod
    def parse(cls, words: list[str]) -> _AtPoint:
        return cls(*_coordinates(words, cls.usage))


class _PointInput(_AtPoint):
    """Grab and pin: the point nearest (x, y) in the world the click came
    from, and the same point in every world, so A and B stay in lockstep."""

    targetable: ClassVar[bool] = True

    def apply(self, session: Session, paused: bool) -> None:
        self.apply_all([session], paused)

    def apply_all(self, sessions: list[Session], paused: bool) -> None:
        self.apply_from(0, sessions, paused)

    def apply_from(self, world: int, sessions: list[Session], paused: bool) -> None:
        point = sessions[min(world, len(sessions) - 1)].nearest(self.x, self.y)
        if point is not None:
            for session in sessions:
                self.apply_point(session, point)

    def apply_point(self, session: Session, point: int) -> None:
        raise NotImplementedError


@dataclass(frozen=True)
class Grab(_PointInput):
    word: ClassVar[str] = "grab"
    usage: ClassVar[str] = "grab X Y"

    def apply_point(self, session: Session, point: int) -> None:
        session.hold(point, self.x, self.y)


@dataclass(frozen=True)
class Drag(_AtPoint):
    word: ClassVar[str] = "drag"
    usage: ClassVar[str] = "drag X Y"

    def apply(self, session: Session, paused: bool) -> None:
        session.drag(self.x, self.y, place=paused)


@dataclass(frozen=True)
class Release(Input):
    word: ClassVar[str] = "release"
    usage: ClassVar[str] = "release"

    def apply(self, session: Session, paused: bool) -> None:
        session.release()


@dataclass(frozen=True)
class Pin(_PointInput):
    word: ClassVar[str] = "pin"
    usage: ClassVar[str] = "pin X Y"

    def apply_point(self, session: Session, point: int) -> None:
        session.flip_pin(point)


@dataclass(frozen=True)
class SetParam(Input):
    physical: ClassVar[bool] = False
    targetable: ClassVar[bool] = True
    name: str
    value: float | int
    word: ClassVar[str] = "param"
    usage: ClassVar[str] = "param NAME VALUE"

    def apply(self, session: Session, paused: bool) -> None:
        session.set_param(self.name, self.value)

    def arguments(self) -> list[str]:
        return [self.name, repr(self.value)]

    @classmethod
    def parse(cls, words: list[str]) -> SetParam:
        _expect(words, 2, cls.usage)
        name, text = words
        spec = SPECS_BY_NAME.get(name)
        if spec is None:
            raise ValueError(unknown_name(name))
        try:
            return cls(name, spec.read(text))
        except ValueError as error:
            raise ValueError(f"{name} {error}") from None


@dataclass(frozen=True)
class ResetParam(Input):
    physical: ClassVar[bool] = False
    targetable: ClassVar[bool] = True
    name: str
    word: ClassVar[str] = "reset"
    usage: ClassVar[str] = "reset NAME|all"

    def apply(self, session: Session, paused: bool) -> None:
        session.reset_param(self.name)

    def arguments(self) -> list[str]:
        return [self.name]

    @classmethod
    def parse(cls, words: list[str]) -> ResetParam | ResetAll:
        _expect(words, 1, cls.usage)
        if words[0] == "all":
            return ResetAll()
        if words[0] not in SPECS_BY_NAME:
            raise ValueError(unknown_name(words[0], choose="choose all or one of"))
        return cls(words[0])


@dataclass(frozen=True)
class ResetAll(Input):
    physical: ClassVar[bool] = False
    targetable: ClassVar[bool] = True
    word: ClassVar[str] = "reset"
    usage: ClassVar[str] = "reset all"

    def apply(self, session: Session, paused: bool) -> None:
        session.reset_all()

    def arguments(self) -> list[str]:
        return ["all"]


@dataclass(frozen=True)
class _Choices(Input):
    """Several parameters at once, as NAME=VALUE words."""
    physical: ClassVar[bool] = False
    targetable: ClassVar[bool] = True
    choices: tuple[tuple[str, float | int], ...]

    def arguments(self) -> list[str]:
        return [f"{name}={value!r}" for name, value in self.choices]

    @classmethod
    def parse(cls, words: list[str]) -> _Choices:
        choices = []
        for word in words:
            name, equals, text = word.partition("=")
            spec = SPECS_BY_NAME.get(name)
            if not equals:
                raise ValueError(f"expected {cls.usage} with NAME one of {', '.join(SPECS_BY_NAME)}, got {word!r}")
            if spec is None:
                raise ValueError(unknown_name(name))
            try:
                choices.append((name, spec.read(text)))
            except ValueError as error:
                raise ValueError(f"{name} {error}") from None
        return cls(tuple(choices))


@dataclass(frozen=True)
class SetParams(_Choices):
    """Set these parameters together, all or none (a preset): one undo step."""
    word: ClassVar[str] = "params"
    usage: ClassVar[str] = "params NAME=VALUE ..."

    def apply(self, session: Session, paused: bool) -> None:
        session.update(dict(self.choices))


@dataclass(frozen=True)
class Choose(_Choices):
    """Make these the user's whole set of choices, every other parameter the
    scene's (undo and redo)."""
    word: ClassVar[str] = "choose"
    usage: ClassVar[str] = "choose NAME=VALUE ..."

    def apply(self, session: Session, paused: bool) -> None:
        session.choose(dict(self.choices))


@dataclass(frozen=True)
class Restart(Input):
    word: ClassVar[str] = "restart"
    usage: ClassVar[str] = "restart"

    def apply(self, session: Session, paused: bool) -> None:
        session.restart()


@dataclass(frozen=True)
class SwitchScene(Input):
    name: str
    word: ClassVar[str] = "scene"
    usage: ClassVar[str] = f"scene {'|'.join(SCENES)}"

    def apply(self, session: Session, paused: bool) -> None:
        session.switch_scene(self.name)

    def arguments(self) -> list[str]:
        return [self.name]

    @classmethod
    def parse(cls, words: list[str]) -> SwitchScene:
        _expect(words, 1, cls.usage)
        if words[0] not in SCENES:
            raise ValueError(f"unknown scene {words[0]!r}; choose from {', '.join(SCENES)}")
        return cls(words[0])


# The key that switches to each scene: digits 1-9, then 0 for the tenth, as on
# a keyboard's number row. Scenes past the tenth have no key.
SCENE_KEYS: dict[str, str] = {str(number % 10): name
                              for number, name in enumerate(SCENES, start=1) if number <= 10}
SCENE_KEYS_TEXT = f"1-{min(len(SCENES), 9)}" + (" 0" if len(SCENES) >= 10 else "")


@dataclass(frozen=True)
class Pause(LoopInput):
    """Stop (True) or resume (False) time; the loop keeps applying inputs."""
    paused: bool = True
    word: ClassVar[str] = "pause"
    usage: ClassVar[str] = "pause"

    def text(self) -> str:
        return "pause" if self.paused else "resume"


@dataclass(frozen=True)
class Step(LoopInput):
    """One frame while paused (ignored while running: time already flows)."""
    word: ClassVar[str] = "step"
    usage: ClassVar[str] = "step"


def _resume(words: list[str]) -> Pause:
    _expect(words, 0, "resume")
    return Pause(False)


# -- compare mode (see app/compare.py) --------------------------------------------------


def _world(word: str, usage: str) -> int:
    if word not in compare.NAMES:
        raise ValueError(f"expected {usage}, got {word!r}")
    return compare.NAMES.index(word)


@dataclass(frozen=True)
class CompareOn(Input):
    """World B joins, with A's parameters; the app restarts both with it."""
    physical: ClassVar[bool] = False
    word: ClassVar[str] = "compare"
    usage: ClassVar[str] = "compare on|off A|off B"

    def apply_all(self, sessions: list[Session], paused: bool) -> None:
        compare.enter(sessions)

    def arguments(self) -> list[str]:
        return ["on"]

    @classmethod
    def parse(cls, words: list[str]) -> CompareOn | CompareOff:
        if words == ["on"]:
            return cls()
        if len(words) == 2 and words[0] == "off":
            return CompareOff(_world(words[1], cls.usage))
        raise ValueError(f"expected {cls.usage}")


@dataclass(frozen=True)
class CompareOff(Input):
    """Back to one world: `keep` (0 for A, 1 for B)."""
    keep: int
    physical: ClassVar[bool] = False
    word: ClassVar[str] = "compare"
    usage: ClassVar[str] = CompareOn.usage

    def apply_all(self, sessions: list[Session], paused: bool) -> None:
        compare.leave(sessions, self.keep)

    def arguments(self) -> list[str]:
        return ["off", compare.NAMES[self.keep]]


@dataclass(frozen=True)
class CopyParams(Input):
    """The other world takes world `source`'s parameters."""
    source: int
    physical: ClassVar[bool] = False
    word: ClassVar[str] = "copy"
    usage: ClassVar[str] = "copy A|B"

    def apply_all(self, sessions: list[Session], paused: bool) -> None:
        compare.copy(sessions, self.source)

    def arguments(self) -> list[str]:
        return [compare.NAMES[self.source]]

    @classmethod
    def parse(cls, words: list[str]) -> CopyParams:
        _expect(words, 1, cls.usage)
        return cls(_world(words[0], cls.usage))


@dataclass(frozen=True)
class Swap(Input):
    physical: ClassVar[bool] = False
    word: ClassVar[str] = "swap"
    usage: ClassVar[str] = "swap"

    def apply_all(self, sessions: list[Session], paused: bool) -> None:
        compare.swap(sessions)


@dataclass(frozen=True)
class FromWorld(Input):
    """An input from one world's panel or canvas in compare mode (see the
    format above); `world` 0 is A, 1 is B."""
    world: int
    input: Input
    word: ClassVar[str] = "A|B"
    usage: ClassVar[str] = "A|B INPUT: a param, reset, grab or pin from one world"

    @property
    def physical(self) -> bool:  # type: ignore[override]
        return self.input.physical

    def apply_all(self, sessions: list[Session], paused: bool) -> None:
        self.input.apply_from(self.world, sessions, paused)

    def text(self) -> str:
        return f"{compare.NAMES[self.world]} {self.input.text()}"


def _from_world(world: int):
    def parse(words: list[str]) -> FromWorld:
        if not words or words[0] not in KINDS:
            raise ValueError(f"expected {FromWorld.usage}")
        inner = KINDS[words[0]](words[1:])
        if not inner.targetable:
            raise ValueError(f"{words[0]!r} reaches both worlds and cannot come from one; expected {FromWorld.usage}")
        return FromWorld(world, inner)

    return parse


# The reader's table: first word of a line -> how to parse the rest.
KINDS = {kind.word: kind.parse for kind in (Kick, Grab, Drag, Release, Pin, SetParam, SetParams, Choose,
                                             ResetParam, Restart, SwitchScene, Pause, Step,
                                             CompareOn, CopyParams, Swap)}
KINDS["resume"] = _resume
KINDS.update({name: _from_world(index) for index, name in enumerate(compare.NAMES)})
ALLOWED = ", ".join([*(kind.usage for kind in (Kick, Grab, Drag, Release, Pin, SetParam, SetParams, Choose,
                                                ResetParam, Restart, SwitchScene, Pause)), "resume", Step.usage,
                   *(kind.usage for kind in (CompareOn, CopyParams, Swap, FromWorld))])


@dataclass(frozen=True)
class Stamped:
    """An input and the frame (from 1) at whose start it is applied."""
    frame: int
    input: Input

    def text(self) -> str:
        return f"{self.frame} {self.input.text()}"


def parse_line(line: str) -> Stamped | None:
    """One line of the format; None for a blank or comment line. ValueError says why not."""
    words = line.split("#", 1)[0].split()
    if not words:
        return None
    frame_text, *rest = words
    try:
        frame = int(frame_text)
    except ValueError:
        frame = 0
    if frame < 1:
        raise ValueError(f"bad frame number {frame_text!r}: must be a whole number of at least 1")
    if not rest:
        raise ValueError(f"frame {frame} has no input; allowed: {ALLOWED}")
    parse = KINDS.get(rest[0])
    if parse is None:
        raise ValueError(f"unknown input {rest[0]!r}; allowed: {ALLOWED}")
    return Stamped(frame, parse(rest[1:]))


def read(text: str, source: str = "inputs") -> list[Stamped]:
    """Every input of a text, in order; InputError names the first bad line."""
    inputs: list[Stamped] = []
    for number, line in enumerate(text.splitlines(), start=1):
        try:
            stamped = parse_line(line)
            if stamped is not None and inputs and stamped.frame < inputs[-1].frame:
                raise ValueError(f"frame {stamped.frame} comes after frame {inputs[-1].frame}: "
                                 "lines must be in frame order")
        except ValueError as error:
            raise InputError(f"{source} line {number}: {error}") from None
        if stamped is not None:
            inputs.append(stamped)
    return inputs


def read_file(path: Path) -> list[Stamped]:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise InputError(f"cannot read {path}: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise InputError(f"{path} is not a UTF-8 text file") from None
    return read(text, str(path))


def write(inputs: Iterable[Stamped]) -> str:
    """The text format of `inputs`; `read` gives them back."""
    return "".join(stamped.text() + "\n" for stamped in inputs)


def write_file(path: Path, inputs: Iterable[Stamped]) -> None:
    path.write_text("# verlet-tui inputs: FRAME INPUT ARGUMENTS, see app/inputs.py\n" + write(inputs),
                    encoding="utf-8")
