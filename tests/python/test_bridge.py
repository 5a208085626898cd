"""The bridge from Python: the calibrated 3 x 27 m case (frequencies, kinds, Rayleigh damping), the
modal model against the full FE Newmark run under the paper's train, the static train envelope, an
independent OpenSeesPy eigen-analysis of the same input, mode-set export/import round trips, an
imported analytic mode set against Frýba's series, the `tblad modes` command, and bad input."""
import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import tblad
from tblad import _core
from tblad import bridge
from tblad import moving_load as ml

CASE = Path(__file__).resolve().parents[2] / "examples" / "bridge_3x27.json"


@pytest.fixture(scope="module")
def case():
    return json.loads(CASE.read_text())["bridge"]


@pytest.fixture(scope="module")
def model():
    return bridge.build(CASE)


def _vertical(model):
    f, k = model.modal.frequencies_hz, model.modal.kinds
    return [f[i] for i in range(f.size) if k[i] == "vertical"]


# ------------------------------------------------------------------------------------------------
# the case bridge


def test_case_is_calibrated_to_the_papers_two_lowest_vertical_frequencies(model):
    # §4.2: 4.64 Hz and 5.82 Hz. Iy and the bearings' kz were solved for them (Newton, to 1e-9),
    # and the case file stores them to 5 digits: 1e-4.
    fv = _vertical(model)
    assert fv[0] == pytest.approx(4.64, rel=1e-4)
    assert fv[1] == pytest.approx(5.82, rel=1e-4)
    table = bridge.mode_table(model)
    # mode 1 is the girder's longitudinal sway on the fixed pier (docs/bridge.md), then the two
    # vertical modes, then the first lateral one: the calibration pair is the two lowest modes the
    # train's vertical loads excite.
    assert [r["kind"] for r in table[:4]] == ["longitudinal", "vertical", "vertical", "lateral"]
    assert table[0]["energy_shares"]["vertical"] < 0.01
    # as docs/validation.md §2 prints them (a model result: the printed digits): 2.586 Hz, 97 %
    # longitudinal, 0.8 % vertical
    assert table[0]["frequency_hz"] == pytest.approx(2.586, abs=5e-4)
    assert table[0]["energy_shares"]["longitudinal"] == pytest.approx(0.97, abs=5e-3)
    assert table[0]["energy_shares"]["vertical"] == pytest.approx(0.008, abs=5e-4)
    assert table[3]["frequency_hz"] > 5.82
    assert model.modal.frequencies_hz.max() <= 60.0
    # the first vertical mode of equal continuous spans is the span's simply supported mode:
    # symmetric (side spans in phase), the second antisymmetric
    w = model.modal.w
    x = model.modal.x
    i13, i40, i67 = (int(np.argmin(abs(x - v))) for v in (13.5, 40.5, 67.5))
    assert w[i13, 1] * w[i67, 1] > 0 and w[i13, 1] * w[i40, 1] < 0
    assert w[i13, 2] * w[i67, 2] < 0 and abs(w[i40, 2]) < 0.05 * abs(w[i13, 2])


def test_rayleigh_coefficients_and_modal_ratios_of_the_case(model):
    # Eq. (18), ξ = 2 % at 4.64 / 5.82 Hz: α = 4πξ f1 f2/(f1 + f2) = 0.64886 1/s and
    # β = ξ/(π(f1 + f2)) = 6.0862e-4 s exactly; the paper prints 6.091e-4 (a rounding of its own).
    alpha, beta = model.rayleigh
    assert alpha == pytest.approx(0.6489, abs=5e-5)
    assert beta == pytest.approx(6.086e-4, abs=5e-8)
    xi = model.modal.damping_ratios
    f = model.modal.frequencies_hz
    assert np.allclose(xi, alpha / (4 * np.pi * f) + beta * np.pi * f, rtol=1e-12)
    fv = np.array(_vertical(model)[:2])
    assert np.allclose(alpha / (4 * np.pi * fv) + beta * np.pi * fv, 0.02, rtol=2e-4)


