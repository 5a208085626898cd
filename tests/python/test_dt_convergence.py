"""Time-step convergence of the safety and comfort indices with hertz-creep on rough track.

The case study's default excitation (examples/paper_ladder.json: TB/T 3352 geometry plus CNOSSOS-EU
rail roughness to 0.05 m wavelength, hertz-creep contact) at 80 km/h, one car so that the three
runs fit the test command's time. Reference: the run itself at half the step (a self-convergence
check: the indices of a converged discretisation change by less than the goal of 5 % when dt
halves).

What was measured (one car, ladder, the static start in equilibrium under the law): Q/P 0.031626 /
0.031637 / 0.031643 and the car-body accelerations (vertical 0.047401 / 0.047404 / 0.047405, lateral
0.027279 / 0.027240 / 0.027218 m/s²) change by < 0.3 % from 1 ms to 0.25 ms; ΔP/P 0.1260 / 0.09478 /
0.09400 does not converge at 1 ms:
the roughness reaches 0.05 m, i.e. 444 Hz at 80 km/h, and the wheel-load peaks it excites need
steps well below its period (1 ms is 2.25 steps per period); the case's 0.5 ms is within 0.84 % of
0.25 ms. (The 6-car runs, ladder and slab, behave alike: ΔP/P 0.139 / 0.091 / 0.089 and 0.183 /
0.155 / 0.157, 0.5 ms within 2.6 %.)
So the check is: 0.5 ms against 0.25 ms within 5 % for every index, and 1 ms against 0.25 ms within
5 % for the car-body accelerations and Q/P, whose content lies far below 100 Hz.
"""
import numpy as np
import pytest

from tblad import case_study as cs

METRO = "examples/paper_ladder.json"
KEYS_ALL = ["offload_factor_max", "derailment_factor_max", "carbody_acc_vertical_max_ms2",
            "carbody_acc_lateral_max_ms2"]
KEYS_LOW = ["derailment_factor_max", "carbody_acc_vertical_max_ms2", "carbody_acc_lateral_max_ms2"]


@pytest.fixture(scope="module")
def runs():
    case = cs.load_case(METRO)
    out = {}
    for dt in (1e-3, 5e-4, 2.5e-4):
        s = cs.run_case(case, speed_kmh=80.0, track_type="ladder", n_cars=1, dt_s=dt).summary
        assert s["unconverged_steps"] == 0, (dt, s["unconverged_steps"])
        out[dt] = s
    return out


@pytest.mark.slow
@pytest.mark.validation
def test_rough_track_indices_converge_in_dt(runs):
    ref = runs[2.5e-4]
    for k in KEYS_ALL:
        rel = abs(runs[5e-4][k] / ref[k] - 1)
        print(f"{k}: 1 ms {runs[1e-3][k]:.5g}, 0.5 ms {runs[5e-4][k]:.5g}, 0.25 ms {ref[k]:.5g} "
              f"(0.5 ms off by {100 * rel:.2f} %)")
        assert rel <= 0.05, (k, runs[5e-4][k], ref[k])
    for k in KEYS_LOW:
        assert abs(runs[1e-3][k] / ref[k] - 1) <= 0.05, (k, runs[1e-3][k], ref[k])
    # no contact lost on the bridge at any step: the Hertz springs carry the roughness
    assert all(s["contact_losses"] == 0 for s in runs.values())


TBT = "examples/paper_ladder_tbt3352.json"
KEYS_TBT = ["derailment_factor_max", "offload_factor_max", "carbody_acc_vertical_max_ms2",
            "carbody_acc_lateral_max_ms2", "span1_mid_deflection_max_mm"]


@pytest.mark.slow
@pytest.mark.validation
def test_hertz_creep_on_the_tbt_variant_converges_in_dt():
    """The earlier variant (TB/T 3352 geometry only, no roughness) with hertz-creep, 6 cars, 80 km/h,
    ladder, dt 1 / 0.5 / 0.25 ms: every index within the goal of 5 % of the finest (the geometry's
    shortest wavelength, 2 m, is 11 Hz at 80 km/h: every dt resolves it), 0 unconverged steps.
    Measured (the static start in equilibrium under the law): Q/P 0.030391 / 0.030339 / 0.030323,
    ΔP/P 0.031333 / 0.031335 / 0.031348, car body 0.045958 / 0.045965 / 0.045967 and
    0.030456 / 0.030468 / 0.030479 m/s², deflection 1.70965 mm: all within 0.3 %."""
    case = cs.load_case(TBT)
    runs = {dt: cs.run_case(case, speed_kmh=80.0, track_type="ladder", contact="hertz-creep", dt_s=dt).summary
            for dt in (1e-3, 5e-4, 2.5e-4)}
    ref = runs[2.5e-4]
    for k in KEYS_TBT:
        print(f"{k}: " + " / ".join(f"{runs[dt][k]:.6g}" for dt in (1e-3, 5e-4, 2.5e-4)))
        for dt in (1e-3, 5e-4):
            assert abs(runs[dt][k] / ref[k] - 1) <= 0.05, (k, dt, runs[dt][k], ref[k])
    assert all(s["unconverged_steps"] == 0 for s in runs.values())


@pytest.mark.slow
@pytest.mark.validation
@pytest.mark.parametrize("track", ["ladder", "slab"])
def test_hertz_creep_on_the_tbt_variant_converges_at_40_and_80_kmh(track):
    """The runs where the earlier code's hertz-creep stopped ('coupled step did not converge' at
    40 km/h on both tracks): 6 cars, dt 1 ms, every step converges and no contact is lost.
    The static start is the equilibrium under the force law (Newton on the static equations with
    the law's forces): at 40 km/h Q/P's maximum is no longer at t = 0, where the start used to
    take the law's forces at the constrained solution's kinematics (0.0178 there then). Asserted:
    the maximum's time is > 0 and Q/P at t = 0 is below a tenth of the maximum (the start's lateral
    forces are the equilibrium's, which on this straight track carry only the suspensions' reaction
    to the rails' alignment under the wheelsets: measured 1.1e-5).
    Measured Q/P: 0.01707 at t = 4.90 s / 0.03039 (ladder, 40 / 80 km/h), 0.01846 at 4.88 s /
    0.02766 (slab)."""
    case = cs.load_case(TBT)
    for v in (40.0, 80.0):
        r = cs.run_case(case, speed_kmh=v, track_type=track, contact="hertz-creep")
        s = r.summary
        qp = np.where(r["safety_zone"] & np.isfinite(r["derailment_factor"]), r["derailment_factor"], -np.inf)
        k = int(np.argmax(qp.max(axis=1)))
        t_max, qp0 = float(r["time"][k]), float(qp[0].max())
        print(track, v, s["unconverged_steps"], s["contact_losses"], s["derailment_factor_max"], t_max, qp0)
        assert s["unconverged_steps"] == 0 and s["contact_losses"] == 0, (track, v)
        assert qp.max() == s["derailment_factor_max"]
        if v == 40.0:
            assert t_max > 0.0 and np.isfinite(qp0) and qp0 < 0.1 * s["derailment_factor_max"], (track, t_max, qp0)
