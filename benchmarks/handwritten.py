"""A hand-written numba loop of the paper scenario with the proposed controller.

One function, every constant inlined, scalar arithmetic only: the speed
reference the library's generic compiled loop is measured against
(docs/design.md §5), and an independent re-derivation of the same equations
that the tests compare with the library result.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

N = 12


@njit(cache=True)
def _f(eta2, u, v, r, t0, t1, t2):
    """eq. (1) of the paper AUV, hand-expanded; returns (eta_dot, nu_dot) as 6 scalars."""
    c = math.cos(eta2)
    s = math.sin(eta2)
    d11 = 0.7225 + 1.3274 * abs(u) + 5.8664 * v * v
    d22 = 0.8612 + 36.2823 * abs(v) + 8.05 * abs(r)
    d23 = -0.1079 + 0.845 * abs(v) + 3.45 * abs(r)
    d32 = -0.1052 - 5.0437 * abs(v) - 0.13 * abs(r)
    d33 = 1.9 - 0.08 * abs(v) + 0.75 * abs(r)
    du = (t0 + 24.6612 * v * r - d11 * u) / 25.8
    dv = (t1 - 25.8 * u * r - d22 * v - d23 * r - (0.01 * u * u + 0.5)) / 24.6612
    dr = (t2 - (24.6612 - 25.8) * u * v - d32 * v - d33 * r - (-0.1 * r**3 + math.sin(v))) / 2.76
    return c * u - s * v, s * u + c * v, r, du, dv, dr


@njit(cache=True, inline="always")
def reference(t):
    """The paper's sine path at t: y_d, q = dy_d/dx, psi_d and their derivatives."""
    yd = 4.0 * math.sin(t / 7.0)
    q = 4.0 / 7.0 * math.cos(t / 7.0)
    pd = math.atan(q)
    ydd = 4.0 / 7.0 * math.cos(t / 7.0)
    yddd = -4.0 / 49.0 * math.sin(t / 7.0)
    qd = -4.0 / 49.0 * math.sin(t / 7.0)
    qdd = -4.0 / 343.0 * math.cos(t / 7.0)
    pdd = qd / (1.0 + q * q)
    pddd = (qdd * (1.0 + q * q) - 2.0 * q * qd * qd) / (1.0 + q * q) ** 2
    return yd, q, pd, ydd, yddd, qd, qdd, pdd, pddd


@njit(cache=True, inline="always")
def rk4(x, y, p, u, v, r, t0, t1, t2, h):
    """One classical RK4 step of ``h`` of eq. (1) with tau = (t0, t1, t2) held."""
    k1 = _f(p, u, v, r, t0, t1, t2)
    k2 = _f(p + h / 2 * k1[2], u + h / 2 * k1[3], v + h / 2 * k1[4], r + h / 2 * k1[5], t0, t1, t2)
    k3 = _f(p + h / 2 * k2[2], u + h / 2 * k2[3], v + h / 2 * k2[4], r + h / 2 * k2[5], t0, t1, t2)
    k4 = _f(p + h * k3[2], u + h * k3[3], v + h * k3[4], r + h * k3[5], t0, t1, t2)
    x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
    y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    p += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
    u += h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3])
    v += h / 6 * (k1[4] + 2 * k2[4] + 2 * k3[4] + k4[4])
    r += h / 6 * (k1[5] + 2 * k2[5] + 2 * k3[5] + k4[5])
    return x, y, p, u, v, r


