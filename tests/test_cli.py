"""The command line (issues 3 and 4): one flag per parameter, --help, presets
layered under flags, and bad input ending in exit 2 with one clear line."""

from __future__ import annotations

import re
import shutil
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from app.cli import build_parser, flag, main, resolve
from app.launch import FRAME_RATE, Launch, UsageError
from app.render import STYLES
from app.tui import VerletApp
from physics import PARAM_SPECS, SCENES

ROOT = Path(__file__).resolve().parent.parent


def run_main_expecting_usage_error(capsys, argv: list[str]) -> str:
    """main(argv) must exit 2 and print exactly one line on stderr; returns it."""
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err
    assert lines[0].startswith("verlet-tui: error: ")
    return lines[0]


@pytest.fixture(autouse=True)
def no_app_run(monkeypatch):
    """No test here may start the real TUI: main() with good input would."""
    import app.tui

    def refuse(self, *args, **kwargs):
        raise AssertionError("VerletApp.run() called from a CLI test")

    monkeypatch.setattr(app.tui.VerletApp, "run", refuse)
    # main() sets TEXTUAL_FPS for the real app; keep it out of the test process.
    monkeypatch.delenv("TEXTUAL_FPS", raising=False)


# -- bad input -------------------------------------------------------------------------


@pytest.mark.parametrize(("argv", "expected"), [
    (["--gravity", "abc"], ["--gravity", "must be a number from -50 to 100", "'abc'"]),
    (["--gravity", "1e9"], ["--gravity", "-50 to 100", "1e9"]),
    (["--iterations", "0"], ["--iterations", "1 to 50"]),
    (["--iterations", "2.5"], ["--iterations", "whole number"]),
], ids=["not-a-number", "out-of-range", "iterations-zero", "iterations-not-whole"])
def test_bad_parameter_flag_names_flag_and_range(capsys, argv, expected):
    line = run_main_expecting_usage_error(capsys, argv)
    for fragment in expected:
        assert fragment in line


def test_a_number_with_an_underscore_is_not_a_number(capsys):
    # Python's float() reads "1_0" as 10: typed for 1.0, it was refused as out of range.
    line = run_main_expecting_usage_error(capsys, ["--radius", "1_0"])
    assert "--radius: must be a number from 0.10 to 3.00, got '1_0'" in line


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_timestep_not_finite(capsys, value):
    if value == "nan":
        line = run_main_expecting_usage_error(capsys, ["--timestep", "nan"])
        assert "--timestep" in line and "0.01 to 0.50" in line
    # "--timestep=-inf": argparse would take a bare "-inf" for an option.
    line = run_main_expecting_usage_error(capsys, [f"--timestep={value}"])
    assert "--timestep" in line
    assert "0.01 to 0.50" in line


@pytest.mark.parametrize("argv", [
    ["--damping", "-inf"],
    ["--gravity", "-1e9"],
    ["--world", "-40x20"],
    ["record", "--frames", "3", "--out", "OUT", "--keys", "-1:right"],
], ids=["damping", "gravity", "world", "keys"])
def test_a_value_starting_with_a_dash_gets_its_own_message(capsys, tmp_path, argv):
    # argparse took '-inf' for a flag and answered "expected one argument".
    argv = [str(tmp_path / "out") if arg == "OUT" else arg for arg in argv]
    spaced = run_main_expecting_usage_error(capsys, argv)
    glued = run_main_expecting_usage_error(capsys, argv[:-2] + [f"{argv[-2]}={argv[-1]}"])
    assert spaced == glued
    assert "expected one argument" not in spaced
    assert repr(argv[-1]) in spaced


@pytest.mark.parametrize("argv, message", [
    (["record", "--size", "100"], "argument --size: must be COLSxROWS such as 100x30, got '100'"),
    (["record", "--size", "100000x100000"], "argument --size: must be at most 1000x500, got '100000x100000'"),
    (["--world", "30x20"], "argument --world: must be from 40x20 to 400x200, got '30x20'"),
    (["--world", "big"], "argument --world: must be COLSxROWS such as 40x20, got 'big'"),
])
def test_a_bad_size_gets_an_example_the_flag_takes_and_the_bound_it_broke(capsys, tmp_path, argv, message):
    # --size's example was 40x20, a size --size refuses; and its range said
    # "from 10x5", where a terminal under 80x24 holds no world (a later check
    # names the least a world needs: test_recorder).
    argv = [*argv, "--frames", "1", "--out", str(tmp_path / "out")] if argv[0] == "record" else argv
    assert message in run_main_expecting_usage_error(capsys, argv)


