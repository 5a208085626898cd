"""Tests written for the mutants that survived the Python mutation sample (docs/mutation.md,
"Python"; tools/mutate_python.py). Each names the mutant it kills, the formula or rule it checks and
why its tolerance is what it is; none holds a number copied from a run.
"""
import math

import numpy as np
import pytest

from tblad import bridge
from tblad import evaluation as ev
from tblad import levels as lv
from tblad import moving_load as ml
from tblad import track as T
from tblad import vehicle as V
from tblad.irregularity import psd


# ------------------------------------------------------------------------------------------------
# moving_load / bridge: what a moving-load result reports besides the response
# ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("spans", [[10.0], [10.0, 12.0]])
def test_moving_load_result_counts_the_beams_dofs_and_times_its_run(spans):
    """moving_load.run's ``dofs`` and ``wall_s`` (mutant: wall_s=None). A continuous Euler beam of
    n elements (0.5 m) has n + 1 nodes with deflection and rotation each, less one deflection per
    support (len(spans) + 1): dofs = 2(n + 1) − (len(spans) + 1), exact (a count). The wall time is
    a measured duration: finite and ≥ 0. Steps: one per dt from t = 0 to the end time."""
    r = ml.run(spans_m=spans, EI_nm2=1e9, mass_kg_per_m=1e4, axle_offsets_m=[0.0], axle_loads_n=[1e5],
               speed_m_s=20.0, element_length_m=0.5)
    n = round(sum(spans) / 0.5)
    assert r.dofs == 2 * (n + 1) - (len(spans) + 1)
    assert isinstance(r.wall_s, float) and math.isfinite(r.wall_s) and r.wall_s >= 0.0
    assert r.steps == r.time.size - 1


def _simply_supported_modes(tmp_path, nm=6, L=25.0, m=1.0e4, EI=8.0e9):
    """The exact modes of a simply supported beam written in the CSV mode-set format: φ_n =
    sin(nπx/L) with modal mass mL/2 (the reader normalises to √(2/(mL))·sin), f_n = (nπ/L)²√(EI/m)/2π."""
    x = np.linspace(0.0, L, 51)
    f = [(n * np.pi / L) ** 2 * np.sqrt(EI / m) / (2 * np.pi) for n in range(1, nm + 1)]
    rows = ["mode,frequency_hz,damping_ratio,kind,x_m,w,v,theta,modal_mass"]
    for n in range(1, nm + 1):
        for xi in x:
            rows.append(f"{n},{float(f[n - 1])!r},,vertical,{float(xi)!r},"
                        f"{float(np.sin(n * np.pi * xi / L))!r},0,0,{m * L / 2!r}")
    p = tmp_path / "ss.csv"
    p.write_text("\n".join(rows) + "\n")
    return p, x, np.array(f), L, m


@pytest.mark.parametrize("sel,kept", [({"count": 3}, 3), ("between 4 and 5", 4),
                                      ("count 2 and max 4-5", 2)])
def test_mode_selection_keeps_the_lowest_modes_whole(tmp_path, sel, kept):
    """bridge.build of a ``"modes"`` bridge with ``"modes": {count, max_frequency_hz}`` (bridge._subset;
    mutant: x dropped, no test called it). The kept modes are the lowest ones, each with its own
    frequency (f_n above), damping ratio and shape φ_n = √(2/(mL))·sin(nπx/L) at the same stations:
    1e-12 relative (17-digit CSV values; the reader's normalisation is one division)."""
    p, x, f, L, m = _simply_supported_modes(tmp_path)
    if sel == "between 4 and 5":
        sel = {"max_frequency_hz": float(np.sqrt(f[3] * f[4]))}
    elif sel == "count 2 and max 4-5":
        sel = {"count": 2, "max_frequency_hz": float(np.sqrt(f[3] * f[4]))}
    mb = bridge.build({"model": "modes", "file": str(p), "damping": {"ratio": 0.02}, "modes": sel}).modal
    assert mb.modes == kept
    assert np.allclose(mb.frequencies_hz, f[:kept], rtol=1e-12, atol=0)
    assert np.array_equal(mb.damping_ratios, np.full(kept, 0.02))
    assert np.array_equal(mb.x, x)
    phi = np.sqrt(2 / (m * L)) * np.sin(np.outer(x, np.arange(1, kept + 1)) * np.pi / L)
    assert mb.w.shape == (x.size, kept)
    assert np.allclose(mb.w, phi, rtol=0, atol=1e-12 * np.sqrt(2 / (m * L)))
    assert mb.kinds == ["vertical"] * kept
    # the modal moving-load run reports one oscillator per kept mode (mutant: dofs=None)
    r = bridge.moving_load_modal(mb, axle_offsets_m=[0.0], axle_loads_n=[1e5], speed_m_s=30.0,
                                 record_x_m=[L / 2], dt_s=1e-3)
    assert r.dofs == kept


