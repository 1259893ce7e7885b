"""Undo and redo in compare mode (issue 12, item 1): a change to A or to B,
the palette's copy A → B / B → A and swap, each undone and redone with
ctrl+z / ctrl+y, each step restoring the right world's parameters, the
panel's title showing the place in the history.

`realtime=False`: nothing moves unless a test calls `app.advance()`.
"""

from __future__ import annotations

from app.commands import VerletCommands
from app.launch import Launch
from app.tui import VerletApp
from app.widgets.param_panel import ParamPanel
from app.widgets.slider import Slider
from test_instrument import redo, undo  # ctrl+z / ctrl+y pressed, and the app caught up

WIDE = (130, 30)


def make_app(scene: str = "square", compare: dict | None = None) -> VerletApp:
    return VerletApp(Launch(scene, {}, "braille", (40, 20), compare=compare), realtime=False)


def params(app: VerletApp) -> list:
    """Each world's parameters, checked against what its World runs with."""
    for session in app.loop.sessions:
        assert session.world.params == session.params
    return [session.params for session in app.loop.sessions]


def title(app: VerletApp) -> str:
    return app.query_one(ParamPanel).border_title


async def palette(app: VerletApp, command: str) -> None:
    hits = [hit async for hit in VerletCommands(app.screen).search(command)]
    best = max(hits, key=lambda hit: hit.score)
    assert best.text == command
    best.command()


async def press_slider(app: VerletApp, pilot, name: str, *keys: str) -> None:
    app.query_one(f"#slider-{name}", Slider).focus()
    await pilot.pause()
    await pilot.press(*keys)
    await pilot.pause()


async def test_changes_to_a_and_to_b_are_undone_and_redone_in_their_own_world(tmp_path):
    preset = tmp_path / "soft.toml"
    preset.write_text("gravity = 5.0\ntear = 0.5\n")
    app = make_app()
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c")
        states = [params(app)]
        await press_slider(app, pilot, "gravity", "right")      # A: a slider key
        states.append(params(app))
        app.action_edit_other()                                 # the panel edits B
        await press_slider(app, pilot, "damping", "left")       # B: a slider key
        states.append(params(app))
        app.load_preset(preset)                                 # B: a preset
        await pilot.pause()
        states.append(params(app))
        await press_slider(app, pilot, "gravity", "D")          # B: reset all
        states.append(params(app))
        assert [(a.gravity, b.gravity) for a, b in states] == [(20, 20), (21, 20), (21, 20), (21, 5), (21, 20)]
        assert [(a.damping, b.damping) for a, b in states] == [(0.99, 0.99), (0.99, 0.99), (0.99, 0.98),
                                                               (0.99, 0.98), (0.99, 0.99)]
        assert [b.tear for _, b in states] == [0.0, 0.0, 0.0, 0.5, 0.0]
        assert title(app) == "parameters · world B · undo 4/4"
        for step in range(3, -1, -1):
            await undo(pilot)
            assert params(app) == states[step]
            assert title(app) == f"parameters · world B · undo {step}/4"
        await undo(pilot)
        assert "Nothing to undo" in list(app._notifications)[-1].message
        for step in range(1, 5):
            await redo(pilot)
            assert params(app) == states[step]
            assert title(app) == f"parameters · world B · undo {step}/4"
        await redo(pilot)
        assert "Nothing to redo" in list(app._notifications)[-1].message


async def test_one_press_of_two_is_undone_alone_in_world_b():
    app = make_app()
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c", "b")
        await press_slider(app, pilot, "damping", "left", "left")
        assert [p.damping for p in params(app)] == [0.99, 0.97]
        await undo(pilot)
        assert [p.damping for p in params(app)] == [0.99, 0.98]
        await undo(pilot)
        assert [p.damping for p in params(app)] == [0.99, 0.99]
        await redo(pilot, 2)
        assert [p.damping for p in params(app)] == [0.99, 0.97]


