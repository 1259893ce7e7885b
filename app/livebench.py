"""Measure the installed app as a user runs it: in tmux, at a terminal size,
for some seconds; print the process's CPU (all its threads) and the fps and
real-time factor its readout showed.

    python -m app.livebench [--scene cloth] [--world 40x20] [--size 100x30]
                            [--compare NAME=VALUE ...] [--seconds 20] [--warmup 3]
                            [--keys KEY ...] [--every S] [--series] [--busy N]
                            [--latency KEY=TEXT ...] [--repeat N]

`--compare` starts the app in compare mode (the command line's own option),
so the measurement is of compare mode itself and not of the change into it;
`--keys c` measures the change (`--series` prints every fps sample, the
first ones after the keys being the change). A scene at rest paints
nothing (the canvas repaints only rows that change): `--keys Right Left
--every 1` presses one of the keys a second, in turn, through the whole
measurement, so the cloth keeps swinging and every frame is painted.

The CPU share comes from /proc/PID/stat (user + system clock ticks over the
wall time), so it is meaningful on a shared machine; the load average is
printed beside it, since other processes still slow this one. `--busy N`
runs N processes that only spin alongside, for a load that can be repeated.

`--latency space=PAUSED` measures a key instead: it sends the key, polls
the screen until the text appears, and prints the milliseconds; beside
them, when the bytes bearing the text reached tmux (tmux's `pipe-pane`
copies what it reads from the app), so what is the app's own time (until
it has written the change) and what is tmux's (taking the bytes in). The
key is pressed again to go back (unmeasured), `--repeat` times.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import time
import uuid
from pathlib import Path

COMMAND = Path(sys.executable).parent / "verlet-tui"
ENV = {key: value for key, value in os.environ.items() if key not in ("COLUMNS", "LINES")}
TICKS = os.sysconf("SC_CLK_TCK")


def _cpu_ticks(pid: int) -> int:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime + stime, all threads


# Run by tmux's pipe-pane: the monotonic time of each read from the app that
# completes the text argv[2], a line each to the file argv[1].
_STAMPER = """
import os, sys, time
text, out, tail = sys.argv[2].encode(), open(sys.argv[1], "w", buffering=1), b""
while data := os.read(0, 1 << 20):
    if text in tail + data:
        print(time.monotonic(), file=out)
    tail = (tail + data)[-len(text):]
"""


class _Tmux:
    """The app in a tmux server of its own."""

    def __init__(self, command: list[str], size: str) -> None:
        self.socket, self.session = f"livebench-{uuid.uuid4().hex[:8]}", "bench"
        cols, rows = size.split("x")
        self("new-session", "-d", "-x", cols, "-y", rows, "-s", self.session, shlex.join(command))

    def __call__(self, *args: str) -> str:
        return subprocess.run(["tmux", "-L", self.socket, *args], check=True, capture_output=True,
                              text=True, env=ENV).stdout

    def screen(self) -> str:
        return self("capture-pane", "-p", "-t", self.session)

    def keys(self, *keys: str) -> None:
        self("send-keys", "-t", self.session, *keys)

    def close(self) -> None:
        subprocess.run(["tmux", "-L", self.socket, "kill-server"], capture_output=True)


def _app_pid(tmux: _Tmux) -> int:
    """The Python process of the app: the pane's process or its child."""
    pane = int(tmux("display", "-p", "-t", tmux.session, "#{pane_pid}"))
    for _ in range(50):
        children = Path(f"/proc/{pane}/task/{pane}/children").read_text().split()
        if "verlet-tui" in Path(f"/proc/{pane}/cmdline").read_text() and not children:
            return pane
        if children:
            return int(children[0])
        time.sleep(0.1)
    return pane


