"""The classic vehicle–bridge benchmarks with the wheels directly on the deck (track type "deck"):
a moving constant force, a moving sprung mass and a two-axle car over a simply supported beam.

Beam (the parameters of Yang & Yau 1997's sprung-mass example as commonly quoted; not checked
against the paper, which was not available: the tests rely on the independent reference only):
L = 25 m, E = 2.943e10 N/m², I = 3.81 m⁴, m̄ = 2303 kg/m, undamped; sprung mass 5750 kg on
k = 1.595e6 N/m at 100 km/h.

Reference, independent of the engine (Biggs 1964 §8.5, Yang & Yau 1997): the beam in its first N
Euler–Bernoulli sine modes, mass-normalised, φ_n(x) = √(2/(m̄L)) sin(nπx/L), ω_n = (nπ/L)²√(EI/m̄);
the wheels follow the deck rigidly (the engine's `corresponding` contact), z_w = Σ φ_n(x_w) q_n,
so z̈_w = Σ φ_n q̈_n + 2V φ_n' q̇_n + V² φ_n'' q_n; each wheel (mass m_w, the engine's wheelset
needs one) carries P = m_w (g + z̈_w) − (suspension force on it), and the modes are loaded by
−Σ P φ_n(x_w). The coupled equations are solved here for (q̈, body accelerations) at every
evaluation and integrated by scipy's solve_ivp (DOP853, rtol 1e-11), in pieces between the times
a wheel enters or leaves the beam (where z̈_w has a jump).

The engine uses the same N modes (their shapes given at 101 stations with exact slopes: cubic
Hermite interpolation reads them to ~(kh)⁴/384 ≈ 1e-8), so the difference is the engine's time
integration: Newmark's trapezoidal rule, second order. The tolerances follow from that: the error
falls by 4 when dt halves (asserted: 3.5–4.5), and the error at the finest dt is held to the
measured value times 1.5 (its Richardson estimate, e(dt) − e(dt/2) ≈ ¾ e(dt), is asserted too).
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tblad import _core
from tblad import track as track_mod
from tblad import vehicle as tv

pytestmark = pytest.mark.validation

G = 9.81
L, E, I, MBAR = 25.0, 2.943e10, 3.81, 2303.0
V = 100.0 / 3.6
N_MODES = 3
M_S, K_S = 5750.0, 1.595e6
M_W = 100.0  # the wheelset's mass (kg): the engine's wheelset needs one; the reference carries it
N_STATIONS = 101


def omega(n):
    return (n * math.pi / L) ** 2 * math.sqrt(E * I / MBAR)


def phi(x, order=0):
    """(len(x), N) mode shapes (order 0) or their x-derivatives at x (m), zero off the beam."""
    x = np.atleast_1d(np.asarray(x, float))
    n = np.arange(1, N_MODES + 1)
    k = n * math.pi / L
    a = math.sqrt(2.0 / (MBAR * L))
    s = np.outer(x, k)
    vals = {0: a * np.sin(s), 1: a * k * np.cos(s), 2: -a * k**2 * np.sin(s)}[order]
    on = (x >= 0.0) & (x <= L)
    return vals * on[:, None]


def modal_bridge():
    x = np.linspace(0.0, L, N_STATIONS)
    mb = _core.ModalBridge()
    mb.frequencies_hz = np.array([omega(n) for n in range(1, N_MODES + 1)]) / (2 * math.pi)
    mb.damping_ratios = np.zeros(N_MODES)
    mb.kinds = ["vertical"] * N_MODES
    mb.x = x
    mb.w = phi(x)
    mb.w_slope = phi(x, 1)
    mb.v = np.zeros((N_STATIONS, N_MODES))
    mb.theta = np.zeros((N_STATIONS, N_MODES))
    mb.v_slope = np.zeros((N_STATIONS, N_MODES))
    mb.validate()
    return mb


@pytest.fixture(scope="module")
def deck():
    return track_mod.build_track({"type": "deck", "approach_m": 10.0, "eccentricity_m": 0.0}, modal_bridge())


# ----------------------------------------------------------------------------- vehicles
def sprung_mass(k=K_S, m_s=M_S, m_w=M_W):
    """A one-body vehicle on one wheelset: the body's z on a spring k (N/m) to the wheelset."""
    return {"name": "sprung_mass", "carbody": "body",
            "bodies": [{"name": "body", "mass_kg": m_s, "inertia_kgm2": [1.0, 1.0, 1.0], "cg_m": [0, 0, 1.0],
                        "dofs": ["z"]},
                       {"name": "ws", "mass_kg": m_w, "inertia_kgm2": [50.0, 0.0, 50.0], "cg_m": [0, 0, 0.4],
                        "dofs": ["y", "z", "roll"]}],
            "springs": [{"body_a": "body", "body_b": "ws", "at_m": [0, 0, 0.7],
                         "stiffness_n_per_m": [0, 0, k], "damping_ns_per_m": [0, 0, 0]}],
            "wheelsets": [{"body": "ws"}]}


