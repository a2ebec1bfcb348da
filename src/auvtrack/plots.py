"""Figures of a run and of the paper's experiment (Figs. 2-11), one function per figure.

Every function takes :class:`~auvtrack.sim.Result` objects and returns a
:class:`matplotlib.figure.Figure`; nothing is shown on screen (Agg backend).
Functions that compare controllers take ``results``: a mapping
``{label: Result}`` or a sequence of Results (labelled by their controller).

The desired body velocity plotted beside nu is
``nu_d = R(psi_d)^T eta_d_dot`` (the velocity, in the frame of the desired
heading, that moves the vehicle along the reference), i.e.
``u_d = cos(psi_d) x_d' + sin(psi_d) y_d'``, ``v_d = -sin(psi_d) x_d' + cos(psi_d) y_d'``,
``r_d = psi_d'``. For the paper's reference psi_d is the tangent heading, so
``v_d = 0`` and ``u_d`` is the path speed.

Long series are thinned for drawing (at most ``MAX_POINTS`` points per line,
keeping each bucket's extreme values so peaks survive); metrics never use the
thinned data.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

DPI = 110
MAX_POINTS = 4000
CHANNELS = (("x", "m"), ("y", "m"), (r"\psi", "rad"))
LABELS = {"proposed": "Proposed", "l-orl": "L-ORL", "b-orl": "B-ORL", "pid": "PID",
          "backstepping": "Backstepping"}
COLORS = {"Proposed": "tab:red", "L-ORL": "tab:blue", "B-ORL": "tab:green", "PID": "tab:purple",
          "Backstepping": "tab:brown", "desired": "black"}
PAPER_ORDER = ("proposed", "l-orl", "b-orl")


# --------------------------------------------------------------------------- helpers
def label_of(res) -> str:
    """Display name of a result's controller ("L-ORL" for "l-orl")."""
    return LABELS.get(res.controller, res.controller or "run")


def _as_mapping(results) -> dict:
    if hasattr(results, "t") and hasattr(results, "eta"):
        results = [results]
    if isinstance(results, Mapping):
        return dict(results)
    out = {}
    for r in results:
        name = label_of(r)
        while name in out:
            name += "'"
        out[name] = r
    return out


def _color(label, i):
    return COLORS.get(label, f"C{i % 10}")


def _legend_label(label, res) -> str:
    if getattr(res, "status", "ok") != "ok":
        return f"{label} (diverged at {res.t_stop:.1f} s)"
    return label


def _thin(t, y, max_points=MAX_POINTS):
    """Thin (t, y) to about max_points, keeping each bucket's min and max."""
    t = np.asarray(t)
    y = np.asarray(y)
    n = t.shape[0]
    if n <= max_points:
        return t, y
    b = max(int(np.ceil(2 * n / max_points)), 2)
    m = (n // b) * b
    tb = t[:m].reshape(-1, b)
    yb = y[:m].reshape(-1, b)
    with np.errstate(invalid="ignore"):
        safe = np.where(np.isnan(yb), 0.0, yb)
        i_min = np.argmin(safe, axis=1)
        i_max = np.argmax(safe, axis=1)
    rows = np.arange(yb.shape[0])
    lo, hi = np.minimum(i_min, i_max), np.maximum(i_min, i_max)
    tt = np.stack([tb[rows, lo], tb[rows, hi]], 1).ravel()
    yy = np.stack([yb[rows, lo], yb[rows, hi]], 1).ravel()
    if m < n:
        tt = np.concatenate([tt, t[m:]])
        yy = np.concatenate([yy, y[m:]])
    return tt, yy


def _plot(ax, t, y, **kw):
    tt, yy = _thin(t, y)
    return ax.plot(tt, yy, **kw)


def _all_nan(*arrays) -> bool:
    return all(np.asarray(a).size == 0 or np.all(~np.isfinite(np.asarray(a, dtype=float)))
               for a in arrays)


def _finish(fig, title):
    # fixed margins instead of tight_layout: as readable here and ~3x faster to draw
    fig.suptitle(title)
    lines = title.count("\n") + 1
    h = fig.get_figheight()
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.5 / h + 0.03,
                        top=1.0 - (0.3 + 0.25 * lines) / h, hspace=0.18)
    return fig