def test_mass_normalised_shapes_and_slope_convention(model):
    fr, mo = model.frame, model.modes
    phi = mo.shapes
    M, K = fr.mass, fr.stiffness
    assert np.allclose(phi.T @ (M @ phi), np.eye(phi.shape[1]), atol=1e-9)
    assert np.allclose(np.diag(phi.T @ (K @ phi)), (2 * np.pi * mo.frequencies_hz) ** 2, rtol=1e-7)
    # w_slope = dw/dx (= −ry) and v_slope = dv/dx (= +rz): a central difference of the nodal
    # values matches the stored slopes; for the modes below 15 Hz (half-waves ≥ 9 m) the O(h²k²/6)
    # error of the difference at h = 1 m is < 1 % of the mode's largest slope.
    mb = model.modal
    kinds = np.array(mb.kinds)
    for shape, slope, kind in ((mb.w, mb.w_slope, "vertical"), (mb.v, mb.v_slope, "lateral")):
        d = (shape[2:] - shape[:-2]) / (mb.x[2:] - mb.x[:-2])[:, None]
        err = np.abs(d - slope[1:-1]).max(axis=0)
        scale = np.abs(slope).max(axis=0)
        sel = (mb.frequencies_hz < 15.0) & (kinds == kind)
        assert sel.sum() >= 2 and np.all(err[sel] <= 0.01 * scale[sel])


def _paper_train():
    return ml.train_axles(6)  # 6 cars of 22.5 m, 2s = 15.6 m, 2d = 2.5 m, 4 x 132 kN each


def test_static_deflection_of_each_span_under_the_parked_train(model):
    # The train parked at the worst position (first axle from 0 to L + train length in 5 cm steps)
    # from the frame's exact influence lines; checked against direct static solves at that
    # position (superposition, 1e-9). The paper's dynamic maxima at 80 km/h are 1.75 mm (side) and
    # 1.02 mm (middle); the static ones are reported in docs/bridge.md.
    off, P = _paper_train()
    env = bridge.static_deflection(model.frame, off, P)
    d = env["max_deflection_m"] * 1e3
    print(f"\nstatic max deflection (mm): side {d[0]:.3f} / middle {d[1]:.3f} / side {d[2]:.3f}, "
          f"first axle at {env['first_axle_x_m']} m")
    assert d[0] == pytest.approx(d[2], rel=1e-3)  # symmetric bridge, symmetric train
    assert d[0] > d[1] > 0
    # the numbers docs/validation.md §2 and docs/bridge.md print: a model result with no reference,
    # held to the printed digits (half a unit of the last one); the model's axles (2 × 69.64 kN,
    # tests/python/test_vehicle.py) scale them linearly (a static, linear response)
    assert d[0] == pytest.approx(1.582, abs=5e-4) and d[1] == pytest.approx(0.636, abs=5e-4)
    axle = 2 * (40990 / 8 + 4360 / 4 + 1770 / 2) * 9.81
    assert d[0] * axle / 132e3 == pytest.approx(1.670, abs=5e-4)
    assert d[1] * axle / 132e3 == pytest.approx(0.671, abs=5e-4)
    assert model.frame.dofs == 588  # the frame's DOF count (§2, the modal vs full FE row)
    for r, x0 in enumerate(env["first_axle_x_m"]):
        xs = x0 - off
        on = (xs >= 0) & (xs <= model.frame.length)
        infl = model.frame.deflection_influence([float(env["record_x_m"][r])], 0.0,
                                                [float(v) for v in xs[on]], 0.0)
        assert (infl[0] * P[on]).sum() == pytest.approx(env["max_deflection_m"][r], rel=1e-9)


def _lowpass30(a, dt):
    from scipy import signal

    b, c = signal.butter(4, 30.0, fs=1.0 / dt)
    return signal.filtfilt(b, c, a, axis=0)


