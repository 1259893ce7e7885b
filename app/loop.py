"""The one frame loop, without Textual: apply the inputs due at a frame's
start, step every session, render their rows, time each phase.

The live app runs it on a worker thread (`Loop.run`, paced to the frame
rate); the recorder, the snapshot tests, replay, compare mode and sweeps call
`Loop.tick` themselves, so what they produce does not depend on the clock.
Compare mode is several sessions in one loop: every input is applied to each.

Inputs (see `app/inputs.py`) arrive with `Loop.push`, from any thread, either
unstamped (live: applied at the next frame's start, and stamped with that
frame) or stamped (replay: applied at the start of that frame). Each is
applied once, in the order pushed, and appended to `Loop.log` when recording,
so the log read back and pushed again replays the run. A new kind of input
needs nothing here unless it changes the loop itself, as `Pause` and `Step`
do (`_apply_loop_input`).

Everything that touches the sessions happens under `Loop.lock`, which the
worker holds for a whole frame: another thread that must read a world (a
screenshot of its state, an export) takes the lock for that read.
"""

from __future__ import annotations

import itertools
import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

from physics.metrics import Convergence, Metrics
from physics.world import PHASES as WORLD_PHASES

from .inputs import Input, LoopInput, Pause, Stamped, Step
from .render import STYLES, Row, View, render_rows
from .session import Session

# The phases a tick is timed in; the app adds the paint.
PHASES = ("inputs", *WORLD_PHASES, "render")
# The longest the worker gives way to the UI for one input (`Loop.hold`).
HOLD_LIMIT = 0.1  # seconds
# How many frames behind its schedule `Loop.run` makes up before it gives up
# on real time: a few, so a moment's stall is not followed by a fast-forward.
CATCH_UP = 4


@dataclass(frozen=True)
class ParamChange:
    """An input that changed the user's parameter choices, and the choices of
    every session before and after it (for undo)."""
    input: Input
    before: tuple[dict[str, float | int], ...]
    after: tuple[dict[str, float | int], ...]


@dataclass
class Frame:
    """What one tick produced, for whoever shows it."""
    frame: int                      # frames stepped since the loop began
    rows: list[list[Row]]           # one picture a session
    applied: list[Stamped]          # the inputs applied at this frame's start
    stepped: int                    # frames stepped by this tick (0 while paused)
    phases_ms: dict[str, float]     # milliseconds of each of PHASES
    reset: list[int] = field(default_factory=list)  # sessions restarted after going non-finite
    errors: list[str] = field(default_factory=list)  # inputs a session refused, and why
    metrics: list[Metrics] | None = None  # when asked for (`Loop.tick(measure=True)`)
    # With the metrics: each session's last frame watched (`Session.watched`).
    convergence: list[Convergence] | None = None
    realtime_factor: float | None = None  # simulated / wall time, set by `Loop.run`
    views: list[View] = field(default_factory=list)  # where each picture sits on its canvas
    taken: int = 0                  # inputs taken from the queue so far, this frame's included
    changes: list[ParamChange] = field(default_factory=list)  # of the inputs applied


