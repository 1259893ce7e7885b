"""The JavaScript program, for node: no packages, World's step as plain loops."""

from __future__ import annotations

from string import Template
from typing import TYPE_CHECKING

from .python import rows

if TYPE_CHECKING:
    from . import Blueprint

SUFFIX = "js"
LABEL = "JavaScript"
RUN = "node {path} --print 300"


def render(bp: Blueprint) -> str:
    # repr() is also JavaScript's text for the same double (0.99, 1e-05, 10.0).
    return _TEMPLATE.substitute(
        bp.fields(repr),
        constants="\n".join(f"const {c.name.upper()} = {c.value!r}; // {c.help}" for c in bp.constants),
        points=rows(f"[{x!r}, {y!r}]" for x, y in bp.points),
        pinned=rows(str(i) for i in bp.pinned),
        sticks=rows(f"[{a}, {b}, {rest!r}]" for a, b, rest in bp.sticks),
        hypot=HYPOT,
    )


# CPython's math.hypot for two values (vector_norm in Modules/mathmodule.c,
# 3.10 to 3.11), operation for operation. The tear rule compares strains made
# with it, and Math.hypot rounds differently.
HYPOT = '''\
function frexpExponent(x) { // e with x = m * 2**e and 0.5 <= m < 1 (x > 0, finite)
  let e = 0;
  for (; x >= 1.0; x *= 0.5) e++;
  for (; x < 0.5; x *= 2.0) e--;
  return e;
}

function powerOfTwo(k) { // exactly 2**k
  let p = 1.0;
  for (; k > 0; k--) p *= 2.0;
  for (; k < 0; k++) p *= 0.5;
  return p;
}

function pythonHypot(a, b) {
  const T27 = 134217729.0; // 2**27 + 1, Veltkamp-Dekker splitting
  a = Math.abs(a);
  b = Math.abs(b);
  let max = 0.0;
  if (a > max) max = a;
  if (b > max) max = b;
  if (max === Infinity) return max;
  if (Number.isNaN(a) || Number.isNaN(b)) return NaN;
  if (max === 0.0) return max;
  const maxE = frexpExponent(max);
  let csum = 1.0, frac1 = 0.0, frac2 = 0.0, frac3 = 0.0, x, t, hi, lo, oldcsum;
  if (maxE < -1023) { // 2**-maxE would overflow: divide by max instead
    for (const v of [a, b]) {
      x = v / max;
      x = x * x;
      oldcsum = csum; csum += x; frac1 += (oldcsum - csum) + x;
    }
    return max * Math.sqrt(csum - 1.0 + frac1);
  }
  const scale = powerOfTwo(-maxE);
  for (const v of [a, b]) {
    x = v * scale;
    t = x * T27; hi = t - (t - x); lo = x - hi;
    x = hi * hi;
    oldcsum = csum; csum += x; frac1 += (oldcsum - csum) + x;
    x = 2.0 * hi * lo;
    oldcsum = csum; csum += x; frac2 += (oldcsum - csum) + x;
    frac3 += lo * lo;
  }
  const h = Math.sqrt(csum - 1.0 + (frac1 + frac2 + frac3));
  x = h;
  t = x * T27; hi = t - (t - x); lo = x - hi;
  x = -hi * hi;
  oldcsum = csum; csum += x; frac1 += (oldcsum - csum) + x;
  x = -2.0 * hi * lo;
  oldcsum = csum; csum += x; frac2 += (oldcsum - csum) + x;
  x = -lo * lo;
  oldcsum = csum; csum += x; frac3 += (oldcsum - csum) + x;
  x = csum - 1.0 + (frac1 + frac2 + frac3);
  return (h + x / (2.0 * h)) / scale;
}
'''