# ------------------------------------------------------------------------------------------------
# evaluation: the verdict without a value, where the deck's peak is
# ------------------------------------------------------------------------------------------------
def _synthetic_run(fs=1000.0, nt=4000, deck=None, zone_cars=(0, 1)):
    """Two cars of 8 wheels at rest loads, quiet car bodies; the wheels of the cars in ``zone_cars``
    are in the evaluation zone from 0.5 s to 3.5 s."""
    t = np.arange(nt) / fs
    nw = 16
    P0 = np.full(nw, 60e3)
    zone = np.zeros((nt, nw), bool)
    for c in zone_cars:
        zone[500:3500, 8 * c:8 * (c + 1)] = True
    quiet = np.zeros((nt, 2))
    return t, ev.evaluate_run(t=t, carbody_vertical=quiet, carbody_lateral=quiet,
                              car_window=np.ones((nt, 2), bool), wheel_P=np.tile(P0, (nt, 1)),
                              wheel_Q=np.zeros((nt, nw)), static_P=P0, wheel_zone=zone, speed_m_s=20.0,
                              wheels_per_car=8, deck=deck or {"span": np.zeros(nt)},
                              deck_window=np.ones(nt, bool), deck_frequencies_hz=[4.6, 5.8, 8.2],
                              track_kind="ladder")


def test_a_car_never_in_the_zone_has_no_safety_value_and_no_verdict():
    """evaluation._verdict (mutant: ``value is None and limit is None``): Evaluation.passed is None
    without a value (its docstring). Car 1's wheels never enter the zone, so per_car_max gives it
    no value; car 0, in the zone at rest loads, has Q/P = 0 and ΔP/P = 0 (exact), within the limits."""
    _t, out = _synthetic_run(zone_cars=(0,))
    cars = out["safety"]["cars"]
    for key in ("gbt5599_derailment_quotient", "gbt5599_wheel_load_reduction", "en14363_yq_2m"):
        assert cars[1][key]["value"] is None and cars[1][key]["passed"] is None, key
        assert cars[1][key]["limit"] is not None, key
    assert cars[0]["gbt5599_derailment_quotient"]["value"] == 0.0
    assert cars[0]["gbt5599_wheel_load_reduction"]["value"] == 0.0
    assert cars[0]["gbt5599_derailment_quotient"]["passed"] is True
    assert out["safety"]["max"]["gbt5599_derailment_quotient"]["car"] == 0


def test_deck_peak_reports_when_it_occurs_and_how_it_was_filtered():
    """evaluate_run's EN 1990 deck evaluation (mutant: its note dropped, the ``where`` dict taking
    its place). A 6 Hz burst A·exp(−((t − t0)/0.3)²)·cos(2π·6(t − t0)) has its largest |a| at t0;
    the zero-phase low-pass at f_cut = max(30, 1.5·4.6, 8.2) = 30 Hz keeps it there (no phase
    shift; gain 1 − 1e-4 at 6 Hz): t_s within one sample of t0, the peak A to 1e-3. The note
    names the cut-off; ``where`` gives f_cut_hz."""
    fs, t0, A = 1000.0, 2.0, 0.7
    t = np.arange(4000) / fs
    a = A * np.exp(-((t - t0) / 0.3) ** 2) * np.cos(2 * np.pi * 6.0 * (t - t0))
    _t, out = _synthetic_run(deck={"span": a})
    d = out["deck"]["span"]
    assert d["value"] == pytest.approx(A, rel=1e-3)
    assert isinstance(d["note"], str) and "30 Hz" in d["note"]
    assert d["where"]["t_s"] == pytest.approx(t0, abs=1.0 / fs)
    assert d["where"]["f_cut_hz"] == 30.0 and out["deck"]["f_cut_hz"] == 30.0


# ------------------------------------------------------------------------------------------------
# irregularity PSDs: double precision whatever the input's type
# ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("spectrum", [lambda: psd.FRAPsd("vertical", 6), lambda: psd.sato_spectra()["vertical"],
                                      lambda: psd.german_spectra("low")["vertical"]])
