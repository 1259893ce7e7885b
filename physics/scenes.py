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
    for x, y in ((10, 5), (20, 5), (20, 15), (10, 15)):
        world.add_point(x, y)
    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)):
        world.add_stick(a, b)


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
    """A cols×rows grid of points and sticks, every `pin_every`-th top point pinned."""
    first = world.point_count
    for r in range(rows):
        for c in range(cols):
            pinned = r == 0 and (c % pin_every == 0 or c == cols - 1)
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


def layout_ragdoll(world: World) -> None:
    """A stick figure with free joints: no braces, so it flops."""
    x, y = world.right * 0.5, 2.0
    joints = {
        "head": (x, y), "neck": (x, y + 2), "hip": (x, y + 7),
        "left_hand": (x - 5, y + 5), "left_elbow": (x - 2.5, y + 3.5),
        "right_hand": (x + 5, y + 5), "right_elbow": (x + 2.5, y + 3.5),
        "left_knee": (x - 1.5, y + 9.5), "left_foot": (x - 2, y + 12),
        "right_knee": (x + 1.5, y + 9.5), "right_foot": (x + 2, y + 12),
    }
    index = {name: world.add_point(px, py) for name, (px, py) in joints.items()}
    bones = (
        ("head", "neck"), ("neck", "hip"),
        ("neck", "left_elbow"), ("left_elbow", "left_hand"),
        ("neck", "right_elbow"), ("right_elbow", "right_hand"),
        ("hip", "left_knee"), ("left_knee", "left_foot"),
        ("hip", "right_knee"), ("right_knee", "right_foot"),
        # Soft limits keep the head on the shoulders and the legs apart.
        ("head", "left_elbow"), ("head", "right_elbow"), ("left_knee", "right_knee"),
    )
    for a, b in bones:
        world.add_stick(index[a], index[b])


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
        Scene("wheel", "A soft tyre: XPBD compliance makes it squash and bounce", layout_wheel,
              {"classic_bounce": 0, "bounce": 0.9, "compliance": 0.0005, "iterations": 5, "substeps": 4}),
        Scene("ragdoll", "A stick figure with free joints", layout_ragdoll,
              {"classic_bounce": 0, "bounce": 0.6}),
    )
}
