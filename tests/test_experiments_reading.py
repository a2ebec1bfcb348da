"""The paper read closer (experiments/reading/): eq. (41)'s sign along a saturated run, the
(B.11) ratio against numpy, the fits, and the report section regenerated from a short run."""

import json
import math

import numpy as np
import pytest

import auvtrack
from auvtrack.experiments import reading
from auvtrack.experiments import runs as exp_runs
from auvtrack.experiments.sections import table_block
from auvtrack.experiments.tables import fmt
from auvtrack.scenarios import paper
from auvtrack.sim import simulate


@pytest.fixture(scope="module")
def saturated():
    """The paper run's first 3 s: the command saturates until about 2 s (Fig. 7)."""
    return simulate(paper("proposed", duration=3.0))


def _eq41_rate(s, dd, chi, k_chi, kappa):
    """chi^T chi_dot of eq. (41) as printed, row by row (independent of reading.aux_rate)."""
    out = np.zeros(len(chi))
    for k in range(len(chi)):
        n2 = float(chi[k] @ chi[k])
        if n2 >= kappa**2:
            a = (2.0 * abs(float(s[k] @ dd[k])) + 3.0 * float(dd[k] @ dd[k])) / n2
            chi_dot = -k_chi * chi[k] - a * chi[k] + 2.0 * dd[k]
            out[k] = float(chi[k] @ chi_dot)
    return out


def test_chi_norm_falls_wherever_eq41_applies(saturated):
    r = saturated
    ctrl = r.settings["controller"]
    k_chi, kappa = np.array(ctrl["aux_gain"]), ctrl["aux_threshold"]
    dd = r.tau - r.tau_cmd  # eq. (40)
    assert np.any(dd != 0.0)  # the run does saturate
    above = np.linalg.norm(r.chi, axis=1) >= kappa
    assert above.sum() > 100  # and eq. (41) is active
    rate = _eq41_rate(r.s, dd, r.chi, k_chi, kappa)
    assert np.all(rate[above] < 0.0)
    np.testing.assert_allclose(
        reading.aux_rate(r.s, dd, r.chi, k_chi, kappa), rate, rtol=1e-12, atol=1e-12
    )
    bound = reading.aux_bound(r.s, dd, r.chi, k_chi)
    assert np.all(rate[above] <= bound[above] + 1e-9 * np.abs(bound[above]))


def test_aux_rate_is_the_controllers_eq41():
    """With explicit Euler, chi_k . (chi_(k+1) - chi_k) / dt is the kernel's chi^T chi_dot."""
    r = simulate(paper("proposed", duration=2.0, controller_options={"aux_update": "euler"}))
    ctrl = r.settings["controller"]
    dt = ctrl["sample_time"]
    dd = r.tau - r.tau_cmd
    rate = reading.aux_rate(r.s, dd, r.chi, np.array(ctrl["aux_gain"]), ctrl["aux_threshold"])
    above = np.linalg.norm(r.chi[:-1], axis=1) >= ctrl["aux_threshold"]
    assert above.sum() > 10
    fd = np.sum(r.chi[:-1] * (r.chi[1:] - r.chi[:-1]), axis=1) / dt
    np.testing.assert_allclose(rate[:-1][above], fd[above], rtol=1e-6, atol=1e-6)


def test_aux_rate_sign_is_not_forced():
    """The rate can be positive for K_chi < 1 (so the negative sign above is a finding)."""
    chi = np.array([[1.0, 0.0, 0.0]])
    dd = np.array([[0.5, 0.0, 0.0]])
    s = np.zeros((1, 3))
    assert reading.aux_rate(s, dd, chi, np.full(3, 0.1), 0.01)[0] > 0
    assert reading.aux_rate(s, dd, chi, np.full(3, 30.0), 0.01)[0] < 0


def test_aux_analysis_numbers(saturated):
    off = simulate(paper("proposed", duration=3.0, controller_options=reading.AUX_OFF_OPTIONS))
    a = reading.aux_analysis(saturated, off, t0=0.0)
    norm = np.linalg.norm(saturated.chi, axis=1)
    assert a["peak"] == norm.max() and a["t_peak"] == saturated.t[np.argmax(norm)]
    assert a["above_samples"] == int(np.sum(norm >= 0.01))
    assert a["max_rate_above"] < 0 and a["bound_holds"]
    assert a["off_chi_max"] == 0.0  # eq. (41) as printed: chi stays 0
    assert a["off_cmd_diff"] == pytest.approx(np.abs(saturated.tau_cmd - off.tau_cmd).max())
    # one step of 2 dt |dDelta| from (nearly) zero gives the peak
    assert a["peak"] == pytest.approx(a["step_before_peak"], rel=0.05)


def test_b11_ratio_against_numpy(saturated):
    mass = auvtrack.vehicles.paper_auv().mass
    m_hat, psi = saturated.m_hat, saturated.eta[:, 2]
    d = reading.b11(m_hat, mass, psi)
    q = [(m[0] / mass[0]) / (m[1] / mass[1]) for m in m_hat]
    assert d["ratio_min"] == pytest.approx(min(q), rel=1e-12)
    assert d["ratio_max"] == pytest.approx(max(q), rel=1e-12)
    assert d["ratio_mean"] == pytest.approx(float(np.mean(q)), rel=1e-12)
    A = reading.b11_matrix(m_hat, mass, psi)
    for k in (0, 500, len(psi) - 1):
        c, s = math.cos(psi[k]), math.sin(psi[k])
        R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        want = R @ np.diag(1.0 / mass) @ np.diag(m_hat[k]) @ np.linalg.inv(R)
        np.testing.assert_allclose(A[k], want, atol=1e-14)
        a, b = m_hat[k, 0] / mass[0], m_hat[k, 1] / mass[1]
        assert A[k, 0, 1] == pytest.approx((a - b) * c * s, abs=1e-14)
    off = np.abs(A[:, 0, 1])
    assert d["offdiag_max"] == pytest.approx(off.max(), rel=1e-12)
    # equal ratios make the matrix diagonal, as (B.11) assumes
    equal = np.column_stack([mass[0] * np.ones(4), mass[1] * np.ones(4), np.ones(4)])
    assert reading.b11(equal, mass, np.linspace(0, 1, 4))["offdiag_max"] < 1e-15


