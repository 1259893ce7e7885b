"""The simulation: Verlet points, distance sticks (PBD or XPBD), bounds, kicks, drags;
contacts between bodies and with obstacles, ropes, struts and areas.

State lives in flat lists indexed by point or stick number, because CPython
pays dearly for attribute lookups on per-point objects in the inner loops.
With default `Params` a frame is exactly the original program's frame
(see shared/reference/original.md): kick, integrate, then `iterations` times
every stick in creation order followed by every point's bounds. Contacts and
the shape constraints join that loop only in worlds that have something for
them (two bodies, an obstacle, a rope, a strut or an area), so the original's
frame runs exactly as it did.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from time import perf_counter

from . import contacts
from .constraints import (AIR_COMPLIANCE, KINDS, ROPE, STICK, signed_area, solve_areas, solve_one_sided,
                          solve_shapes)
from .params import SPECS_BY_NAME, Params, alpha_tilde, substep_time

# The phases of a step, in the order `World.phase_seconds` holds them.
PHASES = ("integrate", "sticks", "contacts", "bounds", "tear")


class World:
    # The one safety net for stability: no bounce speeds a point up beyond
    # this many cells per frame (so bounce > 1 cannot pump energy for ever);
    # with classic_bounce 0, one that came in faster leaves no faster than
    # it came (`_capped`).
    # Frantic kicking sends the classic square at 60 at most, so the original's
    # behaviour is untouched.
    MAX_SPEED = 120.0
    # The original has no ceiling. This one stands far above the view (frantic
    # kicking sends the classic square 30 heights up) so that nothing flung up,
    # or falling up under negative gravity, is lost for ever.
    CEILING_HEIGHTS = 50
    # Box2D's restitution threshold: an impact slower than the speed gravity
    # gives in this many frames (g·timestep each; 2 is a fall of about a
    # cell at the defaults) does not bounce. A point resting on the floor
    # sinks into it every substep, by g·h² and by what the body's weight on
    # it adds; bounced back, that kept every resting body jittering for ever
    # (the ragdoll lying still showed a kinetic energy of 7.87, the wheel,
    # whose rim's lowest point bears its weight, 0.79). Not in the
    # original's every-pass bounce.
    RESTING_SPEED = 2.0
    # What a held point weighs, in points, while the hand holds it to the
    # cursor (a pinned one stays rigid): heavy enough to push the bodies in
    # its way aside, light enough that a jam it is pushed into pushes back.
    # (Rigid, it crushed bodies jammed against a wall, 77% strain, and left
    # points inside them; at 1, the heap held it back up to 20 cells from
    # the cursor; at 10, it crushed the heap into the wall again.)
    HELD_MASS = 3.0
    # The farthest, in cells, a held point moves in a substep near another
    # body (and never more than a radius): with points of radius 0.6, moved
    # a radius a substep, it crushed the heap again (189 to 303 points
    # inside other bodies in three of seven drags through the pile).
    HELD_STEP = 0.3
    # A frame takes PLOW_SUBSTEPS times its substeps while bodies are in the
    # held point's way and it has fallen PLOW_BEHIND cells behind the hand
    # (`_plow_substeps`), each substep moving it at most HELD_STEP again: at
    # HELD_STEP a substep alone, the heap held it 5.8 to 8 cells behind.
    # Kept closer than that, within a cell (up to 4 times the substeps), it
    # pushed the bodies jammed against a wall into each other (at radius 0.6,
    # 300 to 400 points inside), where trailing a little let the jam push back.
    PLOW_BEHIND = 2.0
    PLOW_SUBSTEPS = 2
    # With self_collision, a point and a stick of its own body joined by a
    # path of sticks at most this many cells long at rest do not collide
    # (`near`): those are the sticks of its own cells and the next ones,
    # which a grid of sticks (no shear stiffness) folds flat onto each other
    # as it drapes. Pushed off them, every cloth point was in contact with a
    # dozen sticks at rest (a cloth 15 times as slow), and the drape, whose
    # rows lie flat on each other over the ball, writhed as a blob (strain
    # 150-380%) once switched on, never came to rest from the start. Measured
    # over drapes and strips of cloth folding on the floor: at 4.5 and 6.5
    # cells some still writhed or went through themselves, at 9.5 and 12 the
    # drape without friction writhed; at 8 none did.
    SELF_REACH = 8.0

    def __init__(self, width: int = 40, height: int = 20, params: Params | None = None) -> None:
        if width < 3 or height < 3:
            raise ValueError(f"world size must be at least 3x3, got {width}x{height}")
        self.width = width
        self.height = height
        self.params = params if params is not None else Params()
        self.right = float(width - 2)
        self.floor = float(height - 2)
        self.ceiling = -float(height * self.CEILING_HEIGHTS)
        self.xs: list[float] = []
        self.ys: list[float] = []
        self.old_xs: list[float] = []
        self.old_ys: list[float] = []
        self.inv_mass: list[float] = []
        # Where each point was added: the shape its body keeps (`shapes`).
        self.home_xs: list[float] = []
        self.home_ys: list[float] = []
        # Active sticks, in creation order; a torn stick leaves these lists.
        self.stick_a: list[int] = []
        self.stick_b: list[int] = []
        self.rest: list[float] = []
        # STICK, ROPE or STRUT (physics.constraints), per active stick.
        self.stick_kind: list[int] = []
        # Static obstacles: circles (x, y, r) and segments (x1, y1, x2, y2).
        self.circles: list[tuple[float, float, float]] = []
        self.segments: list[tuple[float, float, float, float]] = []
        # Closed loops of points whose area is held: (points, rest area).
        self.areas: list[tuple[list[int], float]] = []
        self.broken = 0
        self.frame = 0
        self._solver_sticks: list[tuple[int, int, float, int]] | None = None
        self._one_sided: list[tuple[int, int, float, int]] | None = None
        self._bodies: list[int] | None = None
        self._body_count = 0
        self._joined: list[bool] | None = None
        self._closed_points: list[bool] | None = None
        self._loops: list[list[int] | None] | None = None
        self._shapes: list[tuple[list[int], list[float], list[float]]] | None = None
        self._plan: tuple | None = None
        self._near: list[frozenset[int]] | None = None
        self._folds: bool | None = None
        # The side of a stick each point near it is kept on, by
        # physics.contacts: carried from substep to substep while the pair
        # lasts, so a contact still unresolved at a frame's end is pushed
        # back out the way it came in. Keys: stick * point_count + point.
        self.contact_sides: dict[int, float] = {}
        # The broad phase's grid of sticks, kept while they cover the same cells (`contacts._stick_grid`).
        self.stick_grid = None
        self._held: int | None = None
        self._held_mass = 0.0
        self._target = (0.0, 0.0)
        # The substep count the stored velocities (x - old_x) are measured in.
        self._velocity_substeps = self.params.substeps
        # Seconds the last step spent in each of PHASES: a few clock reads a
        # frame, nothing per point.
        self.phase_seconds = (0.0, 0.0, 0.0, 0.0, 0.0)
        # Where each point's own motion took it in the last integration
        # (`_integrate`), for the bounces (`_bounds`, `contacts._surface`).
        self.moved_xs: list[float] = self.xs
        self.moved_ys: list[float] = self.ys

    # -- building ---------------------------------------------------------------

    def add_point(self, x: float, y: float, pinned: bool = False) -> int:
        self.xs.append(float(x))
        self.ys.append(float(y))
        self.old_xs.append(float(x))
        self.old_ys.append(float(y))
        self.home_xs.append(float(x))
        self.home_ys.append(float(y))
        self.inv_mass.append(0.0 if pinned else 1.0)
        self._changed_sticks()
        return len(self.xs) - 1

    def add_stick(self, a: int, b: int, kind: str = "stick", length: float | None = None) -> int:
        """Join points a and b; returns the stick's index.

        `kind`: "stick" holds the length both ways, "rope" only resists
        stretching, "strut" only resists squashing. `length`: the rest
        length, by default the points' current distance.
        """
        n = len(self.xs)
        if not (0 <= a < n and 0 <= b < n) or a == b:
            raise ValueError(f"a stick needs two different points of 0..{n - 1}, got {a} and {b}")
        if kind not in KINDS:
            raise ValueError(f"a stick's kind must be one of {', '.join(KINDS)}, got {kind!r}")
        if length is not None and not (length > 0.0 and math.isfinite(length)):
            raise ValueError(f"a stick's length must be a positive number, got {length!r}")
        self.stick_a.append(a)
        self.stick_b.append(b)
        self.stick_kind.append(KINDS[kind])
        dx, dy = self.xs[b] - self.xs[a], self.ys[b] - self.ys[a]
        # The solver's own formula for the length, so a stick left alone is
        # exactly satisfied.
        self.rest.append(math.sqrt(dx * dx + dy * dy) if length is None else float(length))
        self._changed_sticks()
        return len(self.rest) - 1

    def add_circle(self, x: float, y: float, r: float) -> int:
        """A static circle no point enters; returns its index."""
        if not (r > 0.0 and all(math.isfinite(v) for v in (x, y, r))):
            raise ValueError(f"a circle needs a finite centre and a positive radius, got ({x}, {y}, {r})")
        self.circles.append((float(x), float(y), float(r)))
        self._plan = None
        return len(self.circles) - 1

    def add_segment(self, x1: float, y1: float, x2: float, y2: float) -> int:
        """A static segment no point crosses; returns its index."""
        if not all(math.isfinite(v) for v in (x1, y1, x2, y2)) or (x1, y1) == (x2, y2):
            raise ValueError(f"a segment needs two different finite ends, got ({x1}, {y1}) and ({x2}, {y2})")
        self.segments.append((float(x1), float(y1), float(x2), float(y2)))
        self._plan = None
        return len(self.segments) - 1

    def add_area(self, loop: list[int]) -> int:
        """Fill the closed loop of points with air holding the area it
        encloses now, as hard as `params.pressure`; returns the constraint's
        index."""
        n = len(self.xs)
        if len(loop) < 3 or len(set(loop)) != len(loop) or not all(0 <= i < n for i in loop):
            raise ValueError(f"an area needs three or more different points of 0..{n - 1}, got {loop}")
        loop = list(loop)
        self.areas.append((loop, signed_area(self.xs, self.ys, loop)))
        self._plan = None
        return len(self.areas) - 1

    def _changed_sticks(self) -> None:
        self._changed_masses()
        self._one_sided = None
        self._bodies = None
        self._joined = None
        self._loops = None
        self._closed_points = None
        self._shapes = None
        self._near = None
        self._folds = None
        self.contact_sides = {}
        self.stick_grid = None

    def _changed_masses(self) -> None:
        self._plan = None
        self._solver_sticks = None

    # -- reading ----------------------------------------------------------------

    @property
    def point_count(self) -> int:
        return len(self.xs)

    @property
    def stick_count(self) -> int:
        return len(self.rest)

    def positions(self) -> list[tuple[float, float]]:
        return list(zip(self.xs, self.ys))

    def sticks(self) -> list[tuple[int, int]]:
        return list(zip(self.stick_a, self.stick_b))

    def pinned(self, i: int) -> bool:
        mass = self._held_mass if i == self._held else self.inv_mass[i]
        return mass == 0.0

    def strains(self) -> list[float]:
        """|length - rest| / rest of every active stick, in stick order; a
        slack rope or a stretched strut is not strained."""
        xs, ys = self.xs, self.ys
        hypot = math.hypot
        strains = [
            abs(hypot(xs[b] - xs[a], ys[b] - ys[a]) - r) / r if r > 0 else 0.0
            for a, b, r in zip(self.stick_a, self.stick_b, self.rest)
        ]
        if self._one_sided_sticks():
            for k, kind in enumerate(self.stick_kind):
                if kind != STICK:
                    a, b = self.stick_a[k], self.stick_b[k]
                    if (hypot(xs[b] - xs[a], ys[b] - ys[a]) < self.rest[k]) == (kind == ROPE):
                        strains[k] = 0.0
        return strains

    def bodies(self) -> list[int]:
        """The body of every point: points joined by sticks (of any kind) are
        one body, numbered from 0 in order of their first point."""
        if self._bodies is None:
            parent = list(range(len(self.xs)))

            def root(i: int) -> int:
                while parent[i] != i:
                    parent[i] = parent[parent[i]]
                    i = parent[i]
                return i

            for a, b in zip(self.stick_a, self.stick_b):
                ra, rb = root(a), root(b)
                if ra != rb:
                    parent[max(ra, rb)] = min(ra, rb)
            number: dict[int, int] = {}
            self._bodies = [number.setdefault(root(i), len(number)) for i in range(len(self.xs))]
            self._body_count = len(number)
        return self._bodies

    def body_points(self) -> dict[int, list[int]]:
        """The points of every body, by body, in body order."""
        members: dict[int, list[int]] = {}
        for i, body in enumerate(self.bodies()):
            members.setdefault(body, []).append(i)
        return members

    def joined(self) -> list[bool]:
        """Whether each point joins two or more sticks: the end of a stick
        that is not joined is a free end, which another body may go round."""
        if self._joined is None:
            count = [0] * len(self.xs)
            for a, b in zip(self.stick_a, self.stick_b):
                count[a] += 1
                count[b] += 1
            self._joined = [c > 1 for c in count]
        return self._joined

    def closed_points(self) -> list[bool]:
        """Whether each point is of a closed body (`loops`)."""
        if self._closed_points is None:
            loops = self.loops()
            self._closed_points = [loops[body] is not None for body in self.bodies()]
        return self._closed_points

    def near(self) -> list[frozenset[int]]:
        """For every point, the points joined to it by a path of sticks at
        most SELF_REACH cells long at rest, itself among them."""
        if self._near is None:
            links = self._links()
            self._near = [frozenset(_within(p, links, self.SELF_REACH)) for p in range(len(self.xs))]
        return self._near

    def _links(self) -> list[list[tuple[int, float]]]:
        """For every point, (the point at a stick's other end, its rest length)."""
        links: list[list[tuple[int, float]]] = [[] for _ in self.xs]
        for a, b, r in zip(self.stick_a, self.stick_b, self.rest):
            links[a].append((b, r))
            links[b].append((a, r))
        return links

    def loops(self) -> list[list[int] | None]:
        """For every body, its outline if it is closed, else None. A body is
        closed when a stick joins each two corners next to each other on
        its convex hull as it was built (where its points were added: a
        square, a triangle, the tyre's rim), whatever shape it is in now
        (read first with the tyre kicked into a fold, the hull of where it
        lay then left it open, so shape keeping turned on later missed
        it): it has an inside, which no
        point of another body may be in. The outline goes round the hull
        with the inside on the left of each edge (y grows down: clockwise
        on the screen: the cross product of an edge with the way to a point
        inside is positive). A cloth, a rope or a figure is open."""
        if self._loops is None:
            members = self.body_points()
            joined = set(zip(self.stick_a, self.stick_b))
            joined |= {(b, a) for a, b in joined}
            self._loops = [None] * self._body_count
            for body, points in members.items():
                hull = _hull(self.home_xs, self.home_ys, points) if len(points) >= 3 else []
                if len(hull) >= 3 and all((a, b) in joined for a, b in zip(hull, hull[1:] + hull[:1])):
                    self._loops[body] = hull
        return self._loops

    def shapes(self) -> list[tuple[list[int], list[float], list[float]]]:
        """For every closed body (`loops`), the shape `params.shape` keeps:
        (its points, their x and y where they were added, about their
        centroid there)."""
        if self._shapes is None:
            loops = self.loops()
            self._shapes = []
            for body, points in self.body_points().items():
                if loops[body] is not None:
                    hxs = [self.home_xs[i] for i in points]
                    hys = [self.home_ys[i] for i in points]
                    cx, cy = sum(hxs) / len(points), sum(hys) / len(points)
                    self._shapes.append((points, [x - cx for x in hxs], [y - cy for y in hys]))
        return self._shapes

    def folds(self) -> bool:
        """Whether a body reaches round further than `SELF_REACH` from some
        point of its own: a point meets its own body's sticks only beyond
        those it is near, so without one `self_collision` has nothing to do.
        (An upper bound: a braced square 10 cells wide counts, though its
        sticks out of a corner's reach all end at points within it.) The
        search stops at the first such point, and leaves `near` alone: read
        after a tear, all of it cost 34.5 ms for a cloth of 120×60."""
        if self._folds is None:
            links, reach = self._links(), self.SELF_REACH
            self._folds = any(len(_within(p, links, reach)) < len(points)
                              for points in self.body_points().values() for p in points)
        return self._folds

    def idle_params(self) -> dict[str, str]:
        """The parameters with nothing in this world to act on, each with
        what is missing: the panel dims them (a newcomer tuned `pressure` in
        the pile, `self_collision` in the pile and the drape at rest, and
        saw nothing change, nor anything saying why)."""
        idle: dict[str, str] = {}
        if not self.areas:
            idle["pressure"] = "no closed loop here has air (the wheel's tyre has)"
        if not self.shapes():
            idle["shape"] = "no closed body here (a square, a triangle, the tyre) to keep in shape"
        if not self.folds():
            idle["self_collision"] = (f"no body here reaches more than {self.SELF_REACH:g} cells of sticks "
                                      "round itself, to fold onto itself (a cloth, a rope)")
            if self.body_count < 2:
                idle["collisions"] = "one body here, and no other for it to meet"
                if not self.circles and not self.segments:
                    idle["radius"] = "one body here and no obstacle: nothing to keep a radius from"
        return idle

    @property
    def body_count(self) -> int:
        if self._bodies is None:    # read every substep: no call when known
            self.bodies()
        return self._body_count

    def is_finite(self) -> bool:
        isfinite = math.isfinite
        return all(isfinite(v) for v in self.xs) and all(isfinite(v) for v in self.ys)

    @property
    def substep_time(self) -> float:
        return substep_time(self.params)

    @property
    def resting_speed(self) -> float:
        """The impact speed, in cells a substep, at or below which a contact
        does not bounce (`RESTING_SPEED`)."""
        params = self.params
        return self.RESTING_SPEED * abs(params.gravity) * params.timestep * substep_time(params)

    # -- input ------------------------------------------------------------------

    def kick(self, direction: int, vertical: bool = False) -> None:
        """Give every free point but a held one `params.kick` cells per
        frame of velocity.

        `direction` +1 is right (or down when vertical), -1 left (or up): as the
        original, the old position moves back so the next step sees the speed.
        No kick takes a point past MAX_SPEED along its axis, the fastest the
        swept test is made for: keys mashed 30 times a frame sent the pile
        at 440 cells a frame by the tenth frame. (The original's square,
        kicked frantically, stays under half of it.)
        """
        self._match_velocity_substeps()
        amount = direction * self.params.kick / self.params.substeps
        cap = self.MAX_SPEED / self.params.substeps
        now, old = (self.ys, self.old_ys) if vertical else (self.xs, self.old_xs)
        held = self._held
        for i, w in enumerate(self.inv_mass):
            if w != 0.0 and i != held:
                kicked = old[i] - amount
                speed = now[i] - kicked
                old[i] = kicked if -cap <= speed <= cap else now[i] - (cap if speed > 0.0 else -cap)

    def nearest_point(self, x: float, y: float, radius: float) -> int | None:
        best, best_d2 = None, radius * radius
        for i, (px, py) in enumerate(zip(self.xs, self.ys)):
            d2 = (px - x) ** 2 + (py - y) ** 2
            if d2 <= best_d2:
                best, best_d2 = i, d2
        return best

    def set_pinned(self, i: int, pinned: bool) -> None:
        """Pin point i where it is (at rest), or free it."""
        if i == self._held:
            self._held_mass = 0.0 if pinned else 1.0
            return
        self.inv_mass[i] = 0.0 if pinned else 1.0
        self.old_xs[i], self.old_ys[i] = self.xs[i], self.ys[i]
        self._changed_masses()

    def grab(self, i: int) -> None:
        """Hold point i: it follows `drag_to` targets, held to each on a
        stiff attachment that contacts can push it off (a pinned point is
        moved as it is, rigidly)."""
        self.release()
        self._held = i
        self._held_mass = self.inv_mass[i]
        self._target = (self.xs[i], self.ys[i])
        self.inv_mass[i] /= self.HELD_MASS
        self._changed_masses()

    def drag_to(self, x: float, y: float) -> None:
        """Where the held point should be at the end of the next frame."""
        self._target = (min(max(x, 0.0), self.right), min(max(y, self.ceiling), self.floor))

    def place_held(self) -> None:
        """Put the held point on its target at once (or as near as the
        obstacles let it), at rest: how a drag moves it while time stands
        still."""
        held = self._held
        if held is not None:
            self._place_held(held, self.xs[held], self.ys[held], *self._target)
            self.old_xs[held], self.old_ys[held] = self.xs[held], self.ys[held]

    def release(self) -> None:
        """Let go of the held point; it keeps the speed of its last frame's move."""
        if self._held is None:
            return
        self.inv_mass[self._held] = self._held_mass
        if self._held_mass == 0.0:
            self.old_xs[self._held], self.old_ys[self._held] = self.xs[self._held], self.ys[self._held]
        self._held = None
        self._changed_masses()

    @property
    def held(self) -> int | None:
        return self._held

    # -- stepping ---------------------------------------------------------------

    def step(self, on_pass: Callable[[], None] | None = None) -> None:
        """Advance one frame: `substeps` times integrate then relax; then tear.

        `on_pass`, when given, is called after every relaxation pass (sticks
        then bounds), so a replay can watch the solve converge; it costs one
        test a pass, nothing per stick.
        """
        more = 1 if self._held is None else self._plow_substeps()
        if more == 1:
            self._step(on_pass)
            return
        params = self.params
        self.params = params.replace(substeps=params.substeps * more)
        try:
            self._step(on_pass)
        finally:
            self.params = params
            self._match_velocity_substeps()

    def _plow_substeps(self) -> int:
        """How many times its substeps this frame takes: PLOW_SUBSTEPS (as
        far as the most substeps allowed) when the held point is farther
        behind the hand than PLOW_BEHIND and than its substeps may move it
        near other bodies, and some are in its way; otherwise 1."""
        held = self._held
        if self.params.collisions != 1 or self.body_count < 2:
            return 1
        x, y = self.xs[held], self.ys[held]
        to_x, to_y = self._target
        n = self.params.substeps
        reach = n * min(self.params.radius, self.HELD_STEP)
        if math.hypot(to_x - x, to_y - y) <= max(reach, self.PLOW_BEHIND) \
                or not self._passes_another_body(held, x, y, to_x, to_y):
            return 1
        return max(1, min(self.PLOW_SUBSTEPS, SPECS_BY_NAME["substeps"].maximum // n))

    def _step(self, on_pass: Callable[[], None] | None) -> None:
        params = self.params
        if params.substeps != self._velocity_substeps:
            self._match_velocity_substeps()
        plan = self._plan
        if plan is None or plan[0] is not params:
            plan = self._plan = self._plan_for(params)
        _, n, damping, gravity, alpha, keep_in, limits, plain, sticks, shapes, share = plan
        held = self._held
        if held is not None:
            start_x, start_y = self.xs[held], self.ys[held]
            target_x, target_y = self._target
        integrate = relax = extra = bounds = 0.0
        # A held point is put on the hand's path each substep and held there
        # (`_attachment`) in every pass before the contacts, which may push
        # it back. Moved far in one substep near another body, it wedged
        # that body into the rest (a drag through a heap left most of its
        # points inside other bodies), and the swept test, made for straight
        # motion, misjudges the sides of the sticks its body swings through.
        # Near other bodies it moves at most a radius (and HELD_STEP) a
        # substep, so each substep's contacts push them aside before it moves
        # on, and the swept test does not stop its body: a move that short
        # goes through nothing, and stopping it would freeze a drag for good
        # under a body resting on the held point.
        wary = held is not None and params.collisions == 1 and self.body_count > 1
        steady = None
        for sub in range(1, n + 1):
            started = perf_counter()
            if held is not None:
                from_x, from_y = self.xs[held], self.ys[held]
            self._integrate(damping, gravity)
            if shapes:
                # Before the passes, so the sticks, contacts and bounds have
                # the last word; before the held point is put on the hand,
                # which holds it where the hand is; before the contacts are
                # prepared, so the swept test covers this move too.
                solve_shapes(self.xs, self.ys, self.inv_mass, shapes, share)
            if held is not None:
                # Along the drag in equal parts, ending exactly on the target,
                # so that the speed kept on release is the drag's own.
                if sub < n:
                    to_x = start_x + (target_x - start_x) * sub / n
                    to_y = start_y + (target_y - start_y) * sub / n
                else:
                    to_x, to_y = target_x, target_y
                if wary and self._passes_another_body(held, from_x, from_y, to_x, to_y):
                    to_x, to_y = _toward(from_x, from_y, to_x, to_y, min(params.radius, self.HELD_STEP))
                    steady = self.bodies()[held]
                else:
                    steady = None
                self._place_held(held, from_x, from_y, to_x, to_y)
            integrated = perf_counter()
            extras = [] if plain else self._extra_solvers(steady)
            if held is not None and self.inv_mass[held] != 0.0:
                extras.insert(0, self._attachment(held, self.xs[held], self.ys[held]))
            in_extras, in_bounds = self._relax(sticks, params.iterations, alpha, None if plain else self._air(),
                                               extras, keep_in, limits, on_pass)
            extra += in_extras
            bounds += in_bounds
            relaxed = perf_counter()
            integrate += integrated - started
            relax += relaxed - integrated
        if params.tear > 0.0:
            self._tear(params.tear)
        self.phase_seconds = (integrate, relax - extra - bounds, extra, bounds, perf_counter() - relaxed)
        self.frame += 1

    def _plan_for(self, params: Params) -> tuple:
        """What a frame reads from the parameters and from what the world is
        made of, worked out again only when either changes (the plan is
        dropped with new sticks, pins, holds, obstacles or areas): (params,
        substeps, damping a substep, each point's fall a substep, XPBD's
        alpha tilde or None, the bounds function `classic_bounce` picks and
        its arguments, whether the passes solve nothing but the sticks and
        bounds, the sticks as the solver takes them, the closed bodies'
        shapes to keep (empty with `shape` 0) and the share of the way back
        a substep that makes `shape` a frame's). Worked out every frame,
        these cost the original's square a tenth of it."""
        n = params.substeps
        h = substep_time(params)
        damping = params.damping if n == 1 else params.damping ** (1.0 / n)
        alpha = alpha_tilde(params) if params.compliance > 0.0 else None
        limits = (self.inv_mass, self.right, self.floor, self.ceiling, params.bounce, params.wall_bounce,
                  self.MAX_SPEED / n, params.friction, self.resting_speed)
        shapes = self.shapes() if params.shape > 0.0 else []
        plain = not (self._one_sided_sticks() or self._has_air(params) or self._bodies_collide(params)
                     or self.circles or self.segments)
        if plain:
            self.contact_sides = {}     # as `_extra_solvers` would: no pair lasts
        gravity_step = params.gravity * (h * h)
        gravity = [gravity_step * w for w in self.inv_mass]
        keep_in = self._bounds_every_pass if params.classic_bounce == 1 else self._bounds
        share = 1.0 - (1.0 - params.shape) ** (1.0 / n)
        return (params, n, damping, gravity, alpha, keep_in, limits, plain, self._sticks_for_solver(),
                shapes, share)

    def _match_velocity_substeps(self) -> None:
        """Rescale stored velocities when the substep count changes, so that a
        slider move changes accuracy, not speed."""
        n = self.params.substeps
        if n == self._velocity_substeps:
            return
        scale = self._velocity_substeps / n
        xs, ys, oxs, oys = self.xs, self.ys, self.old_xs, self.old_ys
        for i in range(len(xs)):
            oxs[i] = xs[i] - (xs[i] - oxs[i]) * scale
            oys[i] = ys[i] - (ys[i] - oys[i]) * scale
        self._velocity_substeps = n

    def _integrate(self, damping: float, gravity: list[float]) -> None:
        """Verlet for every point at once: comprehensions run far faster than
        an indexed loop. `gravity`: each point's fall a substep (gravity × h²
        × inverse mass), so pinned points, with old == position and no
        gravity, stay put; a held point is placed after this."""
        xs, ys, oxs, oys = self.xs, self.ys, self.old_xs, self.old_ys
        new_xs = [x + (x - ox) * damping for x, ox in zip(xs, oxs)]
        new_ys = [y + ((y - oy) * damping + g) for y, oy, g in zip(ys, oys, gravity)]
        oxs[:] = xs
        oys[:] = ys
        xs[:] = new_xs
        ys[:] = new_ys
        self.moved_xs = new_xs
        self.moved_ys = new_ys

    def _passes_another_body(self, held: int, x0: float, y0: float, x1: float, y1: float) -> bool:
        """Whether a point of another body than the held point's is within
        reach of its move from (x0, y0) to (x1, y1): a stick and a radius,
        so that no stick the move or the held body's own sticks could touch
        is missed."""
        ex, ey = x1 - x0, y1 - y0
        length2 = ex * ex + ey * ey or 1.0      # not moving: t below is 0
        reach = max(self.rest, default=0.0) + self.params.radius
        reach2 = reach * reach
        body = self.bodies()
        mine = body[held]
        for x, y, b in zip(self.xs, self.ys, body):
            if b != mine:
                t = ((x - x0) * ex + (y - y0) * ey) / length2
                t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
                dx = x - x0 - t * ex
                dy = y - y0 - t * ey
                if dx * dx + dy * dy < reach2:
                    return True
        return False

    def _place_held(self, i: int, from_x: float, from_y: float, x: float, y: float) -> None:
        """Move the held point from (from_x, from_y) towards (x, y), as far
        as the obstacles let it."""
        self.old_xs[i], self.old_ys[i] = from_x, from_y
        self.xs[i], self.ys[i] = x, y
        if self.circles or self.segments:
            contacts.keep_held_out_of_obstacles(self, i)
            # The bounds have the last word, as in every relaxation pass.
            self.xs[i] = min(max(self.xs[i], 0.0), self.right)
            self.ys[i] = min(max(self.ys[i], self.ceiling), self.floor)

    def _attachment(self, i: int, x: float, y: float) -> Callable[[], None]:
        """The hand's hold on point i this substep, solved every pass before
        the contacts: the point is put back on (x, y), and then the contacts
        may push it off, so a jam it is pushed into resists it rather than
        being crushed."""
        xs, ys = self.xs, self.ys

        def attach() -> None:
            xs[i] = x
            ys[i] = y

        return attach

    def _extra_solvers(self, steady: int | None = None) -> list[Callable[[], None]]:
        """What each relaxation pass solves after the sticks, this substep:
        ropes and struts, contacts (the air goes before them: `_air`). Empty
        for a world of one body with no obstacles, ropes or struts (the
        original's square).
        `steady`: a body the swept test is not to stop (`contacts.prepare`)."""
        extras: list[Callable[[], None]] = []
        xs, ys, w = self.xs, self.ys, self.inv_mass
        params = self.params
        one_sided = self._one_sided_sticks()
        if one_sided:
            extras.append(lambda: solve_one_sided(xs, ys, w, one_sided))
        bodies = self._bodies_collide(params)
        if not bodies and self.contact_sides:
            self.contact_sides = {}     # no pair lasts while bodies pass through
        if bodies or self.circles or self.segments:
            solve = contacts.prepare(self, bodies, steady)
            if solve is not None:
                extras.append(solve)
        return extras

    def _air(self) -> Callable[[], None] | None:
        """The air in the closed loops (`areas`) this substep, solved in each
        relaxation pass before the sticks; None without air or `pressure`.

        Before, not after: the sticks, rigid, have the last word over the
        compliant air. Solved after them, at one pass and one substep, the
        air pushed the ends of the rim lying on the floor out along it every
        frame, and the points on the floor slid to and fro, each frame's
        slide the last one reversed and growing: the tyre jittered for good
        (kinetic energy 3.9 from frame 2000) at every pressure, though
        without air it came to rest."""
        params = self.params
        if not self._has_air(params):
            return None
        xs, ys, w, areas = self.xs, self.ys, self.inv_mass, self.areas
        lambdas = [0.0] * len(areas)
        h = substep_time(params)
        stiffness = params.pressure * h * h / AIR_COMPLIANCE
        return lambda: solve_areas(xs, ys, w, areas, lambdas, stiffness)

    def _has_air(self, params: Params) -> bool:
        return bool(self.areas) and params.pressure > 0.0

    def _bodies_collide(self, params: Params) -> bool:
        # A lone body that cannot fold has no pair to solve: with
        # self_collision it took the bodies' way at the walls all the same,
        # and the ramp's square kicked into the wall went elsewhere, 24 cells.
        return params.collisions == 1 and (self.body_count > 1 or (params.self_collision == 1 and self.folds()))

    def _one_sided_sticks(self) -> list[tuple[int, int, float, int]]:
        """(a, b, length, ROPE or STRUT) for every rope and strut."""
        if self._one_sided is None:
            self._one_sided = [
                (a, b, r, kind)
                for a, b, r, kind in zip(self.stick_a, self.stick_b, self.rest, self.stick_kind)
                if kind != STICK
            ]
        return self._one_sided

    def _sticks_for_solver(self) -> list[tuple[int, int, float, int]]:
        """(a, b, rest, which end moves) for every two-way stick with a free end.

        Which end: 0 both, half the correction each (the original's equal
        masses); 1 only b, 2 only a, by the whole correction (inverse-mass
        weights with a pinned or held end). Rebuilt only when pins, holds or
        sticks change.
        """
        if self._solver_sticks is None:
            w = self.inv_mass
            self._solver_sticks = [
                (a, b, r, 0 if w[a] and w[b] else 1 if w[b] else 2)
                for a, b, r, kind in zip(self.stick_a, self.stick_b, self.rest, self.stick_kind)
                if (w[a] or w[b]) and kind == STICK
            ]
        return self._solver_sticks

    def _relax(self, sticks: list[tuple[int, int, float, int]], iterations: int, alpha_tilde: float | None,
               air: Callable[[], None] | None, extras: list[Callable[[], None]],
               keep_in: Callable[..., None], limits: tuple,
               on_pass: Callable[[], None] | None) -> tuple[float, float]:
        """`iterations` relaxation passes: the `air` (`_air`); the sticks,
        PBD (`alpha_tilde` None) or XPBD; then the extra solves; then the
        bounds (`keep_in`, `_bounds` or `_bounds_every_pass`, with `limits`
        for its arguments); then the watcher.
        Returns the seconds spent in the air and `extras` (contacts, ropes,
        struts: the profile's "contacts") and in bounds.

        One function with both stick loops inline: a call a pass costs the
        original's square (5 passes of 6 sticks) and the rope (20 passes)
        several percent of their frame."""
        xs, ys, w = self.xs, self.ys, self.inv_mass
        sqrt = math.sqrt
        # Spread once here: a call with *limits builds its arguments anew each pass.
        masses, right, floor, ceiling, bounce, wall_bounce, cap, friction, resting = limits
        # XPBD (Macklin et al. 2016): one multiplier per stick, reset each substep.
        lambdas = [0.0] * len(sticks) if alpha_tilde is not None else None
        in_extras = in_bounds = 0.0
        for _ in range(iterations):
            if air is not None:
                started = perf_counter()
                air()
                in_extras += perf_counter() - started
            if lambdas is None:
                for a, b, rest, moving in sticks:
                    xa = xs[a]
                    ya = ys[a]
                    xb = xs[b]
                    yb = ys[b]
                    dx = xb - xa
                    dy = yb - ya
                    d = sqrt(dx * dx + dy * dy)
                    try:
                        # The original's (rest - d) / d * 0.5, term for term: the
                        # classic square is chaotic enough that one ulp grows into a
                        # visible drift. (A try costs nothing until d is 0.)
                        half = (rest - d) / d * 0.5
                    except ZeroDivisionError:
                        continue
                    off_x = dx * half
                    off_y = dy * half
                    if not moving:
                        xs[a] = xa - off_x
                        ys[a] = ya - off_y
                        xs[b] = xb + off_x
                        ys[b] = yb + off_y
                    elif moving == 1:
                        xs[b] = xb + off_x + off_x
                        ys[b] = yb + off_y + off_y
                    else:
                        xs[a] = xa - off_x - off_x
                        ys[a] = ya - off_y - off_y
            else:
                for k, (a, b, rest, _moving) in enumerate(sticks):
                    dx = xs[b] - xs[a]
                    dy = ys[b] - ys[a]
                    d = sqrt(dx * dx + dy * dy)
                    if d == 0.0:
                        continue
                    wa = w[a]
                    wb = w[b]
                    lam = lambdas[k]
                    delta = (rest - d - alpha_tilde * lam) / (wa + wb + alpha_tilde)
                    lambdas[k] = lam + delta
                    nx = dx / d * delta
                    ny = dy / d * delta
                    xs[a] -= nx * wa
                    ys[a] -= ny * wa
                    xs[b] += nx * wb
                    ys[b] += ny * wb
            started = perf_counter()
            if extras:
                for solve in extras:
                    solve()
                solved = perf_counter()
                in_extras += solved - started
                started = solved
            keep_in(masses, right, floor, ceiling, bounce, wall_bounce, cap, friction, resting)
            in_bounds += perf_counter() - started
            if on_pass is not None:
                on_pass()
        return in_extras, in_bounds

    def _bounds(self, w: list[float], right: float, floor: float, ceiling: float,
                bounce: float, wall_bounce: float, cap: float, friction: float, rest: float) -> None:
        """The history-rewriting bounces: floor first, then one wall.

        `classic_bounce=1` is the original's (`_bounds_every_pass`, solved
        instead of this one). With 0, only a point still moving outwards
        bounces, so a contact bounces once, and not at all at `rest` cells a
        substep or slower (`RESTING_SPEED`): that one is only put back, its
        history left alone, so that its speed is where the pass leaves it
        less where the substep began (PBD's inelastic contact). Its speed in
        is its own motion (`_rebound`), not what the constraints pushed it on
        by: at one pass a resting square sags, and its sticks pushed its
        lower corners into the floor faster than the resting speed; bounced
        as impacts, it never came to rest. Friction (position-based, as at
        every contact) takes up to `friction` times the depth put right off
        the point's slip along the bound.
        """
        xs, ys, oxs, oys = self.xs, self.ys, self.old_xs, self.old_ys
        # Most passes find every point inside; min/max run in C and say so fast.
        if not ys or (max(ys) <= floor and min(ys) >= ceiling and max(xs) <= right and min(xs) >= 0.0):
            return
        moved_xs, moved_ys = self.moved_xs, self.moved_ys
        for i, wi in enumerate(w):
            if wi == 0.0:
                continue
            y = ys[i]
            if y > floor:
                if y > oys[i] + rest:
                    oys[i] = _rebound(y, moved_ys[i], oys[i], floor, 1.0, bounce, cap, rest)
                ys[i] = floor
                if friction:
                    xs[i] = _rubbed(xs[i], oxs[i], friction * (y - floor))
            elif y < ceiling:
                if y < oys[i] - rest:
                    oys[i] = _rebound(y, moved_ys[i], oys[i], ceiling, -1.0, wall_bounce, cap, rest)
                ys[i] = ceiling
                if friction:
                    xs[i] = _rubbed(xs[i], oxs[i], friction * (ceiling - y))
            x = xs[i]
            if x > right:
                if x > oxs[i] + rest:
                    oxs[i] = _rebound(x, moved_xs[i], oxs[i], right, 1.0, wall_bounce, cap, rest)
                xs[i] = right
                if friction:
                    ys[i] = _rubbed(ys[i], oys[i], friction * (x - right), ceiling, floor)
            elif x < 0.0:
                if x < oxs[i] - rest:
                    oxs[i] = _rebound(x, moved_xs[i], oxs[i], 0.0, -1.0, wall_bounce, cap, rest)
                xs[i] = 0.0
                if friction:
                    ys[i] = _rubbed(ys[i], oys[i], friction * -x, ceiling, floor)

    def _bounds_every_pass(self, w: list[float], right: float, floor: float, ceiling: float,
                           bounce: float, wall_bounce: float, cap: float, friction: float, rest: float) -> None:
        """`_bounds` with `classic_bounce` 1, the original's: every pass
        that finds a point outside rewrites its history, so a point the
        sticks push back out bounces again, compounding `bounce` per pass.
        Its speed in is from where the substep began, the sticks' push and
        all, so it is capped at `cap` whatever came in: kept at a faster
        speed in, a point the sticks push back out pass after pass gained
        that push every pass, without bound (the all-max stability corner
        ran away to 23 GB). Its own loop, chosen once a plan (`_plan_for`):
        the classic square, on the floor most frames, pays for no test of
        the other mode. `rest` is unused: the original has no resting speed."""
        xs, ys, oxs, oys = self.xs, self.ys, self.old_xs, self.old_ys
        if not ys or (max(ys) <= floor and min(ys) >= ceiling and max(xs) <= right and min(xs) >= 0.0):
            return
        for i, wi in enumerate(w):
            if wi == 0.0:
                continue
            y = ys[i]
            if y > floor:
                out = (y - oys[i]) * bounce
                oys[i] = floor + (out if -cap <= out <= cap else _capped(out, cap))
                ys[i] = floor
                if friction:
                    xs[i] = _rubbed(xs[i], oxs[i], friction * (y - floor))
            elif y < ceiling:
                out = (y - oys[i]) * wall_bounce
                oys[i] = ceiling + (out if -cap <= out <= cap else _capped(out, cap))
                ys[i] = ceiling
                if friction:
                    xs[i] = _rubbed(xs[i], oxs[i], friction * (ceiling - y))
            x = xs[i]
            if x > right:
                out = (x - oxs[i]) * wall_bounce
                oxs[i] = right + (out if -cap <= out <= cap else _capped(out, cap))
                xs[i] = right
                if friction:
                    ys[i] = _rubbed(ys[i], oys[i], friction * (x - right), ceiling, floor)
            elif x < 0.0:
                out = (x - oxs[i]) * wall_bounce
                oxs[i] = out if -cap <= out <= cap else _capped(out, cap)
                xs[i] = 0.0
                if friction:
                    ys[i] = _rubbed(ys[i], oys[i], friction * -x, ceiling, floor)

    def _tear(self, threshold: float) -> None:
        """Remove every stick stretched beyond `threshold` of its rest length."""
        strains = self.strains()
        if max(strains, default=0.0) <= threshold:
            return
        keep = [k for k, s in enumerate(strains) if s <= threshold]
        self.broken += len(strains) - len(keep)
        self.stick_a = [self.stick_a[k] for k in keep]
        self.stick_b = [self.stick_b[k] for k in keep]
        self.rest = [self.rest[k] for k in keep]
        self.stick_kind = [self.stick_kind[k] for k in keep]
        self._changed_sticks()

    def pinned_flags(self) -> list[bool]:
        """Whether each point is pinned (a held point counts as it was before)."""
        flags = [w == 0.0 for w in self.inv_mass]
        if self._held is not None:
            flags[self._held] = self._held_mass == 0.0
        return flags


def _toward(x: float, y: float, to_x: float, to_y: float, limit: float) -> tuple[float, float]:
    """(to_x, to_y), or the point `limit` from (x, y) on the way there."""
    dx, dy = to_x - x, to_y - y
    d = math.hypot(dx, dy)
    if d <= limit:
        return to_x, to_y
    return x + dx * limit / d, y + dy * limit / d


def _within(p: int, links: list[list[tuple[int, float]]], reach: float) -> dict[int, float]:
    """The points joined to p by a path of sticks at most `reach` long at
    rest, each with its distance along them (p itself at 0)."""
    found = {p: 0.0}
    heap = [(0.0, p)]
    while heap:
        d, q = heapq.heappop(heap)
        if d > found[q]:
            continue
        for e, r in links[q]:
            de = d + r
            if de <= reach and de < found.get(e, math.inf):
                found[e] = de
                heapq.heappush(heap, (de, e))
    return found


def _hull(xs: list[float], ys: list[float], points: list[int]) -> list[int]:
    """The corners of the convex hull of `points` (Andrew's monotone chain),
    in the order `World.loops` gives; no point on an edge between two
    corners. Fewer than 3 when they are in line."""
    order = sorted(points, key=lambda i: (xs[i], ys[i]))

    def cross(o: int, a: int, b: int) -> float:
        return (xs[a] - xs[o]) * (ys[b] - ys[o]) - (ys[a] - ys[o]) * (xs[b] - xs[o])

    def half(run: list[int]) -> list[int]:
        chain: list[int] = []
        for i in run:
            while len(chain) >= 2 and cross(chain[-2], chain[-1], i) <= 0.0:
                chain.pop()
            chain.append(i)
        return chain[:-1]

    return half(order) + half(order[::-1])


def _rebound(at: float, moved: float, old: float, bound: float, out: float,
             bounce: float, cap: float, rest: float) -> float:
    """The old position a point found at `at`, past `bound` on the side
    `out` points to (+1 or -1), keeps as it is put back on it, with
    `classic_bounce` 0: `old` unless its speed in, its own motion (to
    `moved`, where the integration took it, or to `at` if the constraints
    pulled it back from there), is faster than `rest`; then a bounce."""
    speed = (moved if (moved - at) * out < 0.0 else at) - old
    if speed * out <= rest:
        return old
    speed_out = speed * bounce
    return bound + (speed_out if -cap <= speed_out <= cap else _capped(speed_out, cap, speed))


def _capped(out: float, cap: float, speed: float = 0.0) -> float:
    """A bounce's speed out, `out`, when faster than `cap`: a bounce gains
    no speed beyond `cap`, and a point that came in at `speed`, faster than
    that, leaves no faster than it came. (Capped at `cap` alone, every point
    of a body kicked into a bound faster left it at the same speed: the
    ragdoll, flattened onto the ceiling, fell as an exact line, and no stick
    or strut can lift a point off a line lying on the floor.)"""
    if cap < abs(speed):
        cap = abs(speed)
    return cap if out > cap else -cap if out < -cap else out


def _rubbed(x: float, old: float, limit: float, low: float = -math.inf, high: float = math.inf) -> float:
    """Position-based friction along a bound: the slip x - old is undone up to
    `limit` (static friction holds a slower point still, a faster one slows),
    staying within [low, high] (a corner's other bound)."""
    slip = x - old
    x = old if -limit <= slip <= limit else x - limit if slip > 0.0 else x + limit
    return low if x < low else high if x > high else x
