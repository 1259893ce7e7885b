"""Contacts: points against other bodies' sticks and against static obstacles.

Jakobsen's design (Advanced Character Physics, 2001): a contact is one more
constraint projected in the relaxation loop, beside the sticks, so a stack
converges as the iterations go. Each substep, `prepare` finds the pairs that
can touch (a uniform grid, so the cost grows with the number of points, not
its square), catches the points whose motion crossed a stick or an obstacle
(the swept test), and returns one function the relaxation loop calls on
every pass.

A point is a disc of radius `params.radius`; sticks and obstacles are thin.
A point near a stick is kept on the side it came from, remembered from
substep to substep while the pair lasts (`World.contact_sides`), so a point
pushed deep by other constraints, or left across a stick when a frame's
iterations ran out, is pushed back out, never on through. Friction is
position-based, as in Müller et al. 2007 and Macklin et al. 2014: at a
contact the tangential part of the substep's motion is undone up to
`friction` times the depth corrected (static friction), beyond that reduced
by it (dynamic friction): against an obstacle summed over the substep's
passes (`_surface`), against another body pass by pass.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial
from operator import sub
from typing import Any

# A physics.world.World: typed loosely, since world.py imports this module.
World = Any
Solve = Callable[[], None]

# Sweeps over the pairs in a substep's last relaxation pass. One sweep
# leaves contacts that share a point or a stick undoing each other (each is
# solved in turn), and with few iterations that ends a frame with a point
# inside another body; two more settle them, at the cost of two passes of
# contacts a substep (measured: a square dropped on another ends inside it
# at 3 to 5 iterations with 1 sweep, in none of those cases with 3).
LAST_PASS_SWEEPS = 3

# Grid keys are cx * _ROW + cy: unique while |cy| < _ROW / 2, far beyond any
# world (the ceiling is 50 view heights up; a cell is at least one unit).
_ROW = 1 << 32

# How many times a substep looks again for bodies crossing ones the swept
# test stopped: a row of bodies kicked into a wall stops one body a round.
IMPACT_ROUNDS = 8

# Fewer pairs than this in a substep are swept whole: noting which are
# clear (`_Sweeps`) cost the stack (32 pairs, settling) 4% of its frame.
NOTED_PAIRS = 64

# The most a sweep pushes a point of a closed body back across a stick of
# a closed body (another, or with self_collision its own), in cells, unless
# its radius is more. Pushed back the whole way in
# one sweep, the points a heap crushed at few passes left across sticks
# threw it about: the pile at a radius of 1, 3 passes and no friction
# stirred at a mean kinetic energy of 5,400 over frames 400 to 600 (median
# of 6 runs), 2 with a radius a sweep. What a sweep leaves of a point in
# the other body comes back over the sweeps that follow, and from the next
# substep on is moved out as one that began inside (`_way_out`), not
# thrown. Not less than half a cell: at a radius of 0.1 a sweep, a square
# dropped on another at 2 to 5 passes ended with a corner inside it (13 of
# 90 drops). Not for a body with no inside: capped, a cloth strip folding
# onto itself went through itself.
DEEPEST_PUSH = 0.5

# How many times `_bumps` goes over the strikes: a push at one may send a
# body on into another it struck.
BUMP_PASSES = 4


def prepare(world: World, bodies: bool, steady: int | None = None) -> Solve | None:
    """The contact pass for this substep, or None when nothing can touch.

    `bodies`: whether to look for contacts between bodies (or, with
    `self_collision`, within one); obstacles are always solid. `steady`: a
    body the swept test does not stop (its motion too short to go through
    anything), so that no contact freezes it.
    """
    radius = world.params.radius
    friction = world.params.friction
    impacts: dict[int, float] = {}
    kept = world.contact_sides
    sunk: list[int] = []
    pairs, outs, overlaps = (_stick_pairs(world, radius, impacts, kept, sunk) if bodies
                             else ([], [], _Overlaps(world, radius)))
    if sunk and _separate(world, kept):
        impacts = {}
        pairs, outs, overlaps = _stick_pairs(world, radius, impacts, kept)
    # Where a segment's end or a circle stops a stick's point, kept apart for `_bumps`.
    ended: dict[int, float] = {}
    ends = _end_pairs(world, radius, ended) if world.segments and world.stick_a else []
    circle_sticks = _circle_stick_pairs(world, radius, ended) if world.circles and world.stick_a else []
    for p, u in ended.items():
        _impact(impacts, p, u)
    # What stops a point other than an obstacle, for `_glances`: so far, all of it.
    others = dict(impacts) if world.circles or world.segments else {}
    hits: dict[int, tuple[float, float, float]] = {}
    circles, segments = _obstacle_pairs(world, radius, impacts, hits)
    if circles or segments:
        circles, segments = _dragged_pairs(world, radius, circles, segments)
    # With classic_bounce, the bounds are the original's, pass by pass: its
    # bounce (the square's 1.25) is no restitution, and given to a whole body
    # as one (`_rebound`), the square with self collision flew up out of the
    # view, faster at every landing (kinetic energy 282,000 within 20 seconds).
    walls = _bound_impacts(world, radius) if bodies and world.params.classic_bounce == 0 else None
    if not (pairs or outs or overlaps or circles or segments or ends or circle_sticks or walls):
        return None
    whole, alone = _stops(world, impacts, steady)
    rebounds = _rebounds(world, whole, walls, steady) if walls else []
    glances = _glances(world, whole, alone, hits, others, rebounds) if hits else []
    bumps = _bumps(world, whole, alone, overlaps, outs, ended, hits, rebounds) if overlaps.struck else []
    # A closed body stopped short may now be run into by one that was
    # following it (a heap kicked into a wall), and that one by the next:
    # look again, a round for each body in the row. An open body's points
    # are stopped once a substep: rewound round after round, a torn cloth
    # froze where its pieces met.
    rounds = IMPACT_ROUNDS
    while whole or alone:
        _rewind(world, whole, alone)
        rounds -= 1
        if not (pairs and rounds and whole):
            break
        impacts = {}
        pairs, outs, overlaps = _stick_pairs(world, radius, impacts, kept)
        whole = _stops(world, impacts, steady)[0]
        alone = {}
        if bumps and whole:
            bumps = _unstopped(world, bumps, whole, overlaps.struck)
    if rebounds:
        _rebound(world, rebounds)
    if glances:
        _glance(world, glances)
    if bumps:
        _give(world, bumps)
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    bounce = world.params.bounce
    cap = world.MAX_SPEED / world.params.substeps
    rest = world.resting_speed
    # Each contact's pushes and grip over the substep's passes (`_surface`).
    circle_grips = _grips(len(circles)) if friction else None
    # Where each circle contact's point was as the passes began, then where it was last swept.
    circle_x = [xs[pair[0]] for pair in circles]
    circle_y = [ys[pair[0]] for pair in circles]
    skin2 = radius * radius
    segment_grips = _grips(len(segments)) if friction else None
    # Where each point's own motion took it, without what the passes add (`_surface`).
    began = (world.moved_xs, world.moved_ys)
    sqrt = math.sqrt

    passes_left = world.params.iterations
    # What of each overlap's depth at the substep's start is still to be
    # moved out rather than thrown (`_solve_overlaps`).
    unmoved = [overlap[5] for overlap in overlaps]
    capped = _capped_pushes(world) if pairs else []
    sweep = (None if not pairs
             else _Sweeps(world, pairs, radius, friction, capped).sweep if len(pairs) >= NOTED_PAIRS
             else partial(_solve_sticks, xs, ys, oxs, oys, w, pairs, radius, friction, capped, None, math.inf))

    def solve() -> None:
        nonlocal passes_left
        passes_left -= 1
        if outs:
            _push_out(xs, ys, oxs, oys, w, outs, radius, sqrt)
        if overlaps:
            _solve_overlaps(xs, ys, oxs, oys, w, overlaps, unmoved, radius, sqrt)
        if pairs:
            for _ in range(1 if passes_left else LAST_PASS_SWEEPS):
                sweep()
        if circles:
            _solve_circles(xs, ys, oxs, oys, circles, circle_x, circle_y, skin2, friction, circle_grips, bounce,
                           cap, rest, began, sqrt)
        if segments:
            _solve_segments(xs, ys, oxs, oys, segments, radius, friction, segment_grips, bounce, cap, rest,
                            began, sqrt)
        if ends:
            _solve_ends(xs, ys, oxs, oys, w, ends, radius, friction, sqrt)
        if circle_sticks:
            # Sticks sharing a point move each other back in: swept again
            # in the last pass, as the pairs between bodies are. Once, the
            # drape's cloth at one pass ended a frame with a stick 0.3 in.
            for _ in range(1 if passes_left else LAST_PASS_SWEEPS):
                _solve_circle_sticks(xs, ys, oxs, oys, w, circle_sticks, friction, sqrt)

    return solve


# -- the swept test: what would pass through something stops at the impact ---------------


def _impact(impacts: dict[int, float], p: int, u: float) -> None:
    """Record that point `p` hits something at fraction u of its motion."""
    if u < impacts.get(p, 1.0):
        impacts[p] = u if u > 0.0 else 0.0


def _stops(world: World, impacts: dict[int, float], steady: int | None
           ) -> tuple[dict[int, float], dict[int, float]]:
    """Where the points that hit something (`impacts`, by point) stop: each
    closed body (`World.loops`) whole at the first impact of any of its
    points, so it keeps its shape (a corner stopped alone is pulled
    through by its sticks, and a body has an inside to lose); each point of
    an open body (a cloth, a rope) at its own, the rest of it left to go on
    and its sticks to pull the stopped points after it, round what they hit.
    Stopped whole, a cloth draped over the ball and kicked up at twice
    `kick` stopped dead: its points beside the ball hit the ball's
    underside at the start of their motion, and the whole cloth with them
    (moved 0.99 cells by frame 5, kicked once 16.5). (body: u, point: u);
    `steady`: a body not to stop (`prepare`)."""
    body = world.bodies()
    loops = world.loops()
    whole: dict[int, float] = {}
    alone: dict[int, float] = {}
    for p, u in impacts.items():
        b = body[p]
        if b == steady:
            continue
        if loops[b] is None:
            alone[p] = u
        elif u < whole.get(b, 1.0):
            whole[b] = u
    return whole, alone


def _rewind(world: World, whole: dict[int, float], alone: dict[int, float]) -> None:
    """Move every body in `whole` back along its motion to fraction u of it,
    all its points alike, and every point in `alone` back along its own
    (`_stops`). Pinned points have no motion to rewind; a held point's is
    the hand's, kept clear of the obstacles already
    (`keep_held_out_of_obstacles`), so it is not rewound."""
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys
    get = whole.get
    own = alone.get
    held = world.held
    for p, body in enumerate(world.bodies()):
        u = get(body)
        if u is None:
            u = own(p)
        if u is not None and p != held:
            ox, oy = oxs[p], oys[p]
            xs[p] = ox + (xs[p] - ox) * u
            ys[p] = oy + (ys[p] - oy) * u


# -- bodies sunk into each other: parted whole ----------------------------------------------

# How many times `_separate` goes round the tangled bodies: one moved out
# of another may be moved into a third of them.
SEPARATE_ROUNDS = 4


def _separate(world: World, kept: dict[int, float]) -> bool:
    """Move every two closed bodies whose outlines overlapped as the
    substep began apart, each as a whole, the shortest way that parts
    those outlines by a radius (the separating axis test, `_overlap`),
    shared by the bodies' inverse masses (a body with a pinned or held point
    does not move: the hand moves that one, and the others make way); moved,
    not thrown: the substep's start and its motion move alike. The sides
    `kept` of every body moved are dropped: they were judged where it was.
    Returns whether any body moved.

    Called when a point was found inside another closed body
    (`_stick_pairs`), it looks at every two closed bodies whose boxes
    overlap: two can overlap with no corner of either inside the other (a
    triangle through a square, like a star), and one moved out of another
    may overlap a third. Point by point, the contacts cannot undo bodies
    sunk into each other (collisions turned on under a heap that fell
    through itself): each point is held to the side of the other's edges
    it is on or came from, and in a heap those sides contradict each other
    or the bounds (a point under a square lying on the floor, kept below
    its bottom edge). The pile with collisions off for 100 frames, then on
    for 300: 13 points inside other bodies, 28% strain, a kinetic energy of
    1e3 that never died down; the stack: its squares sunk into one
    another, 25% strain. Parted where the motion ends rather than where
    the substep began, bodies falling together still overlapped at the
    start, where the sides are judged, and ended interlocked (20% strain);
    parted only to touching, the corners of two squares fallen onto the
    same spot were left on each other and thrown apart."""
    loops = world.loops()
    body = world.bodies()
    w = world.inv_mass
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys
    members = {b: points for b, points in world.body_points().items() if loops[b] is not None}
    mobility = _mobility(world, members)
    radius = world.params.radius
    parted: set[int] = set()
    for _ in range(SEPARATE_ROUNDS):
        moved = False
        for first, second in _overlapping_boxes(oxs, oys, loops, members):
            total = mobility[first] + mobility[second]
            found = _overlap(oxs, oys, loops[first], loops[second]) if total else None
            if found is None:
                continue
            depth, nx, ny = found
            depth += radius
            for b, share in ((first, -mobility[first]), (second, mobility[second])):
                dx = nx * depth * share / total
                dy = ny * depth * share / total
                for p in members[b]:
                    xs[p] += dx
                    ys[p] += dy
                    oxs[p] += dx
                    oys[p] += dy
            parted.add(first)
            parted.add(second)
            moved = True
        if not moved:
            break
    if parted:
        n = len(xs)
        stick_a = world.stick_a
        for key in list(kept):
            k, p = divmod(key, n)
            if body[p] in parted or body[stick_a[k]] in parted:
                del kept[key]
    return bool(parted)


def _mobility(world: World, members: dict[int, list[int]]) -> dict[int, float]:
    """The inverse mass of each body in `members` (body: its points) as a
    whole: 0 for one with a pinned or held point, which the hand or the
    pins hold where they are."""
    w = world.inv_mass
    held = world.held
    return {b: 0.0 if held in points or 0.0 in (w[p] for p in points)
            else 1.0 / sum(1.0 / w[p] for p in points)
            for b, points in members.items()}


def _overlapping_boxes(xs: list[float], ys: list[float], loops: list[list[int] | None],
                       bodies: dict[int, list[int]]) -> list[tuple[int, int]]:
    """Each two of `bodies` (lower number first) whose outlines' boxes
    overlap: sorted by their left sides, each looked at against those that
    start before it ends."""
    boxes = []
    for b in bodies:
        loop = loops[b]
        along = [xs[i] for i in loop]
        up = [ys[i] for i in loop]
        boxes.append((min(along), max(along), min(up), max(up), b))
    boxes.sort()
    found = []
    for k, (x0, x1, y0, y1, b) in enumerate(boxes):
        for ox0, _, oy0, oy1, other in boxes[k + 1:]:
            if ox0 > x1:
                break
            if oy0 <= y1 and oy1 >= y0:
                found.append((b, other) if b < other else (other, b))
    return found


def _overlap(xs: list[float], ys: list[float], first: list[int],
             second: list[int]) -> tuple[float, float, float] | None:
    """(depth, nx, ny): how far the convex outlines `first` and `second`
    overlap, and the unit direction to move `second` (or `first` against
    it) to part them: of the normals of all their edges, the one along
    which they overlap least (the separating axis theorem). None when they
    do not overlap."""
    best = math.inf
    best_x = best_y = 0.0
    for loop in (first, second):
        a = loop[-1]
        for b in loop:
            ex, ey = xs[b] - xs[a], ys[b] - ys[a]
            a = b
            length = math.sqrt(ex * ex + ey * ey)
            if length == 0.0:
                continue
            ux, uy = -ey / length, ex / length
            along_first = [xs[i] * ux + ys[i] * uy for i in first]
            along_second = [xs[i] * ux + ys[i] * uy for i in second]
            forward = max(along_first) - min(along_second)       # second moved along +u
            backward = max(along_second) - min(along_first)      # second moved along -u
            if forward <= 0.0 or backward <= 0.0:
                return None
            if forward < best:
                best, best_x, best_y = forward, ux, uy
            if backward < best:
                best, best_x, best_y = backward, -ux, -uy
    if best == math.inf:
        return None  # both crushed to a point: no edge gives a way to part them
    return best, best_x, best_y


# The bounds a point crossed, as bits (`_bound_impacts`).
_RIGHT, _LEFT, _FLOOR, _CEILING = 1, 2, 4, 8


def _bound_impacts(world: World, radius: float) -> dict[int, tuple[float, int]]:
    """The swept test against the walls, floor and ceiling: for every closed
    body (`World.loops`) one of whose points would end deeper past a bound
    than a resting point sinks in a substep, where its first such point
    reaches the bound (the fraction of its motion) and which bounds its
    points cross.

    The bounds put each point back on its own, last in every pass: a body
    kicked far past a wall was flattened onto it, every body behind it too,
    and the contacts cannot sort out bodies lying on one line (a kicked
    heap ended crushed, 85% strain, a point inside another body). An open
    body (a cloth, a rope) has no inside to lose and gives point by point:
    stopped whole when one point reaches a wall, a swinging cloth bounced
    off it as one."""
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    h = world.substep_time
    slack = radius + abs(world.params.gravity) * h * h
    right, floor, ceiling = world.right + slack, world.floor + slack, world.ceiling - slack
    # Most substeps find every point within: min and max run in C.
    if max(xs) <= right and min(xs) >= -slack and max(ys) <= floor and min(ys) >= ceiling:
        return {}
    right, floor, ceiling = world.right, world.floor, world.ceiling
    body = world.bodies()
    loops = world.loops()
    held = world.held
    walls: dict[int, tuple[float, int]] = {}
    for p, wp in enumerate(w):
        if wp == 0.0 or p == held or loops[body[p]] is None:
            continue
        x, y, ox, oy = xs[p], ys[p], oxs[p], oys[p]
        u = 1.0
        crossed = 0
        if x > right + slack:
            u = (right - ox) / (x - ox) if ox < right else 0.0
            crossed = _RIGHT
        elif x < -slack:
            u = ox / (ox - x) if ox > 0.0 else 0.0
            crossed = _LEFT
        if y > floor + slack:
            u = min(u, (floor - oy) / (y - oy) if oy < floor else 0.0)
            crossed |= _FLOOR
        elif y < ceiling - slack:
            u = min(u, (oy - ceiling) / (oy - y) if oy > ceiling else 0.0)
            crossed |= _CEILING
        if crossed:
            first, bounds = walls.get(body[p], (1.0, 0))
            walls[body[p]] = (min(first, u), bounds | crossed)
    return walls


def _rebounds(world: World, impacts: dict[int, float], walls: dict[int, tuple[float, int]],
              steady: int | None) -> list[tuple[int, float, float, int]]:
    """Stop each body that reaches a bound before anything else at the
    bound (into `impacts`), and return the motion of each of its points as
    it hit, with the bounds its points crossed, for `_rebound`. `steady`:
    a body not to stop (`prepare`)."""
    hit: dict[int, int] = {}
    for b, (u, bounds) in walls.items():
        if b != steady and u <= impacts.get(b, 1.0):
            impacts[b] = u
            hit[b] = bounds
    if not hit:
        return []
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    held = world.held
    get = hit.get
    return [
        (p, xs[p] - oxs[p], ys[p] - oys[p], bounds)
        for p, b in enumerate(world.bodies())
        if (bounds := get(b)) is not None and w[p] != 0.0 and p != held
    ]


def _rebound(world: World, rebounds: list[tuple[int, float, float, int]]) -> None:
    """Give each point of a body stopped at a bound its motion as it hit,
    bounced as the bound bounces a point (`World._bounds`): what goes into
    a bound faster than the resting speed comes out `bounce` (the floor)
    or `wall_bounce` (walls, ceiling) times as fast, slower it stops, and
    friction takes up to `friction` times the speed stopped off the slip
    along it. Rewound and no more, a body lost its speed at the impact: a
    fast one hit a wall near dead, a body landing while sliding lost its
    slide."""
    params = world.params
    cap = world.MAX_SPEED / params.substeps
    rest = world.resting_speed
    friction = params.friction
    motions = []
    for p, vx, vy, bounds in rebounds:
        if bounds & (_RIGHT | _LEFT):
            speed = vx if bounds & _RIGHT else -vx
            if speed > 0.0:
                out = _bounced(speed, params.wall_bounce, cap, rest)
                vx = -out if bounds & _RIGHT else out
                vy = _slowed(vy, friction * speed)
        if bounds & (_FLOOR | _CEILING):
            speed = vy if bounds & _FLOOR else -vy
            if speed > 0.0:
                bounce = params.bounce if bounds & _FLOOR else params.wall_bounce
                out = _bounced(speed, bounce, cap, rest)
                vy = -out if bounds & _FLOOR else out
                vx = _slowed(vx, friction * speed)
        motions.append((p, vx, vy))
    _give(world, motions)


def _hit(hits: dict[int, tuple[float, float, float]], p: int, u: float, nx: float, ny: float) -> None:
    """Record that point `p` hits an obstacle of normal (nx, ny) at fraction u
    of its motion (clamped as `_impact` clamps it), if that is its first hit."""
    u = u if u > 0.0 else 0.0
    if u < hits.get(p, (1.0,))[0]:
        hits[p] = (u, nx, ny)


def _glances(world: World, whole: dict[int, float], alone: dict[int, float],
             hits: dict[int, tuple[float, float, float]], others: dict[int, float],
             rebounds: list[tuple[int, float, float, int]]) -> list[tuple[int, float, float, float, float]]:
    """The motion of each point stopped by an obstacle (`hits`) as it hit,
    with the obstacle's normal there, for `_glance`: every point of a body
    stopped whole (`whole`) at its first point's hit, a point of an open body
    (`alone`) at its own. Not where anything else (`others`: another body,
    a segment's end) stops it as soon: stopped at once by another body as
    well as by the slope it rests on, a body given its motion back would be
    stopped again the next substep, and so on, its speed never spent. Nor
    the points a bound stopped (`rebounds`), which bounce off that."""
    body = world.bodies()
    first: dict[int, tuple[float, float, float]] = {}  # the earliest hit of each body
    for p, hit in hits.items():
        if hit[0] < first.get(body[p], (1.0,))[0]:
            first[body[p]] = hit
    blocked = _earliest(body, others.items())  # the earliest other stop of each body
    walled = {rebound[0] for rebound in rebounds}
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    held = world.held
    glances = []
    for p, b in enumerate(body):
        if w[p] == 0.0 or p == held or p in walled:
            continue
        if b in whole:
            u, hit, other = whole[b], first.get(b), blocked.get(b, 1.0)
        else:
            u, hit, other = alone.get(p), hits.get(p), others.get(p, 1.0)
        if hit is not None and hit[0] == u and u < other:
            glances.append((p, xs[p] - oxs[p], ys[p] - oys[p], hit[1], hit[2]))
    return glances


def _glance(world: World, glances: list[tuple[int, float, float, float, float]]) -> None:
    """Give each point stopped at an obstacle its motion as it hit, off the
    obstacle as a bound sends it off (`_rebound`): its speed into the
    obstacle's normal bounced (`bounce`), or stopped below the resting speed,
    and its slip along it slowed by `friction` times that speed. Rewound
    and no more, a body kicked up the ramp's slope stopped dead where it
    was, at friction 0 too: its lower corners, resting on the slope, hit
    it at once."""
    params = world.params
    cap = world.MAX_SPEED / params.substeps
    rest = world.resting_speed
    bounce, friction = params.bounce, params.friction
    motions = []
    for p, vx, vy, nx, ny in glances:
        speed = -(vx * nx + vy * ny)
        if speed > 0.0:
            out = _bounced(speed, bounce, cap, rest)
            slip = _slowed(vy * nx - vx * ny, friction * speed)
            vx = -ny * slip + nx * out
            vy = nx * slip + ny * out
        motions.append((p, vx, vy))
    _give(world, motions)


def _bumps(world: World, whole: dict[int, float], alone: dict[int, float], overlaps: _Overlaps,
           outs: list[tuple[int, int, int, float]], ended: dict[int, float],
           hits: dict[int, tuple[float, float, float]],
           rebounds: list[tuple[int, float, float, int]]) -> list[tuple[int, float, float]]:
    """The motion to give each point the swept test stopped at a strike on
    another body (`overlaps.struck`), for `_give`: its own as it struck,
    changed as the two push each other apart at the contact by their
    masses. Their speed towards each other there is stopped, as a contact
    between bodies stops it pass by pass (bodies do not bounce off each
    other), and their slip along the struck stick is slowed by `friction`
    times that speed, as at an obstacle (`_glance`). Rewound and no more, a
    square thrown onto a slab lying on the floor stopped where it landed
    (33.5 cells across, 34.4 fifty frames on; onto the floor it slid on to
    the wall), two squares meeting head on at one substep both stopped
    dead, and a square thrown at a hanging rope stopped against it, the
    rope unmoved.

    A closed body free to move goes as a whole, by its mass (`_mobility`);
    any other (a cloth, a rope, a body pinned or held at some points) is
    pushed point by point at the struck points, by their own masses, and
    its sticks carry the push on (`_units`). Pinned and held points are
    not moved, and others push off them. Only what a strike stopped first
    is pushed: not a body a bound stopped (`rebounds`), nor a point an
    obstacle or a segment's end (`hits`, `ended`) stops as soon, which would
    stop it again the next substep, its speed never spent. Nor what a
    strike joins to something stopped otherwise (`_hold_back`): given its
    motion back, it would go on into that. Nor a body that began the
    substep inside another or on the wrong side of its stick (`outs`,
    `overlaps.crossed`): the contacts part those first. A strike no faster
    than the resting speed changes nothing."""
    body = world.bodies()
    loops = world.loops()
    members = world.body_points()
    strikes = [strike for strike in overlaps.struck if body[strike[1]] != body[strike[2]]]
    involved = {body[strike[i]] for strike in strikes for i in (1, 2)}
    mobility = _mobility(world, {b: members[b] for b in involved})
    whole_units = {b for b in involved if mobility[b] and loops[b] is not None}
    mass: dict[int, float] = {}     # each unit's inverse mass (`_units`)
    stopped: dict[int, float] = {}  # where the swept test stopped each unit's motion
    blocked = dict(ended)
    for p, hit in hits.items():
        blocked[p] = min(blocked.get(p, 1.0), hit[0])
    body_blocked = _earliest(body, blocked.items())
    walled = {body[rebound[0]] for rebound in rebounds}
    tangled = {body[i] for pair in (*outs, *overlaps.crossed) for i in pair[:2]}
    outline = {_edge(a, c) for loop in (loops[b] for b in involved) if loop is not None
               for a, c in zip(loop, loop[1:] + loop[:1])}
    contacts = []  # (u, terms, units: [(unit, its share of the contact's motion)], normal or None)
    for u, p, a, q, s, ex, ey, start in strikes:
        terms = ((p, 1.0), (a, s - 1.0), (q, -s))
        shares = _units(world, terms, whole_units, mobility, mass, stopped, whole, alone)
        struck = body[q]
        length = math.sqrt(ex * ex + ey * ey)
        if loops[struck] is None or _edge(a, q) in outline:
            side = 1.0 if start > 0.0 else -1.0  # the normal points to where p came from
            normal = (-ey / length * side, ex / length * side) if length else None
        elif struck in whole_units:
            normal = _corner_normal(world, p, a if s < 0.5 else q, loops[struck], u)
        else:
            # Pushed point by point off a brace, the body would be pushed at
            # the brace's far end, inside it.
            normal = None
        contacts.append((u, terms, shares, normal))
    free = set()
    for unit, stop in stopped.items():
        b = -1 - unit if unit < 0 else body[unit]
        # A closed body stops whole, so whatever stops any point of it.
        until = body_blocked.get(b, 1.0) if loops[b] is not None else blocked.get(unit, 1.0)
        if mass[unit] and b not in walled and b not in tangled and stop < until:
            free.add(unit)
    _hold_back(contacts, free, mass, stopped)
    active = []  # (terms, shares, nx, ny): the strikes to push apart at
    for u, terms, shares, normal in contacts:
        if normal and any(unit in free for unit, _ in shares) and all(
                _settles(unit, u, free, mass, stopped) for unit, _ in shares):
            active.append((terms, shares, *normal))
    pushed = {unit: [0.0, 0.0] for unit in free}
    for _ in range(BUMP_PASSES):
        if not _push_apart(world, active, mass, pushed):
            break
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys
    return [(p, xs[p] - oxs[p] + dx, ys[p] - oys[p] + dy)
            for unit, (dx, dy) in pushed.items() if dx or dy
            for p in (members[-1 - unit] if unit < 0 else (unit,))]


def _units(world: World, terms, whole_units: set[int], mobility: dict[int, float], mass: dict[int, float],
           stopped: dict[int, float], whole: dict[int, float], alone: dict[int, float]) -> list[tuple[int, float]]:
    """(unit, its share of the contact's motion) for the units that `terms`
    ((point, its share)) move as: a body in `whole_units` as one, numbered
    -1 - its number, any other point by point, numbered as the point.
    Records each one's inverse mass in `mass` (a pinned or held point's 0)
    and where the swept test stopped it in `stopped` (a closed body stops
    whole, an open one's points alone: `_stops`)."""
    body = world.bodies()
    w = world.inv_mass
    held = world.held
    shares: dict[int, float] = {}
    for p, share in terms:
        b = body[p]
        unit = -1 - b if b in whole_units else p
        if unit not in mass:
            mass[unit] = mobility[b] if unit < 0 else 0.0 if p == held else w[p]
            stopped[unit] = whole.get(b, 1.0) if unit < 0 or b in whole else alone.get(p, 1.0)
        shares[unit] = shares.get(unit, 0.0) + share
    return list(shares.items())


def _corner_normal(world: World, p: int, corner: int, loop: list[int], u: float) -> tuple[float, float] | None:
    """The way out of a closed body's outline (`loop`) to point p, from the
    nearest point of it beside `corner`, where each was at fraction u of its
    motion: for a strike on a brace near its end at `corner`. Radius short
    of the brace, a point the swept test stops there is still outside the
    outline, short of its edges. The brace's own normal, across the corner,
    threw a square thrown at a pinned wall of sticks up and down (36 cells
    a substep). None when p was inside, or the corner not on the outline."""
    if corner not in loop:
        return None
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys

    def at(i: int) -> tuple[float, float]:
        return oxs[i] + (xs[i] - oxs[i]) * u, oys[i] + (ys[i] - oys[i]) * u

    k = loop.index(corner)
    px, py = at(p)
    cx, cy = at(corner)
    area = 0.0  # twice the outline's signed area: which way round it goes
    for i, j in zip(loop, loop[1:] + loop[:1]):
        (ix, iy), (jx, jy) = at(i), at(j)
        area += ix * jy - jx * iy
    best = None
    outside = False
    for other, turn in ((loop[k - 1], -1.0), (loop[(k + 1) % len(loop)], 1.0)):
        ox, oy = at(other)
        ex, ey = ox - cx, oy - cy
        length2 = ex * ex + ey * ey
        t = ((px - cx) * ex + (py - cy) * ey) / length2 if length2 else 0.0
        t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
        dx, dy = px - cx - ex * t, py - cy - ey * t
        d2 = dx * dx + dy * dy
        if best is None or d2 < best[0]:
            best = (d2, dx, dy)
        # Outward of this edge, for the outline going round as `area` says.
        if (ey * (px - cx) - ex * (py - cy)) * turn * area > 0.0:
            outside = True
    d2, dx, dy = best
    if not outside or not d2:
        return None
    d = math.sqrt(d2)
    return dx / d, dy / d


def _settles(unit: int, u: float, free: set[int], mass: dict[int, float], stopped: dict[int, float]) -> bool:
    """Whether `unit` may take part in a push at a strike at u: not moved
    (pinned or held), or free and stopped there."""
    return not mass[unit] or unit in free and stopped[unit] == u


def _edge(a: int, b: int) -> tuple[int, int]:
    """The stick between points a and b, whichever way round."""
    return (a, b) if a < b else (b, a)


def _hold_back(contacts: list, free: set[int], mass: dict[int, float], stopped: dict[int, float]) -> None:
    """Take out of `free` each unit stopped at a strike with no surface to
    push off (no normal), or at one with a unit that may not take part (`_settles`):
    given its motion back it would go on into that one. Then what struck
    it, and so on."""
    settled = False
    while not settled:
        settled = True
        for u, _, shares, normal in contacts:
            if normal and all(_settles(unit, u, free, mass, stopped) for unit, _ in shares):
                continue
            for unit, _ in shares:
                if unit in free and stopped[unit] == u:
                    free.discard(unit)
                    settled = False


def _push_apart(world: World, contacts: list, mass: dict[int, float], pushed: dict[int, list[float]]) -> bool:
    """One pass of `_bumps` over the strikes: at each where the two sides,
    with what they have been `pushed` so far, still close faster than the
    resting speed, push their units apart, each by its inverse mass times
    its share of the contact's motion. Returns whether any was."""
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys
    friction = world.params.friction
    rest = world.resting_speed
    none = (0.0, 0.0)
    moved = False
    for terms, shares, nx, ny in contacts:
        rx = ry = 0.0
        for p, share in terms:
            rx += share * (xs[p] - oxs[p])
            ry += share * (ys[p] - oys[p])
        give = 0.0  # how readily the contact's motion changes: sum of mass times share squared
        for unit, share in shares:
            d = pushed.get(unit, none)
            rx += share * d[0]
            ry += share * d[1]
            give += mass[unit] * share * share
        speed = -(rx * nx + ry * ny)
        if speed <= rest or not give:
            continue
        slip = ry * nx - rx * ny
        drag = _slowed(slip, friction * speed) - slip
        jx = (nx * speed - ny * drag) / give
        jy = (ny * speed + nx * drag) / give
        for unit, share in shares:
            if unit in pushed:
                k = mass[unit] * share
                pushed[unit][0] += jx * k
                pushed[unit][1] += jy * k
        moved = True
    return moved


def _unstopped(world: World, motions: list[tuple[int, float, float]], whole: dict[int, float],
               struck: list[tuple[float, int, int, int, float, float, float, float]]) -> list[tuple[int, float, float]]:
    """`motions` (`_bumps`) less those of the bodies a later round stopped
    (`whole`) and of the bodies they struck: given their motion back, they
    would go on into each other."""
    body = world.bodies()
    stopped = set(whole)
    stopped.update(body[i] for strike in struck if body[strike[1]] in whole or body[strike[2]] in whole
                   for i in strike[1:3])
    return [motion for motion in motions if body[motion[0]] not in stopped]


def _earliest(body: list[int], stops) -> dict[int, float]:
    """The earliest of `stops` ((point, u) pairs) of each body."""
    first: dict[int, float] = {}
    for p, u in stops:
        if u < first.get(body[p], 1.0):
            first[body[p]] = u
    return first


def _give(world: World, motions: list[tuple[int, float, float]]) -> None:
    """Set each point's motion (p, vx, vy) where it now is: rewound, it goes on so."""
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys
    for p, vx, vy in motions:
        oxs[p] = xs[p] - vx
        oys[p] = ys[p] - vy


def _bounced(speed: float, bounce: float, cap: float, rest: float) -> float:
    """The speed out of a surface hit at `speed`: `bounce` times it, at most
    `cap`, or none below the resting speed `rest` (`World._bounds`' rule)."""
    return min(speed * bounce, cap) if speed > rest else 0.0


def _slowed(slip: float, limit: float) -> float:
    """`slip` less up to `limit` towards 0: Coulomb's friction."""
    return 0.0 if -limit <= slip <= limit else slip - limit if slip > 0.0 else slip + limit


def _stop(start: float, end: float, length: float, radius: float, past: float | None = None) -> float | None:
    """Where a point that crossed a line stops, as a fraction of its motion:
    `radius` short of the line. `start` and `end` are its cross products with
    the line's direction, of length `length`, before and after the motion:
    opposite signs. None when it ends no more than `past` (by default
    `radius`: a resting contact sinks that far each step) past the line: the
    solve pushes that back."""
    d0 = abs(start) / length
    d1 = abs(end) / length
    if d1 <= (radius if past is None else past):
        return None
    return (d0 - radius) / (d0 + d1) if d0 > radius else 0.0


# -- broad phase: a uniform grid of sticks ------------------------------------------------


def _stick_pairs(world: World, radius: float, impacts: dict[int, float], kept: dict[int, float],
                 sunk: list[int] | None = None
                 ) -> tuple[list[tuple[int, int, int, float, int]], list[tuple[int, int, int, float]], _Overlaps]:
    """(point, a, b, side, index in the list) for every point that may
    touch the stick a–b this substep: a stick of another body (or of its
    own, not its own stick, with self_collision). Crossings go into `impacts`. `kept`: the sides the last
    substep kept (`_sides_and_sweeps`). And, apart, the same for every point
    inside another body, with the edge it is to leave it by (`_way_out`).
    `sunk`, when given, gets each point of a closed body that began the
    substep inside another closed body (`_separate`)."""
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    body = world.bodies()
    self_collision = world.params.self_collision == 1
    stick_a, stick_b = world.stick_a, world.stick_b
    if not stick_a:
        return [], [], _Overlaps(world, radius)
    cell = max(2.0 * radius, sum(world.rest) / len(world.rest), 0.5)
    inv = 1.0 / cell
    floor = math.floor
    near = world.near() if self_collision else None
    # Boxes around each motion this substep, widened by a radius more than
    # contact needs: the relaxation moves points a little further.
    margin = 2.0 * radius
    ends_x, ends_y, long = _broad_ends(xs, ys, oxs, oys, w, cell)
    boxes, grid = _stick_grid(world, ends_x, ends_y, margin, cell, long, self_collision)
    knotted = _knotted(world, near) if self_collision else {}
    # (p, stick, key in the sides) for each pair left to `_sides_and_sweeps`.
    candidates = []
    overlaps = _Overlaps(world, radius)
    n = len(xs)
    loops = world.loops()
    closed = [loop is not None for loop in loops]
    # For each point and closed body near it (key body * n + point): the
    # pair that pushes it out, if it is inside (`_way_out`), else None.
    insides: dict[int, tuple[int, int, int, float] | None] = {}
    outs = []
    # Each stick's index by its ends, both ways round (`_way_out`).
    edges = _Edges(stick_a, stick_b)
    # The box round each closed body as the substep began: a point outside
    # it is outside the body, found without going round its outline.
    shells: dict[int, tuple[float, float, float, float]] = {}
    for p in range(n):
        x, y, ox, oy = ends_x[p], ends_y[p], oxs[p], oys[p]
        px0 = (x if x < ox else ox) - margin
        px1 = (ox if x < ox else x) + margin
        py0 = (y if y < oy else oy) - margin
        py1 = (oy if y < oy else y) + margin
        cover = (long and _swept_cover(inv, margin, cell, ox, oy, x, y, ox, oy, x, y)
                 or ((floor(px0 * inv), floor(px1 * inv), floor(py0 * inv), floor(py1 * inv)),))
        mine = body[p]
        mine_near = near[p] if near is not None else ()
        loose = knotted.get(p, ())
        wp = w[p]
        last = -1       # the body of the last stick looked at, and whether p is inside it
        out = None
        for k in grid.walk(p, cover, mine, mine_near):
            a = stick_a[k]
            b = stick_b[k]
            if body[a] == mine and (not self_collision or a in mine_near or b in mine_near
                                    or a in loose or b in loose):
                continue
            if wp == 0.0 and w[a] == 0.0 and w[b] == 0.0:
                continue
            x0, x1, y0, y1 = boxes[k]
            if px1 < x0 or px0 > x1 or py1 < y0 or py0 > y1:
                continue
            other = body[a]
            if other != last:
                # A point inside another closed body is pushed out of
                # it, and no stick of that body holds it in. (A cell
                # lists a body's sticks together: looked up once a run.)
                last = other
                out = None
                if closed[other] and other != mine:
                    box = shells.get(other)
                    if box is None:
                        box = shells[other] = _start_box(oxs, oys, loops[other])
                    if box[0] < ox < box[1] and box[2] < oy < box[3]:
                        key = other * n + p
                        if key in insides:
                            out = insides[key]
                        else:
                            out = insides[key] = _way_out(xs, ys, oxs, oys, p, loops[other], kept, n,
                                                          edges, sunk if closed[mine] else None)
                            if out is not None:
                                outs.append(out)
            if out is not None:
                continue
            candidates.append((p, k, k * n + p))
    sides: dict[int, float] = {}
    pairs = _sides_and_sweeps(xs, ys, oxs, oys, stick_a, stick_b, candidates, radius, impacts, world.joined(), kept,
                              sides, overlaps)
    world.contact_sides = sides
    if sunk is not None:
        sunk.extend(p for p, a in overlaps.crossed if body[p] != body[a] and closed[body[p]] and closed[body[a]])
    return pairs, outs, overlaps


def _knotted(world: World, near: list[frozenset[int]]) -> dict[int, set[int]]:
    """Where a body is folded through itself: for each end of two of its
    sticks that crossed as the substep began, not near each other
    (`World.near`), the points near the other stick's ends, whose sticks it
    is let through (`_stick_pairs`). Held off them, the drape kicked up as
    it fell lay knotted for good, each point held on the side of the sticks
    it had gone through, its own sticks stretched across (572 crossings,
    260% strain at frame 600, never at rest); let through, its sticks pull
    it back. Let through the crossing sticks alone, some heaps kept
    stirring (55% strain). Found on a grid of its own, of the sticks where
    they lie: the contacts' grid, widened round each motion, paired each
    stick with four times as many (instructions a frame of the drape
    with self-collision: +93%, now +17%)."""
    xs, ys = world.old_xs, world.old_ys
    home_xs, home_ys = world.home_xs, world.home_ys
    stick_a, stick_b = world.stick_a, world.stick_b
    body = world.bodies()
    inv = 1.0 / max(sum(world.rest) / len(world.rest), 0.5)
    floor = math.floor
    grid: dict[int, list[int]] = {}
    knotted: dict[int, set[int]] = {}
    for k, (a, b) in enumerate(zip(stick_a, stick_b)):
        ax, ay, bx, by = xs[a], ys[a], xs[b], ys[b]
        cx0, cx1 = floor(min(ax, bx) * inv), floor(max(ax, bx) * inv)
        cy0, cy1 = floor(min(ay, by) * inv), floor(max(ay, by) * inv)
        near_a, near_b, mine = near[a], near[b], body[a]
        seen = set()
        for cx in range(cx0, cx1 + 1):
            base = cx * _ROW
            for cy in range(cy0, cy1 + 1):
                found = grid.get(base + cy)
                if found is None:
                    grid[base + cy] = [k]
                    continue
                for m in found:
                    c, d = stick_a[m], stick_b[m]
                    if m in seen or body[c] != mine or c in near_a or c in near_b or d in near_a or d in near_b:
                        continue
                    seen.add(m)
                    # Not sticks that crossed where their points were added
                    # (`World.home_xs`): a big square's braces, further apart
                    # along it than `World.SELF_REACH`, cross by design.
                    if _sticks_cross(xs, ys, a, b, c, d) and not _sticks_cross(home_xs, home_ys, a, b, c, d):
                        for p, q in ((a, c), (a, d), (b, c), (b, d)):
                            knotted.setdefault(p, set()).update(near[q])
                            knotted.setdefault(q, set()).update(near[p])
                found.append(k)
    return knotted


def _sticks_cross(xs: list[float], ys: list[float], a: int, b: int, c: int, d: int) -> bool:
    """Whether the sticks a–b and c–d cross, their points at (xs, ys)."""

    def turn(p: int, q: int, r: int) -> bool:
        return (xs[q] - xs[p]) * (ys[r] - ys[p]) - (ys[q] - ys[p]) * (xs[r] - xs[p]) > 0.0

    return turn(a, b, c) != turn(a, b, d) and turn(c, d, a) != turn(c, d, b)


def _broad_ends(xs: list[float], ys: list[float], oxs: list[float], oys: list[float], w: list[float],
                cell: float) -> tuple[list[float], list[float], bool]:
    """Where each point's motion ends for the broad phase (`_stick_pairs`),
    and whether some motion is longer than a `cell` there.

    Moving every end by the same amount keeps each pair's distance at every
    moment of the substep, so the broad phase may look at the motions less
    the free points' common one (the median, each way): boxes round
    motions, a heap kicked as one, at 30 kicks a frame 75 cells a substep
    each way, had each point's box and each stick's covering every other
    (a frame of 1.5 to 4 s, 10 to 19 million looks at a stick in a cell a
    substep, every point paired with nearly every stick). Motions all
    within a cell are taken as they are (the lists themselves), so a frame
    without fast points pays nothing for it."""
    if max(map(abs, map(sub, xs, oxs))) <= cell and max(map(abs, map(sub, ys, oys))) <= cell:
        return xs, ys, False
    free_x = sorted(x - ox for x, ox, wp in zip(xs, oxs, w) if wp != 0.0)
    free_y = sorted(y - oy for y, oy, wp in zip(ys, oys, w) if wp != 0.0)
    if not free_x:
        return xs, ys, True
    along_x, along_y = free_x[len(free_x) // 2], free_y[len(free_y) // 2]
    return [x - along_x for x in xs], [y - along_y for y in ys], True


def _swept_cover(inv: float, margin: float, cell: float, oxa: float, oya: float, xa: float, ya: float,
                 oxb: float, oyb: float, xb: float, yb: float) -> list[tuple[int, int, int, int]] | None:
    """The grid cells a stick (or a point: a == b) passes over as its ends
    move from (oxa, oya), (oxb, oyb) to (xa, ya), (xb, yb), `margin` round
    it: for each column cx, (cx, cx, lowest cy, highest cy). None when
    neither end moves further than a `cell` each way, whose box is as tight.
    The motion is cut into slices of at most a cell each way, and each
    column takes every cell from the lowest to the highest of the slices'
    boxes over it: a long motion's cells grow with its length, not as its
    box's with its square."""
    reach = max(abs(xa - oxa), abs(ya - oya), abs(xb - oxb), abs(yb - oyb))
    if reach <= cell:
        return None
    floor = math.floor
    slices = math.ceil(reach / cell)
    # In cells: each slice's box spans where its ends were as it began (the
    # last slice's end) and where they are as it ends.
    dax, day = (xa - oxa) * inv / slices, (ya - oya) * inv / slices
    dbx, dby = (xb - oxb) * inv / slices, (yb - oyb) * inv / slices
    oxa, oya, oxb, oyb, m = oxa * inv, oya * inv, oxb * inv, oyb * inv, margin * inv
    left, right = (oxa, oxb) if oxa < oxb else (oxb, oxa)
    top, bottom = (oya, oyb) if oya < oyb else (oyb, oya)
    columns: dict[int, list[int]] = {}
    for j in range(1, slices + 1):
        ax, ay, bx, by = oxa + dax * j, oya + day * j, oxb + dbx * j, oyb + dby * j
        new_left, new_right = (ax, bx) if ax < bx else (bx, ax)
        new_top, new_bottom = (ay, by) if ay < by else (by, ay)
        low = floor((top if top < new_top else new_top) - m)
        high = floor((bottom if bottom > new_bottom else new_bottom) + m)
        for cx in range(floor((left if left < new_left else new_left) - m),
                        floor((right if right > new_right else new_right) + m) + 1):
            span = columns.get(cx)
            if span is None:
                columns[cx] = [low, high]
            else:
                if low < span[0]:
                    span[0] = low
                if high > span[1]:
                    span[1] = high
        left, right, top, bottom = new_left, new_right, new_top, new_bottom
    return [(cx, cx, low, high) for cx, (low, high) in columns.items()]


def _stick_grid(world: World, ends_x: list[float], ends_y: list[float], margin: float, cell: float,
                long: bool, self_collision: bool) -> tuple[list[tuple[float, float, float, float]], _Grid]:
    """Each stick's box round its motion this substep (`margin` round it),
    and the grid of the cells the sticks cover: the last substep's
    (`World.stick_grid`), with the walks it kept, while every stick covers
    the cells it covered then (in a heap at rest, 199 substeps in 200)."""
    oxs, oys = world.old_xs, world.old_ys
    inv = 1.0 / cell
    floor = math.floor
    boxes = []
    covers = []
    for a, b in zip(world.stick_a, world.stick_b):
        xa, xb, oxa, oxb = ends_x[a], ends_x[b], oxs[a], oxs[b]
        ya, yb, oya, oyb = ends_y[a], ends_y[b], oys[a], oys[b]
        box = x0, x1, y0, y1 = _motion_box(xa, xb, oxa, oxb, ya, yb, oya, oyb, margin)
        boxes.append(box)
        covers.append(long and _swept_cover(inv, margin, cell, oxa, oya, xa, ya, oxb, oyb, xb, yb)
                      or ((floor(x0 * inv), floor(x1 * inv), floor(y0 * inv), floor(y1 * inv)),))
    grid = world.stick_grid
    if grid is None or grid.covers != covers or grid.self_collision != self_collision:
        grid = world.stick_grid = _Grid(world, covers, self_collision)
    return boxes, grid


class _Grid:
    """The broad phase's uniform grid (`_stick_pairs`): the sticks in each
    cell, built from `covers`, each stick's cells; and each point's last
    walk over its own cells, taken again only once those change."""

    def __init__(self, world: World, covers: list, self_collision: bool) -> None:
        body = world.bodies()
        stick_a, stick_b = world.stick_a, world.stick_b
        cells: dict[int, list[int]] = {}
        # The body whose sticks alone a cell holds, or -1 when it holds several
        # bodies': a point skips a cell of its own body's sticks whole, so an
        # untorn stretch of cloth costs a lookup, not a look at every stick.
        owner: dict[int, int] = {}
        for k, cover in enumerate(covers):
            stick_body = body[stick_a[k]]
            for cx0, cx1, cy0, cy1 in cover:
                for cx in range(cx0, cx1 + 1):
                    base = cx * _ROW
                    for cy in range(cy0, cy1 + 1):
                        key = base + cy
                        found = cells.get(key)
                        if found is None:
                            cells[key] = [k]
                            owner[key] = stick_body
                        else:
                            found.append(k)
                            if owner[key] != stick_body:
                                owner[key] = -1
        self.covers = covers
        self.self_collision = self_collision
        self.cells = cells
        self.owner = owner
        # With self_collision, the points of each cell's sticks: a point skips a
        # cell of its own body whose sticks all lie near it (`World.near`).
        self.ends = {key: {stick_a[k] for k in found} | {stick_b[k] for k in found}
                     for key, found in cells.items()} if self_collision else None
        # By point: the cells it walked last, and the sticks it found there.
        self.walks: dict[int, tuple[Any, list[int]]] = {}

    def walk(self, p: int, cover, mine: int, mine_near) -> list[int]:
        """The sticks in point p's cells `cover`, each once, in the order of
        its cells, but for cells of its own body's sticks alone (`mine`),
        all near it (`mine_near`, with self_collision)."""
        last = self.walks.get(p)
        if last is not None and last[0] == cover:
            return last[1]
        get, owner, ends = self.cells.get, self.owner, self.ends
        found = []
        # A stick in several of the point's cells: what `_stick_pairs` decides
        # is the same each time, so once will do (of the pile's 11,800 looks
        # at a radius of 1.2, 9,600).
        seen = set()
        for cx0, cx1, cy0, cy1 in cover:
            for cx in range(cx0, cx1 + 1):
                base = cx * _ROW
                for cy in range(cy0, cy1 + 1):
                    sticks = get(base + cy)
                    if sticks is None or (owner[base + cy] == mine
                                          and (ends is None or ends[base + cy] <= mine_near)):
                        continue
                    for k in sticks:
                        if k not in seen:
                            seen.add(k)
                            found.append(k)
        self.walks[p] = cover, found
        return found


def _start_box(oxs: list[float], oys: list[float], loop: list[int]) -> tuple[float, float, float, float]:
    xs = [oxs[i] for i in loop]
    ys = [oys[i] for i in loop]
    return min(xs), max(xs), min(ys), max(ys)


class _Edges(dict):
    """Stick indices by (a, b), both ways round: built on the first look,
    which only a point inside a body takes."""

    def __init__(self, stick_a: list[int], stick_b: list[int]) -> None:
        super().__init__()
        self.sticks = stick_a, stick_b

    def __missing__(self, ends: tuple[int, int]) -> int:
        stick_a, stick_b = self.sticks
        for k, (a, b) in enumerate(zip(stick_a, stick_b)):
            self[a, b] = self[b, a] = k
        return self[ends]


def _way_out(xs: list[float], ys: list[float], oxs: list[float], oys: list[float], p: int, loop: list[int],
             kept: dict[int, float], n: int, edges: _Edges,
             sunk: list[int] | None = None) -> tuple[int, int, int, float] | None:
    """If point p was inside the closed outline `loop` as the substep began,
    the contact (p, a, b, side) that pushes it out through an edge a–b of
    the loop: the one it would leave by going back the way it moved
    relative to the loop's points this substep, or if it did not move
    relative to them, the nearest. Else None; and None for a point the
    last substep kept outside one of the edges (`kept`, keys stick * n +
    point): one that has just crossed it, which the sides kept push back
    out the way it came.

    The side of a stick a point is kept on is the side it came from: one
    that was inside a body as the substep began (dropped there, left there
    while collisions were off, or pushed in by a crush) was kept inside it
    for good. (By the nearest edge alone, a square sunk into another
    deeper than it was from the sides came out by the sides, splayed
    round the other's top, 90% strain.)

    p goes into `sunk`, when given, if it was inside, kept outside an edge
    or not (`_stick_pairs`)."""
    px, py = oxs[p], oys[p]
    area = 0.0
    inside = outside = 0
    nearest = -1
    depth = 0.0
    mx = my = 0.0
    a = loop[-1]
    for k, b in enumerate(loop):
        ax, ay, bx, by = oxs[a], oys[a], oxs[b], oys[b]
        area += ax * by - bx * ay
        ex, ey = bx - ax, by - ay
        cross = ex * (py - ay) - ey * (px - ax)
        if cross > 0.0:
            inside += 1
        elif cross < 0.0:
            outside += 1
        else:
            return None
        if inside and outside:
            return None
        length = math.sqrt(ex * ex + ey * ey)
        d = abs(cross) / length if length > 0.0 else math.inf
        if nearest < 0 or d < depth:
            nearest, depth = k, d
        mx += xs[b] - bx
        my += ys[b] - by
        a = b
    # Inside when on the inside of every edge, as the loop turns now (a
    # body turned inside out turns the other way).
    if (inside > 0) != (area > 0.0):
        return None
    if sunk is not None:
        sunk.append(p)
    out = -1.0 if area > 0.0 else 1.0        # the outside of an edge taken in the loop's order
    stick_a = edges.sticks[0]
    # Back along its motion relative to the loop: from p along (dx, dy).
    dx = mx / len(loop) - (xs[p] - px)
    dy = my / len(loop) - (ys[p] - py)
    back = math.inf
    a = loop[-1]
    for k, b in enumerate(loop):
        j = edges[a, b]
        if kept.get(j * n + p) == (out if stick_a[j] == a else -out):
            return None
        ax, ay = oxs[a], oys[a]
        ex, ey = oxs[b] - ax, oys[b] - ay
        turn = dx * ey - dy * ex
        if turn != 0.0:
            reach = ((ax - px) * ey - (ay - py) * ex) / turn
            along = ((ax - px) * dy - (ay - py) * dx) / turn
            if 0.0 < reach < back and 0.0 <= along <= 1.0:
                back, nearest = reach, k
        a = b
    return p, loop[nearest - 1], loop[nearest], out


def _sides_and_sweeps(xs: list[float], ys: list[float], oxs: list[float], oys: list[float],
                      stick_a: list[int], stick_b: list[int],
                      candidates: list[tuple[int, int, int]], radius: float, impacts: dict[int, float],
                      joined: list[bool], kept: dict[int, float], sides: dict[int, float],
                      overlaps: _Overlaps) -> list[tuple[int, int, int, float, int]]:
    """The pairs (p, a, b, side, index in the list) of the `candidates` (p,
    k, key: the stick k joins a and b), each with the side of stick a–b
    (+1 or -1) point p is to be kept on, and the swept test: if p's motion
    relative to the stick crossed it, p and the stick's ends are to stop
    short of it (into `impacts`, for `_stops`). No
    pair when there is no side to keep (the three were in line at the start),
    nor for one that overlapped by more than `overlaps.slop` as the
    substep began: that one goes into `overlaps` instead, for
    `_solve_overlaps`. The side is remembered in `sides` under `key`.
    One loop over them all, each stick's own terms worked out once for its
    pairs (the pile at a radius of 1.2: 2,200 pairs a substep, 18 a stick;
    a call a pair, and each stick's terms worked out for each, took 30% more).

    The side is the one p started the substep on, as the substep's start
    left the three, not as this substep's motion leaves them: the relaxation
    puts back most of a motion that strains the sticks, and a side judged
    after it was wrong once it had (a kicked cloth pinned along its top, its
    sticks swung round by the kick, then back, had every point near them
    pushed through to the side it was judged on, and tore). Beside the stick, within its length,
    a point changes sides only by crossing it, which the swept test stops:
    so there the side is the one remembered from the last substep (in
    `kept`), and a point the last substep left on the wrong side (the
    iterations ran out, or the solve at a corner pushed it round) is pushed
    back out, not on through. Beyond a free end, which a point may go round,
    it is not remembered."""
    pairs = []
    crossed, struck = overlaps.crossed, overlaps.struck
    reach = overlaps.reach
    reach2 = reach * reach
    remembered = kept.get
    sqrt = math.sqrt
    # Each stick as the substep began, (a, b, oax, oay, ex, ey, started2): its
    # first end, its direction and its squared length; then as it is, (ax, ay,
    # fx, fy); then the motion of each end.
    sticks = []
    for a, b in zip(stick_a, stick_b):
        oax, oay, ax, ay = oxs[a], oys[a], xs[a], ys[a]
        ex, ey = oxs[b] - oax, oys[b] - oay
        sticks.append((a, b, oax, oay, ex, ey, ex * ex + ey * ey, ax, ay, xs[b] - ax, ys[b] - ay,
                       ax - oax, ay - oay, xs[b] - oxs[b], ys[b] - oys[b]))
    for p, k, key in candidates:
        a, b, oax, oay, ex, ey, started2, ax, ay, fx, fy, dax, day, dbx, dby = sticks[k]
        opx = oxs[p]
        opy = oys[p]
        t = ((opx - oax) * ex + (opy - oay) * ey) / started2 if started2 > 0.0 else 0.0
        came = ex * (opy - oay) - ey * (opx - oax)
        beside = 0.0 <= t <= 1.0
        if beside:
            side = remembered(key, 0.0)
            if side and came * side <= 0.0:
                # On the wrong side already (or on the line): nothing to sweep.
                sides[key] = side
                crossed.append((p, a))
                pairs.append((p, a, b, side, len(pairs)))
                continue
            remember = True
        else:
            remember = joined[a] if t < 0.0 else joined[b]
            t = 0.0 if t < 0.0 else 1.0
        if came == 0.0:
            continue
        side = 1.0 if came > 0.0 else -1.0
        # Where the point started, carried along with the stick's nearest point:
        # its motion in the stick's frame runs from there to where it is now.
        sx = opx + (1.0 - t) * dax + t * dbx
        sy = opy + (1.0 - t) * day + t * dby
        start = fx * (sy - ay) - fy * (sx - ax)
        if start == 0.0:
            continue
        px = xs[p]
        py = ys[p]
        end = fx * (py - ay) - fy * (px - ax)
        if (end > 0.0) != (start > 0.0):
            # Crossed the stick's line: on the stick itself, or beside it?
            mx, my = px - sx, py - sy
            u = start / (start - end)
            cx, cy = sx + mx * u, sy + my * u
            length2 = fx * fx + fy * fy
            s = ((cx - ax) * fx + (cy - ay) * fy) / length2 if length2 > 0.0 else -1.0
            if 0.0 <= s <= 1.0:
                stop = _stop(start, end, sqrt(length2), radius)
                if stop is not None:
                    _impact(impacts, p, stop)
                    _impact(impacts, a, stop)
                    _impact(impacts, b, stop)
                    struck.append((stop if stop > 0.0 else 0.0, p, a, b, s, fx, fy, start))
        if remember:
            sides[key] = side
        if reach > 0.0:
            if beside:
                # Started the substep beside the stick, on its side, less than `reach` out from it?
                cross = came * side
                if started2 != 0.0 and cross * cross < reach2 * started2:
                    overlaps.add(p, a, b, side, overlaps.radius - cross / sqrt(started2))
                    continue
            else:
                q = a if t == 0.0 else b
                dx, dy = opx - oxs[q], opy - oys[q]
                d2 = dx * dx + dy * dy
                if d2 < reach2:
                    overlaps.add(p, a, b, side, overlaps.radius - sqrt(d2))
                    continue
        pairs.append((p, a, b, side, len(pairs)))
    return pairs


class _Overlaps(list):
    """(p, a, b, side, depth allowed to remain, depth to move) for each
    point p that overlapped the stick a–b by more than `slop` as the
    substep began: more than a resting
    contact carries from one substep into the next (less than gravity sinks
    a point in a substep), so an overlap this substep's motion did not make
    (`_solve_overlaps`). And in `crossed`, (p, a) for each point p that
    began the substep on the wrong side of the stick a–b it is kept on,
    beside it: sunk into its body (`_separate`). And in `struck`, (u, p,
    a, b, s, ex, ey, start) for each point p the swept test stops short of
    the stick a–b, at fraction u of its motion: s where along the stick it
    crossed, (ex, ey) the stick as the motion ends, `start` the side p came
    from (signed), for `_bumps`."""

    def __init__(self, world: World, radius: float) -> None:
        super().__init__()
        self.crossed: list[tuple[int, int]] = []
        self.struck: list[tuple[float, int, int, int, float, float, float, float]] = []
        h = world.substep_time
        self.radius = radius
        self.slop = abs(world.params.gravity) * h * h
        # Overlapping from further than this out from a stick (beside it) or
        # its end: the point started the substep overlapping it by more than slop.
        self.reach = radius - self.slop
        # What of it may go a substep. More, a pile spawned at a radius of 3
        # crushed itself in a frame or two (at 4 times gravity's sink a
        # substep, 629% strain); the floor moves it in zero gravity.
        self.cap = max(self.slop, 0.05 * radius)

    def add(self, p: int, a: int, b: int, side: float, depth: float) -> None:
        """The pair, overlapping by `depth` as the substep began: all but
        `cap` of it may remain after this substep."""
        self.append((p, a, b, side, max(0.0, depth - self.cap), min(depth, self.cap)))


def keep_held_out_of_obstacles(world: World, p: int) -> None:
    """Put the held point p, just placed by the hand, outside every
    obstacle: stopped where its move from its old position first reached
    one, pushed out of any it ends in, on the side of each segment it came
    from. A held point has infinite mass, so no pass of the solve moves it:
    this is the one place an obstacle can stop it. Only the point itself:
    its body follows by its sticks and meets the obstacles on its own."""
    if not (world.circles or world.segments):
        return
    radius = world.params.radius
    impacts: dict[int, float] = {}
    circles, segments = _obstacle_pairs(world, radius, impacts, moving=[p])
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys
    if impacts:
        u = impacts[p]
        xs[p] = oxs[p] + (xs[p] - oxs[p]) * u
        ys[p] = oys[p] + (ys[p] - oys[p]) * u
    # One pass clears one obstacle; where several overlap, each pass pushes
    # the point out of one into another less deep. No bounce, no friction:
    # the hand sets its speed, and its motion is all its own (`began`).
    began = (xs, ys)
    last_x = [xs[p]] * len(circles)
    last_y = [ys[p]] * len(circles)
    for _ in range(world.params.iterations):
        if circles:
            _solve_circles(xs, ys, oxs, oys, circles, last_x, last_y, radius * radius, 0.0, None, 0.0, 0.0,
                           0.0, began, math.sqrt)
        if segments:
            _solve_segments(xs, ys, oxs, oys, segments, radius, 0.0, None, 0.0, 0.0, 0.0,
                            began, math.sqrt)


def _obstacle_pairs(world: World, radius: float, impacts: dict[int, float],
                    hits: dict[int, tuple[float, float, float]] | None = None,
                    moving: list[int] | None = None, margin: float = 0.0) -> tuple[list, list]:
    """(point, cx, cy, reach, r) for every point that may touch a circle
    (reach: r and the point's radius; r: the circle itself, the core the
    swept test looks for a path through), and
    (point, x1, y1, x2, y2, side) for every one that may touch a segment.
    Crossings go into `impacts`, and into `hits`, when given, with the
    surface's normal where each point first hits (`_glances`). `moving`:
    the points to look at, by default every free point; `margin`: how much
    further than its motion a point may be moved (`_dragged_pairs`).

    A point is looked at when its motion comes within a radius more than
    contact needs, as `_stick_pairs` widens its boxes: the relaxation moves
    points further. (Without, a point on the ball's side that its sticks
    pulled in after its motion had ended just outside the ball's box ended
    the frame inside the ball, was pushed out the next, and so on for ever.)"""
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    circles, segments = [], []
    if not (world.circles or world.segments):
        return circles, segments
    if moving is None:
        moving = [p for p, wp in enumerate(w) if wp != 0.0]
    for cx, cy, r in world.circles:
        reach = r + radius
        box = reach + radius + margin
        x0, x1, y0, y1 = cx - box, cx + box, cy - box, cy + box
        for p in moving:
            x, y, ox, oy = xs[p], ys[p], oxs[p], oys[p]
            if (x < x0 and ox < x0) or (x > x1 and ox > x1) or (y < y0 and oy < y0) or (y > y1 and oy > y1):
                continue
            u = _circle_entry(x, y, ox, oy, cx, cy, reach, r)
            if u is not None:
                _impact(impacts, p, u)
                if hits is not None:
                    dx, dy = ox + (x - ox) * u - cx, oy + (y - oy) * u - cy
                    d = math.hypot(dx, dy)
                    _hit(hits, p, u, *((dx / d, dy / d) if d else (0.0, -1.0)))
            circles.append((p, cx, cy, reach, r))
    for sx1, sy1, sx2, sy2 in world.segments:
        box = 2.0 * radius + margin
        x0, x1 = min(sx1, sx2) - box, max(sx1, sx2) + box
        y0, y1 = min(sy1, sy2) - box, max(sy1, sy2) + box
        ex, ey = sx2 - sx1, sy2 - sy1
        length = math.hypot(ex, ey)
        for p in moving:
            x, y, ox, oy = xs[p], ys[p], oxs[p], oys[p]
            if (x < x0 and ox < x0) or (x > x1 and ox > x1) or (y < y0 and oy < y0) or (y > y1 and oy > y1):
                continue
            start = ex * (oy - sy1) - ey * (ox - sx1)
            end = ex * (y - sy1) - ey * (x - sx1)
            if start == 0.0:
                start = end
                if start == 0.0:
                    continue
            elif (end > 0.0) != (start > 0.0):
                u = start / (start - end)
                hx, hy = ox + (x - ox) * u, oy + (y - oy) * u
                s = ((hx - sx1) * ex + (hy - sy1) * ey) / (ex * ex + ey * ey)
                if 0.0 <= s <= 1.0:
                    stop = _stop(start, end, length, radius)
                    if stop is not None:
                        _impact(impacts, p, stop)
                        if hits is not None:
                            side = 1.0 if start > 0.0 else -1.0
                            _hit(hits, p, stop, -ey / length * side, ex / length * side)
            segments.append((p, sx1, sy1, sx2, sy2, 1.0 if start > 0.0 else -1.0))
    return circles, segments


def _dragged_pairs(world: World, radius: float, circles: list, segments: list) -> tuple[list, list]:
    """`circles` and `segments` (`_obstacle_pairs`) and, when some point
    moves further than a radius and gravity's sink, every free point of
    each open body with a point in them paired with every obstacle within
    the longest motion of its points. An open body stops point by point
    (`_stops`), and a point slow beside the rest of it goes on with it
    only as its sticks pull it, so the rest goes on while its sticks drag
    such points after it and it back towards them, further than their own
    motions reach: paired by its own motion alone, a point of the drape's
    cloth kicked left at 10 times `kick` was dragged into the ball unseen
    and ended a frame 2.5 cells from its centre, inside it (at 5 times,
    3.2); dragged in one pass further than the circle is wide, a point goes
    through it. (Segments keep each point on its side already.)"""
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    # A point at rest moves gravity's sink a substep. (Counted as a motion,
    # the drape at rest, its points moving 0.51 a substep, paid 10% a frame
    # for this.) Most substeps nothing moves further: min and max run in C.
    h = world.substep_time
    far = radius + abs(world.params.gravity) * h * h
    if max(map(abs, map(sub, xs, oxs))) <= far and max(map(abs, map(sub, ys, oys))) <= far:
        return circles, segments
    body = world.bodies()
    loops = world.loops()
    near = {body[pair[0]] for pair in circles} | {body[pair[0]] for pair in segments}
    dragged = {b for b in near if loops[b] is None}
    points = [q for q, wq in enumerate(w) if wq != 0.0 and body[q] in dragged]
    reach = max((math.hypot(xs[q] - oxs[q], ys[q] - oys[q]) for q in points), default=0.0)
    if reach <= far:
        return circles, segments
    more_circles, more_segments = _obstacle_pairs(world, radius, {}, moving=points, margin=reach)
    sided = set(segments)
    return ([pair for pair in circles if body[pair[0]] not in dragged] + more_circles,
            segments + [pair for pair in more_segments if pair not in sided])


def _end_pairs(world: World, radius: float, impacts: dict[int, float]) -> list[tuple[int, int, float, float, float]]:
    """(a, b, x, y, side) for every stick a–b that may touch the end (x, y)
    of a segment, `side` the side of the stick the end was on as the
    substep began. A segment keeps points off it, and its end must keep
    sticks off it too: without, a body slid off a segment's end past it,
    its sticks straddling the end (the ramp's square, through the cell
    between the ramp's lower end and the wall, on under the ramp). A stick
    whose motion carried it across an end stops short (`_stops`)."""
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    # Only the ends within reach of some point's motion (min and max run in C).
    x0 = min(min(xs), min(oxs)) - radius
    x1 = max(max(xs), max(oxs)) + radius
    y0 = min(min(ys), min(oys)) - radius
    y1 = max(max(ys), max(oys)) + radius
    ends = [(x, y) for sx1, sy1, sx2, sy2 in world.segments for x, y in ((sx1, sy1), (sx2, sy2))
            if x0 <= x <= x1 and y0 <= y <= y1]
    if not ends:
        return []
    pairs = []
    for a, b in zip(world.stick_a, world.stick_b):
        if w[a] == 0.0 and w[b] == 0.0:
            continue
        xa, xb, oxa, oxb = xs[a], xs[b], oxs[a], oxs[b]
        ya, yb, oya, oyb = ys[a], ys[b], oys[a], oys[b]
        x0, x1, y0, y1 = _motion_box(xa, xb, oxa, oxb, ya, yb, oya, oyb, radius)
        for qx, qy in ends:
            if qx < x0 or qx > x1 or qy < y0 or qy > y1:
                continue
            ex, ey = oxb - oxa, oyb - oya
            start = ex * (qy - oya) - ey * (qx - oxa)
            if start == 0.0:
                continue
            fx, fy = xb - xa, yb - ya
            end = fx * (qy - ya) - fy * (qx - xa)
            if (end > 0.0) != (start > 0.0):
                length2 = fx * fx + fy * fy
                s = ((qx - xa) * fx + (qy - ya) * fy) / length2 if length2 > 0.0 else -1.0
                if 0.0 <= s <= 1.0 and not _moved_off(world, a, b, qx, qy, start, end, radius):
                    stop = _stop(start, end, math.sqrt(length2), radius)
                    if stop is not None:
                        _impact(impacts, a, stop)
                        _impact(impacts, b, stop)
            pairs.append((a, b, qx, qy, 1.0 if start > 0.0 else -1.0))
    return pairs


def _circle_stick_pairs(world: World, radius: float, impacts: dict[int, float]
                        ) -> list[tuple[int, int, float, float, float]]:
    """(a, b, cx, cy, r) for every stick a–b that may reach into the
    circle (cx, cy, r): points keep a radius out of a circle, and its
    inside must keep sticks out too. Without, at one pass the drape's
    cloth, its sticks stretched to six times their length by its fall,
    slid through the ball on them in ten frames and lay on the floor
    beneath it; at five passes, kicked up twice, it fell back through it.
    The side is judged pass by pass (`_solve_circle_sticks`): a stick whose motion
    carried it across a circle's centre stops short (`_stops`), so its
    centre stays on the side it was.

    While nothing moves further than a radius and gravity's sink a
    substep, the passes stretch a stick no more than the most any is
    stretched now, and the circle's contacts with points keep its ends a
    radius out: only a stick longer than the chord between two such ends
    that touches the circle can reach in, and only within that stretch of
    it. (All within reach kept, the drape's cloth at rest round the ball,
    none of its sticks in it, cost its frame 60% more.) Faster, a stick's
    ends may be dragged as far as the furthest motion, further in."""
    xs, ys, oxs, oys, w = world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass
    stick_a, stick_b = world.stick_a, world.stick_b
    # Lengths, stretches and motions in C: most substeps no stick is kept.
    lengths = list(map(math.hypot, map(sub, [xs[b] for b in stick_b], [xs[a] for a in stick_a]),
                       map(sub, [ys[b] for b in stick_b], [ys[a] for a in stick_a])))
    stretch = max(0.0, max(map(sub, lengths, world.rest)))
    drag = max(max(map(abs, map(sub, xs, oxs))), max(map(abs, map(sub, ys, oys))))
    h = world.substep_time
    if drag <= radius + abs(world.params.gravity) * h * h:
        smallest = min(r for _, _, r in world.circles)
        chord = 2.0 * math.sqrt(2.0 * smallest * radius + radius * radius)
        sticks = [k for k, length in enumerate(lengths) if length + stretch > chord]
        margin = stretch
    else:
        sticks = range(len(lengths))
        margin = stretch + drag
    pairs = []
    for k in sticks:
        a = stick_a[k]
        b = stick_b[k]
        if w[a] == 0.0 and w[b] == 0.0:
            continue
        xa, xb, oxa, oxb = xs[a], xs[b], oxs[a], oxs[b]
        ya, yb, oya, oyb = ys[a], ys[b], oys[a], oys[b]
        x0, x1, y0, y1 = _motion_box(xa, xb, oxa, oxb, ya, yb, oya, oyb, margin)
        for cx, cy, r in world.circles:
            if cx < x0 - r or cx > x1 + r or cy < y0 - r or cy > y1 + r:
                continue
            if (w[a] == 0.0 and (xa - cx) ** 2 + (ya - cy) ** 2 < r * r) \
                    or (w[b] == 0.0 and (xb - cx) ** 2 + (yb - cy) ** 2 < r * r):
                continue    # pinned inside it: no way out for the stick
            start = (oxb - oxa) * (cy - oya) - (oyb - oya) * (cx - oxa)
            end = (xb - xa) * (cy - ya) - (yb - ya) * (cx - xa)
            if start != 0.0 and (end > 0.0) != (start > 0.0) and lengths[k] > 0.0 \
                    and not _went_round(world, a, b, cx, cy, start, end):
                # Across the centre at any depth: pushed out on the side it
                # is on then, it would go on through.
                stop = _stop(start, end, lengths[k], r, past=0.0)
                if stop is not None:
                    _impact(impacts, a, stop)
                    _impact(impacts, b, stop)
            elif _distance_to(xa, ya, xb, yb, cx, cy) >= r + margin:
                continue
            pairs.append((a, b, cx, cy, r))
    return pairs


def _distance_to(xa: float, ya: float, xb: float, yb: float, qx: float, qy: float) -> float:
    """How far the point (qx, qy) is from the segment from (xa, ya) to (xb, yb)."""
    ex, ey = xb - xa, yb - ya
    length2 = ex * ex + ey * ey
    t = ((qx - xa) * ex + (qy - ya) * ey) / length2 if length2 > 0.0 else 0.0
    t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
    return math.hypot(xa + ex * t - qx, ya + ey * t - qy)


def _motion_box(xa: float, xb: float, oxa: float, oxb: float, ya: float, yb: float, oya: float, oyb: float,
                margin: float) -> tuple[float, float, float, float]:
    """(x0, x1, y0, y1): the box round a stick's ends before and after
    their motion, `margin` wider on every side."""
    return (min(xa, xb, oxa, oxb) - margin, max(xa, xb, oxa, oxb) + margin,
            min(ya, yb, oya, oyb) - margin, max(ya, yb, oya, oyb) + margin)


def _went_round(world: World, a: int, b: int, qx: float, qy: float, start: float, end: float) -> bool:
    """Whether the stick a–b, whose line crossed the point (qx, qy) this
    substep (`start` and `end`, its cross products before and after, of
    opposite signs), passed it beyond its ends, turning or sliding past it,
    rather than across it: judged where the line crossed the point, the
    stick's ends moving straight."""
    xs, ys, oxs, oys = world.xs, world.ys, world.old_xs, world.old_ys
    u = start / (start - end)
    cxa, cya = oxs[a] + (xs[a] - oxs[a]) * u, oys[a] + (ys[a] - oys[a]) * u
    gx, gy = oxs[b] + (xs[b] - oxs[b]) * u - cxa, oys[b] + (ys[b] - oys[b]) * u - cya
    crossing2 = gx * gx + gy * gy
    return crossing2 != 0.0 and not 0.0 <= ((qx - cxa) * gx + (qy - cya) * gy) / crossing2 <= 1.0


def _moved_off(world: World, a: int, b: int, qx: float, qy: float, start: float, end: float,
               radius: float) -> bool:
    """Whether the stick a–b, which crossed the end (qx, qy) by `_end_pairs`'
    test (within its length once it had moved), only moved off it: went
    round it (`_went_round`), and left on the side away from the middle of
    its closed body. Stopped there, a square resting on the ramp's lower
    end and kicked up the slope stayed where it was (its side, moved 5
    cells off, had the end within its length, 4.5 cells out)."""
    if not _went_round(world, a, b, qx, qy, start, end):
        return False
    points = world.loops()[world.bodies()[a]]
    if points is None:
        return False  # an open body (a rope, a cloth) has no middle to be on the side of
    xs, ys = world.xs, world.ys
    mx = sum(xs[p] for p in points) / len(points)
    my = sum(ys[p] for p in points) / len(points)
    fx, fy = xs[b] - xs[a], ys[b] - ys[a]
    middle = (fx * (my - ys[a]) - fy * (mx - xs[a])) / math.sqrt(fx * fx + fy * fy)
    return abs(middle) > radius and (middle > 0.0) != (end > 0.0)


def _solve_ends(xs, ys, oxs, oys, w, ends, radius, friction, sqrt) -> None:
    """Keep each stick `radius` clear of a segment's end, on its side, and
    take friction off its slip over the end: a static point against a
    stick, as `_solve_sticks` solves a point of another body against one
    (beyond the stick's ends, its points meet the segment)."""
    for a, b, qx, qy, side in ends:
        found = _beside(xs, ys, qx, qy, a, b, side, radius, sqrt)
        if found is None:
            continue
        t, nx, ny, depth = found
        if t <= 0.0 or t >= 1.0 or depth <= 0.0:
            continue
        wa = w[a] * (1.0 - t)
        wb = w[b] * t
        denom = wa * (1.0 - t) + wb * t
        if denom == 0.0:
            continue
        lam = depth / denom
        xs[a] -= nx * wa * lam
        ys[a] -= ny * wa * lam
        xs[b] -= nx * wb * lam
        ys[b] -= ny * wb * lam
        if friction:
            _hold_stick(xs, ys, oxs, oys, a, b, t, wa, wb, denom, ny * side, -nx * side, friction * depth)


def _solve_circle_sticks(xs, ys, oxs, oys, w, pairs, friction, sqrt) -> None:
    """Keep each stick out of its circle (`_circle_stick_pairs`), on the
    side of the centre it is on, and take friction off its slip round it,
    as `_solve_ends` does a segment's end.

    The push is no throw: what it moves the stick out by beyond the speed
    it came in at is taken out of its speed too, as a point's `_surface`
    takes it. (Thrown, the drape's cloth at one pass, thrown down onto the
    ball at 5 cells a frame, had its sticks pulled into the ball by the
    fall pushed out several cells at a time, and a corner thrown off the
    ball's side came back through it.)"""
    for a, b, cx, cy, r in pairs:
        ax = xs[a]
        ay = ys[a]
        ex = xs[b] - ax
        ey = ys[b] - ay
        length2 = ex * ex + ey * ey
        cross = ex * (cy - ay) - ey * (cx - ax)
        if cross * cross >= r * r * length2:
            continue    # its line is clear of the circle
        t = ((cx - ax) * ex + (cy - ay) * ey) / length2
        if t <= 0.0 or t >= 1.0:
            continue    # beyond its ends: the points' own contacts
        # Its centre cannot have crossed the stick since the swept test (it
        # stops short a stick that would), so the side it is on is the way
        # out. Kept from the substep's start instead, a stick of the drape's
        # cloth that turned on the ball's top, the centre now on its other
        # side, was pulled through to that side at once.
        length = sqrt(length2)
        side = 1.0 if cross > 0.0 else -1.0
        nx = -ey / length * side
        ny = ex / length * side
        depth = r - cross * side / length
        wa = w[a] * (1.0 - t)
        wb = w[b] * t
        denom = wa * (1.0 - t) + wb * t
        if denom == 0.0:
            continue
        # Its speed in, at the contact, before the push.
        inward = ((1.0 - t) * (xs[a] - oxs[a]) + t * (xs[b] - oxs[b])) * nx \
            + ((1.0 - t) * (ys[a] - oys[a]) + t * (ys[b] - oys[b])) * ny
        lam = depth / denom
        xs[a] -= nx * wa * lam
        ys[a] -= ny * wa * lam
        xs[b] -= nx * wb * lam
        ys[b] -= ny * wb * lam
        thrown = depth - inward if inward > 0.0 else depth
        if thrown > 0.0:
            mu = thrown / denom
            oxs[a] -= nx * wa * mu
            oys[a] -= ny * wa * mu
            oxs[b] -= nx * wb * mu
            oys[b] -= ny * wb * mu
        if friction:
            _hold_stick(xs, ys, oxs, oys, a, b, t, wa, wb, denom, ny, -nx, friction * depth)


def _hold_stick(xs, ys, oxs, oys, a, b, t, wa, wb, denom, tx, ty, limit) -> None:
    """Take up to `limit` of the stick a–b's slip along (tx, ty) this
    substep off at its contact, fraction t along it: Coulomb's friction
    against a static point."""
    slip = -((1.0 - t) * (xs[a] - oxs[a]) + t * (xs[b] - oxs[b])) * tx \
        - ((1.0 - t) * (ys[a] - oys[a]) + t * (ys[b] - oys[b])) * ty
    slip = slip if -limit <= slip <= limit else limit if slip > 0.0 else -limit
    mu = slip / denom
    xs[a] += tx * wa * mu
    ys[a] += ty * wa * mu
    xs[b] += tx * wb * mu
    ys[b] += ty * wb * mu


def _circle_entry(x: float, y: float, ox: float, oy: float, cx: float, cy: float,
                  reach: float, core: float) -> float | None:
    """The fraction of the motion (ox, oy) -> (x, y) at which a point whose
    straight path went through `core`, the circle itself, nearest its
    centre mid-move, entered the circle with its radius round it (`reach`);
    None if it did not: it missed, or ends in the circle on the side it
    came from (the solve pushes that out), or only grazed it, its path
    outside `core` within the point's radius round it. A point sliding
    round the circle cuts a sliver off that skin with every move; stopped
    there, its whole body was rewound to where the substep began every
    other frame, and the drape never settled (a cloth hanging over the
    ball, kinetic energy 35.8 for ever at 5 iterations). Through the
    circle itself, the solve's nearest way out may be on through, or past
    where it came in: the drape kicked left once went through the ball,
    and its cloth thrown down onto it at 20 cells a frame had a point
    dragged through it into the skin on its far side (at 10 a frame and 3
    iterations, one through a side of the ball, from above it to below)."""
    fx, fy = ox - cx, oy - cy
    dx, dy = x - ox, y - oy
    a = dx * dx + dy * dy
    half_b = fx * dx + fy * dy
    if not 0.0 < -half_b < a:
        return None     # nearest the centre where it began or ends: missed, or ends in it on its side
    if fx * fx + fy * fy - half_b * half_b / a >= core * core:
        return None     # nearest the centre mid-move, and still outside the circle itself
    c = fx * fx + fy * fy - reach * reach
    if c <= 0.0:
        return 0.0      # from its surface (stopped there before) right through
    disc = half_b * half_b - a * c
    if disc <= 0.0:
        return None
    u = (-half_b - math.sqrt(disc)) / a
    return u if u < 1.0 else None


# -- the solve, one pass --------------------------------------------------------------------


Grips = tuple[list[float], list[float]]  # per contact: the depth pushed out, the slip taken off


def _grips(count: int) -> Grips:
    return [0.0] * count, [0.0] * count


class _Sweeps:
    """The passes' sweeps over a substep's stick pairs, each pair looked at
    only while it can touch.

    Most pairs are clear by far: the broad phase takes every stick within
    two radii of each motion. A pair whose point is clear of its stick by a
    skin more than contact, on the side kept, stays clear until one of the
    three has moved half a skin: its distance falls by at most what its
    point and its stick's two ends move, and to come to the wrong side
    beside the stick its point must swing 90 degrees round an end, further
    than such moves can turn it if the stick is not short (`_near`). So a
    sweep looks only at the pairs not clear as last noted, in the same
    order, and each pair is solved exactly as a sweep over them all would
    solve it. They are noted afresh once a sweep might move a point the
    rest of half a skin (going by the last); one that does is finished over
    every pair (`_solve_sticks` stops where the budget ran out)."""

    def __init__(self, world: World, pairs: list[tuple[int, int, int, float, int]], radius: float,
                 friction: float, capped: list[bool]) -> None:
        self.world = world
        self.pairs = pairs
        self.radius = radius
        self.friction = friction
        self.capped = capped
        # As wide as contact, but at most half a typical stick, so that such a stick is not short (`_near`).
        self.skin = min(radius, 0.5 * sum(world.rest) / len(world.rest))
        # The pairs not clear as last noted, and where every point was then.
        self.near: list[tuple[int, int, int, float, int]] | None = None
        self.noted_xs: list[float] = []
        self.noted_ys: list[float] = []
        # The most a sweep moved a point, the last time; sweeps since the note; whether notes pay.
        self.last_moved = 0.0
        self.swept = 0
        self.noting = True

    def sweep(self) -> None:
        world = self.world
        args = (world.xs, world.ys, world.old_xs, world.old_ys, world.inv_mass)
        since = self._since_noted() if self.noting else None
        if since is None:
            _solve_sticks(*args, self.pairs, self.radius, self.friction, self.capped, None, math.inf)
            return
        moved = [0.0] * len(world.xs)
        stopped = _solve_sticks(*args, self.near, self.radius, self.friction, self.capped, moved,
                                0.5 * self.skin - since)
        self.swept += 1
        self.last_moved = max(moved)
        if stopped >= 0:
            _solve_sticks(*args, self.pairs[stopped + 1:], self.radius, self.friction, self.capped, None, math.inf)

    def _since_noted(self) -> float | None:
        """How far a point may have moved since the note, noting afresh
        first if a sweep that moves as much as the last could take it
        half a skin; None, and no more notes, if the last lasted one sweep."""
        xs, ys = self.world.xs, self.world.ys
        if self.near is not None:
            # At most this far: the largest move along x and along y, found in C.
            dx = max(map(abs, map(sub, xs, self.noted_xs)))
            dy = max(map(abs, map(sub, ys, self.noted_ys)))
            since = math.sqrt(dx * dx + dy * dy)
            if since + self.last_moved < 0.5 * self.skin:
                return since
            if self.swept == 1:
                # Such a note did not pay: the points move too far a sweep
                # (a stack settling) for notes, this substep.
                self.noting = False
                return None
        self.near = _near(xs, ys, self.pairs, self.radius, self.skin)
        self.noted_xs = xs[:]
        self.noted_ys = ys[:]
        self.swept = 0
        return 0.0


def _near(xs, ys, pairs, radius, skin) -> list[tuple[int, int, int, float, int]]:
    """Each pair whose point is not clear of its stick by `skin` beyond
    `radius` on the side kept, or whose stick is short: one whose turn,
    with its point's round an end, could take the point 90 degrees round
    while none of the three moves half a skin. (Its ends' moves turn the
    stick by up to asin(skin / length), the point's moves turn it round an
    end by up to asin(skin / (radius + skin)).)"""
    clear2 = (radius + skin) * (radius + skin)
    short2 = skin * skin * clear2 / (radius * radius + 2.0 * radius * skin)
    near = []
    for pair in pairs:
        p, a, b, side, _ = pair
        ax = xs[a]
        ay = ys[a]
        ex = xs[b] - ax
        ey = ys[b] - ay
        length2 = ex * ex + ey * ey
        qx = xs[p] - ax
        qy = ys[p] - ay
        across = (qy * ex - qx * ey) * side
        if across < 0.0 or length2 <= short2:
            near.append(pair)
            continue
        along = qx * ex + qy * ey
        if along <= 0.0:
            d2 = qx * qx + qy * qy
        elif along >= length2:
            qx -= ex
            qy -= ey
            d2 = qx * qx + qy * qy
        else:
            d2 = across * across / length2
        if d2 < clear2:
            near.append(pair)
    return near


def _capped_pushes(world: World) -> list[bool]:
    """Whether each point's pushes back across a stick are capped
    (`DEEPEST_PUSH`): a point of a closed body, unless it is of the body
    held. The hand drives its body through others at its own pace, and
    what it leaves across their sticks is pushed out at once: capped, the
    held point fell up to 3.35 cells behind the cursor in slow drags into
    the heap, against 2.62 uncapped and 2.56 with the held body's pushes
    left whole (the most of 32 drags)."""
    closed = world.closed_points()
    if world.held is None:
        return closed
    held = world.bodies()[world.held]
    return [shut and body != held for shut, body in zip(closed, world.bodies())]


def _solve_sticks(xs, ys, oxs, oys, w, pairs, radius, friction, capped, moved, budget) -> int:
    """Solve the `pairs`, in turn (`_Sweeps`): each point kept
    `radius` out from the stick on its side, a point `capped` (by point)
    pushed back across a capped point's stick by at most `DEEPEST_PUSH`
    a sweep. Each correction is added to
    what its points have `moved` (unless None); once one has moved more
    than `budget`, stops and returns the pair's index (-1 when all are
    solved)."""
    sqrt = math.sqrt
    radius2 = radius * radius
    deepest = radius if radius > DEEPEST_PUSH else DEEPEST_PUSH
    for p, a, b, side, i in pairs:
        ax = xs[a]
        ay = ys[a]
        ex = xs[b] - ax
        ey = ys[b] - ay
        length2 = ex * ex + ey * ey
        if length2 == 0.0:
            continue
        px = xs[p]
        py = ys[p]
        t = ((px - ax) * ex + (py - ay) * ey) / length2
        if t <= 0.0 or t >= 1.0:
            # Most points beyond an end are clear of it: tested here, not by a call
            # (the pile at a radius of 1.2 made 2,100 calls a pass, 4 in 5 of them clear).
            q = a if t <= 0.0 else b
            dx = px - xs[q]
            dy = py - ys[q]
            if dx * dx + dy * dy < radius2 and _solve_corner(xs, ys, oxs, oys, w, p, q, radius, friction, sqrt,
                                                             moved) > budget:
                return i
            continue
        length = sqrt(length2)
        nx = -ey / length * side
        ny = ex / length * side
        depth = radius - ((px - ax) * nx + (py - ay) * ny)
        if depth <= 0.0:
            continue
        if depth > radius + length:
            # Further past the stick's line than the stick is long: p went
            # round an end, not through. Pushed back the whole way, through
            # whatever lay between, a radius of 3 threw a pile apart.
            continue
        if depth > deepest and capped[p] and capped[a]:
            depth = deepest     # across the stick (`DEEPEST_PUSH`)
        wp = w[p]
        wa = w[a] * (1.0 - t)
        wb = w[b] * t
        denom = wp + wa * (1.0 - t) + wb * t
        if denom == 0.0:
            continue
        lam = depth / denom
        xs[p] = px + nx * wp * lam
        ys[p] = py + ny * wp * lam
        xs[a] -= nx * wa * lam
        ys[a] -= ny * wa * lam
        xs[b] -= nx * wb * lam
        ys[b] -= ny * wb * lam
        if friction:
            # The point's tangential slip over the stick this substep.
            tx = ex / length
            ty = ey / length
            slip = ((xs[p] - oxs[p]) - (1.0 - t) * (xs[a] - oxs[a]) - t * (xs[b] - oxs[b])) * tx \
                + ((ys[p] - oys[p]) - (1.0 - t) * (ys[a] - oys[a]) - t * (ys[b] - oys[b])) * ty
            limit = friction * depth
            slip = slip if -limit <= slip <= limit else limit if slip > 0.0 else -limit
            mu = slip / denom
            xs[p] -= tx * wp * mu
            ys[p] -= ty * wp * mu
            xs[a] += tx * wa * mu
            ys[a] += ty * wa * mu
            xs[b] += tx * wb * mu
            ys[b] += ty * wb * mu
            lam += mu if mu > 0.0 else -mu
        if moved is None:
            continue
        # Each point moved at most its share of the push and the grip.
        m = moved[p] + wp * lam
        moved[p] = m
        ma = moved[a] + wa * lam
        moved[a] = ma
        mb = moved[b] + wb * lam
        moved[b] = mb
        if m > budget or ma > budget or mb > budget:
            return i
    return -1


def _push_out(xs, ys, oxs, oys, w, outs, radius, sqrt) -> None:
    """Push each point inside another body out through the edge a–b, to
    `radius` beyond it, the push shared as `_solve_sticks` shares it, and
    moved, not thrown: the old positions move with it, so a point found
    deep inside (a body's width, after collisions were off) is not shot
    out at the speed of that push."""
    for p, a, b, side in outs:
        found = _beside(xs, ys, xs[p], ys[p], a, b, side, radius, sqrt)
        if found is not None:
            t, nx, ny, depth = found
            if depth > 0.0:
                _move(xs, ys, oxs, oys, w, p, a, b, 0.0 if t < 0.0 else 1.0 if t > 1.0 else t, nx, ny, depth,
                      depth)


def _solve_overlaps(xs, ys, oxs, oys, w, overlaps, unmoved, radius, sqrt) -> None:
    """Solve each point against a stick it overlapped as the substep began
    (`_sides_and_sweeps`), as `_solve_sticks` does, except that the first
    `unmoved[k]` of the depth pushed out of contact k moves the old
    positions along, so it is moved out, not thrown: an overlap this
    substep's motion did not make (bodies spawned overlapping, the radius
    raised under a heap, collisions turned on, a crush) does not become a
    speed. (Thrown out, the pile spawned at a radius of 3 flew apart: a
    kinetic energy of 1e5 in its first frame, 446% strain.) No friction:
    the overlap lasts a substep or two."""
    for k, (p, a, b, side, allowed, _) in enumerate(overlaps):
        px = xs[p]
        py = ys[p]
        found = _beside(xs, ys, px, py, a, b, side, radius, sqrt)
        if found is None:
            continue
        t, nx, ny, depth = found
        if t <= 0.0 or t >= 1.0:
            # Beyond an end: against the end, as `_solve_corner`.
            a = b = a if t <= 0.0 else b
            dx = px - xs[a]
            dy = py - ys[a]
            d2 = dx * dx + dy * dy
            if d2 >= radius * radius or d2 == 0.0:
                continue
            d = sqrt(d2)
            nx = dx / d
            ny = dy / d
            depth = radius - d
            t = 0.0
        depth -= allowed
        if depth <= 0.0:
            continue
        moved = unmoved[k]
        if moved > depth:
            moved = depth
        if _move(xs, ys, oxs, oys, w, p, a, b, t, nx, ny, depth, moved):
            unmoved[k] -= moved


def _beside(xs, ys, px, py, a, b, side, radius, sqrt) -> tuple[float, float, float, float] | None:
    """(t, nx, ny, depth) of the point (px, py) against the stick a–b: where
    along the stick it lies (0 at a, 1 at b, outside 0..1 beyond an end),
    the stick's normal on `side`, and how much less than `radius` out along
    it the point is from the stick's line. None for a stick of no length.

    `_solve_sticks` writes the same arithmetic out: it runs on every
    contact every pass, the one of these that does."""
    ax = xs[a]
    ay = ys[a]
    ex = xs[b] - ax
    ey = ys[b] - ay
    length2 = ex * ex + ey * ey
    if length2 == 0.0:
        return None
    t = ((px - ax) * ex + (py - ay) * ey) / length2
    length = sqrt(length2)
    nx = -ey / length * side
    ny = ex / length * side
    return t, nx, ny, radius - ((px - ax) * nx + (py - ay) * ny)


def _move(xs, ys, oxs, oys, w, p, a, b, t, nx, ny, depth, moved) -> bool:
    """Push point p out along (nx, ny) by `depth` from the point t of the
    way along the stick a–b (a == b for an end), shared by inverse mass as
    `_solve_sticks` shares it, the first `moved` of it with the old
    positions along (moved, not thrown). False if nothing can move."""
    wp = w[p]
    wa = w[a] * (1.0 - t)
    wb = w[b] * t
    denom = wp + wa * (1.0 - t) + wb * t
    if denom == 0.0:
        return False
    lam = depth / denom
    held = moved / denom
    for q, share in ((p, wp), (a, -wa), (b, -wb)):
        xs[q] += nx * share * lam
        ys[q] += ny * share * lam
        oxs[q] += nx * share * held
        oys[q] += ny * share * held
    return True


def _solve_corner(xs, ys, oxs, oys, w, p, q, radius, friction, sqrt, moved) -> float:
    """Point p against the end q of another body's stick: keep them `radius`
    apart. Adds what each moves to `moved` (unless None); returns the greater."""
    dx = xs[p] - xs[q]
    dy = ys[p] - ys[q]
    d2 = dx * dx + dy * dy
    if d2 >= radius * radius or d2 == 0.0:
        return 0.0
    wp = w[p]
    wq = w[q]
    total = wp + wq
    if total == 0.0:
        return 0.0
    d = sqrt(d2)
    nx = dx / d
    ny = dy / d
    depth = radius - d
    lam = depth / total
    xs[p] += nx * wp * lam
    ys[p] += ny * wp * lam
    xs[q] -= nx * wq * lam
    ys[q] -= ny * wq * lam
    if friction:
        slip = ((xs[p] - oxs[p]) - (xs[q] - oxs[q])) * -ny + ((ys[p] - oys[p]) - (ys[q] - oys[q])) * nx
        limit = friction * depth
        slip = slip if -limit <= slip <= limit else limit if slip > 0.0 else -limit
        mu = slip / total
        xs[p] += ny * wp * mu
        ys[p] -= nx * wp * mu
        xs[q] -= ny * wq * mu
        ys[q] += nx * wq * mu
        lam += mu if mu > 0.0 else -mu
    if moved is None:
        return 0.0
    mp = moved[p] + wp * lam
    moved[p] = mp
    mq = moved[q] + wq * lam
    moved[q] = mq
    return mp if mp > mq else mq


def _surface(xs, ys, oxs, oys, p, nx, ny, depth, friction, grips, k, bounce, cap, rest, began) -> None:
    """Push point p out of a static surface of normal (nx, ny) by `depth`;
    bounce its normal speed as the floor does (once, while it moves in
    faster than `rest`; slower, it stops), and
    take friction off its tangential slip, contact k's `grips`.

    The speed bounced is the point's own, the lesser of its speed now and
    to where its integration took it (`began`), as the bounds take it
    (`World._bounds`): what a pass's sticks pull it in by is pushed out,
    not thrown back. Bounced, the drape's cloth at 2 passes and
    friction 0.4 to 0.9 lay still on the ball with points thrown off it
    each frame and pulled back, a kinetic energy of 0.5 to 1.2 for ever
    (0.4 at 3 passes, 7.1 at one pass and friction 0.9).

    Friction holds to Coulomb's law over the substep, not pass by pass: all
    the slip taken off at a contact over the substep's passes is held to
    `friction` times all the depth it pushed out, and each pass takes off
    what slip is left, up to what that allows, always against the slip (so
    friction never pushes). Held pass by pass instead, each to its own
    pass's push, the slip the sticks bring back after the first pass (their
    share of a body's weight) was held only to the small pushes of the later
    ones: a square on a slope of 0.2 crept down it at friction 0.3, and
    faster the more passes. (A signed total, as Catto's impulses keep, could
    take slip off the other way once the tangent has turned, round the
    drape's ball.)
    """
    x = xs[p]
    y = ys[p]
    vn = (x - oxs[p]) * nx + (y - oys[p]) * ny
    x += nx * depth
    y += ny * depth
    if vn < -rest:
        began_x, began_y = began
        vn = max(vn, (began_x[p] - oxs[p]) * nx + (began_y[p] - oys[p]) * ny)
        if vn < -rest:
            # Next substep's normal speed is -bounce * vn: move the old position.
            # (Slower, the push alone stops it: PBD's inelastic contact.)
            out = -vn * bounce
            out = cap if out > cap else out
            now = (x - oxs[p]) * nx + (y - oys[p]) * ny
            oxs[p] -= nx * (out - now)
            oys[p] -= ny * (out - now)
    if friction:
        pushed, taken = grips
        pushed[k] += depth
        budget = friction * pushed[k] - taken[k]
        if budget > 0.0:
            slip = (x - oxs[p]) * -ny + (y - oys[p]) * nx
            slip = slip if -budget <= slip <= budget else budget if slip > 0.0 else -budget
            taken[k] += slip if slip > 0.0 else -slip
            x += ny * slip
            y -= nx * slip
    xs[p] = x
    ys[p] = y


def _solve_circles(xs, ys, oxs, oys, circles, last_x, last_y, skin2, friction, grips, bounce, cap, rest,
                   began, sqrt) -> None:
    """Push each contact's point out of its circle, with the swept test
    (`_circle_entry`) pass by pass: a point whose move since this solve
    last swept it (`last_x`, `last_y`, by contact) went through the circle,
    or into it past its centre, is put out on the side it entered from and
    slides on from there.

    The sticks of a fast open body (`_dragged_pairs`) pull a point stopped
    on the circle, or slow beside it, after the rest in one pass further
    than the circle is wide: swept only where each substep began, the
    drape's cloth thrown down onto the ball at 50 cells a frame had its
    points stopped on top of the ball dragged through it to the floor in
    the first pass (17 cells), and kicked up five times, two from under the
    ball up through it. A body at rest is swept too: at one pass, the
    drape's cloth strained by its fall dragged a point resting on top of
    the ball 8.4 cells through it to its far side in one pass (thrown down
    at 10 cells a frame, 20 frames on). Stopped dead where it entered
    instead, as friction without end, a point on top held the cloth
    hanging from it at 453% strain (one pass, friction 0.5) where it
    slides off."""
    for k, (p, cx, cy, reach, core) in enumerate(circles):
        x = xs[p]
        y = ys[p]
        lx = last_x[k]
        ly = last_y[k]
        mx = x - lx
        my = y - ly
        # Moves shorter than the skin round the circle (a point's radius)
        # are swept once they add up to more: until then they cut at most a
        # sliver off its edge, which the push below takes out the way it came.
        if mx * mx + my * my > skin2:
            u = _circle_entry(x, y, lx, ly, cx, cy, reach, core)
            if u is not None:
                # Out onto the plane touching the skin where it entered: the
                # rest of its move slides along it, less what friction holds.
                dx = lx + mx * u - cx
                dy = ly + my * u - cy
                d = sqrt(dx * dx + dy * dy)
                nx, ny = (dx / d, dy / d) if d else (0.0, -1.0)
                _surface(xs, ys, oxs, oys, p, nx, ny, (cx + dx - x) * nx + (cy + dy - y) * ny, friction, grips,
                         k, bounce, cap, rest, began)
                x = xs[p]
                y = ys[p]
            last_x[k] = x
            last_y[k] = y
        dx = x - cx
        dy = y - cy
        d2 = dx * dx + dy * dy
        if d2 < reach * reach:
            d = sqrt(d2)
            if d == 0.0:
                nx, ny = 0.0, -1.0
            else:
                nx, ny = dx / d, dy / d
            _surface(xs, ys, oxs, oys, p, nx, ny, reach - d, friction, grips, k, bounce, cap, rest, began)


def _solve_segments(xs, ys, oxs, oys, segments, radius, friction, grips, bounce, cap, rest, began,
                    sqrt) -> None:
    for k, (p, x1, y1, x2, y2, side) in enumerate(segments):
        ex = x2 - x1
        ey = y2 - y1
        px = xs[p]
        py = ys[p]
        length2 = ex * ex + ey * ey
        t = ((px - x1) * ex + (py - y1) * ey) / length2 if length2 > 0.0 else 0.0
        if 0.0 < t < 1.0:
            length = sqrt(length2)
            nx = -ey / length * side
            ny = ex / length * side
            depth = radius - ((px - x1) * nx + (py - y1) * ny)
        else:
            # Beyond an end: keep clear of the end point, whichever way.
            qx, qy = (x1, y1) if t <= 0.0 else (x2, y2)
            dx = px - qx
            dy = py - qy
            d = sqrt(dx * dx + dy * dy)
            if d >= radius or d == 0.0:
                continue
            nx, ny = dx / d, dy / d
            depth = radius - d
        if depth > 0.0:
            _surface(xs, ys, oxs, oys, p, nx, ny, depth, friction, grips, k, bounce, cap, rest, began)
