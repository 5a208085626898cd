"""The coupled train–track–bridge run and the paper's case study.

Most checks here run the earlier variant of the case (examples/paper_ladder_tbt3352.json: TB/T 3352
geometry only, corresponding contact, dt = 1 ms; the full 6-car case at 80 km/h takes ~4 s); the
case study's default (geometry plus rail roughness, hertz-creep, dt = 0.5 ms) is checked at the end
of this file and over many seeds in the study tests.
"""
import copy
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import tblad
from tblad import _core
from tblad import case_study as cs

LADDER = "examples/paper_ladder_tbt3352.json"
METRO = "examples/paper_ladder.json"


@pytest.fixture(scope="module")
def case():
    return cs.load_case(LADDER)


@pytest.fixture(scope="module")
def ladder80(case):
    return cs.run_case(case, speed_kmh=80.0)


def rel(a, b):
    return abs(a - b) / abs(b)


REQUIRED = ["speed_kmh", "track", "span1_mid_deflection_max_mm", "span2_mid_deflection_max_mm",
            "span3_mid_deflection_max_mm", "deck_acc_vertical_max_ms2", "deck_acc_lateral_max_ms2",
            "sleeper_acc_vertical_max_ms2", "carbody_acc_vertical_max_ms2", "carbody_acc_lateral_max_ms2",
            "offload_factor_max", "derailment_factor_max", "contact_losses", "deck_level_db",
            "sleeper_level_db", "dofs", "steps", "wall_s", "wheel_rail_iterations_mean"]


@pytest.mark.validation
def test_paper_case_summary(ladder80):
    s = ladder80.summary
    for k in REQUIRED:
        assert k in s and s[k] is not None, k
    # static start: the contact forces carry the train's weight exactly (a linear KKT solve)
    assert s["static_contact_force_kn"] == pytest.approx(s["train_weight_kn"], rel=1e-9)
    # the per-step contact problem converged (corresponding: gap residual ≤ 1e-11 m)
    assert s["wheel_rail_residual_max"] <= 1e-11
    assert 2.0 <= s["wheel_rail_iterations_mean"] <= 4.0
    assert s["contact_losses"] == 0
    # the side-span deflection against the paper's 1.75 mm: within the project's specification's
    # 15 % (−2.3 % here; the girder is calibrated to the paper's frequencies, the weights are the
    # model's 139 kN axles)
    assert rel(s["span1_mid_deflection_max_mm"], 1.75) < 0.15
    # deflections are positive down, spans 1 and 3 nearly symmetric
    assert rel(s["span3_mid_deflection_max_mm"], s["span1_mid_deflection_max_mm"]) < 0.05
    # the sleeper's level (1-200 Hz) lies above the deck's: 19.3 dB here, where nothing excites
    # the band above ~50 Hz in which the isolators act (the pad-passing 35.6 Hz drives the sleeper);
    # with rail roughness it is 30-35 dB (test_metro_default_runs_converged_and_shows_the_isolation)
    assert s["sleeper_level_db"] - s["deck_level_db"] > 15.0


@pytest.mark.validation
def test_no_gravity_transient_at_the_start(case):
    smooth = dict(case, irregularity={"psd": "none"})
    # the run starts from the static equilibrium: at 5 km/h on smooth rails with the train 10 m
    # before the bridge (so that the pads' passing frequency, 2.2 Hz, excites nothing), the first
    # 0.3 s show the girder at rest (its deflection < 0.1 % of the passage's maximum, ~1.7 mm) and
    # the wheel loads of the wheels on the modelled approach at their static values within 1 %
    # (wheels entering the modelled track 30 m out are left out)
    cm = cs.build_case(smooth, speed_kmh=5.0)
    o = cm.options
    o.x_front_start = cm.track.bridge_begin - 10.0
    o.max_steps = 300
    r = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, o)
    k = list(r.probe_names).index("girder.vertical.span1")
    d = np.asarray(r.probe_disp)[:, k] - r.probe_disp[0, k]
    assert np.abs(d).max() < 1e-3 * 1.7e-3
    # wheels that have run on the modelled track for a while (the zone of the safety indices)
    P, P0 = np.asarray(r.wheel_P), np.asarray(r.static_P)
    x = np.repeat(np.asarray(r.wheel_x), 2, axis=1)
    zone = x.min(axis=0) >= cm.track.bridge_begin - 15.0
    assert zone.sum() >= 4
    assert np.abs(P[:, zone] / P0[zone] - 1).max() < 0.01


