"""Names, units and one-line descriptions of the signals a run records.

Two tables: :data:`CORE`, the series every run has (time, pose, velocity,
reference, input, and the tracking errors derived from them), and
:data:`DIAGNOSTICS`, the internal signals a controller may declare in
``Controller.diagnostics`` (a controller with a signal of its own adds it in
``Controller.diagnostic_info``).

Column names (``Result.columns()``, ``Result.to_dataframe()`` and every CSV of
time series) follow one rule:

* a scalar series is one column under its own name (``t``, ``J_hat``);
* a 3-vector is one column per channel, ``<name>_<channel>``, the channel named
  after the coordinates the vector lives in:

  - inertial pose and its derivatives (``eta``, ``eta_d``, ``eta_d_dot``,
    ``eta_d_ddot``, ``eta_e``, ``eta_e_dot``, and the inertial-frame diagnostics
    ``s``, ``f_hat``, ``delta_m``): ``x``, ``y``, ``psi``;
  - body velocity ``nu``: ``u``, ``v``, ``r`` (SNAME);
  - body force and moment (``tau``, ``tau_cmd``, and ``chi``, which is added to
    the commanded force): ``X``, ``Y``, ``N`` (SNAME);
  - the diagonal of a 3 x 3 matrix (``m_hat`` = diag of M_hat): ``11``, ``22``, ``33``.

Units are SI with radians. ``"-"`` marks a quantity without one physical unit
(network weights, the critic's cost and Bellman error, which mix metres and
radians through the filter error).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple


class Signal(NamedTuple):
    """One recorded signal: a scalar series or a vector with named channels.

    Attributes
    ----------
    name : str
        Name of the series (``Result`` attribute, file key).
    channels : tuple of str
        Channel suffixes of a vector, ``()`` for a scalar series.
    units : tuple of str
        One unit per channel (one for a scalar).
    description : str
        One line: what it is, with the paper's equation where there is one.
    """

    name: str
    channels: tuple[str, ...]
    units: tuple[str, ...]
    description: str

    @property
    def size(self) -> int:
        """Entries per sample: 1 for a scalar, else the number of channels."""
        return len(self.channels) or 1

    @property
    def columns(self) -> tuple[str, ...]:
        """Column names: ``(name,)`` for a scalar, else ``name_<channel>`` per channel."""
        if not self.channels:
            return (self.name,)
        return tuple(f"{self.name}_{c}" for c in self.channels)


POSE = ("x", "y", "psi")
BODY_VELOCITY = ("u", "v", "r")
FORCE = ("X", "Y", "N")
DIAGONAL = ("11", "22", "33")

_M = ("m", "m", "rad")
_MS = ("m/s", "m/s", "rad/s")
_MS2 = ("m/s^2", "m/s^2", "rad/s^2")
_N = ("N", "N", "N m")


def _table(*signals: Signal) -> dict[str, Signal]:
    return {s.name: s for s in signals}


CORE: dict[str, Signal] = _table(
    Signal("t", (), ("s",), "time"),
    Signal("eta", POSE, _M, "pose [x, y, psi], inertial frame (eq. 1)"),
    Signal("nu", BODY_VELOCITY, _MS, "body velocity [u, v, r] (eq. 1)"),
    Signal("eta_d", POSE, _M, "reference pose eta_d"),
    Signal("eta_d_dot", POSE, _MS, "reference velocity, time derivative of eta_d"),
    Signal("eta_d_ddot", POSE, _MS2, "reference acceleration, second derivative of eta_d"),
    Signal("tau_cmd", FORCE, _N, "commanded force and moment, before the saturation of eq. (2)"),
    Signal("tau", FORCE, _N, "applied force and moment, after the saturation of eq. (2)"),
    Signal("eta_e", POSE, _M, "tracking error eta - eta_d (eq. 3), yaw wrapped to [-pi, pi)"),
    Signal("eta_e_dot", POSE, _MS, "tracking error derivative R(psi) nu - eta_d_dot (eq. 6)"),
)
"""The series every run has; ``eta_e`` and ``eta_e_dot`` are derived from the others."""

RECORDED = ("t", "eta", "nu", "eta_d", "eta_d_dot", "eta_d_ddot", "tau_cmd", "tau")
"""The core series a Result stores (the others of :data:`CORE` are computed from them)."""

DIAGNOSTICS: dict[str, Signal] = _table(
    Signal(
        "s",
        POSE,
        _MS,
        "filter error s = Lambda eta_e + eta_e_dot (eq. 4), or the "
        "controller's analogue (PID: e' + (k_p/k_d) e; backstepping, "
        "B-ORL: z2; L-ORL: B^T P X)",
    ),
    Signal(
        "f_hat",
        POSE,
        _MS2,
        "estimate of f(xi) of eq. (7): ESO x3_hat (eq. 10), RBF "
        "identifier plus known terms, or the nominal model",
    ),
    Signal("m_hat", DIAGONAL, ("kg", "kg", "kg m^2"), "inertia estimate diag(M_hat) (eq. 38)"),
    Signal("chi", FORCE, _N, "auxiliary saturation state chi (eq. 41), body frame"),
    Signal("delta_m", POSE, _MS2, "intermediate control delta_m (eq. 29), inertial frame"),
    Signal(
        "wa_norm",
        (),
        ("-",),
        "Frobenius norm of the actor weights ||W_a|| (eq. 35), all actor networks together",
    ),
    Signal(
        "wc_norm",
        (),
        ("-",),
        "Frobenius norm of the critic weights ||W_c|| (eq. 34), all critic networks together",
    ),
    Signal("J_hat", (), ("-",), "critic output J_hat = K_s s^T s + W_c^T phi(s) (eq. 28)"),
    Signal("e_c", (), ("-",), "Bellman error e_c (eqs. 32, 33)"),
)
"""Diagnostics a controller may declare by name alone."""

ENVIRONMENT: dict[str, Signal] = _table(
    Signal("nu_c", BODY_VELOCITY, _MS, "ocean current in the body frame nu_c = [R(psi)^T v_c; 0]"),
    Signal(
        "tau_env",
        FORCE,
        _N,
        "force of the waves and the disturbance series, body frame, "
        "over the step (inputs at its midpoint)",
    ),
    Signal("wave_elevation", (), ("m",), "wave elevation zeta(t) the wave force comes from"),
    Signal(
        "tau_sat",
        FORCE,
        _N,
        "saturated command sat(tau_cmd) of eq. (2) that drives the "
        "actuator dynamics (tau is then their state)",
    ),
    Signal(
        "allocation_error",
        FORCE,
        _N,
        "part of the saturated command the thrusters cannot produce, tau_sat - B f_c "
        "(control allocation)",
    ),
)
"""The environment series a run records when it has a current, waves, a disturbance
series or actuator dynamics (:attr:`auvtrack.Result.environment`)."""

THRUSTER_SERIES = ("thrust_cmd", "thruster_state", "thrust")
"""The per-thruster series a run with thrusters records (:attr:`auvtrack.Result.thrusters`),
one channel per thruster (:func:`thruster_signals`)."""


def thruster_signals(labels, has_curve) -> dict[str, Signal]:
    """The :class:`Signal` of each of :data:`THRUSTER_SERIES` for a layout whose thrusters
    are named ``labels`` (the channels: ``thrust_port``, ``thrust_starboard``, ...) and have
    a thrust curve where ``has_curve`` is true (their state a shaft speed, else a force)."""
    labels = tuple(labels)
    force = ("N",) * len(labels)
    state = tuple("rad/s" if c else "N" for c in has_curve)
    if len(state) != len(labels):
        raise ValueError(f"thruster_signals: {len(labels)} labels, {len(state)} curve flags")
    return _table(
        Signal(
            "thrust_cmd",
            labels,
            force,
            "force allocated to each thruster, f_c of the saturated command tau_sat "
            "(weighted pseudo-inverse with redistribution)",
        ),
        Signal(
            "thruster_state",
            labels,
            state,
            "each thruster's state: its shaft speed n (a thrust curve; in the curve's "
            "units) or its force (a force lag); 0 for a thruster without dynamics",
        ),
        Signal(
            "thrust",
            labels,
            force,
            "force each thruster produces: k n|n| of its shaft speed, its force state, "
            "or f_c at once without dynamics; tau = B f",
        ),
    )


def resolve(
    declared, extra: Mapping[str, Signal] | None = None, *, owner: str = "controller"
) -> tuple[Signal, ...]:
    """The :class:`Signal` of each declared ``(name, size)``, in order.

    Looks ``name`` up in ``extra`` first (a controller's own signals), then in
    :data:`DIAGNOSTICS`. Raises ``ValueError`` naming ``owner`` for an unknown
    name, a size that does not match the signal's channels, a duplicate, or a
    name that is also a core series.
    """
    extra = dict(extra or {})
    out, seen = [], set()
    for entry in declared:
        try:
            name, size = entry
        except (TypeError, ValueError):
            raise ValueError(f"{owner}: diagnostics entry {entry!r} is not (name, size)") from None
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"{owner}: diagnostic name {name!r} is not an identifier")
        if name in CORE:
            raise ValueError(f"{owner}: diagnostic {name!r} clashes with a core series")
        if name in seen:
            raise ValueError(f"{owner}: diagnostic {name!r} declared twice")
        seen.add(name)
        sig = extra.get(name, DIAGNOSTICS.get(name))
        if sig is None:
            raise ValueError(
                f"{owner}: diagnostic {name!r} has no unit and description; "
                f"add a Signal for it to diagnostic_info (known: "
                f"{', '.join(DIAGNOSTICS)})"
            )
        if isinstance(size, bool) or not isinstance(size, int) or size != sig.size:
            raise ValueError(
                f"{owner}: diagnostic {name!r} declared with size {size!r}, "
                f"its signal has {sig.size}"
            )
        if len(sig.units) != sig.size:
            raise ValueError(
                f"{owner}: diagnostic {name!r} has {len(sig.units)} units for {sig.size} channels"
            )
        out.append(sig)
    return tuple(out)
