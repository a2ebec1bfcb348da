"""Options many controllers share: the sample time, the actuator limits, the nominal
inertia, the initial weights of an actor-critic pair and the four options of a Gaussian
RBF basis."""

from __future__ import annotations

from ..._validation import ConfigError
from ...options import Option, Options
from ..rbf import GaussianBasis

__all__ = [
    "SAMPLE_TIME",
    "TAU_MAX",
    "NOMINAL_INERTIA",
    "INITIAL_WEIGHTS",
    "basis_options",
    "check_basis",
]

SAMPLE_TIME = Option(
    "sample_time",
    0.001,
    unit="s",
    symbol="T_s",
    doc="controller period: the command is "
    "held between samples; step() uses it when dt is not given",
    gt=0.0,
    le=1.0e6,
    plant="time_step",
)

TAU_MAX = Option(
    "tau_max",
    (80.0, 80.0, 5.0),
    unit="N, N, N m",
    symbol="tau_max",
    equation="eq. (2)",
    doc="actuator limits the controller assumes (0: no actuator in that degree of freedom)",
    ge=0.0,
    le=1.0e9,
    plant="tau_max",
)


NOMINAL_INERTIA = Option(
    "nominal_inertia",
    (25.8, 24.6612, 2.76),
    unit="kg, kg, kg m^2",
    symbol="diag(M_nom)",
    equation="Section 4",
    doc="nominal inertia the controller assumes (also sets C(nu)); "
    "its own setting, not the plant's",
    gt=0.0,
    le=1.0e9,
    search=(1.0, 1.0e3),
)


INITIAL_WEIGHTS = Options(
    Option(
        "initial_critic_weight",
        0.1,
        symbol="W_c(0)",
        equation="Section 4",
        doc="every entry of the critic weights at t = 0",
        ge=-1.0e3,
        le=1.0e3,
        search=(-1.0, 1.0),
    ),
    Option(
        "initial_actor_weight",
        0.1,
        symbol="W_a(0)",
        equation="Section 4",
        doc="every entry of the actor weights at t = 0",
        ge=-1.0e3,
        le=1.0e3,
        search=(-1.0, 1.0),
    ),
)
"""W_c(0), W_a(0) of an actor-critic pair: 0.1 everywhere, as the paper's networks."""


def basis_options(
    prefix: str = "",
    *,
    n: int = 12,
    low: float = -6.0,
    high: float = 6.0,
    width: float = 2.0,
    what: str = "phi(s)",
    equation: str = "",
) -> Options:
    """The four options of a Gaussian RBF basis
    (:class:`~auvtrack.controllers.rbf.GaussianBasis`): ``n_neurons`` (``{prefix}neurons``
    with a prefix), ``{prefix}rbf_low``, ``_high`` and ``_width``."""
    count = f"{prefix}neurons" if prefix else "n_neurons"
    return Options(
        Option(
            count,
            n,
            symbol="N",
            equation=equation,
            doc=f"number of Gaussian RBFs of {what}",
            ge=1,
            le=10000,
            search=(max(1, n // 4), 4 * n),
        ),
        Option(
            f"{prefix}rbf_low",
            low,
            symbol="c_1",
            doc=f"first RBF centre offset of {what}; "
            "centres are c_j [1, ..., 1], c_j evenly spaced",
            ge=-1.0e3,
            le=1.0e3,
            search=(4.0 * low, low / 4.0) if low < 0 else (low / 4.0, 4.0 * low),
        ),
        Option(
            f"{prefix}rbf_high",
            high,
            symbol="c_N",
            doc=f"last RBF centre offset of {what}",
            ge=-1.0e3,
            le=1.0e3,
            search=(high / 4.0, 4.0 * high) if high > 0 else (4.0 * high, high / 4.0),
        ),
        Option(
            f"{prefix}rbf_width",
            width,
            symbol="b",
            doc=f"RBF width of {what}, phi_j = exp(-||z - c_j 1||^2 / b^2)",
            ge=1.0e-3,
            le=1.0e3,
            search=(width / 4.0, 4.0 * width),
        ),
    )


def check_basis(ctrl, prefix: str = ""):
    """The :class:`~auvtrack.controllers.rbf.GaussianBasis` of ``basis_options(prefix)``,
    checking across options that ``rbf_high > rbf_low`` (named by the options)."""
    count = f"{prefix}neurons" if prefix else "n_neurons"
    n = getattr(ctrl, count)
    lo, hi = getattr(ctrl, f"{prefix}rbf_low"), getattr(ctrl, f"{prefix}rbf_high")
    if n > 1 and hi <= lo:
        raise ConfigError(f"{prefix}rbf_high: must exceed {prefix}rbf_low ({lo}), got {hi}")
    return GaussianBasis(n, lo, hi, getattr(ctrl, f"{prefix}rbf_width"))