async def test_copy_a_to_b_and_b_to_a_are_undone_and_redone():
    app = make_app(compare={"damping": 0.9})
    async with app.run_test(size=WIDE) as pilot:
        await palette(app, "Compare: copy A → B")
        await pilot.pause()
        assert [p.damping for p in params(app)] == [0.99, 0.99]
        await undo(pilot)
        assert [p.damping for p in params(app)] == [0.99, 0.9]
        assert app.loop.sessions[1].overrides == {"damping": 0.9}
        await redo(pilot)
        assert [p.damping for p in params(app)] == [0.99, 0.99]
        await undo(pilot)
        await palette(app, "Compare: copy B → A")
        await pilot.pause()
        assert [p.damping for p in params(app)] == [0.9, 0.9]
        assert app.history.describe() == "undo 1/1"  # the new change dropped the undone copy
        await undo(pilot)
        assert [p.damping for p in params(app)] == [0.99, 0.9]
        assert app.loop.sessions[0].overrides == {}
        await redo(pilot)
        assert [p.damping for p in params(app)] == [0.9, 0.9]


async def test_swap_is_undone_by_swapping_back_worlds_and_parameters():
    app = make_app(compare={"gravity": 5.0})
    async with app.run_test(size=WIDE) as pilot:
        for _ in range(12):
            app.advance()
        a, b = app.loop.sessions
        before = [a.world.positions(), b.world.positions()]
        assert before[0] != before[1]
        await palette(app, "Compare: swap A and B")
        await pilot.pause()
        assert [p.gravity for p in params(app)] == [5.0, 20.0]
        assert app.loop.sessions == [b, a]
        await undo(pilot)
        assert [p.gravity for p in params(app)] == [20.0, 5.0]
        assert app.loop.sessions == [a, b]
        assert [a.world.positions(), b.world.positions()] == before
        await redo(pilot)
        assert [p.gravity for p in params(app)] == [5.0, 20.0]
        assert app.loop.sessions == [b, a]
        # Undo's swap is not a change of its own: the history is still one step.
        assert app.history.describe() == "undo 1/1"


async def test_undo_reaches_back_past_entering_and_leaving_compare_mode():
    app = make_app()
    async with app.run_test(size=WIDE) as pilot:
        await press_slider(app, pilot, "gravity", "right")      # one world: 21
        app.canvas.focus()
        await pilot.press("c", "b")
        await press_slider(app, pilot, "damping", "left")       # B: 0.98
        assert [(p.gravity, p.damping) for p in params(app)] == [(21, 0.99), (21, 0.98)]
        assert app.history.describe() == "undo 2/2"
        await undo(pilot, 2)  # B's change, then the one from before B was there: A's alone
        assert [(p.gravity, p.damping) for p in params(app)] == [(20, 0.99), (21, 0.99)]
        await redo(pilot, 2)
        app.canvas.focus()
        await pilot.press("c")                                  # leave, keeping B
        assert not app.comparing and params(app)[0].damping == 0.98
        assert title(app) == "parameters · undo 2/2"
        await undo(pilot)
        assert (params(app)[0].gravity, params(app)[0].damping) == (21, 0.99)
        await undo(pilot)
        assert (params(app)[0].gravity, params(app)[0].damping) == (20, 0.99)


async def test_undo_and_redo_are_offered_while_comparing():
    app = make_app()
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c")
        footer = {binding.key: binding.description for (_, binding, enabled, _) in
                  app.active_bindings.values() if enabled}
        assert footer["ctrl+z"] == "undo" and footer["ctrl+y"] == "redo"
        await undo(pilot)
        assert "Nothing to undo" in list(app._notifications)[-1].message


async def test_an_undo_says_what_it_put_back_in_which_world():
    app = make_app("pile")
    async with app.run_test(size=WIDE) as pilot:
        await pilot.press("c")
        app.action_edit_other()
        await press_slider(app, pilot, "self_collision", "right")     # B: 0 → 1
        await undo(pilot)
        await redo(pilot)
        messages = [str(n.message) for n in app._notifications]
        assert "Undid: B self collision 1 → 0" in messages
        assert "Redid: B self collision 0 → 1" in messages