def test_psd_is_evaluated_in_double_precision_for_float32_input(spectrum):
    """psd._omega_array converts Ω to float64 (mutant: dtype dropped, a float32 Ω then evaluated in
    float32). S(Ω) of float32 values equals S of the same values as float64 exactly (the same
    float64 arithmetic); evaluated in float32 it would differ by ~1e-7 relative."""
    p = spectrum()
    w32 = np.geomspace(0.08, 6.0, 25).astype(np.float32)
    s = p(w32)
    assert s.dtype == np.float64
    assert np.array_equal(s, p(w32.astype(np.float64)))


# ------------------------------------------------------------------------------------------------
# names and messages (vehicle, track, levels)
# ------------------------------------------------------------------------------------------------
def test_vehicle_spec_default_names():
    """vehicle.vehicle_spec: a two-bogie car without a name is "car" (mutant: the default dropped,
    giving "None"); a spring without a name keeps the empty name (mutant: ``sp.get("")``)."""
    assert V.vehicle_spec({"parameters": {}}).name == "car"
    assert V.vehicle_spec({"name": "m", "parameters": {}}).name == "m"
    spec = V.vehicle_spec({"bodies": [{"name": "body", "mass_kg": 1000.0, "inertia_kgm2": [1.0, 1.0, 1.0],
                                       "cg_m": [0.0, 0.0, 1.0], "dofs": ["z"]}],
                           "springs": [{"body_a": "body", "at_m": [0.0, 0.0, 0.5],
                                        "stiffness_n_per_m": [0.0, 0.0, 1e6]}]})
    assert spec.name == "vehicle"
    assert [s.name for s in spec.springs] == [""]


def test_unknown_key_in_the_ladder_beam_names_its_place():
    """track.spec_from_definition: an unknown key under ladder.beam is reported at
    ``track.ladder.beam`` (mutant: the place passed as None)."""
    with pytest.raises(ValueError, match=r"^track\.ladder\.beam: unknown field\(s\) \['bogus'\]"):
        T.spec_from_definition({"type": "ladder", "ladder": {"beam": {"bogus": 1}}})


def test_unresolved_upper_frequency_message_says_which_edge():
    """levels.overall_level: f_hi at or above 0.45·fs is refused naming the upper −3 dB frequency
    (mutant: that text replaced by None)."""
    with pytest.raises(ValueError, match=r"^f_hi: 45 Hz puts the upper −3 dB frequency at 45 Hz"):
        lv.overall_level(np.zeros(1000), 100.0, 1.0, 45.0)


# ------------------------------------------------------------------------------------------------
# bridge.box_girder_section: no test called it (the seed-2 sample's ten "no tests" mutants)
# ------------------------------------------------------------------------------------------------
def _rect(w, h, z0, y0=0.0):
    """A w × h rectangle (y width, z height) from z0 up, centred on y0: area, z centroid, its own
    second moments about its centroid (Iy = w·h³/12 about the horizontal axis, Iz = h·w³/12)."""
    return w * h, z0 + h / 2, w * h ** 3 / 12, h * w ** 3 / 12, y0


def test_box_girder_section_equals_solid_rectangles_less_the_void():
    """bridge.box_girder_section against an independent decomposition: the top slab (full width B)
    plus a solid b-wide rectangle from the soffit to the top slab, less the cell's void
    (b − 2·t_w wide, between the slabs). Composite section by the parallel-axis rule; exact to
    round-off (1e-12 relative). The mass per metre and the polar mass follow as ρA and ρ(Iy + Iz)."""
    H, B, tt, b, tb, tw, rho = 2.2, 9.0, 0.25, 5.0, 0.22, 0.4, 2600.0
    s = bridge.box_girder_section(depth_m=H, top_width_m=B, top_thickness_m=tt, bottom_width_m=b,
                                  bottom_thickness_m=tb, web_thickness_m=tw, density_kg_per_m3=rho)
    parts = [(_rect(B, tt, H - tt), 1.0), (_rect(b, H - tt, 0.0), 1.0), (_rect(b - 2 * tw, H - tt - tb, tb), -1.0)]
    A = sum(sg * p[0] for p, sg in parts)
    zc = sum(sg * p[0] * p[1] for p, sg in parts) / A
    Iy = sum(sg * (p[2] + p[0] * (p[1] - zc) ** 2) for p, sg in parts)
    Iz = sum(sg * p[3] for p, sg in parts)  # all centred on y = 0
    assert s["A_m2"] == pytest.approx(A, rel=1e-12)
    assert s["centroid_above_soffit_m"] == pytest.approx(zc, rel=1e-12)
    assert s["Iy_m4"] == pytest.approx(Iy, rel=1e-12)
    assert s["Iz_m4"] == pytest.approx(Iz, rel=1e-12)
    assert s["mass_kg_per_m"] == pytest.approx(rho * A, rel=1e-12)
    assert s["polar_mass_kgm2_per_m"] == pytest.approx(rho * (Iy + Iz), rel=1e-12)


