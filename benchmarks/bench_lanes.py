"""SIMD lanes: several cases per thread in structure-of-arrays form, against scalar runs.

Run by hand (not in CI): ``python benchmarks/bench_lanes.py [--quick] [--lanes 4 8 16] [--asm]``.

The question (issue 9, item 4): a batch runs one case per thread. Would advancing L
cases in lock-step, every state variable an array of L lanes, let llvm put the lanes in
SIMD registers and run the batch faster? Measured in one process, side by side, in
interleaved rounds, best of N CPU times of the process (all runs are single-threaded):

- ``scalar``: the hand-written loop of the paper scenario (benchmarks/handwritten.py,
  with the initial pose as arguments) run for L cases one after another;
- ``lanes``: the same arithmetic, structure-of-arrays: every lane loop is innermost,
  over contiguous float64 arrays, without branches (the ``n2 >= 1e-4`` test of the
  chattering gain is a multiply by the comparison), L a compile-time constant (one
  named copy of the kernel per L, the way sim/loop.py copies its loop template), and
  a copy that reads L from the arrays' shape at run time;
  The transcendental calls (exp of the 12 RBF neurons, cos/sin of psi, sin(v), the
  angle wrap's fmod) sit in loops of their own, so the polynomial loops have no calls;
- ``plant``: the same two forms of the plant's RK4 step alone (eq. (1) of the paper
  AUV under a constant tau), to separate what the controller costs.

Every lane's recorded trajectory (eta and tau of every step) is compared with its
scalar run; with fastmath off the lanes are bit-identical (float operations in the
same order per lane; llvm may not reorder them). The fastmath line is informational
only: it changes the results, which the library cannot accept (the paper numbers
are pinned to 1e-9).

The lanes kernels use ``error_model="numpy"`` (a division by zero gives inf instead of
raising), which removes the zero test before every division by a lane value; it does
not change any result. ``--asm`` prints how many packed double instructions the
compiled lane kernels contain. Setting ``NUMBA_LOOP_VECTORIZE=0`` (with its own
``NUMBA_CACHE_DIR``) measures the lock-step form without llvm's loop vectoriser.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import time
import types
from pathlib import Path

import numpy as np
from numba import njit

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from handwritten import reference, rk4  # noqa: E402  (eq. (1) of the paper AUV, hand-expanded)
from handwritten import run as run_handwritten  # noqa: E402

N = 12  # RBF neurons of the proposed controller
L = 0  # lanes; every compiled copy of a template binds its own constant


def initial_poses(n_lanes: int) -> np.ndarray:
    """(n_lanes, 3) initial eta, lane 0 the paper's (-2, 5, -pi/8), the others moved."""
    c = np.arange(n_lanes, dtype=float)
    return np.column_stack([-2.0 + 0.5 * c, 5.0 - 0.75 * c, -math.pi / 8 + 0.1 * c])


def plant_taus(n_lanes: int) -> np.ndarray:
    """(n_lanes, 3) constant tau [N, N, N m] of the plant-alone runs."""
    c = np.arange(n_lanes, dtype=float)
    return np.column_stack([20.0 + 5.0 * c, 5.0 - c, 0.5 - 0.1 * c])


# ---------------------------------------------------------------- scalar, one case


def run_case(n_steps, h, x0, y0, p0, out_eta, out_tau):
    """benchmarks/handwritten.py ``run`` from the initial pose (x0, y0, p0)."""
    return run_handwritten(n_steps, h, out_eta, out_tau, x0, y0, p0)


@njit(cache=True)
def plant_case(n_steps, h, x0, y0, p0, t0, t1, t2, out_eta):
    """The RK4 step of benchmarks/handwritten.py alone, tau held constant, one case."""
    x, y, p = x0, y0, p0
    u = v = r = 0.0
    for k in range(n_steps):
        x, y, p, u, v, r = rk4(x, y, p, u, v, r, t0, t1, t2, h)
        out_eta[k, 0], out_eta[k, 1], out_eta[k, 2] = x, y, p
    return 0


