"""`verlet-tui sweep`: one scene under every combination of a few parameter
values, run headless and in parallel, drawn as one SVG sheet (and written as
per-frame metrics in CSV).

No Textual and no clock: each combination is its own session stepped frame by
frame, so the sheet depends only on the command, not on how many processes
ran it or in which order they finished.
"""

from __future__ import annotations

import itertools
import math
import multiprocessing
import os
import signal
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

from physics import SPECS_BY_NAME, unknown_name

from .inputs import SCENE_KEYS, Input, Kick, LoopInput, Restart, Stamped, SwitchScene
from .launch import Launch, UsageError, frame_keys
from .loop import Loop
from .render import Row
from .replay import physical_only
from .session import Session
from .sheet import Picture, sheet

MAX_COMBINATIONS = 36
PROGRESS_PERIOD = 0.1  # seconds between looks at the workers' progress


@dataclass(frozen=True)
class Vary:
    """One parameter and the values it takes, in the order given."""
    name: str
    values: tuple[float | int, ...]

    def label(self, value: float | int) -> str:
        return f"{self.name} {SPECS_BY_NAME[self.name].format(value)}"


def parse_vary(text: str) -> Vary:
    """'damping=0.9,0.95,0.99' -> Vary('damping', (0.9, 0.95, 0.99)); UsageError says what is wrong."""
    name, equals, values_text = text.partition("=")
    name = name.strip().replace("-", "_")
    if not equals or not name:
        raise UsageError(f"argument --vary: must be NAME=V1,V2,... such as damping=0.9,0.99, got {text!r}")
    spec = SPECS_BY_NAME.get(name)
    if spec is None:
        raise UsageError(f"argument --vary: {unknown_name(name)}")
    texts = [part.strip() for part in values_text.split(",") if part.strip()]
    if not texts:
        raise UsageError(f"argument --vary: {name} has no values; give them as {name}=V1,V2,...")
    values = []
    for value_text in texts:
        try:
            value = float(value_text)
        except ValueError:
            value = value_text
        problem = spec.problem(value)
        if problem is not None:
            raise UsageError(f"argument --vary: {name} {problem}, got {value_text!r}")
        value = spec.kind(value)
        if value in values:
            raise UsageError(f"argument --vary: {name} has {value_text!r} twice")
        values.append(value)
    return Vary(name, tuple(values))


@dataclass(frozen=True)
class Sweep:
    """What to run: the launch (scene, fixed parameters, style, world size), the
    parameters that vary, and which frames to show."""
    launch: Launch
    varies: tuple[Vary, ...]
    frames: int
    every: int | None = None  # None: only frame `frames`
    # The same hand in every combination: each at the start of its frame.
    inputs: tuple[Stamped, ...] = ()

    def __post_init__(self) -> None:
        names = [vary.name for vary in self.varies]
        if not names:
            raise UsageError("argument --vary: give at least one, such as --vary damping=0.9,0.99")
        for name in names:
            if names.count(name) > 1:
                raise UsageError(f"argument --vary: {name} is varied twice; give all its values in one --vary")
            if name in self.launch.overrides:
                raise UsageError(f"argument --vary: {name} is also fixed (by a flag or --params); "
                                 "vary it or fix it, not both")
        count = math.prod(len(vary.values) for vary in self.varies)
        if count > MAX_COMBINATIONS:
            sizes = " × ".join(str(len(vary.values)) for vary in self.varies)
            raise UsageError(f"argument --vary: {sizes} = {count} combinations; at most {MAX_COMBINATIONS}")
        if self.every is not None and self.every > self.frames:
            raise UsageError(f"argument --every: must be at most --frames ({self.frames}), got {self.every}")

    def combinations(self) -> list[dict[str, float | int]]:
        """Every combination, the first parameter's values slowest."""
        names = [vary.name for vary in self.varies]
        return [dict(zip(names, values)) for values in itertools.product(*(v.values for v in self.varies))]

    def shown(self) -> list[int]:
        """The frames drawn on the sheet."""
        return list(range(self.every, self.frames + 1, self.every)) if self.every else [self.frames]


@dataclass(frozen=True)
class Result:
    """One combination's run: the pictures shown, and every frame's metrics
    (frame, energy, worst strain, torn sticks)."""
    pictures: tuple[tuple[int, list[Row]], ...]
    metrics: tuple[tuple[int, float, float, int], ...]


def run_one(sweep: Sweep, changes: dict[str, float | int],
            stepped: Callable[[int], None] = lambda count: None) -> Result:
    """One combination, through the frame loop; `stepped(1)` after each frame."""
    launch = sweep.launch
    loop = Loop([Session(launch.scene, {**launch.overrides, **changes}, launch.world_size)], launch.style)
    for stamped in sweep.inputs:
        loop.push(stamped)
    shown = set(sweep.shown())
    pictures, metrics = [], []
    for frame in range(1, sweep.frames + 1):
        ticked = loop.tick(measure=True, render=frame in shown)
        measured = ticked.metrics[0]
        metrics.append((frame, measured.energy, measured.max_strain, measured.broken))
        if ticked.rows:
            pictures.append((frame, ticked.rows[0]))
        stepped(1)
    return Result(tuple(pictures), tuple(metrics))


