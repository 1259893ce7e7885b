"""The command line: `verlet-tui [options]` runs the app, `verlet-tui record`
writes SVG screenshots headless, `verlet-tui serve` runs it in web pages. One
flag per row of the parameter table.

Bad input ends with one line on stderr naming the flag and what is allowed,
and exit status 2.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from physics import PARAM_SPECS, SCENES, SPECS_BY_NAME, ParamSpec, unknown_name

from . import presets, replay
from .export import FORMATS, ExportError, export
from .inputs import SCENE_KEYS_TEXT, InputError, Stamped
from .launch import FRAME_RATE, ZOOMS, Launch, UsageError
from .progress import INTERRUPTED_STATUS, LongRun
from .render import STYLES
from .session import Session


class _Parser(argparse.ArgumentParser):
    # Text printed after the help, made only when help is asked for.
    more_help: Callable[[], str] | None = None

    def error(self, message: str) -> NoReturn:
        raise UsageError(message)

    def format_help(self) -> str:
        text = super().format_help()
        return text + "\n" + self.more_help() if self.more_help else text

    def parse_known_args(self, args=None, namespace=None):
        args = sys.argv[1:] if args is None else list(args)
        return super().parse_known_args(self._glue_dash_values(_dashed(args)), namespace)

    def _glue_dash_values(self, args: list[str]) -> list[str]:
        """`--damping -inf` as `--damping=-inf`: argparse takes a value that starts
        with a dash ('-inf', '-40x20', '-1:right') for an unknown flag and answers
        "expected one argument" instead of the value's own message."""
        options = self._option_string_actions
        glued: list[str] = []
        for arg in args:
            action = options.get(glued[-1]) if glued else None
            if (action is not None and action.nargs is None and arg.startswith("-")
                    and arg != "--" and arg not in options):
                glued[-1] = f"{glued[-1]}={arg}"
            else:
                glued.append(arg)
        return glued


