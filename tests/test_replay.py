"""Inputs recorded and replayed (issue 10): the exact replay of a pilot
session, the same hand under other constants (`--inputs-only`), live replay
and taking over, `--record-inputs` and the palette's save, `record --inputs`
and `--compare`, sweeps with keys and inputs, and bad files exiting 2."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from app import replay
from app.cli import main
from app.commands import VerletCommands
from app.inputs import Kick, Restart, SetParam, Stamped, read_file
from app.launch import Launch
from app.loop import Loop
from app.session import Session
from app.tui import VerletApp
from app.widgets.param_panel import ParamPanel

SIZE = (80, 24)


def make_app(scene: str = "cloth", overrides: dict | None = None, **kwargs) -> VerletApp:
    return VerletApp(Launch(scene, dict(overrides or {}), "braille", (40, 20)), realtime=False, **kwargs)


def replayed(inputs: list[Stamped], frames: int, session: Session | None = None) -> Loop:
    """A bare loop, launched some other way, fed `inputs` and stepped `frames` frames."""
    loop = Loop([session or Session("square", {"gravity": 50.0, "damping": 0.5})])
    for stamped in inputs:
        loop.push(stamped)
    for _ in range(frames):
        loop.tick()
    return loop


async def pilot_session(app: VerletApp, pilot, frames: int = 60) -> None:
    """Kicks, a drag and a slider move, at chosen frames."""
    for frame in range(1, frames + 1):
        if frame in (5, 30):
            await pilot.press("right")
        if frame == 12:
            await pilot.press("left")
        if frame == 15:
            await pilot.mouse_down("#canvas", offset=(12, 6))
        if frame == 18:
            await pilot.hover("#canvas", offset=(25, 12))
        if frame == 21:
            await pilot.mouse_up("#canvas", offset=(25, 12))
        if frame == 25:
            app.query_one("#slider-damping").focus()
            await pilot.press("left", "left", "left")
            await pilot.press("escape")
        app.advance()


async def test_a_replay_with_the_sessions_parameters_is_bit_for_bit(tmp_path):
    app = make_app("cloth", {"gravity": 12.0})
    path = tmp_path / "hand.inputs"
    async with app.run_test(size=SIZE) as pilot:
        await pilot_session(app, pilot)
        live = app.session.world.positions()
        assert app.session.params.damping == 0.96 and app.session.world.frame == 60
        app.save_inputs(path)
    kinds = {stamped.input.word for stamped in read_file(path)}
    assert {"kick", "grab", "drag", "release", "param"} <= kinds
    loop = replayed(read_file(path), 60)
    assert loop.sessions[0].scene == "cloth" and loop.sessions[0].params == app.session.params
    assert loop.sessions[0].world.positions() == live
    # and live, in the app, stepped by hand
    again = make_app("rope", replay_inputs=read_file(path))
    async with again.run_test(size=SIZE):
        for _ in range(60):
            again.advance()
        assert again.session.world.positions() == live


async def test_inputs_only_replays_the_hand_under_other_constants(tmp_path):
    app = make_app("cloth")
    path = tmp_path / "hand.inputs"
    async with app.run_test(size=SIZE) as pilot:
        await pilot_session(app, pilot)
        app.save_inputs(path)
    hand = replay.load(path, inputs_only=True)
    assert all(stamped.input.physical for stamped in hand)
    assert "param" not in {stamped.input.word for stamped in hand}
    other = Session("cloth", {"damping": 0.8})
    loop = replayed(hand, 60, other)
    assert other.params.damping == 0.8  # the recorded slider move was not replayed
    # exactly the physical inputs, applied by hand to the same launch
    direct = replayed([s for s in read_file(path) if s.input.physical], 60, Session("cloth", {"damping": 0.8}))
    assert loop.sessions[0].world.positions() == direct.sessions[0].world.positions()
    assert loop.sessions[0].world.positions() != app.session.world.positions()


async def test_a_live_replay_ends_at_the_users_first_input():
    inputs = [Stamped(3, Kick("right")), Stamped(40, Kick("left")), Stamped(50, SetParam("gravity", 5.0))]
    app = make_app("square", replay_inputs=inputs)
    async with app.run_test(size=SIZE) as pilot:
        assert app.replaying
        for _ in range(10):
            app.advance()
        assert app.loop.pending == 2
        await pilot.pause()
        assert str(app.query_one(ParamPanel).border_subtitle) == "▶ replay · square · braille"
        await pilot.press("up")
        assert not app.replaying and app.loop.pending == 0
        app.advance()
        await pilot.pause()
        assert str(app.query_one(ParamPanel).border_subtitle) == "square · braille"
        for _ in range(50):
            app.advance()
        assert app.session.params.gravity == 20.0
        assert [s.input for s in app.loop.log] == [Kick("right"), Kick("up")]


async def test_a_live_replay_that_runs_out_says_so():
    app = make_app("square", replay_inputs=[Stamped(2, Kick("right"))])
    async with app.run_test(size=SIZE, notifications=True) as pilot:
        app.advance()
        app.advance()
        await pilot.pause()
        assert not app.replaying
        assert any(n.title == "Replay finished" for n in app._notifications)


async def test_palette_saves_the_inputs_at_any_time(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app("rope", {"gravity": 30.0})
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("right")
        provider = VerletCommands(app.screen)
        hit = max([hit async for hit in provider.search("Save inputs")], key=lambda hit: hit.score)
        hit.command()
        await pilot.pause()
    (written,) = tmp_path.glob("verlet-rope-*.inputs")
    text = written.read_text()
    assert text.splitlines()[1:] == ["1 reset all", "1 scene rope", "1 param gravity 30.0", "1 kick right"]


def test_record_inputs_is_written_when_the_app_quits(tmp_path, monkeypatch, capsys):
    path = tmp_path / "new" / "session.inputs"  # its folder made at launch, as every output folder is

    def run(self):
        self.loop.push(Kick("right"))
        self.loop.tick()

    monkeypatch.setattr(VerletApp, "run", run)
    monkeypatch.delenv("TEXTUAL_FPS", raising=False)
    main(["--scene", "cloth", "--compare", "damping=0.9", "--record-inputs", str(path)])
    assert read_file(path)[-1] == Stamped(1, Kick("right"))
    assert "1 compare on\n1 B param damping 0.9\n" in path.read_text()
    assert str(path) in capsys.readouterr().err


def test_starting_inputs_rebuild_a_compare_launch():
    a = Session("cloth", {"gravity": 12.0, "tear": 2.0})
    b = Session("cloth", {"gravity": 12.0, "damping": 0.9})
    loop = replayed(replay.starting_inputs([a, b]), 0)
    loop.tick(step=False)
    assert [s.params for s in loop.sessions] == [a.params, b.params]


# -- the command line ----------------------------------------------------------------------


def svg_text(path: Path) -> str:
    root = ET.parse(path).getroot()
    text = "".join(element.text or "" for element in root.iter("{http://www.w3.org/2000/svg}text"))
    return text.replace("\xa0", " ")


def braille(path: Path) -> str:
    """The canvas's dots, in order: what the world looks like, without the readout."""
    return "".join(ch for ch in svg_text(path) if "\u2800" < ch <= "\u28ff")


