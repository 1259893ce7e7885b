"""Export as code (issue 12, item 6): the Python, JavaScript and C# programs run
as a user would run them, and their printed positions equal World.step's bit
for bit, over 300 frames, for every scene and parameter sets that use every
feature World has. Numbers are the shortest text that reads back exactly."""

from __future__ import annotations

import dataclasses
import json
import math
import random
import shutil
import struct
import subprocess
import sys
from decimal import Decimal
from pathlib import Path

import pytest

import physics.world
from app import export as exporter
from app.cli import main
from app.export import FORMATS, ExportError, csharp, export, javascript
from physics import SCENES, Params, World

FRAMES = 300

NODE = shutil.which("node")
MONO = shutil.which("mcs") and shutil.which("mono")
# .ci/run installs Debian's mono-mcs and mono-runtime; only where that failed:
needs_node = pytest.mark.skipif(NODE is None, reason="node is not on PATH")
needs_mono = pytest.mark.skipif(not MONO, reason="mcs and mono are not installed (apt-get install mono-mcs mono-runtime)")
LANGUAGE_MARKS = {"python": [], "javascript": [needs_node], "csharp": [needs_mono]}

# The scenes the programs can express, and what two of them need for it: the
# wheel no air (its area constraint) and no shape keeping, the cloth, which tears, no collisions
# (its torn-off pieces would collide). The rest use ropes, struts, obstacles
# or colliding bodies, and are refused (test_scenes_with_what_export_lacks_are_refused).
EXPORTABLE = {"square": {}, "rope": {}, "cloth": {"collisions": 0}, "bridge": {}, "wheel": {"pressure": 0.0, "shape": 0.0}}

# (scene, parameters on top of the scene's own, the features the run must reach)
CASES = {
    **{f"{name}-defaults": (name, overrides, set()) for name, overrides in EXPORTABLE.items()},
    "square-substeps": ("square", {"substeps": 3, "iterations": 12, "damping": 0.93}, set()),
    "square-pops-to-the-cap": ("square", {"bounce": 2.0, "wall_bounce": 2.0, "iterations": 50,
                                          "timestep": 0.5, "gravity": 100.0}, {"cap"}),
    "square-falls-up": ("square", {"gravity": -50.0, "timestep": 0.5, "wall_bounce": 1.5,
                                   "classic_bounce": 0}, {"ceiling", "cap"}),
    "rope-classic-bounce": ("rope", {"classic_bounce": 1, "bounce": 1.5, "damping": 1.0}, set()),
    # Tearing needs collisions 0: torn-off pieces would collide in World, and
    # the programs have no contacts (test_tearing_with_collisions_is_refused).
    "cloth-tears": ("cloth", {"tear": 0.05, "gravity": 100.0, "iterations": 2, "collisions": 0}, {"tear"}),
    "rope-xpbd-tears": ("rope", {"compliance": 0.1, "tear": 0.3, "substeps": 2, "gravity": 60.0,
                                 "collisions": 0},
                        {"tear"}),
    "wheel-soft-substeps": ("wheel", {"compliance": 0.01, "substeps": 7, "damping": 0.97, "pressure": 0.0,
                                      "shape": 0.0}, set()),
    "bridge-tears-in-substeps": ("bridge", {"substeps": 20, "tear": 0.02, "damping": 1.0, "gravity": 100.0,
                                            "collisions": 0},
                                 {"tear"}),
}


def params_of(scene: str, overrides: dict) -> Params:
    return SCENES[scene].params().replace(**overrides)


def world_frames(scene: str, params: Params, frames: int = FRAMES) -> list[list[float]]:
    world = SCENES[scene](params)
    lines = []
    for _ in range(frames):
        world.step()
        lines.append([v for xy in zip(world.xs, world.ys) for v in xy])
    return lines


def reached(scene: str, params: Params, monkeypatch) -> set[str]:
    """The features a World run of this case goes through."""
    seen: set[str] = set()
    capped = physics.world._capped

    def watching(out: float, cap: float, speed: float = 0.0) -> float:
        seen.add("cap")
        return capped(out, cap, speed)

    monkeypatch.setattr(physics.world, "_capped", watching)
    world = SCENES[scene](params)
    for _ in range(FRAMES):
        world.step()
        if min(world.ys) < world.ceiling + 1.0:
            seen.add("ceiling")
    if world.broken:
        seen.add("tear")
    return seen


