"""Regression pin of the case study (80 km/h, ladder and slab, corresponding contact).

Not a physics check: the numbers in data/case_study_pin.json were computed by the code before a
restructuring of the coupled solver (tools/pin_case_study.py) and must not move when code is
reorganised. Tolerance 1e-9 relative: a reordering of floating-point sums changes results by
~1e-13 relative per step; over 9612 steps of a stable integration that stays far below 1e-9, while
any change of the equations or of the iteration moves some number by more. Regenerated when a
change is meant to move the numbers, last when the constraint's contact iteration started from the
previous step's forces (the same converged solution within the gap tolerance's effect,
test_constraint_warm_start.py: 1.5e-7 relative at most; 2.063 / 2.825 solves per step instead of
2.863 / 2.875).

The acceleration maxima (keys ending in _ms2) also get an absolute floor, ACC_FLOOR: an acceleration
is read out of the Newmark update, a = a0·(u_{n+1} − u_n − dt·v_n) − (1/(2β) − 1)·a_n, with
a0 = 1/(β·dt²) = 4e6 s⁻² (dt = 1 ms, β = 1/4), so one unit in the last place of a car body's
displacement (|u| in [0.125, 0.25) m: 2⁻⁵⁵ m) is a0·2⁻⁵⁵ = 1.1e-10 m/s², 2.4e-9 of a 0.046 m/s²
maximum: above REL. Computing the same matrices' factorisations another way (the setup's banded
solves against the former dense ones) moves three car-body vertical maxima by 1 to 3 such quanta
(measured: 1.11e-10, 1.11e-10, 3.33e-10 m/s², exact multiples of a0·2⁻⁵⁵) and nothing else by
more than REL; the floor allows 8 quanta, 8.9e-10 m/s² (2e-8 of the smallest pinned car-body maximum).
"""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from tblad import case_study as cs

ROOT = Path(__file__).resolve().parents[2]
PIN = json.loads((Path(__file__).parent / "data" / "case_study_pin.json").read_text())
REL = 1e-9
ACC_FLOOR = 8 * 4e6 * 2.0 ** -55  # m/s²: 8 quanta a0·ulp(u) of a car body's displacement


def _close(a, b, floor=1e-300):
    return math.isclose(a, b, rel_tol=REL, abs_tol=floor) or (abs(a - b) <= REL * 1e-6 and abs(b) < 1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("track", ["ladder", "slab"])
def test_case_study_summary_unchanged(track):
    pin = PIN[f"{track}_corresponding"]
    r = cs.run_case(ROOT / "examples/paper_ladder_tbt3352.json", speed_kmh=80, track_type=track,
                    contact="corresponding")
    bad = []
    for k, v in pin.items():
        if k == "channel_rms":
            for name, rms in v.items():
                got = float(np.sqrt(np.mean(np.square(np.where(np.isfinite(r[name]), r[name], 0.0)))))
                if not _close(got, rms):
                    bad.append(f"rms({name}) {got!r} != {rms!r}")
            continue
        got = r.summary[k]
        if isinstance(v, list):
            if len(got) != len(v) or not all(_close(float(x), float(y)) for x, y in zip(got, v)):
                bad.append(f"{k} {got!r} != {v!r}")
        elif not _close(float(got), float(v), ACC_FLOOR if k.endswith("_ms2") else 1e-300):
            bad.append(f"{k} {got!r} != {v!r}")
    assert not bad, "\n".join(bad)
