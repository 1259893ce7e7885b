"""The frame loop without Textual (issue 9): inputs applied at frame starts, in
order, once each, to every session; a recorded log replays the run exactly;
pause and step; the phases; slow motion instead of a stall."""

from __future__ import annotations

import threading
import time

from app.inputs import Drag, Grab, Kick, Pause, Release, SetParam, Stamped, Step, SwitchScene, read, write
from app.loop import HOLD_LIMIT, PHASES, Loop
from app.render import render_rows
from app.session import Session
from physics import SCENES


def velocities(world) -> list[float]:
    return [x - ox for x, ox in zip(world.xs, world.old_xs)]


def test_inputs_pushed_during_a_frame_apply_at_the_next_frames_start_once_each():
    loop = Loop([Session("square")], record=True)
    for _ in range(3):
        loop.tick()
    reference = Session("square")
    for _ in range(3):
        reference.step()
    loop.push(Kick("right"))
    loop.push(SetParam("kick", 9.0))
    loop.push(Kick("right"))
    frame = loop.tick()
    # In order: a kick at the old strength, the change, a kick at the new.
    reference.kick("right")
    reference.set_param("kick", 9.0)
    reference.kick("right")
    reference.step()
    assert loop.sessions[0].world.positions() == reference.world.positions()
    assert [s.frame for s in frame.applied] == [4, 4, 4]
    assert loop.log == frame.applied
    # Applied once: the next frame applies nothing and steps as the reference.
    frame = loop.tick()
    reference.step()
    assert frame.applied == []
    assert loop.sessions[0].world.positions() == reference.world.positions()
    assert loop.pending == 0


def test_stamped_inputs_wait_for_their_frame():
    loop = Loop([Session("square")])
    loop.push(Stamped(3, Kick("left")))
    assert [loop.tick().applied for _ in range(2)] == [[], []]
    assert loop.tick().applied == [Stamped(3, Kick("left"))]


def test_every_session_gets_every_input():
    loop = Loop([Session("square"), Session("square", {"damping": 0.5})])
    loop.push(Kick("right"))
    loop.tick()
    first, second = (velocities(s.world) for s in loop.sessions)
    assert all(v > 0 for v in first) and all(v > 0 for v in second)
    assert first != second  # each with its own parameters
    frame = loop.tick()
    assert len(frame.rows) == 2
    assert frame.rows[1] == render_rows(loop.sessions[1].world, loop.style)


def test_a_recorded_log_replays_the_run_exactly():
    live = Loop([Session("cloth")], record=True)
    script = {5: [Grab(20.0, 2.0)], 6: [Drag(25.0, 10.0)], 12: [Release()], 20: [Kick("up")],
              25: [SetParam("gravity", 40.0)], 30: [Pause(True)], 31: [Step(), Step(), Drag(3.0, 3.0)],
              32: [Pause(False)], 40: [SwitchScene("rope")], 45: [Kick("left")]}
    for tick in range(60):
        for item in script.get(tick, ()):
            live.push(item)
        live.tick()
    text = write(live.log)
    replay = Loop([Session("cloth")])
    for stamped in read(text):
        replay.push(stamped)
    while replay.frame < live.frame:
        replay.tick()
    assert replay.sessions[0].scene == "rope"
    assert replay.sessions[0].world.positions() == live.sessions[0].world.positions()
    assert replay.sessions[0].params == live.sessions[0].params


def test_paused_the_loop_applies_inputs_but_steps_only_on_step():
    loop = Loop([Session("square")])
    loop.push(Pause(True))
    frame = loop.tick()
    assert loop.paused and frame.stepped == 0 and loop.frame == 0
    loop.push(Step())
    loop.push(Step())
    frame = loop.tick()
    assert frame.stepped == 2 and loop.frame == 2
    assert loop.sessions[0].world.frame == 2
    loop.push(Pause(False))
    loop.push(Step())  # ignored: time already flows
    assert loop.tick().stepped == 1


