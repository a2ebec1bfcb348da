"""auvtrack.config.reference: the [reference] kinds of a TOML config, and running them."""

from __future__ import annotations

import json
import math
import re
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError
from auvtrack.cli import main
from auvtrack.config import build_scenario, load_config, parse_config, read_toml, resolved_toml
from auvtrack.references import (
    CsvReference,
    FigureEightReference,
    LawnmowerReference,
    WaypointReference,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
NEW_EXAMPLES = {
    "figure8.toml": FigureEightReference,
    "lawnmower.toml": LawnmowerReference,
    "waypoints.toml": WaypointReference,
    "csv_reference.toml": CsvReference,
}


def _track(path, n=60, dt=0.5):
    t = np.arange(n) * dt
    path.write_text(
        "t,x,y,psi\n" + "\n".join(f"{v},{0.8 * v},{math.sin(v / 5)},0.1" for v in t) + "\n"
    )
    return path


# --- the sections, as a person types them --------------------------------------------


def test_figure8_section_degrees_and_derived_period():
    c = parse_config(
        {
            "reference": {
                "kind": "figure8",
                "size": 8,
                "speed": 0.5,
                "axis_deg": 90.0,
                "center": [1, 2],
            }
        }
    )
    ref = build_scenario(c).reference
    assert isinstance(ref, FigureEightReference)
    assert ref.axis == pytest.approx(math.pi / 2) and ref.center == (1.0, 2.0)
    assert c.reference.period == pytest.approx(ref.perimeter / 0.5)  # resolved, written
    assert c.reference.speed == 0.5
    assert ref.evaluate(np.array([c.reference.period / 2])).eta_d[0, :2] == pytest.approx([1, 2])


def test_lawnmower_section():
    c = parse_config(
        {
            "reference": {
                "kind": "lawnmower",
                "line_length": 30,
                "spacing": 12,
                "turn_radius": 4,
                "lines": 5,
                "heading_deg": -90.0,
                "side": "right",
                "start": [3, 4],
            }
        }
    )
    ref = build_scenario(c).reference
    assert ref == LawnmowerReference(
        line_length=30.0,
        spacing=12.0,
        turn_radius=4.0,
        lines=5,
        heading=-math.pi / 2,
        side="right",
        start=(3.0, 4.0),
    )


def test_waypoints_section():
    wp = [[0, 0], [10, 0], [10, 10]]
    ref = build_scenario(
        parse_config({"reference": {"kind": "waypoints", "waypoints": wp, "speed": 0.7}})
    ).reference
    assert ref == WaypointReference(waypoints=((0, 0), (10, 0), (10, 10)), speed=0.7)


def test_csv_path_relative_to_the_config_folder(tmp_path, monkeypatch):
    folder = tmp_path / "cfg"
    folder.mkdir()
    _track(folder / "t.csv")
    (folder / "c.toml").write_text(
        '[simulation]\nduration = 20.0\n[reference]\nkind = "csv"\npath = "t.csv"\n'
    )
    monkeypatch.chdir(tmp_path)  # not the config's folder
    c = load_config(folder / "c.toml")
    assert Path(c.reference.path) == folder / "t.csv"
    assert read_toml(folder / "c.toml")["reference"]["path"] == str(folder / "t.csv")
    # the resolved copy, written anywhere, points at the same file
    (tmp_path / "resolved.toml").write_text(resolved_toml(c))
    assert load_config(tmp_path / "resolved.toml") == c
    # an absolute path stays as it is
    assert (
        parse_config(
            {
                "simulation": {"duration": 20.0},
                "reference": {"kind": "csv", "path": str(folder / "t.csv")},
            }
        )
        == c
    )


BAD = [
    ({"kind": "figure8", "size": 0}, "reference.size: must be positive"),
    (
        {"kind": "figure8", "period": 60, "speed": 3},
        "reference.speed: 3.0 m/s conflicts with reference.period 60.0 s",
    ),
    ({"kind": "figure8", "shape": "circle"}, "reference.shape: expected one of"),
    ({"kind": "figure8", "center": [1]}, "reference.center: expected 2 values"),
    ({"kind": "lawnmower", "speed": 0}, "reference.speed: must be positive"),
    ({"kind": "lawnmower", "turn_radius": -1}, "reference.turn_radius: must be positive"),
    ({"kind": "lawnmower", "spacing": 0}, "reference.spacing: must be positive"),
    ({"kind": "lawnmower", "spacing": 8}, "reference.spacing: must be at least 2 turn_radius"),
    ({"kind": "lawnmower", "lines": 0}, "reference.lines: must be at least 1"),
    (
        {"kind": "lawnmower", "heading": 1.0},
        "reference.heading: unknown key; did you mean 'heading_deg'",
    ),
    # the count is the declaration's (Option kind "points", min_count=2), checked by the
    # schema before the reference is built: its message says points, the path names the key
    (
        {"kind": "waypoints", "waypoints": [[0, 0]]},
        "reference.waypoints: expected at least 2 points, got 1",
    ),
    (
        {"kind": "waypoints", "waypoints": [[0, 0], [1, 1], [1, 1]]},
        "reference.waypoints[2]: repeats waypoint 1",
    ),
    (
        {"kind": "waypoints", "waypoints": [[0, 0], [1, 1, 1]]},
        "reference.waypoints[1]: expected 2 values, got 3",
    ),
    (
        {"kind": "waypoints", "waypoints": [[0, 0], [10, 0], [0, 0]]},
        "reference.waypoints: the path reverses near waypoint 1",
    ),
    ({"kind": "waypoints", "speed": -1}, "reference.speed: must be positive"),
    ({"kind": "csv"}, "reference.path: required"),
    (
        {"kind": "csv", "path": "/nonexistent/track.csv"},
        "reference.path: /nonexistent/track.csv: no such file",
    ),
    # smoothing is declared as a number >= 0 that may be "gcv" (Option.names): a word
    # outside the names and a number out of bounds each get their own reason
    (
        {"kind": "csv", "path": "x.csv", "smoothing": "auto"},
        "reference.smoothing: expected a number or one of ['gcv'], got 'auto'",
    ),
    (
        {"kind": "csv", "path": "x.csv", "smoothing": -1.0},
        "reference.smoothing: must be non-negative, got -1.0",
    ),
    (
        {"kind": "spiral"},
        "reference.kind: expected one of ['circle', 'csv', 'figure8', "
        "'lawnmower', 'line', 'sine', 'waypoints'], got 'spiral'",
    ),
]


@pytest.mark.parametrize("section, message", BAD, ids=[str(i) for i in range(len(BAD))])
def test_bad_reference_names_the_field(section, message):
    with pytest.raises(ConfigError) as info:
        parse_config({"reference": section})
    assert message in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "t,x,y,psi\n0,0,0,0\n0,1,0,0\n1,2,0,0\n2,3,0,0\n3,4,0,0\n",
            "line 3: time column t must increase strictly",
        ),
        (
            "t,x,y,psi\n0,0,0,0\n1,1,0,nan\n2,2,0,0\n3,3,0,0\n4,4,0,0\n",
            "line 3, column psi: must be finite",
        ),
        ("t,x,y,psi\n0,0,0,0\n1,1,0,0\n2,2,0,0\n", "at least 5 rows"),
        ("time,x,y,psi\n0,0,0,0\n", "has no column 't'"),
    ],
)
def test_bad_csv_contents(tmp_path, text, message):
    (tmp_path / "bad.csv").write_text(text)
    with pytest.raises(ConfigError, match=r"^reference\.path: .*bad\.csv: .*" + re.escape(message)):
        parse_config(
            {
                "simulation": {"duration": 1.0},
                "reference": {"kind": "csv", "path": str(tmp_path / "bad.csv")},
            }
        )