@pytest.mark.slow
@pytest.mark.validation
def test_modal_model_converges_to_the_full_fe_run_under_the_train(model):
    # The bench problem: six cars of four 132 kN axles at 80 km/h over the case bridge, first axle
    # 1 m before the deck. Full FE: C = αM + βK, Newmark (γ = 1/2, β = 1/4, dt = 1 ms). Modal: the
    # same Newmark per mode with ξ_n = α/(2ω_n) + βω_n/2, all modes below a cut-off. With every mode
    # the two are one computation, so the differences are the truncation. Bounds (issue): mid-span
    # deflection within 1 %, deck acceleration within 5 % — the acceleration up to 30 Hz (EN 1990
    # A2.4.4.2.1): the unfiltered peaks are the high-frequency transients of each axle's force step
    # onto the deck, which only the complete mode set reproduces.
    off, P = _paper_train()
    v = 80 / 3.6
    alpha, beta = model.rayleigh
    rec = [13.5, 40.5, 67.5]
    fe = bridge.moving_load_frame(model.frame, axle_offsets_m=off, axle_loads_n=P, speed_m_s=v,
                                  rayleigh_alpha=alpha, rayleigh_beta=beta, x_start_m=-1.0,
                                  record_x_m=rec)
    fe30 = np.abs(_lowpass30(fe.acceleration, 1e-3)).max(axis=0)
    fed = fe.deflection.max(axis=0)
    print(f"\nFE: {fe.dofs} DOFs, {fe.steps} steps, {fe.wall_s:.3f} s; max deflection (mm) "
          f"{np.round(fed * 1e3, 4)}; max |a| (m/s²) {np.round(np.abs(fe.acceleration).max(axis=0), 4)}"
          f", 30 Hz {np.round(fe30, 4)}")
    errs = {}
    for fc in (10, 20, 30, 40, 60, 100, 200):
        modes = _core.solve_modes(model.frame, 0, float(fc))
        xi = _core.rayleigh_modal_ratios(alpha, beta, modes.frequencies_hz)
        mb = _core.make_modal_bridge(model.frame, modes, xi)
        mo = bridge.moving_load_modal(mb, axle_offsets_m=off, axle_loads_n=P, speed_m_s=v,
                                      x_start_m=-1.0, record_x_m=rec)
        ed = np.abs(mo.deflection.max(axis=0) / fed - 1).max()
        ea = np.abs(np.abs(mo.acceleration).max(axis=0) / np.abs(fe.acceleration).max(axis=0) - 1).max()
        e30 = np.abs(np.abs(_lowpass30(mo.acceleration, 1e-3)).max(axis=0) / fe30 - 1).max()
        errs[fc] = (ed, ea, e30)
        print(f"modes <= {fc:3d} Hz: {mb.modes:3d} modes; peak errors deflection {ed:.2e}, "
              f"acceleration {ea:.2e}, 30 Hz acceleration {e30:.2e}; {mo.wall_s:.3f} s")
    assert errs[40][0] < 0.01 and errs[60][0] < 0.01
    assert errs[40][2] < 0.05 and errs[60][2] < 0.05
    # ... and not with the modes to 20 Hz (docs/validation.md §2: "met from 40 Hz"): there the
    # deflection misses the 1 % (measured 1.4 %), and both errors shrink from 20 to 40 Hz
    assert errs[20][0] > 0.01
    assert errs[40][0] < errs[20][0] and errs[40][2] < errs[20][2]
    # With every mode the modal run is the FE run in other coordinates. Shown with α only (β = 0):
    # with β the highest modes are overdamped (ξ > 1), which a ModalBridge does not accept.
    fe0 = bridge.moving_load_frame(model.frame, axle_offsets_m=off, axle_loads_n=P, speed_m_s=v,
                                   rayleigh_alpha=alpha, rayleigh_beta=0.0, x_start_m=-1.0,
                                   record_x_m=rec)
    modes = _core.solve_modes(model.frame, model.frame.dofs, 0.0)
    mb = _core.make_modal_bridge(model.frame, modes,
                                 _core.rayleigh_modal_ratios(alpha, 0.0, modes.frequencies_hz))
    mo = bridge.moving_load_modal(mb, axle_offsets_m=off, axle_loads_n=P, speed_m_s=v,
                                  x_start_m=-1.0, record_x_m=rec)
    ed = np.abs(mo.deflection - fe0.deflection).max() / fe0.deflection.max()
    ea = np.abs(mo.acceleration - fe0.acceleration).max() / np.abs(fe0.acceleration).max()
    print(f"all {mb.modes} modes (beta = 0): max differences {ed:.1e} (deflection), {ea:.1e} "
          "(acceleration) of the peaks")
    assert ed < 1e-7 and ea < 1e-7  # round-off (measured 3e-9, 1e-9)


