"""A literal, object-per-point port of the original C# program.

Kept as the yardstick: tests check `World` against it frame by frame, and
the benchmark measures how much faster the flat-list `World` is.
"""

from __future__ import annotations

import math


class Point:
    def __init__(self, x: float, y: float, pinned: bool = False) -> None:
        self.x = self.old_x = x
        self.y = self.old_y = y
        self.accel_x, self.accel_y = 0.0, 20.0
        self.is_pinned = pinned

    def update(self, dt: float) -> None:
        if self.is_pinned:
            return
        vx = (self.x - self.old_x) * 0.99
        vy = (self.y - self.old_y) * 0.99
        self.old_x = self.x
        self.old_y = self.y
        self.x += vx + self.accel_x * (dt * dt)
        self.y += vy + self.accel_y * (dt * dt)

    def constraints(self, width: float, height: float) -> None:
        if self.is_pinned:
            return
        if self.y > height:
            vy = self.y - self.old_y
            self.y = height
            self.old_y = self.y + vy * 1.25
        if self.x > width:
            vx = self.x - self.old_x
            self.x = width
            self.old_x = self.x + vx * 0.5
        elif self.x < 0:
            vx = self.x - self.old_x
            self.x = 0
            self.old_x = self.x + vx * 0.5


class Stick:
    def __init__(self, p1: Point, p2: Point) -> None:
        self.p1, self.p2 = p1, p2
        self.length = math.sqrt((p2.x - p1.x) ** 2 + (p2.y - p1.y) ** 2)

    def update(self) -> None:
        dx = self.p2.x - self.p1.x
        dy = self.p2.y - self.p1.y
        d = math.sqrt(dx * dx + dy * dy)
        if d == 0:
            return
        difference = (self.length - d) / d
        off_x = dx * difference * 0.5
        off_y = dy * difference * 0.5
        if not self.p1.is_pinned:
            self.p1.x -= off_x
            self.p1.y -= off_y
        if not self.p2.is_pinned:
            self.p2.x += off_x
            self.p2.y += off_y


class Simulation:
    """The original's main loop without the drawing and the sleep."""

    def __init__(self, points: list[Point], sticks: list[Stick], width: float = 38, height: float = 18) -> None:
        self.points, self.sticks = points, sticks
        self.width, self.height = width, height

    @classmethod
    def square(cls) -> "Simulation":
        points = [Point(10, 5), Point(20, 5), Point(20, 15), Point(10, 15)]
        pairs = [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)]
        return cls(points, [Stick(points[a], points[b]) for a, b in pairs])

    def frame(self, key: str | None = None) -> None:
        if key == "Right":
            for p in self.points:
                p.old_x -= 5.0
        elif key == "Left":
            for p in self.points:
                p.old_x += 5.0
        for p in self.points:
            p.update(0.16)
        for _ in range(5):
            for s in self.sticks:
                s.update()
            for p in self.points:
                p.constraints(self.width, self.height)