# the two-axle car (bounce and pitch): values chosen for the test (a stiff, light rail car body)
CAR = dict(M=20000.0, J=2.0e5, d=3.0, k=1.0e6, c=2.0e4, m_w=M_W)


def two_axle_car(M=CAR["M"], J=CAR["J"], d=CAR["d"], k=CAR["k"], c=CAR["c"], m_w=CAR["m_w"]):
    """Body z and pitch on two suspensions (k, c each) at x = ±d over two wheelsets."""
    car = {"name": "two_axle", "carbody": "body",
           "bodies": [{"name": "body", "mass_kg": M, "inertia_kgm2": [1.0, J, 1.0], "cg_m": [0, 0, 1.5],
                       "dofs": ["z", "pitch"]}],
           "springs": [], "wheelsets": []}
    for i, x in enumerate((d, -d)):
        name = f"ws{i + 1}"
        car["bodies"].append({"name": name, "mass_kg": m_w, "inertia_kgm2": [50.0, 0.0, 50.0],
                              "cg_m": [x, 0, 0.4], "dofs": ["y", "z", "roll"]})
        car["wheelsets"].append({"body": name})
        car["springs"].append({"body_a": "body", "body_b": name, "at_m": [x, 0, 0.7],
                               "stiffness_n_per_m": [0, 0, k], "damping_ns_per_m": [0, 0, c]})
    return car


RECORD_DT = 2e-4  # s between the compared records


def run_engine(deck, vehicle_def, dt, x_last_end, contact="corresponding"):
    train = tv.build_train(vehicle_def, 1)
    o = _core.CoupledOptions()
    o.speed = V
    o.dt = dt
    o.record_every = max(1, int(round(RECORD_DT / dt)))
    o.x_front_start = 0.0
    o.x_last_end = x_last_end
    o.contact = getattr(_core.ContactModel, contact.replace("-", "_"))
    return _core.simulate_coupled(deck, train, _core.RailIrregularity(), o)


