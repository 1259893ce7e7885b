"""The profile panel (`p`): where each millisecond of the last frames went.

In the style of the Box2D samples' profile: current, average and maximum
milliseconds of every phase of the frame loop over the last `WINDOW` frames,
then the real-time factor and the process's CPU. The app feeds it; it
measures nothing itself.
"""

from __future__ import annotations

import math
from collections import deque

from textual.widgets import Static

from ..loop import PHASES

# The loop's phases, then the app's: building the canvas's Strips. (Textual's
# compositor and the terminal writes come on top; the CPU share includes them.)
PROFILE_PHASES = (*PHASES, "paint")
WINDOW = 120  # frames: two seconds at full speed


class Profile(Static):
    """A table of phase timings; `add` a frame's, `show_totals` to redraw."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.border_title = "profile"
        self._frames: deque[dict[str, float]] = deque(maxlen=WINDOW)

    def add(self, phases_ms: dict[str, float]) -> None:
        self._frames.append(phases_ms)

    def clear(self) -> None:
        self._frames.clear()

    def show_totals(self, realtime_factor: float | None, cpu_percent: float | None, paused: bool) -> None:
        """Redraw; None for a figure there is no clock to measure (stepped by hand)."""
        lines = [f"{'ms':<10}{'now':>8}{'avg':>8}{'max':>8}"]
        frames = self._frames
        for name in (*PROFILE_PHASES, "total"):
            values = [sum(f.values()) if name == "total" else f.get(name, 0.0) for f in frames] or [0.0]
            lines.append(f"{name:<10}{_ms(values[-1]):>8}{_ms(sum(values) / len(values)):>8}{_ms(max(values)):>8}")
        factor = "paused" if paused else "–" if realtime_factor is None else f"×{realtime_factor:.2f}"
        cpu = "–" if cpu_percent is None else f"{cpu_percent:.0f}%"
        lines.append(f"{'real time':<10}{factor:>8}   {'CPU':<5}{cpu:>5}")
        lines.append(f"over the last {len(frames)} frames")
        self.update("\n".join(lines), layout=False)


def _ms(value: float) -> str:
    """Four significant digits, at most seven characters: 0.123, 12.35, 1234."""
    return f"{value:.{max(3 - int(math.log10(value)) if value >= 1 else 3, 0)}f}"