# ------------------------------------------------------------------------------------------------
# independent check: OpenSeesPy


def _opensees_frequencies(bridge_obj, n):
    """The same frame in OpenSeesPy: elasticBeamColumn (-cMass) on the same nodes, the bearing
    offsets as rigidLink('beam'), bearings and foundations as zeroLength elements of Elastic
    materials, eigen by ARPACK (shift-invert Lanczos on the banded system)."""
    ops = pytest.importorskip("openseespy.opensees")
    spec, _ = bridge.parse_frame_spec(bridge_obj)
    fr = _core.FrameBridge(spec)
    pos = np.asarray(fr.node_positions)
    pier = np.asarray(fr.node_is_pier)
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for i, p in enumerate(pos):
        ops.node(i + 1, *map(float, p))
    g = spec.girder
    mg, pg = g.mass + g.added_mass, g.polar_mass + g.added_polar_mass
    # OpenSees' consistent mass gives the torsional inertia ρ·J/A per length: choose J' with
    # m·J'/A = polar mass and G' = G·J/J' so that G'J' = GJ.
    Jg = pg * g.A / mg
    ops.geomTransf("Linear", 1, 0.0, 0.0, 1.0)  # girder: local z = global z
    ops.geomTransf("Linear", 2, 1.0, 0.0, 0.0)  # piers (bottom to top): local z = global x
    gn = list(fr.girder_nodes)
    tag = 1
    for a, b in zip(gn[:-1], gn[1:]):
        ops.element("elasticBeamColumn", tag, a + 1, b + 1, g.A, g.E, g.G * g.J / Jg, Jg, g.Iy, g.Iz,
                    1, "-mass", mg, "-cMass")
        tag += 1
    next_node = len(pos) + 1
    pier_top = {}
    for s, sup in enumerate(spec.supports):
        xs = fr.support_x[s]
        if sup.has_pier:
            ids = [i for i in range(len(pos)) if pier[i] and abs(pos[i, 0] - xs) < 1e-9]
            ids.sort(key=lambda i: pos[i, 2])  # base first
            p = sup.pier
            A = p.width_x * p.width_y
            a_, b_ = max(p.width_x, p.width_y), min(p.width_x, p.width_y)
            J = a_ * b_ ** 3 * (1 / 3 - 0.21 * (b_ / a_) * (1 - (b_ / a_) ** 4 / 12))
            Iz = p.width_x * p.width_y ** 3 / 12
            Iy = p.width_y * p.width_x ** 3 / 12
            m, pm = p.density * A, p.density * A * (p.width_x ** 2 + p.width_y ** 2) / 12
            Jp = pm * A / m
            for a, b in zip(ids[:-1], ids[1:]):
                ops.element("elasticBeamColumn", tag, a + 1, b + 1, A, p.E, p.G * J / Jp, Jp, Iy, Iz, 2,
                            "-mass", m, "-cMass")
                tag += 1
            pier_top[s] = ids[-1]
            ground = next_node
            next_node += 1
            ops.node(ground, *map(float, pos[ids[0]]))
            ops.fix(ground, 1, 1, 1, 1, 1, 1)
            _zero_length(ops, tag, ground, ids[0] + 1, sup.foundation)
            tag += 1
    for s, sup in enumerate(spec.supports):
        xs = fr.support_x[s]
        gnode = gn[int(np.argmin(np.abs(np.asarray(fr.girder_x) - xs)))]
        for b in sup.bearings:
            top = next_node
            bot = next_node + 1
            next_node += 2
            at = (float(pos[gnode, 0]), b.y, -spec.bearing_depth)
            ops.node(top, *at)
            ops.node(bot, *at)
            ops.rigidLink("beam", gnode + 1, top)
            if sup.has_pier:
                ops.rigidLink("beam", pier_top[s] + 1, bot)
            else:
                ops.fix(bot, 1, 1, 1, 1, 1, 1)
            _zero_length(ops, tag, bot, top, b.stiffness)
            tag += 1
    ops.constraints("Transformation")
    ops.numberer("RCM")
    lam = ops.eigen("-genBandArpack", n)  # (-fullGenLapack returns spurious complex pairs here)
    ops.wipe()
    return np.sqrt(np.asarray(lam)) / (2 * np.pi)


