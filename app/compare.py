"""Compare mode without Textual: two sessions, A and B, of one scene, fed the
same inputs, and how far apart their worlds have drifted.

The pair holds nothing but the two sessions; whatever drives them (the loop,
the app, tests) gives both the same inputs at the same frame, so two equal
parameter sets stay bit-identical and the divergence shows what a change of
constants alone does.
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


class Pair:
    """World A and world B: the same scene and size, each its own parameters."""

    def __init__(self, a: Session) -> None:
        self.a = a
        self.b = Session(a.scene, a.overrides, a.world_size)

    @property
    def sessions(self) -> tuple[Session, Session]:
        return self.a, self.b

    def session(self, name: str) -> Session:
        """"A" or "B"."""
        return self.sessions[NAMES.index(name)]

    def copy(self, source: str) -> None:
        """The other world takes `source`'s parameters ("A" or "B"), from its next
        frame on, as if the user had set every slider by hand."""
        origin = self.session(source)
        target = self.session(NAMES[1 - NAMES.index(source)])
        target.reset_all()
        target.update(origin.overrides)

    def swap(self) -> None:
        """A becomes B and B becomes A, worlds and parameters together."""
        self.a, self.b = self.b, self.a

    def restart(self) -> None:
        for session in self.sessions:
            session.restart()

    def lockstep(self) -> None:
        """B a copy of A's parameters and both restarted: entering compare mode."""
        self.copy("A")
        self.restart()

    def divergence(self) -> Divergence:
        return divergence(self.a.world, self.b.world)
