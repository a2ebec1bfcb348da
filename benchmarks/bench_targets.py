"""Issue 20's targets, measured side by side in one run: this source tree and, with
``--before SRC``, another (an older checkout's ``src`` folder) on the same machine.

Run by hand (not in CI): ``python benchmarks/bench_targets.py [--before /path/to/old/src]
[--repeats 3] [--reproduce] [--cold] [--only TEXT]`` (``--only 'auvtrack run'``: the run's
two lines alone).

Every measurement is a fresh process (``python -m auvtrack.cli ...`` or ``python -c``) with
``PYTHONPATH`` set to the tree measured and the JIT cache of that tree warmed by one
unmeasured pass first (``--cold`` adds one compile on an empty cache), so both trees pay
the same process start-up. The trees' measurements alternate round by round and each line
keeps its best, so a load change on a shared machine hits both alike; the load average is
printed before and after. Printed per line: the target, each tree's value and whether this
tree meets it.

Lines: ``import auvtrack``; ``auvtrack --help``; ``auvtrack run`` of the paper scenario with
its figures and with ``--no-figures``; ``simulate()`` warm against the hand-written numba
loop of the same arithmetic (benchmarks/handwritten.py) in one process; a 40-case noisy
``auvtrack sweep -j 2`` against 40 warm ``simulate()`` back to back in one process; with
``--reproduce`` a warm ``auvtrack reproduce`` (wall, and CPU of the command with its worker
processes); with ``--cold`` the PID pair's first run on an empty JIT cache (CPU seconds).
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

HERE = Path(__file__).resolve().parent
SRC = HERE.parent / "src"

LOOP_RATIO = """
import sys, time
sys.path.insert(0, {here!r})
import auvtrack
from handwritten import simulate_handwritten
sc = auvtrack.scenarios.paper()
auvtrack.simulate(auvtrack.scenarios.paper(duration=0.01)); simulate_handwritten(0.01)
lib, hand = [], []
for _ in range({repeats}):  # alternated, best of each
    t = time.perf_counter(); auvtrack.simulate(sc); lib.append(time.perf_counter() - t)
    t = time.perf_counter(); simulate_handwritten(90.0); hand.append(time.perf_counter() - t)
print(min(lib) / min(hand))
"""

BACK_TO_BACK = """
import time, auvtrack
scs = [auvtrack.scenarios.paper(sensor_noise=True, seed=s) for s in range({n})]
auvtrack.simulate(scs[0])
t = time.perf_counter()
for sc in scs:
    auvtrack.simulate(sc)