# Keys a sweep can press (`--keys`), as the app's canvas would take them.
KEY_INPUTS: dict[str, Input] = {
    "left": Kick("left"), "right": Kick("right"), "up": Kick("up"), "r": Restart(),
    **{key: SwitchScene(name) for key, name in SCENE_KEYS.items()},
}


def key_inputs(text: str, frames: int) -> list[Stamped]:
    """'10:right,40:r' -> the inputs those keys give, at the start of those frames."""
    stamped = [Stamped(frame, KEY_INPUTS[key]) for _, frame, key in frame_keys(text, frames, KEY_INPUTS)]
    return sorted(stamped, key=lambda item: item.frame)


def sweep_inputs(inputs: Sequence[Stamped]) -> tuple[Stamped, ...]:
    """What a sweep replays of an inputs file: the hand alone (the sweep sets
    the parameters) and no pauses (every combination steps every frame)."""
    return tuple(item for item in physical_only(inputs) if not isinstance(item.input, LoopInput))


# In a worker process: the count of frames stepped, shared with the parent.
_frames_stepped = None


def _start_worker(counter) -> None:
    global _frames_stepped
    _frames_stepped = counter
    # ctrl+c reaches every process of the terminal's group: the parent alone
    # handles it (and ends the workers), so no worker prints a traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _count_in_worker(count: int) -> None:
    with _frames_stepped.get_lock():
        _frames_stepped.value += count


def run(sweep: Sweep, workers: int | None = None,
        stepped: Callable[[int], None] = lambda count: None) -> list[Result]:
    """Every combination's result, in `combinations()` order; `stepped(count)`
    as frames are stepped (all combinations: `frames` each).

    `workers` processes (default: one a core); 1 runs them here, one after
    another. The results are the same either way.
    """
    combinations = sweep.combinations()
    workers = min(workers or os.cpu_count() or 1, len(combinations))
    if workers == 1:
        return [run_one(sweep, changes, stepped) for changes in combinations]
    counter = multiprocessing.Value("q", 0)
    reported = 0
    # Leaving the block terminates the workers: at once on ctrl+c.
    with multiprocessing.Pool(workers, initializer=_start_worker, initargs=(counter,)) as pool:
        jobs = [pool.apply_async(run_one, (sweep, changes, _count_in_worker)) for changes in combinations]
        while not all(job.ready() for job in jobs):
            time.sleep(PROGRESS_PERIOD)
            total = counter.value
            stepped(total - reported)
            reported = total
        results = [job.get() for job in jobs]
    stepped(counter.value - reported)
    return results


# -- output ------------------------------------------------------------------


def _caption(metrics: tuple[int, float, float, int]) -> str:
    _, energy, strain, torn = metrics
    return f"E {energy:.0f} · strain {strain * 100:.1f}% · {torn} torn"


def _title(sweep: Sweep) -> str:
    launch = sweep.launch
    shown = sweep.shown()
    frames = f"frame {shown[0]}" if len(shown) == 1 else f"frames {shown[0]} to {shown[-1]} every {sweep.every}"
    fixed = [f"{name} {SPECS_BY_NAME[name].format(value)}" for name, value in launch.overrides.items()]
    return " · ".join([launch.scene, launch.style, frames, *fixed])


def _grid(sweep: Sweep) -> tuple[list[str], list[str]]:
    """Row and column headings: rows by the first parameter (when two or more
    vary), columns by the combinations of the others."""
    first, rest = (sweep.varies[0], sweep.varies[1:]) if len(sweep.varies) > 1 else (None, sweep.varies)
    rows = [first.label(value) for value in first.values] if first else [""]
    columns = [" · ".join(vary.label(value) for vary, value in zip(rest, values))
               for values in itertools.product(*(vary.values for vary in rest))]
    return rows, columns


def sheet_svg(sweep: Sweep, results: Sequence[Result]) -> str:
    row_heads, column_heads = _grid(sweep)
    strips = []
    for result in results:
        by_frame = {m[0]: m for m in result.metrics}
        strips.append([Picture(rows, f"frame {frame}", _caption(by_frame[frame])) for frame, rows in result.pictures])
    width = len(column_heads)
    cells = [strips[r * width:(r + 1) * width] for r in range(len(row_heads))]
    return sheet(_title(sweep), column_heads, row_heads, cells)


def csv_lines(sweep: Sweep, results: Sequence[Result]) -> Iterator[str]:
    """Header, then one line a frame of every combination (repr floats: exact)."""
    names = [vary.name for vary in sweep.varies]
    yield ",".join(["frame", *names, "energy", "max_strain", "torn"])
    for changes, result in zip(sweep.combinations(), results):
        values = [repr(changes[name]) for name in names]
        for frame, energy, strain, torn in result.metrics:
            yield ",".join([str(frame), *values, repr(energy), repr(strain), str(torn)])
