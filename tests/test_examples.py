"""The example scripts run and print what they promise."""

import re
import subprocess
import sys
from pathlib import Path

import pytest
from proc_tools import HANG_GUARD

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _run(script, *args):
    return subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        capture_output=True,
        text=True,
        timeout=HANG_GUARD,
    )


def test_own_loop_prints_iae():
    out = _run("own_loop.py", "--duration", "12")
    assert out.returncode == 0, out.stderr
    m = re.search(
        r"IAE from t0 = 10 s: x ([\d.]+) m s, y ([\d.]+) m s, psi ([\d.]+) rad s", out.stdout
    )
    assert m, out.stdout
    iae = [float(v) for v in m.groups()]
    # 2 s of settled tracking with K_s = 8: a few centimetres times seconds per channel
    assert all(0.0 < v < 0.1 for v in iae), iae
    assert "K_s = 8" in out.stdout


def test_own_loop_rejects_a_bad_argument():
    out = _run("own_loop.py", "--duration", "soon")
    assert out.returncode == 2 and "--duration" in out.stderr


def test_gym_random_agent_runs():
    pytest.importorskip("gymnasium")
    out = _run("gym_random_agent.py")
    assert out.returncode == 0, out.stderr
    assert re.search(r"t = [\d.]+ s, position error [\d.]+ m, return -?[\d.]+", out.stdout)


@pytest.mark.slow
@pytest.mark.parametrize("profile", ["ideal", "realistic"])
def test_train_ppo_trains_saves_and_evaluates(tmp_path, profile):
    pytest.importorskip("stable_baselines3")
    out = _run(
        "train_ppo.py",
        *("--steps", "2048", "--out", str(tmp_path), "--duration", "12"),
        *("--loop-profile", profile),
    )
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "model.zip").exists()
    assert re.search(r"PPO policy: (ok|diverged) .*IAE x [\d.]+ m s", out.stdout), out.stdout
    assert re.search(r"PD policy: ok .*sum [\d.]+", out.stdout), out.stdout


@pytest.mark.slow
def test_cybership2_suite_limits_prints_what_the_paths_ask_and_the_sensors_allow():
    out = _run("cybership2_suite_limits.py")
    assert out.returncode == 0, out.stderr
    rows = {}
    for line in out.stdout.splitlines():
        parts = line.split()
        if len(parts) == 5 and re.fullmatch(r"\d\.\d+", parts[0]):
            rows[(float(parts[0]), parts[1])] = [float(v) for v in parts[2:]]
    assert len(rows) == 24  # 4 time scales x 6 paths
    # on the paper AUV's time axis the lawnmower's turns ask more sway force and yaw moment
    # than CyberShip II has; on the suite's (T = 2) no path asks more sway than 1.5 N
    sway, yaw = rows[(1.0, "lawnmower")][1], rows[(1.0, "lawnmower")][2]
    assert sway > 1.5 and yaw > 1.5
    assert all(rows[(2.0, p)][1] < 1.5 for (t, p) in rows if t == 2.0)
    # a slower time axis asks less of every channel on every path
    for (t, p), need in rows.items():
        if t > 1.0:
            slower = rows[(t, p)]
            faster = rows[(max(s for s, q in rows if q == p and s < t), p)]
            assert all(a < b for a, b in zip(slower, faster, strict=True)), (t, p, need)
    verdicts = {
        (line[:18].strip(), line[18:32].strip()): line.split("  ")[-1].strip()
        for line in out.stdout.splitlines()
        if line.startswith("   realistic") or line.startswith("   basin")
    }
    assert len(verdicts) == 12
    # every realistic-sensor run is saturated beyond half of it; under the basin's motion
    # capture every controller tracks, PID even at its default gains
    assert all(v.startswith("saturated") for (s, _), v in verdicts.items() if s == "realistic")
    assert all(v == "tracked" for (s, _), v in verdicts.items() if s == "basin")