print(time.perf_counter() - t)
"""


def _env(src: Path, cache: Path) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(src), XDG_CACHE_HOME=str(cache))
    env.pop("NUMBA_CACHE_DIR", None)
    return env


def _wall(cmd: list[str], env: dict[str, str]) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


def _printed(code: str, env: dict[str, str]) -> float:
    out = subprocess.run(
        [sys.executable, "-c", code], check=True, env=env, capture_output=True, text=True
    )
    return float(out.stdout.strip().splitlines()[-1])


def _child_cpu(cmd: list[str], env: dict[str, str]) -> float:
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime


def measurements(
    args, tmp: Path
) -> dict[str, tuple[str, float, Callable[[dict[str, str]], float]]]:
    """{line: (target text, target value, measure(env) -> value)}; lower is better."""
    cli = [sys.executable, "-m", "auvtrack.cli"]
    run_out = str(tmp / "run")
    lines = {
        "import auvtrack [s]": (
            "<= 0.3",
            0.3,
            lambda env: _wall([sys.executable, "-c", "import auvtrack"], env),
        ),
        "auvtrack --help [s]": ("<= 0.4", 0.4, lambda env: _wall([*cli, "--help"], env)),
        "auvtrack run, paper, figures [s]": (
            "<= 2",
            2.0,
            lambda env: _wall([*cli, "run", "--out", run_out], env),
        ),
        "auvtrack run --no-figures [s]": (
            "(no target)",
            float("inf"),
            lambda env: _wall([*cli, "run", "--out", run_out, "--no-figures"], env),
        ),
        "simulate() / hand-written loop": (
            "<= 1.2",
            1.2,
            lambda env: _printed(LOOP_RATIO.format(here=str(HERE), repeats=args.repeats), env),
        ),
        "40-case sweep: back-to-back / sweep": (
            ">= 1.6 (shown inverted: <= 0.625)",
            1 / 1.6,
            lambda env: _sweep_inverse(cli, env, tmp),
        ),
    }
    if args.reproduce:
        # the 70 runs on the default workers (all cores); CPU: the command and its workers
        rep = [*cli, "reproduce", "--out", str(tmp / "rep"), "--no-progress"]
        lines["auvtrack reproduce, warm [s]"] = ("<= 15", 15.0, lambda env: _wall(rep, env))
        lines["auvtrack reproduce, warm, CPU [s]"] = (
            "(no target)",
            float("inf"),
            lambda env: _child_cpu(rep, env),
        )
    return lines


def _sweep_inverse(cli, env, tmp: Path) -> float:
    """Wall of the 40-case sweep command over the wall of 40 warm runs back to back (the
    inverse of the issue's throughput ratio, so that lower is better on every line)."""
    back = _printed(BACK_TO_BACK.format(n=40), env)
    cmd = [*cli, "sweep", "--seeds", "0-39", "--set", "sensor_noise.enabled=true", "-j", "2"]
    sweep = _wall([*cmd, "--out", str(tmp / "sweep")], env)
    return sweep / back


def cold_pid_cpu(env: dict[str, str], tmp: Path) -> float:
    """CPU seconds of a first PID run on an empty JIT cache (import, compile, 5 s run)."""
    cfg = tmp / "pid.toml"
    cfg.write_text('[controller]\nkind = "pid"\n[simulation]\nduration = 5.0\n')
    cold = dict(env, XDG_CACHE_HOME=str(tmp / "cold-cache"))
    cmd = [sys.executable, "-m", "auvtrack.cli", "run", str(cfg), "--out", str(tmp / "cold")]
    return _child_cpu([*cmd, "--no-figures"], cold)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, default=None, help="another checkout's src folder")
    ap.add_argument("--repeats", type=int, default=3, help="rounds; best of each line")
    ap.add_argument("--reproduce", action="store_true", help="also time a warm reproduce")
    ap.add_argument("--cold", action="store_true", help="also time a cold PID compile (CPU)")
    ap.add_argument(
        "--only",
        default="",
        metavar="TEXT",
        help="measure only the lines whose name contains TEXT (e.g. 'auvtrack run')",
    )
    args = ap.parse_args()
    trees = {"this tree": SRC}
    if args.before is not None:
        trees["before"] = args.before.resolve()
    print(f"nproc {os.cpu_count()}, load {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        envs = {name: _env(src, tmp / f"cache-{i}") for i, (name, src) in enumerate(trees.items())}
        lines = {k: v for k, v in measurements(args, tmp).items() if args.only in k}
        for env in envs.values():  # warm every tree's JIT cache: one unmeasured pass
            for _, _, measure in lines.values():
                measure(env)
        best = {(line, name): float("inf") for line in lines for name in trees}
        for _ in range(args.repeats):
            for line, (_, _, measure) in lines.items():
                for name, env in envs.items():
                    best[line, name] = min(best[line, name], measure(env))
        extra = {}
        if args.cold:
            extra = {
                name: cold_pid_cpu(env, tmp / name.replace(" ", "-")) for name, env in envs.items()
            }
    width = max(len(line) for line in lines) + 2
    head = f"{'':{width}}{'target':>34}" + "".join(f"{name:>12}" for name in trees) + "   met"
    print(head)
    for line, (target, value, _) in lines.items():
        cells = "".join(f"{best[line, name]:12.3f}" for name in trees)
        met = (
            "-" if value == float("inf") else ("yes" if best[line, "this tree"] <= value else "no")
        )
        print(f"{line:{width}}{target:>34}{cells}   {met}")
    if extra:
        cells = "".join(f"{extra[name]:12.1f}" for name in trees)
        met = "yes" if extra["this tree"] <= 15.0 else "no"
        print(f"{'cold PID pair, CPU [s]':{width}}{'<= 15':>34}{cells}   {met}")
    print(f"load after {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
