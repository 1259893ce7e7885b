"""Constraints that keep shapes: one-sided sticks, the area of a closed loop,
and the shape of a closed body.

All are projections (Jakobsen 2001; Müller et al. 2007): the one-sided
sticks and the air in the relaxation loop, each pass, the shape once a
substep, before the passes:

- a **rope** only resists stretching: it pulls its ends together when longer
  than its length and is slack otherwise; a **strut** only resists squashing.
  A rope and a strut between the same two points keep their distance in a
  range: a joint limit.
- an **area** constraint is the air in a closed loop of points: it holds the
  loop's signed area at the area it was built with, as an XPBD constraint
  whose compliance falls as `pressure` rises (the air of an ideal gas is
  stiffer the higher its pressure): a soft tyre squashes more on landing, a
  hard one less, and either, squashed flat or turned inside out, is pushed
  back round.
- a **shape** is a closed body's points as it was built: each substep the
  body is pulled part of the way to that shape, moved and turned to fit
  where the body lies now (shape matching, Müller et al. 2005), so a corner
  folded over its neighbour, which the sticks alone hold as happily as
  unfolded, is pulled back out. A body lying mirrored as a whole is kept in
  its mirror image: its sticks do not let a pull turn it back through
  itself, and a square lying mirrored, pulled to its own shape each substep
  and put back by its sticks each pass, spun round and round for good (a
  tyre turned inside out is turned back by its air).

The air aims at the area the loop was built with, never at more or less:
the rim's sticks allow no more (a regular loop at its sticks' lengths already
encloses the most it can) and the spokes no less, so an unreachable aim set
the air and the sticks fighting on every pass, pumping energy in (measured:
at an aim of 0.5 or 1.5 times the area, the wheel never came to rest).
"""

from __future__ import annotations

import math
from operator import mul

STICK, ROPE, STRUT = 0, 1, 2
# The air's compliance at pressure 1, per unit of the area gradient's squared
# norm (time² units; over the pressure at other pressures). Chosen by
# measurement on the wheel: at pressure 1 it springs back from 200 hard kicks
# as the hard constraint did, and its landing squash runs from 9% without air
# to 6.5% at pressure 2 (compliance the scene's 0.0005).
AIR_COMPLIANCE = 0.0004
# The share of its area a loop's air gives up at most: beyond it the air is
# hard, as a floor is. A soft air in a tyre kicked into a tangle fought the
# sticks there for good (200 kicks right, then 600 frames: the wheel spun
# round its hub, kinetic energy held at 3e3-4e3 at pressure 0.2 to 0.3);
# hard beyond this loss, it pushes the tangle out as the hard air did. The
# hard air puts the loop back to this loss, not to its whole area: put back
# to the whole area once past it, a loop was thrown a tenth of its area on,
# which the sticks took back, and again, a frame each way, for good (at
# pressure 1e-38, one substep, 7 passes: kinetic energy 0.103 for ever, the
# area 0.898 and 0.903 of its own by turns).
HARD_LOSS = 0.1
KINDS = {"stick": STICK, "rope": ROPE, "strut": STRUT}


def signed_area(xs: list[float], ys: list[float], loop: list[int]) -> float:
    """The shoelace area of the loop, positive when it runs clockwise on screen
    (y down)."""
    total = 0.0
    previous = loop[-1]
    for i in loop:
        total += xs[previous] * ys[i] - xs[i] * ys[previous]
        previous = i
    return 0.5 * total


def solve_one_sided(xs: list[float], ys: list[float], w: list[float],
                    sticks: list[tuple[int, int, float, int]]) -> None:
    """One pass over (a, b, length, ROPE or STRUT), by inverse mass."""
    sqrt = math.sqrt
    for a, b, length, kind in sticks:
        dx = xs[b] - xs[a]
        dy = ys[b] - ys[a]
        d = sqrt(dx * dx + dy * dy)
        if (d <= length) if kind == ROPE else (d >= length):
            continue
        wa = w[a]
        wb = w[b]
        if d == 0.0 or wa + wb == 0.0:
            continue
        k = (d - length) / (d * (wa + wb))
        xs[a] += dx * k * wa
        ys[a] += dy * k * wa
        xs[b] -= dx * k * wb
        ys[b] -= dy * k * wb


