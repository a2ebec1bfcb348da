"""The reading in the report: the section "The paper, read closer" and the initial-inertia
curve of the sensitivity section, as blocks of :mod:`auvtrack.experiments.report`."""

from __future__ import annotations

from ..runs import NOISE_SEED_OFFSETS
from ..sections import table_block
from .inertia import INERTIA_COLUMNS
from .noise_readings import NOISE_BANDWIDTH_COLUMNS

__all__ = ["SECTIONS", "findings_of", "blocks", "sensitivity_blocks"]


SECTIONS = (
    ("noise", "Noise bandwidth (Remark 6, Table 2)"),
    ("aux", "The auxiliary system (41)"),
    ("inertia", "ψ in Table 1"),
    ("bellman", "Fig. 10: the Bellman error"),
    ("b11", "A gap in the proof: step (B.11)"),
    ("identifier", "B-ORL's identifier"),
)


def findings_of(reading: dict) -> list[str]:
    """The reading's statements for the report's findings list."""
    return list(reading.get("findings", [])) if reading else []


def _figure(reading, figures, stem) -> list[tuple]:
    return [
        ("img", path, reading["captions"].get(stem, stem))
        for path in figures or []
        if path.stem == stem
    ]


def blocks(reading: dict, *, figures=None) -> list[tuple]:
    """The report section "The paper, read closer", as blocks of
    :mod:`auvtrack.experiments.report`."""
    if not reading:
        return []
    B = [
        ("h2", "The paper, read closer"),
        (
            "p",
            "Points where a close reading of the paper meets the numbers of this run; each "
            "statement is generated from the run.",
        ),
    ]
    nb = reading["tables"]["noise_bandwidth"]
    for key, title in SECTIONS:
        texts = reading["texts"].get(key, [])
        if not texts:
            continue
        B.append(("h3", title))
        if key == "noise" and nb:
            B.append(
                (
                    "p",
                    "The same standard deviation (the Remark 6 default) under each "
                    "reading of its bandwidth; growth = IAE with noise / IAE of the same "
                    "controller without noise − 1, mean over the noise draws (the "
                    f"proposed controller: {len(NOISE_SEED_OFFSETS)} seeds, the "
                    "baselines: 1); gap = RMS over the channels of growth − the paper's "
                    "growth [points]; ΔIAE = IAE with − without noise.",
                )
            )
            B.append(table_block(nb, NOISE_BANDWIDTH_COLUMNS))
        B += [("p", t) for t in texts]
        if key == "aux":
            B += _figure(reading, figures, "fig07b_aux_system")
        if key == "inertia":
            B.append(
                (
                    "p",
                    "The curve of each channel's IAE against m̂ᵢᵢ(0) is in the sensitivity section.",
                )
            )
    return B


def sensitivity_blocks(reading: dict, *, figures=None) -> list[tuple]:
    """The initial-inertia curve for the sensitivity section."""
    if not reading or not reading["tables"]["inertia_sweep"]:
        return []
    B = [
        ("h3", "Initial inertia estimate M̂(0) and ψ in Table 1"),
        (
            "p",
            "The proposed controller with M̂(0) scaled, all three entries together (the law "
            "keeps the channels apart: m̂ᵢᵢ only enters channel i), so each channel's curve "
            "is read against its own m̂ᵢᵢ(0); mean m̂ over [t0, end].",
        ),
    ]
    B.append(table_block(reading["tables"]["inertia_sweep"], INERTIA_COLUMNS))
    B.append(
        (
            "p",
            "What the curve says, and the fit of the paper's ψ, is under 'ψ in Table 1' "
            "in the section 'The paper, read closer'.",
        )
    )
    B += _figure(reading, figures, "sensitivity_initial_inertia")
    return B