@pytest.mark.validation
def test_static_wheel_loads_are_the_weight_distribution(ladder80):
    # 27-DOF car: (m_c + 2 m_t + 4 m_w)·g/8 = (40.99 + 8.72 + 7.08) t · 9.81 / 8 = 69.64 kN per wheel
    # on average (exactly: equilibrium); each wheel within 1 %, as the irregularity and the track's
    # varying support redistribute the loads of a statically indeterminate car a little
    P0 = ladder80["static_P"]
    w = (40.99e3 + 2 * 4.36e3 + 4 * 1.77e3) * 9.81 / 8
    assert P0.mean() == pytest.approx(w, rel=1e-9)
    assert np.abs(P0 / w - 1).max() < 0.01


@pytest.mark.validation
@pytest.mark.slow
def test_time_step_convergence(case):
    # dt 0.002 / 0.001 / 0.0005 s on a 2-car train: the 1 ms maxima lie within 2 % (deflection) and
    # 10 % (the deck and car-body accelerations) of the 0.5 ms ones — Newmark's error is O(dt²) on
    # the bridge and vehicle modes, larger on the ~35 Hz pad-passing content of the accelerations.
    # The offload factor, a safety index, within 5 % (the dt goal for the indices) at 1 and 2 ms
    # (measured 0.0302 / 0.0296 / 0.0299: 1 %; with γ = ½ the constraint's undamped ringing made it
    # 0.051 / 0.034 / 0.031, docs/validation.md §6b).
    res = {dt: cs.run_case(case, n_cars=2, dt_s=dt).summary for dt in (0.002, 0.001, 0.0005)}
    fine, mid = res[0.0005], res[0.001]
    print({dt: {k: r[k] for k in ("span1_mid_deflection_max_mm", "deck_acc_vertical_max_ms2",
                                  "carbody_acc_vertical_max_ms2", "offload_factor_max")} for dt, r in res.items()})
    assert rel(mid["span1_mid_deflection_max_mm"], fine["span1_mid_deflection_max_mm"]) < 0.02
    assert rel(mid["carbody_acc_vertical_max_ms2"], fine["carbody_acc_vertical_max_ms2"]) < 0.10
    assert rel(mid["deck_acc_vertical_max_ms2"], fine["deck_acc_vertical_max_ms2"]) < 0.10
    # even 2 ms resolves the deflection (quasi-static, 4.6 Hz) within 0.5 %
    assert rel(res[0.002]["span1_mid_deflection_max_mm"], fine["span1_mid_deflection_max_mm"]) < 0.005
    assert rel(mid["offload_factor_max"], fine["offload_factor_max"]) < 0.05
    assert rel(res[0.002]["offload_factor_max"], fine["offload_factor_max"]) < 0.05


@pytest.mark.validation
@pytest.mark.slow
def test_mode_count_convergence(case):
    # 10 / 20 / all 38 modes (up to 60 Hz): the deflection is carried by the lowest vertical modes
    res = {m: cs.run_case(case, n_cars=2, modes=m).summary for m in (10, 20, 38)}
    print({m: (r["span1_mid_deflection_max_mm"], r["deck_acc_vertical_max_ms2"]) for m, r in res.items()})
    assert rel(res[20]["span1_mid_deflection_max_mm"], res[38]["span1_mid_deflection_max_mm"]) < 0.01
    assert rel(res[10]["span1_mid_deflection_max_mm"], res[38]["span1_mid_deflection_max_mm"]) < 0.02
    # the deck's acceleration needs more of them (0.0610 / 0.0626 / 0.0648 m/s²): within 10 % (the
    # accelerations' requirement, as for dt) from 10 modes on, and closer with 20 than with 10
    acc = {m: r["deck_acc_vertical_max_ms2"] for m, r in res.items()}
    assert rel(acc[20], acc[38]) < 0.10 and rel(acc[10], acc[38]) < 0.10
    assert rel(acc[20], acc[38]) < rel(acc[10], acc[38])


