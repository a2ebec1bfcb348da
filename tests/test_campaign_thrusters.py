"""A campaign on a vehicle with thrusters, end to end: the Otter's published layout and a
layout declared in TOML, two samples and two controllers, paired and finite."""

from __future__ import annotations

import csv
import math
import warnings

import pytest

from auvtrack.campaign import parse_campaign, run_campaign
from auvtrack.cli import main
from auvtrack.config.inert import InputWarning

COMMON = """
[simulation]
duration = 6.0
time_step = 0.01
[reference]
kind = "line"
speed = 1.0
[metrics]
t0 = 1.0
[uncertainty]
mass_scale = { dist = "uniform", low = 0.8, high = 1.2 }
damping_scale = { dist = "uniform", low = 0.8, high = 1.2 }
"""

OTTER = (
    COMMON
    + """
[vehicle]
preset = "otter"
[thrusters]
preset = "otter"
[initial]
position = [0.0, 2.0]
heading_deg = 0.0
[campaign]
controllers = ["los", "pid"]
samples = 2
reference = "los"
"""
)

# the paper AUV with three thrusters of its own: two propellers at the stern (thrust
# curves) and a bow tunnel thruster (a force lag); B has rank 3, so the fully actuated
# controllers can track
DECLARED = (
    COMMON
    + """
[initial]
position = [0.0, 1.0]
heading_deg = 0.0
[campaign]
controllers = ["pid", "backstepping"]
samples = 2
reference = "pid"
"""
    + "".join(
        f"""
[[thrusters]]
name = "{name}"
kind = "{kind}"
l_x = {l_x}
l_y = {l_y}
forward_limit = {limit}
reverse_limit = {limit}
k_pos = {k}
k_neg = {k}
time_constant = 0.1
"""
        for name, kind, l_x, l_y, limit, k in (
            ("port", "fixed", -1.0, -0.3, 60.0, 0.01),
            ("starboard", "fixed", -1.0, 0.3, 60.0, 0.01),
            ("bow", "tunnel", 1.0, 0.0, 40.0, 0.0),
        )
    )
)

METRICS = ("iae_x", "iae_y", "iae_psi", "energy", "saturated_x", "cross_track_rms")


def _finite_pairs(rows, controllers):
    assert {(int(r["sample"]), r["controller"]) for r in rows} == {
        (i, c) for i in range(2) for c in controllers
    }
    for r in rows:
        assert r["status"] == "ok", r
        for key in METRICS:
            assert math.isfinite(float(r[key])), (r["controller"], key, r[key])
    # paired: sample i is the same plant for both controllers, different between samples
    by = {(int(r["sample"]), r["controller"]): r for r in rows}
    for i in range(2):
        a, b = (by[(i, c)] for c in controllers)
        assert float(a["mass_scale"]) == float(b["mass_scale"])
    assert float(by[(0, controllers[0])]["mass_scale"]) != float(
        by[(1, controllers[0])]["mass_scale"]
    )


@pytest.mark.parametrize(
    "text, controllers", [(OTTER, ("los", "pid")), (DECLARED, ("pid", "backstepping"))]
)
def test_a_campaign_command_on_a_vehicle_with_thrusters(tmp_path, capsys, text, controllers):
    cfg = tmp_path / "c.toml"
    cfg.write_text(text)
    out = tmp_path / "o"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputWarning)  # PID on the Otter's sway, said elsewhere
        code = main(["campaign", str(cfg), "--out", str(out), "-j", "1"])
    assert code == 0, capsys.readouterr().err
    rows = list(csv.DictReader((out / "samples.csv").open()))
    _finite_pairs(rows, controllers)
    assert (out / "paired.md").is_file() and (out / "report.html").is_file()


def test_a_campaign_through_the_api_with_the_otters_thrusters():
    import tomllib

    spec = parse_campaign(tomllib.loads(OTTER))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputWarning)
        res = run_campaign(spec, workers=1)
    _finite_pairs(res.rows, ("los", "pid"))
    # the Otter gives no sway force: LOS asks none, PID's is clipped by the box of eq. (2)
    by = {(r["sample"], r["controller"]): r for r in res.rows}
    assert by[(0, "los")]["saturated_y"] == 0.0
