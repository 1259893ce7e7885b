"""Scenes: every ready-made world builds sanely; the square is the original's."""

from __future__ import annotations

import math

import pytest

from physics import SCENES, SPECS_BY_NAME, Params, Scene, World
from physics.metrics import kinetic_energy

NAMES = list(SCENES)
SIZES = [(40, 20), (60, 30)]


def test_the_expected_scenes_exist():
    assert set(NAMES) >= {"square", "rope", "cloth", "bridge", "wheel", "ragdoll"}
    for name, scene in SCENES.items():
        assert isinstance(scene, Scene)
        assert scene.name == name
        assert scene.description.strip()


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
@pytest.mark.parametrize("name", NAMES)
def test_every_scene_builds_sanely(name: str, size: tuple[int, int]):
    world = SCENES[name](width=size[0], height=size[1])
    assert isinstance(world, World)
    assert (world.width, world.height) == size
    assert world.params == SCENES[name].params()
    assert world.point_count >= 4 and world.stick_count >= 3
    assert world.is_finite()
    for x, y in world.positions():
        assert 0.0 <= x <= world.right
        assert 0.0 <= y <= world.floor
    seen = set()
    for (a, b), rest, kind in zip(world.sticks(), world.rest, world.stick_kind):
        assert 0 <= a < world.point_count and 0 <= b < world.point_count and a != b
        # (A rope and a strut may share two points: a joint's range.)
        assert (frozenset((a, b)), kind) not in seen, "duplicate stick"
        seen.add((frozenset((a, b)), kind))
        assert rest > 0
    assert max(world.strains()) == pytest.approx(0.0, abs=1e-12)
    assert world.broken == 0
    # Every point belongs to the structure.
    used = {i for stick in world.sticks() for i in stick}
    assert used == set(range(world.point_count))
    # Some point is free to move, and a few frames keep it sane.
    assert not all(world.pinned_flags())
    for _ in range(30):
        world.step()
    assert world.is_finite()
    assert world.broken == 0, "a scene tore under its own weight"


@pytest.mark.parametrize("name", NAMES)
def test_scene_uses_given_params_as_they_are(name: str):
    params = Params(gravity=3.0, iterations=7)
    world = SCENES[name](params)
    assert world.params is params


def test_square_is_exactly_the_originals():
    world = SCENES["square"]()
    assert world.params == Params()
    assert (world.width, world.height) == (40, 20)
    assert (world.right, world.floor) == (38.0, 18.0)
    assert world.positions() == [(10.0, 5.0), (20.0, 5.0), (20.0, 15.0), (10.0, 15.0)]
    assert world.sticks() == [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)]
    assert world.rest == pytest.approx([10, 10, 10, 10, math.sqrt(200), math.sqrt(200)], abs=1e-12)
    assert world.pinned_flags() == [False] * 4
    assert world.old_xs == world.xs and world.old_ys == world.ys  # at rest
    assert SCENES["square"].overrides == {}


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_rope_is_a_chain_pinned_at_one_end(size: tuple[int, int]):
    world = SCENES["rope"](width=size[0], height=size[1])
    n = world.point_count
    assert n >= 5
    flags = world.pinned_flags()
    assert flags.count(True) == 1
    pinned = flags.index(True)
    assert pinned in (0, n - 1)
    # A chain: the sticks join each point to the next and nothing else (no diagonals).
    assert sorted(tuple(sorted(s)) for s in world.sticks()) == [(i, i + 1) for i in range(n - 1)]
    degrees = [sum(i in s for s in world.sticks()) for i in range(n)]
    assert degrees[0] == degrees[-1] == 1 and all(d == 2 for d in degrees[1:-1])


