"""Tests written for the survivors of the second Python mutation sample (seed 2; docs/mutation.md,
"Python"; tools/mutate_python.py). Each names the mutant(s) it kills, the formula, definition or
rule it checks and why its tolerance is what it is; none holds a number copied from a run.
"""
import itertools
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from tblad import bridge
from tblad import evaluation as ev
from tblad import levels as lv
from tblad import track as T
from tblad import vehicle as V
from tblad.irregularity import psd
from tblad.irregularity import sampling as S


# ------------------------------------------------------------------------------------------------
# levels: the 1/3-octave band's edges (IEC 61260-1, base 10)
# ------------------------------------------------------------------------------------------------
def test_third_octave_filter_is_refused_exactly_when_its_band_edge_reaches_the_limit():
    """levels.third_octave_filter (mutant: 1001 Hz instead of 1000 Hz as the base of the band
    edges). IEC 61260-1, base 10: the band x has the exact mid-band frequency fm = 1000·10^(x/10) Hz
    and the upper edge fm·10^(1/20); a band is refused when that edge is at or above
    NYQUIST_FRACTION·fs. For the 100 Hz band (x = −10) the filter is accepted at fs 1e-4 above the
    edge's limit and refused 1e-4 below it: the margin is far above round-off (1e-16) and far
    below the mutant's shift of the edge (1e-3). The accepted filter's −3 dB points are those edges
    (Butterworth, prewarped: |H| = 1/√2 there to 1e-9, the frequency response's round-off)."""
    fm = 1000.0 * 10.0 ** (-10 / 10.0)
    lo, hi = fm * 10.0 ** (-1 / 20.0), fm * 10.0 ** (1 / 20.0)
    fs_limit = hi / lv.NYQUIST_FRACTION
    sos = lv.third_octave_filter(100.0, fs_limit * (1 + 1e-4))
    with pytest.raises(ValueError, match=r"^fm_hz: 100 Hz puts the band's upper edge at"):
        lv.third_octave_filter(100.0, fs_limit * (1 - 1e-4))
    _w, h = signal.sosfreqz(sos, worN=[lo, hi], fs=fs_limit * (1 + 1e-4))
    assert np.abs(h) == pytest.approx([2 ** -0.5, 2 ** -0.5], abs=1e-9)


# ------------------------------------------------------------------------------------------------
# evaluation: windows, EN 14363's sliding mean, verdicts and input names
# ------------------------------------------------------------------------------------------------
def _run(*, fs=1000.0, nt=4000, car_window=None, zone=None, carbody_vertical=None, wheel_Q=None):
    """One car of 8 wheels at rest loads (60 kN), in the evaluation zone from 0.5 s to 3.5 s."""
    nw = 8
    P0 = np.full(nw, 60e3)
    if zone is None:
        zone = np.zeros((nt, nw), bool)
        zone[500:3500] = True
    quiet = np.zeros((nt, 1))
    return ev.evaluate_run(t=np.arange(nt) / fs,
                           carbody_vertical=quiet if carbody_vertical is None else carbody_vertical,
                           carbody_lateral=quiet,
                           car_window=np.ones((nt, 1), bool) if car_window is None else car_window,
                           wheel_P=np.tile(P0, (nt, 1)),
                           wheel_Q=np.zeros((nt, nw)) if wheel_Q is None else wheel_Q,
                           static_P=P0, wheel_zone=zone, speed_m_s=20.0, wheels_per_car=8,
                           deck={"span": np.zeros(nt)}, deck_window=np.ones(nt, bool),
                           deck_frequencies_hz=[4.6, 5.8, 8.2], track_kind="ladder")


