"""Ready-made worlds. `SCENES[name](params=None, width=40, height=20) -> World`.

A scene may recommend a few parameters (`Scene.overrides`: the cloth tears,
the wheel is soft); they are applied on top of the defaults when no params are
given, and an app switching scenes applies them on top of the user's tuning.
Only the square keeps the original's floor bounce of 1.25, which pops a body
higher at every landing: elsewhere a torn-off piece would gain energy for
ever, so every other scene bounces at most 1.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from .params import Params
from .world import World


@dataclass(frozen=True)
class Scene:
    name: str
    description: str
    layout: Callable[[World], None]
    overrides: dict[str, float | int] = field(default_factory=dict)

    def params(self, base: Params | None = None) -> Params:
        """`base` (or the defaults) with this scene's recommendations applied."""
        return (base or Params()).replace(**self.overrides)

    def __call__(self, params: Params | None = None, width: int = 40, height: int = 20) -> World:
        world = World(width, height, params if params is not None else self.params())
        self.layout(world)
        return world


def layout_square(world: World) -> None:
    """The original: four corners, the shell, then the two diagonal braces."""
    add_box(world, ((10, 5), (20, 5), (20, 15), (10, 15)))


def add_box(world: World, corners) -> list[int]:
    """Four corners in order round the box, its shell and its two braces."""
    points = [world.add_point(x, y) for x, y in corners]
    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)):
        world.add_stick(points[a], points[b])
    return points


def add_square(world: World, x: float, y: float, side: float, angle: float = 0.0) -> list[int]:
    """A braced square with its first corner at (x, y), turned by `angle`."""
    c, s = math.cos(angle), math.sin(angle)
    return add_box(world, [(x + dx * c - dy * s, y + dx * s + dy * c)
                           for dx, dy in ((0, 0), (side, 0), (side, side), (0, side))])


def layout_rope(world: World) -> None:
    """A chain pinned at its left end, held out level so it swings down."""
    link = 1.25
    links = max(2, int((world.floor - 3) / link))
    x0 = world.width * 0.3
    previous = world.add_point(x0, 1, pinned=True)
    for k in range(1, links + 1):
        current = world.add_point(min(x0 + k * link, world.right), 1)
        world.add_stick(previous, current)
        previous = current


def add_cloth(world: World, cols: int, rows: int, spacing: float, left: float, top: float,
              pin_every: int = 2) -> None:
    """A cols×rows grid of points and sticks, every `pin_every`-th top point
    pinned (and the last); none when `pin_every` is 0."""
    first = world.point_count
    for r in range(rows):
        for c in range(cols):
            pinned = pin_every > 0 and r == 0 and (c % pin_every == 0 or c == cols - 1)
            world.add_point(left + c * spacing, top + r * spacing, pinned=pinned)
    for r in range(rows):
        for c in range(cols):
            i = first + r * cols + c
            if c + 1 < cols:
                world.add_stick(i, i + 1)
            if r + 1 < rows:
                world.add_stick(i, i + cols)


def layout_cloth(world: World) -> None:
    spacing = 2.0
    cols = max(2, int((world.right - 8) / spacing) + 1)
    rows = max(2, int((world.floor - 6) / spacing) + 1)
    left = (world.right - (cols - 1) * spacing) / 2
    add_cloth(world, cols, rows, spacing, left, 1.0)


def layout_bridge(world: World) -> None:
    """A Warren truss between two pinned anchors, carrying a hanging crate."""
    span = world.right - 4
    panels = 10
    deck_y = world.floor * 0.45
    panel = span / panels
    deck = [world.add_point(2 + k * panel, deck_y, pinned=k in (0, panels)) for k in range(panels + 1)]
    chord = [world.add_point(2 + (k + 0.5) * panel, deck_y - panel * 0.8) for k in range(panels)]
    for k in range(panels):
        world.add_stick(deck[k], deck[k + 1])
        world.add_stick(deck[k], chord[k])
        world.add_stick(chord[k], deck[k + 1])
        if k + 1 < panels:
            world.add_stick(chord[k], chord[k + 1])
    middle = deck[panels // 2]
    cx, cy = world.xs[middle], deck_y + 4
    crate = [world.add_point(cx + dx, cy + dy) for dx, dy in ((-2, 0), (2, 0), (2, 3), (-2, 3))]
    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)):
        world.add_stick(crate[a], crate[b])
    world.add_stick(middle, crate[0])
    world.add_stick(middle, crate[1])


