"""The simulation view: shows rows from `app.render`, routes keys and the mouse."""

from __future__ import annotations

from typing import ClassVar

from textual import events
from textual.binding import Binding, BindingType
from textual.geometry import Size
from textual.message import Message
from textual.strip import Strip
from textual.widget import Widget

from ..render import Row, row_segments


class Canvas(Widget, can_focus=True):
    """Draws one frame of rows with `render_line`, from Strips built once per frame.

    Mouse positions are posted in world units (a cell is one unit; its centre
    is at +0.5), so the app never needs to know how the view is laid out.
    """

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("left", "app.kick(-1)", "kick", group=Binding.Group("kick", compact=True)),
        Binding("right", "app.kick(1)", "kick", group=Binding.Group("kick", compact=True)),
        Binding("up", "app.kick_up", "kick up", show=False),
    ]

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

    def __init__(self, world_size: tuple[int, int], *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.world_size = world_size
        self._rows: list[Row] = []
        self._strips: list[Strip] | None = None
        self.frames_painted = 0
        self._dragging = False

    def get_content_width(self, container: Size, viewport: Size) -> int:
        return self.world_size[0]

    def get_content_height(self, container: Size, viewport: Size, width: int) -> int:
        return self.world_size[1]

    def show(self, rows: list[Row]) -> None:
        """Display a new frame; Strips are built lazily on the next paint.

        A frame that looks like the one on screen is not repainted, so nothing
        is written for it: a scene at rest costs no output, which matters most
        in a browser tab, where every repaint crosses the network. It still
        counts as painted, because the screen shows it."""
        if rows == self._rows:
            self.frames_painted += 1
            return
        self._rows = rows
        self._strips = None
        self.refresh()

    def render_line(self, y: int) -> Strip:
        if self._strips is None:
            width, base = self.world_size[0], self.rich_style
            self._strips = [Strip(row_segments(row), width).apply_style(base) for row in self._rows]
            self.frames_painted += 1
        if y < len(self._strips):
            return self._strips[y]
        return Strip.blank(self.size.width, self.rich_style)

    # -- mouse ------------------------------------------------------------------

    def _world_position(self, event: events.MouseEvent) -> tuple[float, float]:
        offset = event.get_content_offset_capture(self)
        return offset.x + 0.5, offset.y + 0.5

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
