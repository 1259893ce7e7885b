"""What the user is doing, apart from how it is shown: the scene, the world,
the parameters they chose, stepping and recovery. No Textual here, so the
command line, the recorder and tests drive it directly.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Mapping
from typing import Any

from physics import PARAM_SPECS, SCENES, SPECS_BY_NAME, Params, World, measure, unknown_name
from physics.metrics import Convergence, Metrics, stick_errors, watched_step

GRAB_RADIUS = 2.5  # cells: near enough to a point to pick it up


class Session:
    """A scene, its world, and the parameters in force.

    Parameters come in layers: the defaults, then the scene's recommendations
    (the cloth tears, the wheel is soft), then the user's own choices
    (`overrides`: flags, presets, sliders). Switching scenes swaps the middle
    layer and keeps the user's choices.
    """

    def __init__(self, scene: str = "square", overrides: dict[str, Any] | None = None,
                 world_size: tuple[int, int] = (40, 20)) -> None:
        if scene not in SCENES:
            raise ValueError(f"unknown scene {scene!r}; choose from {', '.join(SCENES)}")
        self.scene = scene
        self.world_size = world_size
        self.overrides: dict[str, float | int] = {}
        self.params = self.defaults
        self.physics_ms = 0.0
        # Whether its measured frames (`step`'s `measured`) are watched, pass
        # by pass (`convergence`): while someone looks. Each is replayed on a
        # copy, so frames nobody looks at cost nothing extra.
        self.watched = False
        self.gave_way = 0.0
        self.world = self._build()
        if overrides:
            self.update(overrides)

    # -- parameters ---------------------------------------------------------

    @property
    def defaults(self) -> Params:
        """What the parameters are without the user's choices: the scene's."""
        return SCENES[self.scene].params()

    def update(self, changes: dict[str, Any]) -> Params:
        """Apply the user's parameter choices, all or none (ValueError names the bad one).

        A value the user set is their choice even when it equals the scene's
        own: it follows them into the next scene until `reset_param` (the
        `d` key) hands it back to the scene.
        """
        unknown = set(changes) - set(SPECS_BY_NAME)
        if unknown:
            raise ValueError(unknown_name(min(unknown)))
        params = self.defaults.replace(**{**self.overrides, **changes})
        self.overrides = {spec.name: getattr(params, spec.name) for spec in PARAM_SPECS
                          if spec.name in self.overrides or spec.name in changes}
        self._apply(params)
        return params

    def set_param(self, name: str, value: float | int) -> Params:
        return self.update({name: value})

    def reset_param(self, name: str) -> Params:
        """Back to what the scene recommends (or the default)."""
        self.overrides.pop(name, None)
        return self.update({})

    def reset_all(self) -> Params:
        self.overrides.clear()
        return self.update({})

    def choose(self, choices: Mapping[str, float | int]) -> Params:
        """Make `choices` the user's whole set of choices (undo and redo)."""
        self.overrides.clear()
        return self.update(dict(choices))

    def _apply(self, params: Params) -> None:
        self.params = params
        self.world.params = params  # takes effect on the next frame

    # -- scenes ---------------------------------------------------------------

    def switch_scene(self, name: str) -> None:
        if name not in SCENES:
            raise ValueError(f"unknown scene {name!r}; choose from {', '.join(SCENES)}")
        self.scene = name
        self.params = self.defaults.replace(**self.overrides)
        self.world = self._build()

    def restart(self) -> None:
        """The current scene from its start, with the parameters in force."""
        self.world = self._build()

    def _build(self) -> World:
        width, height = self.world_size
        world = SCENES[self.scene](self.params, width, height)
        # Until a frame is watched: the errors as built, and no passes.
        self.convergence: Convergence = stick_errors(world)
        return world

    # -- hands on the world -----------------------------------------------------

    def kick(self, direction: str) -> None:
        """"left", "right" or "up", as the arrow keys."""
        if direction == "up":
            self.world.kick(-1, vertical=True)
        else:
            self.world.kick(-1 if direction == "left" else 1)

    def nearest(self, x: float, y: float) -> int | None:
        """The point nearest (x, y), if one is within reach of a click there."""
        return self.world.nearest_point(x, y, GRAB_RADIUS)

    def hold(self, point: int, x: float, y: float) -> None:
        """Hold `point` and pull it towards (x, y)."""
        self.world.grab(point)
        self.world.drag_to(x, y)

    def drag(self, x: float, y: float, place: bool = False) -> None:
        """Pull the held point towards (x, y); `place` puts it there at once
        (time stands still while paused)."""
        self.world.drag_to(x, y)
        if place:
            self.world.place_held()

    def release(self) -> None:
        self.world.release()

    def flip_pin(self, point: int) -> None:
        """Pin `point` where it is, or free it."""
        self.world.set_pinned(point, not self.world.pinned(point))

    # -- running ------------------------------------------------------------

    def step(self, give_way: Callable[[], float] | None = None, measured: bool = True) -> bool:
        """One frame. False when the world went non-finite and was restarted.

        `give_way` is called between relaxation passes (see `World.step`) and
        returns the seconds it waited for another thread, which are not the
        physics' (`gave_way`: the last frame's, in the sticks phase).
        `measured`: whether the frame's metrics are taken (`Loop.tick`); only
        such a frame is watched, so that the worst error and the readout's
        strain shown beside it are of one frame. (Watched once asked, the
        frame after the readout asked, they differed while the world moved:
        the pile's "strain 0.1%" beside "worst 12.8%".)"""
        before = copy.deepcopy(self.world) if self.watched and measured else None
        waited = 0.0

        def on_pass() -> None:
            nonlocal waited
            waited += give_way()

        start = time.perf_counter()
        self.world.step(on_pass if give_way is not None else None)
        self.gave_way = waited
        elapsed_ms = (time.perf_counter() - start - waited) * 1000.0
        # A short moving average: steady enough to read, quick to follow a change.
        self.physics_ms += (elapsed_ms - self.physics_ms) * 0.1
        if not self.world.is_finite():
            self.restart()
            return False
        if before is not None:
            self.convergence = watched_step(before, give_way)
        return True

    def metrics(self) -> Metrics:
        return measure(self.world)