def test_box_girder_torsion_constant_is_bredts_for_a_square_tube():
    """J of a square thin-walled tube without cantilevers (B = b, all walls t): Bredt's
    4A₀²/∮ds/t with the centre-line side a = b − t = H − t is a³·t, exact (the formula's own
    form; the cantilevers' Σ b·t³/3 term is zero when B = b)."""
    t, side = 0.1, 3.0
    s = bridge.box_girder_section(depth_m=side, top_width_m=side, top_thickness_m=t, bottom_width_m=side,
                                  bottom_thickness_m=t, web_thickness_m=t, density_kg_per_m3=2500.0)
    a = side - t
    assert s["J_m4"] == pytest.approx(a ** 3 * t, rel=1e-12)


# ------------------------------------------------------------------------------------------------
# evaluation: gaps the seed-2 sample found (docs/mutation.md, "A second, larger sample")
# ------------------------------------------------------------------------------------------------
def test_sperling_rating_beyond_the_last_grade_is_the_last_grades_label():
    """evaluation._sperling_rating (mutant: the last entry's [2], an IndexError): a Wz above the
    scale's last bound (4.0) is rated with the last grade's label, the scale's worst."""
    assert ev._sperling_rating(4.5) == ev.SPERLING_SCALE[-1][1]
    assert ev._sperling_rating(0.5) == ev.SPERLING_SCALE[0][1]


def test_safety_indices_take_a_scalar_static_load_for_every_wheel():
    """evaluation.safety_indices with P_static a scalar (mutant: the scalar replaced by None, which
    then fails the > 0 check): the same indices as the per-wheel array of that value. ΔP/P =
    (P0 − P)/P0 and Q/P = |Q|/P by hand, exact."""
    P = np.array([[50e3, 60e3], [40e3, 70e3]])
    Q = np.array([[5e3, -6e3], [8e3, 7e3]])
    t = np.array([0.0, 0.001])
    a = ev.safety_indices(P, Q, 60e3, t, wheels_per_car=2)
    b = ev.safety_indices(P, Q, np.array([60e3, 60e3]), t, wheels_per_car=2)
    assert np.array_equal(a.offload, b.offload) and np.array_equal(a.derailment, b.derailment, equal_nan=True)
    assert a.max_offload == pytest.approx((60e3 - 40e3) / 60e3, rel=1e-15)
    assert a.max_derailment == pytest.approx(8e3 / 40e3, rel=1e-15)


def test_a_wheel_in_contact_under_a_small_load_counts_for_q_over_p():
    """evaluation.safety_indices' default contact P > 0 (mutant: P > 1 N): a wheel carrying 0.5 N
    is in contact, so its Q/P = |Q|/P is reported (0.1 N / 0.5 N = 0.2, exact) and no contact
    loss is recorded; one at P = 0 is a loss with Q/P NaN."""
    P = np.array([[0.5, 0.0], [0.5, 0.0]])
    Q = np.array([[0.1, 0.0], [0.1, 0.0]])
    s = ev.safety_indices(P, Q, np.array([1.0, 1.0]), np.array([0.0, 0.001]), wheels_per_car=2)
    assert s.derailment[0, 0] == pytest.approx(0.2, rel=1e-15)
    assert np.isnan(s.derailment[0, 1])
    assert [e.wheel for e in s.contact_loss] == [1]


def test_deck_acceleration_and_offload_errors_name_their_argument_and_unit():
    """The argument checks' messages (mutants: the name or the unit replaced by None): a bad fs_hz
    names `fs_hz` and Hz; a P history with NaN names `P` and N."""
    with pytest.raises(ValueError, match=r"fs_hz: .*Hz"):
        ev.en1990_deck_acceleration(np.zeros(100), -1.0, 30.0)
    with pytest.raises(ValueError, match=r"^P: .*\(N\)"):
        ev.offload_factor(np.array([[np.nan]]), np.array([1.0]))