def _wait_for(tmux: _Tmux, shown: bool, text: str, timeout: float = 10.0) -> float | None:
    """Poll the screen until `text` is (or is no longer) on it; the time then."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if (text in tmux.screen()) == shown:
            return time.monotonic()
        time.sleep(0.005)
    return None


def key_latency(tmux: _Tmux, key: str, text: str, repeat: int) -> list[tuple[float | None, float | None]]:
    """(ms until `text` was on the screen, ms until tmux had read it from the
    app) after `key`, `repeat` times; None where it never came."""
    stamps = Path(f"/tmp/livebench-{uuid.uuid4().hex[:8]}.times")
    tmux("pipe-pane", "-t", tmux.session, shlex.join([sys.executable, "-c", _STAMPER, str(stamps), text]))
    results = []
    try:
        for _ in range(repeat):
            time.sleep(0.5)  # a few frames, painted as usual
            if _wait_for(tmux, False, text) is None:
                print(f"{text!r} still on the screen 10 s after {key}: {key} again", file=sys.stderr)
                tmux.keys(key)
                continue
            pressed = time.monotonic()
            tmux.keys(key)
            on_screen = _wait_for(tmux, True, text)
            time.sleep(0.2)  # the stamper's line
            read = [float(line) for line in stamps.read_text().split() if float(line) > pressed]
            results.append(((on_screen - pressed) * 1000 if on_screen else None,
                            (read[0] - pressed) * 1000 if read else None))
            time.sleep(0.3)
            tmux.keys(key)  # back, for the next time
    finally:
        tmux("pipe-pane", "-t", tmux.session)
        stamps.unlink(missing_ok=True)
    return results


def _command(scene: str, world: str, compare: list[str]) -> list[str]:
    command = [str(COMMAND), "--scene", scene, "--world", world]
    for change in compare:
        command += ["--compare", change]
    return command


def latencies(scene: str, world: str, size: str, warmup: float, pairs: list[tuple[str, str]],
              repeat: int, compare: list[str] = ()) -> dict[tuple[str, str], list]:
    """`key_latency` of each (key, text) in turn, in one run of the app."""
    tmux = _Tmux(_command(scene, world, compare), size)
    try:
        _wait_for(tmux, True, "fps", timeout=60)
        time.sleep(warmup)
        return {pair: key_latency(tmux, *pair, repeat) for pair in pairs}
    finally:
        tmux.close()


def measure(scene: str, world: str, size: str, seconds: float, warmup: float,
            keys: list[str], compare: list[str] = (), every: float | None = None) -> dict:
    """The CPU and the readout's fps over `seconds` after `warmup`; the keys
    pressed after the warm-up, or with `every`, one every so many seconds in
    turn from then on."""
    tmux = _Tmux(_command(scene, world, compare), size)
    try:
        pid = _app_pid(tmux)
        time.sleep(warmup)
        if every is None:
            for key in keys:
                tmux.keys(key)
        fps, factors = [], []
        start_ticks, start = _cpu_ticks(pid), time.monotonic()
        pressed = 0
        while time.monotonic() - start < seconds:
            if every is not None and keys and time.monotonic() - start >= pressed * every:
                tmux.keys(keys[pressed % len(keys)])
                pressed += 1
            time.sleep(0.5 if every is None else min(0.5, every))
            screen = tmux.screen()
            shown = re.search(r"(\d+) fps(?: ×(\d\.\d\d))?", screen)
            if shown:
                fps.append(int(shown.group(1)))
                factors.append(float(shown.group(2) or 1.0))
        cpu = (_cpu_ticks(pid) - start_ticks) / TICKS / (time.monotonic() - start) * 100
    finally:
        tmux.close()
    return {"cpu": cpu, "fps": fps, "factors": factors}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m app.livebench", description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="cloth")
    parser.add_argument("--world", default="40x20")
    parser.add_argument("--size", default="100x30", help="terminal COLSxROWS (default 100x30)")
    parser.add_argument("--compare", action="append", default=[], metavar="NAME=VALUE",
                        help="start in compare mode, B = A plus this change (repeatable)")
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--warmup", type=float, default=3.0)
    parser.add_argument("--keys", nargs="*", default=[], help="tmux keys to send after the warm-up")
    parser.add_argument("--every", type=float, metavar="S",
                        help="press one of the --keys every S seconds, in turn, while measuring")
    parser.add_argument("--series", action="store_true", help="print every fps sample (two a second)")
    parser.add_argument("--busy", type=int, default=0, help="processes that spin alongside, for a load")
    parser.add_argument("--latency", action="append", default=[], metavar="KEY=TEXT",
                        help="measure how long KEY takes to show TEXT (repeatable), instead of the fps")
    parser.add_argument("--repeat", type=int, default=5, help="presses of each --latency key (default 5)")
    args = parser.parse_args(argv)
    if shutil.which("tmux") is None:
        parser.error("needs tmux")
    if args.every is not None and (args.every <= 0 or not args.keys):
        parser.error("--every takes a number of seconds above 0, and --keys to press")
    pairs = [tuple(pair.split("=", 1)) for pair in args.latency]
    if any(len(pair) != 2 or not all(pair) for pair in pairs):
        parser.error("--latency takes KEY=TEXT, a tmux key name and the text it shows, e.g. space=PAUSED")
    spinners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.busy)]
    try:
        if pairs:
            result = latencies(args.scene, args.world, args.size, args.warmup, pairs, args.repeat, args.compare)
        else:
            result = measure(args.scene, args.world, args.size, args.seconds, args.warmup, args.keys,
                             args.compare, args.every)
        load = os.getloadavg()
    finally:
        for spinner in spinners:
            spinner.kill()
            spinner.wait()
    mode = "".join(f" --compare {change}" for change in args.compare)
    if args.every is not None:
        mode += f", {' '.join(args.keys)} every {args.every:g} s"
    where = f"{args.scene} --world {args.world}{mode} in tmux {args.size}"
    load_text = (f"(load average {load[0]:.2f} {load[1]:.2f}, {os.cpu_count()} cores"
                 f"{f', {args.busy} busy' if args.busy else ''})")
    if pairs:
        print(where, load_text)
        for (key, text), times in result.items():
            print(f"{key} → {text}: {_times([screen for screen, _ in times])} on the screen, "
                  f"{_times([read for _, read in times])} read by tmux")
        return
    fps, factors = result["fps"], result["factors"]
    shown = (f"fps min {min(fps)} mean {sum(fps) / len(fps):.1f}, real-time factor min {min(factors):.2f}"
             if fps else "no fps shown (paused?)")
    print(f"{where}, {args.seconds:.0f} s: CPU {result['cpu']:.1f}% of one core, {shown}  {load_text}")
    if args.series:
        print("fps samples:", " ".join(map(str, fps)))


def _times(ms: list[float | None]) -> str:
    """"40, 52, 61 ms (median 52)"; a dash for a time that never came."""
    done = [value for value in ms if value is not None]
    listed = ", ".join("–" if value is None else f"{value:.0f}" for value in ms)
    return f"{listed} ms (median {statistics.median(done):.0f})" if done else f"{listed} ms"


if __name__ == "__main__":
    main()
