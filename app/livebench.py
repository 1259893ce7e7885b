"""Measure the installed app as a user runs it: in tmux, at a terminal size,
for some seconds; print the process's CPU (all its threads) and the fps and
real-time factor its readout showed.

    python -m app.livebench [--scene cloth] [--world 40x20] [--size 100x30]
                            [--compare NAME=VALUE ...] [--seconds 20] [--warmup 3]
                            [--keys KEY ...] [--series] [--busy N]

`--compare` starts the app in compare mode (the command line's own option),
so the measurement is of compare mode itself and not of the change into it;
`--keys c` measures the change (`--series` prints every fps sample, the
first ones after the keys being the change).

The CPU share comes from /proc/PID/stat (user + system clock ticks over the
wall time), so it is meaningful on a shared machine; the load average is
printed beside it, since other processes still slow this one. `--busy N`
runs N processes that only spin alongside, for a load that can be repeated.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import shutil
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


def _app_pid(socket: str, session: str) -> int:
    """The Python process of the app: the pane's process or its child."""
    pane = int(subprocess.run(["tmux", "-L", socket, "display", "-p", "-t", session, "#{pane_pid}"],
                              check=True, capture_output=True, text=True).stdout)
    for _ in range(50):
        children = Path(f"/proc/{pane}/task/{pane}/children").read_text().split()
        if "verlet-tui" in Path(f"/proc/{pane}/cmdline").read_text() and not children:
            return pane
        if children:
            return int(children[0])
        time.sleep(0.1)
    return pane


def measure(scene: str, world: str, size: str, seconds: float, warmup: float,
            keys: list[str], compare: list[str] = ()) -> dict:
    socket, session = f"livebench-{uuid.uuid4().hex[:8]}", "bench"
    cols, rows = size.split("x")
    command = [str(COMMAND), "--scene", scene, "--world", world]
    for change in compare:
        command += ["--compare", change]
    subprocess.run(["tmux", "-L", socket, "new-session", "-d", "-x", cols, "-y", rows, "-s", session,
                    shlex.join(command)], check=True, env=ENV)
    try:
        pid = _app_pid(socket, session)
        time.sleep(warmup)
        for key in keys:
            subprocess.run(["tmux", "-L", socket, "send-keys", "-t", session, key], check=True)
        fps, factors = [], []
        start_ticks, start = _cpu_ticks(pid), time.monotonic()
        while time.monotonic() - start < seconds:
            time.sleep(0.5)
            screen = subprocess.run(["tmux", "-L", socket, "capture-pane", "-p", "-t", session],
                                    check=True, capture_output=True, text=True).stdout
            shown = re.search(r"(\d+) fps(?: ×(\d\.\d\d))?", screen)
            if shown:
                fps.append(int(shown.group(1)))
                factors.append(float(shown.group(2) or 1.0))
        cpu = (_cpu_ticks(pid) - start_ticks) / TICKS / (time.monotonic() - start) * 100
    finally:
        subprocess.run(["tmux", "-L", socket, "kill-server"], capture_output=True)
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
    parser.add_argument("--series", action="store_true", help="print every fps sample (two a second)")
    parser.add_argument("--busy", type=int, default=0, help="processes that spin alongside, for a load")
    args = parser.parse_args(argv)
    if shutil.which("tmux") is None:
        parser.error("needs tmux")
    spinners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.busy)]
    try:
        result = measure(args.scene, args.world, args.size, args.seconds, args.warmup, args.keys, args.compare)
        load = os.getloadavg()
    finally:
        for spinner in spinners:
            spinner.kill()
            spinner.wait()
    fps, factors = result["fps"], result["factors"]
    shown = (f"fps min {min(fps)} mean {sum(fps) / len(fps):.1f}, real-time factor min {min(factors):.2f}"
             if fps else "no fps shown (paused?)")
    mode = "".join(f" --compare {change}" for change in args.compare)
    print(f"{args.scene} --world {args.world}{mode} in tmux {args.size}, {args.seconds:.0f} s: "
          f"CPU {result['cpu']:.1f}% of one core, {shown}  (load average {load[0]:.2f} {load[1]:.2f}, "
          f"{os.cpu_count()} cores{f', {args.busy} busy' if args.busy else ''})")
    if args.series:
        print("fps samples:", " ".join(map(str, fps)))


if __name__ == "__main__":
    main()
