"""Undo and redo of parameter changes, without Textual.

An entry is the user's parameter choices (a session's overrides) before and
after one change, and the target they belong to, so that one history can serve
several sessions (compare mode's A and B). Undo hands back the entry whose
`before` to restore, redo the one whose `after` to apply; the app applies them
as ordinary parameter changes.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field

CAPACITY = 200  # entries kept; the oldest are forgotten first

Choices = Mapping[str, float | int]


@dataclass(frozen=True)
class Change:
    before: Choices
    after: Choices
    target: str = ""  # which session: "" for the only one, "A" or "B" when comparing
    what: str = ""  # how the user made it, for messages: "gravity", "reset all", "preset x.toml"
    merge_key: object = field(default=None, compare=False)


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
        if dict(change.before) == dict(change.after):
            return
        while len(self._changes) > self._done:
            self._changes.pop()
        last = self._changes[-1] if self._changes else None
        if last is not None and change.merge_key is not None and change.merge_key == last.merge_key:
            self._changes[-1] = Change(last.before, change.after, last.target, last.what, last.merge_key)
            if dict(last.before) == dict(change.after):  # dragged back to where it started
                self._changes.pop()
                self._done -= 1
            return
        self._changes.append(change)
        self._done = len(self._changes)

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