def test_inertia_fit_is_exact_for_a_power_law():
    rows = [
        {
            "scale": k,
            **{
                f"iae_{c}": v / k**p
                for c, v, p in zip(
                    exp_runs.CHANNELS, (1.7, 1.2, 0.34), (1.0, 0.5, 0.7), strict=True
                )
            },
        }
        for k in (0.5, 1.0, 2.0, 3.0)
    ]
    fit = reading.inertia_fit(rows)
    paper1 = exp_runs.PAPER_TABLE1["proposed"]
    assert fit["x"] == pytest.approx(1.7 / paper1[0], rel=1e-12)
    assert fit["y"] == pytest.approx((1.2 / paper1[1]) ** 2, rel=1e-12)
    assert fit["psi"] == pytest.approx((0.34 / paper1[2]) ** (1 / 0.7), rel=1e-12)
    assert reading.inertia_fit(rows[:1])["x"] is None


def test_exponential_fit_recovers_the_time_constant():
    t = np.linspace(10, 90, 801)
    a, b, tau = reading.exp_fit(t, 2.0 + 3.0 * np.exp(-(t - 10) / 7.0))
    assert (a, b, tau) == pytest.approx((2.0, 3.0, 7.0), rel=1e-6)


def test_closest_reading():
    rows = [
        {"reading": k, "what": k, "controller": "proposed", "gap": g}
        for k, g in (("a", 5.0), ("b", 2.0), ("c", float("nan")))
    ]
    best = reading.closest_reading(rows)
    assert best["reading"] == "b" and best["score"] == 2.0


def test_table_block_formats_every_cell_and_marks_a_missing_one():
    rows = [{"a": 1.23456, "b": "text"}, {"a": 0.0}]
    block = table_block(rows, [("a", "A"), ("b", "B")])
    assert block == ("table", ["A", "B"], [["1.235", "text"], ["0", "—"]])


# --------------------------------------------------------------------------- the report
@pytest.fixture(scope="module")
def short(short_reproduction):
    return short_reproduction


def test_report_section_regenerated_from_the_run(short):
    out, tab = short
    rd = tab["reading"]
    md = (out / "report.md").read_text()
    assert "## The paper, read closer" in md
    assert "### Initial inertia estimate M̂(0) and ψ in Table 1" in md
    for s in rd["findings"]:
        assert s in md and s in tab["findings"]
    kinds = (
        "Noise bandwidth",
        "The auxiliary system (41)",
        "ψ in Table 1",
        "Fig. 10:",
        "A gap in the proof",
        "B-ORL's identifier",
    )
    for k in kinds:
        assert sum(s.startswith(k) for s in rd["findings"]) == 1, k
    for stem in ("fig07b_aux_system", "sensitivity_initial_inertia"):
        assert (out / f"{stem}.png").read_bytes()[:4] == b"\x89PNG"
        assert f"]({stem}.png)" in md
    assert rd["captions"]["fig10_bellman_error"] in md
    assert [k for k, _ in reading.SECTIONS] == list(rd["texts"])
    for stem in ("noise_bandwidth", "inertia_sweep"):
        assert (out / f"{stem}.md").read_text().splitlines()[0] in md


def test_reading_numbers_come_from_the_run(short):
    out, tab = short
    rd = tab["reading"]
    res = simulate(paper("proposed", duration=12.0))
    aux = rd["data"]["aux"]
    norm = np.linalg.norm(res.chi, axis=1)
    assert aux["peak"] == norm.max()
    assert f"‖χ‖ peaks at {fmt(aux['peak'])} at t = " in "\n".join(rd["findings"])
    b = rd["data"]["bellman"]
    assert b["at"][0]["t"] == pytest.approx(10.0)
    assert b["at"][0]["e_c"] == res.e_c[10000]
    mass = auvtrack.vehicles.paper_auv().mass
    assert rd["data"]["b11"] == reading.b11(res.m_hat, mass, res.eta[:, 2])
    # 12 s end before the 50-55 s noise window: no reading can change an IAE yet
    nb = tab["noise_bandwidth"]
    assert {r["reading"] for r in nb} == {k for k, *_ in exp_runs.NOISE_READINGS}
    assert all(r[f"growth_{c}"] == 0.0 for r in nb for c in exp_runs.CHANNELS)
    # the sweep: one row per scale, the default run included, IAE from the records
    sweep = tab["inertia_sweep"]
    assert [r["scale"] for r in sweep] == list(exp_runs.INERTIA_SCALES)
    for r in sweep:
        rec = json.loads((out / "runs" / f"{r['run']}.json").read_text())
        assert r["iae_psi"] == rec["iae"][2]
        assert r["invariant_psi"] == pytest.approx(rec["iae"][2] * rec["mean_m_hat"][2])
    fit = rd["data"]["inertia_fit"]
    fit_file = out / "runs" / f"{reading.FIT_RUN}.json"
    assert fit_file.exists() == (fit.get("psi") is not None)
