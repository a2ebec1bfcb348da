"""The result of one simulation: the core time series, the controller's diagnostics, a status."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..io import save_mat, save_npz
from ..metrics import summary
from ..signals import CORE, DIAGNOSTICS, ENVIRONMENT, RECORDED, THRUSTER_SERIES, Signal

SERIES = RECORDED
"""Names of the core series every Result stores, in file order."""

DIAG_PREFIX = "diag_"
"""Key prefix of the diagnostics in ``.npz`` and ``.mat`` files (``diag_s``, ``diag_chi``)."""


ENVIRONMENT_SERIES = tuple(ENVIRONMENT)


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _describe(signals) -> dict:
    """Signals as the metadata of a file holds them: channels, units, description by name."""
    return {
        sig.name: {
            "channels": list(sig.channels),
            "units": list(sig.units),
            "description": sig.description,
        }
        for sig in signals
    }


def _signals(described: dict) -> dict:
    """The :class:`Signal` of each entry of :func:`_describe`'s output, by name."""
    return {
        name: Signal(name, tuple(d["channels"]), tuple(d["units"]), d["description"])
        for name, d in described.items()
    }


@dataclass
class Result:
    """Time series of one closed-loop run.

    Every array has the time axis first; shapes are (n,) or (n, 3). Units: SI,
    radians; :attr:`units` gives them per column.

    Attributes
    ----------
    t : (n,) time [s]
    eta, nu : (n, 3) pose [m, m, rad] and body velocity [m/s, m/s, rad/s]
    eta_d, eta_d_dot, eta_d_ddot : (n, 3) reference and derivatives
    tau_cmd, tau : (n, 3) commanded and applied (saturated) input [N, N, N m]
    diagnostics : dict
        The controller's declared signals by name (``Controller.diagnostics``),
        each (n,) or (n, size). The proposed controller records ``s`` (filter
        error, eq. 4), ``f_hat`` (ESO estimate, eq. 10), ``m_hat`` (inertia
        estimate, eq. 38), ``chi`` (auxiliary state, eq. 41), ``delta_m``
        (intermediate control, eq. 29), ``wa_norm``, ``wc_norm`` (weight norms),
        ``J_hat`` (critic output, eq. 28) and ``e_c`` (Bellman error, eq. 33); PID
        only ``s``. Each is also an attribute: ``res.chi`` is
        ``res.diagnostics["chi"]``, and an ``AttributeError`` names what the
        controller does record when it lacks one.
    diagnostic_info : dict
        The :class:`~auvtrack.signals.Signal` (channels, units, description) of
        each diagnostic, by name; a name missing here is looked up in
        :data:`auvtrack.signals.DIAGNOSTICS`.
    status : "ok" or "diverged"
    message : why a run stopped, empty when ok
    t_stop : time the run stopped [s] (the duration when ok)
    seed : seed of the random sources
    controller : controller name
    settings : resolved settings that produced the run
    environment : dict of named series, present only for what the run switched on
        (:mod:`auvtrack.environment`): ``nu_c`` (n, 3) the current in the body frame
        [m/s, m/s, rad/s], ``tau_env`` (n, 3) body-frame force of the waves
        and the disturbance series [N, N, N m], ``wave_elevation`` (n,) [m], and with
        actuator dynamics ``tau_sat`` (n, 3), the saturated command of eq. (2) that
        drives them (``tau`` is then the applied actuator state); with thrusters also
        ``allocation_error`` (n, 3), the part of ``tau_sat`` the thrusters cannot
        produce, tau_sat - B f_c [N, N, N m].
    thrusters : dict of named per-thruster series, present only with thrusters
        (``[thrusters]``, :class:`auvtrack.thrusters.ThrusterLayout`), each (n, r), one
        column per thruster in the layout's order: ``thrust_cmd`` the forces f_c the
        command is allocated to [N], ``thruster_state`` each thruster's state (shaft
        speed, or force), ``thrust`` the force f each produces [N]; ``tau`` is B f.
    thruster_info : dict
        The :class:`~auvtrack.signals.Signal` of each of :attr:`thrusters` (its channels
        are the thrusters' names, ``thrust_port``), by name.
    """

    t: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    eta_d: np.ndarray
    eta_d_dot: np.ndarray
    eta_d_ddot: np.ndarray
    tau_cmd: np.ndarray
    tau: np.ndarray
    diagnostics: dict = field(default_factory=dict)
    diagnostic_info: dict = field(default_factory=dict)
    status: str = "ok"
    message: str = ""
    t_stop: float = 0.0
    seed: int | None = None
    controller: str = ""
    settings: dict = field(default_factory=dict)
    environment: dict = field(default_factory=dict)
    thrusters: dict = field(default_factory=dict)
    thruster_info: dict = field(default_factory=dict)

    def __getattr__(self, name):
        # only reached when normal lookup fails: a diagnostic by name, else a clear error
        if name.startswith("__") or name == "diagnostics":
            raise AttributeError(name)
        diags = self.__dict__.get("diagnostics", {})
        if name in diags:
            return diags[name]
        who = (
            f"controller {self.__dict__.get('controller')!r}"
            if self.__dict__.get("controller")
            else "this run"
        )
        have = ", ".join(diags) or "none"
        kind = "diagnostic" if name in DIAGNOSTICS else "series or diagnostic"
        raise AttributeError(
            f"Result has no {kind} {name!r}: {who} does not record it "
            f"(its diagnostics: {have}; see Result.diagnostics)"
        )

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
        """The core series by name, plus the derived errors ``eta_e``, ``eta_e_dot``.

        The controller's own signals are in :attr:`diagnostics`.
        """
        out = {k: getattr(self, k) for k in SERIES}
        out.update(self.environment)
        out.update(self.thrusters)
        out["eta_e"] = self.eta_e
        out["eta_e_dot"] = self.eta_e_dot
        return out

    # --- columns: one naming scheme for data frames and CSV files ----------
    def diagnostic_signals(self) -> list[Signal]:
        """The :class:`~auvtrack.signals.Signal` of each diagnostic, in order."""
        diag = [self.diagnostic_info.get(k, DIAGNOSTICS.get(k)) for k in self.diagnostics]
        missing = [k for k, s in zip(self.diagnostics, diag, strict=True) if s is None]
        if missing:
            raise ValueError(
                f"diagnostic_info: no channels, unit or description for "
                f"{missing} (not in auvtrack.signals.DIAGNOSTICS)"
            )
        return [s for s in diag if s is not None]  # all of them, after the check

    def signals(self) -> list[Signal]:
        """The :class:`~auvtrack.signals.Signal` of every series: core, environment,
        thrusters, diagnostics."""
        return (
            [CORE[k] for k in (*SERIES, "eta_e", "eta_e_dot")]
            + [ENVIRONMENT[k] for k in self.environment]
            + [self.thruster_info[k] for k in self.thrusters]
            + self.diagnostic_signals()
        )

    def columns(self) -> dict:
        """Every channel as a (n,) column, named by :mod:`auvtrack.signals`'s rule.

        ``t``, ``eta_x``, ``eta_y``, ``eta_psi``, ``nu_u``, ..., ``tau_X``, ``tau_Y``,
        ``tau_N``, ``tau_cmd_X``, ..., ``eta_e_x``, ..., the environment series, the
        thrusters' (``thrust_port``, ``thrust_starboard``, ...), then the diagnostics
        (``s_x``, ``m_hat_11``, ``chi_X``, ``J_hat``, ...). :meth:`to_dataframe` and
        the CSV writers use these; :attr:`units` has the same keys.
        """
        arrays = {**self.series(), **self.diagnostics}
        out = {}
        for sig in self.signals():
            arr = np.asarray(arrays[sig.name])
            if not sig.channels:
                out[sig.name] = arr
            else:
                for i, col in enumerate(sig.columns):
                    out[col] = arr[:, i]
        return out

    @property
    def units(self) -> dict:
        """Unit of each column of :meth:`columns` (``"m"``, ``"rad/s"``, ``"N m"``, ``"-"``)."""
        return {
            col: unit
            for sig in self.signals()
            for col, unit in zip(sig.columns, sig.units, strict=False)
        }

    @property
    def descriptions(self) -> dict:
        """One-line description of each column of :meth:`columns` (its signal's)."""
        return {col: sig.description for sig in self.signals() for col in sig.columns}

    def verdict(self, t0: float = 10.0, **thresholds) -> str:
        """Did this run track? "tracked", "diverged" or the first failure rule broken
        (:func:`auvtrack.metrics.verdict` of :func:`~auvtrack.metrics.summary` from ``t0``;
        ``thresholds`` are its keyword arguments ``max_peak_error``, ``max_final_error``,
        ``max_saturated``). :attr:`status` only says whether the run finished."""
        return summary(self, t0, **thresholds)["verdict"]

    def meta(self) -> dict:
        """Status, seed, controller, settings, the diagnostics' signals and, with thrusters,
        the thruster series' signals (JSON friendly)."""
        out = {
            "status": self.status,
            "message": self.message,
            "t_stop": self.t_stop,
            "seed": self.seed,
            "controller": self.controller,
            "settings": self.settings,
            "diagnostics": _describe(self.diagnostic_signals()),
        }
        if self.thrusters:  # absent without thrusters: the files of other runs are unchanged
            out["thrusters"] = _describe(self.thruster_info[k] for k in self.thrusters)
        return out

    def to_dataframe(self):
        """A pandas DataFrame of :meth:`columns`; ``df.attrs["units"]`` holds :attr:`units`."""
        import pandas as pd  # deferred: optional (tests and notebooks), slow to import

        df = pd.DataFrame(self.columns())
        df.attrs["units"] = self.units
        return df

    # --- files -------------------------------------------------------------
    def _arrays(self) -> dict:
        data = dict(self.series())
        for k, v in self.diagnostics.items():
            data[DIAG_PREFIX + k] = v
        return data

    def save_npz(self, path) -> Path:
        """Write every series, the diagnostics (as ``diag_<name>``) and the metadata
        (as JSON) to a compressed ``.npz``, atomically."""
        return save_npz(path, meta=json.dumps(self.meta()), **self._arrays())  # atomic

    def save_mat(self, path) -> Path:
        """Write every series and the diagnostics (as ``diag_<name>``) to a MATLAB
        ``.mat`` file (v5), metadata as a JSON string, atomically."""
        data = self._arrays()
        data["status"] = self.status
        data["meta_json"] = json.dumps(self.meta())
        return save_mat(path, data)  # atomic

    @classmethod
    def load_npz(cls, path) -> Result:
        """Read a file written by :meth:`save_npz`."""
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            kw = {k: z[k] for k in SERIES}
            diags = {k[len(DIAG_PREFIX) :]: z[k] for k in z.files if k.startswith(DIAG_PREFIX)}
            env = {k: z[k] for k in ENVIRONMENT_SERIES if k in z.files}
            thr_info = _signals(meta.get("thrusters", {}))
            thr = {k: z[k] for k in THRUSTER_SERIES if k in thr_info and k in z.files}
        info = _signals(meta.get("diagnostics", {}))
        # keep the order the controller declared (the meta's), not the archive's
        order = list(info) + [k for k in diags if k not in info]
        return cls(
            **kw,
            diagnostics={k: diags[k] for k in order if k in diags},
            diagnostic_info=info,
            environment=env,
            thrusters=thr,
            thruster_info={k: thr_info[k] for k in thr},
            status=meta["status"],
            message=meta["message"],
            t_stop=meta["t_stop"],
            seed=meta["seed"],
            controller=meta["controller"],
            settings=meta["settings"],
        )