def test_a_cars_window_runs_from_its_first_to_its_last_sample_in_the_zone():
    """evaluation._window (mutant: the last True sample searched in the unreversed mask, which
    gives size − first instead of last + 1: right only for a window placed symmetrically in the
    record). The window is [first True, last True] (its docstring): exact indices. Through
    evaluate_run, ISO 2631-1's a_w of a car in the zone from 0.5 s to 3.0 s (of 4 s) reports
    those times exactly (t = k/fs, the samples' own times)."""
    mask = np.zeros(10, bool)
    mask[[3, 5]] = True
    assert ev._window(mask) == slice(3, 6)
    assert ev._window(np.zeros(10, bool)) is None
    fs, nt = 1000.0, 4000
    cw = np.zeros((nt, 1), bool)
    cw[500:3001] = True
    where = _run(fs=fs, nt=nt, car_window=cw)["carbody"]["cars"][0]["iso2631_wk_rms_vertical"]["where"]
    assert where["t_start_s"] == 500 / fs and where["t_end_s"] == 3000 / fs


def test_en14363_sliding_mean_is_reported_at_the_windows_centre():
    """evaluation.en14363_yq_2m (mutant: the centre index starts + n_win//3). EN 14363's (Y/Q)₂ₘ is
    the mean of Y/Q over a 2 m window; the index returned is the window's centre. For a ratio
    linear in the sample index, r_j = r0 + b·j, the mean over samples s … s + N − 1 is r at
    s + (N − 1)/2 exactly (the mean of an arithmetic sequence); with N odd (2 m at 20 m/s and
    1010 Hz: N = 101) that is the index s + N//2, so mean = r(centre). Tolerance 1e-12 absolute on
    ratios of 0.1–0.5: the cumulative sums' round-off over 2000 samples (~1e-13), against the
    mutant's 17·b = 1.7e-3. Low-pass off (its edge effects would bend the ramp)."""
    fs, v, nt = 1010.0, 20.0, 2000
    j = np.arange(nt)
    r = 0.1 + 2e-4 * j
    Q = np.full((nt, 1), 50e3)
    vals, centre = ev.en14363_yq_2m(r[:, None] * Q, Q, fs, v, lowpass_hz=None)
    n_win = round(ev.EN14363_WINDOW_M * fs / v)
    assert n_win % 2 == 1
    assert centre[0] == n_win // 2  # the first window starts at sample 0
    np.testing.assert_allclose(vals[:, 0], r[centre], rtol=0, atol=1e-12)


def test_evaluate_run_names_a_bad_lateral_force_history():
    """evaluate_run's check of wheel_Q (mutant: its name passed as None): NaN in the lateral wheel
    forces is refused naming ``wheel_Q`` and its unit N."""
    Q = np.zeros((4000, 8))
    Q[10, 3] = np.nan
    with pytest.raises(ValueError, match=r"^wheel_Q: .*\(N\)"):
        _run(wheel_Q=Q)


def test_a_zone_mask_of_numbers_is_read_as_truth_values():
    """evaluate_run's wheel_zone (mutant: np.asarray without dtype=bool): the mask is read as truth
    values whatever its dtype, as after a round trip through a file that stores it as 0.0/1.0;
    the mutant keeps floats, on which ``zone[centre] & isnan(...)`` is a TypeError. Exact: the
    same evaluation as the bool mask. A lateral force pulse (6 kN on wheel 2 for 0.1 s at 2 s)
    gives the indices non-zero values."""
    nt, nw = 4000, 8
    zone = np.zeros((nt, nw), bool)
    zone[500:3500] = True
    Q = np.zeros((nt, nw))
    Q[2000:2100, 2] = 6e3
    a = _run(zone=zone, wheel_Q=Q)["safety"]
    b = _run(zone=zone.astype(float), wheel_Q=Q)["safety"]
    assert a == b
    assert a["cars"][0]["gbt5599_derailment_quotient"]["value"] == pytest.approx(6e3 / 60e3, rel=1e-15)