@pytest.mark.validation
@pytest.mark.slow
def test_approach_length_doubled(case, ladder80):
    #: maxima change by ≤ 2 % when the approach doubles (30 → 60 m). Met by the bridge
    # and the wheel–rail indices. The car-body vertical maximum (~0.05 m/s²) moves by 4 %: the car
    # bodies (bounce 1.05 Hz, ξ ≈ 0.1) carry the history of their whole run, and the cars behind the
    # first start on the continued rail and cross onto the modelled track `approach` metres before
    # the bridge, so a longer approach changes what they ran on (+4 / −7 % over 30/60/120 m,
    # docs/validation.md §6). 5 % is an allowance for that history, not derived; the bound the
    # physics gives is per car (a car that starts on the modelled track in both runs keeps its
    # maximum to 2 %: test_heavy_rows.py::test_approach_length_120_m_and_which_car_bodies_remember_the_approach).
    long = cs.run_case(case, approach_m=60.0).summary
    base = ladder80.summary
    for k in ("span1_mid_deflection_max_mm", "span2_mid_deflection_max_mm", "deck_acc_vertical_max_ms2",
              "deck_acc_lateral_max_ms2", "carbody_acc_lateral_max_ms2", "offload_factor_max",
              "derailment_factor_max"):
        print(k, base[k], long[k])
        assert rel(long[k], base[k]) < 0.02, k
    assert rel(long["carbody_acc_vertical_max_ms2"], base["carbody_acc_vertical_max_ms2"]) < 0.05


@pytest.mark.validation
def test_slab_track_runs_and_its_deck_accelerates_more_than_the_ladders(case, ladder80):
    # the slab track at 80 km/h (docs/validation.md §7b): no sleeper probe; the side-span deflection
    # within the project's 15 % of the paper's 1.75 mm (1.682 mm); and the one isolation trend this
    # variant shows: the peak deck vertical acceleration is higher on the slab than on the ladder
    # (0.106 against 0.074 m/s²). Its broadband deck level shows no isolation (§7b); the levels'
    # isolation is checked on the case study's default (test_metro_default_runs_converged_and_shows_the_isolation).
    slab = cs.run_case(case, track_type="slab").summary
    assert "sleeper_acc_vertical_max_ms2" in slab and slab["sleeper_acc_vertical_max_ms2"] is None
    assert rel(slab["span1_mid_deflection_max_mm"], 1.75) < 0.15
    assert slab["deck_acc_vertical_max_ms2"] > ladder80.summary["deck_acc_vertical_max_ms2"]


def _case_with(**changes):
    with open(LADDER) as f:
        c = json.load(f)
    for path, value in changes.items():
        d = c
        keys = path.split("__")
        for k in keys[:-1]:
            d = d[k]
        if value is None:
            del d[keys[-1]]
        else:
            d[keys[-1]] = value
    c["_base_dir"] = "examples"
    return c


@pytest.mark.parametrize("changes, field", [
    (dict(run__speed_kmh=-80.0), "run.speed_kmh"),
    (dict(run__dt_s=0.0), "run.dt_s"),
    (dict(run__dt_s=0.05), "dt"),
    (dict(run__contact="rigid"), "contact"),
    (dict(run__spead_kmh=80.0), "run: unknown field(s) ['spead_kmh'] (did you mean 'speed_kmh'?)"),
    (dict(track="ballast"), "track: 'ballast' is not one of"),
    (dict(train__cars=0), "train.cars"),
    (dict(irregularity={"psd": "fra", "class": 9, "seed": 1}), "irregularity.class"),
    (dict(vehicle=None), "vehicle: required"),
])
def test_bad_case_input_names_the_field(changes, field):
    with pytest.raises(ValueError, match=re.escape(field)):
        cs.run_case(cs.load_case(_case_with(**changes)))


