"""auvtrack.write_run (auvtrack.run_folder): the files of one run, for the CLI and the library."""

import csv
import json
import math

import numpy as np
import pytest
import scipy.io

import auvtrack
from auvtrack.config import load_config, parse_config
from auvtrack.io import FolderInUse
from auvtrack.run_folder import write_run

RAW = {"simulation": {"duration": 1.0}, "metrics": {"t0": 0.5}}


@pytest.fixture(scope="module")
def run():
    cfg = parse_config(RAW)
    return cfg, auvtrack.simulate(auvtrack.config.build_scenario(cfg))


def test_every_file_of_a_run(tmp_path, run):
    cfg, res = run
    written = write_run(res, tmp_path, config=cfg, figures=False)
    assert sorted(p.name for p in written) == [
        "config.toml",
        "metrics.csv",
        "metrics.json",
        "timeseries.mat",
        "timeseries.npz",
    ]
    expected = auvtrack.metrics.summary(res, t0=0.5)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["scenario"] == cfg.simulation.name and metrics["t0"] == 0.5
    assert metrics["iae_x"] == pytest.approx(expected["iae_x"], rel=1e-15)
    with (tmp_path / "metrics.csv").open() as fh:
        (row,) = csv.DictReader(fh)
    assert float(row["iae_y"]) == pytest.approx(expected["iae_y"], rel=1e-15)
    loaded = auvtrack.Result.load_npz(tmp_path / "timeseries.npz")
    np.testing.assert_array_equal(loaded.eta, res.eta)
    np.testing.assert_array_equal(scipy.io.loadmat(tmp_path / "timeseries.mat")["tau"], res.tau)
    assert load_config(tmp_path / "config.toml") == cfg
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_without_config_and_nan_metrics_as_null(tmp_path, run):
    _, res = run
    names = [p.name for p in write_run(res, tmp_path, t0=50.0, figures=False)]
    assert "config.toml" not in names
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["iae_x"] is None and math.isfinite(metrics["iae0_x"])  # t0 past the end


def test_a_folder_in_use_is_refused_before_anything_is_written(tmp_path, run, hold_folder):
    _, res = run
    hold_folder(tmp_path)
    with pytest.raises(FolderInUse, match="in use by another auvtrack process"):
        write_run(res, tmp_path, figures=False)
    assert not (tmp_path / "metrics.json").exists()
