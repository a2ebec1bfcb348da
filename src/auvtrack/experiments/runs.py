"""The runs of the paper's experiment: the paper's numbers, the run list, one run."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import metrics
from ..controllers import CONTROLLERS
from ..io import write_json
from ..scenarios import paper, paper_noise
from ..sensors import SensorNoise
from ..sim import simulate
from ..vehicles import paper_auv

CHANNELS = ("x", "y", "psi")
IAE_T0 = 10.0
PAPER_CONTROLLERS = ("proposed", "l-orl", "b-orl")

# Table 1 and Table 2 of the paper: IAE from t0 over x [m s], y [m s], psi [rad s].
PAPER_TABLE1 = {
    "proposed": (1.547, 1.169, 0.2477),
    "l-orl": (2.237, 1.795, 0.8466),
    "b-orl": (5.498, 2.098, 0.2907),
}
PAPER_TABLE2 = {
    "proposed": (1.724, 1.382, 0.3429),
    "l-orl": (2.389, 1.991, 0.8964),
    "b-orl": (5.908, 2.411, 0.3757),
}
# The "IAE reductions" claimed in the text of Section 4 [%], by (channel, other controller).
PAPER_REDUCTIONS = {
    ("x", "l-orl"): 44.6,
    ("x", "b-orl"): 255.4,
    ("y", "l-orl"): 53.6,
    ("y", "b-orl"): 79.5,
    ("psi", "l-orl"): 241.8,
    ("psi", "b-orl"): 17.4,
}


@dataclass(frozen=True)
class RunSpec:
    """One run of the experiment.

    name : file stem and key ("proposed+noise"); controller : registered name;
    noise : Remark 6 noise on; options : controller keyword options;
    label : display name; group : "paper", "noise", "classical", "matched",
    "ablation", "sensitivity", "noise-scale", "noise-bandwidth" or "inertia";
    note : what a variant changes and why; noise_scale : factor on the Remark 6
    noise standard deviations (noise runs); noise_options : other
    :class:`~auvtrack.SensorNoise` keywords (``hold``, ``correlation_time``);
    seed_offset : added to the experiment's seed (repeats with other noise draws).
    """

    name: str
    controller: str
    noise: bool = False
    options: dict = field(default_factory=dict)
    label: str = ""
    group: str = "paper"
    note: str = ""
    noise_scale: float = 1.0
    noise_options: dict = field(default_factory=dict)
    seed_offset: int = 0


def _matched_inertia() -> tuple:
    return tuple(float(m) for m in paper_auv().mass)


RUNS: tuple[RunSpec, ...] = (
    RunSpec("proposed", "proposed", label="Proposed"),
    RunSpec("l-orl", "l-orl", label="L-ORL"),
    RunSpec("b-orl", "b-orl", label="B-ORL"),
    RunSpec("proposed+noise", "proposed", True, label="Proposed", group="noise"),
    RunSpec("l-orl+noise", "l-orl", True, label="L-ORL", group="noise"),
    RunSpec("b-orl+noise", "b-orl", True, label="B-ORL", group="noise"),
    RunSpec("pid", "pid", label="PID", group="classical"),
    RunSpec("backstepping", "backstepping", label="Backstepping", group="classical"),
    RunSpec("smc", "smc", label="SMC", group="classical"),
    RunSpec(
        "proposed-matched",
        "proposed",
        False,
        {"initial_inertia": _matched_inertia()},
        label="Proposed, M̂(0) = M (information-matched)",
        group="matched",
        note="The proposed controller with its inertia estimate started from the "
        "vehicle's nominal inertia, i.e. the model information L-ORL and B-ORL "
        "receive.",
    ),
    RunSpec(
        "proposed-compensated",
        "proposed",
        False,
        {"feedforward": True, "eso_input": "applied"},
        label="Proposed + compensation (ablation, not in the paper)",
        group="ablation",
        note="Law (42) applies −K_s s − ½∇φᵀŴ_a only: the ESO estimate f̂ and the "
        "reference acceleration enter the critic's Bellman error but never the force. "
        "This variant adds the certainty-equivalent term −Λη̇_e − f̂ + η̈_d to δ_m and "
        "feeds the ESO the input the vehicle actually received, R M̂⁻¹ sat(δ_c) "
        "(with the printed ESO input, compensation winds up under saturation). Same "
        "M̂(0), no model information.",
    ),
    RunSpec(
        "l-orl-no-identifier",
        "l-orl",
        False,
        {"identifier": False},
        label="L-ORL without identifier (ablation)",
        group="ablation",
        note="L-ORL with its RBF identifier switched off: nominal inertia and "
        "feedback-linearisation only.",
    ),
    RunSpec(
        "b-orl-no-identifier",
        "b-orl",
        False,
        {"identifier": False},
        label="B-ORL without identifier (ablation)",
        group="ablation",
        note="B-ORL with its RBF identifier switched off.",
    ),
    RunSpec(
        "b-orl-body-identifier",
        "b-orl",
        False,
        {"identifier_frame": "body"},
        label="B-ORL, identifier in the body frame (ablation)",
        group="ablation",
        note="B-ORL's identifier sees only ν, but the unknown part of f, "
        "−R(ψ)M⁻¹(Cν + Dν + d), depends on ψ through R(ψ): this variant learns the "
        "body-frame term and rotates it, f̂ = R(ψ)W_fᵀS_f(ν), with W_f driven by "
        "R(ψ)ᵀz₂.",
    ),
)
# One change at a time to a choice the paper leaves open (docs/design.md §3), for the
# proposed controller: (option, value, why this alternative)
SENSITIVITY = (
    ("exploration", False, "no exploration signal n(t)"),
    ("aux_below_threshold", "hold", "eq. (41) as printed below kappa: chi stays 0"),
    ("aux_update", "euler", "explicit Euler for eq. (41)"),
    ("velocity_source", "observer", "s from the ESO velocity x2_hat (output feedback)"),
    ("eso_input", "applied", "ESO fed R M_hat^-1 sat(delta_c)"),
    ("eso_init", "zero", "ESO started at 0 instead of the first measurement"),
    ("initial_inertia", (5.0, 5.0, 0.5), "M_hat(0) halved"),
    ("initial_inertia", (20.0, 20.0, 2.0), "M_hat(0) doubled"),
    ("rbf_width", 1.0, "narrower basis"),
    ("rbf_width", 4.0, "wider basis"),
    ("aux_threshold", 0.1, "kappa ten times larger"),
    ("sample_time", 0.01, "controller sampled every 10 ms (plant still at 1 ms)"),
)
RUNS = RUNS + tuple(
    RunSpec(
        f"sensitivity-{i:02d}",
        "proposed",
        False,
        {opt: val},
        label=f"{opt} = {val}",
        group="sensitivity",
        note=why,
    )
    for i, (opt, val, why) in enumerate(SENSITIVITY)
)
NOISE_SCALES = (3.0, 10.0)
"""Factors on the Remark 6 noise (std [0.1 m, 0.1 m, 0.02 rad]) for the noise-magnitude runs."""
RUNS = RUNS + tuple(
    RunSpec(
        f"{ctrl}+noise-x{scale:g}",
        ctrl,
        True,
        label=f"{label}, noise ×{scale:g}",
        group="noise-scale",
        noise_scale=scale,
        note="Remark 6 gives no magnitude: the same window with larger noise",
    )
    for ctrl, label in (("proposed", "Proposed"), ("l-orl", "L-ORL"), ("b-orl", "B-ORL"))
    for scale in NOISE_SCALES
)


def _plain(v):
    """Options compared by value: tuples, lists and arrays alike."""
    if isinstance(v, (tuple, list, np.ndarray)):
        return tuple(float(x) for x in np.asarray(v, dtype=float).ravel())
    return v


def same_options(a: dict, b: dict) -> bool:
    """True when two option dicts set the same keys to the same values."""
    return set(a) == set(b) and all(_plain(a[k]) == _plain(b[k]) for k in a)


def find_run(
    runs,
    controller: str,
    options: dict | None = None,
    *,
    noise: bool = False,
    noise_options: dict | None = None,
    seed_offset: int = 0,
    noise_scale: float = 1.0,
):
    """The first spec in ``runs`` with exactly these settings, or None."""
    for spec in runs:
        if (
            spec.controller == controller
            and spec.noise == noise
            and same_options(spec.options, options or {})
            and (
                not noise
                or (
                    same_options(spec.noise_options, noise_options or {})
                    and spec.seed_offset == seed_offset
                    and spec.noise_scale == noise_scale
                )
            )
        ):
            return spec
    return None


def _add_missing(runs: tuple, new: list) -> tuple:
    """``runs`` plus the specs of ``new`` whose settings no run of ``runs`` has yet."""
    out = list(runs)
    for spec in new:
        if (
            find_run(
                out,
                spec.controller,
                spec.options,
                noise=spec.noise,
                noise_options=spec.noise_options,
                seed_offset=spec.seed_offset,
                noise_scale=spec.noise_scale,
            )
            is None
        ):
            out.append(spec)
    return tuple(out)


# The paper read closer (experiments/reading/noise_readings.py). Remark 6 gives neither the
# size nor the bandwidth of its noise: Table 2 under several readings of the bandwidth, the
# same std.
# (key, description, SensorNoise keywords, controller options of the reading)
NOISE_READINGS: tuple[tuple[str, str, dict, dict], ...] = (
    ("step", "new value every 1 ms plant step (default)", {}, {}),
    ("hold10ms", "held 10 ms", {"hold": 0.01}, {}),
    ("hold50ms", "held 50 ms", {"hold": 0.05}, {}),
    ("hold100ms", "held 100 ms", {"hold": 0.1}, {}),
    (
        "ctrl10ms",
        "new value every controller sample, controller at 10 ms",
        {"hold": "controller"},
        {"sample_time": 0.01},
    ),
    ("gm0.1s", "coloured (Gauss-Markov), T = 0.1 s", {"correlation_time": 0.1}, {}),
    ("gm1s", "coloured (Gauss-Markov), T = 1 s", {"correlation_time": 1.0}, {}),
)
NOISE_SEED_OFFSETS = (0, 1, 2)
"""Noise draws per reading for the proposed controller (the baselines: the first only)."""


def noise_run_name(controller: str, reading: str, seed_offset: int = 0) -> str:
    """Run name of ``controller`` under a noise reading (the default reading keeps "+noise")."""
    base = f"{controller}+noise" + ("" if reading == "step" else f"-{reading}")
    return base + (f"-seed+{seed_offset}" if seed_offset else "")


def _noise_bandwidth_runs() -> list:
    out = []
    labels = {"proposed": "Proposed", "l-orl": "L-ORL", "b-orl": "B-ORL"}
    for key, what, noise_opts, ctrl_opts in NOISE_READINGS:
        for ctrl in PAPER_CONTROLLERS:
            if ctrl_opts:  # the calm twin of a reading that changes the controller
                out.append(
                    RunSpec(
                        f"{ctrl}-{key}",
                        ctrl,
                        False,
                        dict(ctrl_opts),
                        label=f"{labels[ctrl]}, {what} (no noise)",
                        group="noise-bandwidth",
                        note=what,
                    )
                )
            offsets = NOISE_SEED_OFFSETS if ctrl == "proposed" else NOISE_SEED_OFFSETS[:1]
            for off in offsets:
                out.append(
                    RunSpec(
                        noise_run_name(ctrl, key, off),
                        ctrl,
                        True,
                        dict(ctrl_opts),
                        label=f"{labels[ctrl]}, noise {what}" + (f", seed +{off}" if off else ""),
                        group="noise-bandwidth",
                        note=what,
                        noise_options=dict(noise_opts),
                        seed_offset=off,
                    )
                )
    return out


def default_initial_inertia() -> np.ndarray:
    """The proposed controller's default M_hat(0) diagonal."""
    return np.asarray(CONTROLLERS["proposed"]().settings()["initial_inertia"], dtype=float)


