"""The input records and their text format (issue 9): every kind reads back as
written, and every bad line is named with what is allowed."""

from __future__ import annotations

import pytest

from app.inputs import (ALLOWED, Choose, CompareOff, CompareOn, CopyParams, Drag, FromWorld, Grab, InputError,
                        Kick, Pause, Pin, Release, ResetAll, ResetParam, Restart, SetParam, SetParams, Stamped,
                        Step, Swap, SwitchScene, read, read_file, write, write_file)

EVERY_KIND = [
    Stamped(1, Kick("right")),
    Stamped(1, Kick("left")),
    Stamped(2, Kick("up")),
    Stamped(3, Grab(12.5, 8.0)),
    Stamped(4, Drag(14.0, 7.25)),
    Stamped(5, Release()),
    Stamped(6, Pin(3.5, 2.5)),
    Stamped(7, SetParam("damping", 0.95)),
    Stamped(7, SetParam("iterations", 12)),
    Stamped(7, SetParams((("gravity", 5.0), ("substeps", 3)))),
    Stamped(7, Choose((("tear", 0.5),))),
    Stamped(7, Choose(())),
    Stamped(8, ResetParam("damping")),
    Stamped(9, ResetAll()),
    Stamped(10, Restart()),
    Stamped(11, SwitchScene("cloth")),
    Stamped(12, Pause(True)),
    Stamped(12, Step()),
    Stamped(13, Pause(False)),
]

# Compare mode's inputs (issue 10).
COMPARE_KINDS = [
    Stamped(20, CompareOn()),
    Stamped(21, FromWorld(1, SetParam("damping", 0.9))),
    Stamped(21, FromWorld(0, ResetAll())),
    Stamped(22, FromWorld(1, Grab(12.5, 8.0))),
    Stamped(23, CopyParams(0)),
    Stamped(24, Swap()),
    Stamped(25, CompareOff(1)),
]


def test_every_compare_kind_reads_back_as_written():
    text = write(COMPARE_KINDS)
    assert read(text) == COMPARE_KINDS
    assert text.splitlines() == ["20 compare on", "21 B param damping 0.9", "21 A reset all",
                                 "22 B grab 12.5 8.0", "23 copy A", "24 swap", "25 compare off B"]


def test_every_kind_reads_back_as_written():
    text = write(EVERY_KIND)
    assert read(text) == EVERY_KIND
    assert text.splitlines()[:3] == ["1 kick right", "1 kick left", "2 kick up"]
    assert "7 param damping 0.95" in text.splitlines()
    assert "7 param iterations 12" in text.splitlines()
    assert "7 params gravity=5.0 substeps=3" in text.splitlines()
    assert "7 choose tear=0.5" in text.splitlines() and "7 choose" in text.splitlines()
    assert text.splitlines()[-3:] == ["12 pause", "12 step", "13 resume"]


def test_the_documented_example_reads():
    from app import inputs

    example = inputs.__doc__.split("valid file as it stands:")[1].split("Frames count from 1")[0]
    stamped = read(example)  # as it stands: its comments are the format's own
    assert len(stamped) == 22
    assert {type(s.input) for s in stamped} == {type(s.input) for s in EVERY_KIND + COMPARE_KINDS}


def test_comments_and_blank_lines_are_skipped_and_types_follow_the_table():
    stamped = read("# a recording\n\n120 kick right   # the first kick\n130 param gravity 3\n")
    assert stamped == [Stamped(120, Kick("right")), Stamped(130, SetParam("gravity", 3.0))]
    assert isinstance(stamped[1].input.value, float)


def test_files_round_trip(tmp_path):
    path = tmp_path / "run.inputs"
    write_file(path, EVERY_KIND)
    assert read_file(path) == EVERY_KIND
    assert path.read_text().startswith("#")


@pytest.mark.parametrize(("line", "says"), [
    ("120 jump", "unknown input 'jump'; allowed: kick left|right|up"),
    ("x kick right", "bad frame number 'x': must be a whole number of at least 1"),
    ("0 kick right", "bad frame number '0'"),
    ("-3 kick right", "bad frame number '-3'"),
    ("12", "frame 12 has no input"),
    ("12 kick sideways", "unknown direction 'sideways'; expected kick left|right|up"),
    ("12 kick", "expected kick left|right|up"),
    ("12 grab 3", "expected grab X Y"),
    ("12 drag a b", "expected drag X Y with X and Y numbers"),
    ("12 pin nan 3", "X and Y must be finite numbers"),
    ("12 param damping 1.5", "damping must be from 0.00 to 1.00, got '1.5'"),
    ("12 param iterations 2.5", "iterations must be a whole number from 1 to 50"),
    # Out of range, a whole-number row says so alike (it said "must be from 0 to 1").
    ("12 param self_collision 2", "self_collision must be a whole number from 0 to 1"),
    ("12 param dampin 0.5", "unknown parameter 'dampin' (did you mean 'damping'?); choose from damping, bounce"),
    ("12 param damping", "expected param NAME VALUE"),
    ("12 params gravity=1e9", "gravity must be from -50 to 100, got '1e9'"),
    ("12 params gravity", "expected params NAME=VALUE ... with NAME one of damping, bounce"),
    ("12 choose gravty=3", "unknown parameter 'gravty' (did you mean 'gravity'?); choose from damping"),
    ("12 choose gravity", "expected choose NAME=VALUE ... with NAME one of damping"),
    ("12 choose iterations=x", "iterations must be a whole number from 1 to 50, got 'x'"),
    ("12 reset nothing", "unknown parameter 'nothing'; choose all or one of damping"),
    ("12 scene moon", "unknown scene 'moon'; choose from square, rope"),
    ("12 restart now", "expected restart"),
    ("12 resume please", "expected resume"),
])
def test_a_bad_line_is_named_with_what_is_allowed(line, says):
    with pytest.raises(InputError) as error:
        read(f"1 kick right\n# fine so far\n{line}\n", "run.inputs")
    message = str(error.value)
    assert message.startswith("run.inputs line 3: ")
    assert says in message


def test_lines_must_be_in_frame_order():
    with pytest.raises(InputError, match="line 2: frame 5 comes after frame 9"):
        read("9 kick left\n5 kick right\n")


def test_the_allowed_list_names_every_kind():
    for word in ("kick", "grab", "drag", "release", "pin", "param", "params", "choose", "reset", "restart", "scene",
                 "pause", "resume", "step"):
        assert word in ALLOWED


def test_unreadable_files_are_input_errors(tmp_path):
    with pytest.raises(InputError, match="cannot read"):
        read_file(tmp_path / "missing.inputs")
    binary = tmp_path / "binary.inputs"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(InputError, match="not a UTF-8 text file"):
        read_file(binary)
