"""`verlet-tui sweep` (issue 10): combinations of parameter values, run over a
process pool, drawn on one SVG sheet with headings and per-canvas metrics, and
their per-frame metrics in CSV."""

from __future__ import annotations

import csv
import io
import xml.etree.ElementTree as ET

import pytest

from app.cli import main
from app.launch import Launch, UsageError
from app.render import render_rows
from app.session import Session
from app.sheet import CANVAS_BACKGROUND, Picture, sheet
from app.sweep import MAX_COMBINATIONS, Sweep, Vary, csv_lines, parse_vary, run, run_one, sheet_svg

SVG = "{http://www.w3.org/2000/svg}"


def launch(scene: str = "cloth", overrides: dict | None = None, style: str = "braille") -> Launch:
    return Launch(scene, overrides or {}, style, (40, 20))


def canvases(svg: str) -> list[ET.Element]:
    return [rect for rect in ET.fromstring(svg).iter(f"{SVG}rect") if rect.get("fill") == CANVAS_BACKGROUND]


def texts(svg: str) -> list[str]:
    return [element.text for element in ET.fromstring(svg).iter(f"{SVG}text")]


# -- --vary ------------------------------------------------------------------------


def test_parse_vary_keeps_order_and_the_parameter_type():
    assert parse_vary("damping=0.99,0.9, 0.95") == Vary("damping", (0.99, 0.9, 0.95))
    iterations = parse_vary("iterations=2,10")
    assert iterations == Vary("iterations", (2, 10))
    assert all(type(value) is int for value in iterations.values)
    assert parse_vary("wall-bounce=0,1") == Vary("wall_bounce", (0.0, 1.0))


@pytest.mark.parametrize(("text", "fragments"), [
    ("damping", ["NAME=V1,V2", "'damping'"]),
    ("=1,2", ["NAME=V1,V2"]),
    ("dampin=0.9", ["unknown parameter 'dampin'", "did you mean 'damping'", "gravity"]),
    ("damping=", ["damping has no values"]),
    ("damping=,,", ["damping has no values"]),
    ("damping=0.9,1.5", ["damping must be from 0.00 to 1.00", "'1.5'"]),
    ("iterations=2.5", ["iterations must be a whole number from 1 to 50", "'2.5'"]),
    ("gravity=abc", ["gravity must be a number", "'abc'"]),
    ("gravity=10,10.0", ["gravity has '10.0' twice"]),
], ids=["no-equals", "no-name", "unknown", "empty", "only-commas", "out-of-range", "not-whole",
        "not-a-number", "repeated"])
def test_bad_vary(text, fragments):
    with pytest.raises(UsageError) as error:
        parse_vary(text)
    message = str(error.value)
    assert message.startswith("argument --vary: ")
    for fragment in fragments:
        assert fragment in message


# -- the plan ------------------------------------------------------------------------


def test_combinations_first_parameter_slowest():
    plan = Sweep(launch(), (Vary("damping", (0.9, 0.99)), Vary("iterations", (2, 5, 10))), 10)
    assert plan.combinations() == [
        {"damping": 0.9, "iterations": 2}, {"damping": 0.9, "iterations": 5}, {"damping": 0.9, "iterations": 10},
        {"damping": 0.99, "iterations": 2}, {"damping": 0.99, "iterations": 5}, {"damping": 0.99, "iterations": 10},
    ]


def test_shown_frames():
    vary = (Vary("damping", (0.9,)),)
    assert Sweep(launch(), vary, 30).shown() == [30]
    assert Sweep(launch(), vary, 30, every=10).shown() == [10, 20, 30]
    assert Sweep(launch(), vary, 25, every=10).shown() == [10, 20]


def test_at_most_36_combinations():
    six = tuple(round(0.5 + k * 0.05, 2) for k in range(6))
    Sweep(launch(), (Vary("damping", six), Vary("bounce", six)), 5)
    with pytest.raises(UsageError, match=f"6 × 7 = 42 combinations; at most {MAX_COMBINATIONS}"):
        Sweep(launch(), (Vary("damping", six), Vary("bounce", (*six, 1.0))), 5)


