"""The Textual app: canvas, parameter panel, readout, keys, mouse, palette.

A worker thread runs the frame loop (`app/loop.py`): it owns the world,
applies the queued inputs at each frame's start, steps and renders rows, and
hands finished frames over; this, the UI thread, only turns keys and the
mouse into inputs (`app/inputs.py`) and paints. Anything that changes a world
goes through `VerletApp.submit`.
"""

from __future__ import annotations

import gc
import sys
import time
import weakref
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from datetime import datetime
from functools import cached_property
from pathlib import Path
from typing import ClassVar

from textual import events, on
from textual.app import App, ComposeResult, SystemCommand
from textual.binding import Binding, BindingType
from textual.containers import Horizontal, Vertical
from textual.geometry import Size
from textual.notifications import Notification, Notify
from textual.message import Message
from textual.reactive import reactive
from textual.screen import Screen
from textual.widget import Widget
from textual.widgets import Input as TextField, Static
from textual.worker import get_current_worker

from physics import SCENES, Metrics
from physics.metrics import Convergence

from . import compare, export, presets, replay
from .history import Change, History
from .launch import FRAME_RATE, Launch
from .commands import VerletCommands
from .inputs import (SCENE_KEYS, Choose, CompareOff, CompareOn, CopyParams, Drag, FromWorld, Grab, Input, Kick, Pause, Pin,
                     Release, ResetAll, ResetParam, Restart, SetParam, SetParams, Stamped, Step, Swap, SwitchScene)
from .loop import Frame, Loop, ParamChange
from .render import STYLES
from .session import Session
from .widgets.canvas import Canvas
from .widgets.convergence import ConvergenceView
from .widgets.help_screen import HelpScreen, key_label
from .widgets.line import Line
from .widgets.export_chooser import ExportChooser
from .widgets.footer import Footer
from .widgets.param_panel import ParamPanel
from .widgets.param_row import ParamRow
from .widgets.profile import Profile
from .widgets.readout import Readout
from .widgets.slider import Slider
from .widgets.value_input import ValueInput

READOUT_RATE = 4
# The footer's keys left out where they do not all fit, first to last (the
# actions). The screenshot goes last: it works wherever the footer is (but in
# a value field, which takes the s), and no line of the panel names it, as
# the panel's key help names undo, the palette and a slider's d. At 80
# columns the canvas's footer keeps step and restart too; a slider's, its
# own keys but step and restart; in compare mode a slider's leaves out its d.
FOOTER_DROP = ("cycle_style", "undo", "command_palette", "restart", "step_once", "reset", "screenshot")
GIL_SWITCH_INTERVAL = 0.001  # seconds
# How many times over a screenshot waits for the messages queued as it is
# asked for (`VerletApp._after_messages`): a row's Changed bubbles through
# the panel and the screen up to the app, a queue each.
MESSAGE_ROUNDS = 8
# Inputs after which the panel shows the session's parameters again.
PANEL_INPUTS = (SetParam, SetParams, Choose, ResetParam, ResetAll, SwitchScene, FromWorld, CompareOn, CompareOff,
                CopyParams, Swap)
NEW_START = (Restart, SwitchScene)
PANEL_WIDTH = 40
READOUT_HEIGHT = 3


def _applied(frames: list[Frame], kinds: tuple[type[Input], ...]) -> bool:
    return any(isinstance(stamped.input, kinds) for frame in frames for stamped in frame.applied)


def _freeze_startup_objects() -> None:
    """Leave the objects of the app's start (its widgets, styles, modules:
    most of those alive) out of the garbage collector's full collections: a
    burst of new objects (entering compare mode restyles, lays out, composes
    a new footer) then costs no collection of everything, a stall of tens of
    milliseconds, over 100 under load."""
    gc.collect()
    gc.freeze()


def _is_input(event: events.Event) -> bool:
    """A key or a click, scroll or drag: not the pointer merely passing by."""
    if isinstance(event, events.MouseMove):
        return bool(event.button)
    return isinstance(event, (events.Key, events.MouseEvent))


def help_owners() -> list[tuple[str, type]]:
    """Whose bindings the help screen and `--help` list, under what title."""
    # The app's keys yield to a focused slider's: there a digit, "." or "-"
    # begins a typed value rather than switching scene or stepping.
    return [("Anywhere (a focused slider's own keys, below, come first)", VerletApp),
            *((widget.HELP_TITLE, widget) for widget in (Canvas, Slider)),
            (Slider.HELP_TITLE, ParamRow), (Slider.HELP_TITLE, ValueInput)]  # typing a value


# Columns and rows of the layout that are not the canvas (app.tcss): the
# panel beside it; the readout and the footer (1) under it.
CHROME = (PANEL_WIDTH, READOUT_HEIGHT + 1)


def needed_size(world_size: tuple[int, int]) -> tuple[int, int]:
    """The smallest terminal that shows a world of this size, panel and all."""
    return world_size[0] + CHROME[0], world_size[1] + CHROME[1]


def canvas_size(terminal_size: tuple[int, int]) -> tuple[int, int]:
    """The canvas the layout gives a terminal of this size."""
    return terminal_size[0] - CHROME[0], terminal_size[1] - CHROME[1]


# Compare mode (app.tcss): A and B side by side are each boxed with a border
# round canvas and readout; one above the other, each is under a rule that
# bears its name. The divergence line and the footer are under them both.
SIDE_BOX = (2, READOUT_HEIGHT + 2)
STACKED_BOX = (0, READOUT_HEIGHT + 1)
COMPARE_BELOW = 2


