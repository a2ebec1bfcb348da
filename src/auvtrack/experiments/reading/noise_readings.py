"""Table 2 under several readings of the noise's bandwidth (Remark 6).

Remark 6 gives the sensor noise neither a size nor a bandwidth. The runs
``NOISE_READINGS`` keep the default standard deviation and change only how it runs in
time (a new value every plant step, held 10-100 ms, one per controller sample, or
coloured, Gauss-Markov); each reading's growth of the IAE against the
calm twin of the same controller is set beside the growth of the paper's Table 2 over
its Table 1, and the reading that comes closest is named.
"""

from __future__ import annotations

import math

import numpy as np

from ...plots import LABELS
from ..runs import (
    CHANNELS,
    NOISE_READINGS,
    NOISE_SEED_OFFSETS,
    PAPER_CONTROLLERS,
    PAPER_TABLE1,
    PAPER_TABLE2,
    RUNS,
    _num,
    find_run,
)
from .common import SYM, ok_record, pct, triple

__all__ = [
    "paper_growth",
    "paper_delta",
    "noise_bandwidth",
    "NOISE_BANDWIDTH_COLUMNS",
    "closest_reading",
    "CLEAR_GAP",
    "noise_texts",
]


def paper_growth(controller: str) -> np.ndarray:
    """Table 2 / Table 1 - 1 of the paper [%], per channel."""
    return 100.0 * (np.array(PAPER_TABLE2[controller]) / np.array(PAPER_TABLE1[controller]) - 1)


def paper_delta(controller: str) -> np.ndarray:
    """Table 2 - Table 1 of the paper [m s, m s, rad s], per channel."""
    return np.array(PAPER_TABLE2[controller]) - np.array(PAPER_TABLE1[controller])


def noise_bandwidth(records: dict, runs=RUNS) -> list[dict]:
    """Table 2 under each noise reading: IAE, growth against the calm twin, the paper's growth.

    One row per (reading, controller); IAE and growth are means over the noise draws
    (seed offsets) that ran, ``spread_*`` half their range [points]; ``delta_*`` is the
    absolute change IAE_noise - IAE_calm; ``gap`` the RMS over channels of growth minus
    the paper's growth [points], ``delta_gap`` the RMS of ΔIAE / ΔIAE_paper - 1.
    """
    rows = []
    for key, what, noise_opts, ctrl_opts in NOISE_READINGS:
        for ctrl in PAPER_CONTROLLERS:
            calm = ok_record(records, find_run(runs, ctrl, ctrl_opts))
            drawn = [
                ok_record(
                    records,
                    find_run(
                        runs, ctrl, ctrl_opts, noise=True, noise_options=noise_opts, seed_offset=off
                    ),
                )
                for off in NOISE_SEED_OFFSETS
            ]
            noisy = [r for r in drawn if r is not None]
            row = {
                "reading": key,
                "what": what,
                "method": LABELS[ctrl],
                "controller": ctrl,
                "seeds": len(noisy),
            }
            if calm is None or not noisy:
                continue
            base = np.array([_num(v) for v in calm["iae"]])
            iae = np.array([[_num(v) for v in r["iae"]] for r in noisy])
            growth = 100.0 * (iae / base - 1.0)
            g, pg = growth.mean(axis=0), paper_growth(ctrl)
            d, pd = (iae - base).mean(axis=0), paper_delta(ctrl)
            for i, c in enumerate(CHANNELS):
                row[f"calm_{c}"] = base[i]
                row[f"iae_{c}"] = iae[:, i].mean()
                row[f"growth_{c}"] = g[i]
                row[f"spread_{c}"] = 0.5 * (growth[:, i].max() - growth[:, i].min())
                row[f"paper_growth_{c}"] = pg[i]
                row[f"delta_{c}"] = d[i]
                row[f"paper_delta_{c}"] = pd[i]
            row["gap"] = float(np.sqrt(np.mean((g - pg) ** 2)))
            row["delta_gap"] = float(np.sqrt(np.mean((d / pd - 1.0) ** 2)))
            rows.append(row)
    return rows


