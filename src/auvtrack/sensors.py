"""Measurement noise (Remark 6)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import ConfigError, scalar, vector


@dataclass(frozen=True)
class SensorNoise:
    """Zero-mean Gaussian noise on the measured eta (and optionally nu) inside a window.

    Remark 6 of the paper adds noise to eta for 50 < t < 55 s without giving its
    size; the default standard deviations [0.1 m, 0.1 m, 0.02 rad] are this
    library's choice (DESIGN.md section 3).

    Parameters
    ----------
    eta_std : (3,)
        Standard deviation on x [m], y [m], psi [rad].
    nu_std : (3,)
        Standard deviation on u, v [m/s], r [rad/s]. Default 0.
    start, stop : float
        Noise is on for start < t < stop [s]. ``stop = inf`` keeps it on.
    """

    eta_std: np.ndarray = (0.1, 0.1, 0.02)
    nu_std: np.ndarray = (0.0, 0.0, 0.0)
    start: float = 50.0
    stop: float = 55.0

    def __post_init__(self):
        object.__setattr__(self, "eta_std", vector("sensor_noise.eta_std", self.eta_std, 3,
                                                   nonnegative=True))
        object.__setattr__(self, "nu_std", vector("sensor_noise.nu_std", self.nu_std, 3,
                                                  nonnegative=True))
        start = scalar("sensor_noise.start", self.start, nonnegative=True)
        try:
            stop = float(self.stop)
        except (TypeError, ValueError):
            raise ConfigError(f"sensor_noise.stop: expected a number, got {self.stop!r}") from None
        if not stop > start:
            raise ConfigError(f"sensor_noise.stop: must exceed start ({start}), got {stop}")
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "stop", stop)

    def sample(self, t: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Noise for every time in ``t`` (n,): array (n, 6) = [eta noise, nu noise]."""
        t = np.asarray(t, dtype=np.float64)
        std = np.concatenate([self.eta_std, self.nu_std])
        out = rng.standard_normal((t.shape[0], 6)) * std
        out[~((t > self.start) & (t < self.stop))] = 0.0
        return out
