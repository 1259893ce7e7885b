"""The parameter panel: one `ParamRow` per row of `physics.PARAM_SPECS`."""

from __future__ import annotations

from collections.abc import Collection

from textual.app import ComposeResult
from textual.containers import VerticalScroll
from textual.widgets import Static

from physics import PARAM_SPECS, SCENES, Params

from .param_row import ParamRow

KEYS_HELP = (
    "tab sliders  esc canvas  ←→ adjust\n"
    "d default  D all defaults  e export\n"
    f"1-{len(SCENES)} scenes  ^p palette\n"
    "drag pulls  right-click pins"
)


class ParamPanel(VerticalScroll, can_focus=False):
    """Rows in table order; `show(params, defaults)` keeps them in step with the session."""

    def __init__(self, params: Params, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self._params = params
        self.border_title = "parameters"

    def compose(self) -> ComposeResult:
        for spec in PARAM_SPECS:
            yield ParamRow(spec, getattr(self._params, spec.name))
        yield Static(KEYS_HELP, id="keys-help")

    def show(self, params: Params, defaults: Params, mine: Collection[str]) -> None:
        """The values in force, the scene's defaults, and the names the user set."""
        for row in self.query(ParamRow):
            name = row.spec.name
            row.show_value(getattr(params, name), getattr(defaults, name), name in mine)
