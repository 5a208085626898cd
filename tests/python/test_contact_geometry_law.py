"""The profile-based contact geometry inside the core's hertz-creep law.

The table that :mod:`tblad.contact_geometry` computes for S1002 on UIC60 1:40 goes into the core
(``tblad._core.ContactGeometryTable``) and is checked against independent references:

* the round trip: at the nodes the core returns the table's values exactly; between them its
  monotone piecewise-cubic Hermite interpolant (Fritsch–Carlson) and its derivative agree with
  SciPy's ``PchipInterpolator``, an independent implementation of the same interpolant;
* the law's derivatives with the table against central differences of the law itself;
* the conical limit: the conical tread as a table gives the conical option's forces and the same
  coupled run;
* Klingel: a free wheelset on S1002/UIC60 1:40 oscillates kinematically with the wavelength
  2π·sqrt(r0·b0/λe) of the EN 15302 equivalent conicity λe at its own amplitude;
* the case study runs with the profile geometry (slow).
"""
import copy
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

from tblad import _core
from tblad import case_study as cs
from tblad import contact_geometry as cg

ROOT = Path(__file__).resolve().parents[2]
G = 9.81
P_STATIC = (40990.0 / 8 + 4360.0 / 4 + 1770.0 / 2) * G  # B car, N per wheel (as tests/cpp)


@pytest.fixture(scope="module")
def s1002():
    tab = cg.table_from_definition({"wheel": "s1002", "rail": "uic60", "rail_inclination": 0.025},
                                   r0=0.42)
    return tab, cg.core_table(tab)


def test_table_round_trip_equals_the_table_and_scipys_pchip(s1002):
    # Nodes: the Hermite interpolant passes through them (exact, 0). Between the nodes: SciPy's
    # PchipInterpolator uses the same Fritsch–Carlson slopes and end conditions, so the two agree
    # to rounding: 1e-12 of each function's range (the cubic's evaluation error is ~1e-16 of it;
    # the slopes' harmonic means ~1e-15).
    tab, ct = s1002
    pairs = {"r_left": tab.r_L, "r_right": tab.r_R, "delta_left": tab.delta_L,
             "delta_right": tab.delta_R, "roll": tab.phi, "yc_left": tab.yc_L, "yc_right": tab.yc_R}
    for i, y in enumerate(tab.y):
        e = ct.evaluate(float(y))
        for k, v in pairs.items():
            assert e[k] == v[i], (k, y)
    ym = 0.5 * (tab.y[1:] + tab.y[:-1])
    ym = np.concatenate([ym, tab.y[:-1] + 0.3 * np.diff(tab.y)])
    for k, v in pairs.items():
        ref = PchipInterpolator(tab.y, v)
        got = np.array([ct.evaluate(float(y))[k] for y in ym])
        dgot = np.array([ct.evaluate(float(y))["d_" + k] for y in ym])
        span = np.ptp(v)
        assert np.max(np.abs(got - ref(ym))) <= 1e-12 * span, k
        dspan = np.max(np.abs(ref.derivative()(tab.y)))
        assert np.max(np.abs(dgot - ref.derivative()(ym))) <= 1e-10 * dspan, k
    # the derived coefficients: at a node they are Hertz's ellipse of the table's curvatures
    i = int(np.argmin(np.abs(tab.y)))
    A = math.cos(tab.delta_L[i]) / (2 * tab.r_L[i])
    B = 0.5 * (tab.kw_L[i] + tab.kr_L[i])
    e = ct.evaluate(float(tab.y[i]))
    # G = δ/P^(2/3) of the ellipse: for the circle of equal curvatures (A = B) it is
    # (9/(16 E*² R))^(1/3) with R = 1/(2A) (Johnson 1985 eq. 4.23); here A ≠ B, so compare with the
    # core's own ellipse at P = 1 N for radii 1/(2A), 1/(2B)
    ell = _core.hertz_contact_ellipse(1.0, 1 / (2 * A), 1 / (2 * B), 2.06e11, 0.3)
    assert e["G_left"] == pytest.approx(ell.approach, rel=1e-12)
    assert e["ab_left"] == pytest.approx(ell.a * ell.b, rel=1e-12)


def _state(dy, dy_dot=0.01, yaw=1e-3, yaw_dot=0.01, V=20.0):
    st = _core.WheelsetContactState()
    st.speed = V
    st.dz = [-1.0e-4, -0.9e-4]
    st.dy, st.dy_dot, st.yaw, st.yaw_dot = dy, dy_dot, yaw, yaw_dot
    return st


