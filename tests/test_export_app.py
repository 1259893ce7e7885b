"""Export as code from the app (issue 12, item 6): `e` opens a chooser of TOML
preset, Python, JavaScript and C#; the palette has an entry per language. The
program written is the scene with the parameters in force."""

from __future__ import annotations

import subprocess
import sys

from app import export as exporter
from app.commands import VerletCommands
from app.launch import Launch
from app.tui import VerletApp
from app.widgets.export_chooser import ExportChooser
from physics import SCENES

SIZE = (80, 24)


def make_app(scene: str, overrides: dict | None = None) -> VerletApp:
    return VerletApp(Launch(scene, dict(overrides or {}), "braille", (40, 20)), realtime=False)


def messages(app: VerletApp, severity: str) -> list[str]:
    return [str(n.message) for n in app._notifications if n.severity == severity]


async def test_e_offers_every_format_and_writes_the_chosen_program(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app("rope", {"gravity": 33.0})
    async with app.run_test(size=SIZE) as pilot:
        app.advance()  # what is exported is the scene from its start, not this frame
        await pilot.press("e")
        assert isinstance(app.screen, ExportChooser)
        labels = [str(option.prompt) for option in app.screen.query_one("#export-chooser").options]
        assert labels == ["TOML preset", "Python", "JavaScript", "C#"]
        assert not any(option.disabled for option in app.screen.query_one("#export-chooser").options)
        assert not app.screen.query("#export-refused")
        assert "esc cancels" in app.screen.query_one("#export-chooser").border_subtitle
        await pilot.press("down", "enter")
        await pilot.pause()
        assert not isinstance(app.screen, ExportChooser)
        files = list(tmp_path.glob("verlet-rope-*.py"))
        assert len(files) == 1
        assert files[0].read_text() == exporter.export("rope", app.session.params, "python")
        assert any(files[0].name in text and "--print 300" in text for text in messages(app, "information"))
    printed = subprocess.run([sys.executable, str(files[0]), "--print", "3"], capture_output=True,
                             text=True, check=True).stdout.splitlines()
    world = SCENES["rope"](SCENES["rope"].params().replace(gravity=33.0))
    for line in printed:
        world.step()
        assert [float(t) for t in line.split()] == [v for xy in zip(world.xs, world.ys) for v in xy]


async def test_escape_leaves_the_chooser_writing_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app("square")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("e")
        await pilot.pause()
        # The chooser says how to leave it, whole: a modal screen has no footer.
        assert "enter chooses · esc cancels" in app.export_screenshot().replace("&#160;", " ")
        await pilot.press("escape")
        await pilot.pause()
        assert not isinstance(app.screen, ExportChooser)
        assert list(tmp_path.iterdir()) == []


async def test_palette_exports_each_language(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app("rope")
    async with app.run_test(size=SIZE) as pilot:
        provider = VerletCommands(app.screen)
        for fmt, label in (("python", "Python"), ("javascript", "JavaScript"), ("csharp", "C#")):
            hits = [hit async for hit in provider.search(f"Export as {label} program")]
            best = max(hits, key=lambda hit: hit.score)
            assert str(best.text) == f"Export as {label} program"
            best.command()
            await pilot.pause()
            suffix = exporter.FORMATS[fmt].SUFFIX
            files = list(tmp_path.glob(f"verlet-rope-*.{suffix}"))
            assert len(files) == 1, fmt
            assert files[0].read_text() == exporter.export("rope", app.session.params, fmt)


async def test_a_refused_export_notifies_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app("cloth")     # it tears, with collisions on: its pieces would collide
    async with app.run_test(size=SIZE) as pilot:
        app.export_program("javascript")
        await pilot.pause()
        assert any("tear" in text and "collisions" in text and "cannot express" in text
                   for text in messages(app, "error"))
        assert list(tmp_path.iterdir()) == []


async def test_an_export_in_compare_mode_says_which_world_it_took(tmp_path, monkeypatch):
    # It took the world the panel edits, B here, and said only "Parameters
    # exported" (a newcomer's report).
    monkeypatch.chdir(tmp_path)
    app = VerletApp(Launch("square", {}, "braille", (40, 20), compare={"gravity": 30.0}), realtime=False)
    async with app.run_test(size=(130, 30)) as pilot:
        await pilot.press("b")
        await pilot.pause()
        app.action_export_params()
        app.export_program("python")
        await pilot.pause()
        titles = [n.title for n in app._notifications]
        assert "Parameters of world B exported" in titles
        assert "Python program of world B exported" in titles
        (preset,) = tmp_path.glob("*.toml")
        assert "gravity = 30" in preset.read_text()


async def test_the_chooser_greys_out_the_programs_a_scene_cannot_be_written_as_and_says_why(tmp_path, monkeypatch):
    # Offered, they were refused only once chosen (every contact scene).
    monkeypatch.chdir(tmp_path)
    app = make_app("ramp")
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("e")
        await pilot.pause()
        options = app.screen.query_one("#export-chooser").options
        assert [(option.id, option.disabled) for option in options] == \
            [("toml", False), ("python", True), ("javascript", True), ("csharp", True)]
        reason = str(app.screen.query_one("#export-refused").render())
        assert "segment obstacles" in reason and "cannot express" in reason
        await pilot.press("down", "enter")     # down skips the greyed out: the preset is still chosen
        await pilot.pause()
        assert not isinstance(app.screen, ExportChooser)
        assert [path.suffix for path in tmp_path.iterdir()] == [".toml"]