# ---------------------------------------------------------------- lanes: templates


def _rk4_lanes_template(h, x, y, p, u, v, r, t0, t1, t2, st, trig, kk):
    """One RK4 step of eq. (1) for L lanes in place; st (4, L), trig (3, L), kk (4, 6, L)."""
    nl = L if L > 0 else x.shape[0]  # L = 0: the lane count at run time
    for i in range(4):
        # stage input, the scalar form's ``p + h / 2 * k1[2]`` per lane
        if i == 0:
            for j in range(nl):
                st[0, j] = p[j]
                st[1, j] = u[j]
                st[2, j] = v[j]
                st[3, j] = r[j]
        else:
            a = h / 2 if i < 3 else h
            for j in range(nl):
                st[0, j] = p[j] + a * kk[i - 1, 2, j]
                st[1, j] = u[j] + a * kk[i - 1, 3, j]
                st[2, j] = v[j] + a * kk[i - 1, 4, j]
                st[3, j] = r[j] + a * kk[i - 1, 5, j]
        for j in range(nl):  # the calls, kept out of the polynomial loop
            trig[0, j] = math.cos(st[0, j])
            trig[1, j] = math.sin(st[0, j])
            trig[2, j] = math.sin(st[2, j])
        for j in range(nl):  # eq. (1), as handwritten._f
            uu, vv, rr = st[1, j], st[2, j], st[3, j]
            c, s = trig[0, j], trig[1, j]
            d11 = 0.7225 + 1.3274 * abs(uu) + 5.8664 * vv * vv
            d22 = 0.8612 + 36.2823 * abs(vv) + 8.05 * abs(rr)
            d23 = -0.1079 + 0.845 * abs(vv) + 3.45 * abs(rr)
            d32 = -0.1052 - 5.0437 * abs(vv) - 0.13 * abs(rr)
            d33 = 1.9 - 0.08 * abs(vv) + 0.75 * abs(rr)
            kk[i, 0, j] = c * uu - s * vv
            kk[i, 1, j] = s * uu + c * vv
            kk[i, 2, j] = rr
            kk[i, 3, j] = (t0[j] + 24.6612 * vv * rr - d11 * uu) / 25.8
            kk[i, 4, j] = (
                t1[j] - 25.8 * uu * rr - d22 * vv - d23 * rr - (0.01 * uu * uu + 0.5)
            ) / 24.6612
            kk[i, 5, j] = (
                t2[j]
                - (24.6612 - 25.8) * uu * vv
                - d32 * vv
                - d33 * rr
                - (-0.1 * rr**3 + trig[2, j])
            ) / 2.76
    for j in range(nl):
        x[j] += h / 6 * (kk[0, 0, j] + 2 * kk[1, 0, j] + 2 * kk[2, 0, j] + kk[3, 0, j])
        y[j] += h / 6 * (kk[0, 1, j] + 2 * kk[1, 1, j] + 2 * kk[2, 1, j] + kk[3, 1, j])
        p[j] += h / 6 * (kk[0, 2, j] + 2 * kk[1, 2, j] + 2 * kk[2, 2, j] + kk[3, 2, j])
        u[j] += h / 6 * (kk[0, 3, j] + 2 * kk[1, 3, j] + 2 * kk[2, 3, j] + kk[3, 3, j])
        v[j] += h / 6 * (kk[0, 4, j] + 2 * kk[1, 4, j] + 2 * kk[2, 4, j] + kk[3, 4, j])
        r[j] += h / 6 * (kk[0, 5, j] + 2 * kk[1, 5, j] + 2 * kk[2, 5, j] + kk[3, 5, j])


def rk4_lanes(h, x, y, p, u, v, r, t0, t1, t2, st, trig, kk):  # pragma: no cover
    """Placeholder name; each compiled copy of a template binds it to its L's RK4."""
    raise RuntimeError("templates are not meant to be called directly")