def desired_body_velocity(res) -> np.ndarray:
    """nu_d = R(psi_d)^T eta_d_dot: desired [u, v, r] [m/s, m/s, rad/s]; (n, 3)."""
    psi = res.eta_d[:, 2]
    c, s = np.cos(psi), np.sin(psi)
    xd, yd, rd = res.eta_d_dot.T
    return np.stack([c * xd + s * yd, -s * xd + c * yd, rd], 1)


def _inset(ax, bounds=(0.45, 0.5, 0.5, 0.42)):
    axi = ax.inset_axes(bounds)
    axi.tick_params(labelsize=7)
    axi.grid(alpha=0.3)
    return axi


def _steady_ylim(axi, arrays, t_arrays, t0):
    vals = [np.abs(a[t >= t0]) for a, t in zip(arrays, t_arrays) if np.any(t >= t0)]
    vals = [v[np.isfinite(v)] for v in vals]
    vals = [v for v in vals if v.size]
    if vals:
        m = max(float(v.max()) for v in vals)
        if m > 0:
            axi.set_ylim(-1.1 * m, 1.1 * m)


# --------------------------------------------------------------------------- figures
def path_figure(results, *, title="Desired and actual paths in the horizontal plane") -> Figure:
    """x-y path of each result beside the desired path (Fig. 2)."""
    results = _as_mapping(results)
    fig, (ax, axi) = plt.subplots(1, 2, figsize=(10, 4.2), width_ratios=(2.6, 1.0))
    first = next(iter(results.values()))
    for a in (ax, axi):
        a.plot(first.eta_d[:, 0], first.eta_d[:, 1], "k--", lw=1.3, label="desired")
        a.plot(*first.eta[0, :2], "ko", ms=4, label="start")
        a.set_xlabel("x [m]")
        a.grid(alpha=0.3)
    for i, (lab, r) in enumerate(results.items()):
        xx, yy = r.eta[:, 0], r.eta[:, 1]
        step = max(len(xx) // MAX_POINTS, 1)
        ax.plot(xx[::step], yy[::step], color=_color(lab, i), lw=1.1,
                label=_legend_label(lab, r))
        m = r.t <= 10.0
        axi.plot(xx[m], yy[m], color=_color(lab, i), lw=1.0)
    ax.set_ylabel("y [m]")
    ax.legend(loc="best", fontsize=8)
    # zoom on the start, where the controllers differ most
    axi.set_xlim(-2.5, 8.0)
    axi.set_ylim(-1.5, 6.0)
    axi.set_title("zoom: first 10 s", fontsize=9)
    fig = _finish(fig, title)
    fig.subplots_adjust(left=0.07, wspace=0.18)
    return fig


def _channels_figure(results, key, ylabel_fmt, title, *, zoom_t0=10.0) -> Figure:
    results = _as_mapping(results)
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    for c, (ax, (ch, unit)) in enumerate(zip(axes, CHANNELS)):
        arrs, ts = [], []
        for i, (lab, r) in enumerate(results.items()):
            y = getattr(r, key)[:, c]
            _plot(ax, r.t, y, color=_color(lab, i), lw=1.0, label=_legend_label(lab, r))
            arrs.append(y)
            ts.append(r.t)
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylabel(ylabel_fmt.format(ch=ch, unit=unit))
        ax.grid(alpha=0.3)
        t_end = max(float(r.t[-1]) for r in results.values())
        if zoom_t0 is not None and t_end > zoom_t0 + 1.0:
            axi = _inset(ax, (0.4, 0.45, 0.57, 0.5))
            for i, (lab, r) in enumerate(results.items()):
                m = r.t >= zoom_t0
                _plot(axi, r.t[m], getattr(r, key)[m, c], color=_color(lab, i), lw=0.8)
            _steady_ylim(axi, arrs, ts, zoom_t0)
            axi.set_title(f"t ≥ {zoom_t0:g} s", fontsize=7, pad=2)
    axes[0].legend(loc="upper left", fontsize=8, ncol=2)
    axes[-1].set_xlabel("t [s]")
    return _finish(fig, title)


def errors_figure(results, *, title="Tracking errors η_e = η − η_d") -> Figure:
    """Tracking errors per channel (Fig. 3), with a zoom on t >= 10 s."""
    return _channels_figure(results, "eta_e", r"$\eta_{{e,{ch}}}$ [{unit}]", title)


def error_derivatives_figure(results, *,
                             title="Tracking error derivatives η̇_e = R(ψ)ν − η̇_d") -> Figure:
    """Derivatives of the tracking errors (Fig. 4), with a zoom on t >= 10 s."""
    return _channels_figure(results, "eta_e_dot", r"$\dot\eta_{{e,{ch}}}$ [{unit}/s]", title)


def comprehensive_error_figure(results, *, title="Comprehensive tracking error z = ‖η_e‖",
                               zoom=(10.0, None)) -> Figure:
    """z = ||eta_e|| (Figs. 5 and 11): linear axis plus an inset over ``zoom`` = (t0, t1)."""
    results = _as_mapping(results)
    fig, ax = plt.subplots(figsize=(8, 4.2))
    zs = {}
    for i, (lab, r) in enumerate(results.items()):
        z = np.linalg.norm(r.eta_e, axis=1)
        zs[lab] = z
        _plot(ax, r.t, z, color=_color(lab, i), lw=1.0, label=_legend_label(lab, r))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("z [-] (m and rad combined)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    t_end = max(float(r.t[-1]) for r in results.values())
    t0, t1 = zoom[0], (zoom[1] if zoom[1] is not None else t_end)
    if t_end > t0 + 1.0:
        axi = _inset(ax, (0.4, 0.42, 0.57, 0.52))
        top = 0.0
        for i, (lab, r) in enumerate(results.items()):
            m = (r.t >= t0) & (r.t <= t1)
            _plot(axi, r.t[m], zs[lab][m], color=_color(lab, i), lw=0.8)
            v = zs[lab][m]
            v = v[np.isfinite(v)]
            if v.size:
                top = max(top, float(v.max()))
        if top > 0:
            axi.set_ylim(0.0, 1.1 * top)
        axi.set_xlim(t0, t1)
        axi.set_title(f"zoom {t0:g}–{t1:g} s", fontsize=7, pad=2)
    return _finish(fig, title)


def velocities_figure(result, *, title=None) -> Figure:
    """Body velocities nu against nu_d = R(psi_d)^T eta_d_dot (Fig. 6)."""
    r = result
    title = title or f"Velocity states and desired velocities ({label_of(r)})"
    nud = desired_body_velocity(r)
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for c, (ax, name, unit) in enumerate(zip(axes, ("u", "v", "r"), ("m/s", "m/s", "rad/s"))):
        _plot(ax, r.t, r.nu[:, c], color="tab:red", lw=1.0, label=f"${name}$")
        _plot(ax, r.t, nud[:, c], color="k", ls="--", lw=1.0, label=f"${name}_d$")
        ax.set_ylabel(f"${name}$ [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    return _finish(fig, title + "\n(desired: ν_d = R(ψ_d)ᵀ η̇_d)")


def inputs_figure(result, *, title=None, tau_max=None, zoom_t=(0.0, 5.0)) -> Figure:
    """Commanded and applied input with the limits ±tau_max dashed (Fig. 7)."""
    r = result
    title = title or f"Control input δ ({label_of(r)})"
    if tau_max is None:
        tau_max = (r.settings or {}).get("tau_max", (80.0, 80.0, 5.0))
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    names = (r"$\delta_x$ [N]", r"$\delta_y$ [N]", r"$\delta_\psi$ [N m]")
    for c, ax in enumerate(axes):
        _plot(ax, r.t, r.tau_cmd[:, c], color="0.6", lw=0.8, label="commanded")
        _plot(ax, r.t, r.tau[:, c], color="tab:red", lw=1.0, label="applied (saturated)")
        for sgn in (1, -1):
            ax.axhline(sgn * tau_max[c], color="k", ls="--", lw=0.9,
                       label="±limit" if sgn == 1 else None)
        ax.set_ylabel(names[c])
        ax.grid(alpha=0.3)
        lim = 1.6 * tau_max[c]
        ax.set_ylim(-lim, lim)
        if r.t[-1] > zoom_t[1] + 1.0:
            axi = _inset(ax, (0.55, 0.58, 0.42, 0.38))
            m = (r.t >= zoom_t[0]) & (r.t <= zoom_t[1])
            axi.plot(r.t[m], r.tau_cmd[m, c], color="0.6", lw=0.7)
            axi.plot(r.t[m], r.tau[m, c], color="tab:red", lw=0.8)
            for sgn in (1, -1):
                axi.axhline(sgn * tau_max[c], color="k", ls="--", lw=0.7)
            axi.set_ylim(-lim, lim)
            axi.set_title(f"{zoom_t[0]:g}–{zoom_t[1]:g} s", fontsize=7, pad=2)
    axes[0].legend(loc="lower left", fontsize=8, ncol=3)
    axes[-1].set_xlabel("t [s]")
    return _finish(fig, title)


def weight_norms_figure(result, *, title=None) -> Figure:
    """||W_a|| and ||W_c|| over time (Fig. 8)."""
    r = result
    title = title or f"Norms of actor and critic NN weights ({label_of(r)})"
    fig, ax = plt.subplots(figsize=(8, 4))
    _plot(ax, r.t, r.wa_norm, color="tab:red", lw=1.0, label=r"$\|\hat W_a\|$ (actor)")
    _plot(ax, r.t, r.wc_norm, color="tab:blue", lw=1.0, label=r"$\|\hat W_c\|$ (critic)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("weight norm [-]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _finish(fig, title)


def cost_figure(result, *, title=None) -> Figure:
    """Critic output J_hat (Fig. 9), log axis since it falls by orders of magnitude."""
    r = result
    title = title or f"Cost function Ĵ ({label_of(r)})"
    fig, ax = plt.subplots(figsize=(8, 4))
    j = np.asarray(r.J_hat, dtype=float)
    positive = np.all(j[np.isfinite(j)] > 0) if np.any(np.isfinite(j)) else False
    _plot(ax, r.t, j, color="tab:red", lw=1.0, label=r"$\hat J$")
    if positive:
        ax.set_yscale("log")
        ax.set_ylabel(r"$\hat J$ [-] (log scale)")
    else:
        ax.set_yscale("symlog", linthresh=1e-2)
        ax.set_ylabel(r"$\hat J$ [-] (symlog scale)")
    ax.set_xlabel("t [s]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    if r.t[-1] > 6.0:
        axi = _inset(ax, (0.5, 0.5, 0.46, 0.42))
        m = r.t <= 5.0
        axi.plot(r.t[m], j[m], color="tab:red", lw=0.8)
        axi.set_title("first 5 s (linear)", fontsize=7, pad=2)
    return _finish(fig, title)


def bellman_error_figure(result, *, title=None) -> Figure:
    """Bellman error e_c (Fig. 10), symlog axis plus a linear zoom on the start."""
    r = result
    title = title or f"Bellman error e_c ({label_of(r)})"
    fig, ax = plt.subplots(figsize=(8, 4))
    e = np.asarray(r.e_c, dtype=float)
    _plot(ax, r.t, e, color="tab:red", lw=0.9, label=r"$e_c$")
    fin = np.abs(e[np.isfinite(e)])
    lt = max(float(np.percentile(fin, 50)) if fin.size else 1e-3, 1e-6)
    ax.set_yscale("symlog", linthresh=lt)
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$e_c$ [-] (symlog scale)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return _finish(fig, title)


def observer_figure(result, *, title=None) -> Figure:
    """ESO estimate f_hat and inertia estimate m_hat (not in the paper)."""
    r = result
    title = title or f"Estimates f̂ and M̂ ({label_of(r)})"
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for c, name in enumerate(("x", "y", r"\psi")):
        _plot(axes[0], r.t, r.f_hat[:, c], color=f"C{c}", lw=0.9, label=rf"$\hat f_{name}$")
        _plot(axes[1], r.t, r.m_hat[:, c], color=f"C{c}", lw=0.9,
              label=rf"$\hat m_{{{c + 1}{c + 1}}}$")
    axes[0].set_ylabel(r"$\hat f$ [m/s², m/s², rad/s²]")
    axes[1].set_ylabel(r"$\hat M$ diagonal [kg, kg, kg m²]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, ncol=3)
    axes[-1].set_xlabel("t [s]")
    return _finish(fig, title)


# --------------------------------------------------------------------------- saving
def save(fig: Figure, path, dpi: int = DPI) -> Path:
    """Save ``fig`` as PNG at ``dpi`` and close it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def run_figures(result, out_dir, *, prefix: str = "") -> list[Path]:
    """Every figure of one run, as PNGs in ``out_dir``; returns the paths written.

    Figures whose signals are all NaN for this controller (e.g. weight norms of
    PID) are skipped.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    r = result
    lab = label_of(r)
    specs = [
        ("path", (r.eta, r.eta_d), lambda: path_figure({lab: r})),
        ("tracking_errors", (r.eta,), lambda: errors_figure({lab: r})),
        ("error_derivatives", (r.nu,), lambda: error_derivatives_figure({lab: r})),
        ("comprehensive_error", (r.eta,), lambda: comprehensive_error_figure({lab: r})),
        ("velocities", (r.nu,), lambda: velocities_figure(r)),
        ("inputs", (r.tau_cmd, r.tau), lambda: inputs_figure(r)),
        ("weight_norms", (r.wa_norm, r.wc_norm), lambda: weight_norms_figure(r)),
        ("cost", (r.J_hat,), lambda: cost_figure(r)),
        ("bellman_error", (r.e_c,), lambda: bellman_error_figure(r)),
        ("estimates", (r.f_hat, r.m_hat), lambda: observer_figure(r)),
    ]
    paths = []
    for name, signals, make in specs:
        if len(r.t) < 2 or _all_nan(*signals):
            continue
        paths.append(save(make(), out / f"{prefix}{name}.png"))
    return paths


# --------------------------------------------------------------------------- paper figures
def _paper_subset(results) -> dict:
    results = _as_mapping(results)
    wanted = [LABELS[k] for k in PAPER_ORDER]
    sub = {k: results[k] for k in wanted if k in results}
    return sub or results


def fig02_trajectories(results) -> Figure:
    """Fig. 2: desired and actual trajectories of the proposed, L-ORL and B-ORL."""
    return path_figure(_paper_subset(results),
                       title="Fig. 2: desired and actual trajectories (proposed, L-ORL, B-ORL)")


def fig03_tracking_errors(results) -> Figure:
    """Fig. 3: tracking errors of the three controllers."""
    return errors_figure(_paper_subset(results),
                         title="Fig. 3: tracking errors η_e (proposed, L-ORL, B-ORL)")


def fig04_error_derivatives(results) -> Figure:
    """Fig. 4: tracking error derivatives of the three controllers."""
    return error_derivatives_figure(
        _paper_subset(results), title="Fig. 4: tracking error derivatives (proposed, L-ORL, B-ORL)")


def fig05_comprehensive_error(results) -> Figure:
    """Fig. 5: comprehensive tracking error z."""
    return comprehensive_error_figure(
        _paper_subset(results), title="Fig. 5: comprehensive tracking error z = ‖η_e‖")


def fig06_velocities(result) -> Figure:
    """Fig. 6: velocity states of the proposed controller and their desired values."""
    return velocities_figure(result, title="Fig. 6: velocity states vs desired (proposed)")


def fig07_control_input(result) -> Figure:
    """Fig. 7: control input of the proposed controller with its limits."""
    return inputs_figure(result, title="Fig. 7: control input δ of the proposed controller")


def fig08_weight_norms(result) -> Figure:
    """Fig. 8: norms of the actor and critic weights."""
    return weight_norms_figure(result, title="Fig. 8: norms of actor and critic NN weights "
                                             "(proposed)")


def fig09_cost(result) -> Figure:
    """Fig. 9: the critic's cost function J_hat."""
    return cost_figure(result, title="Fig. 9: cost function Ĵ (proposed)")


def fig10_bellman_error(result) -> Figure:
    """Fig. 10: the Bellman error e_c."""
    return bellman_error_figure(result, title="Fig. 10: Bellman error e_c (proposed)")


def fig11_noise_z(results, *, window=(50.0, 55.0)) -> Figure:
    """Fig. 11: z with sensor noise, inset zoomed on the noise window."""
    t0, t1 = window
    return comprehensive_error_figure(
        _paper_subset(results),
        title=f"Fig. 11: comprehensive error z with sensor noise ({t0:g} < t < {t1:g} s)",
        zoom=(max(t0 - 5.0, 0.0), t1 + 10.0))


PAPER_FIGURES = (
    ("fig02_trajectories", fig02_trajectories, "nominal", "all"),
    ("fig03_tracking_errors", fig03_tracking_errors, "nominal", "all"),
    ("fig04_error_derivatives", fig04_error_derivatives, "nominal", "all"),
    ("fig05_comprehensive_error", fig05_comprehensive_error, "nominal", "all"),
    ("fig06_velocities", fig06_velocities, "nominal", "proposed"),
    ("fig07_control_input", fig07_control_input, "nominal", "proposed"),
    ("fig08_weight_norms", fig08_weight_norms, "nominal", "proposed"),
    ("fig09_cost", fig09_cost, "nominal", "proposed"),
    ("fig10_bellman_error", fig10_bellman_error, "nominal", "proposed"),
    ("fig11_noise_z", fig11_noise_z, "noise", "all"),
)


def paper_figures(nominal, noisy, out_dir, *, window=(50.0, 55.0)) -> list[Path]:
    """Figs. 2-11 as ``fig02_*.png`` ... ``fig11_*.png`` in ``out_dir``.

    Parameters
    ----------
    nominal, noisy : mapping {label: Result} or sequence of Results
        Runs without and with sensor noise; the single-controller figures use
        the proposed controller's run (label "Proposed").
    """
    out = Path(out_dir)
    sets = {"nominal": _as_mapping(nominal), "noise": _as_mapping(noisy)}
    paths = []
    for name, fn, which, scope in PAPER_FIGURES:
        res = sets[which]
        if not res:
            continue
        if scope == "proposed":
            r = res.get("Proposed")
            if r is None or len(r.t) < 2:
                continue
            fig = fn(r)
        elif which == "noise":
            fig = fn(res, window=window)
        else:
            fig = fn(res)
        paths.append(save(fig, out / f"{name}.png"))
    return paths


__all__ = ["run_figures", "paper_figures", "desired_body_velocity", "label_of", "save",
           "path_figure", "errors_figure", "error_derivatives_figure",
           "comprehensive_error_figure", "velocities_figure", "inputs_figure",
           "weight_norms_figure", "cost_figure", "bellman_error_figure", "observer_figure",
           "fig02_trajectories", "fig03_tracking_errors", "fig04_error_derivatives",
           "fig05_comprehensive_error", "fig06_velocities", "fig07_control_input",
           "fig08_weight_norms", "fig09_cost", "fig10_bellman_error", "fig11_noise_z"]