def _number_parser(spec: ParamSpec):
    def parse(text: str) -> float | int:
        try:
            return spec.read(text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    parse.__name__ = spec.name  # argparse names the type in some messages
    return parse


def _size_parser(largest: tuple[int, int], example: str, smallest: tuple[int, int] | None = None):
    """A COLSxROWS type; without `smallest`, a size too small is left to a
    later check that knows the least it can be."""
    def parse(text: str) -> tuple[int, int]:
        try:
            cols, rows = (int(part) for part in text.lower().split("x"))
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be COLSxROWS such as {example}, got {text!r}") from None
        least = smallest or (-math.inf, -math.inf)
        if not (least[0] <= cols <= largest[0] and least[1] <= rows <= largest[1]):
            allowed = f"from {least[0]}x{least[1]} to" if smallest else "at most"
            raise argparse.ArgumentTypeError(f"must be {allowed} {largest[0]}x{largest[1]}, got {text!r}")
        return cols, rows

    return parse


def _folder(text: str) -> Path:
    """A folder to write into, made when missing; a file of that name is
    refused up front rather than when the first file is written."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a file, not a folder")
    return path


# The scenes are laid out for at least the original's 40×20 view. A terminal
# too small for the world is refused with the size that world needs (record).
_world_size = _size_parser((400, 200), "40x20", smallest=(40, 20))
_terminal_size = _size_parser((1000, 500), "100x30")


# A record of MAX_FRAMES takes a few minutes headless (about 1.2 ms a cloth
# frame, plus 30 ms for each SVG written); more is almost surely a typo.
MAX_FRAMES = 100_000
# The README and the app call the file a preset: a newcomer's --preset was
# refused as a subcommand ("invalid choice: 'x.toml'").
PRESET_FLAGS = ("--params", "--preset")
COMPARE_PRESET_FLAGS = ("--compare-params", "--compare-preset")
# As argparse names a flag of two names in its own refusals.
PRESET_NAME, COMPARE_PRESET_NAME = "/".join(PRESET_FLAGS), "/".join(COMPARE_PRESET_FLAGS)


def _frame_count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 1 <= value <= MAX_FRAMES:
        raise argparse.ArgumentTypeError(f"must be a whole number from 1 to {MAX_FRAMES}, got {text!r}")
    return value


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port number from 1 to 65535, got {text!r}")
    return value


def flag(spec: ParamSpec) -> str:
    return "--" + spec.name.replace("_", "-")


# A parameter's flag as presets and --compare spell its name, and as typed.
_UNDERSCORED = {"--" + spec.name: flag(spec) for spec in PARAM_SPECS if "_" in spec.name}


def _dashed(args: list[str]) -> list[str]:
    """`--self_collision 1` as `--self-collision 1`: taken for a subcommand, it
    was "invalid choice: '1'". (As a second, hidden flag, `--self` was
    ambiguous between the two spellings of one.)"""
    dashed = []
    for arg in args:
        name, equals, value = arg.partition("=")
        dashed.append(_UNDERSCORED[name] + equals + value if name in _UNDERSCORED else arg)
    return dashed


def _add_common(parser: argparse.ArgumentParser, defaults: bool = True, style: bool = True) -> None:
    """The options of the app and its subcommands. The subcommands' copies get no
    defaults, or they would overwrite what was given before `record`. `export`
    draws nothing, so it takes no --style."""

    def default(value: Any) -> Any:
        return value if defaults else argparse.SUPPRESS

    parser.add_argument("--scene", choices=list(SCENES), default=default(None),
                        help="the scene. " + " ".join(f"{n}: {s.description}." for n, s in SCENES.items()))
    if style:
        parser.add_argument("--style", choices=STYLES, default=default(None),
                            help=f"canvas style: {', '.join(STYLES)} (default {STYLES[0]})")
    parser.add_argument("--world", type=_world_size, default=default((40, 20)), metavar="WxH",
                        help="world size in cells, 40x20 (the original's view, the default) or larger")
    parser.add_argument(*PRESET_FLAGS, type=Path, default=default(None), metavar="FILE.toml",
                        help="preset file: a scene and any parameters")
    group = parser.add_argument_group("parameters (the scene's recommendations apply to any not given)")
    for spec in PARAM_SPECS:
        group.add_argument(flag(spec), dest=spec.name, type=_number_parser(spec), metavar="X",
                           default=default(None),
                           help=f"{spec.help} [{spec.describe_range()}, default {spec.format(spec.default)}]")


def _compare_change(text: str) -> tuple[str, float | int]:
    name, equals, value_text = text.partition("=")
    name = name.strip().replace("-", "_")
    spec = SPECS_BY_NAME.get(name)
    if not equals:
        raise argparse.ArgumentTypeError(
            f"must be NAME=VALUE with NAME one of {', '.join(SPECS_BY_NAME)}, such as damping=0.95; got {text!r}")
    if spec is None:
        raise argparse.ArgumentTypeError(unknown_name(name))
    try:
        return name, _number_parser(spec)(value_text.strip())
    except argparse.ArgumentTypeError as error:
        raise argparse.ArgumentTypeError(f"{name} {error}") from None


def _add_compare(parser: argparse.ArgumentParser, defaults: bool = True) -> None:
    """Compare mode from the start, for the app and `record`."""
    parser.add_argument("--compare", action="append", type=_compare_change,
                        default=[] if defaults else argparse.SUPPRESS, metavar="NAME=VALUE",
                        help="start in compare mode, world B being A with this change (repeatable)")
    parser.add_argument(*COMPARE_PRESET_FLAGS, type=Path, default=None if defaults else argparse.SUPPRESS,
                        metavar="FILE.toml", help="start in compare mode, world B taking a preset's parameters")


def _add_inputs(parser: argparse.ArgumentParser, defaults: bool = True) -> None:
    """Replaying an inputs file, for the app, `record` and `sweep`."""
    parser.add_argument("--inputs", type=Path, default=None if defaults else argparse.SUPPRESS, metavar="FILE",
                        help="replay the inputs recorded in FILE (see --record-inputs)")
    parser.add_argument("--inputs-only", action="store_true", default=False if defaults else argparse.SUPPRESS,
                        help="replay only the physical inputs (kicks, drags, pins, restarts, scenes, pauses) "
                             "under the parameters given here, not the recorded parameter changes")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="verlet-tui", description="A Verlet / position-based-dynamics sandbox in the terminal.")
    parser.more_help = _keys_help
    _add_common(parser)
    _add_compare(parser)
    _add_inputs(parser)
    parser.add_argument("--record-inputs", type=Path, default=None, metavar="FILE",
                        help="write every input to FILE when the app quits (the palette saves them at any time)")
    _add_screenshot_dir(parser, Path("screenshots"))
    commands = parser.add_subparsers(dest="command", metavar="{record,sweep,export,serve}")
    record = commands.add_parser("record", help="run the app headless and write SVG screenshots")
    _add_common(record, defaults=False)
    _add_compare(record, defaults=False)
    _add_inputs(record, defaults=False)
    record.add_argument("--frames", type=_frame_count, required=True, metavar="N",
                        help=f"frames to step, at most {MAX_FRAMES}")
    record.add_argument("--every", type=_frame_count, default=1, metavar="K",
                        help="write every K-th frame (default 1), at most --frames")
    record.add_argument("--out", type=_folder, required=True, metavar="DIR", help="folder for the SVGs")
    record.add_argument("--keys", default="", metavar="FRAME:KEY,...",
                        help="keys to press before given frames, e.g. '10:right,40:space'")
    record.add_argument("--flipbook", action="store_true",
                        help="also write one animated SVG of all the frames, at real-time speed")
    record.add_argument("--size", type=_terminal_size, default=None, metavar="COLSxROWS",
                        help="terminal size of the screenshots (default: what the world needs, 80x24 for 40x20)")
    record.add_argument("--zoom", choices=ZOOMS, default="1:1",
                        help="on a --size larger than needed: the picture scaled to fit the canvas, "
                             "or the world's own size, centred (default 1:1; the app starts at fit)")
    sweep = commands.add_parser("sweep", help="run every combination of a few parameter values headless "
                                              "and draw them on one SVG sheet")
    _add_common(sweep, defaults=False)
    _add_inputs(sweep, defaults=False)
    sweep.add_argument("--vary", action="append", default=[], required=True, metavar="NAME=V1,V2,...",
                       help="a parameter and its values (repeatable; the first heads the rows, "
                            "the others the columns; at most 36 combinations)")
    sweep.add_argument("--frames", type=_frame_count, required=True, metavar="N",
                       help=f"frames to step, at most {MAX_FRAMES}")
    sweep.add_argument("--every", type=_frame_count, default=None, metavar="K",
                       help="show a strip of every K-th frame (default: frame N alone)")
    sweep.add_argument("--out", type=Path, required=True, metavar="SHEET.svg", help="the SVG sheet to write")
    sweep.add_argument("--keys", default="", metavar="FRAME:KEY,...",
                       help="keys pressed before given frames in every combination, e.g. '10:right,40:r' "
                            f"(left, right, up, r, {SCENE_KEYS_TEXT.replace(' ', ', ')})")
    sweep.add_argument("--csv", type=Path, default=None, metavar="FILE",
                       help="also write every combination's metrics, frame by frame")
    export = commands.add_parser("export", help="write the scene with these parameters as a standalone program")
    _add_common(export, defaults=False, style=False)
    export.add_argument("--format", required=True, choices=list(FORMATS),
                        help="the program's language: " + ", ".join(FORMATS))
    export.add_argument("--out", type=Path, default=None, metavar="FILE",
                        help="file to write (default: standard output)")
    serve = commands.add_parser("serve", help="serve the app in web pages, one app per browser tab "
                                              "(needs the 'web' extra)")
    _add_common(serve, defaults=False)
    _add_compare(serve, defaults=False)
    _add_screenshot_dir(serve, argparse.SUPPRESS)
    serve.add_argument("--host", default="127.0.0.1",
                       help="address to listen on (default 127.0.0.1: this machine only; "
                            "any other lets whoever reaches it use the app)")
    serve.add_argument("--port", type=_port, default=8000, help="port to listen on (default 8000)")
    return parser


def _add_screenshot_dir(parser: argparse.ArgumentParser, default: Any) -> None:
    parser.add_argument("--screenshot-dir", type=_folder, default=default, metavar="DIR",
                        help="where 's' saves SVG screenshots (default ./screenshots)")


def _keys_help() -> str:
    """The app's keys and mouse actions, from its bindings (as its `?` screen)."""
    from .tui import help_owners
    from .widgets.help_screen import help_text

    return "keys and mouse in the app (? shows them there too):\n\n" + help_text(help_owners())


def resolve(args: argparse.Namespace) -> Launch:
    """Layer the preset file under the flags; raise UsageError on a bad preset."""
    scene, overrides, style = "square", {}, STYLES[0]
    if args.params is not None:
        try:
            preset = presets.load(args.params)
        except presets.PresetError as error:
            raise UsageError(f"argument {PRESET_NAME}: {error}") from None
        scene = preset.scene or scene
        style = preset.style or style
        overrides.update(preset.params)
    overrides.update({spec.name: getattr(args, spec.name) for spec in PARAM_SPECS
                      if getattr(args, spec.name) is not None})
    scene = args.scene or scene
    return Launch(scene, overrides, args.style or style, args.world,
                  zoom=getattr(args, "zoom", ZOOMS[0]), compare=_compare(args, scene))


def _compare(args: argparse.Namespace, scene: str) -> dict[str, float | int] | None:
    """World B's changes on top of A's parameters, or None for one world."""
    if args.compare_params is None and not args.compare:
        return None
    changes: dict[str, float | int] = {}
    if args.compare_params is not None:
        try:
            preset = presets.load(args.compare_params)
        except presets.PresetError as error:
            raise UsageError(f"argument {COMPARE_PRESET_NAME}: {error}") from None
        if preset.scene not in (None, scene):
            raise UsageError(f"argument {COMPARE_PRESET_NAME}: {args.compare_params} is for the {preset.scene} "
                             f"scene, and world A shows {scene}: A and B show one scene")
        changes.update(preset.params)
    names = [name for name, _ in args.compare or ()]
    for name in names:
        if names.count(name) > 1:
            raise UsageError(f"argument --compare: {name} is given twice; B takes one value of each parameter")
    changes.update(args.compare or ())
    return changes


def _replayed(args: argparse.Namespace, launch: Launch) -> list[Stamped]:
    """The inputs file's inputs (`--inputs`), or none; UsageError names a bad line."""
    if args.inputs is None:
        if args.inputs_only:
            raise UsageError("argument --inputs-only: needs --inputs FILE, the inputs to replay")
        return []
    try:
        return replay.load(args.inputs, args.inputs_only, comparing=launch.compare is not None)
    except InputError as error:
        raise UsageError(f"argument --inputs: {error}") from None


def launch_flags(launch: Launch, screenshot_dir: Path) -> list[str]:
    """The flags that ask for this launch again, for app processes started
    elsewhere. The screenshot folder is made absolute so it cannot drift."""
    flags = ["--scene", launch.scene, "--style", launch.style,
             "--world", "{}x{}".format(*launch.world_size), "--screenshot-dir", str(screenshot_dir.resolve())]
    for name, value in launch.overrides.items():
        flags += [flag(SPECS_BY_NAME[name]), repr(value)]
    for name, value in (launch.compare or {}).items():
        flags += ["--compare", f"{name}={value!r}"]
    return flags


def main(argv: Sequence[str] | None = None) -> None:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        launch = resolve(args)
        if args.command is not None:
            SUBCOMMANDS[args.command](args, launch)
            return
        inputs = _replayed(args, launch)
        if args.record_inputs is not None:
            _make_room(args.record_inputs, "--record-inputs")
    except UsageError as error:
        _fail(parser, str(error))
    _run_app(launch, args.screenshot_dir, inputs, args.record_inputs)


def _record(args: argparse.Namespace, launch: Launch) -> None:
    from .recorder import parse_keys, record, write_flipbook

    keys = parse_keys(args.keys, args.frames)
    inputs = _replayed(args, launch)
    if args.every > args.frames:
        raise UsageError(f"argument --every: must be at most --frames ({args.frames}), "
                         f"got {args.every}: nothing would be written")
    written: list[Path] = []
    with LongRun(args.frames, f"recording {launch.scene}") as run:
        record(launch, args.frames, args.every, args.out, keys, args.size, written=written, stepped=run.advance,
               inputs=inputs)
    if run.interrupted:
        _stopped(run, written, args.out)
    if args.flipbook:
        written.append(write_flipbook(written, args.every / FRAME_RATE))
    for path in written:
        print(path)


def _sweep(args: argparse.Namespace, launch: Launch) -> None:
    from . import sweep

    if launch.compare is not None:
        raise UsageError("argument --compare: a sweep compares the combinations of its --vary values; "
                         "compare mode is for the app and record")
    inputs = sorted([*sweep.key_inputs(args.keys, args.frames), *sweep.sweep_inputs(_replayed(args, launch))],
                    key=lambda stamped: stamped.frame)
    plan = sweep.Sweep(launch, tuple(sweep.parse_vary(text) for text in args.vary), args.frames, args.every,
                       tuple(inputs))
    for path, name in [(args.out, "--out")] + ([(args.csv, "--csv")] if args.csv else []):
        _make_room(path, name)
    combinations = len(plan.combinations())
    with LongRun(combinations * plan.frames, f"sweeping {combinations} combinations") as run:
        results = sweep.run(plan, stepped=run.advance)
    if run.interrupted:
        print(f"verlet-tui: stopped at {run.done} of {run.total} frames: no sheet written", file=sys.stderr)
        raise SystemExit(INTERRUPTED_STATUS)
    _write(args.out, "--out", sweep.sheet_svg(plan, results))
    print(args.out)
    if args.csv:
        _write(args.csv, "--csv", "\n".join(sweep.csv_lines(plan, results)) + "\n")
        print(args.csv)


def _make_room(path: Path, name: str) -> None:
    """Make the folders an output file goes in, as `--screenshot-dir` and
    record's `--out` are made, so that every command treats a new folder
    alike; a folder where the file should be is refused."""
    if path.is_dir():
        raise UsageError(f"argument {name}: cannot write {path}: it is a folder")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"argument {name}: cannot create {path.parent}: {error.strerror or error}") from None


