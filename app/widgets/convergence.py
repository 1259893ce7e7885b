"""How far the last frame's solve left the sticks from their rest lengths."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.reactive import reactive
from textual.widgets import Label

from physics.metrics import CRUSHED, OUT_OF_SHAPE, Convergence

from ..launch import FRAME_RATE
from .line import Line, fitted
from .sparkline import Sparkline

# The readout's strain is the worst error under another name.
ERRORS_TOOLTIP = ("error: |length − rest| / rest of the sticks after the frame's solve, their mean and worst "
                  "(the worst is the readout's strain, of the same frame)")
# The caption of the row of passes, and what the row says with one pass a frame.
PER_PASS = "per pass "
ONE_PASS = "one pass a frame: no curve"
PASSES_TOOLTIP = ("the worst stick error after each relaxation pass of the frame, substep after substep: "
                  "each substep begins with its own move under gravity, so with substeps the curve is a saw, "
                  "a tooth a substep. Where a tooth flattens, more iterations stop helping")
# Shown in place of the row of passes once the passes have left the bodies
# out of shape for `SETTLE_FRAMES`: a row of its own grew the panel past
# 100×30 and narrowed every slider as it came and went (a newcomer's report).
ADVICE = "too few passes: raise substeps"
ADVICE_TOOLTIP = (f"for a second the sticks' mean error has been over {OUT_OF_SHAPE:.0%}, or a closed body's "
                  f"worst over {CRUSHED:.0%}: the passes a frame (iterations × substeps) cannot hold the bodies' shapes "
                  "against gravity and the contacts. Substeps help most, as each also cuts gravity's pull in a "
                  "substep by its square; iterations next. Compliant sticks (compliance above 0) stretch as "
                  "asked, and a body held by the mouse as the hand pulls it: neither is judged.")
# A kick or a landing puts bodies out of shape for a moment: a second of it
# in a row shows the advice, and a second held takes it back, so that it
# does not flicker at the edge. A second of the world's frames, not of the
# clock: a recording, faster than real time, showed the advice by the speed
# of the machine.
SETTLE_FRAMES = FRAME_RATE


class ConvergenceView(Vertical):
    """The mean and worst stick error after the frame, and the worst error
    after each relaxation pass as a sparkline: where it flattens, more
    iterations stop helping."""

    convergence: reactive[Convergence | None] = reactive(None, repaint=False)  # its lines show it

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self._disagreeing_since: int | None = None  # the frame since which the readings gainsay the advice

    def compose(self) -> ComposeResult:
        figures = Line(id="error-figures")
        figures.tooltip = ERRORS_TOOLTIP
        yield figures
        with Horizontal(id="error-passes") as passes:
            passes.tooltip = PASSES_TOOLTIP
            yield Label(PER_PASS, classes="caption")
            yield Sparkline([], id="error-sparkline")
        advice = Line(ADVICE, id="error-advice")
        advice.tooltip = ADVICE_TOOLTIP
        advice.display = False
        yield advice

    def watch_convergence(self, convergence: Convergence | None) -> None:
        if convergence is None:
            return
        self.query_one("#error-figures", Line).show(
            f"error  mean {percent(convergence.mean)}  worst {percent(convergence.worst)}")
        # One pass a frame has no curve to show: its one bar, stretched from
        # least to greatest, filled the row whatever the error. (No pass at
        # all is a world not stepped yet: a new scene, paused.)
        single = len(convergence.passes) == 1
        sparkline = self.query_one(Sparkline)
        if sparkline.display == single:
            sparkline.display = not single
            self.query_one("#error-passes .caption", Label).update(ONE_PASS if single else PER_PASS)
        # Stretched from least to greatest, passes all left at rounding drew
        # full bars beside "worst 0%" (a newcomer's report): rounding is none.
        sparkline.data = [error if error >= ROUNDING else 0.0 for error in convergence.passes]
        self._advise(convergence.held, convergence.frame)

    def forget(self) -> None:
        """Drop the advice and its count: they were of another world."""
        self._show_advice(False)

    def _advise(self, held: bool, frame: int) -> None:
        if held != self.query_one("#error-advice").display:
            self._disagreeing_since = None
            return
        if self._disagreeing_since is None:
            self._disagreeing_since = frame
        if frame - self._disagreeing_since >= SETTLE_FRAMES:
            self._show_advice(not held)

    def _show_advice(self, shown: bool) -> None:
        """The advice, or the row of passes it stands in place of."""
        self.query_one("#error-advice").display = shown
        self.query_one("#error-passes").display = not shown
        self._disagreeing_since = None


# A relative error below this is the rounding of floats, not the solver's:
# a rigid square's sticks come out 8.88e-15% off.
ROUNDING = 1e-10


def percent(fraction: float) -> str:
    """Three significant digits (14.1%, 0.0312%), or two with a short exponent
    (2.1e-7%), so that both figures fit the panel beside its scrollbar; 0%
    for rounding."""
    return "0%" if fraction < ROUNDING else f"{fitted(fraction * 100, 6)}%"