# ----------------------------------------------------------------------------- the reference
def reference(wheels_x0, body, t_end):
    """The semi-analytical modal solution (solve_ivp) of a car on the beam.

    :param wheels_x0: (nw,) x of each wheel at t = 0 (m).
    :param body: dict with M (kg), J (kg·m², None: no pitch), the wheels' arms s_i (m, + ahead of
        the body's centre), k, c (N/m, N·s/m per suspension), m_w (kg).
    :param t_end: the end of the solution (s).
    :returns: a function of the times to report at (below), with the wheels' entry and exit times
        as its ``events``.
    """
    x0 = np.asarray(wheels_x0, float)
    nw = len(x0)
    arms = np.asarray(body["arms"], float)
    M, J, k, c, mw = body["M"], body.get("J"), body["k"], body["c"], body["m_w"]
    nb = 1 if J is None else 2  # body DOFs: z (and a pitch ϑ that lifts the point at arm s by s·ϑ)
    w2 = np.array([omega(n) for n in range(1, N_MODES + 1)]) ** 2

    def body_point(zb):  # suspension point height on the body over wheel i: z + s_i·ϑ
        return zb[0] + (arms * zb[1] if nb == 2 else 0.0)

    def accelerations(t, q, qd, zb, zbd):
        x = x0 + V * t
        Ph, P1, P2 = phi(x), phi(x, 1), phi(x, 2)  # (nw, N)
        # wheel kinematics: z_w = Ph q; ż_w = Ph qd + V P1 q; z̈_w = Ph q̈ + 2V P1 qd + V² P2 q
        zw, zwd = Ph @ q, Ph @ qd + V * (P1 @ q)
        zw_rest = 2 * V * (P1 @ qd) + V**2 * (P2 @ q)
        # suspension extension force, + in tension: it pulls the body down and the wheel up
        f_s = k * (body_point(zb) - zw) + c * (body_point(zbd) - zwd)
        # unknowns: q̈ (N), body accelerations (nb)
        n = N_MODES + nb
        A = np.zeros((n, n))
        b = np.zeros(n)
        # wheel i: m_w z̈_w = f_s − m_w g + P, so P_i = m_w (g + z̈_w,i) − f_s,i ; modes: q̈ + ω² q = −Σ_i P_i φ(x_i)
        A[:N_MODES, :N_MODES] = np.eye(N_MODES) + mw * Ph.T @ Ph
        b[:N_MODES] = -w2 * q - Ph.T @ (mw * (G + zw_rest) - f_s)
        # body: M z̈ = −Σ f_s,i − M g ; J ϑ̈ = −Σ s_i f_s,i
        A[N_MODES, N_MODES] = M
        b[N_MODES] = -f_s.sum() - M * G
        if nb == 2:
            A[N_MODES + 1, N_MODES + 1] = J
            b[N_MODES + 1] = -(arms * f_s).sum()
        sol = np.linalg.solve(A, b)
        qdd, zbdd = sol[:N_MODES], sol[N_MODES:]
        P = mw * (G + Ph @ qdd + zw_rest) - f_s
        return qdd, zbdd, P

    def rhs(t, y):
        q, qd = y[:N_MODES], y[N_MODES:2 * N_MODES]
        zb, zbd = y[2 * N_MODES:2 * N_MODES + nb], y[2 * N_MODES + nb:]
        qdd, zbdd, _ = accelerations(t, q, qd, zb, zbd)
        return np.concatenate([qd, qdd, zbd, zbdd])

    # static start: the beam unloaded (every wheel off the beam or at its support), the body on its
    # springs: each suspension carries its share, f_s = −M g / nw (ϑ = 0 for equal arms ±d)
    y = np.zeros(2 * N_MODES + 2 * nb)
    y[2 * N_MODES] = -M * G / (nw * k)
    # pieces between the times a wheel enters (x = 0) or leaves (x = L) the beam
    events = sorted({t for xi in x0 for t in (-xi / V, (L - xi) / V) if 0.0 < t < t_end})
    edges = [0.0] + events + [t_end]
    pieces = []
    for a, b_ in zip(edges[:-1], edges[1:]):
        sol = solve_ivp(rhs, (a, b_), y, method="DOP853", rtol=1e-11, atol=1e-14, dense_output=True)
        assert sol.success
        pieces.append((a, b_, sol.sol))
        y = sol.y[:, -1]

    def at(times):
        """dict of arrays at `times` (s, within [0, t_end]): w_mid (m, up), body_acc (m/s², up),
        P (N, on each wheel, up), q (modal); at an event the piece that ends there answers."""
        out_q, out_zbdd, out_P = [], [], []
        for t in times:
            a, b_, f = next(p for p in pieces if t <= p[1] + 1e-12)
            yt = f(t)
            q, qd = yt[:N_MODES], yt[N_MODES:2 * N_MODES]
            zb, zbd = yt[2 * N_MODES:2 * N_MODES + nb], yt[2 * N_MODES + nb:]
            _, zbdd, P = accelerations(min(max(t, a + 1e-12), b_ - 1e-12), q, qd, zb, zbd)
            out_q.append(q)
            out_zbdd.append(zbdd)
            out_P.append(P)
        q = np.array(out_q)
        return {"t": np.asarray(times), "q": q, "w_mid": q @ phi(0.5 * L)[0],
                "body_acc": np.array(out_zbdd)[:, 0], "P": np.array(out_P)}

    at.events = events
    return at