@pytest.mark.parametrize(("overrides", "varies", "every", "fragment"), [
    ({}, (), None, "give at least one"),
    ({}, (Vary("damping", (0.9,)), Vary("damping", (0.8,))), None, "damping is varied twice"),
    ({"damping": 0.5}, (Vary("damping", (0.9,)),), None, "damping is also fixed"),
    ({}, (Vary("damping", (0.9,)),), 11, "--every: must be at most --frames (10), got 11"),
], ids=["none", "twice", "also-fixed", "every-too-large"])
def test_bad_plans(overrides, varies, every, fragment):
    with pytest.raises(UsageError) as error:
        Sweep(launch(overrides=overrides), varies, 10, every)
    assert fragment in str(error.value)


# -- running -----------------------------------------------------------------------------


def test_one_combination_is_the_session_stepped_directly():
    plan = Sweep(launch("rope", {"gravity": 30.0}, "strain"), (Vary("damping", (0.9,)),), 12, every=5)
    result = run_one(plan, {"damping": 0.9})
    session = Session("rope", {"gravity": 30.0, "damping": 0.9})
    pictures, metrics = [], []
    for frame in range(1, 13):
        session.step()
        m = session.metrics()
        metrics.append((frame, m.energy, m.max_strain, m.broken))
        if frame % 5 == 0:
            pictures.append((frame, render_rows(session.world, "strain")))
    assert result.metrics == tuple(metrics)
    assert result.pictures == tuple(pictures)


PLAN = Sweep(launch("cloth", {"gravity": 30.0}, "strain"),
             (Vary("damping", (0.9, 0.99)), Vary("iterations", (2, 10)), Vary("tear", (0.5, 1.0))), 40, every=20)


@pytest.fixture(scope="module")
def parallel():
    return run(PLAN, workers=2)


def test_a_process_pool_gives_what_a_serial_run_gives_byte_for_byte(parallel):
    serial = run(PLAN, workers=1)
    assert sheet_svg(PLAN, parallel) == sheet_svg(PLAN, serial)
    assert list(csv_lines(PLAN, parallel)) == list(csv_lines(PLAN, serial))
    assert sheet_svg(PLAN, run(PLAN, workers=3)) == sheet_svg(PLAN, serial)


def test_the_sheet_has_a_strip_per_combination_and_the_headings(parallel):
    svg = sheet_svg(PLAN, parallel)
    assert len(canvases(svg)) == 8 * 2  # 8 combinations, frames 20 and 40 each
    words = texts(svg)
    assert words[0] == "cloth · strain · frames 20 to 40 every 20 · gravity 30"
    # rows: damping; columns: iterations × tear
    assert words.count("damping 0.90") == 1 and words.count("damping 0.99") == 1
    for head in ("iterations 2 · tear 0.50", "iterations 2 · tear 1.00",
                 "iterations 10 · tear 0.50", "iterations 10 · tear 1.00"):
        assert words.count(head) == 1
    assert words.count("frame 20") == 8 and words.count("frame 40") == 8
    captions = [word for word in words if word.startswith("E ")]
    assert len(captions) == 16
    frame, energy, strain, torn = parallel[0].metrics[19]
    assert captions[0] == f"E {energy:.0f} · strain {strain * 100:.1f}% · {torn} torn"


def test_one_varied_parameter_makes_one_row_of_columns():
    plan = Sweep(launch("square"), (Vary("bounce", (0.5, 1.0, 1.5)),), 5)
    svg = sheet_svg(plan, run(plan, workers=1))
    assert len(canvases(svg)) == 3
    assert [w for w in texts(svg) if w.startswith("bounce")] == ["bounce 0.50", "bounce 1.00", "bounce 1.50"]