def test_a_drag_while_paused_places_the_point_at_once():
    loop = Loop([Session("square")])
    world = loop.sessions[0].world
    loop.push(Pause(True))
    loop.push(Grab(world.xs[0], world.ys[0]))
    loop.push(Drag(3.5, 2.5))
    loop.tick()
    assert (world.xs[0], world.ys[0]) == (3.5, 2.5)


def test_every_phase_is_timed():
    loop = Loop([Session("cloth")])
    frame = loop.tick()
    assert set(frame.phases_ms) == set(PHASES)
    assert PHASES == ("inputs", "integrate", "sticks", "contacts", "bounds", "tear", "render")
    assert frame.phases_ms["sticks"] > 0 and frame.phases_ms["render"] > 0
    assert frame.phases_ms["tear"] > 0  # the cloth tears
    assert all(ms >= 0 for ms in frame.phases_ms.values())


def test_the_sessions_take_turns_to_step_first(monkeypatch):
    loop = Loop([Session("square"), Session("square")])
    order = []
    for index, session in enumerate(loop.sessions):
        monkeypatch.setattr(session, "step", lambda give_way=None, measured=True, real=session.step, index=index:
                            order.append(index) or real(give_way, measured))
    for _ in range(4):
        loop.tick()
    assert order == [0, 1, 1, 0, 0, 1, 1, 0]
    assert loop.sessions[0].world.xs == loop.sessions[1].world.xs


def test_a_world_gone_non_finite_in_compare_mode_is_reported_by_its_own_index():
    loop = Loop([Session("square"), Session("square")])
    loop.tick()
    loop.sessions[0].world.xs[0] = float("nan")
    frame = loop.tick()     # the second frame steps B first
    assert frame.reset == [0]
    assert loop.sessions[0].world.is_finite()


def test_a_world_gone_non_finite_is_reported_and_restarted():
    loop = Loop([Session("square")])
    loop.sessions[0].world.xs[0] = float("nan")
    frame = loop.tick()
    assert frame.reset == [0]
    assert loop.sessions[0].world.is_finite()


def test_the_frame_that_pauses_carries_the_metrics_of_the_world_it_leaves():
    loop = Loop([Session("square")])
    loop.push(Kick("right"))
    loop.tick()
    loop.push(Pause(True))
    frame = loop.tick(measure=False)
    assert frame.metrics is not None
    assert frame.metrics[0].kinetic == loop.sessions[0].metrics().kinetic > 0


def slowed(session: Session, seconds: float, monkeypatch) -> Session:
    """The session, each of its steps taking `seconds` longer."""
    real_step = session.step

    def slow_step(give_way=None, measured=True) -> bool:
        time.sleep(seconds)
        return real_step(give_way, measured)

    monkeypatch.setattr(session, "step", slow_step)
    return session


def run_frames(loop: Loop, count: int, on_frame=None, **run_options) -> list:
    """`count` frames of `loop.run` at 60 a second, on a worker thread;
    `on_frame(frames)` after each."""
    frames, stop = [], threading.Event()

    def show(frame) -> None:
        frames.append(frame)
        if on_frame is not None:
            on_frame(frames)
        if len(frames) >= count:
            stop.set()

    worker = threading.Thread(target=loop.run, args=(60, show, stop), kwargs=run_options)
    worker.start()
    worker.join(timeout=10)
    assert not worker.is_alive()
    return frames


def test_run_measures_by_time_so_a_slow_worlds_figures_stay_fresh(monkeypatch):
    # A frame takes longer than the measure period.
    loop = Loop([slowed(Session("square"), 0.06, monkeypatch)])
    frames = run_frames(loop, 8, measure_period=0.05)
    assert all(frame.metrics is not None for frame in frames)


def test_run_measures_a_fast_world_at_the_measure_period_only():
    started = time.monotonic()
    frames = run_frames(Loop([Session("square")]), 30, measure_period=0.2)
    measured = sum(frame.metrics is not None for frame in frames)
    assert 1 <= measured <= (time.monotonic() - started) / 0.2 + 1 < len(frames)


