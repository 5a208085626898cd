"""The rigid `corresponding` contact under Newmark: why it runs with γ = 0.51, and that it converges.

With the wheels held on the rails by a kinematic constraint the coupled equations are an index-3
DAE. The trapezoidal rule (γ = ½, β = ¼) leaves the constrained wheel–rail system's highest modes
undamped; the moving constraint (the contact point passes 22 mm of rail per 1 ms step) pumps them,
and the wheelsets' projected accelerations (the rails' material accelerations at the contact) feed
them back. On the TB/T-geometry variant (examples/paper_ladder_tbt3352.json: half-bay rail elements,
80 km/h, 6 cars, dt = 1 ms) the rail then rings at ~496 Hz, half the sampling rate, growing over the
passage: the sleeper's maximum vertical acceleration is 18.9 m/s² against 0.59 m/s² at dt = 0.25 ms,
ΔP/P 0.128 against 0.030; a 24-car train diverges (wheel loads of 1e12 N after 22 s).

Newmark's dissipative member γ = 0.51, β = (γ + ½)²/4 damps that ringing: its numerical damping
ratio is ≈ (γ − ½)·ω·dt/2, 1.5e-4 at the bridge's first mode (4.6 Hz) at dt = 1 ms and large only
near the sampling rate. What the tests check:

- the ringing of γ = ½ (so that the reason for the default stays visible): the sleeper's maximum at
  dt = 1 ms more than 10× the converged value, and the rail acceleration's spectrum peaking within
  10 % of half the sampling rate;
- self-convergence in dt with the default γ = 0.51 (dt 1 / 0.5 ms against 0.25 ms): the
  deflection, deck acceleration, car-body accelerations, ΔP/P and Q/P within 5 % (the dt goal of the
  safety indices); the sleeper's maximum within 15 % at 1 ms: it carries frequencies to ~200 Hz,
  where Newmark's period error (ω·dt)²/12 is 13 % at dt = 1 ms (0.8 % at 0.25 ms), and within 5 % at
  0.5 ms (3.3 %);
- the 0.25 ms run with γ = 0.51 against γ = ½ at the same step, where the trapezoidal rule's ringing
  is small: within 2 % for the same indices (the first-order term (γ − ½)·dt is 2.5e-6 s there).
"""
import numpy as np
import pytest

from tblad import case_study as cs

TBT = "examples/paper_ladder_tbt3352.json"
KEYS = ["span1_mid_deflection_max_mm", "deck_acc_vertical_max_ms2", "carbody_acc_vertical_max_ms2",
        "carbody_acc_lateral_max_ms2", "offload_factor_max", "derailment_factor_max"]
SLEEPER = "sleeper_acc_vertical_max_ms2"


def _run(dt, gamma=None):
    case = cs.load_case(TBT)
    if gamma is not None:
        case["run"]["newmark_gamma"] = gamma
    return cs.run_case(case, speed_kmh=80.0, track_type="ladder", dt_s=dt)


@pytest.fixture(scope="module")
def runs():
    return {dt: _run(dt) for dt in (1e-3, 5e-4, 2.5e-4)}


@pytest.mark.heavy
@pytest.mark.validation
def test_the_default_gamma_of_the_constraint_is_dissipative(runs):
    s = runs[1e-3].summary
    cm = cs.build_case(cs.load_case(TBT), speed_kmh=80.0, track_type="ladder")
    assert cm.options.gamma == pytest.approx(0.51)
    assert cm.options.beta == pytest.approx((0.51 + 0.5) ** 2 / 4)
    assert s["unconverged_steps"] == 0
    # a force law keeps the trapezoidal rule (its backward-difference contact rates damp the ringing)
    hc = cs.build_case(cs.load_case(TBT), speed_kmh=80.0, track_type="ladder", contact="hertz-creep")
    assert hc.options.gamma == 0.5 and hc.options.beta == 0.25


@pytest.mark.heavy
@pytest.mark.validation
def test_trapezoidal_rule_rings_at_half_the_sampling_rate_on_the_constraint(runs):
    r = _run(1e-3, gamma=0.5)
    ref = runs[2.5e-4].summary[SLEEPER]
    print(f"sleeper max, gamma 0.5 at 1 ms: {r.summary[SLEEPER]:.4g} m/s2 against {ref:.4g} converged")
    assert r.summary[SLEEPER] > 10 * ref
    a = np.asarray(r.channels["rail_vertical_left_span1_acc"][0])
    a = a - a.mean()
    f = np.fft.rfftfreq(a.size, 1e-3)
    peak = f[np.argmax(np.abs(np.fft.rfft(a * np.hanning(a.size))))]
    print(f"rail acceleration spectrum peaks at {peak:.1f} Hz (half the sampling rate: 500 Hz)")
    assert 450.0 <= peak <= 500.0


@pytest.mark.heavy
@pytest.mark.validation
def test_corresponding_converges_in_dt_with_its_default_gamma(runs):
    ref = runs[2.5e-4].summary
    for dt in (1e-3, 5e-4):
        s = runs[dt].summary
        assert s["unconverged_steps"] == 0
        for k in KEYS:
            rel = abs(s[k] / ref[k] - 1)
            print(f"dt {dt * 1e3:g} ms {k}: {s[k]:.6g} against {ref[k]:.6g} ({100 * rel:.2f} %)")
            assert rel <= 0.05, (dt, k, s[k], ref[k])
        rel = abs(s[SLEEPER] / ref[SLEEPER] - 1)
        print(f"dt {dt * 1e3:g} ms {SLEEPER}: {s[SLEEPER]:.4g} against {ref[SLEEPER]:.4g} ({100 * rel:.1f} %)")
        assert rel <= (0.15 if dt == 1e-3 else 0.05), (dt, s[SLEEPER], ref[SLEEPER])


@pytest.mark.heavy
@pytest.mark.validation
def test_the_dissipation_moves_a_resolved_run_little(runs):
    half = _run(2.5e-4, gamma=0.5).summary
    s = runs[2.5e-4].summary
    for k in KEYS:
        rel = abs(s[k] / half[k] - 1)
        print(f"0.25 ms {k}: gamma 0.51 {s[k]:.6g}, gamma 0.5 {half[k]:.6g} ({100 * rel:.2f} %)")
        assert rel <= 0.02, (k, s[k], half[k])