@pytest.mark.parametrize("argv", [["--screenshot-dir", "FILE"], ["serve", "--screenshot-dir", "FILE"],
                                  ["record", "--frames", "1", "--out", "FILE"]],
                         ids=["app", "serve", "record"])
def test_a_file_given_as_an_output_folder_is_refused_at_once(capsys, tmp_path, monkeypatch, argv):
    # The app started, and only `s` said "File exists" in a toast.
    monkeypatch.setattr(VerletApp, "run", lambda self: pytest.fail("the app must not start"))
    file = tmp_path / "notes.txt"
    file.write_text("a file")
    line = run_main_expecting_usage_error(capsys, [str(file) if arg == "FILE" else arg for arg in argv])
    assert f"{'--out' if 'record' in argv else '--screenshot-dir'}: {file} is a file, not a folder" in line


def test_a_negative_value_in_range_is_taken():
    args = build_parser().parse_args(["--gravity", "-5"])
    assert args.gravity == -5.0


@pytest.mark.parametrize("argv", [["--self_collision", "1"], ["--self_collision=1"],
                                  ["record", "--frames", "1", "--out", "out", "--self_collision", "1"]])
def test_a_parameter_flag_may_be_spelt_as_presets_spell_its_name(argv):
    # Taken for a subcommand, --self_collision 1 was "invalid choice: '1'".
    assert resolve(build_parser().parse_args(argv)).overrides == {"self_collision": 1}


def test_the_underscore_spellings_stay_out_of_the_help_and_of_abbreviations():
    assert "--self_collision" not in build_parser().format_help()
    # A hidden second flag made --self ambiguous between the two spellings of one.
    assert resolve(build_parser().parse_args(["--self", "1"])).overrides == {"self_collision": 1}


def test_a_flag_after_a_flag_still_wants_its_value(capsys):
    line = run_main_expecting_usage_error(capsys, ["--damping", "--bounce", "1"])
    assert "--damping: expected one argument" in line


def test_unknown_scene_lists_real_scenes(capsys):
    line = run_main_expecting_usage_error(capsys, ["--scene", "nope"])
    assert "--scene" in line
    assert "nope" in line
    for name in SCENES:
        assert name in line


def test_unknown_style_lists_styles(capsys):
    line = run_main_expecting_usage_error(capsys, ["--style", "ascii"])
    assert "--style" in line
    for name in STYLES:
        assert name in line


def test_missing_preset_file(capsys, tmp_path):
    missing = tmp_path / "missing.toml"
    line = run_main_expecting_usage_error(capsys, ["--params", str(missing)])
    assert "--params" in line
    assert str(missing) in line
    assert "no such" in line


@pytest.mark.parametrize(("text", "expected"), [
    # A TOML syntax error names the line.
    ('scene = "cloth"\ngravity = 12.0\niterations = = 3\n', ["line 3"]),
    # An unknown key suggests the near name.
    ("gravty = 3.0\n", ["'gravty'", "did you mean 'gravity'"]),
    # A value out of range names the field, the range and the value.
    ("damping = 3.5\n", ["damping", "0.00 to 1.00", "3.5"]),
    # An unknown scene lists the real ones.
    ('scene = "nope"\n', list(SCENES)),
], ids=["syntax", "unknown-key", "out-of-range", "unknown-scene"])
def test_bad_preset_names_flag_file_and_problem(capsys, tmp_path, text, expected):
    path = tmp_path / "preset.toml"
    path.write_text(text)
    line = run_main_expecting_usage_error(capsys, ["--params", str(path)])
    assert "--params" in line
    assert str(path) in line
    for fragment in expected:
        assert fragment in line


def test_record_negative_frames(capsys, tmp_path):
    line = run_main_expecting_usage_error(
        capsys, ["record", "--frames", "-5", "--out", str(tmp_path / "out")])
    assert "--frames" in line
    assert "from 1 to 100000" in line
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("keys", ["0:right", "99:right", "3", "x:right", "3:warp", "3:q"])
def test_record_bad_keys(capsys, tmp_path, keys):
    line = run_main_expecting_usage_error(
        capsys, ["record", "--frames", "10", "--out", str(tmp_path / "out"), "--keys", keys])
    assert "--keys" in line
    assert not (tmp_path / "out").exists()


