"""Compare mode without Textual: world A and world B, two sessions of one
scene in one loop, fed the same inputs, and how far apart they have drifted.

Compare mode is nothing but a second session in the loop's list
(`Loop.sessions`, A first): the loop gives every input to both at the same
frame, so two equal parameter sets stay bit-identical and the divergence
shows what a change of constants alone does. The functions here change that
list in place; the inputs of `app/inputs.py` (compare on/off, copy, swap) call
them, so they are recorded and replayed like any other input.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from physics import World

from .session import Session

NAMES = ("A", "B")


@dataclass(frozen=True)
class Divergence:
    """Distance between corresponding points of two worlds, in cells."""
    mean: float
    max: float


def divergence(a: World, b: World) -> Divergence:
    """Mean and max distance between point i of `a` and point i of `b`.

    The scene is the same in both, so the points correspond one to one; a
    world with no points has diverged by nothing.
    """
    sqrt = math.sqrt
    distances = [sqrt((xa - xb) * (xa - xb) + (ya - yb) * (ya - yb))
                 for xa, ya, xb, yb in zip(a.xs, a.ys, b.xs, b.ys)]
    if not distances:
        return Divergence(0.0, 0.0)
    return Divergence(math.fsum(distances) / len(distances), max(distances))


def divergence_text(apart: Divergence, width: int) -> str:
    """The divergence line for `width` columns: in full where it fits, else
    without the arrow and the dot rather than cut before `max`: the figures
    keep their three decimals, so both layouts read alike."""
    full = f"divergence A↔B: mean {apart.mean:.3f} · max {apart.max:.3f} cells"
    if len(full) <= width:
        return full
    return f"divergence mean {apart.mean:.3f} max {apart.max:.3f} cells"


def twin(session: Session) -> Session:
    """A new session of the same scene, size and parameters, at the scene's start."""
    return Session(session.scene, session.overrides, session.world_size)


def enter(sessions: list[Session], b: Session | None = None) -> None:
    """Add world B: `b`, or by default a copy of A's parameters. A and B are in
    lockstep once both restart (entering compare mode restarts them)."""
    if len(sessions) == 1:
        sessions.append(b if b is not None else twin(sessions[0]))


def leave(sessions: list[Session], keep: int) -> None:
    """Back to one world: the one at index `keep` (the one being edited)."""
    if len(sessions) > 1:
        sessions[:] = [sessions[min(keep, len(sessions) - 1)]]


def copy(sessions: list[Session], source: int) -> None:
    """The other world takes the parameters of world `source` (0 is A, 1 is B)
    from its next frame on, as if the user had moved every slider to them."""
    if len(sessions) < 2:
        return
    origin, target = sessions[source], sessions[1 - source]
    target.reset_all()
    target.update(origin.overrides)


def swap(sessions: list[Session]) -> None:
    """A becomes B and B becomes A, worlds and parameters together."""
    sessions.reverse()