def compare_sizes(world_size: tuple[int, int]) -> tuple[tuple[int, int], tuple[int, int]]:
    """The smallest terminals for compare mode: (A and B side by side, one
    above the other), each world's canvas at least the world's own size."""
    width, height = world_size
    return ((2 * (width + SIDE_BOX[0]) + PANEL_WIDTH, height + SIDE_BOX[1] + COMPARE_BELOW),
            (width + STACKED_BOX[0] + PANEL_WIDTH, 2 * (height + STACKED_BOX[1]) + COMPARE_BELOW))


def compare_canvas_size(terminal_size: tuple[int, int], stacked: bool) -> tuple[int, int]:
    """The canvas each of A and B gets in a terminal of this size (when the
    space does not halve evenly, the smaller half, so both pictures match)."""
    cols, rows = terminal_size[0] - PANEL_WIDTH, terminal_size[1] - COMPARE_BELOW
    if stacked:
        return cols - STACKED_BOX[0], rows // 2 - STACKED_BOX[1]
    return cols // 2 - SIDE_BOX[0], rows - SIDE_BOX[1]


class VerletApp(App):
    CSS_PATH = "app.tcss"
    TITLE = "verlet-tui"
    COMMANDS = App.COMMANDS | {VerletCommands}

    # None of these repaints anything by itself: an app's reactive would
    # repaint the whole screen, a 400x200 picture is megabytes of output for
    # the terminal, and each watcher repaints just what changes.
    paused: reactive[bool] = reactive(False, init=False, repaint=False)
    style_name: reactive[str] = reactive(STYLES[0], init=False, repaint=False)
    zoom_fit: reactive[bool] = reactive(True, init=False, repaint=False)
    # Compare mode: two sessions in the loop (the loop says so: see _show).
    comparing: reactive[bool] = reactive(False, init=False, repaint=False)
    editing: reactive[int] = reactive(0, init=False, repaint=False)  # the world the panel edits: 0 A, 1 B

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("space", "toggle_pause", "pause", tooltip="pause / run (paused, nothing ticks)"),
        Binding("full_stop", "step_once", "step", tooltip="step one frame while paused"),
        Binding("r", "restart", "restart", tooltip="restart the scene with the parameters in force"),
        Binding("c", "toggle_compare", "compare",
                tooltip="compare mode: world B beside world A, in lockstep (again: back to one world)"),
        Binding("b", "edit_other", "edit A/B",
                tooltip="in compare mode: the panel edits the other world (or click its canvas)"),
        Binding("v", "cycle_style", "style", tooltip="next style: " + " → ".join(STYLES)),
        Binding("s", "screenshot", "svg", tooltip="save an SVG screenshot in the screenshot folder"),
        Binding("z", "toggle_zoom", "zoom", show=False,
                tooltip="fit the picture to the canvas / show it 1:1"),
        Binding("e", "export", "export", show=False, tooltip="export the parameters: a preset or a program"),
        Binding("D", "reset_all", "defaults", show=False,
                tooltip="hand every parameter back to the scene's default"),
        Binding("ctrl+z", "undo", "undo", group=Binding.Group("undo", compact=True),
                tooltip="take back the last parameter change"),
        Binding("ctrl+y", "redo", "redo", group=Binding.Group("undo", compact=True),
                tooltip="make the undone change again"),
        Binding("p", "toggle_profile", "profile", show=False,
                tooltip="the profile: milliseconds of each phase of a frame, the real-time factor, CPU"),
        Binding("escape", "focus_canvas", "canvas", show=False, tooltip="back to the canvas"),
        Binding("question_mark", "help", "help", tooltip="this list of every key and mouse action"),
        Binding("q", "quit", "quit", tooltip="quit"),
        Binding("ctrl+c", "quit", "quit", show=False, priority=True, tooltip="quit"),
        *(Binding(key, f"scene('{name}')", f"scene {name}", show=False, tooltip=f"scene: {name}")
          for key, name in SCENE_KEYS.items()),
    ]

    # Keys with no binding of ours, for the help.
    TEXTUAL_KEYS: ClassVar[tuple[tuple[str, str], ...]] = (
        (key_label(App.COMMAND_PALETTE_BINDING), "the command palette: every command, found by name"),
        ("tab shift+tab", "on a slider: the next / previous one"),
    )

    class FrameReady(Message):
        """The worker has finished frames for the UI to show."""

    def get_css_variables(self) -> dict[str, str]:
        # app.tcss sizes the panel and readout from the same constants the
        # size arithmetic above uses, so the two cannot drift apart.
        return {**super().get_css_variables(), "panel-width": str(PANEL_WIDTH),
                "readout-height": str(READOUT_HEIGHT)}

    def __init__(self, launch: Launch | None = None, *, screenshot_dir: Path = Path("screenshots"),
                 realtime: bool = True, inputs_path: Path | None = None,
                 replay_inputs: list[Stamped] | None = None) -> None:
        """`inputs_path`: where "Save inputs" writes (`--record-inputs`);
        `replay_inputs`: a recording to replay live until the user takes over."""
        super().__init__()
        launch = launch or Launch("square", {}, STYLES[0], (40, 20))
        sessions = [Session(launch.scene, launch.overrides, launch.world_size)]
        if launch.compare is not None:
            compare.enter(sessions, Session(launch.scene, {**sessions[0].overrides, **launch.compare},
                                            launch.world_size))
            self.set_reactive(VerletApp.comparing, True)
        # Every input is kept, so the palette can save them at any time.
        self.loop = Loop(sessions, launch.style, record=True)
        self._starting = replay.starting_inputs(sessions)
        self.inputs_path = inputs_path
        self.replaying = bool(replay_inputs)
        for stamped in replay_inputs or ():
            self.loop.push(stamped)
        self.history = History()
        self._merge_keys: dict[int, object] = {}  # id(input) -> its slider gesture
        self._travelling: set[int] = set()  # id(input) of undo's and redo's own inputs
        self._own_pauses: set[int] = set()  # id(input) of the space key's, shown already
        self.set_reactive(VerletApp.style_name, launch.style)
        self.set_reactive(VerletApp.zoom_fit, launch.zoom == "fit")
        self.loop.fit = self.zoom_fit
        self.screenshot_dir = screenshot_dir
        self._screenshots_due = 0
        # (inputs pushed, what to do once the shown frame has taken them): `_after_inputs`.
        self._after_frame: list[tuple[int, Callable[[], None]]] = []
        # Recording and snapshot tests step frames themselves (`advance`), so
        # that what they capture does not depend on the wall clock; inputs are
        # then applied as they come, there being no frame running meanwhile.
        self.realtime = realtime
        self._finished: deque[Frame] = deque()  # handed over by the worker, not yet shown
        self._latest: Frame | None = None
        self._latest_metrics: list[Metrics] = []
        self._latest_convergence: list[Convergence] = []  # of the frame of the metrics
        # (time, frames shown, CPU seconds) of the last second's readouts: the
        # fps and CPU are over a second, steady enough at a few frames a second.
        self._samples: deque[tuple[float, int, float]] = deque(maxlen=READOUT_RATE + 1)
        self._painted = 0.0  # the canvas's paint time already given to the profile
        self._slider_before_profile = False  # whether a slider had focus as the profile showed
        self._scene_toast: Notification | None = None
        self._idle_for: tuple | None = None  # (world, sticks) the panel's idle rows and advice are of
        self._focus_before_small: Widget | None = None
        self._unbound_on_arrival: weakref.WeakSet[events.Key] = weakref.WeakSet()

    @property
    def session(self) -> Session:
        return self.loop.sessions[0]

    # -- layout ---------------------------------------------------------------

    def compose(self) -> ComposeResult:
        # World B's canvas and readout are always there, shown in compare mode.
        with Horizontal(id="main"):
            with Vertical(id="left"):
                with Horizontal(id="worlds"):
                    for index, name in enumerate(compare.NAMES):
                        with Vertical(id=f"world-{name.lower()}", classes="world") as box:
                            box.border_title = name
                            yield Canvas(self.session.world_size, sliced=self.realtime,
                                         id="canvas" if index == 0 else "canvas-b")
                            yield Readout(id="readout" if index == 0 else "readout-b")
                yield Line(id="divergence")
            yield ParamPanel(self.session.params, id="panel")
            yield Profile(id="profile")
        yield Static(id="too-small")
        yield Footer(drop=FOOTER_DROP)

    # The widgets every frame reaches, found once: they live as long as the
    # app, and a query of the screen a frame, per canvas, adds up.

    @cached_property
    def canvases(self) -> tuple[Canvas, Canvas]:
        return self.query_one("#canvas", Canvas), self.query_one("#canvas-b", Canvas)

    @property
    def canvas(self) -> Canvas:
        return self.canvases[0]

    @cached_property
    def readouts(self) -> tuple[Readout, Readout]:
        return self.query_one("#readout", Readout), self.query_one("#readout-b", Readout)

    @property
    def readout(self) -> Readout:
        return self.readouts[0]

    @cached_property
    def profile(self) -> Profile:
        return self.query_one(Profile)

    @property
    def edited(self) -> Session:
        """The session the panel shows and edits."""
        sessions = self.loop.sessions
        return sessions[min(self.editing, len(sessions) - 1)]

    def on_mount(self) -> None:
        # Keys reach both worlds from A's canvas; B's is out of the tab order,
        # so tab still goes from the canvas into the panel.
        self.canvases[1].can_focus = False
        self.canvas.focus()
        self._show_compare()
        self._sync_panel()
        self._show([self.loop.tick(step=False, measure=True)])
        if self.realtime:
            self.run_worker(self._run_loop, name="frame loop", thread=True, exclusive=True)
            self._readout_timer = self.set_interval(1 / READOUT_RATE, self._update_readout)
            self.call_after_refresh(_freeze_startup_objects)
        self._update_readout()

    def on_resize(self, event: events.Resize) -> None:
        # The event carries the new size; self.size is still the old one here.
        self._relayout(event.size)

    def _relayout(self, size: Size) -> None:
        """The too-small message, or the canvases fitted to the terminal: known
        from its size, not from the canvases' own resize, since handling that in
        the middle of the layout pass could leave the too-small message laid
        out for the old size."""
        canvas = self._check_size(size)
        if canvas is not None:
            self.loop.canvas_size = canvas
            self._redraw()

    def _layout(self, size: Size) -> tuple[int, int] | None:
        """The canvas (each world's, in compare mode) a terminal of this size
        gives, or None when it is too small; A and B go one above the other
        when they do not fit side by side."""
        def fits(need: tuple[int, int]) -> bool:
            return size.width >= need[0] and size.height >= need[1]

        terminal = (size.width, size.height)
        if not self.comparing:
            return canvas_size(terminal) if fits(needed_size(self.session.world_size)) else None
        side, stacked = compare_sizes(self.session.world_size)
        self.query_one("#worlds").set_class(not fits(side), "-stacked")
        if fits(side) or fits(stacked):
            return compare_canvas_size(terminal, stacked=not fits(side))
        return None

    def _too_small_text(self, size: Size) -> str:
        world_size = self.session.world_size
        if self.comparing:
            side, stacked = compare_sizes(world_size)
            needs = (f"compare mode needs a terminal of at least {side[0]}×{side[1]} (A and B side by side) "
                     f"or {stacked[0]}×{stacked[1]} (one above the other)")
            way_out = "Make it larger, or press c to leave compare mode (q quits)."
        else:
            need = needed_size(world_size)
            needs = f"verlet-tui needs a terminal of at least {need[0]}×{need[1]}"
            way_out = "Make it larger to carry on (q quits)."
        return f"{needs}; this one is {size.width}×{size.height}.\n{way_out}"

    def _check_size(self, size: Size) -> tuple[int, int] | None:
        """Show the too-small message or the app; the canvas when the app fits."""
        canvas = self._layout(size)
        small = canvas is None
        was_small = self.screen.has_class("-too-small")
        if small and not was_small:
            # Hiding the panel and canvas takes the focus away: keep it for later.
            self._focus_before_small = self.focused
        self.screen.set_class(small, "-too-small")
        if small != was_small:
            # Once more after this resize is laid out: a frame painted meanwhile
            # could leave the screen laid out for the old size.
            self.call_after_refresh(self.screen.refresh, layout=True)
        if was_small and not small:
            # A focus given while small (the launch's own, which lands after
            # Textual's auto focus) is the newer one.
            before = self.focused or self._focus_before_small
            (before if before is not None and before.is_attached else self.canvas).focus()
        if small:
            self.query_one("#too-small", Static).update(self._too_small_text(size))
        return canvas

    # -- the loop ---------------------------------------------------------------

    def submit(self, item: Input) -> None:
        """Queue an input for the world: the worker applies it at the next
        frame's start. Stepped by hand, it is applied (and shown) at once.
        During a replay, the user's first input ends it: theirs from then on."""
        if self.replaying:
            self.replaying = False
            if self.loop.cancel_stamped():
                self.notify("The replay stopped: the controls are yours.", title="Replay", timeout=3)
        self.loop.push(item)
        if not self.realtime:
            self._show([self.loop.tick(step=False, measure=True)])

    def advance(self) -> None:
        """One frame stepped by hand (recording, tests), then repaint."""
        self._show([self.loop.tick(measure=True)])

    def _run_loop(self) -> None:
        """The worker: the loop at the frame rate until the app ends."""
        # Pure-Python physics holds the GIL; a thread that wants it (this
        # app's UI, to handle a key) waits up to the switch interval, and
        # handling one key takes a few dozen such waits. 5 ms by default.
        interval = sys.getswitchinterval()
        sys.setswitchinterval(GIL_SWITCH_INTERVAL)
        try:
            self.loop.run(FRAME_RATE, self._hand_over, get_current_worker().cancelled_event,
                          measure_period=1 / READOUT_RATE)
        finally:
            sys.setswitchinterval(interval)

    async def on_event(self, event: events.Event) -> None:
        if self.realtime and _is_input(event):
            # The worker gives way until this input is painted: after the
            # refresh that follows the widgets' handling of it (hence twice).
            self.loop.hold()
            self.call_after_refresh(self.call_after_refresh, self.loop.release)
        if isinstance(event, events.Key) and not event.is_forwarded and await self._bind_on_arrival(event):
            return
        await super().on_event(event)

    async def _bind_on_arrival(self, event: events.Key) -> bool:
        """Run the key's binding, priority or not, as the app takes the key:
        True if the key was handled here (by a binding, or by a value field).

        Textual runs a priority binding then, and the others once the key has
        bubbled back up from the focused widget, a message a level later. Keys
        read together (tmux send-keys, a fast typist) were resolved out of
        order: tab, down, enter and 0.5 opened no field, and the 5 switched the
        scene. Here each key is resolved under the focus the keys before it
        left. A value field takes its keys at once (`ValueInput.take_key`)
        before any binding of its row, panel or app but the priority ones: its
        characters are not bindings. Other text fields (the command
        palette's) see their keys first, as in Textual."""
        focused = self.focused
        if isinstance(focused, TextField) and not isinstance(focused, ValueInput):
            return False  # another text field, such as the command palette's
        self.app_focus = True  # as Textual does for a key (the browser mode)
        if focused is not None:
            self.screen._clear_tooltip()
        if await self._check_bindings(event.key, priority=True):
            return True
        if isinstance(focused, ValueInput):
            if not await focused.take_key(event):
                await self._check_bindings(event.key)
            return True
        if await self._check_bindings(event.key):
            return True
        self._unbound_on_arrival.add(event)
        return False

    async def _on_key(self, event: events.Key) -> None:
        if event in self._unbound_on_arrival:
            # Bound to nothing as it came: not bound now to what later keys focused.
            self._unbound_on_arrival.discard(event)
            event.prevent_default()

    def _hand_over(self, frame: Frame) -> None:
        # On the worker's thread: one message for however many frames the UI
        # has yet to take (it takes them all), so a busy UI is not flooded.
        self._finished.append(frame)
        if len(self._finished) == 1:
            self.post_message(self.FrameReady())

    @on(FrameReady)
    def _take_frames(self) -> None:
        if not self.is_running:  # shutting down: the widgets may be gone
            return
        frames = []
        while self._finished:
            frames.append(self._finished.popleft())
        if frames:
            self._show(frames)

    def _show(self, frames: list[Frame]) -> None:
        """Paint the newest frame; follow up on every input and reset in all of them."""
        for frame in frames:
            if frame.reset:
                self.notify("The simulation went non-finite, so the scene was reset.",
                            title="Scene reset", severity="warning")
                for index in frame.reset:
                    self.readouts[index].clear_history()
            # In the order applied: a preset's scene switch starts the history
            # anew before its parameters become the new history's first step.
            changes = deque(frame.changes)
            for stamped in frame.applied:
                if changes and changes[0].input is stamped.input:
                    self._record(changes.popleft())
                self._merge_keys.pop(id(stamped.input), None)
                self._travelling.discard(id(stamped.input))
                self._follow_up(stamped.input)
                self._own_pauses.discard(id(stamped.input))
            for error in frame.errors:
                self.notify(error, title="Input refused", severity="error")
            if frame.metrics is not None:
                self._latest_metrics, self._latest_convergence = frame.metrics, frame.convergence
            self._profile_frame(frame, last=frame is frames[-1])
        self._latest = frames[-1]
        # Entering or leaving compare mode lays the canvases out again and
        # draws the frame again for the new layout.
        relaid = self.comparing != (len(self._latest.rows) > 1)
        self.comparing = len(self._latest.rows) > 1
        if self.replaying and not self.loop.pending:
            self.replaying = False
            self.notify("Every recorded input has been replayed.", title="Replay finished", timeout=3)
        if (self.replaying or self._latest.taken == self.loop.pushed) and _applied(frames, PANEL_INPUTS):
            # Only once every input pushed is applied: a slider moved through
            # several values must not be pulled back to one the world has
            # only just reached. (A replay's inputs wait for their frames,
            # and the user is not moving sliders: their first input ends it.)
            self._sync_panel()
        if not relaid:
            for canvas, rows, view in zip(self.canvases, self._latest.rows, self._latest.views):
                canvas.show(rows, view)
        if self.realtime and self.paused:
            self._update_readout()  # its timer stands still while paused
        elif not self.realtime and (any(frame.stepped for frame in frames) or _applied(frames, NEW_START)):
            # Stepped by hand, the readout samples each new frame (and a new
            # start), as it samples the live app's frames at its own rate.
            self._update_readout()
        if self._after_frame:
            taken = self._latest.taken
            due = [then for pushed, then in self._after_frame if taken >= pushed]
            self._after_frame = [(pushed, then) for pushed, then in self._after_frame if taken < pushed]
            for then in due:
                then()

    def _follow_up(self, item: Input) -> None:
        """What the UI says or resets after the worker applied an input."""
        if isinstance(item, SwitchScene):
            # A new start: the changes made in the scene left are not steps to
            # undo in this one; the choices they made stay in force (d, D).
            self._clear_histories()
            self.history.clear()
            self._show_history()
            self._notify_scene(item.name)
        elif isinstance(item, CompareOff):
            self._clear_histories()
            self.history.keep_world(item.keep)
            self._show_history()
        elif isinstance(item, (Restart, Swap)):
            self._clear_histories()
        elif isinstance(item, ResetAll) and not self.replaying:
            self.notify("Every parameter is back to the scene's default.", timeout=3)
        elif isinstance(item, Pause) and id(item) not in self._own_pauses and item.paused != self.paused:
            # A replayed pause: the app shows it, and does not push it again.
            # Not the app's own: applied a big world's slow frame later, it
            # could undo a press made meanwhile.
            self.set_reactive(VerletApp.paused, item.paused)
            self._paused_changed()

    def _clear_histories(self) -> None:
        for readout in self.readouts:
            readout.clear_history()

    def _profile_frame(self, frame: Frame, last: bool) -> None:
        """The frame's phases, and the paint of the frames shown before it
        (painting happens after showing), to the profile panel."""
        phases = dict(frame.phases_ms)
        if last:
            painted = self.canvas.paint_seconds
            phases["paint"] = (painted - self._painted) * 1000.0
            self._painted = painted
        self.profile.add(phases)

    def _notify_scene(self, name: str) -> None:
        """One scene toast at a time: pressing scene keys quickly must not stack a
        toast a press over the panel (and slow every frame's paint)."""
        if self._scene_toast is not None:
            # Textual has no public way to take one toast back.
            self._unnotify(self._scene_toast)
        self._scene_toast = Notification(SCENES[name].description, f"Scene: {name}", "information", 3)
        self.post_message(Notify(self._scene_toast))

    def _update_readout(self) -> None:
        if not self.is_running:  # a last tick of its timer while shutting down
            return
        sessions = self.loop.sessions
        fps = cpu = None
        if self.realtime:
            now, painted, used = time.perf_counter(), self.canvas.frames_painted, time.process_time()
            if self._samples and now > self._samples[0][0] and not self.paused:
                then, painted_then, used_then = self._samples[0]
                fps = (painted - painted_then) / (now - then)
                cpu = (used - used_then) / (now - then) * 100.0
            self._samples.append((now, painted, used))
        if self.profile.display:
            self.profile.show_totals(self._latest.realtime_factor if self._latest else None,
                                                cpu, self.paused)
        for readout, session, metrics in zip(self.readouts, sessions, self._latest_metrics):
            if self.realtime:
                if fps is not None:
                    readout.fps = fps
                readout.physics_ms = session.physics_ms
                readout.realtime_factor = self._latest.realtime_factor if self._latest else None
            readout.frame = session.world.frame
            readout.metrics = metrics
            readout.paused = self.paused
        if len(sessions) > 1:
            with self.loop.lock:  # the worker may be stepping them
                apart = compare.divergence(sessions[0].world, sessions[1].world)
            line = self.query_one("#divergence", Line)
            line.show(compare.divergence_text(apart, line.content_size.width))
        panel = self.query_one(ParamPanel)
        self._follow_world(panel)
        # The panel's convergence readout is of the world the panel edits,
        # taken with the readouts' metrics (a session's own may be of a frame
        # the worker has stepped since).
        if self.editing < len(self._latest_convergence):
            self.query_one(ConvergenceView).convergence = self._latest_convergence[self.editing]
        for session in sessions:
            session.watched = session is self.edited
        replaying = "▶ replay · " if self.replaying else ""
        subtitle = f"{replaying}{self.session.scene} · {self.style_name}"
        if str(panel.border_subtitle) != subtitle:  # setting it repaints the whole panel
            panel.border_subtitle = subtitle

    def _follow_world(self, panel: ParamPanel) -> None:
        # A scene, a restart or the other world is another world, whose
        # passes the convergence view's advice has not judged; it, or a tear,
        # may give the parameters more or less to act on. The world itself
        # is kept, not its id: a new world may be given a dropped one's.
        world, known = self.edited.world, self._idle_for
        if known is not None and known[0] is world and known[1] == world.stick_count:
            return
        if known is None or known[0] is not world:
            self.query_one(ConvergenceView).forget()
        self._idle_for = (world, world.stick_count)
        with self.loop.lock:  # the worker may be tearing it
            idle = world.idle_params()
        panel.show_idle(idle)

    def _sync_panel(self) -> None:
        panel = self.query_one(ParamPanel)
        edited = self.edited
        other = None
        if self.comparing:
            index = 1 - self.editing
            other = (compare.NAMES[index], self.loop.sessions[index].params)
        panel.show_world(compare.NAMES[self.editing] if self.comparing else None)
        panel.show(edited.params, edited.defaults, edited.overrides, other)
        panel.show_history(self.history.describe())

    # -- undo and redo ------------------------------------------------------------

    def _record(self, change: ParamChange) -> None:
        """A parameter change the loop applied becomes one step of the history
        (one slider drag, one step); undo's and redo's own are not steps, nor
        is world B coming or going."""
        if id(change.input) in self._travelling or isinstance(change.input, (CompareOn, CompareOff)):
            return
        self.history.record(Change(change.before, change.after, what=change.input.text(),
                                   merge_key=self._merge_keys.get(id(change.input)),
                                   swap=isinstance(change.input, Swap)))
        self._show_history()

    def _show_history(self) -> None:
        self.query_one(ParamPanel).show_history(self.history.describe())

    def action_undo(self) -> None:
        # After the keys before it: a value typed and entered with the
        # ctrl+z is recorded only once the loop has applied it. Undone as the
        # key came, the step before it was undone, and the value stayed.
        self._after_inputs(lambda: self._travel(self.history.undo(), lambda change: change.before, "undo", "Undid"))

    def action_redo(self) -> None:
        self._after_inputs(lambda: self._travel(self.history.redo(), lambda change: change.after, "redo", "Redid"))

    def _travel(self, change: Change | None, choices: Callable[[Change], tuple[Mapping[str, float | int], ...]],
                verb: str, done: str) -> None:
        if change is None:
            self.notify(f"Nothing to {verb}.", timeout=2)
            return
        # Parameter changes like any other, applied at the next frame's start:
        # each world the change changed takes its choices back (in compare
        # mode, from its own panel), or A and B swap back.
        if change.swap:
            items: list[Input] = [Swap()]
        else:
            items = [Choose(tuple(choices(change)[world].items())) for world in change.worlds()]
            if len(self.loop.sessions) > 1:
                items = [FromWorld(world, item) for world, item in zip(change.worlds(), items)]
        for item in items:
            self._travelling.add(id(item))
            self.submit(item)
        self._show_history()
        defaults = [session.defaults.as_dict() for session in self.loop.sessions]
        self.notify(f"{done}: {change.recap(verb == 'undo', defaults)}", timeout=2)

    # -- compare mode -------------------------------------------------------------

    def watch_comparing(self) -> None:
        if not self.comparing:
            self.editing = 0
        self._show_compare()
        self._sync_panel()
        self.refresh_bindings()

    def watch_editing(self) -> None:
        self._show_editing()
        self._sync_panel()

    def _show_compare(self) -> None:
        self.query_one("#left").set_class(self.comparing, "-compare")
        self._show_editing()
        self._relayout(self.size)

    def _show_editing(self) -> None:
        for index, box in enumerate(self.query(".world")):
            box.set_class(self.comparing and index == self.editing, "-editing")

    def action_toggle_compare(self) -> None:
        """Into compare mode (B a copy of A, both restarted: in lockstep), or
        out of it keeping the world being edited."""
        if self.comparing:
            self.submit(CompareOff(self.editing))
        else:
            self.submit(CompareOn())
            self.submit(Restart())

    def action_edit_other(self) -> None:
        self.editing = 1 - self.editing

    def copy_params(self, source: int) -> None:
        self.submit(CopyParams(source))

    def swap_worlds(self) -> None:
        self.submit(Swap())

    def recording(self) -> list[Stamped]:
        """Every input so far, after the ones that set the launch up: replayed,
        they give this session back."""
        with self.loop.lock:
            return [*self._starting, *self.loop.log]

    def save_inputs(self, path: Path | None = None) -> Path | None:
        """Write every input so far (after the ones that set the launch up) to
        `path`, by default the `--record-inputs` file or a new one here; a
        failure is a notification."""
        path = path or self.inputs_path or self._stamped_path(Path.cwd(), "inputs")
        try:
            replay.save(path, self.recording())
        except OSError as error:
            self.notify(f"Could not write {path}: {error.strerror or error}",
                        title="Inputs not saved", severity="error")
            return None
        self.notify(str(path), title="Inputs saved")
        return path

    def _from_panel(self, item: Input) -> Input:
        """A parameter input from the panel: in compare mode, for the world it edits."""
        return FromWorld(self.editing, item) if self.comparing else item

    # -- actions ----------------------------------------------------------------

    def action_kick(self, direction: int) -> None:
        self.submit(Kick("left" if direction < 0 else "right"))

    def action_kick_up(self) -> None:
        self.submit(Kick("up"))

    def action_toggle_pause(self) -> None:
        self.paused = not self.paused

    def watch_paused(self, paused: bool) -> None:
        item = Pause(paused)
        self._own_pauses.add(id(item))
        self.submit(item)
        self._paused_changed()

    def _paused_changed(self) -> None:
        paused = self.paused
        self.refresh_bindings()
        if self.realtime:
            # Paused, the worker sleeps and the readout stands still: no CPU
            # spent on an unchanging picture.
            self._readout_timer.pause() if paused else self._readout_timer.resume()
            self._samples.clear()
        self._update_readout()

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        # Stepping one frame only makes sense (and is only offered) while
        # paused: dimmed otherwise, not hidden, as pausing is frequent and
        # dimming a key is cheaper than composing the footer anew. Choosing
        # the world to edit exists only in compare mode, and its key would
        # take the room of others in the footer of one world.
        if action == "step_once":
            return self.paused or None
        if action == "edit_other":
            return self.comparing
        return True

    def action_step_once(self) -> None:
        self.submit(Step())

    def action_restart(self) -> None:
        self.submit(Restart())

    def action_scene(self, name: str) -> None:
        self.switch_scene(name)

    def switch_scene(self, name: str) -> None:
        self.submit(SwitchScene(name))

    def action_cycle_style(self) -> None:
        self.style_name = STYLES[(STYLES.index(self.style_name) + 1) % len(STYLES)]

    def watch_style_name(self, style: str) -> None:
        self.loop.style = style
        self._redraw()
        self._update_readout()

    def action_toggle_profile(self) -> None:
        """The profile panel in place of the parameters, or back. Both are
        mounted; only which one shows changes (a class on the screen would
        restyle every widget on it: about 100 ms)."""
        profile = self.profile
        panel = self.query_one(ParamPanel)
        showing = not profile.display
        # Hidden, a focused slider leaves focus nowhere: the arrows neither
        # kicked nor adjusted. The canvas takes it, and gives it back after.
        handed = showing and panel.has_focus_within
        if handed:
            self.screen.set_focus(self.canvas)
        profile.display = showing
        panel.display = not showing
        if not showing and self._slider_before_profile:
            panel.focus_last_slider()
        self._slider_before_profile = handed
        self._update_readout()

    def action_toggle_zoom(self) -> None:
        self.zoom_fit = not self.zoom_fit

    def watch_zoom_fit(self, fit: bool) -> None:
        self.loop.fit = fit
        self._redraw()

    def _redraw(self) -> None:
        """The picture again now, for a new style, zoom or canvas size (the
        worker's next frame would show it too, but not while paused)."""
        rows, views = self.loop.render()
        for canvas, picture, view in zip(self.canvases, rows, views):
            canvas.show(picture, view)

    def action_focus_canvas(self) -> None:
        # At once (as `ParamPanel.focus_last_slider`): esc and an arrow sent
        # together kick, rather than moving the slider esc left.
        self.screen.set_focus(self.canvas)

    def action_focus_panel(self) -> None:
        self.query_one(ParamPanel).focus_last_slider()

    def action_help(self) -> None:
        if not isinstance(self.screen, HelpScreen):
            self.push_screen(HelpScreen(help_owners()))

    # Textual's own "Keys" panel squashes the sliders and esc does not close it.
    action_show_help_panel = action_help

    def get_system_commands(self, screen: Screen) -> Iterable[SystemCommand]:
        """Textual's, but "Keys" is the help screen and "Screenshot" is ours
        (Textual's saves to a Downloads folder that may not exist)."""
        for command in super().get_system_commands(screen):
            if command.title == "Keys":
                yield SystemCommand("Keys", "Every key and mouse action (?)", self.action_help)
            elif command.title == "Screenshot":
                yield SystemCommand("Screenshot", f"Save an SVG screenshot in {self.screenshot_dir} (s)",
                                    self.action_screenshot)
            else:
                yield command

    def action_reset_all(self) -> None:
        self.submit(self._from_panel(ResetAll()))

    def action_screenshot(self) -> None:
        # Keys typed with the s (a value's enter) may have changed what is
        # still to be drawn: their messages still on their way up to the app
        # (the row's Changed), their inputs still to be applied by the loop,
        # the slider back in place of its field, and the footer's keys for
        # the focus, composed a few messages later. Taken as the s came, the
        # SVG showed the panel's undo count and h one change behind.
        self._after_inputs(self._screenshot_due)

    def _screenshot_due(self) -> None:
        # Counted only now: a footer composed meanwhile (`on_footer_composed`)
        # saves the screenshots due, and this one's inputs were not yet shown.
        self._screenshots_due += 1
        self.call_after_refresh(self._save_screenshots)

    def _after_messages(self, then: Callable[[], None], rounds: int = MESSAGE_ROUNDS) -> None:
        """Call `then` once the messages now queued in the app and the
        screen's widgets are handled, and those they post on, up to `rounds`
        times over (one for each widget a message bubbles through)."""
        busy = [node for node in (self, *self.screen.walk_children(with_self=True)) if node.message_queue_size]
        left = 0

        def handled() -> None:
            nonlocal left
            left -= 1
            if not left:
                self._after_messages(then, rounds - 1)

        if rounds:
            for node in busy:
                left += node.call_later(handled)
        if not left:
            then()

    def _after_inputs(self, then: Callable[[], None]) -> None:
        """Call `then` once the keys and messages before it have had their
        effect: the messages now queued handled (`_after_messages`), and
        every input they pushed applied by the loop and shown."""
        def pushed() -> None:
            if self.realtime and self._latest.taken < self.loop.pushed:
                self._after_frame.append((self.loop.pushed, then))  # `_show` calls it
            else:
                then()

        self._after_messages(pushed)

    def _save_screenshots(self) -> None:
        """Each screenshot asked for, once the screen is drawn as the keys before it left it."""
        footers = self.screen.query(Footer)
        if footers and footers.first().composing:
            return  # `on_footer_composed` comes back here
        while self._screenshots_due:
            self._screenshots_due -= 1
            self._save_screenshot()

    def on_footer_composed(self) -> None:
        if self._screenshots_due:
            self.call_after_refresh(self._save_screenshots)

    def _save_screenshot(self) -> None:
        path = self._stamped_path(self.screenshot_dir, "svg")
        try:
            self.screenshot_dir.mkdir(parents=True, exist_ok=True)
            self.save_screenshot(path.name, str(path.parent))
        except OSError as error:
            self.notify(f"Could not save the screenshot in {self.screenshot_dir}: {error.strerror or error}",
                        title="Screenshot failed", severity="error")
            return
        self.notify(str(path.absolute()), title="Screenshot saved")

    def action_export_params(self) -> None:
        path = self._stamped_path(Path.cwd(), "toml")
        try:
            presets.save(path, self.edited.params, self.session.scene, self.style_name)
        except OSError as error:
            self.notify(f"Could not write {path}: {error.strerror or error}",
                        title="Export failed", severity="error")
            return
        self.notify(str(path), title=f"Parameters{self._of_world()} exported")

    def action_export(self) -> None:
        """Ask how: a TOML preset, or a program in one of the export formats."""
        choices = {"toml": "TOML preset", **{key: module.LABEL for key, module in export.FORMATS.items()}}
        session = self.edited
        refused = export.refusal(session.scene, session.params, session.world_size)
        self.push_screen(ExportChooser(choices, frozenset(export.FORMATS), refused), self._export_as)

    def _export_as(self, fmt: str | None) -> None:
        if fmt == "toml":
            self.action_export_params()
        elif fmt is not None:
            self.export_program(fmt)

    def export_program(self, fmt: str) -> None:
        """The scene with the parameters in force (of the world being edited),
        as a standalone program in cwd."""
        session = self.edited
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
        self.notify(f"{path}\nRun it: {run}", title=f"{language.LABEL} program{self._of_world()} exported")

    def _of_world(self) -> str:
        """Which world an export took, in compare mode: the panel's, which
        the user may not have in mind (" of world B")."""
        return f" of world {compare.NAMES[self.editing]}" if self.comparing else ""

    def load_preset(self, path: Path) -> None:
        """Apply a preset file, all or nothing: a bad one changes nothing."""
        try:
            preset = presets.load(path)
        except presets.PresetError as error:
            self.notify(str(error), title="Preset not loaded", severity="error")
            return
        if preset.scene and preset.scene != self.session.scene:
            self.submit(SwitchScene(preset.scene))
        if preset.params:
            self.submit(self._from_panel(SetParams(tuple(preset.params.items()))))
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
        item = self._from_panel(SetParam(event.name, event.value))
        if event.gesture is not None:  # one drag of one slider is one undo step
            self._merge_keys[id(item)] = (event.name, event.gesture)
        self.submit(item)

    @on(ParamRow.Reset)
    def _param_reset(self, event: ParamRow.Reset) -> None:
        self.submit(self._from_panel(ResetParam(event.name)))

    @on(Canvas.Pressed)
    def _canvas_pressed(self, event: Canvas.Pressed) -> None:
        point = {1: Grab, 3: Pin}.get(event.button)
        if point is None:
            return
        item = point(event.x, event.y)
        if self.comparing:
            # Clicking a canvas picks its world for the panel, and its point
            # for both worlds; the keys go on kicking both.
            self.editing = self.canvases.index(event.canvas)
            item = FromWorld(self.editing, item)
            self.canvas.focus()
        self.submit(item)

    @on(Canvas.Dragged)
    def _canvas_dragged(self, event: Canvas.Dragged) -> None:
        self.submit(Drag(event.x, event.y))

    @on(Canvas.Released)
    def _canvas_released(self) -> None:
        self.submit(Release())
