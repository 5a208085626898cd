"""The rail mesh in the coupled run: the wheel force on smooth rails at the element-passing frequency.

A wheel rolling at V over Hermite rail elements of length h meets a point flexibility that varies
with period h (the interpolation misses the element's own flexibility between nodes; docs/track.md,
"The element-passing argument"): a spurious parametric excitation at V/h, on top of the physical one
at the fastener-passing frequency V/a (a = 0.625 m, 35.6 Hz at 80 km/h) and its harmonics. On
smooth rails nothing else excites the wheel, so the wheel force's amplitude at V/h, compared between
meshes, measures the mesh's error directly: half-bay elements (0.3125 m) put it at 71.1 Hz at
80 km/h, which is also the fastener-passing frequency's 2nd harmonic — the physical part there is
what the finer meshes (whose own V/h lies at 142 and 284 Hz) agree on.
"""
import copy

import numpy as np
import pytest

from tblad import case_study as cs

METRO = "examples/paper_ladder.json"
V = 80.0 / 3.6
BAY = 0.625


def _amplitude(t: np.ndarray, p: np.ndarray, f: float) -> float:
    """Amplitude (N) of the component at f (Hz): Hann-windowed single-frequency DFT."""
    p = p - p.mean()
    w = np.hanning(p.size)
    return float(2.0 * abs(np.sum(w * p * np.exp(-2j * np.pi * f * t))) / w.sum())


def _smooth_runs(track: str, meshes) -> dict:
    """Front left wheel force P (N) of one car at 80 km/h on smooth rails of `track`, per rail
    element length (m), while the front wheelset crosses 30-78 m of the deck (no transient from the
    track's ends): {h: (t, P)}."""
    base = cs.load_case(METRO)
    base["irregularity"] = {"psd": "none"}
    out = {}
    for h in meshes:
        c = copy.deepcopy(base)
        c["tracks"][track]["rail"] = {"element_length_m": h}
        r = cs.run_case(cs.load_case(c), speed_kmh=80.0, track_type=track, n_cars=1)
        x = np.asarray(r["wheelset_x"])[:, 0]
        sel = (x > 30.0) & (x < 78.0)
        out[h] = (np.asarray(r["time"])[sel], np.asarray(r["wheel_P"])[sel, 0])
    return out


@pytest.fixture(scope="module")
def smooth_slab():
    """The slab track, half-, quarter- and eighth-bay rail elements."""
    return _smooth_runs("slab", (BAY / 2, BAY / 4, BAY / 8))


@pytest.mark.validation
@pytest.mark.slow
@pytest.mark.heavy  # 35 s on the shared 2 cores (three one-car runs)
def test_smooth_rail_wheel_force_at_the_element_passing_frequency(smooth_slab):
    half, quarter, eighth = BAY / 2, BAY / 4, BAY / 8
    amp = {h: {f: _amplitude(*smooth_slab[h], f) for f in (V / BAY, V / half, V / quarter, V / eighth)}
           for h in smooth_slab}
    print({h: {round(f, 1): round(a, 1) for f, a in v.items()} for h, v in amp.items()})
    # the physical excitation, fastener passing at V/a = 35.6 Hz, is the same on every mesh (measured
    # 233.4 / 233.7 / 233.7 N: the mesh changes it by 0.1 %; 1 % allowed)
    assert amp[half][V / BAY] == pytest.approx(amp[eighth][V / BAY], rel=0.01)
    assert amp[quarter][V / BAY] == pytest.approx(amp[eighth][V / BAY], rel=0.01)
    # at 71.1 Hz (V/h of half-bay elements) the quarter- and eighth-bay meshes agree on the physical
    # 2nd harmonic of fastener passing (64.9 N both; 2 % allowed), and half-bay elements add the
    # spurious element passing on top: measured 236.5 N, 3.6 times the physical part. The bound
    # (> 2 times) is the signature of the spurious excitation, not a tolerance on a number.
    assert amp[quarter][V / half] == pytest.approx(amp[eighth][V / half], rel=0.02)
    assert amp[half][V / half] > 2.0 * amp[eighth][V / half]
    # quarter-bay elements' own element passing, at 142.2 Hz: 14.3 N against 1.9 N on eighth-bay
    # elements, 12.4 N above them = 5.3 % of the fastener-passing component (bound 10 %, a limit
    # on the spurious part, not a tolerance on a number): the default mesh's residual
    # error in the wheel force, in a band (125-160 Hz) whose deck and sleeper levels move by
    # <= 0.15 dB between the two meshes (docs/validation.md)
    assert amp[quarter][V / quarter] - amp[eighth][V / quarter] < 0.10 * amp[eighth][V / BAY]


@pytest.fixture(scope="module")
def smooth_ladder():
    """The same on the ladder track, for the half- and eighth-bay meshes."""
    return _smooth_runs("ladder", (BAY / 2, BAY / 8))


@pytest.mark.validation
@pytest.mark.slow
@pytest.mark.heavy  # 15-25 s on the shared 2 cores (two one-car runs, and the slab's three)
def test_on_the_ladder_the_parametric_excitation_is_an_order_of_magnitude_smaller(smooth_slab, smooth_ladder):
    # On the ladder the rail and its pads act in series with the soft isolators (docs/track.md), so
    # the point flexibility under the wheel varies little, relatively, along a bay: both parametric
    # excitations, the physical fastener passing at V/a and the half-bay mesh's spurious element
    # passing at V/h, are smaller than on the slab. The statement docs/validation.md §6c makes is
    # "an order of magnitude smaller", asserted as a factor of 10 on each (measured: fastener
    # passing 15 N against 234 N; the spurious part at 71 Hz, a/2 − a/8, under 1 N against 172 N).
    half, eighth = BAY / 2, BAY / 8
    fp = {k: _amplitude(*d[eighth], V / BAY) for k, d in (("slab", smooth_slab), ("ladder", smooth_ladder))}
    spur = {k: _amplitude(*d[half], V / half) - _amplitude(*d[eighth], V / half)
            for k, d in (("slab", smooth_slab), ("ladder", smooth_ladder))}
    print("fastener passing (N):", fp, "spurious element passing at 71 Hz (N):", spur)
    assert fp["ladder"] < 0.1 * fp["slab"]
    assert abs(spur["ladder"]) < 0.1 * spur["slab"]