def layout_wheel(world: World) -> None:
    """A soft tyre: a rim of points braced to a hub by spokes, dropped to bounce.

    Twice as wide as tall in cells, so that it looks round: a cell is about
    twice as tall as it is wide.
    """
    spokes = 16
    ry = min(world.floor / 4, world.right / 8)
    cx, cy = world.right * 0.35, ry + 1
    hub = world.add_point(cx, cy)
    rim = [
        world.add_point(cx + 2 * ry * math.cos(2 * math.pi * k / spokes),
                        cy + ry * math.sin(2 * math.pi * k / spokes))
        for k in range(spokes)
    ]
    for k in range(spokes):
        world.add_stick(rim[k], rim[(k + 1) % spokes])
        world.add_stick(hub, rim[k])
        world.add_stick(rim[k], rim[(k + 2) % spokes])
    # The air inside: kicked flat or inside out, the tyre is pushed back round.
    world.add_area(rim)


# The ragdoll's joints, in the order of its points, where they stand in a
# figure 12 cells tall whose head is at (0, 0).
RAGDOLL_JOINTS = {
    "head": (0.0, 0.0), "neck": (0.0, 2.0), "hip": (0.0, 7.0),
    "left_hand": (-5.0, 5.0), "left_elbow": (-2.5, 3.5),
    "right_hand": (5.0, 5.0), "right_elbow": (2.5, 3.5),
    "left_knee": (-1.5, 9.5), "left_foot": (-2.0, 12.0),
    "right_knee": (1.5, 9.5), "right_foot": (2.0, 12.0),
}
RAGDOLL_BONES = (
    ("head", "neck"), ("neck", "hip"),
    ("neck", "left_elbow"), ("left_elbow", "left_hand"),
    ("neck", "right_elbow"), ("right_elbow", "right_hand"),
    ("hip", "left_knee"), ("left_knee", "left_foot"),
    ("hip", "right_knee"), ("right_knee", "right_foot"),
)
# The smallest angle, in degrees, each joint opens to: (one end, the joint,
# the other end, degrees), held by a strut between the ends. Each keeps a
# limb on its own side of the bone it turns against. The shoulders' is
# narrow: a figure lying on its side presses its lower arm in line with its
# body, where a strut cannot push the arm round, only squash the bones (at
# 20 degrees, necks squashed 14%); an arm may swing over the head.
RAGDOLL_LIMITS = (
    ("left_hand", "left_elbow", "neck", 50.0), ("right_hand", "right_elbow", "neck", 50.0),
    ("left_elbow", "neck", "hip", 10.0), ("right_elbow", "neck", "hip", 10.0),
    ("left_foot", "left_knee", "hip", 90.0), ("right_foot", "right_knee", "hip", 90.0),
    ("left_knee", "hip", "neck", 95.0), ("right_knee", "hip", "neck", 95.0),
    ("head", "neck", "hip", 130.0),
    ("left_knee", "hip", "right_knee", 30.0),
)
# The widest the legs open, in degrees (a rope between the knees): wider,
# they sat the figure upright on the splits, propped there by its hips.
RAGDOLL_STRIDE = 90.0
# How far the figure leans as it is dropped, in radians, so that it falls over.
RAGDOLL_LEAN = 0.1


def layout_ragdoll(world: World) -> None:
    """A stick figure dropped leaning, whose joints bend within limits:
    struts (they only resist squashing) keep each joint from folding
    further than its limit, and a rope keeps the legs from the splits."""
    c, s = math.cos(RAGDOLL_LEAN), math.sin(RAGDOLL_LEAN)
    hip_x, hip_y = RAGDOLL_JOINTS["hip"]
    turned = {name: (hip_x + (x - hip_x) * c - (y - hip_y) * s, hip_y + (x - hip_x) * s + (y - hip_y) * c)
              for name, (x, y) in RAGDOLL_JOINTS.items()}
    top = min(y for _, y in turned.values())
    x0, y0 = world.right * 0.5, 2.0 - top
    index = {name: world.add_point(x0 + x, y0 + y) for name, (x, y) in turned.items()}
    for a, b in RAGDOLL_BONES:
        world.add_stick(index[a], index[b])

    def across(a: str, joint: str, b: str, degrees: float) -> float:
        """The distance between a and b with the joint opened to `degrees`."""
        da, db = (math.dist(RAGDOLL_JOINTS[joint], RAGDOLL_JOINTS[end]) for end in (a, b))
        return math.sqrt(da * da + db * db - 2 * da * db * math.cos(math.radians(degrees)))

    for a, joint, b, degrees in RAGDOLL_LIMITS:
        world.add_stick(index[a], index[b], "strut", across(a, joint, b, degrees))
    world.add_stick(index["left_knee"], index["right_knee"], "rope",
                    across("left_knee", "hip", "right_knee", RAGDOLL_STRIDE))


def layout_stack(world: World) -> None:
    """Three squares dropped one above the other, a little off line, to settle
    into a stack that stands."""
    side = min(5.0, world.floor / 4)
    x = world.right * 0.4
    for k in range(3):
        add_square(world, x + (0.6 if k % 2 else -0.3), world.floor - (k + 1) * (side + 1.5), side)