def _plant_lanes_template(n_steps, h, eta0, tau, out_eta):
    """plant_case for L lanes: eta0, tau (3, L); out_eta (n_steps, 3, L)."""
    nl = L if L > 0 else eta0.shape[1]  # L = 0: the lane count at run time
    x, y, p = eta0[0].copy(), eta0[1].copy(), eta0[2].copy()
    u, v, r = np.zeros(nl), np.zeros(nl), np.zeros(nl)
    t0, t1, t2 = tau[0].copy(), tau[1].copy(), tau[2].copy()
    st, trig, kk = np.empty((4, nl)), np.empty((3, nl)), np.empty((4, 6, nl))
    for k in range(n_steps):
        rk4_lanes(h, x, y, p, u, v, r, t0, t1, t2, st, trig, kk)
        for j in range(nl):
            out_eta[k, 0, j] = x[j]
            out_eta[k, 1, j] = y[j]
            out_eta[k, 2, j] = p[j]
    return 0


def _run_lanes_template(n_steps, h, eta0, out_eta, out_tau):
    """run_case for L lanes: eta0 (3, L); out_eta, out_tau (n_steps + 1, 3, L)."""
    nl = L if L > 0 else eta0.shape[1]  # L = 0: the lane count at run time
    x, y, p = eta0[0].copy(), eta0[1].copy(), eta0[2].copy()
    u, v, r = np.zeros(nl), np.zeros(nl), np.zeros(nl)
    lam, ks, gam = 1.2, 6.0, 0.6
    w2 = 4.0
    cen = np.linspace(-6.0, 6.0, N)
    wc = np.full((N, nl), 0.1)
    wa = np.full((N, nl), 0.1)
    phi = np.empty((N, nl))
    m0, m1, m2 = np.full(nl, 10.0), np.full(nl, 10.0), np.full(nl, 1.0)
    ch0, ch1, ch2 = np.zeros(nl), np.zeros(nl), np.zeros(nl)
    a1x, a1y, a1p = x.copy(), y.copy(), p.copy()
    a2x, a2y, a2p = np.zeros(nl), np.zeros(nl), np.zeros(nl)
    a3x, a3y, a3p = np.zeros(nl), np.zeros(nl), np.zeros(nl)
    # per-step lane values
    cp, sp, e2, i2 = np.empty(nl), np.empty(nl), np.empty(nl), np.empty(nl)
    s0, s1, s2 = np.empty(nl), np.empty(nl), np.empty(nl)
    ed0, ed1, ed2 = np.empty(nl), np.empty(nl), np.empty(nl)
    ga0, ga1, ga2 = np.empty(nl), np.empty(nl), np.empty(nl)
    gc0, gc1, gc2 = np.empty(nl), np.empty(nl), np.empty(nl)
    wcphi, sig2, sigwc, ec = np.empty(nl), np.empty(nl), np.empty(nl), np.empty(nl)
    xi0, xi1, xi2 = np.empty(nl), np.empty(nl), np.empty(nl)
    dm0, dm1, dm2 = np.empty(nl), np.empty(nl), np.empty(nl)
    t0, t1, t2 = np.empty(nl), np.empty(nl), np.empty(nl)
    c0, c1, c2 = np.empty(nl), np.empty(nl), np.empty(nl)
    st, trig, kk = np.empty((4, nl)), np.empty((3, nl)), np.empty((4, 6, nl))
    for k in range(n_steps + 1):
        # the reference and the disturbance depend on t alone: once per step for all lanes
        t = k * h
        yd, q, pd, ydd, yddd, qd, qdd, pdd, pddd = reference(t)
        s8 = math.sin(8 * t) ** 2
        w0a = 0.3 * s8 * math.cos(2 * t)
        w0b = 0.3 * math.sin(20 * t) ** 2 * math.cos(5 * t)
        w1a = 0.2 * s8 * math.cos(5 * t)
        w1b = 0.1 * s8 * math.cos(3 * t)
        for j in range(nl):  # calls
            cp[j] = math.cos(p[j])
            sp[j] = math.sin(p[j])
            e2[j] = (p[j] - pd + math.pi) % (2 * math.pi) - math.pi
        for j in range(nl):
            o0, o1, o2 = cp[j] * u[j] - sp[j] * v[j], sp[j] * u[j] + cp[j] * v[j], r[j]
            e0, e1 = x[j] - t, y[j] - yd
            ed0[j], ed1[j], ed2[j] = o0 - 1.0, o1 - ydd, o2 - pdd
            s0[j], s1[j], s2[j] = lam * e0 + ed0[j], lam * e1 + ed1[j], lam * e2[j] + ed2[j]
            ga0[j] = ga1[j] = ga2[j] = gc0[j] = gc1[j] = gc2[j] = 0.0
            wcphi[j] = 0.0
        for n in range(N):
            for j in range(nl):
                d0, d1, d2 = s0[j] - cen[n], s1[j] - cen[n], s2[j] - cen[n]
                phi[n, j] = -(d0 * d0 + d1 * d1 + d2 * d2) / w2
        for n in range(N):
            for j in range(nl):  # calls
                phi[n, j] = math.exp(phi[n, j])
        for n in range(N):
            for j in range(nl):
                d0, d1, d2 = s0[j] - cen[n], s1[j] - cen[n], s2[j] - cen[n]
                ph = phi[n, j]
                kn = -2.0 * ph / w2
                ga0[j] += kn * d0 * wa[n, j]
                ga1[j] += kn * d1 * wa[n, j]
                ga2[j] += kn * d2 * wa[n, j]
                gc0[j] += kn * d0 * wc[n, j]
                gc1[j] += kn * d1 * wc[n, j]
                gc2[j] += kn * d2 * wc[n, j]
                wcphi[j] += wc[n, j] * ph
        for j in range(nl):
            dm0[j] = -ks * s0[j] - 0.5 * ga0[j]
            dm1[j] = -ks * s1[j] - 0.5 * ga1[j]
            dm2[j] = -ks * s2[j] - 0.5 * ga2[j]
            xi0[j] = ks * s0[j] + 0.5 * ga0[j] - lam * ed0[j] - a3x[j] + 0.0
            xi1[j] = ks * s1[j] + 0.5 * ga1[j] - lam * ed1[j] - a3y[j] + yddd
            xi2[j] = ks * s2[j] + 0.5 * ga2[j] - lam * ed2[j] - a3p[j] + pddd
            ss = s0[j] * s0[j] + s1[j] * s1[j] + s2[j] * s2[j]
            q0 = ks * s0[j] + 0.5 * ga0[j]
            q1 = ks * s1[j] + 0.5 * ga1[j]
            q2 = ks * s2[j] + 0.5 * ga2[j]
            ec[j] = (
                (1.0 - gam * ks) * ss
                + q0 * q0
                + q1 * q1
                + q2 * q2
                - (2 * ks * s0[j] + gc0[j]) * xi0[j]
                - (2 * ks * s1[j] + gc1[j]) * xi1[j]
                - (2 * ks * s2[j] + gc2[j]) * xi2[j]
                - gam * wcphi[j]
            )
            sig2[j] = 0.0
            sigwc[j] = 0.0
        for n in range(N):
            for j in range(nl):
                kn = -2.0 * phi[n, j] / w2
                sg = (
                    -kn
                    * (
                        (s0[j] - cen[n]) * xi0[j]
                        + (s1[j] - cen[n]) * xi1[j]
                        + (s2[j] - cen[n]) * xi2[j]
                    )
                    - gam * phi[n, j]
                )
                sig2[j] += sg * sg
                sigwc[j] += sg * wc[n, j]
        for j in range(nl):
            b0 = cp[j] * dm0[j] + sp[j] * dm1[j]
            b1 = -sp[j] * dm0[j] + cp[j] * dm1[j]
            c0[j] = m0[j] * b0 + ch0[j] + w0a + w0b
            c1[j] = m1[j] * b1 + ch1[j] + w1a + w1b
            c2[j] = m2[j] * dm2[j] + ch2[j]
            t0[j] = min(max(c0[j], -80.0), 80.0)
            t1[j] = min(max(c1[j], -80.0), 80.0)
            t2[j] = min(max(c2[j], -5.0), 5.0)
            out_eta[k, 0, j], out_eta[k, 1, j], out_eta[k, 2, j] = x[j], y[j], p[j]
            out_tau[k, 0, j], out_tau[k, 1, j], out_tau[k, 2, j] = t0[j], t1[j], t2[j]
        if k == n_steps:
            break
        for n in range(N):
            for j in range(nl):
                nrm = 1.0 + sig2[j]
                kn = -2.0 * phi[n, j] / w2
                g0 = kn * (s0[j] - cen[n])
                g1 = kn * (s1[j] - cen[n])
                g2 = kn * (s2[j] - cen[n])
                sg = -(g0 * xi0[j] + g1 * xi1[j] + g2 * xi2[j]) - gam * phi[n, j]
                gg = g0 * ga0[j] + g1 * ga1[j] + g2 * ga2[j]
                wc[n, j] += h * (-0.1 / nrm * ec[j] * sg)
                wa[n, j] += h * (
                    0.5 * (g0 * s0[j] + g1 * s1[j] + g2 * s2[j])
                    - 0.3 * gg
                    + 0.1 / (4 * nrm) * gg * sigwc[j]
                )
        for j in range(nl):  # calls
            i2[j] = (p[j] - a1p[j] + math.pi) % (2 * math.pi) - math.pi
        for j in range(nl):
            dd0, dd1, dd2 = t0[j] - c0[j], t1[j] - c1[j], t2[j] - c2[j]
            n2 = ch0[j] * ch0[j] + ch1[j] * ch1[j] + ch2[j] * ch2[j]
            # the scalar form's ``if n2 >= 1e-4``, without a branch: 1.0 * q is q exactly
            aa = (n2 >= 1e-4) * (
                (
                    2 * abs(s0[j] * dd0 + s1[j] * dd1 + s2[j] * dd2)
                    + 3 * (dd0 * dd0 + dd1 * dd1 + dd2 * dd2)
                )
                / max(n2, 1e-4)
            )
            ch0[j] = (ch0[j] + 2 * h * dd0) / (1 + h * (30.0 + aa))
            ch1[j] = (ch1[j] + 2 * h * dd1) / (1 + h * (30.0 + aa))
            ch2[j] = (ch2[j] + 2 * h * dd2) / (1 + h * (30.0 + aa))
            m0[j] -= h * 0.1 * (dm0[j] * s0[j] + 0.01 * m0[j])
            m1[j] -= h * 0.1 * (dm1[j] * s1[j] + 0.01 * m1[j])
            m2[j] -= h * 0.1 * (dm2[j] * s2[j] + 0.01 * m2[j])
            i0, i1 = x[j] - a1x[j], y[j] - a1y[j]
            a1x[j], a2x[j], a3x[j] = (
                a1x[j] + h * (a2x[j] + 6 * i0),
                a2x[j] + h * (a3x[j] + 8 * i0 + dm0[j]),
                a3x[j] + h * 16 * i0,
            )
            a1y[j], a2y[j], a3y[j] = (
                a1y[j] + h * (a2y[j] + 6 * i1),
                a2y[j] + h * (a3y[j] + 8 * i1 + dm1[j]),
                a3y[j] + h * 16 * i1,
            )
            a1p[j], a2p[j], a3p[j] = (
                a1p[j] + h * (a2p[j] + 6 * i2[j]),
                a2p[j] + h * (a3p[j] + 8 * i2[j] + dm2[j]),
                a3p[j] + h * 16 * i2[j],
            )
        rk4_lanes(h, x, y, p, u, v, r, t0, t1, t2, st, trig, kk)
    return 0


