"""Convergence of the vibration levels in the case study's default discretisation.

The case's default (`examples/paper_ladder.json`: hertz-creep, dt = 0.5 ms, the bridge's modes to
250 Hz, quarter-bay rail elements 0.15625 m) is run against one refinement at a time: dt halved, the
modes to 400 Hz, the rail elements halved (a/8); and against the two coarser settings it replaced,
the half-bay mesh (a/2) and the bridge file's own mode cutoff, 60 Hz. The measure is the largest
change of any 1/3-octave band level (max over 1 s segments, 1-200 Hz) over the vertical probes
(deck and sleeper at the three mid-spans; the slab has no sleeper probe). The requirement, the
levels' resolution the study needs, is 0.5 dB in every band: the isolation it reports is 7-10 dB,
the seed-to-seed spread of a band 0.6-1.3 dB (docs/validation.md §6c and §7).

One car at 80 km/h, seed 1 (the case's profile): the discretisation's error is a property of the
track-bridge model and the wheel's contact, not of the train's length; a 6-car train would cost six
times as long a passage for the same question.
"""
import copy

import numpy as np
import pytest

from tblad import case_study as cs

METRO = "examples/paper_ladder.json"
REQUIREMENT_DB = 0.5


def _variant(base: dict, name: str) -> dict:
    c = copy.deepcopy(base)
    if name == "dt/2":
        c["run"]["dt_s"] = base["run"]["dt_s"] / 2
    elif name in ("modes to 400 Hz", "modes to 60 Hz"):
        c["bridge"]["modes"]["max_frequency_hz"] = 400.0 if name == "modes to 400 Hz" else 60.0
    elif name in ("a/8", "a/2"):
        for t in c["tracks"].values():
            t["rail"]["element_length_m"] = 0.078125 if name == "a/8" else 0.3125
    return cs.load_case(c)


@pytest.fixture(scope="module")
def runs():
    """Summaries of the default and its variants, ladder and slab (one car, 80 km/h, seed 1)."""
    base = cs.load_case(METRO)
    assert base["run"]["dt_s"] == 0.0005 and base["bridge"]["modes"]["max_frequency_hz"] == 250.0
    out = {}
    for track in ("ladder", "slab"):
        for name in ("default", "dt/2", "modes to 400 Hz", "a/8", "a/2", "modes to 60 Hz"):
            case = base if name == "default" else _variant(base, name)
            out[track, name] = cs.run_case(case, speed_kmh=80.0, n_cars=1, track_type=track).summary
    return out


def _band_change(ref: dict, var: dict):
    """(largest |change| of a band level in dB, its band's nominal Hz, its probe; largest |change|
    of the overall 1-200 Hz level, max over 1 s)."""
    worst, overall = (0.0, None, None), 0.0
    for probe, lv in ref["levels"].items():
        a = np.asarray(lv["third_octave"]["max_1s_db"])
        b = np.asarray(var["levels"][probe]["third_octave"]["max_1s_db"])
        i = int(np.argmax(np.abs(b - a)))
        if abs(b[i] - a[i]) > abs(worst[0]):
            worst = (float(b[i] - a[i]), lv["third_octave"]["nominal_hz"][i], probe)
        overall = max(overall, abs(var["levels"][probe]["overall_max_1s_db"] - lv["overall_max_1s_db"]))
    return worst, overall