@pytest.mark.parametrize("spin", [False, True])
@pytest.mark.parametrize("dy", [0.0011, 0.0021, -0.0034, 0.0049, 0.0058])
def test_law_derivatives_with_the_table_against_central_differences(s1002, dy, spin):
    # Central differences of the law's own forces, with the spin creepage off and on (on: its
    # lateral force −f23·φ and spin moment f23·ξy − f33·φ, φ through the table's δ(dy), roll(dy)
    # and the yaw rate, f23, f33 through P and the table's ellipse). In dy the truncation error h^2 f'''/6 at
    # h = 1e-9 m is ~(h/D)^2 ~ 1e-8 relative even where the functions change over D ~ 10 um (next
    # to the contact jumps), rounding ~1e-16 |F|/h ~ 1e-7 of the derivative: tolerance 1e-5 of each
    # derivative's own scale; the rates and the yaw enter through the smooth saturation only.
    # (dy chosen off the nodes, where the PCHIP cubic is smooth; it is only C1 at the nodes.)
    _, ct = s1002
    p = _core.HertzCreepParams()
    p.geometry = ct
    p.spin = spin
    w = _core.WheelsetRef()
    st = _state(dy)
    f = _core.hertz_creep_forces(p, w, st)
    assert (f.creep_spin[0] != 0.0) == spin
    an = {"dy": (f.dFy_ddy, f.dMz_ddy, f.dP_ddy[0], f.dP_ddy[1]),
          "dy_dot": (f.dFy_ddy_dot, f.dMz_ddy_dot, 0.0, 0.0),
          "yaw": (f.dFy_dyaw, f.dMz_dyaw, 0.0, 0.0),
          "yaw_dot": (f.dFy_dyaw_dot, f.dMz_dyaw_dot, 0.0, 0.0)}
    for name, h in (("dy", 1e-9), ("dy_dot", 1e-6), ("yaw", 1e-8), ("yaw_dot", 1e-6)):
        x0 = getattr(st, name)
        setattr(st, name, x0 + h)
        fp = _core.hertz_creep_forces(p, w, st)
        setattr(st, name, x0 - h)
        fm = _core.hertz_creep_forces(p, w, st)
        setattr(st, name, x0)
        num = ((sum(fp.Fy) - sum(fm.Fy)) / (2 * h), (fp.Mz - fm.Mz) / (2 * h),
               (fp.P[0] - fm.P[0]) / (2 * h), (fp.P[1] - fm.P[1]) / (2 * h))
        for a, n in zip(an[name], num):
            assert a == pytest.approx(n, rel=1e-5, abs=1e-5 * max(abs(x) for x in num)), name
    dz = list(st.dz)
    for i in (0, 1):
        h = 1e-10
        zp, zm = list(dz), list(dz)
        zp[i] += h
        zm[i] -= h
        st.dz = zp
        fp = _core.hertz_creep_forces(p, w, st)
        st.dz = zm
        fm = _core.hertz_creep_forces(p, w, st)
        st.dz = dz
        assert f.dFy_ddz[i] == pytest.approx((sum(fp.Fy) - sum(fm.Fy)) / (2 * h), rel=1e-5)
        assert f.dMz_ddz[i] == pytest.approx((fp.Mz - fm.Mz) / (2 * h), rel=1e-5,
                                         abs=1e-5 * max(abs(x) for x in f.dMz_ddz))
        assert f.dP_ddz[i] == pytest.approx((fp.P[i] - fm.P[i]) / (2 * h), rel=1e-5)


def _conical_table(p, w, y_max=0.02, n=81):
    return _core.ContactGeometryTable.conical(p.conicity, p.wheel_radius, p.rail_profile_radius,
                                              p.young, p.poisson, w.b0, w.r0, y_max, n)