@pytest.mark.heavy  # 33 s on the shared 2 cores
def test_cli_run_and_sweep_write_their_outputs(tmp_path):
    from tblad.cli import main
    out = tmp_path / "run"
    assert main(["run", LADDER, "--speed", "60", "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["speed_kmh"] == 60.0 and s["track"] == "ladder"
    assert s["complete"] is True and s["provenance"]["options"]["speed_kmh"] == 60.0
    import tblad
    ds = tblad.open_results(out)
    assert "wheel_P" in ds and all("units" in ds[v].attrs for v in ds.data_vars)
    assert (out / "summary.csv").is_file() and not (out / "results.npz").exists()
    for f in ("midspan_deflection.png", "deck_acceleration.png", "sleeper_acceleration.png", "carbody_acceleration.png",
              "safety_indices.png"):
        assert (out / f).stat().st_size > 10_000
    sw = tmp_path / "sweep"
    assert main(["sweep", LADDER, "--speeds", "60,100", "--tracks", "ladder,slab", "--out", str(sw)]) == 0
    data = json.loads((sw / "sweep.json").read_text())
    assert data["speeds_kmh"] == [60.0, 100.0] and len(data["ladder"]) == 2 and len(data["slab"]) == 2
    for f in ("sweep_levels_sleeper_deck.png", "sweep_deck_level.png", "sweep_carbody_acceleration.png", "sweep_safety_indices.png"):
        assert (sw / f).is_file()
    # a bad input is one clear line and exit code 1, no traceback
    assert main(["run", LADDER, "--speed", "-5", "--out", str(tmp_path / "bad")]) == 1


def test_acceleration_level_definition():
    # a sine of amplitude A has RMS A/√2: L = 20·log10(A/√2 / 1e-6) in every 1 s segment; 10 Hz lies
    # mid-band of the 1-200 Hz band-pass (Butterworth order 3 at 0.89 and 224 Hz: |H(10 Hz)|
    # within 0.001 dB of 1), and the first segment holds the filter's start (0.02 dB)
    t = np.arange(0, 5, 1e-3)
    a = 0.1 * np.sin(2 * np.pi * 10 * t)
    assert cs.acceleration_level_db(a, 1e-3) == pytest.approx(20 * math.log10(0.1 / math.sqrt(2) / 1e-6), abs=0.02)


def test_per_track_irregularity_and_run_options(tmp_path):
    # a track's own irregularity replaces the case-wide one for that track only
    base = cs.load_case(LADDER)
    own = cs.load_case(_case_with(tracks__slab={"file": "track_slab.json"}))
    own["tracks"]["slab"] = dict(own["tracks"]["slab"], irregularity={"psd": "none"})
    smooth_slab = cs.build_case(own, track_type="slab")
    rough_slab = cs.build_case(base, track_type="slab")
    rough_ladder = cs.build_case(own, track_type="ladder")
    assert not np.asarray(smooth_slab.irregularity.z_left).any()  # smooth: all zero
    assert np.abs(np.asarray(rough_slab.irregularity.z_left)).max() > 1e-4
    assert np.array_equal(np.asarray(rough_ladder.irregularity.z_left), np.asarray(rough_slab.irregularity.z_left))
    # the run options reach the core
    cm = cs.build_case(cs.load_case(_case_with(run__on_nonconvergence="continue", run__contact_rate="newmark")))
    assert cm.options.stop_on_nonconvergence is False and cm.options.contact_rate_backward is False
    assert cs.build_case(base).options.stop_on_nonconvergence is True


def test_per_track_irregularity_for_a_track_that_does_not_exist():
    # an irregularity given for a track name that the case does not define (a misspelt 'slabb') is
    # an entry of 'tracks' without a track: the case is refused when it is loaded (the schema checks
    # every track, not only the one run), naming that entry, not a field of some other track
    c = cs.load_case(LADDER)
    bad = copy.deepcopy(c)
    bad["tracks"]["slabb"] = {"irregularity": {"psd": "none"}}
    with pytest.raises(ValueError, match=r"^tracks\.slabb\.type: required, one of 'ladder', 'slab', 'deck'$"):
        cs.load_case(bad)
    with pytest.raises(ValueError, match=r"track: 'slap' is not one of \['ladder', 'slab'\]"):
        cs.build_case(c, track_type="slap")
    # a field error inside a track names the case's track, not a generic 'track'
    c["tracks"]["slab"] = dict(c["tracks"]["slab"], rail={"element_length_m": -1.0})
    with pytest.raises(ValueError, match=r"tracks\.slab\.rail\.element_length_m"):
        cs.build_case(cs.load_case(c), track_type="slab")


@pytest.mark.parametrize("changes, field", [
    (dict(run__on_nonconvergence="ignore"), "run.on_nonconvergence"),
    (dict(run__dt_s=0.0025), "run.dt_s"),  # the 200 Hz band's upper edge (224 Hz) needs fs > 498 Hz
    (dict(run__record_every=3), "run.dt_s"),
    (dict(run__contact_rate="forward"), "run.contact_rate"),
])
def test_bad_run_options_name_the_field(changes, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        cs.build_case(cs.load_case(_case_with(**changes)))


@pytest.mark.validation
@pytest.mark.slow
@pytest.mark.heavy  # 25 s on the shared 2 cores
def test_metro_default_runs_converged_and_shows_the_isolation():
    # The case study's default (metro excitation, hertz-creep, dt = 0.5 ms, modes to 250 Hz, quarter-
    # bay rail elements) at 80 km/h with 2 cars, ladder and slab: every step converges (no
    # unconverged step), and the isolation shows in the chosen level (unweighted 1-200 Hz, max over
    # 1 s). Over 10 seeds (6 cars, this default) slab − ladder is 7.1-9.5 dB and sleeper − deck
    # 31.6-35.0 dB with standard deviations of 0.6-1.3 dB (docs/validation.md); for this one seed the bounds
    # are set well below (> 3 dB, > 20 dB). The levels object carries every definition for the deck
    # and sleeper probes.
    lad = cs.run_case(METRO, speed_kmh=80.0, n_cars=2).summary
    slab = cs.run_case(METRO, speed_kmh=80.0, track_type="slab", n_cars=2).summary
    print({k: (lad[k], slab[k]) for k in ("deck_level_db", "sleeper_level_db", "modes", "wall_s")})
    for s in (lad, slab):
        assert s["unconverged_steps"] == 0
        assert s["contact_model"] == "hertz_creep"
        assert s["dt_s"] == 0.0005
        d = s["levels"]["deck.vertical.span1"]
        assert d["overall_max_1s_db"] == s["deck_level_db"]
        assert len(d["third_octave"]["nominal_hz"]) == 24 and d["third_octave"]["nominal_hz"][-1] == 200.0
    # the model's size (docs/validation.md §6c: 9359 / 7503 DOFs with 6 cars of 27 DOFs): exact
    assert (lad["dofs_track_bridge"], slab["dofs_track_bridge"]) == (9359 - 162, 7503 - 162)
    assert lad["dofs"] == lad["dofs_track_bridge"] + 2 * 27 and lad["modes"] == slab["modes"] == 109
    assert slab["deck_level_db"] - lad["deck_level_db"] > 3.0
    assert lad["sleeper_level_db"] - lad["deck_level_db"] > 20.0


def test_a_mode_set_bridge_in_a_case_file_is_read_beside_the_case(tmp_path):
    # {"model": "modes", "file": "modes.csv"} is a bridge, not a {"file": ...} reference (it used to
    # be read as JSON); its mode-set file is relative to the case file (docs/bridge.md). The modes
    # written from the case's own frame bridge (write_modes: repr, which round-trips) come back as
    # the same 38 frequencies, exactly
    c = cs.load_case(LADDER)
    frame = tblad.bridge.build(c["bridge"]).modal
    tblad.bridge.write_modes(frame, tmp_path / "modes.csv")
    raw = json.loads(Path(LADDER).read_text())
    for key, sec in raw.items():
        if isinstance(sec, dict) and isinstance(sec.get("file"), str):
            sec["file"] = str(Path(LADDER).resolve().parent / sec["file"])
        if key == "tracks":
            for t in sec.values():
                t["file"] = str(Path(LADDER).resolve().parent / t["file"])
    raw["bridge"] = {"model": "modes", "file": "modes.csv", "damping": {"ratio": 0.02}}
    (tmp_path / "case.json").write_text(json.dumps(raw))
    m = cs.build_case(cs.load_case(tmp_path / "case.json"), n_cars=1)
    assert m.bridge.modes == frame.modes == 38
    np.testing.assert_array_equal(m.bridge.frequencies_hz, frame.frequencies_hz)