def test_record_replays_an_inputs_file_as_keys_would(tmp_path, capsys):
    path = tmp_path / "kicks.inputs"
    path.write_text("# two kicks\n3 kick right\n8 kick left   # back\n")
    main(["record", "--scene", "square", "--frames", "12", "--every", "12", "--out", str(tmp_path / "a"),
          "--inputs", str(path)])
    main(["record", "--scene", "square", "--frames", "12", "--every", "12", "--out", str(tmp_path / "b"),
          "--keys", "3:right,8:left"])
    (a,), (b,) = (list((tmp_path / name).glob("*.svg")) for name in "ab")
    assert braille(a) == braille(b) != ""
    capsys.readouterr()


def test_world_b_inputs_replay_where_there_is_a_world_b(tmp_path, capsys):
    """Launched in compare mode, or after a 'compare on' line, B's inputs are fine."""
    path = tmp_path / "b.inputs"
    path.write_text("1 B param damping 0.5\n")
    main(["record", "--frames", "3", "--every", "3", "--out", str(tmp_path / "a"), "--inputs", str(path),
          "--compare", "gravity=5"])
    path.write_text("1 compare on\n2 B param damping 0.5\n")
    main(["record", "--frames", "3", "--every", "3", "--out", str(tmp_path / "b"), "--inputs", str(path)])
    capsys.readouterr()
    for name in "ab":
        (shot,) = (tmp_path / name).glob("*.svg")
        assert "B 0.50" in svg_text(shot)