@pytest.mark.parametrize("dy", [0.0, 1.3e-3, -4.1e-3, 0.0115, -0.0132])
def test_the_conical_table_gives_the_conical_laws_forces(dy):
    # The conical option is the table r = r0 +- lam*y, tan(delta) = +-lam*y/b0, G, A, B constant: the
    # interpolant reproduces linear and constant data exactly (its slopes are the secants), and the
    # ellipse's a*b enters as (ab/P^(2/3))*P^(2/3) instead of from P directly (~1e-15). The one
    # nonlinear column is delta = atan(lam*y/b0), whose cubic term (lam*y/b0)^3/3 is < 1e-9 of the
    # gravitational term at 13 mm and is itself interpolated to O(h^2) on the 0.5 mm grid: the
    # forces and derivatives agree to 1e-10 relative. Inside and beyond the flange clearance.
    p = _core.HertzCreepParams()
    w = _core.WheelsetRef()
    q = _core.HertzCreepParams()
    q.geometry = _conical_table(p, w)
    st = _state(dy)
    a, b = _core.hertz_creep_forces(p, w, st), _core.hertz_creep_forces(q, w, st)
    for k in ("P", "Fy", "Fx", "creep_x", "dP_ddz", "dFy_ddz"):
        for x, y in zip(getattr(a, k), getattr(b, k)):
            assert y == pytest.approx(x, rel=1e-10, abs=1e-10 * max(1.0, abs(x))), k
    for k in ("Mz", "dFy_ddy", "dFy_ddy_dot", "dFy_dyaw", "dFy_dyaw_dot", "dMz_ddy", "dMz_dyaw",
              "dMz_ddy_dot", "dMz_dyaw_dot"):
        assert getattr(b, k) == pytest.approx(getattr(a, k), rel=1e-10, abs=1e-9), k
    assert list(b.dP_ddy) == [0.0, 0.0]


def test_the_conical_table_gives_the_conical_run():
    # The same coupled run (the case study's track and excitation, 1 car, 800 steps of 0.5 ms) with
    # the conical option and with the conical tread as a table: the forces agree to ~1e-10 per
    # evaluation (above), far below the Newton tolerance (0.1 N of ~70 kN), so both runs take the
    # same iterations and differ by that rounding only. Wheel forces: 1e-9 of their range (measured
    # 1e-11). The car-body accelerations are Newmark's 4/dt^2 (1.6e7 1/s^2) times displacement
    # increments: a relative difference of 1e-10 in the car's static deflection (~5 mm) is 8e-6 m/s^2
    # there; against their small range over the first 0.4 s (0.03 m/s^2) the bound is 1e-6 of the
    # range (measured 5e-8 vertical, 1e-10 lateral).
    case = cs.load_case(ROOT / "examples/paper_ladder.json")
    out = []
    for table in (False, True):
        cm = cs.build_case(case, speed_kmh=80.0, n_cars=1)
        cm.options.max_steps = 800  # the first 0.4 s of the run
        if table:
            ws = cm.train.vehicles[0].wheelsets[0]
            cm.options.hertz.geometry = _conical_table(cm.options.hertz, ws)
        out.append(_core.simulate_coupled(cm.track, cm.train, cm.irregularity, cm.options))
    a, b = out
    assert a.steps == b.steps == 800 and len(a.unconverged) == len(b.unconverged) == 0
    for name in ("wheel_P", "wheel_Q", "carbody_acc_y", "carbody_acc_z"):
        x, y = np.asarray(getattr(a, name)), np.asarray(getattr(b, name))
        err = np.max(np.abs(x - y)) / np.ptp(x)
        print(f"{name}: max difference {np.max(np.abs(x - y)):.2e} = {err:.1e} of its range "
              f"{np.ptp(x):.3e}")
        assert err <= (1e-9 if name.startswith("wheel") else 1e-6), name


def _free_wheelset_wavelength(p, V, y0, b0=0.7465, r0=0.42):
    # A free wheelset (lateral y and yaw ψ; mass and yaw inertia of the B car's, m = 1770 kg,
    # I = 920 kg m²) on rigid straight track under the law's forces at the static wheel load:
    # m ÿ = ΣFy(y, ẏ, ψ), I ψ̈ = Mz. The vertical channels hold the load (dz = −G(y)·P^(2/3)).
    w = _core.WheelsetRef()
    w.b0, w.r0 = b0, r0
    m, I = 1770.0, 920.0
    st = _core.WheelsetContactState()
    st.speed = V

    def rhs(t, x):
        y, psi, yd, psid = x
        e = p.geometry.evaluate(float(y))
        st.dz = [-e["G_left"] * P_STATIC ** (2 / 3), -e["G_right"] * P_STATIC ** (2 / 3)]
        st.dy, st.dy_dot, st.yaw, st.yaw_dot = float(y), float(yd), float(psi), float(psid)
        f = _core.hertz_creep_forces(p, w, st)
        return [yd, psid, sum(f.Fy) / m, f.Mz / I]

    # start on the kinematic path: ψ = 0 at the turning point y0
    L_guess = 2 * math.pi * math.sqrt(r0 * b0 / 0.2)
    T = 3.3 * L_guess / V
    sol = solve_ivp(rhs, (0, T), [y0, 0.0, 0.0, 0.0], method="Radau", rtol=1e-10, atol=[1e-13, 1e-13, 1e-11, 1e-11],
                    dense_output=True, max_step=L_guess / V / 400)
    t = np.linspace(0, T, 200001)
    y = sol.sol(t)[0]
    X = V * t
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    xs = X[up] - y[up] * (X[up + 1] - X[up]) / (y[up + 1] - y[up])
    L = (xs[-1] - xs[0]) / (len(xs) - 1)
    amp = 0.5 * (y[t > t[-1] / 3].max() - y[t > t[-1] / 3].min())
    return L, amp, len(xs)