def test_csv_has_every_frame_of_every_combination(parallel):
    rows = list(csv.DictReader(io.StringIO("\n".join(csv_lines(PLAN, parallel)))))
    assert list(rows[0]) == ["frame", "damping", "iterations", "tear", "energy", "max_strain", "torn"]
    assert len(rows) == 8 * 40
    assert [row["frame"] for row in rows[:40]] == [str(f) for f in range(1, 41)]
    last = rows[-1]
    assert (last["damping"], last["iterations"], last["tear"]) == ("0.99", "10", "1.0")
    assert float(last["energy"]) == parallel[-1].metrics[-1][1]
    # the cloth tears at 2 iterations and half its length of stretch, not at 10 and its full length
    torn = {(row["iterations"], row["tear"]): int(row["torn"]) for row in rows if row["frame"] == "40"}
    assert torn[("2", "0.5")] > 0 and torn[("10", "1.0")] == 0


# -- the sheet ---------------------------------------------------------------------------


def test_braille_cells_become_their_dots_and_other_characters_text():
    rows = [[("⠁⣿", "#ff0000"), (" X", None)]]
    svg = sheet("t", ["c"], ["r"], [[[Picture(rows, "label", "caption")]]])
    paths = list(ET.fromstring(svg).iter(f"{SVG}path"))
    assert len(paths) == 1 and paths[0].get("fill") == "#ff0000"
    assert paths[0].get("d").count("M") == 1 + 8
    assert "X" in texts(svg)


# -- the command line --------------------------------------------------------------------


def test_sweep_command_writes_the_sheet_and_the_csv(tmp_path, capsys):
    out, table = tmp_path / "deep" / "sheet.svg", tmp_path / "metrics.csv"
    main(["sweep", "--scene", "square", "--vary", "damping=0.9,0.99", "--vary", "bounce=0.5,1",
          "--frames", "8", "--out", str(out), "--csv", str(table), "--gravity", "30"])
    assert capsys.readouterr().out.split() == [str(out), str(table)]
    assert len(canvases(out.read_text())) == 4
    assert len(table.read_text().splitlines()) == 1 + 4 * 8
    assert "square · braille · frame 8 · gravity 30" in texts(out.read_text())


@pytest.mark.parametrize(("extra", "fragment"), [
    (["--vary", "damping=2"], "argument --vary: damping must be from 0.00 to 1.00"),
    (["--vary", "nope=1"], "unknown parameter 'nope'"),
    (["--vary", "damping="], "damping has no values"),
    (["--vary", "damping=0.1,0.2,0.3,0.4,0.5,0.6", "--vary", "bounce=0.1,0.2,0.3,0.4,0.5,0.6,0.7"],
     "6 × 7 = 42 combinations"),
    (["--vary", "damping=0.9", "--damping", "0.5"], "damping is also fixed"),
], ids=["out-of-range", "unknown", "empty", "too-many", "also-fixed"])
def test_bad_sweeps_exit_2_with_one_line(tmp_path, capsys, extra, fragment):
    with pytest.raises(SystemExit) as exit_info:
        main(["sweep", "--frames", "5", "--out", str(tmp_path / "s.svg"), *extra])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and fragment in err and "Traceback" not in err
    assert not (tmp_path / "s.svg").exists()


def test_sweep_needs_a_vary(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["sweep", "--frames", "5", "--out", str(tmp_path / "s.svg")])
    assert exit_info.value.code == 2
    assert "--vary" in capsys.readouterr().err


# -- progress and ctrl+c -------------------------------------------------------------------


@pytest.mark.parametrize("workers", [1, 2])
def test_progress_counts_every_frame_of_every_combination(workers):
    plan = Sweep(launch("rope"), (Vary("damping", (0.9, 0.95, 0.99)),), 30)
    counts = []
    run(plan, workers=workers, stepped=counts.append)
    assert sum(counts) == 3 * 30


def test_an_interrupt_ends_the_workers_at_once():
    import multiprocessing

    plan = Sweep(launch("cloth"), (Vary("damping", (0.9, 0.95, 0.99)),), 100_000)

    def interrupt(count):
        if count:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run(plan, workers=2, stepped=interrupt)
    assert multiprocessing.active_children() == []
