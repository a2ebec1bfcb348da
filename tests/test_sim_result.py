import numpy as np
import pytest
from scipy.io import loadmat

import auvtrack
from auvtrack import Result


@pytest.fixture(scope="module")
def short():
    return auvtrack.simulate(auvtrack.scenarios.paper(duration=2.0))


def test_npz_round_trip(short, tmp_path):
    path = short.save_npz(tmp_path / "r.npz")
    back = Result.load_npz(path)
    for name in ("t", "eta", "tau", "e_c", "m_hat"):
        np.testing.assert_array_equal(getattr(back, name), getattr(short, name))
    assert back.status == "ok" and back.controller == "proposed"
    assert back.settings["controller"]["feedback_gain"] == 6.0


def test_mat_file_loads_in_scipy(short, tmp_path):
    m = loadmat(short.save_mat(tmp_path / "r.mat"))
    assert m["eta"].shape == (2001, 3)
    np.testing.assert_array_equal(m["tau"], short.tau)
    assert m["t"].size == 2001


def test_derived_series(short):
    np.testing.assert_allclose(short.eta_e, short.eta - short.eta_d, atol=1e-12)
    assert short.omega.shape == (2001, 3)
    np.testing.assert_allclose(short.eta_e_dot[0], short.omega[0] - short.eta_d_dot[0])


def test_dataframe(short):
    pd = pytest.importorskip("pandas")
    df = short.to_dataframe()
    assert isinstance(df, pd.DataFrame)
    assert {"t", "eta_x", "eta_psi", "nu_u", "tau_0", "e_c"} <= set(df.columns)
    assert len(df) == 2001