def test_free_wheelset_on_s1002_uic60_oscillates_at_the_klingel_wavelength_of_its_equivalent_conicity(s1002):
    # Klingel: the kinematic oscillation of amplitude y^ has the wavelength L = 2*pi*sqrt(r0*b0/lam_e)
    # with lam_e the equivalent conicity at that amplitude; EN 15302's integration method is that
    # definition (the exact kinematic solution for dr(y); it agrees with a direct integration of
    # y'' = -dr(y)/(2 r0 b0) to 1e-9). lam_e is computed from the law's own dr (the core's
    # interpolant resampled every 1 um). At V = 0.5 m/s the creep forces dominate the inertia
    # (eps = m*omega*V/(2 f22) ~ 1e-4), which moves the frequency at order eps^2 but lets the free
    # wheelset's amplitude grow (it has no suspension: measured +0.7 um at 1.5 mm over 3 waves at
    # 0.5 m/s, +2.8 um at 1 m/s, +11 um at 2 m/s, i.e. ~V^2); lam_e falls by ~60 % per mm of amplitude
    # here (0.355 at 1 mm, 0.266 at 1.5 mm, 0.177 at 3 mm), so that growth makes the amplitude read
    # off the motion uncertain by ~1 um, i.e. ~3e-4 of lam_e and 1.5e-4 of L. Tolerance 2e-4 of L
    # (measured -5e-5 and -3e-5).
    # Klingel's relation is kinematic: creep alone. The gravitational term is switched off here:
    # S1002's contact angle rises from 0.024 to 0.079 rad over the first 2 mm, a lateral stiffness
    # 2P·d(tan δ)/dy ≈ 4e6 N/m, which the creep forces must balance (a creepage of ~0.2·y per m
    # against the kinematic yaw ~1.2·y per m); it damps the oscillation (measured: 1.5 mm decays to
    # 0.3 mm in 3 waves) and is not part of Klingel's model.
    tab, ct = s1002
    p = _core.HertzCreepParams()
    p.geometry = ct
    p.gravitational_stiffness = False
    for y0 in (0.0015, 0.003):
        L, amp, n = _free_wheelset_wavelength(p, 0.5, y0)
        yy = np.arange(-6000, 6001) * 1e-6
        dr = np.array([ct.evaluate(float(y))["r_left"] - ct.evaluate(float(y))["r_right"] for y in yy])
        lam_e = cg.equivalent_conicity(yy, dr, amp)
        L_k = 2 * math.pi * math.sqrt(0.42 * 0.7465 / lam_e)
        print(f"y0 {y0 * 1e3:.1f} mm: L {L:.4f} m from {n} crossings, amplitude {amp * 1e3:.4f} mm, "
              f"λe {lam_e:.4f}, Klingel {L_k:.4f} m ({(L / L_k - 1) * 100:+.4f} %)")
        assert n >= 3
        assert L == pytest.approx(L_k, rel=2e-4)


@pytest.mark.parametrize("change, field", [
    (dict(y=[0.0, 0.0, 1e-3]), r"y\[1\]"),
    (dict(r_left=[0.42, -0.42, 0.42]), r"r_left\[1\]"),
    (dict(B_right=[1.67, 1.67]), r"B_right"),
    (dict(A_left=[1.19, 1.19, 1e-4]), r"B_left\[2\]"),  # a/b outside Kalker's table
    (dict(delta_left=[0.0, 2.0, 0.0]), r"delta\[1\]"),
    (dict(poisson=0.7), r"poisson"),
])
def test_bad_table_columns_name_the_column_and_node(change, field):
    cols = dict(y=[-1e-3, 0.0, 1e-3], r_left=[0.42] * 3, r_right=[0.42] * 3, delta_left=[0.0] * 3,
                delta_right=[0.0] * 3, roll=[0.0] * 3, yc_left=[0.75] * 3, yc_right=[-0.75] * 3,
                A_left=[1.19] * 3, A_right=[1.19] * 3, B_left=[1.67] * 3, B_right=[1.67] * 3,
                young=2.06e11, poisson=0.3)
    cols.update(change)
    with pytest.raises(ValueError, match=field):
        _core.ContactGeometryTable(**cols)