def test_a_recorded_replay_shows_the_parameters_in_force_while_inputs_still_wait(tmp_path, capsys):
    """A kick waiting for frame 50 must not keep the panel on the square's values
    when the file switched to the cloth at frame 1."""
    path = tmp_path / "hand.inputs"
    path.write_text("1 reset all\n1 scene cloth\n50 kick right\n")
    main(["record", "--frames", "10", "--every", "10", "--out", str(tmp_path / "a"), "--inputs", str(path)])
    main(["record", "--scene", "cloth", "--frames", "10", "--every", "10", "--out", str(tmp_path / "b")])
    capsys.readouterr()
    (replayed,), (launched,) = (list((tmp_path / name).glob("*.svg")) for name in "ab")
    def panel(path: Path) -> list[str]:
        return re.findall(r"│([a-z]+)[━─●]+([\d.]+)│", "".join(svg_text(path).split()))

    assert ("tear", "0.90") in panel(replayed)  # the cloth's, not the square's 0.00
    assert panel(replayed) == panel(launched) and len(panel(launched)) >= 10


def test_record_in_compare_mode_shows_both_worlds(tmp_path, capsys):
    preset = tmp_path / "soft.toml"
    preset.write_text("gravity = 5\n")
    main(["record", "--scene", "square", "--frames", "8", "--every", "8", "--out", str(tmp_path),
          "--compare-params", str(preset), "--compare", "damping=0.5", "--keys", "2:right"])
    (shot,) = tmp_path.glob("*.svg")
    text = svg_text(shot)
    assert "divergence" in text and "parameters · world A" in text
    assert "B 5" in text and "B 0.50" in text  # the panel shows B's differing values