def test_sperling_verdict_is_the_comparison_with_the_gbt5599_limit():
    """evaluate_run's Sperling verdict (mutant: the limit passed to _verdict as None, so never a
    verdict): ``passed`` is Wz ≤ the last GB/T 5599 grade's bound (3.0). A 2 Hz car-body tone of
    amplitude A gives Wz ∝ A^0.3 (Wz_i = 0.896·(a³F/f)^(1/10)): 0.3 m/s² lies well below the bound
    (Wz ≈ 2.4), 3 m/s² well above (≈ 4.8); the test asserts the comparison, not those values."""
    fs, nt = 1000.0, 4000
    t = np.arange(nt) / fs
    limit = ev.GBT5599_SPERLING_GRADES[-1][0]
    verdicts = []
    for A in (0.3, 3.0):
        e = _run(carbody_vertical=(A * np.sin(2 * np.pi * 2.0 * t))[:, None])["carbody"]["cars"][0]
        e = e["sperling_wz_vertical"]
        assert e["limit"] == limit
        assert e["passed"] is (e["value"] <= limit)
        verdicts.append(e["passed"])
    assert verdicts == [True, False]


# ------------------------------------------------------------------------------------------------
# irregularity PSDs: a scalar's type; a table's end rows
# ------------------------------------------------------------------------------------------------
def test_psd_of_a_scalar_is_a_float_with_the_closed_forms_value():
    """PSD.__call__ (mutants: ``out.ndim == 0`` made false, or negated): a float Ω gives a float S
    (a numpy float64, which is a Python float: json-able, usable in arithmetic with floats) and an
    array Ω an array of the same shape. Value: FRA vertical, class 6, S = k·A_v·Ω_c²/(Ω²(Ω² + Ω_c²))
    in cm²/(rad/m) × 1e-4 m²/cm², k = 0.25; 1e-14 relative (a few roundings)."""
    p = psd.FRAPsd("vertical", 6)
    c = psd.FRA_TABLE[6]
    w = 0.7
    s = p(w)
    assert isinstance(s, float) and not isinstance(s, np.ndarray)
    exact = 0.25 * c["A_v"] * c["omega_c"] ** 2 / (w ** 2 * (w ** 2 + c["omega_c"] ** 2)) * 1e-4
    assert s == pytest.approx(exact, rel=1e-14)
    arr = p(np.array([[w, 2 * w]]))
    assert isinstance(arr, np.ndarray) and arr.shape == (1, 2) and arr[0, 0] == s


@pytest.mark.parametrize("outside", ["raise", "zero"])
def test_tabulated_psd_holds_its_end_rows(outside):
    """TabulatedPsd._evaluate (mutant: the lower edge's slack lo/(1 − 1e-12), above lo, instead of
    lo·(1 − 1e-12)). The table is defined on [Ω_first, Ω_last] including both rows: log-log
    interpolation reproduces a row's value at its Ω (exp(log S): 1e-14 relative), and 1e-13
    outside either end (the rounding of 2π·f for a table per cycle/m) still counts as the end row.
    1e-9 outside is outside: refused, or 0 with outside="zero"."""
    rows = [[0.5, 4e-6], [1.0, 1e-6], [2.0, 2e-7]]
    p = psd.TabulatedPsd(rows, freq_unit="rad/m", outside=outside)
    for w, s in ((0.5, 4e-6), (0.5 * (1 - 1e-13), 4e-6), (2.0, 2e-7), (2.0 * (1 + 1e-13), 2e-7)):
        assert p(w) == pytest.approx(s, rel=1e-14)
    for w in (0.5 * (1 - 1e-9), 2.0 * (1 + 1e-9)):
        if outside == "raise":
            with pytest.raises(ValueError, match=r"^table: Omega .* outside the table's range"):
                p(w)
        else:
            assert p(w) == 0.0


