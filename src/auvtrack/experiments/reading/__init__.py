"""The paper read closer: six points where a careful reading of Li, Wang and Ma (2023)
meets the numbers of the reproduction, one module each.

1. Noise bandwidth (Remark 6, Table 2): Table 2 under several readings of the noise's
   bandwidth, the same standard deviation (runs ``NOISE_READINGS``); :mod:`.noise_readings`.
2. The auxiliary system (41) as printed cannot grow: the sign of d||chi||^2/dt of eq. (41)
   along the recorded run, and Fig. 7 with and without chi; :mod:`.aux_system`.
3. psi in Table 1: each channel's IAE against M_hat(0) (runs ``INERTIA_SCALES``), the
   value that fits the paper's psi, and the invariant IAE x mean m_hat; :mod:`.inertia`.
4. Fig. 10: the Bellman error beside -gamma J_hat and the critic weights' time constant;
   :mod:`.bellman_error`.
5. A gap in the proof: (B.11) needs R M^-1 M_hat R^-1 = diag(m_hat_ii / m_ii);
   :mod:`.proof_gap`.
6. B-ORL's identifier in the body frame, rotated by R(psi); :mod:`.body_identifier`.

Every number in the texts comes from the run records or the kept time series of the
run; :func:`analyse` (:mod:`.analysis`) gathers them, :func:`findings_of` and
:func:`blocks` (:mod:`.report_section`) say them. What the analyses share is in
:mod:`.common`.
"""

from .analysis import analyse, keeps
from .aux_system import AUX_OFF_OPTIONS, aux_analysis, aux_bound, aux_rate, aux_texts
from .bellman_error import bellman, bellman_text, exp_fit
from .body_identifier import BODY_IDENTIFIER_RUN, identifier_frame, identifier_text
from .common import SYM
from .inertia import (
    FIT_RUN,
    INERTIA_COLUMNS,
    fit_spec,
    inertia_fit,
    inertia_sweep,
    inertia_texts,
)
from .noise_readings import (
    CLEAR_GAP,
    NOISE_BANDWIDTH_COLUMNS,
    closest_reading,
    noise_bandwidth,
    noise_texts,
    paper_delta,
    paper_growth,
)
from .proof_gap import b11, b11_matrix, b11_text
from .report_section import SECTIONS, blocks, findings_of, sensitivity_blocks

__all__ = [
    "analyse",
    "aux_rate",
    "aux_bound",
    "aux_analysis",
    "noise_bandwidth",
    "closest_reading",
    "inertia_sweep",
    "inertia_fit",
    "bellman",
    "b11",
    "b11_matrix",
    "identifier_frame",
    "findings_of",
    "blocks",
    "sensitivity_blocks",
    "keeps",
    # the constants and the texts of each point, importable from here as before the split
    "AUX_OFF_OPTIONS",
    "BODY_IDENTIFIER_RUN",
    "CLEAR_GAP",
    "FIT_RUN",
    "INERTIA_COLUMNS",
    "NOISE_BANDWIDTH_COLUMNS",
    "SECTIONS",
    "SYM",
    "aux_texts",
    "bellman_text",
    "b11_text",
    "exp_fit",
    "fit_spec",
    "identifier_text",
    "inertia_texts",
    "noise_texts",
    "paper_delta",
    "paper_growth",
]
