"""The spin creepage of the hertz-creep law in the case study (``run.hertz.spin``).

One car of the case study (examples/paper_ladder.json: 80 km/h, ladder track, metro excitation,
hertz-creep), spin off and on, with the case's conical tread and with the S1002/UIC60 1:40 profile
geometry. The law itself (Kalker's linear force and moment by hand, the saturated limit, the conical
limit of a table, the derivatives) is checked in tests/cpp/test_contact.cpp and
tests/python/test_contact_geometry_law.py; here its effect on the run:

* a closed form at t = 0 on the cone: the start is the equilibrium under the law, where the cone's
  static spin creepage φ_i = −s_i·sin δ/r0 (δ = atan λ) gives each wheel the lateral force
  ε·f23·sin δ/r0, opposite on the two wheels. With f23 = G_s·(ab)^{3/2}·C23 ∝ P (a·b ∝ P^{2/3}) its
  Q/P, q·ε(q/μ) with q = f23·sin δ/(r0·P) and the Shen–Hedrick–Elkins ε(u) = 1 − u/3 + u²/27, is the
  same on every wheel whatever its load. The small-angle gravitational form of the cone leaves out
  the normals' static lateral parts (docs/vehicle.md), so on the cone this is all of a wheel's
  static Q/P;
* the vertical indices do not feel the spin (it acts laterally and in yaw only): ΔP/P within 1 %;
* on the profile geometry, whose gravitational term keeps each wheel's static normal component
  −s·P·tan δ, the spin's static force points the other way (outward on each wheel, the normal's
  inward): Q/P is lower with the spin on.
"""
import copy
import math
from pathlib import Path

import numpy as np
import pytest

from tblad import _core
from tblad import case_study as cs

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "examples/paper_ladder.json"
KEYS = ("derailment_factor_max", "offload_factor_max", "carbody_acc_lateral_max_ms2")


def _run(spin, geometry=False):
    case = copy.deepcopy(cs.load_case(CASE))
    case["run"].setdefault("hertz", {})["spin"] = spin
    if geometry:
        case["run"]["contact_geometry"] = {"wheel": "s1002", "rail": "uic60", "rail_inclination": 0.025}
    return cs.run_case(case, speed_kmh=80.0, track_type="ladder", n_cars=1)


@pytest.fixture(scope="module")
def runs():
    return {(spin, geo): _run(spin, geo) for geo in (False, True) for spin in (False, True)}


@pytest.mark.slow
@pytest.mark.validation
def test_spin_on_the_cone_gives_each_wheel_the_closed_form_static_q_over_p(runs):
    # q = f23·sin δ/(r0·P) at the case's parameters (the law's defaults: E, ν, wheel and rail head
    # radii, λ, μ), f23 from the core's Kalker coefficients at any load (f23/P does not depend on P).
    p = _core.HertzCreepParams()
    P = 7.0e4
    f23 = _core.kalker_creep_coefficients(p, P).f23
    q = f23 * math.sin(math.atan(p.conicity)) / (0.42 * P)
    u = q / p.friction
    expected = q * (1 - u / 3 + u * u / 27)
    for spin in (False, True):
        r = runs[(spin, False)]
        zone0 = r["safety_zone"][0]
        qp0 = r["derailment_factor"][0][zone0]
        assert qp0.size > 0
        print(f"spin {spin}: Q/P at t = 0 on {qp0.size} wheels {qp0.min():.6f} .. {qp0.max():.6f}; "
              f"closed form {expected:.6f} (spin on)")
        if spin:
            # 1 %: the equilibrium's other lateral forces (the creep and gravitational forces that
            # hold the wheelsets against the suspensions over the rails' alignment) are, as Q/P,
            # 1.1e-5 with the spin off and a few 1e-5 with it on: ≤ 0.2 % of the spin's
            np.testing.assert_allclose(qp0, expected, rtol=0.01)
        else:
            assert qp0.max() < 0.01 * expected


@pytest.mark.slow
@pytest.mark.validation
def test_spin_moves_the_lateral_indices_not_the_vertical(runs):
    for geo in (False, True):
        off, on = runs[(False, geo)].summary, runs[(True, geo)].summary
        print(("S1002/UIC60" if geo else "cone"), {k: (round(off[k], 5), round(on[k], 5)) for k in KEYS})
        for s in (off, on):
            assert s["unconverged_steps"] == 0 and s["contact_losses"] == 0
        # the vertical channels: the spin acts laterally and in yaw only
        assert on["offload_factor_max"] == pytest.approx(off["offload_factor_max"], rel=0.01)
    cone_off, cone_on = runs[(False, False)].summary, runs[(True, False)].summary
    prof_off, prof_on = runs[(False, True)].summary, runs[(True, True)].summary
    # the cone: each wheel's Q/P gains the static spin part (previous test) on top of its dynamic one
    assert cone_on["derailment_factor_max"] > cone_off["derailment_factor_max"]
    # the profile: the spin's static force opposes each wheel's normal lateral component
    assert prof_on["derailment_factor_max"] < prof_off["derailment_factor_max"]