# ------------------------------------------------------------------------------------------------
# irregularity sampling: the record's variance, the sample against its cosine sum
# ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("quadrature", ["point", "cell_mean"])
def test_record_variance_std_is_the_exact_average_over_the_phases(quadrature):
    """sampling.record_variance_std (mutants: the quadrature argument dropped; (a²/2)² → (a³/2)²;
    the pairs' /2 → /3). The standard deviation of mean_j x_j² over a record of n samples of
    x = Σ a_k cos(Ω_k s + φ_k) with independent uniform phases, computed independently: mean x²
    is a trigonometric polynomial of degree ≤ 2 in each phase and its square of degree ≤ 4, and
    the mean over M = 5 equally spaced values of each phase is the exact average of e^{ipφ} for
    |p| < M, so the population standard deviation over the 5^K phase grid is the exact one. The
    grid here: band 5–10 m, dx 0.5 m, period 2·λ_max = 20 m: K = 3 components (the band's edge
    cells half-width), a 13-sample record. The amplitudes a_k are the grid's for the same
    quadrature ("point" and "cell_mean" differ by ~10 % here). Tolerance 1e-10 relative: the
    sums' round-off (1e-15 observed)."""
    p = psd.FRAPsd("vertical", 6)
    kw = dict(band_m=(5.0, 10.0), dx_m=0.5, min_period_factor=2.0)
    n = 13
    grid = S.spectral_grid(n_points=n, **kw)
    assert grid.bins.size == 3 and grid.n_fft > n
    amp = grid.amplitudes(p, quadrature)
    s = np.arange(n) * grid.dx_m
    M = 5
    means = []
    for phi in itertools.product(2 * np.pi * np.arange(M) / M, repeat=grid.bins.size):
        x = (amp[:, None] * np.cos(np.outer(grid.omega, s) + np.array(phi)[:, None])).sum(axis=0)
        means.append(np.mean(x ** 2))
    exact = float(np.std(means))
    assert S.record_variance_std(p, n_points=n, quadrature=quadrature, **kw) == pytest.approx(exact, rel=1e-10)


def test_sample_component_is_its_cosine_sum_up_to_the_bin_below_nyquist():
    """sampling.sample_component (mutant: a spectrum of n_fft//2 − 1 lines, too short for the
    highest bins). The FFT sample equals x(s) = Σ a_k cos(Ω_k s + φ_k) summed directly with the
    same phases (the generator's next K uniforms) at s = x0 + j·dx: 1e-12 of Σ|a_k| (the FFT's
    round-off). The band 1.02–10 m at dx 0.5 m and period 20 m (n_fft = 40) reaches bin 19 =
    n_fft/2 − 1, the last below Nyquist. Over one full period the mean square is Σ a_k²/2
    (orthogonality of the cosines, exact for bins strictly between 0 and Nyquist): 1e-12 relative."""
    p = psd.FRAPsd("vertical", 6)
    grid = S.spectral_grid(band_m=(1.02, 10.0), dx_m=0.5, n_points=40, min_period_factor=2.0)
    assert grid.n_fft == 40 and grid.bins.max() == grid.n_fft // 2 - 1
    x0, n = 3.7, grid.n_fft
    x = S.sample_component(p, grid, np.random.default_rng(11), x0=x0, n=n)
    phase = np.random.default_rng(11).uniform(0.0, 2 * np.pi, grid.bins.size)
    amp = grid.amplitudes(p)
    s = x0 + grid.dx_m * np.arange(n)
    direct = (amp[:, None] * np.cos(np.outer(grid.omega, s) + phase[:, None])).sum(axis=0)
    np.testing.assert_allclose(x, direct, rtol=0, atol=1e-12 * amp.sum())
    assert np.mean(x ** 2) == pytest.approx(np.sum(amp ** 2) / 2, rel=1e-12)


# ------------------------------------------------------------------------------------------------
# vehicle: the car parameters given; cars that would overlap
# ------------------------------------------------------------------------------------------------
def test_car_params_applies_the_parameters_given_and_keeps_the_others():
    """vehicle.car_params (mutant: ``parameters and {}``, which drops every parameter given, and
    makes a call without parameters validate None). A car-body mass given is the car's (exact:
    float of the value); the others keep the B-type car's values (the defaults, car_params())."""
    base = V.car_params()
    p = V.car_params({"carbody_mass_kg": 45000.0, "bogie_mass_kg": 4000})
    assert p.carbody_mass == 45000.0 and p.bogie_mass == 4000.0
    for key, field in V.CAR_PARAMETER_KEYS.items():
        if key not in ("carbody_mass_kg", "bogie_mass_kg"):
            assert getattr(p, field) == getattr(base, field), key