def test_rope_hangs_from_its_pin():
    world = SCENES["rope"]()
    pin = world.pinned_flags().index(True)
    where = world.positions()[pin]
    for _ in range(400):
        world.step()
    assert world.positions()[pin] == where
    free_end = world.point_count - 1 if pin == 0 else 0
    # Swung down and settled hanging straight below the pin; plain PBD at 20
    # iterations leaves a 12-link chain stretched, most at the top, but bounded.
    assert world.ys[free_end] > where[1] + 10
    assert abs(world.xs[free_end] - where[0]) < 0.5
    strains = world.strains()
    assert max(strains) < 0.3
    links = strains if pin == 0 else strains[::-1]
    assert links[0] == max(links)  # the top link carries the most weight


def _cloth_rows(world: World) -> list[float]:
    return sorted(set(world.ys))


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_cloth_is_a_grid_pinned_along_its_top_row_only(size: tuple[int, int]):
    world = SCENES["cloth"](width=size[0], height=size[1])
    rows = _cloth_rows(world)
    cols = sorted(set(world.xs))
    assert len(rows) >= 3 and len(cols) >= 3
    assert len(rows) * len(cols) == world.point_count
    top = rows[0]
    pinned = [i for i, p in enumerate(world.pinned_flags()) if p]
    assert len(pinned) >= 2
    assert all(world.ys[i] == top for i in pinned)
    # Both top corners hold it up.
    top_xs = {world.xs[i] for i in pinned}
    assert min(cols) in top_xs and max(cols) in top_xs
    # A grid: horizontal and vertical neighbours only.
    expected = len(rows) * (len(cols) - 1) + len(cols) * (len(rows) - 1)
    assert world.stick_count == expected
    for a, b in world.sticks():
        dx = abs(world.xs[a] - world.xs[b])
        dy = abs(world.ys[a] - world.ys[b])
        assert (dx == 0) != (dy == 0)


def test_cloth_tears_when_pulled_hard():
    world = SCENES["cloth"]()
    assert world.params.tear > 0
    sticks = world.stick_count
    bottom_row = max(world.ys)
    bottom = [i for i, y in enumerate(world.ys) if y == bottom_row]
    corner = min(bottom, key=lambda i: world.xs[i])
    world.grab(corner)
    for _ in range(10):
        world.drag_to(world.right + 10, world.floor + 10)  # clamped to the bottom-right corner
        world.step()
    world.release()
    assert world.broken > 0
    assert world.stick_count == sticks - world.broken
    for _ in range(50):
        world.step()
    assert world.is_finite()


def test_cloth_does_not_tear_under_a_gentle_pull():
    world = SCENES["cloth"]()
    middle = max(range(world.point_count), key=lambda i: (world.ys[i], -abs(world.xs[i] - world.right / 2)))
    world.grab(middle)
    world.drag_to(world.xs[middle], world.ys[middle] + 0.5)
    for _ in range(30):
        world.step()
    assert world.broken == 0


def test_bridge_hangs_from_two_anchors_and_carries_its_crate():
    world = SCENES["bridge"]()
    anchors = [i for i, p in enumerate(world.pinned_flags()) if p]
    assert len(anchors) == 2
    for _ in range(300):
        world.step()
    assert world.broken == 0
    assert max(world.ys) < world.floor  # the crate hangs clear of the floor
    assert max(world.strains()) < 0.2


def test_wheel_is_soft_and_round():
    world = SCENES["wheel"]()
    assert world.params.compliance > 0
    hub = 0
    cx, cy = world.xs[hub], world.ys[hub]
    # Round on screen: twice as wide as tall in cells (a cell is about 1:2).
    rx = max(abs(x - cx) for x in world.xs[1:])
    ry = max(abs(y - cy) for y in world.ys[1:])
    assert rx == pytest.approx(2 * ry)
    for x, y in zip(world.xs[1:], world.ys[1:]):
        assert ((x - cx) / rx) ** 2 + ((y - cy) / ry) ** 2 == pytest.approx(1.0)
    lowest = 0.0
    for _ in range(200):
        world.step()
        lowest = max(lowest, max(world.ys))
    assert world.is_finite()
    assert lowest == world.floor  # it fell onto the floor


