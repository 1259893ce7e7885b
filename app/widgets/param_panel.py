"""The parameter panel: one `ParamRow` per row of `physics.PARAM_SPECS`, under a
row the values the solver derives from it (`physics.params.DERIVED`), and how
well the solve converged with them."""

from __future__ import annotations

from collections.abc import Collection, Mapping

from typing import Self

from textual import events
from textual.app import ComposeResult
from textual.geometry import Region
from textual.containers import VerticalScroll
from textual.widgets import Static

from physics import PARAM_SPECS, Params
from physics.params import DERIVED, Derived

from ..inputs import SCENE_KEYS_TEXT
from .convergence import ConvergenceView
from .line import Line
from .param_row import ParamRow
from .slider import Slider

KEYS_HELP = (
    "tab ↑↓ sliders  ←→ adjust  esc back\n"
    "enter type value  d default  D all\n"
    "^z/^y undo/redo  ^p palette  ? help\n"
    # On a slider the digits begin a typed value.
    f"canvas: {SCENE_KEYS_TEXT} scenes  drag pulls\n"
    "right-click pins  e export"
)

TITLE = "parameters"


class ParamPanel(VerticalScroll, can_focus=False):
    """Rows in table order; `show(params, defaults)` keeps them in step with the session."""

    _title_only = False  # while setting the border title

    def __init__(self, params: Params, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self._params = params
        self._where = ""              # the undo history's position
        self._world: str | None = None  # compare mode: the world edited
        # Where tab from the canvas comes back to: after esc, the user
        # returns to the row they were tuning, not to the first.
        self._last_slider: Slider | None = None
        self.border_title = TITLE

    def compose(self) -> ComposeResult:
        for spec in PARAM_SPECS:
            yield ParamRow(spec, getattr(self._params, spec.name))
            for derived in DERIVED:
                if derived.beside == spec.name:
                    yield Line(derived_text(derived, self._params), id=f"derived-{derived.name}",
                                classes="param-derived")
        yield ConvergenceView(id="convergence")
        yield Static(KEYS_HELP, id="keys-help")

    def on_descendant_focus(self, event: events.DescendantFocus) -> None:
        self._show_focus_within()
        if isinstance(event.widget, Slider):
            self._last_slider = event.widget
        # Textual's own scroll on focus takes a row under the docked
        # convergence view for one in view: at 80×24 the shape slider was
        # focused and moved unseen. This scroll counts the dock.
        event.widget.scroll_visible(animate=False)

    def on_descendant_blur(self, event: events.DescendantBlur) -> None:
        self._show_focus_within()

    def _show_focus_within(self) -> None:
        # Unchanged while focus moves between rows: no restyle (app.tcss).
        self.set_class(self.has_focus_within, "-focus-within")

    def focus_last_slider(self) -> None:
        """Focus the slider focused last, or the first: now, not once the
        keys already queued are handled (`Widget.focus` waits for those), so
        tab and the arrows sent in one burst reach the slider, not the canvas."""
        self.screen.set_focus(self._last_slider or self.query(Slider).first())

    def show(self, params: Params, defaults: Params, mine: Collection[str],
             other: tuple[str, Params] | None = None) -> None:
        """The values in force, the scene's defaults, and the names the user
        set; `other`, in compare mode, is the other world's name and
        parameters, whose differing values are shown beside these."""
        for row in self.query(ParamRow):
            name = row.spec.name
            row.show_value(getattr(params, name), getattr(defaults, name), name in mine,
                           (other[0], getattr(other[1], name)) if other else None)
        for derived in DERIVED:
            self.query_one(f"#derived-{derived.name}", Line).show(derived_text(derived, params))  # one row

    def show_idle(self, idle: Mapping[str, str]) -> None:
        """Dim the rows of the parameters with nothing to act on in the world
        edited (`World.idle_params`: name → what is missing)."""
        for row in self.query(ParamRow):
            row.show_idle(idle.get(row.spec.name))

    def show_history(self, where: str) -> None:
        """Where the user is in the undo history ("undo 3/12"), in the title."""
        self._where = where
        self._show_title()

    def show_world(self, name: str | None) -> None:
        """In compare mode, the world the panel edits ("A" or "B"), in the title."""
        self._world = name
        self._show_title()

    def _show_title(self) -> None:
        world = f"world {self._world}" if self._world else ""
        title = " · ".join(part for part in (TITLE, world, self._where) if part)
        if str(self.border_title) != title:
            self._title_only = True
            try:
                self.border_title = title
            finally:
                self._title_only = False

    def refresh(self, *regions: Region, **kwargs) -> Self:
        if self._title_only and not regions:
            # A new border title repaints the whole panel, every row and slider
            # under it (tens of milliseconds at every slider move): it is on
            # the top row only. Regions are relative to the content.
            x, y = self.content_offset
            regions = (Region(-x, -y, self.outer_size.width, 1),)
        return super().refresh(*regions, **kwargs)


def derived_text(derived: Derived, params: Params) -> str:
    return f"{derived.symbol} = {derived.formula} = {derived.value(params):.4g}"