def _zero_length(ops, tag, i, j, k6):
    dirs, mats = [], []
    for c, k in enumerate(k6):
        if k == 0:
            continue
        if math.isinf(k):
            raise NotImplementedError("rigid components: not in the case file")
        ops.uniaxialMaterial("Elastic", 1000 * tag + c, float(k))
        dirs.append(c + 1)
        mats.append(1000 * tag + c)
    ops.element("zeroLength", tag, i, j, "-mat", *mats, "-dir", *dirs)


@pytest.mark.validation
def test_case_frequencies_agree_with_opensees(case, model):
    # The same nodes, elements, masses, rigid links and springs built in OpenSees (elasticBeamColumn
    # with -cMass has the same Hermite stiffness and consistent mass; its torsional inertia ρJ/A is
    # matched by choosing J' and G' with G'J' = GJ): the two programs solve the same discrete
    # problem, so the lowest 10 frequencies agree to round-off. Tolerance per mode: either
    # program's eigenvalue λ_i is that of K + δK, M + δM with ‖δK‖ ≲ a few ε‖K‖ (backward-stable
    # assembly, factorisation and Lanczos; Wilkinson), i.e. |δλ_i| ≲ 2ε·λ_max each, λ_max the
    # frame's largest eigenvalue; the difference of the two is twice that and a frequency's relative
    # error half its eigenvalue's: |Δf_i/f_i| ≤ 4ε·(f_max/f_i)² = 6e-7 (mode 1, 2.59 Hz against
    # f_max = 69.7 kHz) … 2e-8 (mode 10). Measured: ≤ 6.7e-10 (docs/validation.md §2).
    f_os = _opensees_frequencies(case, 10)
    f = model.modal.frequencies_hz[:10]
    rel = np.abs(f / f_os - 1)
    K, M = (a.toarray() if hasattr(a, "toarray") else np.asarray(a)
            for a in (model.frame.stiffness, model.frame.mass))
    f_max = math.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True, subset_by_index=[K.shape[0] - 1] * 2)[0]) / (2 * np.pi)
    tol = 4 * np.finfo(float).eps * (f_max / f) ** 2
    print("\n" + "\n".join(f"{i + 1:2d} {a:9.5f} {b:9.5f} {r:.1e} (tolerance {t:.1e}) {k}" for i, (a, b, r, t, k) in
                           enumerate(zip(f, f_os, rel, tol, model.modal.kinds))))
    assert f_max > 1e4 and np.all(rel <= tol)


# ------------------------------------------------------------------------------------------------
# mode sets: export, import, external sets