@pytest.mark.parametrize("d, field", [
    ({"wheel": "s1002", "rail": "uic60", "gauge": 1.435}, r"run\.contact_geometry: unknown .*gauge_m"),
    ({"wheel": "lm", "rail": "uic60"}, r"run\.contact_geometry\.wheel: must be 's1002', got 'lm'"),
    ({"wheel": "s1002"}, r"run\.contact_geometry\.rail: required"),
    ({"wheel": "s1002", "rail": "uic60", "y_step_m": 0.0007}, r"run\.contact_geometry\.y_step_m"),
    ({"wheel": "s1002", "rail": "uic60", "rail_inclination": 0.5}, r"run\.contact_geometry\.rail_inclination"),
    ({"wheel": "s1002", "rail": "uic60", "flange_clearance_m": -1}, r"run\.contact_geometry\.flange_clearance_m"),
])
def test_bad_case_geometry_names_the_key(d, field):
    with pytest.raises(ValueError, match=field):
        cg.table_from_definition(d, r0=0.42, where="run.contact_geometry")


def test_a_table_built_with_other_elastic_constants_is_refused(s1002):
    _, ct = s1002
    p = _core.HertzCreepParams()
    p.young = 2.1e11
    p.geometry = ct
    with pytest.raises(ValueError, match="geometry"):
        p.validate()


@pytest.mark.slow
def test_case_study_runs_with_the_s1002_uic60_geometry():
    # The case study (examples/paper_ladder.json: 6 cars, 80 km/h, ladder track, metro excitation,
    # hertz-creep) with the conical tread (the case's own) and with the S1002/UIC60 1:40 geometry:
    # every step converges, and the vehicles' indices are those docs/validation.md prints side by
    # side. They are the model's own numbers (no reference exists), held to the printed digits'
    # half unit as regression values; a change of the model moves them by far more.
    # With run.hertz.spin on as well (the spin creepage's lateral force and moment): the same four
    # runs' numbers, in the same table.
    case = cs.load_case(ROOT / "examples/paper_ladder.json")
    prof = copy.deepcopy(case)
    prof["run"]["contact_geometry"] = {"wheel": "s1002", "rail": "uic60", "rail_inclination": 0.025}
    printed = {  # docs/validation.md, "Contact geometry in the hertz-creep law": conical, profile
        False: {"derailment_factor_max": ((0.0307, 0.0771), 5e-5),
                "offload_factor_max": ((0.0896, 0.0898), 5e-5),
                "carbody_acc_lateral_max_ms2": ((0.0304, 0.0266), 5e-5)},
        True: {"derailment_factor_max": ((0.0676, 0.0475), 5e-5),
               "offload_factor_max": ((0.0894, 0.0897), 5e-5),
               "carbody_acc_lateral_max_ms2": ((0.0309, 0.0262), 5e-5)},
    }
    for spin, table in printed.items():
        for j, c0 in enumerate((case, prof)):
            c = copy.deepcopy(c0)
            c["run"].setdefault("hertz", {})["spin"] = spin
            s = cs.run_case(c, speed_kmh=80.0).summary
            print(spin, {k: s[k] for k in (*table, "unconverged_steps", "wheel_rail_newton_iterations_mean",
                                           "wall_s")})
            assert s["unconverged_steps"] == 0 and s["contact_losses"] == 0
            for k, (vals, half) in table.items():
                assert abs(s[k] - vals[j]) <= half * (1 + 1e-9), (k, spin, j, s[k])