def test_run_slows_down_instead_of_stalling(monkeypatch):
    """A step slower than the frame time: frames keep coming at the step's
    pace, the factor says how slow, and inputs are still applied."""
    loop = Loop([slowed(Session("square"), 0.05, monkeypatch)])  # three frame times

    def kick_at_the_third(frames) -> None:
        if len(frames) == 3:
            loop.push(Kick("right"))

    frames = run_frames(loop, 12, kick_at_the_third)
    factors = [f.realtime_factor for f in frames[4:] if f.realtime_factor is not None]
    assert factors and all(factor < 0.5 for factor in factors)
    assert [s.input for f in frames for s in f.applied] == [Kick("right")]


def test_run_sleeps_while_paused_and_wakes_for_an_input():
    loop = Loop([Session("square")])
    loop.push(Pause(True))
    frames, stop = [], threading.Event()
    worker = threading.Thread(target=loop.run, args=(60, frames.append, stop))
    worker.start()
    time.sleep(0.3)
    assert len(frames) == 1  # the pause itself, then nothing
    loop.push(Step())
    deadline = time.monotonic() + 5
    while len(frames) < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    stop.set()
    worker.join(timeout=5)
    assert not worker.is_alive()
    assert frames[1].stepped == 1 and loop.frame == 1


def test_an_input_the_session_refuses_is_reported_and_the_rest_applied():
    loop = Loop([Session("square")], record=True)
    loop.push(SwitchScene("nope"))
    loop.push(Kick("right"))
    frame = loop.tick()
    assert frame.errors == [f"unknown scene 'nope'; choose from {', '.join(SCENES)}"]
    assert loop.sessions[0].scene == "square"
    assert [s.input for s in loop.log] == [Kick("right")]


def test_a_frame_lists_the_parameter_changes_it_applied_with_the_choices_around_them():
    from app.inputs import Choose, SetParams
    from app.loop import ParamChange

    loop = Loop([Session("cloth"), Session("cloth")])
    loop.push(Kick("right"))
    loop.push(SetParam("gravity", 5.0))
    loop.push(SetParams((("tear", 0.5), ("iterations", 3))))
    loop.push(SetParam("gravity", 5.0))  # no change: not listed
    loop.push(SetParam("gravity", 1e9))  # refused: not listed
    frame = loop.tick()
    first, second = {}, {"gravity": 5.0}
    third = {"gravity": 5.0, "tear": 0.5, "iterations": 3}
    assert frame.changes == [
        ParamChange(SetParam("gravity", 5.0), (first, first), (second, second)),
        ParamChange(SetParams((("tear", 0.5), ("iterations", 3))), (second, second), (third, third)),
    ]
    loop.push(Choose((("gravity", 5.0),)))
    frame = loop.tick()
    assert frame.changes == [ParamChange(Choose((("gravity", 5.0),)), (third, third), (second, second))]
    assert all(session.overrides == second for session in loop.sessions)


def heavy_cloth() -> Session:
    # 50 passes x 10 substeps: a frame of tens of milliseconds, 500 passes.
    return Session("cloth", {"iterations": 50, "substeps": 10})


def test_a_hold_stops_the_step_between_passes_until_released_and_is_not_physics_time():
    loop = Loop([heavy_cloth()])
    loop.tick()
    reference = heavy_cloth()
    reference.step()
    loop.hold()
    releaser = threading.Timer(0.06, loop.release)
    started = time.perf_counter()
    releaser.start()
    frame = loop.tick()
    elapsed = time.perf_counter() - started
    releaser.join()
    session = loop.sessions[0]
    assert elapsed >= 0.06 and 0.05 <= session.gave_way <= elapsed
    assert frame.phases_ms["sticks"] < (elapsed - 0.05) * 1000.0  # the time given way is not the sticks'

    reference.step()
    assert session.world.positions() == reference.world.positions()  # the same frame, only later


def test_a_hold_nobody_releases_ends_by_itself():
    loop = Loop([heavy_cloth()])
    loop.hold()
    started = time.perf_counter()
    loop.tick()
    assert loop.sessions[0].gave_way <= HOLD_LIMIT + 0.05
    assert time.perf_counter() - started < HOLD_LIMIT + 2.0
    loop.hold()
    loop.release()
    loop.tick()
    assert loop.sessions[0].gave_way == 0.0