def _copy(tmpl, name, glb, fastmath=False):
    """A compiled copy of ``tmpl`` under its own name (its own cache entry) with ``glb``."""
    g = dict(tmpl.__globals__, **glb)
    fn = types.FunctionType(tmpl.__code__, g, name, tmpl.__defaults__)
    fn.__qualname__ = name
    fn.__module__ = tmpl.__module__
    fn.__doc__ = tmpl.__doc__
    return njit(cache=True, error_model="numpy", fastmath=fastmath)(fn)


_KERNELS: dict = {}


def lane_kernels(n_lanes: int, runtime: bool = False, fastmath: bool = False) -> tuple:
    """(full loop, plant alone, RK4 step) compiled for ``n_lanes`` lanes.

    ``runtime``: the lane count is read from the arrays' shape instead of being a
    compile-time constant (a constant trip count of 4 or 8 is unrolled in full before
    llvm's loop vectoriser runs, and numba leaves the SLP vectoriser off).
    """
    tag = f"{'rt' if runtime else n_lanes}{'_fm' if fastmath else ''}"
    if tag in _KERNELS:
        return _KERNELS[tag]
    glb = {"L": 0 if runtime else n_lanes}
    glb["rk4_lanes"] = _copy(_rk4_lanes_template, f"rk4_lanes{tag}", glb, fastmath)
    full = _copy(_run_lanes_template, f"run_lanes{tag}", glb, fastmath)
    plant = _copy(_plant_lanes_template, f"plant_lanes{tag}", glb, fastmath)
    _KERNELS[tag] = (full, plant, glb["rk4_lanes"])
    return _KERNELS[tag]