NOISE_BANDWIDTH_COLUMNS = (
    [("what", "reading"), ("method", "Method"), ("seeds", "draws")]
    + [
        (f"{k}_{c}", f"{h} {SYM[c]}")
        for c in CHANNELS
        for k, h in (("growth", "growth [%]"), ("paper_growth", "paper [%]"))
    ]
    + [("gap", "gap [points]")]
    + [(f"delta_{c}", f"ΔIAE {SYM[c]}") for c in CHANNELS]
)
"""The Markdown columns; the CSV also has the IAE, the calm IAE, the spread over the draws,
the paper's ΔIAE and the ΔIAE gap."""


def closest_reading(rows: list[dict], *, by: str = "gap", controllers=("proposed",)) -> dict:
    """The reading whose mean ``by`` over ``controllers`` is smallest: {reading, what, score}."""
    values: dict[str, list[float]] = {}
    for r in rows:
        if r["controller"] in controllers and math.isfinite(r[by]):
            values.setdefault(r["reading"], []).append(r[by])
    scores = {k: float(np.mean(v)) for k, v in values.items() if len(v) == len(controllers)}
    if not scores:
        return {}
    best = min(scores, key=scores.__getitem__)
    what = next(r["what"] for r in rows if r["reading"] == best)
    return {"reading": best, "what": what, "score": scores[best], "scores": scores}


CLEAR_GAP = 5.0
"""A reading is "clearly the paper's" when its growth is within this many points (RMS) of
Table 2 / Table 1 for every one of the three controllers."""


def noise_texts(rows: list[dict]) -> list[str]:
    """The finding on the noise bandwidth, from :func:`noise_bandwidth` rows."""
    prop = {r["reading"]: r for r in rows if r["controller"] == "proposed"}
    if not prop:
        return []
    best = closest_reading(rows)
    b = prop[best["reading"]]
    top = max(prop.values(), key=lambda r: max(r[f"growth_{c}"] for c in CHANNELS))
    pg = paper_growth("proposed")
    s = (
        f"Noise bandwidth (Remark 6 gives neither size nor bandwidth): with the same std, "
        f"Table 2 under {len(prop)} readings ({'; '.join(r['what'] for r in prop.values())}) "
        f"moves the proposed IAE by at most "
        f"{max(top[f'growth_{c}'] for c in CHANNELS):+.1f} % ({top['what']}), mean of "
        f"{top['seeds']} noise draws. The paper's growth is {triple(pg, pct)} (x, y, ψ). "
        f"Closest: {b['what']}, {triple([b[f'growth_{c}'] for c in CHANNELS], pct)} "
        f"(RMS gap {b['gap']:.1f} points"
    )
    if "step" in prop and best["reading"] != "step":
        d = prop["step"]
        s += (
            f"; the default reading: {triple([d[f'growth_{c}'] for c in CHANNELS], pct)}, "
            f"gap {d['gap']:.1f}"
        )
    s += ")."
    others = [r for r in rows if r["reading"] == best["reading"] and r["controller"] != "proposed"]
    if others:
        s += (
            " Under that reading "
            + "; ".join(
                f"{r['method']} grows by {triple([r[f'growth_{c}'] for c in CHANNELS], pct)} "
                f"(paper {triple(paper_growth(r['controller']), pct)})"
                for r in others
            )
            + "."
        )
    clear = [
        k
        for k in prop
        if all(r["gap"] <= CLEAR_GAP for r in rows if r["reading"] == k)
        and sum(r["reading"] == k for r in rows) == len(PAPER_CONTROLLERS)
    ]
    if clear:
        s += (
            f" The reading(s) {', '.join(clear)} match Table 2 within {CLEAR_GAP:g} points "
            f"for all three controllers."
        )
    else:
        s += (
            f" No reading matches Table 2's growth within {CLEAR_GAP:g} points for all three "
            f"controllers, so the default (a new value every plant step) stays."
        )
    dbest = closest_reading(rows, by="delta_gap", controllers=PAPER_CONTROLLERS)
    if dbest:
        drows = [r for r in rows if r["reading"] == dbest["reading"]]
        s += (
            f" In absolute terms (ΔIAE = IAE with noise − without, which does not depend on "
            f"the calm IAE, where our baselines are 10–100× below the paper's), the closest "
            f"reading for the three controllers together is {dbest['what']}: "
            + "; ".join(
                f"{r['method']} {triple([r[f'delta_{c}'] for c in CHANNELS])} (paper "
                f"{triple(paper_delta(r['controller']))})"
                for r in drows
            )
            + " (x, y, ψ)."
        )
    return [s]
