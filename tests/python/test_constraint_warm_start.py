"""The warm start of a constraint's contact iteration (§6, the contact convergence rows): the
`corresponding` constraint started each step from the previous step's forces
(`CoupledOptions.warm_start`, the default) instead of zero forces and the free response reaches the
same converged solution with fewer true track–bridge solves per step.

Marked ``heavy`` (four 6-car runs of the TB/T variant at 80 km/h, ladder and slab, cold and warm;
about 10 s): the test command runs it like every other test.

What "the same converged solution" can mean. Each step stops once every channel's gap is below the
tolerance, tol = 1e-11 m; the two starts stop at different points within it, so their gaps differ
by up to 2·tol. A gap difference moves a wheel's force by about the channel's effective (Newmark)
stiffness times it, and that stiffness is at most the wheel's own (the rail's flexibility adds in
series): by Cauchy–Schwarz, gᵀK̂v⁻¹g ≥ (gᵀg)²/(gᵀK̂v·g) for the wheel's direction g = e_z ± b0·e_φ,
with K̂v's wheelset entries a0·m_w + a1·c1 + k1 = 6.97e9 N/m and a0·I_roll + (a1·c1 + k1)·d1² =
3.64e9 N·m (a0 = 1/(β·dt²) = 3.92e6 s⁻², a1 = γ/(β·dt) = 2000 s⁻¹ at dt = 1 ms, γ = 0.51,
β = 0.255; examples/vehicle_metro_b.json: m_w = 1770 kg, I_roll = 920 kg·m², k1 = 2.976e6 N/m,
c1 = 1.5e4 N·s/m, d1 = 0.98 m, b0 = 0.7465 m), k ≤ 8.99e9 / 1.557² = 3.7e9 N/m: 2·tol is at most
0.074 N, 1.1e-6 of the static wheel load P0 = 69.6 kN. That is an estimate per channel and per
step, not a bound over the run (the channels couple and a step's error enters the later steps
through the stable integration), so the assertions keep a margin of about ten:
  * the force indices (Q/P, ΔP/P): 1e-5 absolute (1.1e-6 of P0 in the forces, ×10);
  * the responses' maxima (deck, sleepers, car bodies): 1e-4 relative (0.074 N against the wheel
    load's dynamic part, ΔP ≈ 0.03·P0 = 2.1 kN, 3.5e-5, ×3).
Measured: at most 6.3e-9 absolute in the force indices and 1.5e-7 relative in the responses; the
solves per step 2.863 → 2.063 (ladder) and 2.875 → 2.825 (slab: its first correction's far-field
error sits just above the tolerance).
"""
import time

import pytest

from tblad import _core
from tblad import case_study as cs

TBT = "examples/paper_ladder_tbt3352.json"
FORCE_ABS = 1e-5  # the force indices, absolute (docstring: 2·tol·k / P0 = 1.1e-6, ×10)
RESPONSE_REL = 1e-4  # the responses' maxima, relative (docstring: 0.074 N / 2.1 kN, ×3)
FORCE_KEYS = ("derailment_factor_max", "offload_factor_max", "offload_factor_max_whole_run")
KEYS = FORCE_KEYS + ("deck_acc_vertical_max_ms2", "deck_acc_lateral_max_ms2", "span2_mid_deflection_max_mm",
        "sleeper_acc_vertical_max_ms2", "sleeper_acc_lateral_max_ms2",
        "carbody_acc_vertical_max_ms2", "carbody_acc_lateral_max_ms2",
        "carbody_acc_vertical_max_whole_run_ms2")


def _run(case, track, warm):
    cm = cs.build_case(case, speed_kmh=80.0, contact="corresponding", track_type=track)
    cm.options.warm_start = warm
    t0 = time.perf_counter()
    r = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, cm.options)
    s = cs._postprocess(cm, r, time.perf_counter() - t0).summary
    assert s["unconverged_steps"] == 0 and s["contact_losses"] == 0
    assert s["wheel_rail_residual_max"] <= cm.options.gap_tolerance
    return s


@pytest.mark.heavy
@pytest.mark.validation
@pytest.mark.parametrize("track", ["ladder", "slab"])
def test_constraint_warm_start_reaches_the_cold_starts_solution_with_fewer_solves(track):
    case = cs.load_case(TBT)
    cold = _run(case, track, False)
    warm = _run(case, track, True)
    print(f"{track}: true solves per step cold {cold['wheel_rail_iterations_mean']:.4f}, "
          f"warm {warm['wheel_rail_iterations_mean']:.4f}")
    bad = []
    for k in KEYS:
        assert k in cold, k
        if cold[k] is None:  # the slab track has no sleepers
            assert warm.get(k) is None, k
            continue
        diff = abs(warm[k] - cold[k])
        rel = diff / abs(cold[k])
        print(f"  {k}: cold {cold[k]:.10g}, warm {warm[k]:.10g}, |Δ| {diff:.2g}, relative {rel:.2g}")
        ok = diff <= FORCE_ABS if k in FORCE_KEYS else rel <= RESPONSE_REL
        if not ok:
            bad.append(f"{k}: {warm[k]!r} against {cold[k]!r} (|Δ| {diff:.3g}, {rel:.3g} relative)")
    assert not bad, "\n".join(bad)
    assert warm["wheel_rail_iterations_mean"] < cold["wheel_rail_iterations_mean"]
    if track == "ladder":  # one correction nearly always meets the tolerance (measured 2.063)
        assert warm["wheel_rail_iterations_mean"] < 2.2
