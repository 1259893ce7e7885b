"""`verlet-tui record` (issue 4): the real app headless, stepped frame by frame,
SVGs every K-th frame, scripted keys, deterministic output."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from app.cli import main
from app.launch import UsageError
from app.recorder import KNOWN_KEYS, parse_keys

ARGS = ["record", "--scene", "cloth", "--frames", "20", "--every", "5", "--keys", "3:right,10:v"]
NAMES = ["cloth-braille-0005.svg", "cloth-classic-0010.svg", "cloth-classic-0015.svg",
         "cloth-classic-0020.svg"]


def record(capsys, out: Path, args: list[str] = ARGS) -> list[Path]:
    main([*args, "--out", str(out)])
    printed = capsys.readouterr().out.split()
    return [Path(line) for line in printed]


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """The same recording twice, into two folders (module scope: ~2 s each)."""
    import contextlib
    import io

    outs = []
    for name in ("first", "second"):
        out = tmp_path_factory.mktemp(name)
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            main([*ARGS, "--out", str(out)])
        outs.append((out, [Path(line) for line in buffer.getvalue().split()]))
    return outs


def test_record_writes_exactly_every_kth_frame_and_prints_paths(two_runs):
    out, printed = two_runs[0]
    assert sorted(p.name for p in out.iterdir()) == NAMES
    assert printed == [out / name for name in NAMES]


def test_recorded_svgs_are_valid_xml(two_runs):
    out, printed = two_runs[0]
    for path in printed:
        root = ET.parse(path).getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        text = path.read_text()
        assert "verlet-tui" in text  # the app's own screenshot, with its title


def test_successive_svgs_differ_as_the_simulation_moves(two_runs):
    _, printed = two_runs[0]
    texts = [path.read_text() for path in printed]
    for a, b in zip(texts, texts[1:]):
        assert a != b


def test_recording_is_deterministic(two_runs):
    (first, first_paths), (second, second_paths) = two_runs
    assert [p.name for p in first_paths] == [p.name for p in second_paths]
    for a, b in zip(first_paths, second_paths):
        assert a.read_bytes() == b.read_bytes(), f"{a.name} differs between two identical recordings"


def test_key_changes_the_style_in_file_names(two_runs):
    _, printed = two_runs[0]
    assert "braille" in printed[0].name
    assert all("classic" in p.name for p in printed[1:])


def test_scene_key_changes_the_scene_in_file_names(capsys, tmp_path):
    # Like the style, the scene in a file name is the one in the picture.
    printed = record(capsys, tmp_path, ["record", "--scene", "square", "--frames", "4", "--every", "2",
                                        "--keys", "3:2"])
    assert [p.name for p in printed] == ["square-braille-0002.svg", "rope-braille-0004.svg"]
    assert "rope" in printed[1].read_text()


def test_style_flag_and_every_one(capsys, tmp_path):
    printed = record(capsys, tmp_path, ["record", "--scene", "rope", "--frames", "3", "--style", "strain"])
    assert [p.name for p in printed] == ["rope-strain-0001.svg", "rope-strain-0002.svg", "rope-strain-0003.svg"]
    assert all(p.exists() for p in printed)


def test_record_shows_the_frame_number_in_the_readout(capsys, tmp_path):
    printed = record(capsys, tmp_path, ["record", "--scene", "square", "--frames", "4", "--every", "4"])
    assert len(printed) == 1
    assert "frame&#160;4" in printed[0].read_text()


def test_keys_reach_the_app_pause_stops_the_simulation(capsys, tmp_path):
    # The recorder ticks the app's own loop: from the pause on, frames are
    # written but time stands still, as in the live app.
    printed = record(capsys, tmp_path, ["record", "--scene", "square", "--frames", "4", "--every", "2",
                                        "--keys", "3:space"])
    texts = [p.read_text() for p in printed]
    assert "PAUSED" not in texts[0]
    assert "PAUSED" in texts[1]
    assert "frame&#160;2" in texts[1]


def test_record_with_size(capsys, tmp_path):
    printed = record(capsys, tmp_path, ["record", "--frames", "1", "--size", "100x30"])
    small = record(capsys, tmp_path / "small", ["record", "--frames", "1"])
    big_root, small_root = ET.parse(printed[0]).getroot(), ET.parse(small[0]).getroot()
    assert float(big_root.get("viewBox").split()[2]) > float(small_root.get("viewBox").split()[2])


@pytest.mark.parametrize("keys", ["0:right", "21:right", "x:right", "3", "3:", "3:nonsense", "3:q", "3:ctrl+c"])
def test_bad_keys_exit_2(capsys, tmp_path, keys):
    with pytest.raises(SystemExit) as exit_info:
        main(["record", "--frames", "20", "--out", str(tmp_path / "out"), "--keys", keys])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1
    assert "--keys" in err[0]
    assert not (tmp_path / "out").exists()


def test_parse_keys():
    assert parse_keys("", 10) == {}
    assert parse_keys("10:right, 4:space,4:v", 10) == {10: ["right"], 4: ["space", "v"]}
    with pytest.raises(UsageError, match="1 to 10"):
        parse_keys("11:right", 10)


def test_known_keys_cover_the_bindings_but_not_quit_or_file_writers():
    for key in ("left", "right", "up", "space", "full_stop", "r", "v", "D", "d",
                "home", "end", "tab", "escape", "1", "6"):
        assert key in KNOWN_KEYS
    # Quitting would end the recording; s and e would write files it does not report.
    for key in ("q", "ctrl+c", "s", "e"):
        assert key not in KNOWN_KEYS


def test_flipbook_animates_every_recorded_frame(tmp_path, capsys):
    main(["record", "--scene", "square", "--frames", "12", "--every", "4", "--out", str(tmp_path),
          "--flipbook"])
    printed = capsys.readouterr().out.split()
    assert printed[-1] == str(tmp_path / "flipbook.svg")
    frames = [Path(p).read_text(encoding="utf-8") for p in printed[:-1]]
    assert len(frames) == 3
    book = (tmp_path / "flipbook.svg").read_text(encoding="utf-8")
    root = ET.fromstring(book)
    groups = [g for g in root if g.tag.endswith("g")]
    assert len(groups) == 3
    # Each recorded screenshot is inside, whole, in order, a slot of 4 frames at 60 fps each.
    for index, (group, frame) in enumerate(zip(groups, frames)):
        assert f"animation-delay: {index * 4 / 60:.3f}s" in group.get("style")
        assert frame.strip() in book
    assert "@keyframes flip" in book and "infinite" in book


def test_flipbook_of_no_frames_is_refused():
    from app.recorder import flipbook

    with pytest.raises(ValueError, match="at least one frame"):
        flipbook([], 0.1)


def test_every_larger_than_frames_is_a_usage_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["record", "--frames", "3", "--every", "5", "--out", str(tmp_path)])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--every" in err[0] and "at most --frames (3)" in err[0]


@pytest.mark.parametrize(("world", "size", "smallest"), [
    ([], "10x5", "80x24"), ([], "79x24", "80x24"), ([], "80x23", "80x24"),
    (["--world", "60x30"], "80x24", "100x34"),
])
def test_a_size_too_small_for_the_world_exits_2_naming_the_smallest(capsys, tmp_path, world, size, smallest):
    # It used to write SVGs that only said the terminal was too small.
    with pytest.raises(SystemExit) as exit_info:
        main([*world, "record", "--frames", "2", "--size", size, "--out", str(tmp_path / "out")])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "--size" in err[0] and f"at least {smallest}" in err[0] and size in err[0]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("argv", [["--frames", "100001"], ["--frames", "99999999999"],
                                  ["--frames", "10", "--every", "100001"]])
def test_frames_and_every_have_a_documented_maximum(capsys, tmp_path, argv):
    from app.cli import MAX_FRAMES

    with pytest.raises(SystemExit) as exit_info:
        main(["record", *argv, "--out", str(tmp_path / "out")])
    assert exit_info.value.code == 2
    assert f"from 1 to {MAX_FRAMES}" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["record", "--help"])
    assert f"at most {MAX_FRAMES}" in " ".join(capsys.readouterr().out.split())


def _record_process(out: Path, stderr) -> "subprocess.Popen[str]":
    import signal
    import subprocess
    import sys

    return subprocess.Popen(
        [sys.executable, "-m", "app", "record", "--frames", "100000", "--every", "40", "--out", str(out)],
        cwd=Path(__file__).parent.parent, stdout=subprocess.PIPE, stderr=stderr, stdin=subprocess.DEVNULL,
        text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _wait_for(condition, timeout: float = 60.0) -> None:
    import time

    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


def test_ctrl_c_keeps_the_files_written_and_says_how_many(tmp_path):
    import signal
    import subprocess
    import time

    out = tmp_path / "out"
    started = time.monotonic()
    process = _record_process(out, subprocess.PIPE)
    # Past the one second after which a terminal would show the bar.
    _wait_for(lambda: len(list(out.glob("*.svg"))) >= 3 and time.monotonic() - started > 1.5)
    process.send_signal(signal.SIGINT)
    printed, err = process.communicate(timeout=60)
    assert process.returncode == 130
    kept = sorted(out.glob("*.svg"))
    assert kept and sorted(Path(line) for line in printed.split()) == kept
    # One line and no bar: stderr is not a terminal here.
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert f"kept the {len(kept)} SVG files written so far in {out}" in lines[0]
    assert "stopped at frame " in lines[0] and " of 100000" in lines[0]


def test_a_long_record_shows_progress_on_a_terminal(tmp_path):
    import os
    import pty
    import signal

    leader, follower = pty.openpty()
    out = tmp_path / "out"
    process = _record_process(out, follower)
    os.close(follower)
    seen = b""

    def read_some() -> bool:
        nonlocal seen
        seen += os.read(leader, 65536)
        return b"ctrl+c stops" in seen

    _wait_for(read_some)
    process.send_signal(signal.SIGINT)
    process.communicate(timeout=60)
    os.close(leader)
    assert b"recording square" in seen


def test_record_is_one_to_one_unless_asked_for_fit(capsys, tmp_path):
    base = ["record", "--scene", "square", "--frames", "2", "--size", "100x30"]
    default = record(capsys, tmp_path / "default", base)
    one = record(capsys, tmp_path / "one", [*base, "--zoom", "1:1"])
    fit = record(capsys, tmp_path / "fit", [*base, "--zoom", "fit"])
    import re

    def picture(path: Path) -> str:  # without the SVG's own per-export class names
        return re.sub(r"terminal-\d+", "terminal", path.read_text())

    assert picture(default[0]) == picture(one[0])
    assert picture(fit[0]) != picture(one[0])
