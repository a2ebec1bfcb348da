"""A gap in the proof: step (B.11) needs R(psi) M^-1 M_hat R(psi)^-1 = diag(m_hat_ii / m_ii).

With diagonal M and M_hat that holds only when m_hat_11/m_11 = m_hat_22/m_22 (or psi a
multiple of pi/2); :func:`b11` measures along a run how far the ratio is from 1 and how
large the off-diagonal entries the proof drops are.
"""

from __future__ import annotations

import numpy as np

from ..tables import fmt

__all__ = ["b11_matrix", "b11", "b11_text"]


def b11_matrix(m_hat, mass, psi) -> np.ndarray:
    """R(ψ) M⁻¹ M̂ R(ψ)⁻¹ at every sample; (n, 3, 3)."""
    m_hat = np.asarray(m_hat, dtype=float)
    psi = np.asarray(psi, dtype=float)
    c, s = np.cos(psi), np.sin(psi)
    n = psi.shape[0]
    R = np.zeros((n, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    D = np.zeros((n, 3, 3))
    D[:, [0, 1, 2], [0, 1, 2]] = m_hat / np.asarray(mass, dtype=float)
    return np.einsum("nij,njk,nlk->nil", R, D, R)


def b11(m_hat, mass, psi) -> dict:
    """The ratio (m̂₁₁/m₁₁)/(m̂₂₂/m₂₂) over a run and the largest off-diagonal of (B.11)'s matrix."""
    m_hat = np.asarray(m_hat, dtype=float)
    ok = np.all(np.isfinite(m_hat), axis=1)
    m_hat, psi = m_hat[ok], np.asarray(psi, dtype=float)[ok]
    if not ok.any():
        return {}
    q = (m_hat[:, 0] / mass[0]) / (m_hat[:, 1] / mass[1])
    A = b11_matrix(m_hat, mass, psi)
    off = np.abs(A - A * np.eye(3)).max(axis=(1, 2))
    return {
        "ratio_min": float(q.min()),
        "ratio_max": float(q.max()),
        "ratio_mean": float(q.mean()),
        "ratio_end": float(q[-1]),
        "offdiag_max": float(off.max()),
        "offdiag_mean": float(off.mean()),
    }


def b11_text(d: dict) -> str:
    if not d:
        return ""
    return (
        "A gap in the proof: step (B.11) replaces sᵀR M⁻¹ M̂ R⁻¹ δ_m by the diagonal "
        "sum Σ m̂ᵢᵢ/mᵢᵢ sᵢδ_mᵢ, i.e. R(ψ) M⁻¹ M̂ R(ψ)⁻¹ = diag(m̂ᵢᵢ/mᵢᵢ). With diagonal M and M̂ "
        "that holds only when m̂₁₁/m₁₁ = m̂₂₂/m₂₂ (or ψ a multiple of π/2): the off-diagonal "
        "entries are (m̂₁₁/m₁₁ − m̂₂₂/m₂₂) sin ψ cos ψ. Over the paper run "
        f"(m̂₁₁/m₁₁)/(m̂₂₂/m₂₂) ranges {fmt(d['ratio_min'], 3)}–{fmt(d['ratio_max'], 3)} "
        f"(mean {fmt(d['ratio_mean'], 3)}, {fmt(d['ratio_end'], 3)} at the end), and the "
        f"largest off-diagonal entry is {fmt(d['offdiag_max'], 3)} (mean "
        f"{fmt(d['offdiag_mean'], 3)}), so the cross terms the proof drops are not zero."
    )