INERTIA_SCALES = (0.5, 1.0, 1.5, 2.0, 2.5, 2.76)
"""M_hat(0) = scale x the default diag(10, 10, 1), all three entries together: m_hat_33(0) from
0.5 to the vehicle's m_33 = 2.76 (Section 4); 1 is the default run."""


def _inertia_runs() -> list:
    m0 = default_initial_inertia()
    return [
        RunSpec(
            f"inertia-x{k:g}",
            "proposed",
            False,
            {"initial_inertia": tuple(float(v) for v in k * m0)},
            label=f"Proposed, M̂(0) = {k:g} × default",
            group="inertia",
            note="initial inertia estimate scaled, all entries together",
        )
        for k in INERTIA_SCALES
        if k != 1.0
    ]


RUNS = _add_missing(RUNS, _noise_bandwidth_runs() + _inertia_runs())

ABLATION_ROWS = (
    "proposed",
    "proposed-matched",
    "proposed-compensated",
    "l-orl",
    "l-orl-no-identifier",
    "b-orl",
    "b-orl-no-identifier",
    "b-orl-body-identifier",
)


# --------------------------------------------------------------------------- helpers
def _num(v) -> float:
    return float("nan") if v is None else float(v)


# --------------------------------------------------------------------------- runs
def run_one(spec: RunSpec, *, duration: float, seed: int, t0: float) -> tuple[dict, object]:
    """Simulate one spec; returns (record, Result or None). Never raises for a bad run."""
    seed = seed + spec.seed_offset
    rec = {
        "name": spec.name,
        "label": spec.label,
        "controller": spec.controller,
        "noise": spec.noise,
        "noise_scale": spec.noise_scale if spec.noise else 0.0,
        "noise_options": spec.noise_options if spec.noise else {},
        "options": spec.options,
        "group": spec.group,
        "seed": seed,
        "duration": duration,
        "t0": t0,
    }
    if spec.controller not in CONTROLLERS:
        rec.update(
            status="unavailable",
            message=f"controller {spec.controller!r} is not "
            f"registered (have {sorted(CONTROLLERS)})",
            t_stop=0.0,
            wall_time_s=0.0,
            iae=[None] * 3,
            metrics={},
            settings={},
        )
        return rec, None
    start = time.perf_counter()
    try:
        noise: bool | SensorNoise = spec.noise
        if noise and (spec.noise_scale != 1.0 or spec.noise_options):
            base = paper_noise()
            noise = SensorNoise(
                eta_std=base.eta_std * spec.noise_scale,
                nu_std=base.nu_std * spec.noise_scale,
                start=base.start,
                stop=base.stop,
                **spec.noise_options,
            )
        sc = paper(
            spec.controller,
            sensor_noise=noise,
            seed=seed,
            duration=duration,
            controller_options=dict(spec.options) or None,
        )
        res = simulate(sc)
    except Exception as exc:  # a broken controller must not stop the reproduction
        rec.update(
            status="error",
            message=f"{type(exc).__name__}: {exc}",
            t_stop=0.0,
            wall_time_s=time.perf_counter() - start,
            iae=[None] * 3,
            metrics={},
            settings={},
        )
        return rec, None
    wall = time.perf_counter() - start
    summ = metrics.summary(res, t0)
    ok = res.ok
    iae = [summ.get(f"iae_{c}") for c in CHANNELS] if ok else [None] * 3
    # mean inertia estimate over [t0, end] (the invariant IAE x mean m_hat, reading/inertia.py)
    # (only a controller with an inertia estimate records m_hat)
    late = res.t >= t0
    m_hat = res.diagnostics.get("m_hat")
    mean_m_hat = (
        m_hat[late].mean(axis=0).tolist()
        if ok and m_hat is not None and late.any() and np.all(np.isfinite(m_hat[late]))
        else None
    )
    rec.update(
        status=res.status,
        message=res.message,
        t_stop=float(res.t_stop),
        wall_time_s=wall,
        iae=iae,
        metrics=summ,
        settings=res.settings,
        mean_m_hat=mean_m_hat,
    )
    return rec, res


def _write_record(out: Path, rec: dict) -> Path:
    path = out / "runs" / f"{rec['name']}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_json(path, rec)  # strict JSON (NaN as null), replaced atomically
