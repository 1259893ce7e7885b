"""The README documents the parameter table and the scenes; they must not drift
from the code, which is their one source of truth."""

from __future__ import annotations

import re
from pathlib import Path

from app.gallery import SHOTS
from app.inputs import SCENE_KEYS
from physics import PARAM_SPECS, SCENES

README = (Path(__file__).parent.parent / "README.md").read_text(encoding="utf-8")


def table_row(name: str) -> list[str]:
    match = re.search(rf"^\| `{name}` \|(.*)\|$", README, flags=re.MULTILINE)
    assert match, f"README has no table row for {name}"
    return [cell.strip() for cell in match.group(1).split("|")]


def number(text: str) -> float:
    return float(text.replace("−", "-"))


def test_readme_parameter_table_matches_param_specs():
    for spec in PARAM_SPECS:
        default, value_range, step, _help = table_row(spec.name)
        low, high = value_range.split(" – ")
        assert number(default) == spec.default, spec.name
        assert (number(low), number(high)) == (spec.minimum, spec.maximum), spec.name
        step, log = re.subn(r" \(log\)$", "", step)
        assert number(step) == spec.step, spec.name
        assert bool(log) == (spec.scale == "log"), spec.name


def test_readme_lists_every_scene():
    for name in SCENES:
        table_row(name)
    keys = list(SCENE_KEYS)
    assert f"`{keys[0]}` … `{keys[-2]}`, `{keys[-1]}`" in README  # 1 … 9, 0


def test_every_scene_has_a_screenshot_made_by_the_recorder_in_the_readme():
    shown = set(re.findall(r"\]\((screenshots/[\w.-]+\.svg)\)", README))
    for name in SCENES:
        made = [shot for shot, scene, *_ in SHOTS if scene == name]
        assert made, f"app/gallery.py has no shot of {name}"
        assert any(f"screenshots/{shot}.svg" in shown for shot in made), name
    root = Path(__file__).parent.parent
    for path in shown:
        svg = (root / path).read_text(encoding="utf-8")
        assert "<svg" in svg[:200], path


def test_readme_gives_compare_modes_smallest_terminals():
    from app.tui import compare_sizes

    side, stacked = compare_sizes((40, 20))
    assert f"at least {side[0]}×{side[1]} and one above the other\nwhen it is at least {stacked[0]}×{stacked[1]}" in README
