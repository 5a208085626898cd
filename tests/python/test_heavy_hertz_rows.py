"""The hertz-creep rows of docs/validation.md that need whole runs: the warm start of a force law's
contact iteration (6b), the trapezoidal contact rates' ringing at 40 km/h (6b) and the standards'
part of the paper's case with one car (8b).

Marked ``heavy`` (more than ~10 s; pyproject.toml): the test command runs them like every other
test; ``-m "not heavy"`` leaves them out of a local run. Eight runs: three 6-car runs of the TB/T
variant at 80 km/h (examples/paper_ladder_tbt3352.json, hertz-creep, dt = 1 ms), four at 40 km/h
(dt = 1 and 0.5 ms, each with the backward-difference and the trapezoidal contact rates) and one
car of examples/paper_ladder.json at 80 km/h.

What is asserted. These are the model's numbers, with no independent reference: what is checked is
the statement the document draws from each, with a bound derived from the run's own tolerances or
from the order of the time discretisation (written beside each assertion), and the values are
printed. No number of an earlier run is asserted as a reference.
"""
import math
import time

import numpy as np
import pytest

from tblad import _core
from tblad import case_study as cs
from tblad import evaluation as ev
from tblad import levels as lv

TBT = "examples/paper_ladder_tbt3352.json"
PAPER = "examples/paper_ladder.json"
KEYS = ("derailment_factor_max", "offload_factor_max", "carbody_acc_vertical_max_ms2",
        "carbody_acc_lateral_max_ms2")


def _run(case, *, speed_kmh, dt_s=None, n_cars=None, **options):
    """One hertz-creep run of ``case`` through `tblad._core.simulate_coupled` with the given
    `CoupledOptions` fields set: the raw result, the summary and the static wheel load P0 (N, the
    train's weight over its wheels; the metro B car's wheels carry equal static loads)."""
    cm = cs.build_case(case, speed_kmh=speed_kmh, dt_s=dt_s, n_cars=n_cars, contact="hertz-creep")
    for k, v in options.items():
        setattr(cm.options, k, v)
    t0 = time.perf_counter()
    r = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, cm.options)
    s = cs._postprocess(cm, r, time.perf_counter() - t0).summary
    assert s["unconverged_steps"] == 0 and s["contact_losses"] == 0, options
    p0 = float(r.static_contact_force) / np.asarray(r.wheel_P).shape[1]
    print(f"  {speed_kmh:g} km/h dt {cm.options.dt:g} s {options}: "
          + ", ".join(f"{k} {s[k]:.8g}" for k in KEYS)
          + f", true solves per step {s['wheel_rail_iterations_mean']:.3f}")
    return r, s, p0


@pytest.mark.heavy
@pytest.mark.validation
def test_warm_start_reaches_the_cold_starts_solution_with_fewer_solves():
    """§6b, the warm start: the contact iteration started from the previous step's forces
    (`CoupledOptions.warm_start`) instead of zero reaches the same converged solution with fewer
    true solves per step. TB/T variant, 80 km/h, ladder, 6 cars, dt = 1 ms.

    "The same solution" can only mean: the same to within the force tolerance's effect. Each step
    stops once every channel's residual is below the tolerance (0.1 N); the two starts stop at
    different points within it, 0.1 N over the static wheel load P0 = 69.6 kN, 1.4e-6 of it. How
    much such a stopping error moves an index X (Q/P, ΔP/P, the car-body maxima) is measured here,
    by a third run from the cold start with the tolerance 10× (1 N): the sensitivity
    S_X = |X(1 N) − X(0.1 N)| / 0.9 N (the change per newton of tolerance; a stopping error this
    small, 1e-5 of the wheel load, moves the response linearly, so its effect scales with the
    tolerance; at 0.01 N, measured by hand, the cold / warm gap shrinks tenfold: Q/P 8.1e-7). Both
    runs at 0.1 N are within 0.1 N of the exact stopping point, so they differ by at most
    2 · 0.1 N · S_X. Measured: Q/P 8.2e-6 apart against a bound 1.8e-5 (2.7e-4 relative), ΔP/P
    4.1e-7 against 1.7e-6, car body vertical 5.4e-8 against 7.2e-8 m/s², lateral 1.3e-5 against
    3.1e-5 m/s²; 4.31 → 2.98 true solves per step.
    """
    case = cs.load_case(TBT)
    _, cold, p0 = _run(case, speed_kmh=80.0, warm_start=False)
    _, warm, _ = _run(case, speed_kmh=80.0, warm_start=True)
    _, loose, _ = _run(case, speed_kmh=80.0, warm_start=False, force_tolerance=1.0)
    tol = 0.1  # N, the case's contact force tolerance (CoupledOptions.force_tolerance's default)
    print(f"tolerance / P0 = {tol / p0:.3g} (P0 = {p0:.6g} N)")
    for k in KEYS:
        sens = abs(loose[k] - cold[k]) / (1.0 - tol)
        bound = 2.0 * tol * sens
        diff = abs(warm[k] - cold[k])
        print(f"{k}: cold {cold[k]:.8g}, warm {warm[k]:.8g}, |Δ| {diff:.3g} (relative {diff / cold[k]:.3g}), "
              f"bound 2·tol·S {bound:.3g} (S = {sens:.3g} per N, amplification of tol/P0 "
              f"{sens * p0 / cold[k]:.3g} relative)")
        assert diff <= bound, k
    assert warm["wheel_rail_iterations_mean"] < cold["wheel_rail_iterations_mean"]


