"""The heavy rows of docs/validation.md: the TB/T variant's speed table and its approach lengths.

Marked ``heavy`` (more than ~10 s each; pyproject.toml): the test command runs them like every
other test, never skipping them; ``-m "not heavy"`` leaves them out of a local run. The variant is
examples/paper_ladder_tbt3352.json (TB/T 3352 geometry only, corresponding contact, dt = 1 ms,
6 cars): 18 runs of 3-5 s each, 91-95 s in all (measured on the 2 shared cores while other work
ran). The corresponding contact is a constraint with no force law, so these runs
do not depend on the hertz-creep law's parameters.

What is asserted. These numbers are the model's, with no independent reference (the paper's
irregularity is not available; §7b of validation.md): what is checked is the physical statement the
document draws from each, with the reason in the assertion's comment, and the values are printed.
Where a statement follows from the model's own closed forms (the ladder unit's resonance, which
car's history is the same), the bound comes from it.
"""
import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

from tblad import case_study as cs

LADDER = "examples/paper_ladder_tbt3352.json"
SPEEDS = (40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0)
APPROACH_DEFAULT_M = 30.0  # examples/track_ladder.json's approach_m
ISOLATOR_HZ = 35.3  # the ladder unit on its isolators, mass–spring estimate (validation §3)
BAY_M = 0.625  # fastener spacing


def _run(case, **kw):
    """Summary of one run, the car bodies' vertical maxima per car in the evaluation zone, and per
    car whether all its wheelsets start on the modelled track (not on the continued rail)."""
    r = cs.run_case(case, **kw)
    s = r.summary
    assert s["contact_losses"] == 0 and s["wheel_rail_residual_max"] <= 1e-11, kw
    approach = kw.get("approach_m", APPROACH_DEFAULT_M)
    margin = min(cs.EVALUATION_MARGIN_M, 0.5 * approach)
    bridge_begin = s["safety_zone_m"][0] + margin
    x_begin = bridge_begin - approach
    az = np.abs(np.asarray(r["carbody_acc_vertical"]))
    wx = np.asarray(r["wheelset_x"])
    per = wx.shape[1] // az.shape[1]
    lo, hi = s["safety_zone_m"]
    car_max, on_model = [], []
    for c in range(az.shape[1]):
        w = wx[:, per * c:per * (c + 1)]
        zone = ((w >= lo) & (w <= hi)).all(axis=1)
        car_max.append(float(np.where(zone, az[:, c], 0.0).max()))
        on_model.append(bool((w[0] >= x_begin).all()))
    assert max(car_max) == pytest.approx(s["carbody_acc_vertical_max_ms2"], rel=1e-12)
    return {"summary": s, "car_max": car_max, "on_model": on_model}


@pytest.fixture(scope="module")
def runs():
    """The speed table's 14 runs (ladder and slab, 40-100 km/h), the 60 / 120 m approaches at
    80 km/h (the 30 m one is the table's) and the two tracks with the bridge's modes to 150 Hz,
    computed once for this module."""
    case = cs.load_case(LADDER)
    out = {}
    for v in SPEEDS:
        for track in ("ladder", "slab"):
            out[(v, track, None)] = _run(case, speed_kmh=v, track_type=track)
    for a in (60.0, 120.0):
        out[(80.0, "ladder", a)] = _run(case, speed_kmh=80.0, track_type="ladder", approach_m=a)
    with open(LADDER) as f:
        c = json.load(f)
    c["bridge"] = {"file": "bridge_3x27.json", "modes": {"max_frequency_hz": 150.0}}
    c["_base_dir"] = "examples"
    modes150 = cs.load_case(c)
    for track in ("ladder", "slab"):
        out[("modes150", track)] = _run(modes150, speed_kmh=80.0, track_type=track)
    return out


def test_the_test_command_runs_the_heavy_tests():
    """The heavy tests are never left out where the suite is run for the record: tools/test.sh
    calls pytest on tests/python with no marker expression, and pyproject.toml's addopts select
    none (text only, < 1 s; not heavy itself)."""
    root = Path(__file__).resolve().parents[2]
    lines = [ln for ln in (root / "tools" / "test.sh").read_text().splitlines()
             if "-m pytest" in ln and not ln.lstrip().startswith("#")]
    assert lines and all(" -m " not in ln.split("-m pytest", 1)[1] for ln in lines), lines
    addopts = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]["addopts"]
    assert not any(a.startswith("-m") for a in addopts), addopts
    assert "heavy" not in " ".join(addopts)