def relative_error(engine, ref):
    return float(np.abs(engine - ref).max() / np.abs(ref).max())


def engine_errors(deck, vehicle_def, dts, x_last_end, wheels_x0, body, t_end):
    """Errors of the engine's midspan deflection and body acceleration against the reference,
    relative to the reference's peak, for each dt. The body's acceleration jumps where a wheel enters
    or leaves the beam (the wheel's velocity follows the deck's slope, which jumps there, and so does
    the damper's force); the record of the step that holds the jump is the trapezoidal rule's
    average of both sides, and the samples within 1.5 dt of such an instant are left out of the
    acceleration's comparison."""
    ref_at = reference(wheels_x0, body, t_end + max(dts))
    out = []
    for dt in dts:
        r = run_engine(deck, vehicle_def, dt, x_last_end)
        t = np.asarray(r.time)
        assert t[-1] == pytest.approx(t_end, abs=RECORD_DT)
        ref = ref_at(t)
        names = list(r.probe_names)
        w = np.asarray(r.probe_disp)[:, names.index("deck.vertical.span1")]
        acc = np.asarray(r.carbody_acc_z)[:, 0]
        keep = np.ones(len(t), bool)
        for te in ref_at.events:
            keep &= np.abs(t - te) > 1.5 * dt
        out.append({"dt": dt, "w": relative_error(w, ref["w_mid"]),
                    "acc": relative_error(acc[keep], ref["body_acc"][keep]),
                    "peak_w": float(-ref["w_mid"].min()), "peak_acc": float(np.abs(ref["body_acc"]).max()),
                    "result": r, "ref": ref})
    return out


def assert_second_order(errs, key, low=3.0, high=4.6):
    for a, b in zip(errs[:-1], errs[1:]):
        ratio = a[key] / b[key]
        assert low <= ratio <= high, f"{key}: error ratio {ratio:.2f} at dt {a['dt']} -> {b['dt']}"


DTS = (1e-4, 5e-5, 2.5e-5)


def assert_digits(value, printed):
    """value is `printed` (docs/validation.md, "Wheels on the deck") to its last digit's half unit."""
    mantissa = printed.lower().split("e")[0]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    scale = 10.0 ** int(printed.lower().split("e")[1]) if "e" in printed.lower() else 1.0
    assert abs(value - float(printed)) <= 0.5 * 10.0**-decimals * scale * (1 + 1e-9), (value, printed)


def assert_doc_errors(errs, key, printed):
    for e, p in zip(errs, printed):
        assert_digits(e[key], p)


def static_midspan(P):
    """Static midspan deflection (m, down) of the simply supported beam under P at midspan,
    P L³/(48 EI), and the same from the N modes, Σ P φ_n(L/2)²/ω_n² (the truncated series)."""
    exact = P * L**3 / (48 * E * I)
    modal = P * float((phi(0.5 * L)[0] ** 2 / np.array([omega(n) for n in range(1, N_MODES + 1)]) ** 2).sum())
    return exact, modal


