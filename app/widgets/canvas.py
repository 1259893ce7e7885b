"""The simulation view: shows rows from `app.render`, routes keys and the mouse."""

from __future__ import annotations

from collections.abc import Sequence
from time import perf_counter
from typing import ClassVar

from rich.style import Style
from textual import events
from textual.binding import Binding, BindingType
from textual.filter import ANSIToTruecolor, LineFilter
from textual.geometry import Region
from textual.message import Message
from textual.strip import Strip
from textual.widget import Widget

from ..render import Row, View, row_segments

# The most Strip building one screen update does for a new frame (seconds);
# the rest of the changed rows wait for the next updates. A frame of the
# 40x20 cloth takes well under a millisecond, one of a 400x200 cloth 50.
PAINT_SLICE = 0.015
# And the most runs: each is a colour change, 20-25 bytes of output, so this
# is about 150 KB, which tmux takes in 15-20 ms (a 400x200 cloth's frame is
# 76,000 runs, 1.7 MB). A key's repaint waits behind what the terminal has
# yet to take: at most this slice and the one before.
SLICE_RUNS = 6000
# How often a slice waiting for the terminal looks again (seconds).
OUTPUT_POLL = 0.004


class Canvas(Widget, can_focus=True):
    """Draws one frame of rows with `render_line`.

    Only the rows that differ from the frame before are repainted, and each
    row's Strip is built once, when first painted: a settled or paused picture
    costs nothing, and a swinging cloth only the rows it crosses. A picture
    too big to paint at once is painted a slice of rows per screen update.

    Mouse positions are posted in world units, mapped back through the view
    the frame was drawn for, so the app never needs to know how the picture
    is laid out.
    """

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("left", "app.kick(-1)", "kick", group=Binding.Group("kick", compact=True),
                tooltip="kick every free point left / right (the original's kick)"),
        Binding("right", "app.kick(1)", "kick", group=Binding.Group("kick", compact=True),
                tooltip="kick every free point left / right (the original's kick)"),
        Binding("up", "app.kick_up", "kick up", show=False, tooltip="kick every free point up"),
        Binding("tab", "app.focus_panel", "sliders", show=False, tooltip="back to the slider last used"),
    ]

    HELP_TITLE = "On the canvas"
    MOUSE_ACTIONS: ClassVar[tuple[tuple[str, str], ...]] = (
        ("drag", "pull the nearest point; let go to throw it"),
        ("right click", "pin or unpin the nearest point"),
    )

    class Pressed(Message):
        """A mouse button went down at world position (x, y) of `canvas`."""

        def __init__(self, canvas: Canvas, x: float, y: float, button: int) -> None:
            super().__init__()
            self.canvas, self.x, self.y, self.button = canvas, x, y, button

    class Dragged(Message):
        """The pointer moved to (x, y) while a button was held."""

        def __init__(self, x: float, y: float) -> None:
            super().__init__()
            self.x, self.y = x, y

    class Released(Message):
        """The button went up."""

    def __init__(self, world_size: tuple[int, int], *, sliced: bool = True, id: str | None = None) -> None:
        """`sliced`: a big picture may be painted over several screen updates
        (live); not where each frame is captured whole (recording, tests)."""
        super().__init__(id=id)
        self.world_size = world_size
        self.sliced = sliced
        self.view = View(*world_size)
        self._rows: list[Row] = []
        self._strips: list[Strip | None] = []
        self.frames_painted = 0  # frames that reached the screen, changed or not: the fps
        self._unpainted = False  # the newest frame has changed rows the screen has yet to show
        self.paint_seconds = 0.0  # spent building Strips, ever: the profile's paint
        self._style: Style | None = None  # `rich_style`, which walks the ancestors: once for all rows
        self._waiting: set[int] = set()  # changed rows not yet refreshed: the screen shows their old Strips
        self._due: set[int] = set()  # rows refreshed: their Strips are built anew when next painted
        self._slicing = False  # a refresh of the next slice of them is due
        self._seconds_per_run = 0.0  # building a Strip, per run of its row
        self._dragging = False

    def show(self, rows: list[Row], view: View | None = None) -> None:
        """Display a new frame, drawn for `view` (which maps the mouse back to
        the world); Strips are built lazily on the next paint.

        Only rows unlike the ones on screen are repainted, so a scene at rest
        writes nothing, which matters most in a browser tab, where every
        repaint crosses the network. A frame counts as painted once the
        screen shows it: at once when it changes nothing there, else when its
        first changed row is painted; one that a newer frame replaces before
        that never reached the screen, and is not counted."""
        old, self._rows = self._rows, rows
        if view is not None and view != self.view:
            self.view = view
            old = []        # a new layout: every row again
        if len(old) != len(rows):
            self._strips = [None] * len(rows)
            self._waiting.clear()
            self._due.clear()
            self._unpainted = True
            self.refresh()
            return
        waiting = self._waiting
        for y, (before, now) in enumerate(zip(old, rows)):
            if before != now:
                waiting.add(y)
        if waiting or self._unpainted:
            self._unpainted = True  # counted when painted
        else:
            self.frames_painted += 1
        if not self._slicing:   # else the next slice takes these too
            self._refresh_waiting()

    def _refresh_waiting(self) -> None:
        """Refresh the changed rows, as many as `PAINT_SLICE` of painting
        allows, the rest after the screen has been updated: a key that comes
        meanwhile is handled and shown between two slices, not after a whole
        big picture. A row refreshed late is painted from the newest frame:
        for a moment the screen may show parts of two frames, never a frame
        older than the newest."""
        self._slicing = False
        waiting, rows, width = self._waiting, self._rows, self.view.cols
        if not self.sliced:
            budget = float("inf")
        elif self._seconds_per_run:
            budget = min(PAINT_SLICE / self._seconds_per_run, SLICE_RUNS)
        else:
            budget = SLICE_RUNS
        regions = []
        for y in sorted(waiting):
            if budget <= 0:
                self._slicing = True  # the next slice once this one is painted
                break
            waiting.discard(y)
            if y < len(rows):
                budget -= len(rows[y])
                self._due.add(y)
                regions.append(Region(0, y, width, 1))
        if regions:
            # One refresh for them all: each call also clears the widget's
            # caches and asks for an idle check.
            self.refresh(*regions)

    def notify_style_update(self) -> None:
        # Focus changes the background: every Strip has it baked in.
        super().notify_style_update()
        self._strips = [None] * len(self._rows)
        self._due.clear()
        self._style = None

    def get_line_filters(self) -> Sequence[LineFilter]:
        # Every colour here is "#rrggbb" (the widget's own too, unless the app
        # is in ANSI colours, when this filter is off anyway): turning ANSI
        # colours into truecolor would only copy each segment of each changed
        # row, a third of a big cloth's paint. The others (NO_COLOR, dim) stay.
        return [line_filter for line_filter in super().get_line_filters()
                if not isinstance(line_filter, ANSIToTruecolor)]

    def render_lines(self, crop: Region) -> list[Strip]:
        """The rows' own Strips. Textual's styles cache would copy every
        changed line into a Strip of its own (borders, padding, tint, opacity
        on top of the content) and look each unchanged one up again: the
        canvas has none of those (app.tcss), so its lines are the Strips
        `render_line` built, filtered. A quarter of compare mode's screen
        update went there. A changed row not yet refreshed (the next
        slice's) keeps the Strip on screen."""
        width = self.size.width
        background = self.background_colors[1]
        filters = self.get_line_filters()
        lines = []
        for y in crop.line_range:
            strip = self.render_line(y)
            if strip.cell_length != width:     # a frame drawn for the size before a resize
                strip = strip.adjust_cell_length(width, self.rich_style)
            for line_filter in filters:
                strip = strip.apply_filter(line_filter, background)
            lines.append(strip)
        if crop.column_span != (0, width):
            lines = [strip.crop(*crop.column_span) for strip in lines]
        if self._slicing:
            # This slice is being painted: the next after this screen update,
            # and any input that came meanwhile between the two.
            self.call_later(self._next_slice)
        return lines

    def _next_slice(self) -> None:
        """The next slice once the terminal has begun to take this one: not
        while the output has an update still waiting, or a big picture's
        slices would queue up ahead of any key's repaint."""
        if _output_waiting(self.app):
            self.set_timer(OUTPUT_POLL, self._next_slice)
        else:
            self._refresh_waiting()

    def render_line(self, y: int) -> Strip:
        if y >= len(self._rows):
            return Strip.blank(self.size.width, self.rich_style)
        strip = self._strips[y]
        if strip is None or y in self._due:
            self._due.discard(y)
            _release(strip)
            started = perf_counter()
            if self._style is None:
                self._style = self.rich_style
            row = self._rows[y]
            strip = Strip(row_segments(row, self._style), self.view.cols)
            self._strips[y] = strip
            if self._unpainted:
                self._unpainted = False
                self.frames_painted += 1
            seconds = perf_counter() - started
            self.paint_seconds += seconds
            # Of the last rows, mostly: a new scene or style paints at its own cost.
            self._seconds_per_run = (self._seconds_per_run + seconds / len(row)) / 2
        return strip

    # -- mouse ------------------------------------------------------------------

    def _world_position(self, event: events.MouseEvent) -> tuple[float, float]:
        offset = event.get_content_offset_capture(self)
        return self.view.world_position(offset.x, offset.y)

    def on_mouse_down(self, event: events.MouseDown) -> None:
        self.focus()
        x, y = self._world_position(event)
        self.post_message(self.Pressed(self, x, y, event.button))
        if event.button == 1:
            self._dragging = True
            self.capture_mouse()

    def on_mouse_move(self, event: events.MouseMove) -> None:
        if self._dragging:
            self.post_message(self.Dragged(*self._world_position(event)))

    def on_mouse_up(self, event: events.MouseUp) -> None:
        if self._dragging:
            self._dragging = False
            self.release_mouse()
            self.post_message(self.Released())


def _output_waiting(app) -> bool:
    """Whether the app's output has a screen update not yet being written.
    Textual's Linux driver writes from a thread that a queue feeds (it has no
    public way to ask); other drivers (headless, the web's) write at once."""
    queue = getattr(getattr(app._driver, "_writer_thread", None), "_queue", None)
    return queue is not None and queue.qsize() > 0


def _release(strip: Strip | None) -> None:
    """Let a Strip the canvas no longer shows be freed at once. The screen
    divides each row's Strip at the canvas's edges, and a Strip divided into
    itself keeps itself in its own cache: a reference cycle, which only the
    garbage collector frees (15,600 objects a second in compare mode).
    Textual has no public way to drop that cache."""
    cache = getattr(strip, "_divide_cache", None)
    if cache is not None:
        cache.clear()