def test_wheel_lands_squashes_and_settles_without_turning_inside_out():
    world = SCENES["wheel"]()
    radius = max(abs(y - world.ys[0]) for y in world.ys[1:])  # the vertical half-axis
    peak = 0.0
    for _ in range(300):
        world.step()
        peak = max(peak, kinetic_energy(world))
    # A tyre may squash, but its hub stays above the floor, inside the rim...
    assert world.ys[0] < world.floor - radius / 2
    # ...and with damping < 1 the bouncing dies down.
    assert kinetic_energy(world) < 0.1 * peak


def test_ragdoll_has_no_pins_and_flops():
    world = SCENES["ragdoll"]()
    assert not any(world.pinned_flags())
    for _ in range(200):
        world.step()
    assert world.is_finite()
    assert max(world.ys) == world.floor


@pytest.mark.parametrize("name", NAMES)
def test_scene_overrides_are_valid_params(name: str):
    scene = SCENES[name]
    for key, value in scene.overrides.items():
        assert key in SPECS_BY_NAME, key
        assert SPECS_BY_NAME[key].check(value) == value
    params = Params(**scene.overrides)
    assert params.replace() == params


@pytest.mark.parametrize("name", NAMES)
def test_scene_params_apply_overrides_over_the_base(name: str):
    scene = SCENES[name]
    base = Params(gravity=7.0, kick=2.5, damping=0.9, iterations=3, bounce=0.3)
    tuned = scene.params(base)
    for key, value in tuned.as_dict().items():
        expected = scene.overrides.get(key, getattr(base, key))
        assert value == expected, key
    assert scene.params() == Params().replace(**scene.overrides)
    assert scene.params(None) == scene.params()


def test_some_scenes_do_recommend_parameters():
    assert SCENES["cloth"].overrides.get("tear", 0) > 0
    assert SCENES["wheel"].overrides.get("compliance", 0) > 0
    assert SCENES["cloth"].params(Params(gravity=5)).gravity == 5.0


# -- energy: bounce at most 1 where a user expects it (issue 8) ------------------------

def window_peaks(world: World, frames: int, window: int = 300) -> list[float]:
    from physics import measure

    energies = []
    for _ in range(frames):
        world.step()
        energies.append(measure(world).energy)
    return [max(energies[k:k + window]) for k in range(0, frames, window)]


def never_grows(peaks: list[float]) -> bool:
    """Each window's highest energy at most the one before's (0.1% for the
    estimate's own wobble)."""
    return all(later <= earlier * 1.001 for earlier, later in zip(peaks, peaks[1:]))


@pytest.mark.parametrize("name", [name for name in NAMES if name != "square"])
def test_every_scene_but_the_square_bounces_at_most_one(name):
    assert SCENES[name].params().bounce <= 1.0


# Frames before a scene's energy is watched: the square's first landings pop,
# as the original's do; the drape hangs on the ball, stretched (14-16%
# strain), until it slips into its last hang (by frame 250 to 800, as
# friction holds it), and the stretch let go lifts it (7-8% strain, +270 to
# +360 of potential energy: the energy shown counts no stretch).
SETTLING = {"drape": 1000}


@pytest.mark.parametrize("name", NAMES)
def test_an_untouched_scene_never_gains_energy(name):
    world = SCENES[name]()
    for _ in range(SETTLING.get(name, 100)):
        world.step()
    peaks = window_peaks(world, 2400)
    assert never_grows(peaks), [round(p) for p in peaks]


def test_a_torn_cloth_left_alone_never_gains_energy():
    # It used to keep the original's bounce 1.25: every loose piece popped
    # higher off the floor, for ever.
    world = SCENES["cloth"]()
    world.params = world.params.replace(tear=0.3)   # easy to tear apart ...
    for k in range(8):
        world.kick(1 if k % 2 else -1)
        world.step()
        world.kick(-1, vertical=True)
        world.step()
    world.params = SCENES["cloth"].params()         # ... then left alone
    assert world.broken > 20
    for _ in range(500):    # the pieces fall
        world.step()
    peaks = window_peaks(world, 3000)
    assert never_grows(peaks), [round(p) for p in peaks]
