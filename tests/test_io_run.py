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
from auvtrack.run_folder import parse_save, write_run

RAW = {"simulation": {"duration": 1.0}, "metrics": {"t0": 0.5}}


@pytest.fixture(scope="module")
def run():
    cfg = parse_config(RAW)
    return cfg, auvtrack.simulate(auvtrack.config.build_scenario(cfg))


def test_every_file_of_a_run(tmp_path, run):
    cfg, res = run
    written = write_run(res, tmp_path, config=cfg, figures=False, save=("npz", "mat"))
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


def test_the_default_is_npz_only_and_the_summary_says_what_was_saved(tmp_path, run):
    cfg, res = run
    names = sorted(p.name for p in write_run(res, tmp_path, config=cfg, figures=False))
    assert names == ["config.toml", "metrics.csv", "metrics.json", "timeseries.npz"]
    assert json.loads((tmp_path / "metrics.json").read_text())["saved"] == "npz"
    with (tmp_path / "metrics.csv").open() as fh:
        (row,) = csv.DictReader(fh)
    assert row["saved"] == "npz"


def test_every_format_reads_back_exactly(tmp_path, run):
    pq = pytest.importorskip("pyarrow.parquet")
    _, res = run
    written = write_run(res, tmp_path, figures=False, save="csv, parquet,npz,mat,csv")
    assert [p.name for p in written][2:] == [
        "timeseries.csv",
        "timeseries.parquet",
        "timeseries.npz",
        "timeseries.mat",
    ]
    assert json.loads((tmp_path / "metrics.json").read_text())["saved"] == "csv,parquet,npz,mat"
    columns = res.columns()
    table = pq.read_table(tmp_path / "timeseries.parquet")
    assert table.column_names == list(columns)
    np.testing.assert_array_equal(table.column("eta_y").to_numpy(), columns["eta_y"])
    assert json.loads(table.schema.metadata[b"units"])["tau_N"] == "N m"
    with (tmp_path / "timeseries.csv").open() as fh:
        header = fh.readline().strip().split(",")
    assert header == list(columns)
    body = np.loadtxt(tmp_path / "timeseries.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(body[:, header.index("tau_cmd_Y")], columns["tau_cmd_Y"])
    mat = scipy.io.loadmat(tmp_path / "timeseries.mat")
    np.testing.assert_array_equal(mat["eta_d"], res.eta_d)
    assert str(mat["status"][0]) == res.status


def test_npz_deflates_only_where_it_pays(tmp_path):
    import zipfile

    from auvtrack.run_folder import _deflate_pays

    rng = np.random.default_rng(0)
    assert _deflate_pays(np.zeros((90_001, 3)))  # a constant channel: deflated
    assert _deflate_pays(np.linspace(0.0, 90.0, 90_001))  # the time axis
    assert not _deflate_pays(rng.standard_normal((90_001, 3)))  # noise: stored
    res = auvtrack.simulate(auvtrack.scenarios.paper(controller="pid", duration=5.0))
    (path,) = [p for p in write_run(res, tmp_path, figures=False) if p.suffix == ".npz"]
    with zipfile.ZipFile(path) as zf:
        kinds = {i.filename: i.compress_type for i in zf.infolist()}
    assert kinds["t.npy"] == zipfile.ZIP_DEFLATED
    assert kinds["eta.npy"] == zipfile.ZIP_STORED
    back = auvtrack.Result.load_npz(path)
    for name in ("t", "eta", "nu", "tau", "tau_cmd", "eta_d"):
        np.testing.assert_array_equal(getattr(back, name), getattr(res, name))
    assert list(back.diagnostics) == list(res.diagnostics)
    assert back.meta() == res.meta()


@pytest.mark.parametrize(
    ("save", "message"),
    [
        ("xlsx", "save: unknown format 'xlsx'"),
        (["npz", "hdf5"], "save: unknown format 'hdf5'"),
        ((), "save: empty"),
        (" , ", "save: empty"),
    ],
)
def test_a_bad_format_is_refused_before_anything_is_written(tmp_path, run, save, message):
    _, res = run
    with pytest.raises(auvtrack.ConfigError, match=message):
        write_run(res, tmp_path / "o", figures=False, save=save)
    assert not (tmp_path / "o").exists()


def test_parse_save_reads_a_list_as_written():
    assert parse_save("NPZ, .mat,npz,") == ("npz", "mat")


def test_a_folder_written_again_keeps_no_series_of_an_earlier_run(tmp_path, run):
    """The formats are the caller's choice now: a format left out this time must not leave
    the earlier run's file beside this run's (it would read as this run's series)."""
    cfg, res = run
    write_run(res, tmp_path, figures=False, save="npz,mat,csv")
    written = write_run(res, tmp_path, figures=False, save="npz")
    files = sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith("."))  # the lock
    assert files == sorted(p.name for p in written)
    assert not (tmp_path / "timeseries.mat").exists()
    assert not (tmp_path / "timeseries.csv").exists()
