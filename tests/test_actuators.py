import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from auvtrack import ConfigError, Saturation

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
limits = st.floats(min_value=1e-6, max_value=1e6)


@settings(deadline=None)
@given(st.tuples(finite, finite, finite), st.tuples(limits, limits, limits))
def test_saturation_stays_within_bounds(cmd, lim):
    out = Saturation(lim)(cmd)
    lim = np.asarray(lim)
    cmd = np.asarray(cmd)
    assert np.all(np.abs(out) <= lim)
    inside = np.abs(cmd) < lim
    np.testing.assert_array_equal(out[inside], cmd[inside])       # eq. (2), middle case
    np.testing.assert_array_equal(out[~inside], np.sign(cmd[~inside]) * lim[~inside])


def test_paper_limits():
    sat = Saturation([80, 80, 5])
    np.testing.assert_array_equal(sat([100.0, -100.0, 4.0]), [80.0, -80.0, 4.0])


def test_limits_must_be_positive():
    with pytest.raises(ConfigError, match="tau_max"):
        Saturation([80, 0, 5])