@pytest.mark.parametrize("suffix", [".csv", ".json"])
def test_written_mode_set_reads_back_to_the_same_model_and_response(model, tmp_path, suffix):
    p = bridge.write_modes(model.modal, tmp_path / f"modes{suffix}")
    back = bridge.read_modes(p)
    a = model.modal
    for name in ("frequencies_hz", "damping_ratios", "x", "w", "v", "theta", "w_slope", "v_slope"):
        assert np.array_equal(getattr(back, name), getattr(a, name)), name  # repr: 17 digits
    assert back.kinds == a.kinds
    # the same response under the train (modal run), and through load_bridge of a "modes" object
    off, P = _paper_train()
    kw = dict(axle_offsets_m=off, axle_loads_n=P, speed_m_s=80 / 3.6, x_start_m=-1.0,
              record_x_m=[13.5, 40.5, 67.5], load_y_m=2.05)
    r1 = bridge.moving_load_modal(a, **kw)
    r2 = bridge.moving_load_modal(bridge.load_bridge({"bridge": {"model": "modes", "file": str(p)}}), **kw)
    assert np.array_equal(r1.deflection, r2.deflection)
    assert np.array_equal(r1.acceleration, r2.acceleration)


@pytest.mark.validation
def test_imported_analytic_modes_reproduce_frybas_series(tmp_path):
    # An "external" mode set: the exact modes of a simply supported beam, φ_n = √(2/(mL))·sin(nπx/L),
    # ω_n = (nπ/L)²√(EI/m), written by hand in the CSV format without damping ratios (ξ from a
    # damping object). The modal moving-force run on them must equal Frýba's closed-form series with
    # the same modes (Frýba 1999 §1): both solve the same uncoupled modal equations, Newmark at
    # dt = T_min/200 against the exact solution: 0.2 % of the peak.
    L, m, EI, nm = 25.0, 1.0e4, 8.0e9, 6
    x = np.linspace(0, L, 101)
    rows = ["# analytic simply supported beam", "mode,frequency_hz,damping_ratio,kind,x_m,w,v,theta,modal_mass"]
    for n in range(1, nm + 1):
        f = (n * np.pi / L) ** 2 * np.sqrt(EI / m) / (2 * np.pi)
        for xi in x:
            # unnormalised shapes sin(nπx/L) with modal mass mL/2: the reader divides by √(mL/2)
            rows.append(f"{n},{float(f)!r},,vertical,{float(xi)!r},{float(np.sin(n * np.pi * xi / L))!r},"
                        f"0,0,{m * L / 2!r}")
    p = tmp_path / "ss.csv"
    p.write_text("\n".join(rows) + "\n")
    f1, f2 = (n * n * np.pi / (2 * L * L) * np.sqrt(EI / m) for n in (1, 2))
    mb = bridge.load_bridge({"model": "modes", "file": str(p),
                             "damping": {"rayleigh": {"f1_hz": f1, "f2_hz": f2, "xi1": 0.02}}})
    assert mb.modes == nm and mb.damping_ratios[:2] == pytest.approx([0.02, 0.02], rel=1e-12)
    assert mb.w[50, 0] == pytest.approx(np.sqrt(2 / (m * L)), rel=1e-12)
    alpha, beta = ml.rayleigh(f1, f2, 0.02)
    v, P = 30.0, 1e5
    dt = 1 / mb.frequencies_hz[-1] / 200
    res = bridge.moving_load_modal(mb, axle_offsets_m=[0.0], axle_loads_n=[P], speed_m_s=v,
                                   record_x_m=[L / 2], dt_s=dt, t_end_s=L / v + 1 / f1)
    ref, _ = ml.fryba_midspan(span_m=L, EI_nm2=EI, mass_kg_per_m=m, axle_offsets_m=[0.0],
                              axle_loads_n=[P], speed_m_s=v, times_s=res.time, modes=nm,
                              rayleigh_alpha=alpha, rayleigh_beta=beta)
    err = np.abs(res.deflection[:, 0] - ref).max() / np.abs(ref).max()
    print(f"\nimported analytic modes vs Frýba: max error {err:.2e} of the peak")
    assert err < 2e-3


