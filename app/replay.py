"""Inputs recorded and replayed: what an inputs file holds besides the user's
own inputs, so that a replay reproduces the session, and the filter that
keeps only the hand.

A recording starts, at frame 1, with the inputs that bring any session to
the one recorded from: every parameter reset, the scene, the parameters the
launch set (and compare mode with world B's, when it started in it). So a
replay gives back the session bit for bit whatever its own command line
says; `physical_only` drops those along with every later parameter change,
and replays the same hand under the constants the command line gives.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from .inputs import (CompareOff, CompareOn, FromWorld, Input, InputError, ResetAll, SetParam, Stamped, SwitchScene,
                     read_file, write_file)
from .session import Session


def starting_inputs(sessions: list[Session]) -> list[Stamped]:
    """Frame-1 inputs that turn any session into `sessions` as launched (A, or A and B)."""
    a = sessions[0]
    items: list[Input] = [ResetAll(), SwitchScene(a.scene)]
    items += [SetParam(name, value) for name, value in a.overrides.items()]
    if len(sessions) > 1:
        b = sessions[1]
        items.append(CompareOn())
        items += [FromWorld(1, SetParam(name, value)) for name, value in b.overrides.items()
                  if a.overrides.get(name) != value]
        items += [FromWorld(1, SetParam(name, getattr(b.defaults, name)))
                  for name in a.overrides if name not in b.overrides]
    return [Stamped(1, item) for item in items]


def physical_only(inputs: Iterable[Stamped]) -> list[Stamped]:
    """The user's hand alone: kicks, drags, pins, restarts, scenes, pauses."""
    return [stamped for stamped in inputs if stamped.input.physical]


def load(path: Path, inputs_only: bool, comparing: bool = False) -> list[Stamped]:
    """An inputs file, all of it or its physical inputs alone (InputError names
    a bad line). `comparing`: the launch starts in compare mode."""
    inputs = read_file(path)
    replayed = physical_only(inputs) if inputs_only else inputs
    _check_worlds(replayed, comparing, path)
    return replayed


def _check_worlds(inputs: Iterable[Stamped], comparing: bool, path: Path) -> None:
    """An input for world B where there is only world A would reach nothing:
    refused, rather than silently dropped."""
    for stamped in inputs:
        item = stamped.input
        if isinstance(item, CompareOn):
            comparing = True
        elif isinstance(item, CompareOff):
            comparing = False
        elif isinstance(item, FromWorld) and item.world == 1 and not comparing:
            raise InputError(f"{path}: {stamped.text()!r} is for world B, but at frame {stamped.frame} there "
                             "is only world A; put a 'compare on' line before it, or launch with --compare")


def save(path: Path, inputs: Iterable[Stamped]) -> None:
    """Write a recording (OSError if the file cannot be written)."""
    write_file(path, inputs)