def test_moving_constant_force_against_the_closed_form_and_the_modal_reference(deck):
    """A moving constant force, made in the engine by a body of 5750 kg hung on a spring so soft
    (0.05 Hz) that its force hardly changes during the 0.9 s passage, on a wheelset of 1 g: the force
    P0 = (5750 + 0.001)·g. Against (1) the modal reference of the same vehicle (solve_ivp), with
    the engine's error second order in dt; (2) Biggs' closed form of a constant force crossing an
    undamped beam, per mode q_n = −P0 φ̂_n/(ω_n² − Ω_n²)·(sin Ω_n t − (Ω_n/ω_n) sin ω_n t),
    Ω_n = nπV/L, φ̂_n = √(2/(m̄L)). The reference differs from the closed form by the wheelset's
    mass only: it adds m_w φ̂² to the unit modal mass, and the free vibration's phase drifts by that
    fraction of ω₁t, so the two must agree to m_w φ̂² (1 + ω₁ t_end) of the peak (3.5e-6)."""
    k_soft = M_S * (2 * math.pi * 0.05) ** 2
    m_w = 1e-3
    veh = sprung_mass(k=k_soft, m_w=m_w)
    body = {"M": M_S, "J": None, "arms": [0.0], "k": k_soft, "c": 0.0, "m_w": m_w}
    errs = engine_errors(deck, veh, DTS, L, [0.0], body, L / V)
    for e in errs:
        print(f"\nconstant force dt={e['dt']:.1e}: midspan deflection error {e['w']:.2e} of {e['peak_w'] * 1e3:.4f} mm")
    assert_second_order(errs, "w")
    assert errs[-1]["w"] < 1.5 * 7.4e-6  # measured 7.4e-6 at dt = 2.5e-5 s
    ref = errs[-1]["ref"]
    P0 = (M_S + m_w) * G
    t = ref["t"]
    n = np.arange(1, N_MODES + 1)
    Om, om = n * math.pi * V / L, np.array([omega(j) for j in n])
    a = math.sqrt(2 / (MBAR * L))
    q = -P0 * a / (om**2 - Om**2) * (np.sin(np.outer(t, Om)) - (Om / om) * np.sin(np.outer(t, om)))
    w_closed = q @ phi(0.5 * L)[0]
    gap = relative_error(w_closed, ref["w_mid"])
    bound = m_w * a**2 * (1 + om[0] * L / V)
    print(f"closed form vs reference: {gap:.2e} (bound {bound:.2e})")
    assert gap <= bound
    # the engine against the closed form directly: its own error plus that gap
    w_engine = np.asarray(errs[-1]["result"].probe_disp)[:, 0]
    assert relative_error(w_engine, w_closed) <= errs[-1]["w"] + gap + 1e-12
    # and the peak is the (3-mode) static deflection times a dynamic amplification near 1 for this
    # slow crossing (speed parameter α = πV/(ω₁L) = 0.032): between 1 and 1 + 2α
    exact, modal = static_midspan(P0)
    alpha = math.pi * V / (omega(1) * L)
    daf = errs[-1]["peak_w"] / modal
    print(f"static {exact * 1e3:.4f} mm (3 modes {modal * 1e3:.4f} mm), DAF {daf:.4f}, alpha {alpha:.4f}")
    assert 1.0 < daf < 1.0 + 2 * alpha
    # the numbers docs/validation.md prints
    assert_doc_errors(errs, "w", ("1.16e-4", "2.94e-5", "7.38e-6"))
    assert_digits(errs[-1]["peak_w"] * 1e3, "0.1686")
    assert_digits(exact * 1e3, "0.1638")
    assert_digits(modal * 1e3, "0.1634")
    assert_digits(daf, "1.032")
    assert_digits(gap, "2.25e-6")
    assert_digits(bound, "3.5e-6")
    assert_digits(alpha, "0.032")
    for n, printed in zip((1, 2, 3), ("17.5", "70.1", "157.8")):
        assert_digits(omega(n) / (2 * math.pi), printed)


