"""The whole reading: every analysis run on the records and kept results of a reproduction.

:func:`keeps` says which runs' time series the reproduction must keep, :func:`analyse`
runs the six analyses (and the run that checks the fit of psi), draws the reading's two
figures and gathers the numbers, the texts and the figures' captions.
"""

from __future__ import annotations

from ...plots import save
from ...plots.paper import fig07b_aux_system, inertia_sensitivity_figure
from ...vehicles import paper_auv
from ..runs import PAPER_TABLE1, RUNS, RunSpec, find_run
from .aux_system import AUX_OFF_OPTIONS, aux_analysis, aux_texts
from .bellman_error import bellman, bellman_text
from .body_identifier import identifier_frame, identifier_text
from .inertia import fit_spec, inertia_fit, inertia_sweep, inertia_texts
from .noise_readings import noise_bandwidth, noise_texts
from .proof_gap import b11, b11_text

__all__ = ["keeps", "analyse"]


def keeps(spec: RunSpec) -> bool:
    """Whether :func:`analyse` needs the time series of this run (the paper run, χ off)."""
    return (
        spec.controller == "proposed"
        and not spec.noise
        and (spec.options == {} or spec.options == AUX_OFF_OPTIONS)
    )


def analyse(records: dict, results: dict, *, runs=RUNS, run_extra=None, out=None) -> dict:
    """Every point of the reading from the records (and the kept results) of a reproduction.

    Parameters
    ----------
    records : dict
        Run records by name (``runs.run_one``); the fit check's record is added to it.
    results : dict
        Results by run name for the runs :func:`keeps` selects.
    runs : sequence of RunSpec
        The runs of the reproduction.
    run_extra : callable, optional
        ``run_extra(spec) -> (record, Result)``: runs the fit check (the reproduction
        passes its own runner so the record is written like the others).
    out : Path, optional
        Folder for the reading's figures.

    Returns
    -------
    dict
        ``tables`` (noise_bandwidth, inertia_sweep rows), ``data`` (each point's numbers),
        ``texts`` {point: statements}, ``findings`` (all statements, in order), ``figures``
        (paths), ``captions`` {figure stem: text} and ``fit_run`` (the fit check's record).
    """
    data, figs, captions = {}, [], {}
    nb = noise_bandwidth(records, runs)
    sweep = inertia_sweep(records, runs)
    fit = inertia_fit(sweep) if len(sweep) >= 2 else {}
    data["inertia_fit"] = fit
    spec = fit_spec(fit)
    fit_rec = None
    if spec is not None and run_extra is not None:
        fit_rec, _ = run_extra(spec)
        records[spec.name] = fit_rec
    base = results.get("proposed")
    off_spec = find_run(runs, "proposed", AUX_OFF_OPTIONS)
    off = results.get(off_spec.name) if off_spec is not None else None
    if base is not None and base.ok:
        data["aux"] = aux_analysis(base, off, t0=records["proposed"]["t0"])
        data["bellman"] = bellman(base, t0=records["proposed"]["t0"])
        data["b11"] = b11(base.m_hat, paper_auv().mass, base.eta[:, 2])
        captions["fig10_bellman_error"] = bellman_text(data["bellman"])
        if off is not None and out is not None:
            figs.append(save(fig07b_aux_system(base, off), out / "fig07b_aux_system.png"))
            captions["fig07b_aux_system"] = (
                "Fig. 7b (not in the paper): the command of the proposed controller with the "
                "auxiliary system (our default below κ) and with χ held at 0 as eq. (41) prints "
                "it, their difference and ‖χ‖, over the saturated start."
            )
    if sweep and out is not None:
        figs.append(
            save(
                inertia_sensitivity_figure(sweep, fit, PAPER_TABLE1["proposed"]),
                out / "sensitivity_initial_inertia.png",
            )
        )
        captions["sensitivity_initial_inertia"] = (
            "Each channel's IAE against its own initial inertia estimate m̂ᵢᵢ(0) (all three "
            "scaled together), the paper's Table 1 value (dashed), our default (dotted) and the "
            "value that fits the paper (marked; a fit, not a reading); bottom right: "
            "IAE × mean m̂ᵢᵢ over [t0, end], relative to the default run."
        )
    data["identifier_frame"] = identifier_frame(records)
    texts = {
        "noise": noise_texts(nb),
        "aux": aux_texts(data.get("aux", {})),
        "inertia": inertia_texts(sweep, fit, fit_rec, records.get("proposed")),
        "bellman": [bellman_text(data.get("bellman", {}))],
        "b11": [b11_text(data.get("b11", {}))],
        "identifier": [identifier_text(data["identifier_frame"])],
    }
    texts = {k: [t for t in v if t] for k, v in texts.items()}
    return {
        "tables": {"noise_bandwidth": nb, "inertia_sweep": sweep},
        "data": data,
        "texts": texts,
        "findings": [t for v in texts.values() for t in v],
        "figures": figs,
        "captions": captions,
        "fit_run": fit_rec,
    }