def test_load_bridge_accepts_objects_case_files_and_references(case, tmp_path):
    mb = bridge.load_bridge(CASE)
    assert isinstance(mb, _core.ModalBridge)
    mb2 = bridge.load_bridge({"bridge": case})
    mb3 = bridge.load_bridge(case)
    c = tmp_path / "case.json"
    (tmp_path / "b.json").write_text(CASE.read_text())
    c.write_text(json.dumps({"bridge": "b.json", "speed_kmh": 80}))
    mb4 = bridge.load_bridge(c)
    c.write_text(json.dumps({"bridge": {"file": "b.json"}}))
    mb5 = bridge.load_bridge(c)
    for other in (mb2, mb3, mb4, mb5):
        assert np.array_equal(other.frequencies_hz, mb.frequencies_hz)
        assert np.array_equal(other.w, mb.w)
    # the deck interpolation the track uses: at a node it is the nodal value
    assert np.allclose(mb.vertical_at(27.0, 2.05), mb.w[27] + 2.05 * mb.theta[27])
    assert np.allclose(mb.lateral_at(13.0, 1.25), mb.v[13] - 1.25 * mb.theta[13])


def test_modal_bridge_fields_are_arrays_with_checked_shapes():
    mb = _core.ModalBridge()
    mb.frequencies_hz = [3.0, 7.0]
    mb.damping_ratios = np.array([0.02, 0.02])
    mb.x = np.array([0.0, 10.0, 20.0])
    mb.w = np.ones((3, 2))
    mb.v = np.zeros((3, 2))
    mb.theta = np.zeros((3, 2))
    mb.validate()
    assert mb.w.shape == (3, 2) and mb.w.dtype == np.float64
    with pytest.raises(ValueError, match="read-only"):
        mb.w[0, 0] = 2.0  # getters are copies: assign whole arrays
    with pytest.raises(ValueError, match="^w: must be a 2-D array"):
        mb.w = np.ones(3)
    mb.theta = np.zeros((2, 2))
    with pytest.raises(ValueError, match="^theta: must be"):
        mb.validate()
    # an unvalidated mode set is not read past its buffers: the interpolation checks the shape
    with pytest.raises(ValueError, match=r"^theta: must be \(stations, modes\) = \(3, >= 1\), got \(2, 2\)"):
        mb.vertical_at(5.0)
    mb.theta = np.zeros((3, 2))
    with pytest.raises(ValueError, match="^x: must lie on the deck"):
        mb.vertical_at(25.0)


# ------------------------------------------------------------------------------------------------
# the command