def _wheelset_span():
    """The B-type car's wheelset positions x (m): consecutive cars' wheelsets meet when their
    reference points are max(x) − min(x) apart."""
    xs = [w.x for w in V.build_vehicle({"parameters": {}}).wheelsets]
    return max(xs) - min(xs)


def test_cars_whose_wheelsets_meet_are_refused():
    """vehicle.build_train's overlap rule (mutant: ``>=`` for ``>``): the reference points of
    consecutive cars must be more than max(x_b) − min(x_a) apart — at exactly that distance the
    last wheelset of one car and the first of the next stand at the same point. Exact: the
    offsets are that difference itself; 1 mm more is accepted."""
    need = _wheelset_span()
    with pytest.raises(ValueError, match=r"^offsets_m: cars 1 and 2 would overlap"):
        V.build_train({"parameters": {}}, 2, offsets_m=[0.0, need])
    train = V.build_train({"parameters": {}}, 2, offsets_m=[0.0, need + 1e-3])
    assert list(train.offsets) == [0.0, need + 1e-3] and len(train.vehicles) == 2


def test_the_overlap_error_names_its_input_and_the_spacing_found():
    """vehicle.build_train's overlap message (mutants: always naming car_length_m; the spacing
    read as offsets[i − 1] − offsets[i]): explicit offsets are named ``offsets_m``, a uniform
    spacing ``car_length_m``; the spacing given is the pair's own (10 m here, a 3-car train whose
    first pair overlaps: the mutant reads offsets[−1] − offsets[0] = 20 m), the span needed the
    wheelsets' (18.1 m for the B-type car, formatted with :g)."""
    need = _wheelset_span()
    with pytest.raises(ValueError, match=r"^car_length_m: cars 1 and 2 would overlap: 10 m between their "
                                         r"reference points, but their wheelsets span " + f"{need:g}" + " m"):
        V.build_train({"parameters": {}}, 3, 10.0)
    with pytest.raises(ValueError, match=r"^offsets_m: cars 2 and 3 would overlap: 5 m between"):
        V.build_train({"parameters": {}}, 3, offsets_m=[0.0, 30.0, 35.0])


# ------------------------------------------------------------------------------------------------
# track: the support force against the dynamic equilibrium; the level difference; error places
# ------------------------------------------------------------------------------------------------
def test_support_force_closes_the_dynamic_equilibrium_of_the_track():
    """track.support_force (mutants: ω = 2π/f; k − iωc) and harmonic_response's ``outputs``
    (mutant: ignored). Kelvin–Voigt supports pass F = (k + iωc)·u. A slab track on rigid ground
    has no other link to the outside, so the sum of its support forces is fixed by the vertical
    equilibrium of the rails as a whole: with r the rigid vertical translation (1 on every rail
    node's vertical DOF, 0 on the rotations: no internal force in the beams, so rᵀK and rᵀC are
    the supports' alone), rᵀ(K − ω²M + iωC)U = rᵀF gives Σ(k + iωc)u = rᵀF + ω²·rᵀMU. The
    inertia rᵀMU is taken through ``outputs`` = the row (Mr)ᵀ. A unit load down (rᵀF = −1 N)
    from the quasi-static 0.5 Hz to 400 Hz; tolerance 1e-9 N: the sparse LU solves' round-off
    (1e-13 observed), against changes of the mutants ≥ 5e-8 N (at 0.5 Hz) and of order 1 above."""
    m = T.build_track({"type": "slab", "spans_m": [5.0], "approach_m": 3.0})
    assert set(m.connection_below) == {"ground"}
    r = np.zeros(m.ndof)
    for rail in (0, 1):
        for x in m.rail_nodes:
            dofs, weights = (np.asarray(a) for a in m.rail_at(rail, "vertical", x))
            assert np.count_nonzero(weights) == 1  # at a node: its vertical DOF alone, weight 1
            r[dofs[weights != 0]] = weights[weights != 0]
    x_load = m.fastener_x[len(m.fastener_x) // 2]
    F = T.point_load(m, m.rail_at(0, "vertical", x_load), -1.0)
    f = np.array([0.5, 20.0, 63.0, 150.0, 400.0])
    U = T.harmonic_response(m, F, f)
    inertia = T.harmonic_response(m, F, f, outputs=(m.M @ r)[None, :])
    assert inertia.shape == (f.size, 1)
    w = 2 * np.pi * f
    expected = r @ F + w ** 2 * inertia[:, 0]
    got = T.support_force(m, U, f, below=("ground",), kinds=("pad.vertical",))
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9)
    assert abs(got[0] + 1.0) < 1e-4  # quasi-static: the whole load into the ground