def test_record_into_unwritable_folder_is_a_usage_error(capsys, tmp_path):
    # Issue 4: bad input never ends in a traceback. A path under a regular file
    # cannot be a folder.
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    line = run_main_expecting_usage_error(
        capsys, ["record", "--frames", "2", "--out", str(blocker / "out")])
    assert "--out" in line
    assert str(blocker / "out") in line


@pytest.mark.parametrize("size", ["3x3", "abc", "80", "39x20", "40x19", "401x20"])
def test_bad_world_size(capsys, size):
    line = run_main_expecting_usage_error(capsys, ["--world", size])
    assert "--world" in line
    if "x" in size and size != "3x3":
        assert "from 40x20 to 400x200" in line


# -- help ------------------------------------------------------------------------------


def help_text(capsys, argv: list[str]) -> str:
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code in (0, None)
    # argparse wraps lines: compare with single spaces.
    return " ".join(capsys.readouterr().out.split())


def test_help_lists_scenes_styles_and_every_parameter(capsys):
    text = help_text(capsys, ["--help"])
    for name, scene in SCENES.items():
        assert name in text
        assert " ".join(scene.description.split()) in text
    for style in STYLES:
        assert style in text
    for spec in PARAM_SPECS:
        assert flag(spec) in text
        assert f"[{spec.describe_range()}, default {spec.format(spec.default)}]" in text
        assert " ".join(spec.help.split()) in text
    assert "record" in text


def test_record_help_lists_its_options(capsys):
    text = help_text(capsys, ["record", "--help"])
    for option in ("--frames", "--every", "--out", "--keys", "--size", "--scene", "--style"):
        assert option in text
    for spec in PARAM_SPECS:
        assert flag(spec) in text


# -- the flags -------------------------------------------------------------------------


def test_a_flag_for_every_parameter():
    parser = build_parser()
    options = parser._option_string_actions
    for spec in PARAM_SPECS:
        assert flag(spec) in options, spec.name
        assert options[flag(spec)].dest == spec.name


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=lambda spec: spec.name)
def test_each_flag_parses_its_range_ends(spec):
    for value in (spec.minimum, spec.maximum):
        args = build_parser().parse_args([flag(spec), str(value)])
        launch = resolve(args)
        assert launch.overrides == {spec.name: value}
        assert type(launch.overrides[spec.name]) is spec.kind


@pytest.mark.parametrize("spec", PARAM_SPECS, ids=lambda spec: spec.name)
def test_each_flag_rejects_just_outside_its_range(spec):
    parser = build_parser()
    with pytest.raises(UsageError, match=re.escape(flag(spec))):
        parser.parse_args([flag(spec), str(spec.maximum + spec.step)])
    with pytest.raises(UsageError, match=re.escape(flag(spec))):
        parser.parse_args([flag(spec), str(spec.minimum - spec.step)])


def test_defaults_without_flags():
    launch = resolve(build_parser().parse_args([]))
    assert launch == Launch("square", {}, STYLES[0], (40, 20))


def test_scene_style_world_flags():
    launch = resolve(build_parser().parse_args(["--scene", "wheel", "--style", "strain", "--world", "60x30"]))
    assert launch == Launch("wheel", {}, "strain", (60, 30))