def test_moving_sprung_mass_against_the_modal_reference(deck):
    """The sprung mass (5750 kg on 1.595e6 N/m, 2.65 Hz) on a 100 kg wheelset at 100 km/h: the
    engine's midspan deflection and the mass's vertical acceleration against the modal reference
    (solve_ivp), second order in dt (ratio 3.5–4.5) for both."""
    body = {"M": M_S, "J": None, "arms": [0.0], "k": K_S, "c": 0.0, "m_w": M_W}
    errs = engine_errors(deck, sprung_mass(), DTS, L, [0.0], body, L / V)
    for e in errs:
        print(f"\nsprung mass dt={e['dt']:.1e}: deflection error {e['w']:.2e} of {e['peak_w'] * 1e3:.4f} mm, "
              f"acceleration error {e['acc']:.2e} of {e['peak_acc']:.4e} m/s^2")
    assert_second_order(errs, "w")
    assert_second_order(errs, "acc")
    # measured at dt = 2.5e-5 s: 7.4e-6 and 3.3e-5 of the peaks
    assert errs[-1]["w"] < 1.5 * 7.4e-6
    assert errs[-1]["acc"] < 1.5 * 3.3e-5
    # the numbers docs/validation.md prints
    # the numbers docs/validation.md prints; at the finest step the deflection's error to two
    # digits and the acceleration's to two, two and one: the mass's acceleration is
    # read from the Newmark update, a0 = 1/(β·dt²) = 6.3e9 s⁻² at 2.5e-5 s times the round-off of
    # its displacement (0.035 m static: one unit in the last place, 7e-18 m, is 4.4e-8 m/s², 3.4e-6
    # of the peak), so a change of the order of operations alone moves the finest error by several
    # such units (the contact iteration's start from the previous step's forces moved them from
    # 3.34e-5 to 3.21e-5, and at 1e-4 s from 4.64e-4 to 4.63e-4; the deflection's from 7.37e-6
    # to 7.38e-6)
    assert_doc_errors(errs, "w", ("1.16e-4", "2.95e-5", "7.4e-6"))
    assert_doc_errors(errs, "acc", ("4.6e-4", "1.2e-4", "3e-5"))
    assert_digits(errs[-1]["peak_w"] * 1e3, "0.1716")
    assert_digits(errs[-1]["peak_acc"], "0.01303")
    assert_digits(math.sqrt(K_S / M_S) / (2 * math.pi), "2.65")


def test_two_axle_car_against_the_modal_reference(deck):
    """A two-axle car (body bounce and pitch on two suspensions 6 m apart, 20 t, k = 1e6 N/m,
    c = 2e4 N·s/m each) from the front axle at the deck's start until the rear axle leaves it:
    midspan deflection and body bounce acceleration against the modal reference, second order in
    dt."""
    d = CAR["d"]
    body = {"M": CAR["M"], "J": CAR["J"], "arms": [d, -d], "k": CAR["k"], "c": CAR["c"], "m_w": CAR["m_w"]}
    # front wheelset at x = 0 at t = 0, the rear one 2d behind; until the rear one reaches x = L
    t_end = (L + 2 * d) / V
    errs = engine_errors(deck, two_axle_car(), DTS, L, [0.0, -2 * d], body, t_end)
    for e in errs:
        print(f"\ntwo-axle car dt={e['dt']:.1e}: deflection error {e['w']:.2e} of {e['peak_w'] * 1e3:.4f} mm, "
              f"acceleration error {e['acc']:.2e} of {e['peak_acc']:.4e} m/s^2")
    assert_second_order(errs, "w")
    assert_second_order(errs, "acc")
    # measured at dt = 2.5e-5 s: 6.8e-6 and 1.1e-4 of the peaks
    assert errs[-1]["w"] < 1.5 * 6.8e-6
    assert errs[-1]["acc"] < 1.5 * 1.1e-4
    # the numbers docs/validation.md prints; the body acceleration's errors at the two finer steps
    # to two digits: they carry a round-off part of ~1e-6 of the peak (the displacements' round-off
    # times a0 = 1/(β·dt²), 6.4e9 s⁻² at 2.5e-5 s, accumulated by the acceleration's recursion),
    # which moved them from 4.16e-4 / 1.08e-4 to 4.17e-4 / 1.09e-4 when the channel problem's LU
    # changed its order of operations; the deflection's at the finest step to two digits (its
    # round-off moved it from 6.82e-6 to 6.83e-6 with the start from the previous step's forces)
    assert_doc_errors(errs, "w", ("1.04e-4", "2.71e-5", "6.8e-6"))
    assert_doc_errors(errs, "acc", ("1.62e-3", "4.2e-4", "1.1e-4"))
    assert_digits(errs[-1]["peak_w"] * 1e3, "0.5434")
    assert_digits(errs[-1]["peak_acc"], "0.02793")


