"""`app.progress.LongRun`: a bar only for long work on a terminal, and a clean ctrl+c."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from app.progress import LongRun


def console(terminal: bool) -> tuple[Console, io.StringIO]:
    buffer = io.StringIO()
    return Console(file=buffer, force_terminal=terminal, width=100), buffer


def test_a_bar_on_a_terminal_once_the_delay_has_passed():
    term, buffer = console(True)
    with LongRun(10, "working", delay=0.0, console=term) as run:
        for _ in range(10):
            run.advance()
    assert "working" in buffer.getvalue()
    assert run.done == 10 and not run.interrupted


def test_no_bar_for_short_work():
    term, buffer = console(True)
    with LongRun(10, "working", delay=60.0, console=term) as run:
        run.advance(10)
    assert buffer.getvalue() == ""


def test_no_bar_when_not_a_terminal():
    plain, buffer = console(False)
    with LongRun(10, "working", delay=0.0, console=plain) as run:
        run.advance(3)
    assert buffer.getvalue() == ""
    assert run.done == 3


def test_ctrl_c_ends_the_block_and_is_remembered():
    term, _ = console(True)
    with LongRun(10, "working", delay=0.0, console=term) as run:
        run.advance(4)
        raise KeyboardInterrupt
    assert run.interrupted and run.done == 4


def test_other_errors_pass_through():
    plain, _ = console(False)
    with pytest.raises(ValueError):
        with LongRun(10, "working", console=plain):
            raise ValueError("boom")