def test_a_run_longer_than_the_csv_is_refused(tmp_path):
    path = _track(tmp_path / "short.csv", n=21)  # 10 s
    ok = {"kind": "csv", "path": str(path)}
    parse_config({"simulation": {"duration": 10.0}, "reference": ok})
    with pytest.raises(
        ConfigError,
        match=r"reference\.path: .* covers 10 s, less than the "
        r"run's duration 10\.5 s \(simulation\.duration\)",
    ):
        parse_config({"simulation": {"duration": 10.5}, "reference": ok})


# --- the examples ---------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(NEW_EXAMPLES))
def test_example_builds_its_reference_and_round_trips(name):
    c = load_config(EXAMPLES / name)
    sc = build_scenario(c)
    assert type(sc.reference) is NEW_EXAMPLES[name]
    assert c.simulation.duration == 90.0 and c.controller.kind == "proposed"
    assert c.simulation.name == f"{c.reference.kind}/proposed"
    again = parse_config(tomllib.loads(resolved_toml(c)))
    assert again == c
    assert build_scenario(again).describe() == sc.describe()


def test_example_track_covers_the_run():
    ref = build_scenario(load_config(EXAMPLES / "csv_reference.toml")).reference
    assert ref.span == pytest.approx(100.0) and Path(ref.path) == EXAMPLES / "track.csv"


def _short_copy(tmp_path, name, duration=3.0):
    """The example at ``duration`` s, with [metrics] t0 = 1 s, in a folder of its own
    (with the CSV it names: relative paths are relative to the config's folder)."""
    text = (EXAMPLES / name).read_text()
    text, n = re.subn(r"(?m)^duration = 90\.0", f"duration = {duration}", text)
    assert n == 1
    folder = tmp_path / "cfg"
    folder.mkdir()
    if name == "csv_reference.toml":
        shutil.copy(EXAMPLES / "track.csv", folder / "track.csv")
    path = folder / name
    path.write_text(text + "\n[metrics]\nt0 = 1.0\n")
    return path


@pytest.mark.parametrize("name", sorted(NEW_EXAMPLES))
def test_each_kind_runs_end_to_end_through_the_cli(capsys, tmp_path, monkeypatch, name):
    cfg = _short_copy(tmp_path, name)
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    code = main(["run", str(cfg), "--out", str(out), "--no-figures"])
    text = capsys.readouterr().out
    assert code == 0, text
    assert "status: ok (t = 3 s)" in text
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and np.isfinite(metrics["iae_x"])
    # the written config repeats the run from anywhere
    written = load_config(out / "config.toml")
    assert written == load_config(cfg)
    data = np.load(out / "timeseries.npz")
    ref = build_scenario(written).reference.evaluate(data["t"])
    np.testing.assert_array_equal(data["eta_d"], ref.eta_d)


def test_a_bad_reference_exits_2_before_any_work(capsys, tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text('[reference]\nkind = "waypoints"\nwaypoints = [[0.0, 0.0], [0.0, 0.0]]\n')
    code = main(["run", str(cfg), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2
    assert "reference.waypoints[1]: repeats waypoint 0 [0.0, 0.0]" in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_new_kinds_sweep(tmp_path):
    """A sweep over a new kind's parameter, from a TOML base, runs each case."""
    from auvtrack.sweep import expand, run_case

    base = read_toml(_short_copy(tmp_path, "lawnmower.toml", duration=2.0))
    cases = expand(base, {"reference.speed": [0.8, 1.2]})
    rows = [run_case(c.config) for c in cases]
    assert [r["status"] for r in rows] == ["ok", "ok"]
    assert rows[0]["iae_x"] != rows[1]["iae_x"]
    assert auvtrack.config.parse_config(cases[0].config).reference.speed == 0.8