def _alternating(Q):
    """The half-sampling-rate part of each wheel's lateral force (N): |Q[n+1] − 2 Q[n] + Q[n−1]| / 4
    is the amplitude of a component (−1)ⁿ·A exactly, and O((ω·dt)²) of any slow content."""
    return np.abs(Q[2:] - 2.0 * Q[1:-1] + Q[:-2]) / 4.0


@pytest.mark.heavy
@pytest.mark.validation
def test_trapezoidal_contact_rates_ring_at_half_the_sampling_rate_at_40_kmh():
    """§6b, the lateral force at 40 km/h (TB/T variant, hertz-creep, ladder, 6 cars) with the
    contact channels' rates by the trapezoidal rule (``run.contact_rate`` "newmark",
    `CoupledOptions.contact_rate_backward` false) against the default backward difference.

    * dt = 1 ms, trapezoidal rates: the lateral force rings at half the sampling rate (the
      trapezoidal rule's neutral mode at ω·dt = π, undamped). Asserted: the spectrum of the wheel
      with the largest alternating part peaks within 10 % of 500 Hz; the alternating amplitude alone
      (over the static wheel load P0) exceeds the backward-difference run's whole Q/P, and Q/P is
      several (> 5) times the backward-difference run's (measured ±21.5 kN from ~8 s on, the last
      car's wheels; Q/P 0.495 against 0.0171).
    * dt = 0.5 ms, trapezoidal rates: they still ring at half the sampling rate, smaller (measured
      ±74 N, the last car); asserted: that wheel's spectrum above 100 Hz (beyond the excitation:
      the TB/T wavelengths ≥ 2 m are ≤ 5.6 Hz at 40 km/h, the fastener passing 17.8 Hz) peaks within
      10 % of 1000 Hz.
    * Backward-difference (the default) against trapezoidal rates at dt = 0.5 ms, Q/P: asserted to
      the 5 % that the project requires of a discretisation choice (the dt rows of §6b), measured
      0.017112 against 0.017249, 0.80 % apart. The first-order estimate does not bound it: the
      backward difference's error at 0.5 ms, estimated by its 1 ms − 0.5 ms difference
      (e(dt) ≈ c·dt), is 3.8e-5, and the gap is 1.4e-4 (3.6×). Measured by hand at 0.25 ms (not run
      here): backward 0.017129, trapezoidal 0.017266, the gap unchanged; at that dt the
      trapezoidal rates ring at 2000 Hz (≈ 10 N, at the wheel and time of the maximum too) and the
      two runs' lateral force on that wheel also differs slowly (0.5–2.5 Hz, up to 32 N at 2–4 s).
      A likely reason, not investigated further: the creep forces' stiff mode (c·dt/m ≈ 30 at
      1 ms, docs/model.md's contact rates) is unresolved at all three steps (c·dt/m ≈ 15 and 7.5 at
      0.5 and 0.25 ms), so neither rate is in its asymptotic order there.
    """
    case = cs.load_case(TBT)
    r_bd1, bd1, p0 = _run(case, speed_kmh=40.0, dt_s=1e-3)
    r_tr1, tr1, _ = _run(case, speed_kmh=40.0, dt_s=1e-3, contact_rate_backward=False)
    _, bd05, _ = _run(case, speed_kmh=40.0, dt_s=5e-4)
    r_tr05, tr05, _ = _run(case, speed_kmh=40.0, dt_s=5e-4, contact_rate_backward=False)

    def ringing(r, f_min_hz):
        """The wheel with the largest alternating part: its amplitude (N), the peak of its lateral
        force's spectrum above f_min_hz (Hz) and half the sampling rate (Hz)."""
        Q = np.asarray(r.wheel_Q)
        t = np.asarray(r.time)
        alt = _alternating(Q)
        w = int(np.argmax(alt.max(axis=0)))
        q = Q[:, w] - Q[:, w].mean()
        spec = np.abs(np.fft.rfft(q))
        f = np.fft.rfftfreq(q.size, t[1] - t[0])
        above = f > f_min_hz
        return w, float(alt[:, w].max()), float(f[above][np.argmax(spec[above])]), 0.5 / (t[1] - t[0])

    # 1 ms, trapezoidal rates: the ringing dominates the lateral force's spectrum
    w, amp, f_peak, f_half = ringing(r_tr1, 0.0)
    k = "derailment_factor_max"
    print(f"1 ms, trapezoidal rates: wheel {w} rings ±{amp:.0f} N, spectrum peak {f_peak:.1f} Hz "
          f"(half the sampling rate {f_half:g} Hz); Q/P {tr1[k]:.4g} against {bd1[k]:.4g} (backward)")
    assert abs(f_peak / f_half - 1.0) < 0.10
    assert amp / p0 > bd1[k]
    assert tr1[k] > 5.0 * bd1[k]
    # 0.5 ms, trapezoidal rates: still ringing at half the sampling rate
    w05, amp05, f_peak05, f_half05 = ringing(r_tr05, 100.0)
    print(f"0.5 ms, trapezoidal rates: wheel {w05} rings ±{amp05:.1f} N, spectrum peak above 100 Hz "
          f"{f_peak05:.1f} Hz (half the sampling rate {f_half05:g} Hz)")
    assert abs(f_peak05 / f_half05 - 1.0) < 0.10
    print(f"largest alternating part, 1 ms backward: {float(_alternating(np.asarray(r_bd1.wheel_Q)).max()):.1f} N")

    # backward (default) against trapezoidal at 0.5 ms
    disc = abs(bd1[k] - bd05[k])
    diff = abs(bd05[k] - tr05[k])
    print(f"Q/P backward 1 / 0.5 ms {bd1[k]:.6g} / {bd05[k]:.6g}, trapezoidal 0.5 ms {tr05[k]:.6g}: "
          f"|Δ| {diff:.3g} ({100 * diff / bd05[k]:.2f} %); first-order estimate of the backward "
          f"difference's error at 0.5 ms {disc:.3g}")
    assert diff <= 0.05 * bd05[k]


