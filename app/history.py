"""Undo and redo of parameter changes, without Textual.

An entry is the user's parameter choices (each session's overrides) before
and after one change, one set of choices a world: one world, or A and B in
compare mode. Undo hands back the entry whose `before` to restore, redo the
one whose `after` to apply; the app applies them to the worlds the entry
changed, as ordinary parameter changes. An entry of one world undone while
comparing is world A's (the world that was there before B).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from physics.params import PARAM_SPECS

CAPACITY = 200  # entries kept; the oldest are forgotten first

Choices = Mapping[str, float | int]


@dataclass(frozen=True)
class Change:
    before: tuple[Choices, ...]  # a world's choices each, A first
    after: tuple[Choices, ...]
    what: str = ""  # how the user made it, for messages: "param gravity 3.0", "B reset all", "swap"
    merge_key: object = field(default=None, compare=False)
    # A and B changed places, worlds and parameters: undone and redone by
    # swapping them again, so the worlds go back too.
    swap: bool = False

    def worlds(self) -> list[int]:
        """The worlds whose choices the change changed (none: it changed nothing)."""
        return [index for index, (before, after) in enumerate(zip(self.before, self.after))
                if dict(before) != dict(after)]

    def recap(self, undo: bool, defaults: Sequence[Mapping[str, float | int]]) -> str:
        """What undoing (or redoing) the change does, for its message: each
        parameter it sets, "iterations 1 → 10", from what it is to what it
        becomes (`defaults`: each world's value of a parameter it does not
        choose), led by the world's letter when there are two; more than
        three, how the user made it and how many ("B reset all: 7
        parameters"). Not the input's own text: "param iterations 1" read
        as the value undone as well as the one put back."""
        if self.swap:
            return self.what
        now, then = (self.after, self.before) if undo else (self.before, self.after)
        letters = len(self.before) > 1
        parts = []
        for world in self.worlds():
            was, becomes, default = now[world], then[world], defaults[world]
            for spec in PARAM_SPECS:
                old = was.get(spec.name, default[spec.name])
                new = becomes.get(spec.name, default[spec.name])
                if old != new:
                    parts.append(f"{'AB'[world] + ' ' if letters else ''}{spec.name.replace('_', ' ')} "
                                 f"{spec.format(old)} → {spec.format(new)}")
        if len(parts) > 3:
            return f"{self.what}: {len(parts)} parameters"
        return ", ".join(parts) or self.what


class History:
    """A bounded list of changes and a cursor into it: the changes before the
    cursor are done, those after it are undone and can be redone."""

    def __init__(self, capacity: int = CAPACITY) -> None:
        self._changes: deque[Change] = deque(maxlen=capacity)
        self._done = 0

    def record(self, change: Change) -> None:
        """Add a change just made, forgetting whatever was undone.

        A change with the same non-None `merge_key` as the last one (one drag
        of one slider) extends it rather than adding an entry. A change that
        changes nothing is not recorded.
        """
        if not change.worlds():
            return
        while len(self._changes) > self._done:
            self._changes.pop()
        last = self._changes[-1] if self._changes else None
        if last is not None and change.merge_key is not None and change.merge_key == last.merge_key:
            merged = Change(last.before, change.after, last.what, last.merge_key, last.swap)
            self._changes[-1] = merged
            if not merged.worlds():  # dragged back to where it started
                self._changes.pop()
                self._done -= 1
            return
        self._changes.append(change)
        self._done = len(self._changes)

    def keep_world(self, index: int) -> None:
        """Compare mode left with world `index` alone: every entry of several
        worlds becomes that world's, and one that did not change it is
        forgotten (the cursor stays between the same changes)."""
        kept: deque[Change] = deque(maxlen=self._changes.maxlen)
        done = 0
        for position, change in enumerate(self._changes):
            if len(change.before) > 1:
                change = Change((change.before[index],), (change.after[index],), change.what)
            if change.worlds():
                kept.append(change)
                done += position < self._done
        self._changes, self._done = kept, done

    def clear(self) -> None:
        """Forget every change: a new scene's history starts with nothing to
        undo or redo (the choices themselves stay in force)."""
        self._changes.clear()
        self._done = 0

    def undo(self) -> Change | None:
        """The change to take back (restore its `before`), or None at the start."""
        if self._done == 0:
            return None
        self._done -= 1
        return self._changes[self._done]

    def redo(self) -> Change | None:
        """The change to make again (apply its `after`), or None at the end."""
        if self._done == len(self._changes):
            return None
        self._done += 1
        return self._changes[self._done - 1]

    @property
    def done(self) -> int:
        return self._done

    def __len__(self) -> int:
        return len(self._changes)

    def describe(self) -> str:
        """Where the user is: "undo 3/12" (3 changes done of 12 kept), or "" when empty."""
        return f"undo {self._done}/{len(self._changes)}" if self._changes else ""