def solve_areas(xs: list[float], ys: list[float], w: list[float],
                areas: list[tuple[list[int], float]], lambdas: list[float], stiffness: float) -> None:
    """One XPBD pass over (loop, rest area): the air, a compliant constraint
    holding each loop at its rest area, moves the loop's points along the
    area's gradient by inverse mass. `lambdas`: one multiplier an area, 0 at
    the substep's start; `stiffness`: `pressure * h² / AIR_COMPLIANCE`.

    The time-scaled compliance is the gradient's squared norm over
    `stiffness`, so the air yields to the sticks alike at any size of loop,
    by the share of its error it puts right. (XPBD's step times `stiffness`,
    which stays finite at any pressure however small.) A loop that would
    still have lost more than `HARD_LOSS` of its area is put back to that
    loss at once, a hard projection as at a floor."""
    for m, (loop, rest) in enumerate(areas):
        n = len(loop)
        grads_x = [0.0] * n
        grads_y = [0.0] * n
        total = 0.0
        norm = 0.0
        for k in range(n):
            i = loop[k]
            before = loop[k - 1]
            after = loop[k + 1 - n]
            gx = 0.5 * (ys[after] - ys[before])
            gy = 0.5 * (xs[before] - xs[after])
            grads_x[k] = gx
            grads_y[k] = gy
            total += xs[before] * ys[i] - xs[i] * ys[before]
            norm += w[i] * (gx * gx + gy * gy)
        if norm == 0.0:
            continue
        area = 0.5 * total
        lam = lambdas[m]
        s = (stiffness * (rest - area) - norm * lam) / (stiffness * norm + norm)
        lambdas[m] = lam + s
        least = (1.0 - HARD_LOSS) * rest
        if area + s * norm < least:
            s = (least - area) / norm
        for k in range(n):
            i = loop[k]
            wi = w[i] * s
            xs[i] += grads_x[k] * wi
            ys[i] += grads_y[k] * wi


def solve_shapes(xs: list[float], ys: list[float], w: list[float],
                 shapes: list[tuple[list[int], list[float], list[float]]], share: float) -> None:
    """Move each body's free points `share` of the way to its shape:
    (points, their x and y at rest about the rest centroid), fitted to the
    points where they lie by their centroid and the turn that best matches
    them, or the mirror if that matches better. (In 2D the best turn of the
    shape's covariance A is one angle, atan2(A10 - A01, A00 + A11), and the
    best mirror another, atan2(A01 + A10, A00 - A11): the mirror fits better
    exactly when A's determinant is negative. The rest offsets sum to 0, so
    A needs no centroid taken off the points: sums of products, in C.)"""
    for points, rest_xs, rest_ys in shapes:
        pxs = [xs[i] for i in points]
        pys = [ys[i] for i in points]
        n = len(points)
        cx = sum(pxs) / n
        cy = sum(pys) / n
        a00 = sum(map(mul, pxs, rest_xs))
        a01 = sum(map(mul, pxs, rest_ys))
        a10 = sum(map(mul, pys, rest_xs))
        a11 = sum(map(mul, pys, rest_ys))
        turn = math.hypot(a00 + a11, a10 - a01)
        mirror = math.hypot(a00 - a11, a01 + a10)
        if mirror > turn:
            r00 = (a00 - a11) / mirror
            r10 = (a01 + a10) / mirror
            r01, r11 = r10, -r00
        elif turn > 0.0:
            r00 = (a00 + a11) / turn
            r10 = (a10 - a01) / turn
            r01, r11 = -r10, r00
        else:
            # No turn fits better than another (all points at the
            # centroid): the way it was built.
            r00, r01, r10, r11 = 1.0, 0.0, 0.0, 1.0
        for i, x, y, qx, qy in zip(points, pxs, pys, rest_xs, rest_ys):
            if w[i]:
                xs[i] = x + share * (cx + r00 * qx + r01 * qy - x)
                ys[i] = y + share * (cy + r10 * qx + r11 * qy - y)