def _s(runs, v, track, approach=None):
    return runs[(v, track, approach)]["summary"]


@pytest.mark.heavy
@pytest.mark.validation
def test_speed_table_of_the_tbt_variant(runs):
    """§7b's speed table, 40-100 km/h, ladder and slab: the statements the document draws from it.

    * The two-level isolation: the sleeper's level (above the isolators) exceeds the deck's at every
      speed; its excess is largest where the fastener-passing frequency V/a meets the ladder unit's
      isolator resonance (35.3 Hz, the mass–spring estimate of §3): at the speed of the largest
      excess V/a is within 15 % of it (80 km/h: 35.6 Hz, 90 km/h: 40.0 Hz; the table's speeds are
      10 km/h = 4.4 Hz apart, so the nearest two lie within 13 %).
    * The deck level, slab − ladder: below the paper's 6 dB at every speed (not reproduced: the
      broadband level is set by the girder's lowest modes, where no isolation acts).
    * The peak deck vertical acceleration lower on the ladder than on the slab at 80, 90, 100 km/h.
    * Vehicle trends: the car-body vertical maximum higher on the ladder at every speed; the offload
      factors alike on the two tracks, within 20 % of each other (measured: at most 15.5 %, 100 km/h;
      neither higher at every speed: the same irregularity sample drives both, and the wheel-load
      variation it causes is set by the wheelsets and the rail, which the two tracks share; the
      ladder's offload 1.4–2.3× the slab's that an earlier version reported came from integrating
      the constraint with γ = ½, whose ringing at half the sampling rate grew over the passage);
      the derailment factor small on both (< 0.1; the limit the evaluation module uses, EN 14363's
      0.8, is marked unverified).
    """
    print("\n v  | sleeper-deck | slab-ladder | deck ladder/slab | car body ladder/slab | ΔP/P | Q/P")
    excess = {}
    for v in SPEEDS:
        lad, slab = _s(runs, v, "ladder"), _s(runs, v, "slab")
        excess[v] = lad["sleeper_level_db"] - lad["deck_level_db"]
        d_slab = slab["deck_level_db"] - lad["deck_level_db"]
        print(f"{v:4.0f} | {excess[v]:6.1f} dB | {d_slab:+5.1f} dB | {lad['deck_acc_vertical_max_ms2']:.3f} / "
              f"{slab['deck_acc_vertical_max_ms2']:.3f} | {lad['carbody_acc_vertical_max_ms2']:.3f} / "
              f"{slab['carbody_acc_vertical_max_ms2']:.3f} | {lad['offload_factor_max']:.3f} / "
              f"{slab['offload_factor_max']:.3f} | {lad['derailment_factor_max']:.3f} / {slab['derailment_factor_max']:.3f}")
        assert excess[v] > 0.0, v
        assert d_slab < 6.0, v
        assert lad["carbody_acc_vertical_max_ms2"] > slab["carbody_acc_vertical_max_ms2"], v
        assert lad["offload_factor_max"] == pytest.approx(slab["offload_factor_max"], rel=0.20), v
        assert lad["derailment_factor_max"] < 0.1 and slab["derailment_factor_max"] < 0.1, v
        if v >= 80.0:
            assert slab["deck_acc_vertical_max_ms2"] > lad["deck_acc_vertical_max_ms2"], v
    v_peak = max(excess, key=excess.get)
    f_pass = v_peak / 3.6 / BAY_M
    print(f"largest sleeper − deck at {v_peak:.0f} km/h: V/a = {f_pass:.1f} Hz (isolators {ISOLATOR_HZ} Hz)")
    assert abs(f_pass / ISOLATOR_HZ - 1) < 0.15