# ---------------------------------------------------------------- the runs


def scalar_full(n, h, eta0):
    """L cases one after another; returns (eta, tau), each (L, n + 1, 3)."""
    n_lanes = eta0.shape[0]
    eta = np.empty((n_lanes, n + 1, 3))
    tau = np.empty((n_lanes, n + 1, 3))
    for c in range(n_lanes):
        run_case(n, h, eta0[c, 0], eta0[c, 1], eta0[c, 2], eta[c], tau[c])
    return eta, tau


def lanes_full(kernel, n, h, eta0):
    """The L cases in lanes; returns (eta, tau), each (L, n + 1, 3)."""
    n_lanes = eta0.shape[0]
    eta = np.empty((n + 1, 3, n_lanes))
    tau = np.empty((n + 1, 3, n_lanes))
    kernel(n, h, np.ascontiguousarray(eta0.T), eta, tau)
    return eta.transpose(2, 0, 1), tau.transpose(2, 0, 1)


def scalar_plant(n, h, eta0, tau):
    n_lanes = eta0.shape[0]
    eta = np.empty((n_lanes, n, 3))
    for c in range(n_lanes):
        plant_case(n, h, *eta0[c], *tau[c], eta[c])
    return eta


def lanes_plant(kernel, n, h, eta0, tau):
    n_lanes = eta0.shape[0]
    eta = np.empty((n, 3, n_lanes))
    kernel(n, h, np.ascontiguousarray(eta0.T), np.ascontiguousarray(tau.T), eta)
    return eta.transpose(2, 0, 1)