def test_hertz_creep_runs_on_the_deck_support(deck):
    """The hertz-creep law (Hertz normal springs, Kalker/Shen–Hedrick–Elkins creep) on the deck
    support, the sprung mass at 100 km/h, dt = 1e-4 s: every step converges, the wheels keep
    contact, the static wheel loads are the vehicle's weight shared by its two wheels ((5750 +
    100)·g/2, to 1e-12: the static equilibrium), and the midspan deflection follows the rigid
    (corresponding) contact's to 1e-3 of its peak: the contact springs (≈1e9 N/m) lower the wheel by
    a static compression the deck does not feel, and only their dynamic share of the wheel's small
    inertial force (m_w = 100 kg) is left (measured 4e-6)."""
    rigid = run_engine(deck, sprung_mass(), 1e-4, L)
    hertz = run_engine(deck, sprung_mass(), 1e-4, L, contact="hertz_creep")
    assert hertz.contact_law != rigid.contact_law
    assert len(hertz.unconverged) == 0 and len(hertz.contact_losses) == 0
    np.testing.assert_allclose(np.asarray(hertz.static_P), (M_S + M_W) * G / 2, rtol=1e-12)
    w_h, w_r = np.asarray(hertz.probe_disp)[:, 0], np.asarray(rigid.probe_disp)[:, 0]
    gap = relative_error(w_h, w_r)
    print(f"\nhertz-creep vs corresponding on the deck: {gap:.1e} of the peak")
    assert gap < 1e-3
    assert_digits(gap, "6.5e-6")  # as docs/validation.md prints it


@pytest.mark.ida
@pytest.mark.skipif(not _core.has_ida, reason="tblad was built without SUNDIALS IDA")
def test_ida_runs_on_the_deck_support(deck):
    """The IDA driver (the state-force form: hertz-creep, the contact Jacobian over every mode a
    wheel reads) on the deck support, the sprung mass: its midspan deflection approaches the rigid-
    contact modal reference as rtol falls (measured 2.45e-4 at 1e-6, 2.09e-5 at 1e-8 of the peak; the
    Hertz springs' own difference, 6.5e-6, is the floor); held to 1.5 × the value at 1e-8."""
    train = tv.build_train(sprung_mass(), 1)
    o = _core.CoupledOptions()
    o.speed, o.dt, o.x_front_start, o.x_last_end, o.record_every = V, 1e-4, 0.0, L, 2
    o.contact = _core.ContactModel.hertz_creep
    body = {"M": M_S, "J": None, "arms": [0.0], "k": K_S, "c": 0.0, "m_w": M_W}
    ref_at = reference([0.0], body, L / V + 1e-3)
    errs = []
    for rtol in (1e-6, 1e-8):
        ida = _core.IdaOptions()
        ida.rtol, ida.atol = rtol, 1e-12
        r = _core.simulate_coupled_ida(deck, train, _core.RailIrregularity(), o, ida)
        assert len(r.unconverged) == 0
        errs.append(relative_error(np.asarray(r.probe_disp)[:, 0], ref_at(np.asarray(r.time))["w_mid"]))
    print(f"\nIDA on the deck: deflection error {errs[0]:.2e} (rtol 1e-6), {errs[1]:.2e} (rtol 1e-8)")
    assert errs[1] < errs[0] / 4
    assert errs[1] < 1.5 * 2.1e-5
    assert_digits(errs[0], "2.45e-4")  # as docs/validation.md prints them
    assert_digits(errs[1], "2.09e-5")