@pytest.mark.slow
@pytest.mark.skipif(not getattr(__import__("tblad"), "has_ida", False), reason="tblad was built without SUNDIALS IDA")
def test_newmark_and_ida_agree_with_the_profile_geometry():
    # The same equations with the S1002/UIC60 law integrated by Newmark (the coupled step's Newton
    # on the law's residual and derivatives) and by SUNDIALS IDA (the law's forces and its contact
    # Jacobian), 1 car over 0.4 s from 1 m before the bridge. The criterion is the one of
    # tests/python/test_ida_case_bridge.py: twice Newmark's error, estimated from dt and 2 dt (first
    # order in the car-body accelerations with the backward-difference contact rates), plus IDA's
    # own error at rtol 1e-7 (3e-4 and 2e-5 of the peak, lateral and vertical, measured there).
    case = cs.load_case(ROOT / "examples/paper_ladder.json")
    case["run"]["contact_geometry"] = {"wheel": "s1002", "rail": "uic60", "rail_inclination": 0.025}
    cm = cs.build_case(case, speed_kmh=80, track_type="ladder", n_cars=1)
    o = cm.options
    o.x_front_start = cm.track.bridge_begin - 1.0  # every wheel on the modelled track (IDA needs it)
    o.x_last_end = cm.track.bridge_end + 5.0
    res = {}
    for dt in (5e-4, 2.5e-4):
        o.dt, o.record_every, o.max_steps = dt, int(round(1e-3 / dt)), int(round(0.4 / dt))
        res[dt] = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, o)
    io = _core.IdaOptions()
    io.rtol, io.atol = 1e-7, 1e-8
    ida = _core.simulate_coupled_ida(cm.track, cm.train, cm.irregularity, o, io)
    fine, coarse = res[2.5e-4], res[5e-4]
    for comp, ida_err in (("carbody_acc_y", 3e-4), ("carbody_acc_z", 2e-5)):
        a, b, c = (np.asarray(getattr(r, comp))[:, 0] for r in (fine, ida, coarse))
        peak = np.abs(a).max()
        tol = 2 * np.abs(a - c).max() / peak + ida_err
        diff = np.abs(a - b).max() / peak
        print(f"{comp}: peak {peak:.4g} m/s^2, Newmark - IDA {diff:.2e} of it (tolerance {tol:.2e})")
        assert peak > 0 and diff <= tol


def test_the_readings_that_explain_the_profiles_larger_q_over_p():
    # docs/validation.md's reading of the S1002/UIC60 run against the cone, each number to the
    # digits it prints (a model reading with its closed form where one exists):
    # - the cone's Hertz constant G = 4.57·R^−0.149·1e−8 m/N^(2/3) at R = 0.42 m (the empirical
    #   formula of the conical option, docs/model.md): 5.2e-8, the closed form to 1e-12;
    # - the profile's at the centred contact: 3.8e-8 (its ellipse is Hertz's of the table's
    #   curvatures, test_table_round_trip_equals_the_table_and_scipys_pchip);
    # - the left wheel's contact angle 0.024 rad centred and 0.08 rad at 2 mm;
    # - the lateral stiffness the contact angle gives a wheelset, 2P·d(tan δ)/dy (the secant over
    #   0-2 mm, P the case's static wheel load), ~4e6 N/m (one digit), against the cone's
    #   gravitational stiffness 2P·λ/b0 (contact.hpp's −P_i·λ·dy/b0 summed over the two wheels),
    #   9e3 N/m (one digit).
    case = cs.build_case(cs.load_case("examples/paper_ladder.json"), n_cars=1)
    ws = case.train.vehicles[0].wheelsets[0]
    P, b0 = ws.static_load_left, ws.b0
    assert P == pytest.approx(69638.7375, rel=1e-9)
    p = _core.HertzCreepParams()
    G_cone = _core.hertz_constant(p.wheel_radius)
    assert G_cone == pytest.approx(4.57e-8 * 0.42 ** -0.149, rel=1e-12)
    assert round(G_cone, 9) == pytest.approx(5.2e-8, abs=1e-15)
    ct = cg.core_table(cg.table_from_definition({"wheel": "s1002", "rail": "uic60"}, 0.42))
    e0, e2 = ct.evaluate(0.0), ct.evaluate(0.002)
    print("G", e0["G_left"], "delta", e0["delta_left"], e2["delta_left"])
    assert round(e0["G_left"], 9) == pytest.approx(3.8e-8, abs=1e-15)
    assert round(e0["delta_left"], 3) == pytest.approx(0.024, abs=1e-12)
    assert round(e2["delta_left"], 2) == pytest.approx(0.08, abs=1e-12)
    k_profile = 2 * P * (math.tan(e2["delta_left"]) - math.tan(e0["delta_left"])) / 0.002
    k_cone = 2 * P * p.conicity / b0
    print("lateral stiffness (N/m): profile", k_profile, "cone", k_cone)
    assert 3.5e6 <= k_profile < 4.5e6
    assert 8.5e3 <= k_cone < 9.5e3