_TEMPLATE = Template('''\
#!/usr/bin/env node
// verlet-tui's "$scene" scene ($description), as one standalone program.
//
//   node sim.js              animate it in the terminal: arrow keys kick, q quits
//   node sim.js --print N    print N lines, line k the positions after frame k:
//                            x0 y0 x1 y1 ... (String(x): the shortest text that reads back exactly)
//
// It steps exactly as verlet-tui's World does, operation for operation, so the
// printed numbers equal verlet-tui's bit for bit. No packages.
"use strict";

// The constants, as tuned in verlet-tui.
$constants

// DAMPING ** (1 / SUBSTEPS) as verlet-tui computes it (with C's pow): Math.pow
// can round it differently, so the exact value is written out for these
// constants. Change DAMPING or SUBSTEPS and Math.pow takes over.
const SUBSTEP_DAMPING = SUBSTEPS === 1 ? DAMPING
  : DAMPING === $damping && SUBSTEPS === $substeps ? $substep_damping
  : Math.pow(DAMPING, 1 / SUBSTEPS);

const WIDTH = $width, HEIGHT = $height; // the view in cells; y grows downwards
const MAX_SPEED = $max_speed; // no bounce sends a point off faster (nor slower than it came), in cells a frame
const RESTING_SPEED = $resting_speed; // with CLASSIC_BOUNCE 0, a contact this slow (cells a substep) does not bounce
const CEILING_HEIGHTS = $ceiling_heights; // a ceiling stands this many view heights up

const POINTS = [ // x, y
$points];
const PINNED = [
$pinned];
const STICKS = [ // point a, point b, rest length
$sticks];

$hypot
// speed * bounce, gaining no speed beyond cap (no slower than it came,
// unless hard: CLASSIC_BOUNCE 1, whose pushes would gain every pass).
function bounced(speed, bounce, cap, hard) {
  const out = speed * bounce;
  if (-cap <= out && out <= cap) return out;
  if (!hard && cap < Math.abs(speed)) cap = Math.abs(speed);
  return out > cap ? cap : out < -cap ? -cap : out;
}

// Points in flat arrays; velocity is never stored, it is x - oldX.
class Sim {
  constructor() {
    this.xs = POINTS.map((p) => p[0]);
    this.ys = POINTS.map((p) => p[1]);
    this.oldXs = this.xs.slice();
    this.oldYs = this.ys.slice();
    this.invMass = POINTS.map((_, i) => (PINNED.includes(i) ? 0.0 : 1.0));
    this.sticks = STICKS.slice();
    this.right = WIDTH - 2;
    this.floor = HEIGHT - 2;
    this.ceiling = -(HEIGHT * CEILING_HEIGHTS);
    this.solver = this.solverSticks();
  }

  // [a, b, rest, which end moves] for every stick with a free end:
  // 0 both (half the correction each), 1 only b, 2 only a (all of it).
  solverSticks() {
    const w = this.invMass;
    return this.sticks
      .filter(([a, b]) => w[a] !== 0.0 || w[b] !== 0.0)
      .map(([a, b, r]) => [a, b, r, w[a] !== 0.0 && w[b] !== 0.0 ? 0 : w[b] !== 0.0 ? 1 : 2]);
  }

  // direction +1 is right (or down), -1 left (or up).
  kick(direction, vertical) {
    const amount = direction * KICK / SUBSTEPS;
    const old = vertical ? this.oldYs : this.oldXs;
    this.invMass.forEach((w, i) => {
      if (w !== 0.0) old[i] -= amount;
    });
  }

  step() {
    const h = TIMESTEP / SUBSTEPS;
    for (let sub = 0; sub < SUBSTEPS; sub++) {
      this.integrate(SUBSTEP_DAMPING, GRAVITY * (h * h));
      if (COMPLIANCE > 0.0) this.relaxXpbd(COMPLIANCE / (h * h));
      else this.relaxPbd();
    }
    if (TEAR > 0.0) this.tear();
  }

  integrate(damping, gravityStep) {
    const { xs, ys, oldXs, oldYs, invMass } = this;
    for (let i = 0; i < xs.length; i++) {
      const x = xs[i], y = ys[i];
      xs[i] = x + (x - oldXs[i]) * damping;
      ys[i] = y + ((y - oldYs[i]) * damping + gravityStep * invMass[i]);
      oldXs[i] = x;
      oldYs[i] = y;
    }
    // Where each point's own motion took it: what goes into a bound.
    this.movedXs = xs.slice();
    this.movedYs = ys.slice();
  }

  relaxPbd() {
    const { xs, ys } = this;
    for (let it = 0; it < ITERATIONS; it++) {
      for (const [a, b, rest, moving] of this.solver) {
        const xa = xs[a], ya = ys[a], xb = xs[b], yb = ys[b];
        const dx = xb - xa;
        const dy = yb - ya;
        const d = Math.sqrt(dx * dx + dy * dy);
        if (d === 0.0) continue;
        const half = (rest - d) / d * 0.5;
        const offX = dx * half;
        const offY = dy * half;
        if (moving === 0) {
          xs[a] = xa - offX;
          ys[a] = ya - offY;
          xs[b] = xb + offX;
          ys[b] = yb + offY;
        } else if (moving === 1) {
          xs[b] = xb + offX + offX;
          ys[b] = yb + offY + offY;
        } else {
          xs[a] = xa - offX - offX;
          ys[a] = ya - offY - offY;
        }
      }
      this.bounds();
    }
  }

  // XPBD: one multiplier per stick, reset every substep.
  relaxXpbd(alphaTilde) {
    const { xs, ys, invMass: w } = this;
    const lambdas = this.solver.map(() => 0.0);
    for (let it = 0; it < ITERATIONS; it++) {
      this.solver.forEach(([a, b, rest], k) => {
        const dx = xs[b] - xs[a];
        const dy = ys[b] - ys[a];
        const d = Math.sqrt(dx * dx + dy * dy);
        if (d === 0.0) return;
        const wa = w[a], wb = w[b];
        const lam = lambdas[k];
        const delta = (rest - d - alphaTilde * lam) / (wa + wb + alphaTilde);
        lambdas[k] = lam + delta;
        const nx = dx / d * delta;
        const ny = dy / d * delta;
        xs[a] -= nx * wa;
        ys[a] -= ny * wa;
        xs[b] += nx * wb;
        ys[b] += ny * wb;
      });
      this.bounds();
    }
  }

  // Floor (or ceiling), then one wall: a bounce rewrites the old position.
  // CLASSIC_BOUNCE 1 bounces on every pass that finds a point outside, as the
  // original; 0 only a point still moving outwards faster than RESTING_SPEED.
  bounds() {
    const { xs, ys, oldXs, oldYs, right, floor, ceiling } = this;
    const everyPass = CLASSIC_BOUNCE === 1;
    const cap = MAX_SPEED / SUBSTEPS;
    const rest = RESTING_SPEED;
    const { movedXs, movedYs } = this;
    this.invMass.forEach((w, i) => {
      if (w === 0.0) return;
      // The point's own motion goes into the bound, not the sticks' push.
      const y = ys[i];
      if (y > floor) {
        const speed = everyPass ? y - oldYs[i] : Math.min(y, movedYs[i]) - oldYs[i];
        if (everyPass || speed > rest) oldYs[i] = floor + bounced(speed, BOUNCE, cap, everyPass);
        ys[i] = floor;
      } else if (y < ceiling) {
        const speed = everyPass ? y - oldYs[i] : Math.max(y, movedYs[i]) - oldYs[i];
        if (everyPass || speed < -rest) oldYs[i] = ceiling + bounced(speed, WALL_BOUNCE, cap, everyPass);
        ys[i] = ceiling;
      }
      const x = xs[i];
      if (x > right) {
        const speed = everyPass ? x - oldXs[i] : Math.min(x, movedXs[i]) - oldXs[i];
        if (everyPass || speed > rest) oldXs[i] = right + bounced(speed, WALL_BOUNCE, cap, everyPass);
        xs[i] = right;
      } else if (x < 0.0) {
        const speed = everyPass ? x - oldXs[i] : Math.max(x, movedXs[i]) - oldXs[i];
        if (everyPass || speed < -rest) oldXs[i] = bounced(speed, WALL_BOUNCE, cap, everyPass);
        xs[i] = 0.0;
      }
    });
  }

  // Remove every stick stretched beyond TEAR of its rest length.
  tear() {
    const { xs, ys } = this;
    const strains = this.sticks.map(([a, b, r]) =>
      r > 0 ? Math.abs(pythonHypot(xs[b] - xs[a], ys[b] - ys[a]) - r) / r : 0.0);
    if (strains.every((s) => s <= TEAR)) return;
    this.sticks = this.sticks.filter((_, k) => strains[k] <= TEAR);
    this.solver = this.solverSticks();
  }

  // The original's drawing: "." along every stick, "X" at every point.
  picture() {
    const grid = Array.from({ length: HEIGHT }, () => new Array(WIDTH).fill(" "));
    const { xs, ys } = this;
    for (const [a, b] of this.sticks) {
      const dx = xs[b] - xs[a], dy = ys[b] - ys[a];
      const segments = Math.trunc(Math.sqrt(dx * dx + dy * dy));
      for (let i = 1; i < segments; i++) {
        const x = roundHalfEven(xs[a] + dx * i / segments);
        const y = roundHalfEven(ys[a] + dy * i / segments);
        if (x >= 0 && x < WIDTH && y >= 0 && y < HEIGHT) grid[y][x] = "\\x1b[90m.\\x1b[0m";
      }
    }
    xs.forEach((x, i) => {
      const cx = Math.trunc(Math.min(Math.max(x, 0), WIDTH - 1));
      const cy = Math.trunc(Math.min(Math.max(ys[i], 0), HEIGHT - 1));
      grid[cy][cx] = "X";
    });
    return grid.map((row) => row.join("")).join("\\n");
  }
}

function roundHalfEven(v) { // as C#'s Math.Round and Python's round
  const r = Math.round(v);
  return r - v === 0.5 && r % 2 !== 0 ? r - 1 : r;
}

function shortest(v) { // String(-0) is "0"; keep the sign so it reads back exactly
  return Object.is(v, -0) ? "-0" : String(v);
}

function printFrames(frames) {
  const sim = new Sim();
  const lines = [];
  for (let frame = 0; frame < frames; frame++) {
    sim.step();
    lines.push(sim.xs.map((x, i) => shortest(x) + " " + shortest(sim.ys[i])).join(" "));
  }
  process.stdout.write(lines.length ? lines.join("\\n") + "\\n" : "");
}

const KEYS = { "\\x1b[C": [1, false], "\\x1b[D": [-1, false], "\\x1b[A": [-1, true] };

// About 30 frames a second, as the original; arrow keys kick, q quits.
function animate() {
  const sim = new Sim();
  let keys = "";
  const stop = () => {
    process.stdout.write("\\x1b[?25h\\n");
    process.exit(0);
  };
  if (process.stdin.isTTY) process.stdin.setRawMode(true);
  process.stdin.setEncoding("utf8");
  process.stdin.on("data", (text) => { keys += text; });
  process.on("SIGINT", stop);
  process.stdout.write("\\x1b[2J\\x1b[?25l");
  setInterval(() => {
    if (keys.includes("q") || keys.includes("\\x03")) stop();
    for (const [key, [direction, vertical]] of Object.entries(KEYS)) {
      for (let at = keys.indexOf(key); at >= 0; at = keys.indexOf(key, at + 1)) sim.kick(direction, vertical);
    }
    keys = "";
    sim.step();
    process.stdout.write("\\x1b[H" + sim.picture() + "\\n$scene: arrow keys kick, q quits\\n");
  }, 33);
}

function main(args) {
  if (args.length === 2 && args[0] === "--print" && /^[0-9]+$$/.test(args[1])) printFrames(Number(args[1]));
  else if (args.length === 0) animate();
  else {
    process.stderr.write("usage: node sim.js [--print N]\\n");
    process.exit(2);
  }
}

if (require.main === module) main(process.argv.slice(2));
module.exports = { Sim, shortest };
''')