class Loop:
    def __init__(self, sessions: list[Session], style: str = STYLES[0], *, record: bool = False) -> None:
        self.sessions = sessions
        self.style = style  # read at each render; set from any thread
        # The canvas the rows are for (None: the world's own size) and whether
        # the picture is scaled to fit it; read at each render, like the style.
        self.canvas_size: tuple[int, int] | None = None
        self.fit = True
        self.frame = 0
        self.paused = False
        self.lock = threading.Lock()
        self.log: list[Stamped] | None = [] if record else None
        self._pending: deque[tuple[int | None, Input]] = deque()
        self._pushed = itertools.count(1)  # next() is atomic: pushes may come from any thread
        self.pushed = 0
        self._taken = 0
        self._wake = threading.Event()
        self._ui_idle = threading.Event()
        self._ui_idle.set()
        self._hold_until = 0.0
        self._own_until = 0.0
        self._gave_way = 0.0  # seconds, in this frame's render

    # -- inputs -------------------------------------------------------------------

    def push(self, item: Input | Stamped) -> None:
        """Queue an input: an `Input` for the next frame, a `Stamped` for its own
        frame. Safe from any thread; wakes a paused loop to apply it."""
        if isinstance(item, Stamped):
            self._pending.append((item.frame, item.input))
        else:
            self._pending.append((None, item))
        self.pushed = next(self._pushed)
        self._wake.set()

    @property
    def pending(self) -> int:
        return len(self._pending)

    def cancel_stamped(self) -> int:
        """Drop the queued inputs stamped for a frame of their own (a replay's,
        when the user takes over); returns how many there were."""
        with self.lock:
            kept = deque(item for item in self._pending if item[0] is None)
            dropped = len(self._pending) - len(kept)
            self._pending = kept
            self._taken += dropped  # gone as surely as if applied
        return dropped

    def _apply_due(self, frame: Frame) -> None:
        """Apply the queued inputs due by the next frame, in order, counting the
        frames stepped on the way (each `Step` while paused is one)."""
        pending = self._pending
        while pending and (pending[0][0] is None or pending[0][0] <= self.frame + 1):
            _, item = pending.popleft()
            self._taken += 1
            stamped = Stamped(self.frame + 1, item)
            if isinstance(item, LoopInput):
                self._apply_loop_input(item, frame)
            else:
                before = self._choices()
                try:
                    item.apply_all(self.sessions, self.paused)
                except ValueError as error:
                    # Refused before it changed anything (sessions validate
                    # first): not applied, so not recorded.
                    frame.errors.append(str(error))
                    continue
                after = self._choices()
                if after != before:
                    frame.changes.append(ParamChange(item, before, after))
            if self.log is not None:
                self.log.append(stamped)
            frame.applied.append(stamped)

    def _choices(self) -> tuple[dict[str, float | int], ...]:
        return tuple(dict(session.overrides) for session in self.sessions)

    def _apply_loop_input(self, item: LoopInput, frame: Frame) -> None:
        if isinstance(item, Pause):
            self.paused = item.paused
        elif isinstance(item, Step) and self.paused:
            self._step(frame, measured=True)  # a paused tick is measured

    # -- the UI's turn ----------------------------------------------------------------

    def hold(self) -> None:
        """The UI is handling an input. Pure-Python physics holds the GIL, and
        a thread that wants it back waits a switch interval each time, dozens
        of times for one key, longer still when other processes have the
        cores: so from its next relaxation pass (or phase) the worker waits,
        the GIL free, until `release` (the input painted) or `HOLD_LIMIT`."""
        self._hold_until = time.monotonic() + HOLD_LIMIT
        self._ui_idle.clear()

    def release(self) -> None:
        self._ui_idle.set()

    def _give_way(self) -> float:
        """On the worker, between passes and phases. It gives way at most half
        the time, so a stream of inputs (a drag) slows the physics but never
        stops it. Returns the seconds it waited."""
        if self._ui_idle.is_set():
            return 0.0
        now = time.monotonic()
        if now < self._own_until:
            return 0.0
        self._ui_idle.wait(max(self._hold_until - now, 0.0))
        waited = time.monotonic() - now
        self._own_until = now + 2.0 * waited
        return waited

    # -- frames -------------------------------------------------------------------

    def tick(self, *, step: bool = True, measure: bool = False, render: bool = True) -> Frame:
        """One frame: the due inputs, a step of every session (unless paused, or
        `step` is False), their rows (unless `render` is False: a sweep draws only
        the frames it shows). `measure` adds each session's metrics, as does a
        frame that leaves the loop paused: the figures shown while paused are
        of the world shown."""
        frame = Frame(self.frame, [], [], 0, dict.fromkeys(PHASES, 0.0))
        phases = frame.phases_ms
        with self.lock:
            started = time.perf_counter()
            self._apply_due(frame)
            # Less any frames a Step stepped, which are counted in their phases.
            phases["inputs"] = (time.perf_counter() - started) * 1000.0 - sum(phases.values())
            if step and not self.paused:
                self._step(frame, measured=measure)
            self._give_way()
            started, self._gave_way = time.perf_counter(), 0.0
            frame.views = self.views()
            frame.rows = self._render(frame.views, self._render_give_way) if render else []
            # Less the time given way to the UI, as the sticks' phase is.
            phases["render"] = (time.perf_counter() - started - self._gave_way) * 1000.0
            if measure or self.paused:
                frame.metrics = [session.metrics() for session in self.sessions]
                frame.convergence = [session.convergence for session in self.sessions]
        frame.frame, frame.taken = self.frame, self._taken
        return frame

    def render(self) -> tuple[list[list[Row]], list[View]]:
        """The sessions' rows now and their views, in the current style and
        canvas (a style, zoom or size change while paused)."""
        with self.lock:
            views = self.views()
            return self._render(views), views

    def _render(self, views: list[View], give_way: Callable[[], object] | None = None) -> list[list[Row]]:
        return [render_rows(session.world, self.style, view, give_way)
                for session, view in zip(self.sessions, views)]

    def _render_give_way(self) -> None:
        """The renderers' give-way, on the worker: a big picture holds the
        GIL for a hundred milliseconds and more."""
        self._gave_way += self._give_way()

    def views(self) -> list[View]:
        """Where each session's picture sits on the canvas (by default the
        world's own size), in the current style and zoom."""
        return [View.of(session.world_size, self.canvas_size or session.world_size, self.style, self.fit)
                for session in self.sessions]

    def _step(self, frame: Frame, measured: bool) -> None:
        # The world stepped first after the worker's sleep pays for cold caches
        # (the square 0.09 ms against 0.03, measured): in compare mode the
        # worlds take turns to go first, so A's time is not B's plus that.
        n = len(self.sessions)
        for index in ((self.frame + k) % n for k in range(n)):
            session = self.sessions[index]
            if not session.step(self._give_way, measured):
                frame.reset.append(index)
            for name, seconds in zip(WORLD_PHASES, session.world.phase_seconds):
                if name == "sticks":    # the passes include the time given way
                    seconds = max(seconds - session.gave_way, 0.0)
                frame.phases_ms[name] += seconds * 1000.0
        self.frame += 1
        frame.stepped += 1

    # -- real time ------------------------------------------------------------------

    def run(self, frame_rate: float, show: Callable[[Frame], None], stop: threading.Event,
            measure_period: float = 0.0) -> None:
        """Tick at `frame_rate` until `stop` is set, handing each frame to `show`.

        Frames keep to a fixed schedule: one that starts late (the process
        had no core for a while) is made up by the next ones, which come
        sooner, so a simulation that costs less than its frame time keeps
        real time. They still come at least half a frame apart: two handed
        over together would reach the screen as one (the UI paints only the
        newer). Further behind than `CATCH_UP` frames (a frame takes longer
        than its time), the schedule starts again from now: the simulation
        runs slower than real time (the frame's `realtime_factor` says how
        much) and the inputs keep flowing. Paused, it sleeps until an input
        arrives. A frame carries metrics once `measure_period` seconds have
        passed since the last that did: by time, not frames, so a slow world's
        figures are no older than a fast one's.
        """
        period = 1.0 / frame_rate
        recent: deque[tuple[float, int]] = deque(maxlen=int(frame_rate))  # (time, frame), the last second
        deadline = time.monotonic()
        measured = -math.inf
        cost = period  # of the frame before: what the next is likely to cost
        while not stop.is_set():
            self._wake.clear()
            if self.paused and not self._pending:
                recent.clear()
                # A timeout, so that `stop` is noticed without anyone waking us.
                self._wake.wait(0.2)
                deadline = time.monotonic()
                continue
            started = time.monotonic()
            frame = self.tick(measure=started - measured >= measure_period)
            if frame.metrics is not None:
                measured = started
            now = time.monotonic()
            recent.append((now, self.frame))
            if not self.paused and len(recent) > 1 and now > recent[0][0]:
                frame.realtime_factor = (recent[-1][1] - recent[0][1]) / (frame_rate * (now - recent[0][0]))
            show(frame)
            deadline += period
            shown = time.monotonic()
            if shown - deadline > CATCH_UP * period:
                deadline = shown
            # A stall is seldom two frames running: the cheaper of the last
            # two is what the next should cost.
            cost, likely = now - started, min(cost, now - started)
            # Even behind time, a breath: the UI thread gets the GIL for input.
            stop.wait(max(deadline - shown, period / 2 - likely, 0.001))
