"""Planted errors: the reference checks of test_references.py fail when the module is wrong.

Each test here puts a known mistake into the compiled core's entry point for the duration of the
test (pytest's ``monkeypatch``, undone afterwards), runs the same comparison as the reference test
against the same independent closed form, and asserts that the comparison now fails by many orders
of magnitude more than its tolerance, and by how much. The sizes are properties of the closed forms
alone (no model run), so they are held to the digits the validation document prints. < 1 s.
"""
import numpy as np
import pytest

import test_references as ref
from tblad import _core
from tblad import moving_load as ml


def _fryba_three_forces():
    """The module's fryba_midspan on test_references' three-force case, and the independent
    superposition, over the same times as that test."""
    p = ref.FRYBA
    t = np.linspace(0.0, (p["L"] + max(p["offsets"]) - p["x_start"]) / p["v"] + 0.6, 677)
    w_ref, _ = ref.fryba_superposition(t=t, **p)
    w, _ = ml.fryba_midspan(span_m=p["L"], EI_nm2=p["EI"], mass_kg_per_m=p["m"],
                            axle_offsets_m=p["offsets"], axle_loads_n=p["loads"], speed_m_s=p["v"],
                            times_s=t, x_m=p["x"], x_start_m=p["x_start"], rayleigh_alpha=p["alpha"],
                            rayleigh_beta=p["beta"], modes=p["modes"])
    return np.abs(w - w_ref).max() / np.abs(w_ref).max()


@pytest.mark.validation
def test_a_flipped_axle_offset_sign_fails_the_fryba_superposition_check(monkeypatch):
    """Planted: the core's Frýba series takes each axle's offset with the wrong sign (entry time
    (−offset − x_start)/v instead of (offset − x_start)/v). Unplanted, the module equals the
    superposition to the reference test's 1e-10 of the peak; planted, it is 106 % of the peak off
    (the wrong forces' response against the right one's, both closed forms): 1e10 times the
    tolerance. Held to the printed 106 % ± 0.5 %: a deterministic difference of two closed forms."""
    assert _fryba_three_forces() <= 1e-10
    original = _core.fryba_moving_forces

    def planted(L, EI, m, alpha, beta, modes, loads, offsets, v, x_start, x, t):
        # the core refuses negative offsets, so each force is run alone at offset 0 from
        # x_start + offset: its entry time is then (−offset − x_start)/v (the series is linear)
        parts = [original(L, EI, m, alpha, beta, modes, [P], [0.0], v, x_start + off, x, t)
                 for P, off in zip(loads, offsets)]
        return (np.sum([d for d, _ in parts], axis=0), np.sum([a for _, a in parts], axis=0))

    monkeypatch.setattr(_core, "fryba_moving_forces", planted)
    err = _fryba_three_forces()
    print(f"\nflipped offset sign: {err:.4f} of the peak")
    assert err > 1e9 * 1e-10  # the reference test's tolerance is missed by nine orders and more
    assert err == pytest.approx(1.06, abs=0.005)


@pytest.mark.validation
def test_swapped_damping_ratios_fail_the_rayleigh_closed_form_check(monkeypatch):
    """Planted: the core's Rayleigh coefficients take ξ1 and ξ2 in the other order. On the reference
    test's first pair (2 and 8 Hz, ξ 0.01 / 0.03) the closed form of Chopra §11.4,
    α = 2ω1ω2(ξ1ω2 − ξ2ω1)/(ω2² − ω1²), β = 2(ξ2ω2 − ξ1ω1)/(ω2² − ω1²), gives with ω2 = 4ω1
    α_swapped/α = (4ξ2 − ξ1)/(4ξ1 − ξ2) = 0.11/0.01 = 11 and β_swapped/β = 1/11 (β 91 % lower),
    exactly; the module must show the same factors to round-off (1e-12, as the reference test),
    and the reference test's 1e-12 comparison fails by 10 orders."""
    f1, f2, xi1, xi2 = ref.RAYLEIGH_CASES[0]
    a_ref, b_ref = ref.rayleigh_closed_form(f1, f2, xi1, xi2)
    assert ml.rayleigh(f1, f2, xi1, xi2) == pytest.approx((a_ref, b_ref), rel=1e-12)
    original = _core.rayleigh_from_frequencies

    def planted(f1_hz, f2_hz, x1, x2):
        return original(f1_hz, f2_hz, x2, x1)

    monkeypatch.setattr(_core, "rayleigh_from_frequencies", planted)
    alpha, beta = ml.rayleigh(f1, f2, xi1, xi2)
    print(f"\nswapped ratios: alpha x {alpha / a_ref:.6f}, beta {beta / b_ref - 1:+.4%}")
    assert alpha / a_ref == pytest.approx(11.0, rel=1e-12)
    assert beta / b_ref == pytest.approx(1.0 / 11.0, rel=1e-12)
    assert abs(alpha - a_ref) > 1e10 * 1e-12 * a_ref
    # the ratios the swapped pair gives back at f1 and f2 are the other mode's
    assert ref.ratio(alpha, beta, f1) == pytest.approx(xi2, rel=1e-12)
    assert ref.ratio(alpha, beta, f2) == pytest.approx(xi1, rel=1e-12)