@pytest.mark.heavy
@pytest.mark.validation
def test_approach_length_120_m_and_which_car_bodies_remember_the_approach(runs):
    """§6's approach rows: 30 / 60 / 120 m at 80 km/h, ladder.

    The requirement, maxima change by ≤ 2 % when the approach doubles, for 60 → 120 m: the
    deflections, the deck accelerations, ΔP/P, Q/P and the car-body lateral maximum (measured
    ≤ 0.5 %).

    The car-body vertical maximum is held per car, by what each car has run on. The train starts
    with its front 1 m before the bridge, so the later cars start behind the modelled track, on the
    continued rail (statically condensed, massless), and cross
    onto the modelled track `approach` metres before the bridge; a car that starts on the modelled
    track in both runs has run over the same track and profile in both, and its maximum must agree
    to the requirement's 2 % (measured: the first car 0.03 % over 30/60/120 m, the second 0.02 %
    over 60/120 m). A car that starts on the modelled track in one run and crosses the transition in
    the other remembers a different history: its car body (bounce 1.05 Hz, ξ ≈ 0.1, memory
    1/(ξω) ≈ 1.5 s ≈ 33 m at 80 km/h) is in the zone 15-45 m after the transition, where
    e^{−ξω·t} is still 0.26-0.64, so nothing bounds it but its own amplitude: measured up to 37 %
    per car (the second car, 30 → 60 m), and the train's maximum (the largest car) moves by 4 %
    (30 → 60 m) and 7 % (60 → 120 m). The doubling check of test_case_study.py holds that maximum to 5 %, an allowance for
    this history, not a discretisation error; the bound that follows from the physics is the
    per-car one asserted here.
    """
    base, a60, a120 = (runs[(80.0, "ladder", a)] for a in (None, 60.0, 120.0))
    keys = ("span1_mid_deflection_max_mm", "span2_mid_deflection_max_mm", "deck_acc_vertical_max_ms2",
            "deck_acc_lateral_max_ms2", "offload_factor_max", "derailment_factor_max",
            "carbody_acc_lateral_max_ms2")
    for k in keys:
        print(k, base["summary"][k], a60["summary"][k], a120["summary"][k])
        assert a120["summary"][k] == pytest.approx(a60["summary"][k], rel=0.02), k
    print("car-body vertical per car, 30 / 60 / 120 m:", base["car_max"], a60["car_max"], a120["car_max"])
    print("starts on the modelled track:", base["on_model"], a60["on_model"], a120["on_model"])
    checked = 0
    for a, b in ((base, a60), (a60, a120), (base, a120)):
        for c, (on_a, on_b) in enumerate(zip(a["on_model"], b["on_model"])):
            if on_a and on_b:
                assert b["car_max"][c] == pytest.approx(a["car_max"][c], rel=0.02), c
                checked += 1
    # the check is not empty: car 1 in every pair, car 2 in 60/120 (the train's head is 1 m
    # before the bridge, the cars 22.5 m long)
    assert checked >= 4
    # and the cars that cross the transition in one run only are what moves the train's maximum
    moved = [abs(b["car_max"][c] / a["car_max"][c] - 1) for a, b in ((base, a60), (a60, a120))
             for c in range(len(a["car_max"])) if a["on_model"][c] != b["on_model"][c]]
    print(f"cars crossing the transition in one run only: up to {100 * max(moved):.1f} %")


@pytest.mark.heavy
@pytest.mark.validation
def test_more_bridge_modes_do_not_bring_the_papers_ladder_advantage(runs):
    """§7b: with the bridge's modes to 150 Hz (75 modes instead of the file's 38 to 60 Hz) the deck
    level's slab − ladder difference at 80 km/h stays below the paper's 6 dB (measured +1.1 dB,
    against +0.8 dB with 38 modes): the broadband level is set by the girder's lowest modes
    (4-20 Hz), and the modes between 60 and 150 Hz, where the ladder isolates, add little to it.
    The model's number, no reference: the statement is asserted, the values printed."""
    lad, slab = runs[("modes150", "ladder")]["summary"], runs[("modes150", "slab")]["summary"]
    base = _s(runs, 80.0, "slab")["deck_level_db"] - _s(runs, 80.0, "ladder")["deck_level_db"]
    diff = slab["deck_level_db"] - lad["deck_level_db"]
    print(f"\nslab − ladder deck level, 80 km/h: modes to 150 Hz ({lad['modes']} modes) {diff:+.2f} dB, "
          f"to 60 Hz {base:+.2f} dB")
    assert lad["modes"] > 60
    assert diff < 6.0