def _write(path: Path, name: str, text: str) -> None:
    _make_room(path, name)
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as error:
        raise UsageError(f"argument {name}: cannot write {path}: {error.strerror or error}") from None


def _stopped(run: LongRun, written: list[Path], out: Path) -> NoReturn:
    for path in written:
        print(path)
    print(f"verlet-tui: stopped at frame {run.done} of {run.total}: "
          f"kept the {len(written)} SVG files written so far in {out}", file=sys.stderr)
    raise SystemExit(INTERRUPTED_STATUS)


def _export(args: argparse.Namespace, launch: Launch) -> None:
    params = Session(launch.scene, launch.overrides, launch.world_size).params
    try:
        program = export(launch.scene, params, args.format, launch.world_size)
    except ExportError as error:
        raise UsageError(str(error)) from None
    if args.out is None:
        sys.stdout.write(program)
        return
    _write(args.out, "--out", program)
    print(args.out)


def _serve(args: argparse.Namespace, launch: Launch) -> None:
    try:
        _import_serve().serve(_serve_command(launch, args.screenshot_dir), args.host, args.port)
    except KeyboardInterrupt:  # ctrl+c before the server has taken the signals over
        raise SystemExit(INTERRUPTED_STATUS) from None


# What the 'web' extra installs that app.serve imports: without the extra,
# whichever of them app.serve imports first is the one found missing.
WEB_EXTRA_MODULES = frozenset({"textual_serve", "aiohttp", "aiohttp_jinja2", "jinja2"})


