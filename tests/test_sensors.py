import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError, SensorNoise


def test_noise_is_confined_to_its_window_and_seeded():
    t = np.arange(0, 60, 0.001)
    sn = SensorNoise()
    a = sn.sample(t, np.random.default_rng(1))
    b = sn.sample(t, np.random.default_rng(1))
    c = sn.sample(t, np.random.default_rng(2))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    inside = (t > 50) & (t < 55)
    assert np.all(a[~inside] == 0)
    np.testing.assert_allclose(a[inside, :3].std(axis=0), [0.1, 0.1, 0.02], rtol=0.05)
    assert np.all(a[:, 3:] == 0)


def test_noisy_run_differs_only_after_the_window_opens():
    clean = auvtrack.simulate(auvtrack.scenarios.paper(duration=56.0))
    noisy = auvtrack.simulate(auvtrack.scenarios.paper(duration=56.0, sensor_noise=True))
    k50 = 50000
    np.testing.assert_array_equal(clean.eta[:k50], noisy.eta[:k50])
    assert np.abs(clean.eta[k50 + 2000:] - noisy.eta[k50 + 2000:]).max() > 1e-4


def test_bad_noise():
    with pytest.raises(ConfigError, match="sensor_noise.eta_std"):
        SensorNoise(eta_std=[0.1, -1, 0])
    with pytest.raises(ConfigError, match="sensor_noise.stop"):
        SensorNoise(start=5, stop=4)