def run_program(fmt: str, text: str, folder: Path, *args: str) -> str:
    path = folder / f"sim.{FORMATS[fmt].SUFFIX}"
    path.write_text(text)
    if fmt == "python":
        command = [sys.executable, str(path)]
    elif fmt == "javascript":
        command = [NODE, str(path)]
    else:
        exe = folder / "sim.exe"
        subprocess.run(["mcs", "-nologo", "-r:System.Numerics", f"-out:{exe}", str(path)],
                       check=True, capture_output=True, text=True)
        command = ["mono", str(exe)]
    done = subprocess.run([*command, *args], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


def same_decimal(token: str, value: float) -> bool:
    """The token is the shortest text for value: the same decimal as repr()."""
    return Decimal(token) == Decimal(repr(value))


def language_params(formats=FORMATS):
    return [pytest.param(fmt, marks=LANGUAGE_MARKS[fmt]) for fmt in formats]


# -- the programs equal World ------------------------------------------------------------


@pytest.mark.parametrize("case", CASES)
def test_every_case_reaches_the_features_it_is_meant_to(case, monkeypatch):
    scene, overrides, features = CASES[case]
    assert features <= reached(scene, params_of(scene, overrides), monkeypatch)


def test_the_cases_cover_every_scene_and_feature():
    cases = CASES.values()
    assert {scene for scene, _, _ in cases} == set(EXPORTABLE)
    assert set().union(*(features for _, _, features in cases)) == {"cap", "ceiling", "tear"}
    used = [params_of(scene, overrides) for scene, overrides, _ in cases]
    assert any(p.substeps > 1 and p.compliance > 0 for p in used)
    assert any(p.substeps > 1 and p.compliance == 0 and p.damping not in (0.0, 1.0) for p in used)
    assert {p.classic_bounce for p in used} == {0, 1}


@pytest.mark.parametrize("fmt", language_params())
@pytest.mark.parametrize("case", CASES)
def test_printed_positions_equal_world_bit_for_bit(fmt, case, tmp_path):
    scene, overrides, _ = CASES[case]
    params = params_of(scene, overrides)
    output = run_program(fmt, export(scene, params, fmt), tmp_path, "--print", str(FRAMES))
    lines = output.splitlines()
    expected = world_frames(scene, params)
    assert len(lines) == FRAMES
    for frame, (line, values) in enumerate(zip(lines, expected), start=1):
        tokens = line.split(" ")
        assert len(tokens) == len(values), f"frame {frame}"
        # float() == is bit for bit here: no NaN, and -0.0 never appears.
        assert [float(t) for t in tokens] == values, f"frame {frame} differs"
        assert all(same_decimal(t, v) for t, v in zip(tokens, values)), f"frame {frame}: not shortest"


@pytest.mark.parametrize("fmt", language_params())
def test_print_zero_prints_nothing_and_bad_arguments_exit_2(fmt, tmp_path):
    text = export("square", Params(), fmt)
    assert run_program(fmt, text, tmp_path, "--print", "0") == ""
    path = tmp_path / f"sim.{FORMATS[fmt].SUFFIX}"
    command = {"python": [sys.executable, str(path)], "javascript": [NODE, str(path)],
               "csharp": ["mono", str(tmp_path / "sim.exe")]}[fmt]
    done = subprocess.run([*command, "--print", "many"], capture_output=True, text=True)
    assert done.returncode == 2
    assert "--print N" in done.stderr


def test_a_world_larger_than_the_view_exports_its_own_bounds(tmp_path):
    params = params_of("cloth", EXPORTABLE["cloth"])
    output = run_program("python", export("cloth", params, "python", (60, 30)), tmp_path, "--print", "50")
    world = SCENES["cloth"](params, 60, 30)
    for line in output.splitlines():
        world.step()
        assert [float(t) for t in line.split()] == [v for xy in zip(world.xs, world.ys) for v in xy]


# -- the pieces that stand in for Python's own arithmetic -----------------------------------


def doubles_to_check(count: int = 20000) -> list[float]:
    """Random bit patterns (every exponent, subnormals), values like positions,
    and the edges: powers of two (uneven gaps), the switch to exponents, ties."""
    rng = random.Random(12)
    values = [struct.unpack("<d", struct.pack("<Q", rng.getrandbits(64)))[0] for _ in range(count)]
    values += [rng.uniform(-1000.0, 1000.0) for _ in range(count)]
    values += [2.0 ** k for k in range(-1074, 1024, 7)] + [-(2.0 ** k) for k in range(-1000, 1000, 97)]
    values += [5e-324, 2.2250738585072014e-308, 2.225073858507201e-308, 1.7976931348623157e308,
               1e16, 9999999999999998.0, 1e15, 123456789012345680.0, 1e-4, 1e-5, 0.1, 0.3,
               0.1 + 0.2, 1 / 3, 100.0, 9.5, 0.5, 2.0 ** 63, 2.0 ** 54 + 2, 1e22, 1e23, 5e-324 * 3]
    return [v for v in values if math.isfinite(v)]


@needs_mono
def test_csharp_shortest_text_is_pythons_repr(tmp_path):
    harness = tmp_path / "shortest.cs"
    harness.write_text(
        "using System; using System.Globalization; using System.Numerics; using System.Text;\n"
        + csharp.SHORTEST
        + "public static class Harness { public static void Main() { string line;"
          " while ((line = Console.ReadLine()) != null)"
          " Console.WriteLine(ShortestText.Format(BitConverter.Int64BitsToDouble("
          "unchecked((long)Convert.ToUInt64(line, 16))))); } }\n")
    exe = tmp_path / "shortest.exe"
    subprocess.run(["mcs", "-nologo", "-r:System.Numerics", f"-out:{exe}", str(harness)], check=True)
    values = doubles_to_check() + [-0.0, 0.0]
    lines = "".join(f"{struct.unpack('<Q', struct.pack('<d', v))[0]:016x}\n" for v in values)
    got = subprocess.run(["mono", str(exe)], input=lines, capture_output=True, text=True, check=True).stdout
    assert got.splitlines() == [repr(v) for v in values]


def hypot_pairs(count: int = 20000) -> list[tuple[float, float]]:
    rng = random.Random(7)
    pairs = [(rng.uniform(-40, 40), rng.uniform(-40, 40)) for _ in range(count)]
    pairs += [(rng.uniform(-1, 1) * 10 ** rng.randint(-300, 300), rng.uniform(-1, 1) * 10 ** rng.randint(-300, 300))
              for _ in range(count)]
    pairs += [(struct.unpack("<d", struct.pack("<Q", rng.getrandbits(63)))[0],
               struct.unpack("<d", struct.pack("<Q", rng.getrandbits(63)))[0]) for _ in range(count // 4)]
    pairs += [(0.0, 0.0), (3.0, 4.0), (5e-324, 5e-324), (1e-310, 3e-310), (1.7976931348623157e308, 1e308),
              (0.0, -2.5), (2.0, 2.0)]
    return [(a, b) for a, b in pairs if math.isfinite(a) and math.isfinite(b)]


@needs_node
def test_javascript_hypot_is_pythons_math_hypot(tmp_path):
    pairs = hypot_pairs()
    script = tmp_path / "hypot.js"
    script.write_text(javascript.HYPOT + "\nconst pairs = JSON.parse(require('fs').readFileSync(0, 'utf8'));\n"
                      "console.log(pairs.map(([a, b]) => String(pythonHypot(a, b))).join('\\n'));\n")
    got = subprocess.run([NODE, str(script)], input="[" + ",".join(f"[{a!r},{b!r}]" for a, b in pairs) + "]",
                         capture_output=True, text=True, check=True).stdout.split()
    assert [float(g) for g in got] == [math.hypot(a, b) for a, b in pairs]


@needs_mono
def test_csharp_hypot_is_pythons_math_hypot(tmp_path):
    pairs = hypot_pairs()
    harness = tmp_path / "hypot.cs"
    harness.write_text(
        "using System;\n" + csharp.HYPOT
        + "public static class Harness { public static void Main() { string line;"
          " while ((line = Console.ReadLine()) != null) { string[] ab = line.Split(' ');"
          " double a = BitConverter.Int64BitsToDouble(unchecked((long)Convert.ToUInt64(ab[0], 16)));"
          " double b = BitConverter.Int64BitsToDouble(unchecked((long)Convert.ToUInt64(ab[1], 16)));"
          " Console.WriteLine(BitConverter.DoubleToInt64Bits(PythonMath.Hypot(a, b)).ToString(\"x16\")); } } }\n")
    exe = tmp_path / "hypot.exe"
    subprocess.run(["mcs", "-nologo", f"-out:{exe}", str(harness)], check=True)

    def bits(v: float) -> str:
        return f"{struct.unpack('<Q', struct.pack('<d', v))[0]:016x}"

    lines = "".join(f"{bits(a)} {bits(b)}\n" for a, b in pairs)
    got = subprocess.run(["mono", str(exe)], input=lines, capture_output=True, text=True, check=True).stdout.split()
    assert got == [bits(math.hypot(a, b)) for a, b in pairs]


def test_csharp_numbers_are_written_exactly():
    for value in (10.0, -1000.0, 0.0, 0.99, 1.92379, 1 / 3, 2.0 ** 60, -0.0):
        text = csharp.literal(value)
        if text.startswith("Exact("):
            bits = int(text[len("Exact(0x"):text.index("UL")], 16)
            assert struct.unpack("<d", struct.pack("<Q", bits))[0] == value
            assert math.copysign(1.0, struct.unpack("<d", struct.pack("<Q", bits))[0]) == math.copysign(1.0, value)
        else:
            assert float(int(text)) == value and not (value == 0.0 and math.copysign(1.0, value) < 0.0)


# -- refusals ----------------------------------------------------------------------------


def test_a_parameter_the_exporter_does_not_declare_is_refused_unless_neutral(monkeypatch):
    """As a parameter added to the table later: not in SUPPORTED_PARAMS."""
    monkeypatch.setattr(exporter, "SUPPORTED_PARAMS", exporter.SUPPORTED_PARAMS - {"tear"})
    export("square", Params(), "python")  # tear is 0 there: nothing to express
    with pytest.raises(ExportError, match=r"tear = 0\.9 \(neutral: 0\.0\)"):
        export("cloth", SCENES["cloth"].params(), "python")


def test_world_state_the_exporter_does_not_know_is_refused(monkeypatch):
    """As a feature added to World later, such as obstacles a scene places."""
    layout = SCENES["square"].layout

    def with_obstacles(world: World) -> None:
        layout(world)
        world.obstacles = [(20.0, 10.0, 3.0)]

    monkeypatch.setitem(SCENES, "square", dataclasses.replace(SCENES["square"], layout=with_obstacles))
    with pytest.raises(ExportError, match="scene 'square' has obstacles, which export cannot express yet"):
        export("square", Params(), "csharp")


def run_cli(capsys, argv: list[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    captured = capsys.readouterr()
    return exit_info.value.code, captured.out, captured.err


@pytest.mark.parametrize(("argv", "named"), [
    (["export"], "--format"),
    (["export", "--format", "rust"], "--format"),
    (["export", "--format", "python", "--scene", "nope"], "--scene"),
    (["export", "--format", "python", "--gravity", "1e9"], "--gravity"),
    (["export", "--format", "python", "--style", "classic"], "--style"),
    (["export", "--format", "python", "--out", "FILE/sim.py"], "--out: cannot create"),
    (["export", "--format", "python", "--out", "FOLDER"], "--out: cannot write"),
])
def test_bad_export_command_exits_2_naming_the_problem(capsys, tmp_path, argv, named):
    (tmp_path / "FILE").write_text("a file, where --out wants a folder")
    code, out, err = run_cli(capsys, [part.replace("FILE", str(tmp_path / "FILE")).replace("FOLDER", str(tmp_path))
                                      for part in argv])
    assert code == 2
    assert out == ""
    assert err.startswith("verlet-tui: error: ") and named in err and "Traceback" not in err


@pytest.mark.parametrize("scene, named", [
    ("wheel", "an area held by pressure, which export cannot express yet; set pressure to 0 to export"),
    ("ragdoll", r"ropes or struts \(sticks that resist one way only\)"), ("stack", "bodies that collide"),
    ("pile", "bodies that collide"), ("drape", "circle obstacles"), ("ramp", "segment obstacles"),
])
def test_scenes_with_what_export_lacks_are_refused(scene, named):
    assert set(SCENES) == set(EXPORTABLE) | {"ragdoll", "stack", "drape", "ramp", "pile"}
    with pytest.raises(ExportError, match=named):
        export(scene, SCENES[scene].params().replace(friction=0.0, radius=0.5), "python")


def test_a_refusal_names_every_reason_at_once(capsys):
    """The stack tunes friction and has bodies that collide: both are named, so
    the user does not meet the second only after fixing the first."""
    code, out, err = run_cli(capsys, ["export", "--format", "python", "--scene", "stack"])
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "friction = 0.6 (neutral: 0.0)" in err and "bodies that collide" in err
    assert err.startswith("verlet-tui: error: export cannot express")


def torn_cloth_frames(collisions: int) -> list[list[float]]:
    """The cloth, torn to pieces by a hard drag, then left to fall."""
    world = SCENES["cloth"](params_of("cloth", {"tear": 0.3, "collisions": collisions}))
    grabbed = world.nearest_point(world.right / 2, 4.0, 2.0)
    world.grab(grabbed)
    frames = []
    for frame in range(FRAMES):
        if frame < 20:
            world.drag_to(world.right / 2, 4.0 + 2.0 * frame)
        elif frame == 20:
            world.release()
        world.step()
        frames.append(list(world.xs + world.ys))
    assert world.body_count > 1
    return frames


def test_tearing_with_collisions_is_refused_as_its_pieces_would_collide(capsys):
    # What is refused: with collisions on, the torn pieces collide in World,
    # which the programs, with no contacts, would not do.
    assert torn_cloth_frames(1) != torn_cloth_frames(0)
    with pytest.raises(ExportError, match=r"tears \(tear = 0\.9\) with collisions = 1.*set collisions or tear to 0"):
        export("cloth", SCENES["cloth"].params(), "python")
    with pytest.raises(ExportError, match="tear = 0.3"):
        export("rope", params_of("rope", {"tear": 0.3}), "javascript")
    export("cloth", params_of("cloth", {"tear": 0.0}), "python")    # either one off will do
    export("cloth", params_of("cloth", {"collisions": 0}), "python")
    code, out, err = run_cli(capsys, ["export", "--format", "csharp", "--scene", "cloth"])
    assert code == 2 and out == ""
    assert "tear" in err and "collisions" in err and "Traceback" not in err


def test_refused_export_exits_2_naming_the_parameter(capsys, monkeypatch):
    monkeypatch.setattr(exporter, "SUPPORTED_PARAMS", exporter.SUPPORTED_PARAMS - {"compliance"})
    code, out, err = run_cli(capsys, ["export", "--format", "javascript", "--scene", "wheel"])
    assert code == 2 and out == ""
    assert "compliance" in err and "cannot express" in err


# -- the command line ---------------------------------------------------------------------


def test_export_writes_to_stdout_with_flags_over_the_preset(capsys, tmp_path):
    preset = tmp_path / "tuned.toml"
    preset.write_text('scene = "rope"\ngravity = 12.0\niterations = 7\n')
    main(["export", "--format", "python", "--params", str(preset), "--iterations", "9"])
    text = capsys.readouterr().out
    assert "GRAVITY = 12.0" in text and "ITERATIONS = 9" in text
    assert text == export("rope", SCENES["rope"].params().replace(gravity=12.0, iterations=9), "python")


def test_export_out_writes_the_file_and_names_it(capsys, tmp_path):
    out = tmp_path / "new" / "folder" / "sim.cs"  # made, as every command's output folder is
    main(["export", "--format", "csharp", "--scene", "cloth", "--collisions", "0", "--out", str(out)])
    assert capsys.readouterr().out.strip() == str(out)
    assert out.read_text() == export("cloth", params_of("cloth", {"collisions": 0}), "csharp")


def test_the_csharp_program_has_the_originals_shape():
    text = export("square", Params(), "csharp")
    for part in ("public class Point", "public void Update(", "public void Constraints(",
                 "public class Stick", "public static void Main(string[] args)", "Console.SetCursorPosition",
                 "Thread.Sleep(33)", "ConsoleKey.RightArrow"):
        assert part in text


def test_the_readmes_example_output_is_what_the_program_prints(tmp_path):
    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    block = readme.split("$ python3 sim.py --print 2\n", 1)[1].split("\n$ ", 1)[0]
    printed = run_program("python", export("square", Params(), "python"), tmp_path, "--print", "2")
    assert block.splitlines() == printed.splitlines()


# -- kicks: the arrow keys of the animation, driven through each program's own code -----

KICKS = {10: [(1, False)], 40: [(-1, False)], 70: [(-1, True)], 100: [(1, False)] * 3, 101: [(-1, True)] * 2}


def world_frames_kicked(scene: str, params: Params) -> list[list[float]]:
    """As the app: the kicks queued for a frame, then the step."""
    world = SCENES[scene](params)
    lines = []
    for frame in range(1, FRAMES + 1):
        for direction, vertical in KICKS.get(frame, []):
            world.kick(direction, vertical)
        world.step()
        lines.append([v for xy in zip(world.xs, world.ys) for v in xy])
    return lines


# The kicks tear the cloth; its torn-off pieces would collide (collisions = 1).
KICK_CASES = {"square": ("square", {}), "cloth": ("cloth", {"collisions": 0}),
              "wheel-7-substeps": ("wheel", {"substeps": 7, "kick": 7.5, "pressure": 0.0, "shape": 0.0})}


def kicked_output(fmt: str, text: str, folder: Path) -> list[str]:
    path = folder / f"sim.{FORMATS[fmt].SUFFIX}"
    path.write_text(text)
    kicks = {frame: [[d, v] for d, v in kicks] for frame, kicks in KICKS.items()}
    if fmt == "python":
        driver = (f"import importlib.util, sys\n"
                  f"spec = importlib.util.spec_from_file_location('sim', {str(path)!r})\n"
                  f"sim = importlib.util.module_from_spec(spec); spec.loader.exec_module(sim)\n"
                  f"s = sim.Sim(); kicks = {kicks!r}\n"
                  f"for frame in range(1, {FRAMES + 1}):\n"
                  f"    for d, v in kicks.get(frame, []): s.kick(d, v)\n"
                  f"    s.step(); print(' '.join(repr(c) for xy in zip(s.xs, s.ys) for c in xy))\n")
        command = [sys.executable, "-c", driver]
    elif fmt == "javascript":
        driver = (f"const {{ Sim, shortest }} = require({str(path)!r}); const s = new Sim();"
                  f" const kicks = {json.dumps(kicks)};"
                  f" for (let frame = 1; frame <= {FRAMES}; frame++) {{"
                  f" for (const [d, v] of kicks[frame] || []) s.kick(d, v); s.step();"
                  f" console.log(s.xs.map((x, i) => shortest(x) + ' ' + shortest(s.ys[i])).join(' ')); }}")
        command = [NODE, "-e", driver]
    else:
        calls = " ".join(f"if (frame == {frame}) {{ "
                         + " ".join(f"Program.KickAll({d}, {str(v).lower()});" for d, v in frame_kicks) + " }"
                         for frame, frame_kicks in KICKS.items())
        harness = folder / "harness.cs"
        harness.write_text(
            "using System; using System.Linq;\npublic static class Harness { public static void Main() {"
            f" Program.Build(); for (int frame = 1; frame <= {FRAMES}; frame++) {{ {calls} Program.Step();"
            " Console.WriteLine(string.Join(\" \", Program.Points.Select(p => ShortestText.Format(p.X) + \" \""
            " + ShortestText.Format(p.Y)))); } } }\n")
        exe = folder / "kicked.exe"
        subprocess.run(["mcs", "-nologo", "-r:System.Numerics", "-r:System.Core", "-main:Harness", f"-out:{exe}",
                        str(path), str(harness)], check=True, capture_output=True, text=True)
        command = ["mono", str(exe)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


@pytest.mark.parametrize("fmt", language_params())
@pytest.mark.parametrize("case", KICK_CASES)
def test_kicks_in_the_program_equal_world_kick_bit_for_bit(fmt, case, tmp_path):
    scene, overrides = KICK_CASES[case]
    params = params_of(scene, overrides)
    lines = kicked_output(fmt, export(scene, params, fmt), tmp_path)
    expected = world_frames_kicked(scene, params)
    assert expected != world_frames(scene, params)  # the kicks change the run
    assert len(lines) == FRAMES
    for frame, (line, values) in enumerate(zip(lines, expected), start=1):
        assert [float(t) for t in line.split(" ")] == values, f"frame {frame} differs"