def test_record_in_compare_mode_takes_the_stacked_size_the_app_takes(tmp_path, capsys):
    # 80x50 was refused, naming only the side-by-side 124x27.
    main(["record", "--scene", "square", "--frames", "2", "--every", "2", "--size", "80x50", "--out", str(tmp_path),
          "--compare", "damping=0.5"])
    (shot,) = tmp_path.glob("*.svg")
    text = svg_text(shot)
    assert "divergence" in text and "too small" not in text and "at least" not in text
    with pytest.raises(SystemExit) as exit_info:
        main(["record", "--frames", "2", "--size", "100x40", "--out", str(tmp_path / "x"), "--compare", "damping=0.5"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "at least 124x27" in err and "or 80x50" in err and "got 100x40" in err


@pytest.mark.parametrize(("text", "fragments"), [
    ("3 kick right\n4 jump\n", ["line 2", "unknown input 'jump'", "kick left|right|up"]),
    ("x kick right\n", ["line 1", "bad frame number 'x'"]),
    ("5 kick right\n2 kick left\n", ["line 2", "frame order"]),
    ("1 param damping 7\n", ["line 1", "damping must be from 0.00 to 1.00"]),
    ("1 B kick right\n", ["line 1", "cannot come from one"]),
    ("1 compare sideways\n", ["line 1", "compare on|off A|off B"]),
    ("2 compare on\n3 compare off A\n4 B param damping 0.9\n",
     ["'4 B param damping 0.9' is for world B", "only world A", "'compare on' line before it"]),
], ids=["unknown", "bad-frame", "order", "out-of-range", "kick-from-one-world", "bad-compare", "b-without-compare"])
@pytest.mark.parametrize("command", [[], ["record", "--frames", "5", "--out", "OUT"],
                                     ["sweep", "--frames", "5", "--vary", "damping=0.9", "--out", "OUT/s.svg"]],
                         ids=["app", "record", "sweep"])
def test_a_bad_inputs_file_exits_2_naming_the_line(tmp_path, capsys, monkeypatch, text, fragments, command):
    monkeypatch.setattr(VerletApp, "run", lambda self: pytest.fail("the app must not start"))
    path = tmp_path / "bad.inputs"
    path.write_text(text)
    argv = [part.replace("OUT", str(tmp_path / "out")) for part in command]
    with pytest.raises(SystemExit) as exit_info:
        main([*argv, "--inputs", str(path)])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("verlet-tui: error: argument --inputs: ") and err.count("\n") == 1
    for fragment in fragments:
        assert fragment in err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(("argv", "fragment"), [
    (["--inputs-only"], "--inputs-only: needs --inputs FILE"),
    (["--inputs", "/nonexistent/x.inputs"], "--inputs: cannot read /nonexistent/x.inputs"),
    (["--compare", "damping"], "--compare: must be NAME=VALUE"),
    (["--compare", "dampin=0.5"], "--compare: unknown parameter 'dampin' (did you mean 'damping'?); choose from damping"),
    (["--compare", "damping=5"], "--compare: damping must be from 0.00 to 1.00, got '5'"),
    (["--compare", "damping=0.5", "--compare", "damping=0.6"], "--compare: damping is given twice"),
    (["--scene", "rope", "--compare-params", "PRESET"], "is for the cloth scene, and world A shows rope"),
    (["--record-inputs", "PRESET/x.inputs"], "--record-inputs: cannot create"),
    (["--record-inputs", "FOLDER"], "--record-inputs: cannot write"),
], ids=["only-without-file", "missing-file", "no-equals", "unknown", "out-of-range", "twice", "other-scene",
        "file-as-folder", "a-folder"])
def test_bad_replay_and_compare_flags_exit_2(tmp_path, capsys, monkeypatch, argv, fragment):
    monkeypatch.setattr(VerletApp, "run", lambda self: pytest.fail("the app must not start"))
    preset = tmp_path / "cloth.toml"
    preset.write_text('scene = "cloth"\n')
    with pytest.raises(SystemExit) as exit_info:
        main([part.replace("PRESET", str(preset)).replace("FOLDER", str(tmp_path)) for part in argv])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1


# -- sweeps replay the hand ------------------------------------------------------------------


def test_a_sweep_presses_keys_and_replays_inputs_in_every_combination(tmp_path, capsys):
    common = ["sweep", "--scene", "square", "--vary", "damping=0.9,0.99", "--frames", "20"]
    main([*common, "--out", str(tmp_path / "still.svg"), "--csv", str(tmp_path / "still.csv")])
    main([*common, "--out", str(tmp_path / "keys.svg"), "--csv", str(tmp_path / "keys.csv"), "--keys", "5:right,9:up"])
    hand = tmp_path / "hand.inputs"
    hand.write_text("1 param damping 0.1\n5 kick right\n7 pause\n9 kick up\n")
    main([*common, "--out", str(tmp_path / "file.svg"), "--csv", str(tmp_path / "file.csv"), "--inputs", str(hand)])
    capsys.readouterr()
    still, keys, file = ((tmp_path / f"{name}.csv").read_text() for name in ("still", "keys", "file"))
    assert keys != still
    # the file's parameter change and pause are not replayed: only the hand
    assert file == keys
    assert (tmp_path / "file.svg").read_text() == (tmp_path / "keys.svg").read_text()


def test_the_app_record_and_sweep_take_the_same_scene_keys():
    """0 is the tenth scene in the app; a recording and a sweep spell it the same."""
    from app.recorder import KNOWN_KEYS
    from app.sweep import key_inputs
    from physics import SCENES

    app_keys = {binding.key: binding.action for binding in VerletApp.BINDINGS if binding.action.startswith("scene(")}
    assert len(app_keys) == min(len(SCENES), 10) and "0" in app_keys and "10" not in app_keys
    for key, action in app_keys.items():
        assert key in KNOWN_KEYS
        (stamped,) = key_inputs(f"3:{key}", 5)
        assert action == f"scene({stamped.input.name!r})"


def test_a_sweep_refuses_unknown_keys_and_compare_mode(tmp_path, capsys):
    for extra, fragment in ((["--keys", "3:space"], "KEY one of left, right, up, r, 1"),
                            (["--keys", "99:right"], "FRAME from 1 to 20"),
                            (["--compare", "damping=0.5"], "compare mode is for the app and record")):
        with pytest.raises(SystemExit) as exit_info:
            main([*extra[:0], *(["--compare", "damping=0.5"] if extra[0] == "--compare" else []),
                  "sweep", "--vary", "damping=0.9", "--frames", "20", "--out", str(tmp_path / "s.svg"),
                  *([] if extra[0] == "--compare" else extra)])
        assert exit_info.value.code == 2
        assert fragment in capsys.readouterr().err
    assert Restart().physical


def test_the_readmes_example_inputs_file_reads_and_replays():
    from app.inputs import read

    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")
    start = readme.index("# verlet-tui inputs:")
    inputs = read(readme[start:readme.index("```", start)], "README")
    assert len(inputs) == 12
    loop = replayed(inputs, 80)
    assert len(loop.sessions) == 2 and loop.sessions[1].params.damping == 0.9


async def test_a_compare_session_with_an_undo_replays_both_worlds_bit_for_bit(tmp_path):
    app = VerletApp(Launch("cloth", {}, "braille", (40, 20), compare={"iterations": 4}), realtime=False)
    path = tmp_path / "compare.inputs"
    async with app.run_test(size=(130, 30)) as pilot:
        for frame in range(1, 61):
            if frame in (5, 33):
                await pilot.press("right")
            if frame == 10:  # a drag on B's canvas: the same point in both
                await pilot.mouse_down("#canvas-b", offset=(20, 4))
            if frame == 14:
                await pilot.hover("#canvas-b", offset=(30, 12))
            if frame == 17:
                await pilot.mouse_up("#canvas-b", offset=(30, 12))
            if frame == 20:  # B's panel: two slider steps, and the second undone
                app.query_one("#slider-gravity").focus()
                await pilot.press("left", "left", "ctrl+z", "escape")
            if frame == 40:
                hits = [hit async for hit in VerletCommands(app.screen).search("Compare: copy B → A")]
                max(hits, key=lambda hit: hit.score).command()
            app.advance()
        live = [session.world.positions() for session in app.loop.sessions]
        params = [session.params for session in app.loop.sessions]
        assert [(p.gravity, p.iterations) for p in params] == [(19.0, 4), (19.0, 4)]
        app.save_inputs(path)
    words = [stamped.input.text() for stamped in read_file(path)]
    assert "B choose gravity=19.0 iterations=4" in words and "copy B" in words  # the undo, from B's panel
    loop = replayed(read_file(path), 60)
    assert [session.params for session in loop.sessions] == params
    assert [session.world.positions() for session in loop.sessions] == live
    assert live[0] != live[1]


def test_record_inputs_only_replays_the_hand_under_the_command_lines_constants(tmp_path, capsys):
    path = tmp_path / "hand.inputs"
    path.write_text("1 param gravity 5.0\n3 kick right\n8 kick up\n")
    common = ["record", "--scene", "square", "--frames", "12", "--every", "12", "--gravity", "40"]
    main([*common, "--out", str(tmp_path / "only"), "--inputs", str(path), "--inputs-only"])
    main([*common, "--out", str(tmp_path / "keys"), "--keys", "3:right,8:up"])
    main([*common, "--out", str(tmp_path / "all"), "--inputs", str(path)])
    only, keys, everything = (braille(next((tmp_path / name).glob("*.svg"))) for name in ("only", "keys", "all"))
    assert only == keys != ""           # the hand alone, at gravity 40
    assert everything != only           # the recorded gravity 5 as well
    capsys.readouterr()
