"""The live readout under the canvas: speed, energy, strain, counts."""

from __future__ import annotations

from collections import deque

from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.reactive import reactive
from physics import Metrics

from .line import Line
from .sparkline import Sparkline

ENERGY_HISTORY = 48  # samples kept for the sparkline: bounded, so memory stays flat
# Below this real-time factor the simulation is in slow motion, and says so;
# above it, the difference is the clock's jitter.
SLOW_MOTION = 0.98
# The convergence view's worst error is the same figure under another name.
STRAIN_TOOLTIP = ("strain: the most strained stick's |length − rest| / rest, in the frame these figures are of "
                  "(for the world the panel edits, its worst error: the same figure, of the same frame)")


class Readout(Vertical):
    """Shows what the app sets on it; it measures nothing itself."""

    # The lines below show these; the readout itself has nothing to repaint.
    fps: reactive[float | None] = reactive(None, repaint=False)
    physics_ms: reactive[float] = reactive(0.0, repaint=False)
    # Every frame's sample counts, equal or not: at rest the sparkline runs level.
    metrics: reactive[Metrics | None] = reactive(None, repaint=False, always_update=True)
    paused: reactive[bool] = reactive(False, repaint=False)
    frame: reactive[int] = reactive(0, repaint=False)
    realtime_factor: reactive[float | None] = reactive(None, repaint=False)

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self._energy: deque[float] = deque(maxlen=ENERGY_HISTORY)
        self._sampled_frame = -1

    def compose(self) -> ComposeResult:
        speed = Line(id="readout-speed")
        speed.tooltip = STRAIN_TOOLTIP
        yield speed
        with Horizontal(id="energy-row"):
            # From zero: at rest, the energy's rounding wobble is no wave.
            yield Sparkline([], zero_based=True, id="energy")
            # The sparkline's top (as wide as its widest text, so a new value
            # is no new layout).
            yield Line(id="energy-max")
        yield Line(id="readout-counts")

    def watch_metrics(self, old: Metrics | None, metrics: Metrics | None) -> None:
        if metrics is None or (metrics == old and self.frame == self._sampled_frame):
            return      # set again for a redraw (a new style, the profile), not a new frame
        self._sampled_frame = self.frame
        # Three significant digits: what the eye can tell apart in the bars.
        self._energy.append(float(f"{metrics.energy:.3g}"))
        self.query_one(Sparkline).data = list(self._energy)
        self.query_one("#energy-max", Line).show(f"max {_compact(max(self._energy))}")

    def clear_history(self) -> None:
        """Start the sparkline anew with the next metrics, even a world at
        rest's, equal to the last: a blank left here waited for a change."""
        self._energy.clear()
        self.set_reactive(Readout.metrics, None)

    def _speed_text(self) -> str:
        if self.paused:
            text = f"[b reverse] PAUSED [/] frame {self.frame}"
        elif self.fps is None:  # stepped by hand (recording): no clock to show
            text = f"frame {self.frame}"
        else:
            text = f"{self.fps:2.0f} fps"
            if self.realtime_factor is not None and self.realtime_factor < SLOW_MOTION:
                text += f" ×{self.realtime_factor:.2f}"
            text += f" · {self.physics_ms:.2f} ms"
        if self.metrics is not None:
            text += f" · strain {self.metrics.max_strain * 100:.1f}%"
        return text

    def _counts_text(self) -> str:
        m = self.metrics
        if m is None:
            return ""
        return f"E {_compact(m.energy)}  {m.points} pts  {m.sticks} sticks  {m.broken} torn"


    def _refresh_texts(self) -> None:
        # Each line is one row high (app.tcss).
        for selector, text in (("#readout-speed", self._speed_text()), ("#readout-counts", self._counts_text())):
            self.query_one(selector, Line).show(text)

    def on_mount(self) -> None:
        for name in ("fps", "physics_ms", "metrics", "paused", "frame", "realtime_factor"):
            self.watch(self, name, self._refresh_texts, init=False)
        self._refresh_texts()


def _compact(value: float) -> str:
    """A number in at most six characters, seven if negative: 0.3, 812, 20.0k, 3.1M."""
    for limit, suffix in ((1e6, "M"), (1e3, "k")):
        if abs(value) >= limit:
            return f"{value / limit:.1f}{suffix}"
    if abs(value) < 9.95:
        # Tenths, so that a still heap's 0.3 is not "0" above a sparkline with a shape.
        return f"{abs(value) if value > -0.05 else value:.1f}"
    return f"{value:.0f}"