@pytest.mark.validation
@pytest.mark.slow
@pytest.mark.heavy  # 12 one-car runs of 5-17 s: 100-120 s on the shared 2 cores
@pytest.mark.parametrize("track", ["ladder", "slab"])
def test_the_default_discretisation_resolves_every_band_level_to_half_a_decibel(runs, track):
    ref = runs[track, "default"]
    assert ref["unconverged_steps"] == 0 and ref["modes"] == 109
    assert len(ref["levels"]) == (6 if track == "ladder" else 3)
    for name in ("dt/2", "modes to 400 Hz", "a/8"):
        var = runs[track, name]
        assert var["unconverged_steps"] == 0
        (db, hz, probe), overall = _band_change(ref, var)
        idx = {k: var[k] / ref[k] - 1 for k in ("offload_factor_max", "derailment_factor_max",
                                               "deck_acc_vertical_max_ms2")}
        print(track, name, f"{db:+.2f} dB at {hz} Hz ({probe}), overall {overall:.3f} dB",
              {k: f"{100 * v:+.2f} %" for k, v in idx.items()})
        # the requirement, in every band and for the overall level
        assert abs(db) <= REQUIREMENT_DB
        assert overall <= REQUIREMENT_DB
        # the safety indices and the deck's peak move far less than the dt goal of 5 % (validation
        # §6b: the indices' own dt convergence is asserted there)
        assert all(abs(v) <= 0.05 for v in idx.values())
    assert runs[track, "modes to 400 Hz"]["modes"] == 155
    assert runs[track, "a/8"]["dofs_track_bridge"] > runs[track, "default"]["dofs_track_bridge"]


@pytest.mark.validation
@pytest.mark.slow
@pytest.mark.heavy  # uses the runs above
def test_the_half_bay_rail_mesh_is_not_converged_at_the_element_passing_bands(runs):
    # Half-bay elements (0.3125 m) put their spurious element passing at V/h = 71 Hz (80 km/h): the
    # wheel force's component there is 3.6 times the physical one on smooth rails
    # (test_rail_mesh_coupled.py). In the levels it shows as a change beyond the requirement in the
    # 63-80 Hz bands on one of the tracks at least, against the default (quarter-bay) mesh; this is
    # why the default is quarter-bay. Asserted: the largest change exceeds 0.5 dB and lies in the
    # bands around V/h (50-100 Hz), which is the element passing's signature.
    worst = []
    for track in ("ladder", "slab"):
        (db, hz, probe), _ = _band_change(runs[track, "default"], runs[track, "a/2"])
        print(track, "a/2", f"{db:+.2f} dB at {hz} Hz ({probe})")
        worst.append((abs(db), hz))
    db, hz = max(worst)
    assert db > REQUIREMENT_DB
    assert 50.0 <= hz <= 100.0


@pytest.mark.validation
@pytest.mark.slow
@pytest.mark.heavy  # uses the runs above
@pytest.mark.parametrize("track", ["ladder", "slab"])
def test_the_bridge_files_60_hz_mode_cutoff_misses_the_deck_levels_above_it(runs, track):
    # Truncating the modes at 60 Hz (38 modes) drops the deck's local response to the isolator and
    # pad forces above it: the modes between 60 and 250 Hz are heavily damped by the Rayleigh β term
    # (ξ = 48 % at 250 Hz) but carry that response (docs/validation.md §6c). Asserted: on every deck
    # probe every band from 80 to 200 Hz comes out low by more than the requirement (the missing
    # modes' response: a deficit, negative); the modes are 38. Printed, not asserted: the bands
    # below (the truncation also changes the quasi-static deflection under the wheels, which shows
    # in the 1.6-2.5 Hz bands of the passage by up to ~0.9 dB).
    ref, var = runs[track, "default"], runs[track, "modes to 60 Hz"]
    assert var["modes"] == 38
    deck = {p: lv for p, lv in ref["levels"].items() if p.startswith("deck.")}
    assert len(deck) == 3
    for probe, lv in deck.items():
        f = np.asarray(lv["third_octave"]["nominal_hz"])
        d = np.asarray(var["levels"][probe]["third_octave"]["max_1s_db"]) - np.asarray(lv["third_octave"]["max_1s_db"])
        print(track, probe, "60 Hz cutoff:", {float(a): round(float(b), 2) for a, b in zip(f, d)})
        assert np.all(d[(f >= 80.0) & (f <= 200.0)] < -REQUIREMENT_DB)