def test_isolation_ratio_is_the_level_difference_of_the_two_forces():
    """track.isolation_curves' ratio_db (mutant: 21·log10): the level difference of two forces, a
    root-power quantity, is 20·log10(|F_ladder|/|F_slab|) dB (IEC 60027-3; the level of a
    field quantity is 20·lg of its ratio). Checked against the returned forces, 1e-12 dB
    (round-off), on short tracks at 100 Hz, where the ladder isolates (|ratio| > 1 dB, so that
    the factor matters)."""
    c = T.isolation_curves([100.0], ladder={"type": "ladder", "spans_m": [7.0], "approach_m": 7.0},
                           slab={"type": "slab", "spans_m": [7.0], "approach_m": 7.0})
    db = 20 * np.log10(np.abs(c["ladder"]) / np.abs(c["slab"]))
    assert abs(db[0]) > 1.0
    np.testing.assert_allclose(c["ratio_db"], db, rtol=0, atol=1e-12)


def test_track_schema_errors_are_put_at_the_definitions_place():
    """track.spec_from_definition's schema check (mutant: the place passed as None, so the errors
    say ``track``): a definition read at ``tracks.slab`` reports an unknown key there."""
    with pytest.raises(ValueError, match=r"^tracks\.slab\.rail: unknown field\(s\) \['bogus'\]"):
        T.spec_from_definition({"type": "slab", "rail": {"bogus": 1}}, where="tracks.slab")


# ------------------------------------------------------------------------------------------------
# bridge: the damping's errors
# ------------------------------------------------------------------------------------------------
def test_modal_damping_errors_name_the_field():
    """bridge.modal_damping's schema check (mutant: the field dropped, so the error names only
    ``ratio``): a damping ratio outside [0, 1) is reported at ``<field>.ratio``, by default
    ``bridge.damping.ratio``."""
    f = np.array([2.0, 5.0])
    with pytest.raises(ValueError, match=r"^bridge\.damping\.ratio: must be a finite number in \[0, 1\)"):
        bridge.modal_damping({"ratio": -0.1}, f)
    with pytest.raises(ValueError, match=r"^case\.bridge\.damping\.ratio: "):
        bridge.modal_damping({"ratio": 1.5}, f, field="case.bridge.damping")


def test_frame_moving_load_records_at_every_mid_span_by_default():
    """bridge.moving_load_frame without record_x_m (bridge._mid_spans; mutant: sx[:-2] + sx[1:],
    no test called it — the sample's one "no tests" mutant outside box_girder_section). The
    default stations are the mid-spans (x_i + x_{i+1})/2 of the frame's supports (the case's
    3 × 27 m: 13.5, 40.5, 67.5 m; exact, halves of sums of integers), and the run there is the run
    with those stations given (the same computation: bit for bit)."""
    m = bridge.build(Path(__file__).resolve().parents[2] / "examples" / "bridge_3x27.json")
    sx = np.asarray(m.frame.support_x)
    mid = 0.5 * (sx[:-1] + sx[1:])
    kw = dict(axle_offsets_m=[0.0], axle_loads_n=[1e5], speed_m_s=20.0, rayleigh_alpha=m.rayleigh[0],
              rayleigh_beta=m.rayleigh[1], t_end_s=0.05)
    r = bridge.moving_load_frame(m.frame, **kw)
    assert sx.size == 4 and np.array_equal(r.record_x, mid)
    given = bridge.moving_load_frame(m.frame, record_x_m=list(mid), **kw)
    assert np.array_equal(r.deflection, given.deflection)
