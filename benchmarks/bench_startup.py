"""How fast the package answers: ``import auvtrack``, ``auvtrack --help``, ``auvtrack check``.

Run by hand (not in CI):
``python benchmarks/bench_startup.py [--repeats N] [--before SRC]``.

Starts each command as a fresh Python process, ``--repeats`` times (default 5) in turn, and
prints the best wall time of each beside the reference ``python -c pass`` (the interpreter's
own start-up, which no change to the package can remove), with the targets of issue 20
(``import auvtrack`` <= 0.3 s, ``auvtrack --help`` <= 0.4 s). ``--before SRC`` puts another
checkout's ``src`` folder (e.g. the main branch's) in a second column, measured in the same
rounds, so before and after share the machine's load. Then, for the package as measured, which
heavy modules ``import auvtrack`` and ``auvtrack --help`` loaded (none is the goal).

``auvtrack check`` runs with a fresh, empty numba cache folder: a compile would show as seconds.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"

COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "import auvtrack": ["-c", "import auvtrack"],
    "auvtrack --help": ["-c", "from auvtrack.cli import main; main(['--help'])"],
    "auvtrack check": ["-c", "from auvtrack.cli import main; main(['check'])"],
}
"""What is timed: arguments of the Python interpreter (the ``auvtrack`` script calls main)."""

TARGETS = {"import auvtrack": 0.3, "auvtrack --help": 0.4}
"""Issue 20's targets, wall seconds on 2 cores."""

HEAVY = ("numba", "numpy", "scipy", "matplotlib", "pandas", "pydantic", "typer", "rich")


def _env(src: Path, cache: str) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(src)
    env["XDG_CACHE_HOME"] = cache  # `check` must not find compiled code to load
    env.pop("NUMBA_CACHE_DIR", None)
    return env


def wall(args: list[str], env: dict[str, str]) -> float:
    """Wall seconds of one fresh interpreter running ``args``."""
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, *args],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=False,
    )
    return time.perf_counter() - start


def loaded(args: list[str], env: dict[str, str]) -> list[str]:
    """The heavy top-level modules imported once ``args`` (``-c CODE``) has run."""
    probe = (
        f"{args[1]}\nimport sys\n"
        f"print(*sorted({{m.split('.')[0] for m in sys.modules}} & {set(HEAVY)!r}))"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=False
    )
    lines = out.stdout.strip().splitlines()
    return lines[-1].split() if lines else []


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--before", type=Path, default=None, help="another checkout's src folder")
    opts = ap.parse_args()
    trees = {"after": SRC} if opts.before is None else {"before": opts.before, "after": SRC}
    with tempfile.TemporaryDirectory() as cache:
        envs = {label: _env(src, cache) for label, src in trees.items()}
        best = {(label, name): float("inf") for label in trees for name in COMMANDS}
        for _ in range(opts.repeats):  # rounds: every command once per round, in turn
            for name, args in COMMANDS.items():
                for label, env in envs.items():
                    best[label, name] = min(best[label, name], wall(args, env))
        heads = "".join(f"{label:>10}" for label in trees)
        print(f"best of {opts.repeats}, wall seconds ({os.cpu_count()} CPUs)")
        print(f"{'command':<18}{heads}{'target':>10}")
        for name in COMMANDS:
            cells = "".join(f"{best[label, name]:>10.3f}" for label in trees)
            target = f"<= {TARGETS[name]:g}" if name in TARGETS else ""
            print(f"{name:<18}{cells}{target:>10}")
        ref = {label: best[label, "python -c pass"] for label in trees}
        print("minus the interpreter's start-up (python -c pass):")
        for name in list(COMMANDS)[1:]:
            cells = "".join(f"{best[label, name] - ref[label]:>10.3f}" for label in trees)
            print(f"{name:<18}{cells}")
        for name in ("import auvtrack", "auvtrack --help"):
            mods = loaded(COMMANDS[name], envs["after"])
            print(f"{name} loads: {', '.join(mods) if mods else 'none of ' + ', '.join(HEAVY)}")


if __name__ == "__main__":
    main()
