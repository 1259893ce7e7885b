"""The Python program: standard library only, World's step as plain loops."""

from __future__ import annotations

from string import Template
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from . import Blueprint

SUFFIX = "py"
LABEL = "Python"
RUN = "python3 {path} --print 300"


def render(bp: Blueprint) -> str:
    return _TEMPLATE.substitute(
        bp.fields(repr),
        constants="\n".join(f"{c.name.upper()} = {c.value!r}  # {c.help}" for c in bp.constants),
        points=rows(f"({x!r}, {y!r})" for x, y in bp.points),
        pinned=rows(str(i) for i in bp.pinned),
        sticks=rows(f"({a}, {b}, {rest!r})" for a, b, rest in bp.sticks),
    )


def rows(items, per_line: int = 4) -> str:
    items = list(items)
    return "".join("    " + ", ".join(items[k:k + per_line]) + ",\n" for k in range(0, len(items), per_line))


_TEMPLATE = Template('''\
#!/usr/bin/env python3
"""verlet-tui's "$scene" scene ($description), as one standalone program.

    python3 sim.py              animate it in the terminal: arrow keys kick, q quits
    python3 sim.py --print N    print N lines, line k the positions after frame k:
                                x0 y0 x1 y1 ... (repr: the shortest text that reads back exactly)

It steps exactly as verlet-tui's World does, operation for operation, so the
printed numbers equal verlet-tui's bit for bit. Standard library only.
"""

import math
import os
import sys
import time

# The constants, as tuned in verlet-tui.
$constants

WIDTH, HEIGHT = $width, $height  # the view in cells; y grows downwards
MAX_SPEED = $max_speed  # no bounce sends a point off faster (nor slower than it came), in cells a frame
RESTING_SPEED = $resting_speed  # with CLASSIC_BOUNCE 0, a contact this slow (cells a substep) does not bounce
CEILING_HEIGHTS = $ceiling_heights  # a ceiling stands this many view heights up

POINTS = [  # x, y
$points]
PINNED = [
$pinned]
STICKS = [  # point a, point b, rest length
$sticks]


class Sim:
    """Points in flat lists; velocity is never stored, it is x - old_x."""

    def __init__(self):
        self.xs = [float(x) for x, _ in POINTS]
        self.ys = [float(y) for _, y in POINTS]
        self.old_xs = list(self.xs)
        self.old_ys = list(self.ys)
        self.inv_mass = [0.0 if i in PINNED else 1.0 for i in range(len(POINTS))]
        self.sticks = list(STICKS)
        self.right = float(WIDTH - 2)
        self.floor = float(HEIGHT - 2)
        self.ceiling = -float(HEIGHT * CEILING_HEIGHTS)
        self.solver = self.solver_sticks()

    def solver_sticks(self):
        """(a, b, rest, which end moves) for every stick with a free end:
        0 both (half the correction each), 1 only b, 2 only a (all of it)."""
        w = self.inv_mass
        return [(a, b, r, 0 if w[a] and w[b] else 1 if w[b] else 2)
                for a, b, r in self.sticks if w[a] or w[b]]

    def kick(self, direction, vertical=False):
        """direction +1 is right (or down), -1 left (or up)."""
        amount = direction * KICK / SUBSTEPS
        old = self.old_ys if vertical else self.old_xs
        for i, w in enumerate(self.inv_mass):
            if w != 0.0:
                old[i] -= amount

    def step(self):
        n = SUBSTEPS
        h = TIMESTEP / n
        damping = DAMPING if n == 1 else DAMPING ** (1.0 / n)
        for _ in range(n):
            self.integrate(damping, GRAVITY * (h * h))
            if COMPLIANCE > 0.0:
                self.relax_xpbd(COMPLIANCE / (h * h))
            else:
                self.relax_pbd()
        if TEAR > 0.0:
            self.tear()

    def integrate(self, damping, gravity_step):
        xs, ys, oxs, oys = self.xs, self.ys, self.old_xs, self.old_ys
        for i, w in enumerate(self.inv_mass):
            x, y = xs[i], ys[i]
            xs[i] = x + (x - oxs[i]) * damping
            ys[i] = y + ((y - oys[i]) * damping + gravity_step * w)
            oxs[i], oys[i] = x, y
        # Where each point's own motion took it: what goes into a bound.
        self.moved_xs, self.moved_ys = xs[:], ys[:]

    def relax_pbd(self):
        xs, ys = self.xs, self.ys
        for _ in range(ITERATIONS):
            for a, b, rest, moving in self.solver:
                xa, ya, xb, yb = xs[a], ys[a], xs[b], ys[b]
                dx = xb - xa
                dy = yb - ya
                d = math.sqrt(dx * dx + dy * dy)
                if d == 0.0:
                    continue
                half = (rest - d) / d * 0.5
                off_x = dx * half
                off_y = dy * half
                if moving == 0:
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
            self.bounds()

    def relax_xpbd(self, alpha_tilde):
        """XPBD: one multiplier per stick, reset every substep."""
        xs, ys, w = self.xs, self.ys, self.inv_mass
        lambdas = [0.0] * len(self.solver)
        for _ in range(ITERATIONS):
            for k, (a, b, rest, _moving) in enumerate(self.solver):
                dx = xs[b] - xs[a]
                dy = ys[b] - ys[a]
                d = math.sqrt(dx * dx + dy * dy)
                if d == 0.0:
                    continue
                wa, wb = w[a], w[b]
                lam = lambdas[k]
                delta = (rest - d - alpha_tilde * lam) / (wa + wb + alpha_tilde)
                lambdas[k] = lam + delta
                nx = dx / d * delta
                ny = dy / d * delta
                xs[a] -= nx * wa
                ys[a] -= ny * wa
                xs[b] += nx * wb
                ys[b] += ny * wb
            self.bounds()

    def bounds(self):
        """Floor (or ceiling), then one wall: a bounce rewrites the old position.
        CLASSIC_BOUNCE 1 bounces on every pass that finds a point outside, as
        the original; 0 only a point still moving outwards faster than
        RESTING_SPEED."""
        xs, ys, oxs, oys = self.xs, self.ys, self.old_xs, self.old_ys
        every_pass = CLASSIC_BOUNCE == 1
        cap = MAX_SPEED / SUBSTEPS
        rest = RESTING_SPEED
        right, floor, ceiling = self.right, self.floor, self.ceiling
        moved_xs, moved_ys = self.moved_xs, self.moved_ys
        for i, w in enumerate(self.inv_mass):
            if w == 0.0:
                continue
            # The point's own motion goes into the bound, not the sticks' push.
            y = ys[i]
            if y > floor:
                speed = y - oys[i] if every_pass else min(y, moved_ys[i]) - oys[i]
                if every_pass or speed > rest:
                    oys[i] = floor + bounced(speed, BOUNCE, cap, every_pass)
                ys[i] = floor
            elif y < ceiling:
                speed = y - oys[i] if every_pass else max(y, moved_ys[i]) - oys[i]
                if every_pass or speed < -rest:
                    oys[i] = ceiling + bounced(speed, WALL_BOUNCE, cap, every_pass)
                ys[i] = ceiling
            x = xs[i]
            if x > right:
                speed = x - oxs[i] if every_pass else min(x, moved_xs[i]) - oxs[i]
                if every_pass or speed > rest:
                    oxs[i] = right + bounced(speed, WALL_BOUNCE, cap, every_pass)
                xs[i] = right
            elif x < 0.0:
                speed = x - oxs[i] if every_pass else max(x, moved_xs[i]) - oxs[i]
                if every_pass or speed < -rest:
                    oxs[i] = bounced(speed, WALL_BOUNCE, cap, every_pass)
                xs[i] = 0.0

    def tear(self):
        """Remove every stick stretched beyond TEAR of its rest length."""
        xs, ys = self.xs, self.ys
        strains = [abs(math.hypot(xs[b] - xs[a], ys[b] - ys[a]) - r) / r if r > 0 else 0.0
                   for a, b, r in self.sticks]
        if max(strains, default=0.0) <= TEAR:
            return
        self.sticks = [stick for stick, s in zip(self.sticks, strains) if s <= TEAR]
        self.solver = self.solver_sticks()

    def picture(self):
        """The original's drawing: '.' along every stick, 'X' at every point."""
        grid = [[" "] * WIDTH for _ in range(HEIGHT)]
        xs, ys = self.xs, self.ys
        for a, b, _rest in self.sticks:
            dx, dy = xs[b] - xs[a], ys[b] - ys[a]
            segments = int(math.sqrt(dx * dx + dy * dy))
            for i in range(1, segments):
                x = round(xs[a] + dx * i / segments)
                y = round(ys[a] + dy * i / segments)
                if 0 <= x < WIDTH and 0 <= y < HEIGHT:
                    grid[y][x] = "\\x1b[90m.\\x1b[0m"
        for x, y in zip(xs, ys):
            grid[int(min(max(y, 0), HEIGHT - 1))][int(min(max(x, 0), WIDTH - 1))] = "X"
        return "\\n".join("".join(row) for row in grid)


def bounced(speed, bounce, cap, hard):
    """speed * bounce, gaining no speed beyond cap (no slower than it came,
    unless hard: CLASSIC_BOUNCE 1, whose pushes would gain every pass)."""
    out = speed * bounce
    if -cap <= out <= cap:
        return out
    if not hard and cap < abs(speed):
        cap = abs(speed)
    return cap if out > cap else -cap if out < -cap else out


def print_frames(frames):
    sim = Sim()
    for _ in range(frames):
        sim.step()
        print(" ".join(repr(v) for xy in zip(sim.xs, sim.ys) for v in xy))


KEYS = {"\\x1b[C": (1, False), "\\x1b[D": (-1, False), "\\x1b[A": (-1, True)}


def animate():
    """About 30 frames a second, as the original; arrow keys kick, q quits."""
    import select
    import termios
    import tty

    sim = Sim()
    stdin = sys.stdin.fileno()
    saved = termios.tcgetattr(stdin) if sys.stdin.isatty() else None
    if saved:
        tty.setcbreak(stdin)
    sys.stdout.write("\\x1b[2J\\x1b[?25l")
    try:
        while True:
            keys = ""
            while saved and select.select([stdin], [], [], 0)[0]:
                keys += os.read(stdin, 64).decode(errors="replace")
            if "q" in keys:
                return
            for key, (direction, vertical) in KEYS.items():
                for _ in range(keys.count(key)):
                    sim.kick(direction, vertical)
            sim.step()
            sys.stdout.write("\\x1b[H" + sim.picture() + "\\n$scene: arrow keys kick, q quits\\n")
            sys.stdout.flush()
            time.sleep(0.033)
    except KeyboardInterrupt:
        pass
    finally:
        sys.stdout.write("\\x1b[?25h\\n")
        if saved:
            termios.tcsetattr(stdin, termios.TCSADRAIN, saved)


def main(argv):
    if len(argv) == 2 and argv[0] == "--print" and argv[1].isdigit():
        print_frames(int(argv[1]))
    elif not argv:
        animate()
    else:
        print("usage: python3 sim.py [--print N]", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main(sys.argv[1:])
''')
