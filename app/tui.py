"""The Textual app: canvas, parameter panel, readout, keys, mouse, palette."""

from __future__ import annotations

import time
from datetime import datetime
from pathlib import Path
from typing import ClassVar

from textual import events, on
from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Horizontal, Vertical
from textual.geometry import Size
from textual.reactive import reactive
from textual.widgets import Footer, Static

from physics import SCENES

from . import export, presets
from .launch import FRAME_RATE, Launch
from .commands import VerletCommands
from .render import STYLES, render_rows
from .session import Session
from .widgets.canvas import Canvas
from .widgets.export_chooser import ExportChooser
from .widgets.param_panel import ParamPanel
from .widgets.param_row import ParamRow
from .widgets.readout import Readout

READOUT_RATE = 4
PANEL_WIDTH = 40
GRAB_RADIUS = 2.5  # cells: near enough to a point to pick it up


def needed_size(world_size: tuple[int, int]) -> tuple[int, int]:
    """The smallest terminal that shows a world of this size, panel and all."""
    width, height = world_size
    return width + PANEL_WIDTH, height + 4  # readout (3) and footer (1)


class VerletApp(App):
    CSS_PATH = "app.tcss"
    TITLE = "verlet-tui"
    COMMANDS = App.COMMANDS | {VerletCommands}

    paused: reactive[bool] = reactive(False, init=False)
    style_name: reactive[str] = reactive(STYLES[0], init=False)

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("space", "toggle_pause", "pause"),
        Binding("full_stop", "step_once", "step"),
        Binding("r", "restart", "reset"),
        Binding("v", "cycle_style", "style"),
        Binding("s", "screenshot", "svg"),
        Binding("e", "export", "export", show=False),
        Binding("D", "reset_all", "defaults", show=False),
        Binding("escape", "focus_canvas", "canvas", show=False),
        Binding("q", "quit", "quit"),
        Binding("ctrl+c", "quit", "quit", show=False, priority=True),
        *(Binding(str(n), f"scene({n})", f"scene {name}", show=False)
          for n, name in enumerate(SCENES, start=1)),
    ]

    def __init__(self, launch: Launch | None = None, *, screenshot_dir: Path = Path("screenshots"),
                 realtime: bool = True) -> None:
        super().__init__()
        launch = launch or Launch("square", {}, STYLES[0], (40, 20))
        self.session = Session(launch.scene, launch.overrides, launch.world_size)
        self.set_reactive(VerletApp.style_name, launch.style)
        self.screenshot_dir = screenshot_dir
        # Recording and snapshot tests step frames themselves, so that what
        # they capture does not depend on the wall clock.
        self.realtime = realtime
        self._last_readout = (time.perf_counter(), 0)

    # -- layout ---------------------------------------------------------------

    def compose(self) -> ComposeResult:
        with Horizontal(id="main"):
            with Vertical(id="left"):
                yield Canvas(self.session.world_size, id="canvas")
                yield Readout(id="readout")
            yield ParamPanel(self.session.params, id="panel")
        yield Static(id="too-small")
        yield Footer()

    @property
    def canvas(self) -> Canvas:
        return self.query_one(Canvas)

    @property
    def readout(self) -> Readout:
        return self.query_one(Readout)

    @property
    def needed_size(self) -> tuple[int, int]:
        return needed_size(self.session.world_size)

    def on_mount(self) -> None:
        self.canvas.focus()
        self._sync_panel()
        self._draw()
        self._update_readout()
        if self.realtime:
            self._frame_timer = self.set_interval(1 / FRAME_RATE, self._tick)
            self._readout_timer = self.set_interval(1 / READOUT_RATE, self._update_readout)
        self._check_size(self.size)

    def on_resize(self, event: events.Resize) -> None:
        # The event carries the new size; self.size is still the old one here.
        self._check_size(event.size)

    def _check_size(self, size: Size) -> None:
        need_w, need_h = self.needed_size
        small = size.width < need_w or size.height < need_h
        self.screen.set_class(small, "-too-small")
        if small:
            self.query_one("#too-small", Static).update(
                f"verlet-tui needs a terminal of at least {need_w}×{need_h}; "
                f"this one is {size.width}×{size.height}.\n"
                "Make it larger to carry on (q quits)."
            )

    # -- the loop ---------------------------------------------------------------

    def _tick(self) -> None:
        if not self.paused:
            self.advance()

    def advance(self) -> None:
        """One physics frame, then repaint."""
        if not self.session.step():
            self.notify("The simulation went non-finite, so the scene was reset.",
                        title="Scene reset", severity="warning")
            self.readout.clear_history()
        self._draw()
        if not self.realtime:
            self._update_readout()

    def _draw(self) -> None:
        self.canvas.show(render_rows(self.session.world, self.style_name))

    def _update_readout(self) -> None:
        readout = self.readout
        if self.realtime:
            now, painted = time.perf_counter(), self.canvas.frames_painted
            then, painted_then = self._last_readout
            if now > then and not self.paused:
                readout.fps = (painted - painted_then) / (now - then)
            self._last_readout = (now, painted)
        readout.frame = self.session.world.frame
        if self.realtime:
            readout.physics_ms = self.session.physics_ms
        readout.metrics = self.session.metrics()
        readout.paused = self.paused
        self.query_one(ParamPanel).border_subtitle = f"{self.session.scene} · {self.style_name}"

    def _sync_panel(self) -> None:
        self.query_one(ParamPanel).show(self.session.params, self.session.defaults, self.session.overrides)

    # -- actions ----------------------------------------------------------------

    def action_kick(self, direction: int) -> None:
        self.session.world.kick(direction)

    def action_kick_up(self) -> None:
        self.session.world.kick(-1, vertical=True)

    def action_toggle_pause(self) -> None:
        self.paused = not self.paused

    def watch_paused(self, paused: bool) -> None:
        self.refresh_bindings()
        if self.realtime:
            # Paused, nothing ticks at all: no CPU spent on an unchanging picture.
            for timer in (self._frame_timer, self._readout_timer):
                timer.pause() if paused else timer.resume()
            self._last_readout = (time.perf_counter(), self.canvas.frames_painted)
        self._update_readout()

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        # Stepping one frame only makes sense (and is only offered) while paused.
        return self.paused if action == "step_once" else True

    def action_step_once(self) -> None:
        self.advance()
        self._update_readout()

    def action_restart(self) -> None:
        self.session.restart()
        self.readout.clear_history()
        self._draw()
        self._update_readout()

    def action_scene(self, number: int) -> None:
        names = list(SCENES)
        if 1 <= number <= len(names):
            self.switch_scene(names[number - 1])

    def switch_scene(self, name: str) -> None:
        self.session.switch_scene(name)
        self._sync_panel()
        self.readout.clear_history()
        self._draw()
        self._update_readout()
        self.notify(SCENES[name].description, title=f"Scene: {name}", timeout=3)

    def action_cycle_style(self) -> None:
        self.style_name = STYLES[(STYLES.index(self.style_name) + 1) % len(STYLES)]

    def watch_style_name(self) -> None:
        self._draw()
        self._update_readout()

    def action_focus_canvas(self) -> None:
        self.canvas.focus()

    def action_reset_all(self) -> None:
        self.session.reset_all()
        self._sync_panel()
        self.notify("Every parameter is back to the scene's default.", timeout=3)

    def action_screenshot(self) -> None:
        path = self._stamped_path(self.screenshot_dir, "svg")
        try:
            self.screenshot_dir.mkdir(parents=True, exist_ok=True)
            self.save_screenshot(path.name, str(path.parent))
        except OSError as error:
            self.notify(f"Could not save the screenshot in {self.screenshot_dir}: {error.strerror or error}",
                        title="Screenshot failed", severity="error")
            return
        self.notify(str(path), title="Screenshot saved")

    def action_export_params(self) -> None:
        path = self._stamped_path(Path.cwd(), "toml")
        try:
            presets.save(path, self.session.params, self.session.scene, self.style_name)
        except OSError as error:
            self.notify(f"Could not write {path}: {error.strerror or error}",
                        title="Export failed", severity="error")
            return
        self.notify(str(path), title="Parameters exported")

    def action_export(self) -> None:
        """Ask how: a TOML preset, or a program in one of the export formats."""
        choices = {"toml": "TOML preset", **{key: module.LABEL for key, module in export.FORMATS.items()}}
        self.push_screen(ExportChooser(choices), self._export_as)

    def _export_as(self, fmt: str | None) -> None:
        if fmt == "toml":
            self.action_export_params()
        elif fmt is not None:
            self.export_program(fmt)

    def export_program(self, fmt: str) -> None:
        """The scene with the parameters in force, as a standalone program in cwd."""
        session = self.session
        language = export.FORMATS[fmt]
        path = self._stamped_path(Path.cwd(), language.SUFFIX)
        try:
            path.write_text(export.export(session.scene, session.params, fmt, session.world_size),
                            encoding="utf-8")
        except export.ExportError as error:
            self.notify(str(error), title="Export refused", severity="error")
            return
        except OSError as error:
            self.notify(f"Could not write {path}: {error.strerror or error}",
                        title="Export failed", severity="error")
            return
        run = language.RUN.format(path=path.name, exe=path.with_suffix(".exe").name)
        self.notify(f"{path}\nRun it: {run}", title=f"{language.LABEL} program exported")

    def load_preset(self, path: Path) -> None:
        """Apply a preset file, all or nothing: a bad one changes nothing."""
        try:
            preset = presets.load(path)
            if preset.scene and preset.scene != self.session.scene:
                self.session.switch_scene(preset.scene)
            self.session.update(preset.params)
        except (presets.PresetError, ValueError) as error:
            self.notify(str(error), title="Preset not loaded", severity="error")
            return
        self._sync_panel()
        self._draw()
        self._update_readout()
        if preset.style:
            self.style_name = preset.style
        self.notify(str(path), title="Preset loaded")

    def _stamped_path(self, folder: Path, suffix: str) -> Path:
        """verlet-<scene>-<date>-<time>.<suffix>, sortable, never overwriting."""
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
        path = folder / f"verlet-{self.session.scene}-{stamp}.{suffix}"
        count = 2
        while path.exists():
            path = folder / f"verlet-{self.session.scene}-{stamp}-{count}.{suffix}"
            count += 1
        return path

    # -- routed input -------------------------------------------------------------

    @on(ParamRow.Changed)
    def _param_changed(self, event: ParamRow.Changed) -> None:
        self.session.set_param(event.name, event.value)

    @on(ParamRow.Reset)
    def _param_reset(self, event: ParamRow.Reset) -> None:
        self.session.reset_param(event.name)
        self._sync_panel()

    @on(Canvas.Pressed)
    def _canvas_pressed(self, event: Canvas.Pressed) -> None:
        world = self.session.world
        nearest = world.nearest_point(event.x, event.y, GRAB_RADIUS)
        if nearest is None:
            return
        if event.button == 1:
            world.grab(nearest)
            world.drag_to(event.x, event.y)
        elif event.button == 3:
            world.set_pinned(nearest, not world.pinned(nearest))
        self._draw()

    @on(Canvas.Dragged)
    def _canvas_dragged(self, event: Canvas.Dragged) -> None:
        world = self.session.world
        world.drag_to(event.x, event.y)
        if self.paused:
            world.place_held()
            self._draw()

    @on(Canvas.Released)
    def _canvas_released(self) -> None:
        self.session.world.release()
        self._draw()