def layout_drape(world: World) -> None:
    """A cloth, free, falling flat onto a ball."""
    r = min(4.0, world.floor / 4)
    cx, cy = world.right / 2, world.floor - r - 1
    world.add_circle(cx, cy, r)
    spacing = 1.5
    cols = max(2, int(min(world.right - 4, 7 * r) / spacing) + 1)
    add_cloth(world, cols, 4, spacing, cx - (cols - 1) * spacing / 2, 1.0, pin_every=0)


def layout_ramp(world: World) -> None:
    """A square resting on a ramp of slope 0.2: friction decides whether it
    slides."""
    x1, y1 = 1.0, world.floor * 0.4
    x2 = world.right - 1
    world.add_segment(x1, y1, x2, y1 + RAMP_SLOPE * (x2 - x1))
    angle = math.atan(RAMP_SLOPE)
    side = min(4.0, world.floor / 5)
    reach = side + world.params.radius
    foot_x = x1 + 7
    foot_y = y1 + RAMP_SLOPE * (foot_x - x1)
    add_square(world, foot_x + math.sin(angle) * reach, foot_y - math.cos(angle) * reach, side, angle)


RAMP_SLOPE = 0.2


def layout_pile(world: World, count: int | None = None) -> None:
    """Small squares and triangles in loose rows above the floor, falling into
    a heap: `count` bodies, by default as many as fill the top half."""
    size = 2.0
    gap = 3.0
    cols = max(1, int((world.right - 2) / gap))
    rows = max(1, int(world.floor * 0.35 / gap)) if count is None else -(-count // cols)
    count = cols * rows if count is None else count
    for k in range(count):
        row, col = divmod(k, cols)
        x = 1 + col * gap + (gap / 2 if row % 2 else 0.3)
        y = world.floor - 1.5 - size - (rows - 1 - row) * gap - world.floor * 0.3
        if k % 3 == 2:
            a = world.add_point(x, y + size)
            b = world.add_point(x + size, y + size)
            c = world.add_point(x + size / 2, y)
            world.add_stick(a, b)
            world.add_stick(b, c)
            world.add_stick(c, a)
        else:
            add_square(world, x, y, size)


SCENES: dict[str, Scene] = {
    scene.name: scene
    for scene in (
        Scene("square", "The original: a braced square falling, bouncing, kicked", layout_square),
        Scene("rope", "A chain pinned at one end, swinging", layout_rope,
              {"classic_bounce": 0, "bounce": 0.5, "iterations": 20}),
        Scene("cloth", "A grid pinned along its top; drag it hard to tear it", layout_cloth,
              {"classic_bounce": 0, "bounce": 0.5, "tear": 0.9, "iterations": 10}),
        Scene("bridge", "A truss bridge carrying a crate; strain shows the load path", layout_bridge,
              {"classic_bounce": 0, "bounce": 0.5, "iterations": 5, "substeps": 10}),
        Scene("wheel", "A soft tyre: XPBD compliance squashes it, its air (an area constraint) springs it back, "
              "shape keeping unfolds it", layout_wheel,
              {"classic_bounce": 0, "bounce": 0.9, "compliance": 0.0005, "iterations": 5, "substeps": 4,
               "shape": 0.3}),
        # Three substeps of one pass hold its limits better than one of ten
        # (Macklin et al. 2019, "Small steps"), at half the cost.
        Scene("ragdoll", "A stick figure whose joints bend within limits", layout_ragdoll,
              {"classic_bounce": 0, "bounce": 0.6, "iterations": 1, "substeps": 3}),
        # At 10 passes a frame its bottom square stood visibly skewed (8.9%
        # strain at rest, a newcomer's report). 30 hold it to 1.3% for 0.81 ms
        # a frame, and to 1.6% after kicks (3 substeps of 10: 1.0% and 4.3%
        # for 1.05 ms, and the stack kicked twice into the wall left a point
        # inside another square for a frame).
        Scene("stack", "Three squares dropped on each other settle into a stack", layout_stack,
              {"classic_bounce": 0, "bounce": 0.1, "friction": 0.6, "iterations": 30}),
        Scene("drape", "A cloth falls over a ball and drapes", layout_drape,
              {"classic_bounce": 0, "bounce": 0.1, "friction": 0.3, "iterations": 10}),
        Scene("ramp", "A square on a slope of 0.2: friction decides whether it slides", layout_ramp,
              {"classic_bounce": 0, "bounce": 0.0, "friction": 0.5}),
        # Shape keeping pops a square crushed flat on the floor back up (at
        # one pass a frame the heap's weight crushes its bodies): its sticks,
        # all along the floor, hold it flat for good. At 0.3 a heap of wide
        # points (radius 3) never came to rest, the pull and the contacts
        # undoing each other.
        Scene("pile", "Small bodies falling into a heap", layout_pile,
              {"classic_bounce": 0, "bounce": 0.1, "friction": 0.4, "iterations": 10, "substeps": 2, "radius": 0.3,
               "shape": 0.1}),
    )
}