@njit(cache=True)
def run(n_steps, h, out_eta, out_tau, x0=-2.0, y0=5.0, p0=-math.pi / 8):
    """Simulate ``n_steps`` of ``h`` seconds from the pose (x0, y0, p0) (the paper's by
    default); writes eta and applied tau per step."""
    x, y, p = x0, y0, p0
    u = v = r = 0.0
    lam, ks, gam = 1.2, 6.0, 0.6
    w2 = 4.0
    cen = np.linspace(-6.0, 6.0, N)
    wc = np.full(N, 0.1)
    wa = np.full(N, 0.1)
    phi = np.empty(N)
    m0, m1, m2 = 10.0, 10.0, 1.0
    ch0 = ch1 = ch2 = 0.0
    # ESO starts at the measurement, f_hat = 0
    a1x, a1y, a1p = x, y, p
    a2x = a2y = a2p = 0.0
    a3x = a3y = a3p = 0.0
    for k in range(n_steps + 1):
        t = k * h
        yd, q, pd, ydd, yddd, qd, qdd, pdd, pddd = reference(t)
        cp, sp = math.cos(p), math.sin(p)
        o0, o1, o2 = cp * u - sp * v, sp * u + cp * v, r
        e0, e1 = x - t, y - yd
        e2 = (p - pd + math.pi) % (2 * math.pi) - math.pi
        ed0, ed1, ed2 = o0 - 1.0, o1 - ydd, o2 - pdd
        s0, s1, s2 = lam * e0 + ed0, lam * e1 + ed1, lam * e2 + ed2
        ga0 = ga1 = ga2 = gc0 = gc1 = gc2 = 0.0
        wcphi = 0.0
        for j in range(N):
            d0, d1, d2 = s0 - cen[j], s1 - cen[j], s2 - cen[j]
            ph = math.exp(-(d0 * d0 + d1 * d1 + d2 * d2) / w2)
            phi[j] = ph
            kk = -2.0 * ph / w2
            ga0 += kk * d0 * wa[j]
            ga1 += kk * d1 * wa[j]
            ga2 += kk * d2 * wa[j]
            gc0 += kk * d0 * wc[j]
            gc1 += kk * d1 * wc[j]
            gc2 += kk * d2 * wc[j]
            wcphi += wc[j] * ph
        dm0, dm1, dm2 = -ks * s0 - 0.5 * ga0, -ks * s1 - 0.5 * ga1, -ks * s2 - 0.5 * ga2
        xi0 = ks * s0 + 0.5 * ga0 - lam * ed0 - a3x + 0.0
        xi1 = ks * s1 + 0.5 * ga1 - lam * ed1 - a3y + yddd
        xi2 = ks * s2 + 0.5 * ga2 - lam * ed2 - a3p + pddd
        ss = s0 * s0 + s1 * s1 + s2 * s2
        q0, q1, q2 = ks * s0 + 0.5 * ga0, ks * s1 + 0.5 * ga1, ks * s2 + 0.5 * ga2
        ec = (
            (1.0 - gam * ks) * ss
            + q0 * q0
            + q1 * q1
            + q2 * q2
            - (2 * ks * s0 + gc0) * xi0
            - (2 * ks * s1 + gc1) * xi1
            - (2 * ks * s2 + gc2) * xi2
            - gam * wcphi
        )
        sig2 = 0.0
        sigwc = 0.0
        for j in range(N):
            kk = -2.0 * phi[j] / w2
            sg = (
                -kk * ((s0 - cen[j]) * xi0 + (s1 - cen[j]) * xi1 + (s2 - cen[j]) * xi2)
                - gam * phi[j]
            )
            sig2 += sg * sg
            sigwc += sg * wc[j]
        nrm = 1.0 + sig2
        b0 = cp * dm0 + sp * dm1
        b1 = -sp * dm0 + cp * dm1
        s8 = math.sin(8 * t) ** 2
        c0 = (
            m0 * b0
            + ch0
            + 0.3 * s8 * math.cos(2 * t)
            + 0.3 * math.sin(20 * t) ** 2 * math.cos(5 * t)
        )
        c1 = m1 * b1 + ch1 + 0.2 * s8 * math.cos(5 * t) + 0.1 * s8 * math.cos(3 * t)
        c2 = m2 * dm2 + ch2
        t0 = min(max(c0, -80.0), 80.0)
        t1 = min(max(c1, -80.0), 80.0)
        t2 = min(max(c2, -5.0), 5.0)
        out_eta[k, 0], out_eta[k, 1], out_eta[k, 2] = x, y, p
        out_tau[k, 0], out_tau[k, 1], out_tau[k, 2] = t0, t1, t2
        if k == n_steps:
            break
        for j in range(N):
            kk = -2.0 * phi[j] / w2
            g0, g1, g2 = kk * (s0 - cen[j]), kk * (s1 - cen[j]), kk * (s2 - cen[j])
            sg = -(g0 * xi0 + g1 * xi1 + g2 * xi2) - gam * phi[j]
            gg = g0 * ga0 + g1 * ga1 + g2 * ga2
            wc[j] += h * (-0.1 / nrm * ec * sg)
            wa[j] += h * (
                0.5 * (g0 * s0 + g1 * s1 + g2 * s2) - 0.3 * gg + 0.1 / (4 * nrm) * gg * sigwc
            )
        dd0, dd1, dd2 = t0 - c0, t1 - c1, t2 - c2
        n2 = ch0 * ch0 + ch1 * ch1 + ch2 * ch2
        aa = 0.0
        if n2 >= 1e-4:
            aa = (
                2 * abs(s0 * dd0 + s1 * dd1 + s2 * dd2) + 3 * (dd0 * dd0 + dd1 * dd1 + dd2 * dd2)
            ) / n2
        ch0 = (ch0 + 2 * h * dd0) / (1 + h * (30.0 + aa))
        ch1 = (ch1 + 2 * h * dd1) / (1 + h * (30.0 + aa))
        ch2 = (ch2 + 2 * h * dd2) / (1 + h * (30.0 + aa))
        m0 -= h * 0.1 * (dm0 * s0 + 0.01 * m0)
        m1 -= h * 0.1 * (dm1 * s1 + 0.01 * m1)
        m2 -= h * 0.1 * (dm2 * s2 + 0.01 * m2)
        i0, i1 = x - a1x, y - a1y
        i2 = (p - a1p + math.pi) % (2 * math.pi) - math.pi
        a1x, a2x, a3x = a1x + h * (a2x + 6 * i0), a2x + h * (a3x + 8 * i0 + dm0), a3x + h * 16 * i0
        a1y, a2y, a3y = a1y + h * (a2y + 6 * i1), a2y + h * (a3y + 8 * i1 + dm1), a3y + h * 16 * i1
        a1p, a2p, a3p = a1p + h * (a2p + 6 * i2), a2p + h * (a3p + 8 * i2 + dm2), a3p + h * 16 * i2
        x, y, p, u, v, r = rk4(x, y, p, u, v, r, t0, t1, t2, h)  # the plant, tau held
    return 0


def simulate_handwritten(duration: float = 90.0, h: float = 0.001):
    """Run the hand-written loop; returns (eta, tau), each (n + 1, 3)."""
    n = int(round(duration / h))
    eta = np.empty((n + 1, 3))
    tau = np.empty((n + 1, 3))
    run(n, h, eta, tau)
    return eta, tau