def packed_ops(fn) -> dict:
    """Count double-precision arithmetic in a fresh (uncached) compile of ``fn``.

    numba cannot show the machine code of a function loaded from its disk cache, so
    this compiles the same Python function again with the same options, no cache.
    """
    opts = {k: v for k, v in fn.targetoptions.items() if k not in ("cache", "nopython")}
    fresh = njit(**opts)(fn.py_func)
    fresh.compile(fn.signatures[0])
    asm = fresh.inspect_asm(fresh.signatures[0])
    arith = r"(?:add|sub|mul|div|max|min|f\w*madd\w*|f\w*msub\w*)"
    out: dict = {}
    for reg in re.findall(rf"\bv?{arith}pd\s+%?([xyz]mm)", asm):
        out[reg] = out.get(reg, 0) + 1
    out["scalar"] = len(re.findall(rf"\bv?{arith}sd\b", asm))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="10 s runs, 3 rounds")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--duration", type=float, default=90.0, help="seconds simulated per case")
    ap.add_argument("--lanes", type=int, nargs="+", default=[4, 8], help="lane counts L")
    ap.add_argument("--asm", action="store_true", help="count packed ops in the lane kernels")
    args = ap.parse_args()
    rounds, duration = (3, 10.0) if args.quick else (args.rounds, args.duration)
    h = 0.001
    n = int(round(duration / h))
    lane_counts = tuple(args.lanes)

    # the scalar copy is handwritten.run with its pose as arguments: same bits
    eta_ref, tau_ref = np.empty((n + 1, 3)), np.empty((n + 1, 3))
    run_handwritten(n, h, eta_ref, tau_ref)
    e, t = scalar_full(n, h, initial_poses(1))
    assert np.array_equal(e[0], eta_ref) and np.array_equal(t[0], tau_ref)

    variants = {
        "lanes": {},
        "lanes, L at run time": {"runtime": True},
        "lanes fastmath": {"fastmath": True},
    }
    jobs = {}
    check = []
    kernels = {}
    for nl in lane_counts:
        eta0, tau_c = initial_poses(nl), plant_taus(nl)
        ref = scalar_full(n, h, eta0)
        pref = scalar_plant(n, h, eta0, tau_c)
        jobs[("loop", "scalar", nl)] = (lambda e=eta0: scalar_full(n, h, e), nl * (n + 1))
        jobs[("plant", "scalar", nl)] = (lambda e=eta0, c=tau_c: scalar_plant(n, h, e, c), nl * n)
        for name, opts in variants.items():
            full, plant, rk4 = kernels[(name, nl)] = lane_kernels(nl, **opts)
            got = lanes_full(full, n, h, eta0)
            pgot = lanes_plant(plant, n, h, eta0, tau_c)
            check.append(
                (
                    name,
                    nl,
                    max(float(np.max(np.abs(a - b))) for a, b in zip(ref, got, strict=True)),
                    float(np.max(np.abs(pref - pgot))),
                )
            )
            jobs[("loop", name, nl)] = (
                lambda k=full, e=eta0: lanes_full(k, n, h, e),
                nl * (n + 1),
            )
            jobs[("plant", name, nl)] = (
                lambda k=plant, e=eta0, c=tau_c: lanes_plant(k, n, h, e, c),
                nl * n,
            )

    best = dict.fromkeys(jobs, float("inf"))
    for _ in range(rounds):  # interleaved: every variant once per round
        for key, (fn, _steps) in jobs.items():
            t0 = time.process_time()  # CPU time: the other sessions' share is not ours
            fn()
            best[key] = min(best[key], time.process_time() - t0)

    print(f"paper scenario, proposed controller, {duration:g} s at 1 ms per case; best of {rounds}")
    print("max |lane - scalar run| over every recorded eta and tau (0 = bit-identical):")
    for name, nl, dmax, pmax in check:
        print(f"  {name:22s} L={nl}: closed loop {dmax:.1e}, plant alone {pmax:.1e}")
    print()
    print("| what | variant | L | CPU time (s) | steps/s | ratio to scalar |")
    print("|---|---|---|---|---|---|")
    for (what, variant, nl), (_fn, steps) in jobs.items():
        tb = best[(what, variant, nl)]
        ratio = best[(what, "scalar", nl)] / tb
        note = " (informational: changes results)" if "fastmath" in variant else ""
        label = "closed loop" if what == "loop" else "plant RK4 alone"
        print(f"| {label} | {variant}{note} | {nl} | {tb:.3f} | {steps / tb:,.0f} | {ratio:.2f}x |")

    if args.asm:
        print()
        print("double arithmetic instructions (add/sub/mul/div/min/max/fma) in the machine code,")
        print("packed by register width, and scalar:")
        for (name, nl), (full, _plant, rk4) in kernels.items():
            print(f"  {name:22s} L={nl}: loop {packed_ops(full)}, RK4 {packed_ops(rk4)}")
        print(f"  scalar loop: {packed_ops(run_handwritten)}, plant {packed_ops(plant_case)}")


if __name__ == "__main__":
    main()
