"""B-ORL's identifier in the body frame, rotated by R(psi).

The unknown part of f, -R(psi) M^-1 (C nu + D nu + d), depends on psi through R(psi),
but the identifier f_hat = W_f^T S_f(nu) sees only nu. The run ``BODY_IDENTIFIER_RUN``
learns the body-frame term instead (``identifier_frame = "body"``); this compares its IAE
with the default B-ORL run.
"""

from __future__ import annotations

from ..runs import PAPER_TABLE1, _num
from ..tables import fmt
from .common import triple

__all__ = ["BODY_IDENTIFIER_RUN", "identifier_frame", "identifier_text"]

BODY_IDENTIFIER_RUN = "b-orl-body-identifier"


def identifier_frame(records: dict) -> dict:
    """B-ORL with its identifier learning the body-frame term, against the default."""
    a, b = records.get("b-orl"), records.get(BODY_IDENTIFIER_RUN)
    if not a or not b or a["status"] != "ok" or b["status"] != "ok":
        return {}
    ia = [_num(v) for v in a["iae"]]
    ib = [_num(v) for v in b["iae"]]
    return {
        "default": ia,
        "body": ib,
        "change": [100 * (y / x - 1) for x, y in zip(ia, ib, strict=True)],
    }


def identifier_text(d: dict) -> str:
    if not d:
        return ""
    return (
        "B-ORL's identifier f̂ = W_fᵀS_f(ν) sees only ν, yet the unknown part of f, "
        "−R(ψ)M⁻¹(Cν + Dν + d), depends on ψ through R(ψ). Learning the body-frame term "
        "instead, f̂ = R(ψ)W_fᵀS_f(ν) with W_f driven by R(ψ)ᵀz₂ (identifier_frame = "
        f"'body'), gives IAE {triple(d['body'], lambda v: fmt(v, 3))} against "
        f"{triple(d['default'], lambda v: fmt(v, 3))} (x, y, ψ), "
        f"{triple(d['change'], lambda v: f'{v:+.0f} %')}; the paper's B-ORL is "
        f"{triple(PAPER_TABLE1['b-orl'], lambda v: fmt(v, 4))}."
    )
