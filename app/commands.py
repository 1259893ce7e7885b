"""Command palette entries: scenes, styles, presets, exports (the app adds Keys and Screenshot)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from functools import partial
from pathlib import Path

from textual.command import DiscoveryHit, Hit, Hits, Provider

from physics import SCENES

from .export import FORMATS
from .render import STYLES


_NO_PRESETS = ("No *.toml preset in {}: `e` saves one here, and `verlet-tui --params FILE` "
               "starts with one from anywhere.")


class VerletCommands(Provider):
    """Everything the keys do that benefits from a name, plus loading presets
    (the `*.toml` files in the current folder)."""

    def _commands(self) -> Iterator[tuple[str, Callable[[], object], str]]:
        app = self.app
        for name, scene in SCENES.items():
            yield f"Scene: {name}", partial(app.switch_scene, name), scene.description
        for style in STYLES:
            yield f"Style: {style}", partial(setattr, app, "style_name", style), f"Draw the world in {style} style"
        yield "Export parameters", app.action_export_params, "Write the current parameters to a TOML preset"
        for key, language in FORMATS.items():
            yield (f"Export as {language.LABEL} program", partial(app.export_program, key),
                   f"Write the scene with these parameters as a standalone {language.LABEL} program")
        found = [path for path in sorted(Path.cwd().glob("*.toml")) if path.name != "pyproject.toml"]
        for path in found:
            yield f"Load preset: {path.name}", partial(app.load_preset, path), str(path)
        if not found:
            # Else a search for "load" finds nothing and does not say why.
            yield ("Load preset: none here", partial(app.notify, _NO_PRESETS.format(Path.cwd()), title="No presets"),
                   f"No *.toml preset in {Path.cwd()}")
        yield "Reset all parameters", app.action_reset_all, "Back to the scene's defaults"
        yield "Undo parameter change", app.action_undo, "Take back the last parameter change (ctrl+z)"
        yield "Redo parameter change", app.action_redo, "Make the undone change again (ctrl+y)"
        if app.comparing:
            yield "Compare mode: leave", app.action_toggle_compare, "Back to one world, the one being edited"
            yield "Compare: copy A → B", partial(app.copy_params, 0), "World B takes A's parameters"
            yield "Compare: copy B → A", partial(app.copy_params, 1), "World A takes B's parameters"
            yield "Compare: swap A and B", app.swap_worlds, "A and B change places, worlds and parameters"
            yield "Compare: edit the other world", app.action_edit_other, "The panel edits A or B"
        else:
            yield "Compare mode: enter", app.action_toggle_compare, "World B beside A, in lockstep, to tune against"
        yield "Save inputs", app.save_inputs, "Every input so far, to replay: verlet-tui --inputs FILE"
        yield "Profile", app.action_toggle_profile, "Milliseconds of each phase of a frame, the real-time factor and CPU (p)"

    async def discover(self) -> Hits:
        for title, callback, help_text in self._commands():
            yield DiscoveryHit(title, callback, help=help_text)

    async def search(self, query: str) -> Hits:
        matcher = self.matcher(query)
        for title, callback, help_text in self._commands():
            score = matcher.match(title)
            if score > 0:
                yield Hit(score, matcher.highlight(title), callback, help=help_text)