def test_a_stream_of_holds_slows_the_step_but_never_stops_it():
    """An input every few milliseconds (a drag): the worker gives way at most
    half the time."""
    loop = Loop([heavy_cloth()])
    stop = threading.Event()

    def drag() -> None:
        while not stop.is_set():
            loop.hold()
            time.sleep(0.005)

    dragger = threading.Thread(target=drag)
    dragger.start()
    waited = 0.0
    try:
        started = time.perf_counter()
        while time.perf_counter() - started < 1.0:
            loop.tick()
            waited += loop.sessions[0].gave_way
        elapsed = time.perf_counter() - started
    finally:
        stop.set()
        dragger.join()
    assert 0.0 < waited < 0.6 * elapsed


class FakeClock:
    """The loop's clock, advanced only by the work it does and the waits it asks for."""

    def __init__(self) -> None:
        self.now = 0.0
        self.stop_at = float("inf")

    def monotonic(self) -> float:
        return self.now

    def perf_counter(self) -> float:
        return time.perf_counter()


class FakeStop:
    def __init__(self, clock: FakeClock) -> None:
        self.clock = clock

    def is_set(self) -> bool:
        return self.clock.now >= self.clock.stop_at

    def wait(self, seconds: float) -> bool:
        self.clock.now += seconds
        return self.is_set()


def run_on_fake_clock(monkeypatch, frame_costs, seconds: float = 1.0) -> list[tuple[float, object]]:
    """Run the loop for `seconds` of a fake clock, each step costing the next
    of `frame_costs` (seconds); returns (time handed over, frame) of each frame."""
    import app.loop

    clock = FakeClock()
    clock.stop_at = seconds
    monkeypatch.setattr(app.loop, "time", clock)
    session = Session("square")
    real_step = session.step
    costs = iter(frame_costs)

    def step(give_way=None, measured=True) -> bool:
        clock.now += next(costs)
        return real_step(give_way, measured)

    monkeypatch.setattr(session, "step", step)
    loop = Loop([session])
    shown: list[tuple[float, object]] = []
    loop.run(60, lambda frame: shown.append((clock.now, frame)), FakeStop(clock))
    return shown


def test_run_makes_up_a_late_frame_and_keeps_real_time(monkeypatch):
    """One frame held up for 40 ms (the process had no core): the next ones
    come sooner, so a second still holds 60 frames, and never two at once,
    which the screen would show as one."""
    costs = [0.001] * 10 + [0.040] + [0.001] * 1000
    shown = run_on_fake_clock(monkeypatch, costs)
    assert len(shown) == 60
    gaps = [b - a for (a, _), (b, _) in zip(shown, shown[1:])]
    assert min(gaps) >= 0.5 / 60 - 1e-9
    assert max(gaps) > 0.040  # the stalled frame, made up afterwards
    assert shown[-1][1].realtime_factor > 0.98


def test_run_far_behind_runs_slower_than_real_time_without_bursts(monkeypatch):
    """Every frame takes two frame times: the simulation runs at half speed,
    not in a hurry to make up what it never can."""
    shown = run_on_fake_clock(monkeypatch, [2 / 60] * 1000, seconds=2.0)
    gaps = [b - a for (a, _), (b, _) in zip(shown, shown[1:])]
    assert min(gaps) >= 2 / 60
    assert 0.45 < shown[-1][1].realtime_factor < 0.5


def test_the_worker_gives_way_while_it_renders_a_big_picture_and_counts_it_out_of_render():
    loop = Loop([Session("cloth", {}, (160, 60))])
    waits = []

    def give_way() -> float:
        waits.append(0.01)
        time.sleep(0.01)  # the UI's turn
        return 0.01

    loop._give_way = give_way
    started = time.perf_counter()
    frame = loop.tick(step=False)
    wall_ms = (time.perf_counter() - started) * 1000.0
    # Once before the render, as ever, and then during it, every so many sticks and rows.
    assert len(waits) > 2
    assert frame.rows == loop.render()[0]
    # The waits during the render (all but the first) are not the render's.
    assert frame.phases_ms["render"] <= wall_ms - (len(waits) - 1) * 10.0
