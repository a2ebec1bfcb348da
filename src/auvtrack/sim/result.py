"""The result of one simulation: named time series and a status."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


SERIES = ("t", "eta", "nu", "eta_d", "eta_d_dot", "eta_d_ddot", "tau_cmd", "tau", "s", "f_hat",
          "m_hat", "chi", "delta_m", "wa_norm", "wc_norm", "J_hat", "e_c")


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


@dataclass
class Result:
    """Time series of one closed-loop run.

    Every array has the time axis first; shapes are (n,) or (n, 3). Units: SI,
    radians. Signals a controller does not have (e.g. ``chi`` for PID) are NaN.

    Attributes
    ----------
    t : (n,) time [s]
    eta, nu : (n, 3) pose [m, m, rad] and body velocity [m/s, m/s, rad/s]
    eta_d, eta_d_dot, eta_d_ddot : (n, 3) reference and derivatives
    tau_cmd, tau : (n, 3) commanded and applied (saturated) input [N, N, N m]
    s : (n, 3) filter error (eq. 4) or the controller's main error
    f_hat : (n, 3) estimate of f (ESO, eq. 10)
    m_hat : (n, 3) inertia estimate diagonal (eq. 38)
    chi : (n, 3) auxiliary state (eq. 41)
    delta_m : (n, 3) intermediate control (eq. 29)
    wa_norm, wc_norm : (n,) actor and critic weight norms
    J_hat : (n,) critic output (eq. 28)
    e_c : (n,) Bellman error (eq. 33)
    status : "ok" or "diverged"
    message : why a run stopped, empty when ok
    t_stop : time the run stopped [s] (the duration when ok)
    seed : seed of the random sources
    controller : controller name
    settings : resolved settings that produced the run
    """

    t: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    eta_d: np.ndarray
    eta_d_dot: np.ndarray
    eta_d_ddot: np.ndarray
    tau_cmd: np.ndarray
    tau: np.ndarray
    s: np.ndarray
    f_hat: np.ndarray
    m_hat: np.ndarray
    chi: np.ndarray
    delta_m: np.ndarray
    wa_norm: np.ndarray
    wc_norm: np.ndarray
    J_hat: np.ndarray
    e_c: np.ndarray
    status: str = "ok"
    message: str = ""
    t_stop: float = 0.0
    seed: int | None = None
    controller: str = ""
    settings: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when the run finished without diverging."""
        return self.status == "ok"

    @property
    def eta_e(self) -> np.ndarray:
        """Tracking error eta - eta_d (eq. 3), yaw wrapped to [-pi, pi); (n, 3)."""
        e = self.eta - self.eta_d
        e[:, 2] = _wrap(e[:, 2])
        return e

    @property
    def omega(self) -> np.ndarray:
        """Inertial velocity R(psi) nu (eq. 6); (n, 3)."""
        c, s = np.cos(self.eta[:, 2]), np.sin(self.eta[:, 2])
        u, v, r = self.nu.T
        return np.stack([c * u - s * v, s * u + c * v, r], 1)

    @property
    def eta_e_dot(self) -> np.ndarray:
        """Tracking error derivative omega - eta_d_dot; (n, 3)."""
        return self.omega - self.eta_d_dot

    def series(self) -> dict:
        """All time series by name, plus the derived errors."""
        out = {k: getattr(self, k) for k in SERIES}
        out["eta_e"] = self.eta_e
        out["eta_e_dot"] = self.eta_e_dot
        return out

    def meta(self) -> dict:
        """Status, seed, controller and settings (JSON friendly)."""
        return {"status": self.status, "message": self.message, "t_stop": self.t_stop,
                "seed": self.seed, "controller": self.controller, "settings": self.settings}

    def to_dataframe(self):
        """A pandas DataFrame with one column per channel (``eta_x``, ``tau_cmd_2``...)."""
        import pandas as pd

        cols = {}
        names = {"eta": ("x", "y", "psi"), "eta_d": ("x", "y", "psi"), "nu": ("u", "v", "r")}
        for key, arr in self.series().items():
            if arr.ndim == 1:
                cols[key] = arr
            else:
                labels = names.get(key, ("0", "1", "2"))
                for i in range(arr.shape[1]):
                    cols[f"{key}_{labels[i]}"] = arr[:, i]
        return pd.DataFrame(cols)

    def save_npz(self, path) -> Path:
        """Write every series and the metadata (as JSON) to a compressed ``.npz``."""
        path = Path(path)
        np.savez_compressed(path, meta=json.dumps(self.meta()), **self.series())
        return path

    def save_mat(self, path) -> Path:
        """Write every series to a MATLAB ``.mat`` file (v5), metadata as a JSON string."""
        from scipy.io import savemat

        path = Path(path)
        data = dict(self.series())
        data["status"] = self.status
        data["meta_json"] = json.dumps(self.meta())
        savemat(path, data, do_compression=True)
        return path

    @classmethod
    def load_npz(cls, path) -> "Result":
        """Read a file written by :meth:`save_npz`."""
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            kw = {k: z[k] for k in SERIES}
        return cls(**kw, status=meta["status"], message=meta["message"], t_stop=meta["t_stop"],
                   seed=meta["seed"], controller=meta["controller"], settings=meta["settings"])