def test_tblad_modes_prints_the_table_and_writes_plots(tmp_path, capsys):
    from tblad.cli import main

    assert main(["modes", str(CASE), "--out", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    rows = out["modes"]
    assert rows[1]["frequency_hz"] == pytest.approx(4.64, rel=1e-4) and rows[1]["kind"] == "vertical"
    assert rows[2]["frequency_hz"] == pytest.approx(5.82, rel=1e-4)
    assert {"mode", "frequency_hz", "kind", "damping_ratio"} <= set(rows[0])
    assert out["rayleigh_alpha_1_s"] == pytest.approx(0.6489, abs=5e-5)
    pngs = sorted(tmp_path.glob("mode_*.png"))
    assert len(pngs) == len(rows) and pngs[0].stat().st_size > 1000
    assert bridge.read_modes(tmp_path / "modes.csv").modes == len(rows)
    assert main(["modes", str(CASE), "--out", str(tmp_path / "t")]) == 0
    text = capsys.readouterr().out
    assert "4.640" in text and "vertical" in text
    assert main(["modes", str(tmp_path / "missing.json")]) == 1


# ------------------------------------------------------------------------------------------------
# bad input


def _bad(case, path, value):
    c = copy.deepcopy(case)
    o = c
    for k in path[:-1]:
        o = o[k]
    if value is KeyError:
        del o[path[-1]]
    else:
        o[path[-1]] = value
    return c


@pytest.mark.parametrize("path,value,field", [
    (("girder", "Iy_m4"), -1.0, "bridge.girder.Iy_m4"),
    (("girder", "Izz_m4"), 1.0, r"bridge\.girder: unknown field\(s\) \['Izz_m4'\] \(did you mean 'Iz_m4'\?\)"),
    (("girder", "E_pa"), KeyError, "bridge.girder.E_pa"),
    (("spans_m",), [27, 0, 27], r"bridge.spans_m\[1\]"),
    (("supports",), [], "bridge.supports"),
    (("supports", 1, "bearings", 0, "type"), "pot", r"bridge.supports\[1\].bearings\[0\].type"),
    (("supports", 1, "pier"), "column", r"bridge.supports\[1\].pier"),
    (("supports", 1, "foundation"), "raft", r"bridge.supports\[1\].foundation"),
    (("bearing_types", "fixed", "kz_n_per_m"), -5.0, "bridge.bearing_types.fixed.kz_n_per_m"),
    (("bearing_types", "fixed", "kz_n_per_m"), KeyError, "bridge.bearing_types.fixed.kz_n_per_m"),
    (("piers", "pier", "width_y_m"), 0.0, "bridge.piers.pier.width_y_m"),
    (("damping",), {"ratio": 0.02, "ratios": [0.02]}, "bridge.damping"),
    (("damping", "rayleigh", "f2_hz"), 4.0, "bridge.damping.rayleigh"),
    (("modes",), {"count": -2}, "bridge.modes.count"),
    (("mass_matrix",), "diagonal", "bridge.mass_matrix"),
])
def test_bad_case_input_names_the_field(case, path, value, field):
    with pytest.raises(ValueError, match=f"^{field}"):
        bridge.build({"bridge": _bad(case, path, value)})


def test_an_unrestrained_bridge_is_refused_naming_the_motion(case):
    c = _bad(case, ("bearing_types", "fixed", "kx_n_per_m"), 0.0)
    with pytest.raises(ValueError, match="^supports: the bridge is not restrained.*longitudinal"):
        bridge.build(c)


def test_bad_mode_files_name_the_problem(tmp_path, model):
    p = bridge.write_modes(model.modal, tmp_path / "m.csv")
    lines = p.read_text().splitlines()
    (tmp_path / "h.csv").write_text("\n".join(["mode,f,x"] + lines[3:]))
    with pytest.raises(ValueError, match="header must start with"):
        bridge.read_modes(tmp_path / "h.csv")
    # mode 2 on different stations than mode 1
    bad = [ln for ln in lines if not ln.startswith("2,")] + [
        ln.replace(",0.0,", ",0.5,", 1) for ln in lines if ln.startswith("2,")]
    (tmp_path / "s.csv").write_text("\n".join(bad))
    with pytest.raises(ValueError, match="mode 2: x_m must list the same stations"):
        bridge.read_modes(tmp_path / "s.csv")
    # no damping ratios and no damping object
    nod = [",".join(c if i != 2 or not ln[0].isdigit() else "" for i, c in enumerate(ln.split(",")))
           for ln in lines]
    (tmp_path / "d.csv").write_text("\n".join(nod))
    with pytest.raises(ValueError, match="have no damping_ratio"):
        bridge.read_modes(tmp_path / "d.csv")
    assert bridge.read_modes(tmp_path / "d.csv", damping={"ratio": 0.03}).damping_ratios[0] == 0.03
    (tmp_path / "m.txt").write_text("x")
    with pytest.raises(ValueError, match="are .csv or .json"):
        bridge.read_modes(tmp_path / "m.txt")
    with pytest.raises(FileNotFoundError):
        bridge.read_modes(tmp_path / "none.csv")
