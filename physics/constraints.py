"""Constraints that keep shapes: one-sided sticks and the area of a closed loop.

Both are projections solved in the relaxation loop after the sticks
(Jakobsen 2001; Müller et al. 2007), each pass, at stiffness 1:

- a **rope** only resists stretching: it pulls its ends together when longer
  than its length and is slack otherwise; a **strut** only resists squashing.
  A rope and a strut between the same two points keep their distance in a
  range: a joint limit.
- an **area** constraint holds the signed area of a closed loop of points at
  `pressure` times the area it was built with (Müller's pressure, as in soft
  bodies): a tyre squashed flat or turned inside out is pushed back round.
"""

from __future__ import annotations

import math

STICK, ROPE, STRUT = 0, 1, 2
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
                areas: list[tuple[list[int], float]], pressure: float) -> None:
    """One pass over (loop, rest area): move every point of the loop along the
    area's gradient, by inverse mass, until the area is pressure x rest."""
    for loop, rest in areas:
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
        s = (pressure * rest - 0.5 * total) / norm
        for k in range(n):
            i = loop[k]
            wi = w[i] * s
            xs[i] += grads_x[k] * wi
            ys[i] += grads_y[k] * wi