def _import_serve():
    try:
        from . import serve
    except ModuleNotFoundError as error:
        if (error.name or "").partition(".")[0] not in WEB_EXTRA_MODULES:
            raise
        raise UsageError("serve needs textual-serve, from the 'web' extra: "
                         "pip install -e '.[web]' (or 'verlet-tui[web]')") from None
    return serve


SUBCOMMANDS = {"record": _record, "sweep": _sweep, "export": _export, "serve": _serve}


def _serve_command(launch: Launch, screenshot_dir: Path) -> list[str]:
    """The command that runs the app for one browser tab, with this interpreter."""
    return [sys.executable, "-m", "app", *launch_flags(launch, screenshot_dir)]


SCREEN_UPDATES_PER_FRAME = 4  # Textual's screen updates a second, per frame a second (see _run_app)


def _run_app(launch: Launch, screenshot_dir: Path, inputs: list[Stamped], record_inputs: Path | None) -> None:
    # Textual repaints at most TEXTUAL_FPS times a second, on its own clock:
    # its update timer, once a repaint comes late, skips to the tick after
    # next, so a frame shown just after a repaint can wait two periods for its
    # own. At twice the frame rate that is a whole frame, and a frame the next
    # replaced before it was painted never reached the screen (compare mode
    # painted 40-50 of 60 a second). Four times keeps the wait within half a
    # frame, and costs nothing extra: Textual repaints only what changed, and
    # its timer sleeps between repaints. Read when Textual is first imported.
    os.environ.setdefault("TEXTUAL_FPS", str(SCREEN_UPDATES_PER_FRAME * FRAME_RATE))
    from .tui import VerletApp

    app = VerletApp(launch, screenshot_dir=screenshot_dir, inputs_path=record_inputs, replay_inputs=inputs)
    app.run()
    if record_inputs is not None:
        try:
            replay.save(record_inputs, app.recording())
        except OSError as error:
            print(f"verlet-tui: could not write the inputs to {record_inputs}: {error.strerror or error}",
                  file=sys.stderr)
            raise SystemExit(1) from None
        print(f"verlet-tui: inputs written to {record_inputs}", file=sys.stderr)


def _fail(parser: argparse.ArgumentParser, message: str) -> NoReturn:
    print(f"{parser.prog}: error: {message}", file=sys.stderr)
    raise SystemExit(2)