@pytest.mark.heavy
@pytest.mark.validation
def test_standards_summary_of_the_papers_case_with_one_car():
    """§8b, the paper's case (examples/paper_ladder.json: ladder, hertz-creep, 80 km/h, dt 0.5 ms),
    one car: the ``standards`` part of the summary. The numbers are the model's (printed); what is
    asserted follows from the evaluation module's definitions, each tested against closed forms in
    tests/python/test_evaluation.py:

    * one car: each per-car maximum is the run's (``max`` holds car 0 and the same value), and the
      GB/T 5599 Q/P and ΔP/P are the summary's maxima (the same functions over the same zone; 1e-5,
      the six digits the summary's standards keep);
    * the deck: the maximum over the spans' probes is the largest probe, within its limit 5 m/s²
      (EN 1990 A2, γ_df; ``limit_verified`` true: corroborated), and ``passed`` is value ≤ limit;
    * a_w ≤ max|W(f)| × the unweighted RMS of the same window (Parseval: the weighting's gain is at
      most max|W| = 1.0545 (Wk) / 1.0126 (Wd) on the analogue curve, the digital one within
      0.06 dB = 0.7 % of it);
    * Sperling's Wz positive, ``passed`` = Wz ≤ 3.0 (GB/T 5599's "qualified", ``limit_verified``
      false); the GB/T 5599 and EN 14363 limits are marked unverified, ISO 2631-1 has no limit
      (``passed`` and ``limit_verified`` None).
    """
    case = cs.load_case(PAPER)
    res = cs.run_case(case, n_cars=1)
    s = res.summary
    assert s["unconverged_steps"] == 0 and s["contact_losses"] == 0
    st = s["standards"]
    deck, cb, sf = st["deck"], st["carbody"], st["safety"]
    spans = sorted(k for k in deck if k.startswith("span"))
    print("deck ≤ %g Hz: %s m/s²" % (deck["f_cut_hz"], " / ".join(f"{deck[k]['value']:.4g}" for k in spans)))
    car = cb["cars"][0]
    print("Wz vertical / lateral %.4g / %.4g; a_w Wk / Wd %.4g / %.4g m/s²" % (
        car["sperling_wz_vertical"]["value"], car["sperling_wz_lateral"]["value"],
        car["iso2631_wk_rms_vertical"]["value"], car["iso2631_wd_rms_lateral"]["value"]))
    safe = sf["cars"][0]
    print("Q/P %.4g, ΔP/P %.4g, (Y/Q)2m %.4g" % tuple(safe[k]["value"] for k in (
        "gbt5599_derailment_quotient", "gbt5599_wheel_load_reduction", "en14363_yq_2m")))

    # one car: the per-car maxima are the run's
    assert len(cb["cars"]) == 1 and len(sf["cars"]) == 1
    for part in (cb, sf):
        for k, e in part["cars"][0].items():
            assert part["max"][k]["car"] == 0 and part["max"][k]["value"] == e["value"], k
    assert safe["gbt5599_derailment_quotient"]["value"] == pytest.approx(s["derailment_factor_max"], rel=1e-5)
    assert safe["gbt5599_wheel_load_reduction"]["value"] == pytest.approx(s["offload_factor_max"], rel=1e-5)
    assert s["derailment_factor_max_per_car"][0] == pytest.approx(s["derailment_factor_max"], rel=1e-12)
    assert s["offload_factor_max_per_car"][0] == pytest.approx(s["offload_factor_max"], rel=1e-12)

    # the deck
    assert len(spans) == 3
    assert deck["max"]["value"] == max(deck[k]["value"] for k in spans)
    assert deck["max"]["probe"] == max(spans, key=lambda k: deck[k]["value"])
    for k in spans:
        e = deck[k]
        assert e["limit"] == ev.EN1990_LIMITS_MS2["direct_fastened"] and e["limit_verified"] is True, k
        assert e["passed"] is (e["value"] <= e["limit"]), k
        assert 0.0 < e["value"], k

    # a_w against the unweighted RMS of the car's window
    t = np.asarray(res["time"])
    fs = 1.0 / (t[1] - t[0])
    f = np.logspace(-2, math.log10(fs / 2), 20000)
    for direction, wname, key in (("vertical", "Wk", "iso2631_wk_rms_vertical"),
                                  ("lateral", "Wd", "iso2631_wd_rms_lateral")):
        e = car[key]
        win = (t >= e["where"]["t_start_s"] - 0.5 / fs) & (t <= e["where"]["t_end_s"] + 0.5 / fs)
        a = np.asarray(res[f"carbody_acc_{direction}"])[win, 0]
        rms = float(np.sqrt(np.mean(a ** 2)))
        gain = float(np.abs(lv.iso2631_response(f, wname)).max())
        print(f"{wname}: a_w {e['value']:.4g} ≤ {gain:.4f} × RMS {rms:.4g} m/s² (ratio {e['value'] / rms:.3f})")
        assert 0.0 < e["value"] <= gain * 10 ** (0.06 / 20) * rms, key
        assert e["limit"] is None and e["passed"] is None and e["limit_verified"] is None, key

    # Sperling's Wz and the limits' flags as the module sets them
    for direction in ("vertical", "lateral"):
        e = car[f"sperling_wz_{direction}"]
        assert e["value"] > 0.0
        assert e["limit"] == ev.GBT5599_SPERLING_GRADES[-1][0] and e["limit_verified"] is False
        assert e["passed"] is (e["value"] <= e["limit"])
    for k, lim in (("gbt5599_derailment_quotient", ev.GBT5599_DERAILMENT_LIMIT),
                   ("gbt5599_wheel_load_reduction", ev.GBT5599_OFFLOAD_LIMIT),
                   ("en14363_yq_2m", ev.EN14363_YQ_LIMIT)):
        e = safe[k]
        assert e["value"] is not None and e["value"] >= 0.0, k
        assert e["limit"] == pytest.approx(lim, rel=1e-6) and e["limit_verified"] is False, k
        assert e["passed"] is (e["value"] <= e["limit"]), k
