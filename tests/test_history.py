"""Tests for app.history: the undo/redo list, without Textual."""

from __future__ import annotations

from app.history import CAPACITY, Change, History
from physics.params import Params


def change(before: dict, after: dict, **kwargs) -> Change:
    """A change of one world's choices."""
    return Change((before,), (after,), **kwargs)


def test_undo_and_redo_walk_the_list_both_ways():
    history = History()
    assert history.undo() is None and history.redo() is None
    assert history.describe() == ""
    first = change({}, {"gravity": 3.0}, what="gravity")
    second = change({"gravity": 3.0}, {"gravity": 3.0, "tear": 0.5}, what="tear")
    history.record(first)
    history.record(second)
    assert history.describe() == "undo 2/2"
    assert history.undo() == second
    assert history.describe() == "undo 1/2"
    assert history.undo() == first
    assert history.undo() is None
    assert history.describe() == "undo 0/2"
    assert history.redo() == first
    assert history.redo() == second
    assert history.redo() is None
    assert history.describe() == "undo 2/2"


def test_a_new_change_after_undo_forgets_the_undone_ones():
    history = History()
    history.record(change({}, {"a": 1}))
    history.record(change({"a": 1}, {"a": 2}))
    history.undo()
    history.record(change({"a": 1}, {"a": 5}))
    assert len(history) == 2
    assert history.redo() is None
    assert history.undo().after == ({"a": 5},)


def test_a_change_that_changes_nothing_is_not_recorded():
    history = History()
    history.record(change({"a": 1}, {"a": 1}))
    assert len(history) == 0


def test_keeps_at_least_a_hundred_steps_and_forgets_the_oldest_first():
    assert CAPACITY >= 100
    history = History()
    for k in range(CAPACITY + 30):
        history.record(change({"a": k}, {"a": k + 1}))
    assert len(history) == CAPACITY
    undone = [history.undo() for _ in range(CAPACITY)]
    assert history.undo() is None
    assert undone[0].after == ({"a": CAPACITY + 30},)
    assert undone[-1].before == ({"a": 30},)


def test_changes_with_the_same_merge_key_are_one_step():
    history = History()
    history.record(change({}, {"a": 1}, merge_key=("a", 1)))
    history.record(change({"a": 1}, {"a": 2}, merge_key=("a", 1)))
    history.record(change({"a": 2}, {"a": 3}, merge_key=("a", 1)))
    assert len(history) == 1
    assert history.undo() == change({}, {"a": 3})
    history.redo()
    history.record(change({"a": 3}, {"a": 4}, merge_key=("a", 2)))  # a new drag
    assert len(history) == 2


def test_a_drag_back_to_where_it_started_leaves_no_step():
    history = History()
    history.record(change({}, {"b": 1}))
    history.record(change({"b": 1}, {"a": 1, "b": 1}, merge_key=("a", 7)))
    history.record(change({"a": 1, "b": 1}, {"b": 1}, merge_key=("a", 7)))
    assert len(history) == 1
    assert history.describe() == "undo 1/1"


def test_an_entry_knows_the_worlds_it_changed():
    assert Change(({}, {}), ({"a": 1}, {})).worlds() == [0]
    assert Change(({}, {"a": 1}), ({}, {"a": 2})).worlds() == [1]
    assert Change(({"a": 1}, {}), ({}, {"a": 1}), swap=True).worlds() == [0, 1]
    history = History()
    history.record(Change(({"a": 1}, {"a": 1}), ({"a": 1}, {"a": 1})))
    assert len(history) == 0


def test_leaving_compare_mode_keeps_the_kept_worlds_part_of_every_entry():
    history = History()
    history.record(change({}, {"g": 1}))                             # before compare mode: one world
    history.record(Change(({"g": 1}, {"g": 1}), ({"g": 1}, {"g": 2})))   # B only
    history.record(Change(({"g": 1}, {"g": 2}), ({"g": 3}, {"g": 2})))   # A only
    history.record(Change(({"g": 3}, {"g": 2}), ({"g": 2}, {"g": 3}), swap=True))
    history.undo()
    history.keep_world(1)  # keep B: A's own change is forgotten
    assert history.describe() == "undo 2/3"
    assert history.redo() == Change(({"g": 2},), ({"g": 3},))  # the swap, as B saw it
    assert history.undo().after == ({"g": 3},)
    assert history.undo() == Change(({"g": 1},), ({"g": 2},))
    assert history.undo() == change({}, {"g": 1})
    assert history.undo() is None


DEFAULTS = Params().as_dict()


def test_an_undo_says_each_parameter_from_what_it_is_to_what_it_becomes():
    step = change({}, {"iterations": 1}, what="param iterations 1")
    assert step.recap(True, [DEFAULTS]) == "iterations 1 → 5"
    assert step.recap(False, [DEFAULTS]) == "iterations 5 → 1"
    tuned = change({"gravity": 3.0, "friction": 0.5}, {"gravity": 9.0, "friction": 0.25})
    assert tuned.recap(True, [DEFAULTS]) == "gravity 9 → 3, friction 0.25 → 0.50"


def test_in_compare_mode_an_undo_names_the_world_and_a_big_change_counts_its_parameters():
    b_only = Change(({}, {}), ({}, {"self_collision": 1}), what="B param self_collision 1")
    assert b_only.recap(True, [DEFAULTS, DEFAULTS]) == "B self collision 1 → 0"
    tuned = {"damping": 0.5, "gravity": 3.0, "kick": 2.0, "radius": 1.0}
    reset = Change(({}, tuned), ({}, {}), what="B reset all")
    assert reset.recap(True, [DEFAULTS, DEFAULTS]) == "B reset all: 4 parameters"
    assert Change(({}, {}), ({}, {}), what="swap", swap=True).recap(True, [DEFAULTS, DEFAULTS]) == "swap"