def test_preset_under_flags(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text('scene = "cloth"\ngravity = 12.0\niterations = 7\n')
    launch = resolve(build_parser().parse_args(["--params", str(path)]))
    assert launch.scene == "cloth"
    assert launch.overrides == {"gravity": 12.0, "iterations": 7}

    launch = resolve(build_parser().parse_args(["--params", str(path), "--gravity", "30"]))
    assert launch.scene == "cloth"
    assert launch.overrides == {"gravity": 30.0, "iterations": 7}

    # Order on the command line does not matter: flags win.
    launch = resolve(build_parser().parse_args(["--gravity", "30", "--scene", "rope", "--params", str(path)]))
    assert launch.scene == "rope"
    assert launch.overrides == {"gravity": 30.0, "iterations": 7}


def test_a_presets_style_applies_unless_a_flag_says_otherwise(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text('scene = "cloth"\nstyle = "classic"\n')
    assert resolve(build_parser().parse_args(["--params", str(path)])).style == "classic"
    assert resolve(build_parser().parse_args(["--params", str(path), "--style", "strain"])).style == "strain"
    assert resolve(build_parser().parse_args([])).style == STYLES[0]


def test_main_launches_app_with_resolved_launch(monkeypatch, tmp_path):
    import app.tui

    launched = {}

    def fake_run(self, *args, **kwargs):
        launched["scene"] = self.session.scene
        launched["params"] = self.session.params
        launched["style"] = self.style_name
        launched["dir"] = self.screenshot_dir

    monkeypatch.setattr(app.tui.VerletApp, "run", fake_run)
    main(["--scene", "cloth", "--gravity", "9", "--style", "classic", "--screenshot-dir", str(tmp_path)])
    assert launched["scene"] == "cloth"
    assert launched["params"].gravity == 9.0
    assert launched["params"].tear == SCENES["cloth"].params().tear
    assert launched["style"] == "classic"
    assert launched["dir"] == tmp_path


def test_record_keeps_flags_given_before_the_subcommand(tmp_path):
    # `verlet-tui --scene cloth --gravity 5 record ...` is accepted by the
    # parser, so the scene and the gravity must not be silently dropped.
    args = build_parser().parse_args(
        ["--scene", "cloth", "--gravity", "5", "record", "--frames", "2", "--out", str(tmp_path)])
    launch = resolve(args)
    assert launch.scene == "cloth"
    assert launch.overrides == {"gravity": 5.0}


# -- real processes --------------------------------------------------------------------


def test_python_dash_m_app_help():
    result = subprocess.run([sys.executable, "-m", "app", "--help"], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("usage: verlet-tui")
    text = " ".join(result.stdout.split())
    for spec in PARAM_SPECS:
        assert flag(spec) in text


def installed_command() -> str:
    found = shutil.which("verlet-tui") or str(Path(sys.executable).parent / "verlet-tui")
    assert Path(found).exists(), "the verlet-tui console script is not installed"
    return found


def test_installed_command_bad_flag_exits_2_without_traceback(tmp_path):
    result = subprocess.run([installed_command(), "--gravity", "abc"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert result.stderr.strip().splitlines() == [
        "verlet-tui: error: argument --gravity: must be a number from -50 to 100, got 'abc'"
    ]
    assert result.stdout == ""


def test_installed_command_bad_preset_exits_2_without_traceback(tmp_path):
    (tmp_path / "p.toml").write_text("[table\n")
    result = subprocess.run([installed_command(), "--params", "p.toml"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert "p.toml" in result.stderr and "line 1" in result.stderr


def test_the_app_repaints_a_new_frame_within_half_a_frame_of_the_last_repaint():
    # Textual's update timer, once a repaint is late, waits for the tick after
    # next: two update periods. Started as the command starts it (a stand-in
    # app, so nothing runs), Textual's period must keep that within half a
    # frame, or a frame can be replaced before the screen shows it.
    code = textwrap.dedent("""
        import sys, types
        stub = types.ModuleType("app.tui")
        stub.VerletApp = type("VerletApp", (), {"__init__": lambda self, *a, **k: None, "run": lambda self: None})
        sys.modules["app.tui"] = stub
        from app import cli
        from app.launch import Launch
        cli._run_app(Launch("cloth", {}, "braille", (40, 20)), None, [], None)
        from textual.screen import UPDATE_PERIOD
        print(UPDATE_PERIOD)
    """)
    env = {key: value for key, value in os.environ.items() if key != "TEXTUAL_FPS"}
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
                            timeout=120, check=True)
    assert 2 * float(result.stdout) <= 0.5 / FRAME_RATE


@pytest.mark.parametrize("command", [[], ["record", "--frames", "5", "--out", "shots"],
                                     ["sweep", "--vary", "gravity=10,20", "--frames", "5", "--out", "s.svg"]])
def test_a_preset_may_be_given_as_a_preset(tmp_path, command):
    # The README calls it a preset; `--preset x.toml` was refused as a subcommand.
    path = tmp_path / "mine.toml"
    path.write_text('scene = "cloth"\ngravity = 12.0\n')
    assert build_parser().parse_args([*command, "--preset", str(path)]).params == path
    other = build_parser().parse_args(["--compare-preset", str(path)])
    assert other.compare_params == path


@pytest.mark.parametrize("flag", ["--preset", "--compare-preset"])
def test_a_bad_preset_names_the_flag_under_both_its_names(capsys, tmp_path, flag):
    # Typed as --preset, the refusal named only --params.
    path = tmp_path / "preset.toml"
    path.write_text("gravty = 3.0\n")
    line = run_main_expecting_usage_error(capsys, [flag, str(path)])
    assert f"/{flag}:" in line and "did you mean 'gravity'" in line
