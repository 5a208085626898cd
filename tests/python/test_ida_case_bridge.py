"""The SUNDIALS IDA cross-check of the coupled run on the case bridge.

One car of the case study (examples/paper_ladder.json: ladder track, TB/T 3352 geometry plus rail
roughness, hertz-creep contact, 80 km/h) enters the side span: the front wheelset starts 1 m before
the bridge and the run stops after STRETCH_S, with the front bogie on span 1. The same coupled
equations are integrated by Newmark (dt = 0.25 ms: over the whole passage its deck accelerations
are within 1.2 % of a tight IDA run, against 4.9-5.0 % at the case's 0.5 ms and 12 % at 1 ms)
and by IDA (BDF2 with the contact forces' Jacobian in Newton's matrix, rtol 1e-7, atol 1e-8 m:
within 1.1 % of rtol 1e-8, atol 1e-9 in the deck accelerations, 3e-6 in the deflections).

Two bounds, at every recorded instant (1 ms), relative to the channel's peak: the cross-check's
acceptance criteria (docs/validation.md, section 6: the girder mid-span deflection within 1 % of
its peak change, the deck and car-body accelerations within 5 %), and the two integrators' own
errors, which are much smaller where the channel converges fast:
* Newmark's, estimated on this stretch by a second Newmark run at twice the step (the case's
  0.5 ms): with an error C·dt^p, e(dt) = |N(2dt) − N(dt)|/(2^p − 1). p from the whole passage
  (docs/validation.md, section 6: 1 / 0.5 / 0.25 / 0.125 ms): 2 for the deck accelerations
  (12.0 → 4.9-5.0 → 1.1-1.2 → 0.16-0.21 %), 1 for the car body (lateral 1.07 / 0.54 / 0.26 %: the
  contact rates' backward differences are first order; the vertical, 0.034 / 0.0085 / 0.0023 %,
  converges at second order, and p = 1 gives it the larger estimate) and for the girder deflection
  (second order over the passage, first order on this stretch: the smaller p, the larger the
  estimate). Held at twice the estimate.
* IDA's at rtol 1e-7, atol 1e-8: its difference from rtol 1e-8, atol 1e-9 over the whole passage
  (section 6), the larger of its two measurements (this version: 2.8e-6 / 1.07 % / 0.002 % /
  0.02 %; the earlier one 3e-6 / 1.3 % / 0.002 % / 0.03 %): 3e-6 of the deflection, 1.3 % of the
  deck accelerations, 0.002 % / 0.03 % of the car body's vertical / lateral acceleration.
Measured on this stretch: deflection 0.0008 %, deck 0.55 % (vertical) and 0.69 % (lateral), car
body 0.09 % (vertical) and 0.17 % (lateral); IDA ~24 s (6644 steps), Newmark ~5 s (+ ~2.5 s at
0.5 ms). The whole one-car passage (5.1 s, IDA ~1.6 min and ~3 min at rtol 1e-8) is measured in
docs/validation.md, not run here.
"""
import time

import numpy as np
import pytest

import tblad
from tblad import _core
from tblad import case_study as cs

pytestmark = [
    pytest.mark.slow,
    pytest.mark.heavy,  # ~31 s: IDA over 0.75 s of the case
    pytest.mark.validation,
    pytest.mark.ida,
    pytest.mark.skipif(not tblad.has_ida, reason="tblad was built without SUNDIALS IDA"),
]

CASE = "examples/paper_ladder.json"
STRETCH_S = 0.75      # s of the passage (the front wheelset from 1 m before to ~16 m into span 1)
NEWMARK_DT = 2.5e-4   # s
RECORD_S = 1e-3       # s between the compared samples
#: Newmark's convergence order per channel and IDA's error (relative to the channel's peak), the
#: module docstring's
ORDER = {"girder": 1, "deck": 2, "carbody_acc_z": 1, "carbody_acc_y": 1}
IDA_ERROR = {"girder": 3e-6, "deck": 0.013, "carbody_acc_z": 2e-5, "carbody_acc_y": 3e-4}


def _tolerance(coarse, fine, peak, kind):
    """Twice Newmark's estimated error at NEWMARK_DT plus IDA's, as a fraction of the peak."""
    newmark = np.abs(coarse - fine).max() / (2 ** ORDER[kind] - 1)
    return (2 * newmark + IDA_ERROR[kind] * peak) / peak


@pytest.fixture(scope="module")
def runs():
    case = cs.load_case(CASE)
    cm = cs.build_case(case, speed_kmh=80, track_type="ladder", contact="hertz-creep", n_cars=1)
    o = cm.options
    # IDA needs every wheel on the modelled track: the rear wheelset starts ~19 m behind the front
    # one, inside the approach (the track starts at cm.track.x_begin = -30 m)
    o.x_front_start = cm.track.bridge_begin - 1.0
    o.x_last_end = cm.track.bridge_end + 5.0
    rear = o.x_front_start - 19.0
    assert rear > cm.track.x_begin
    # Newmark at twice the step first (its error estimate), then at NEWMARK_DT
    o.dt = 2 * NEWMARK_DT
    o.record_every = int(round(RECORD_S / o.dt))
    o.max_steps = int(round(STRETCH_S / o.dt))
    coarse = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, o)
    o.dt = NEWMARK_DT
    o.record_every = int(round(RECORD_S / o.dt))
    o.max_steps = int(round(STRETCH_S / o.dt))
    t0 = time.perf_counter()
    newmark = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, o)
    t_newmark = time.perf_counter() - t0
    # IDA records at the same times (every record_every * dt) over the same steps * dt
    ida_opts = _core.IdaOptions()
    ida_opts.rtol = 1e-7
    ida_opts.atol = 1e-8
    t0 = time.perf_counter()
    ida = _core.simulate_coupled_ida(cm.track, cm.train, cm.irregularity, o, ida_opts)
    t_ida = time.perf_counter() - t0
    np.testing.assert_allclose(coarse.time, newmark.time, rtol=0, atol=1e-9)
    return newmark, ida, t_newmark, t_ida, coarse


def _probe(res, name):
    names = list(res.probe_names)
    assert name in names, f"{name} not among {names}"
    return names.index(name)


def test_ida_ran_with_the_contact_jacobian(runs):
    newmark, ida, t_newmark, t_ida, _ = runs
    st = ida.ida_stats
    print(f"\nNewmark {t_newmark:.1f} s; IDA {t_ida:.1f} s: {st.steps} steps (mean {st.mean_step:.2e} s), "
          f"{st.nonlinear_iterations} Newton iterations, {st.nonlinear_failures} Newton failures, "
          f"{st.error_test_failures} error-test failures, {st.jacobian_evaluations} Jacobians, "
          f"{st.symbolic_analyses} KLU analyses")
    assert st.force_jacobian
    assert st.last_order <= 2            # BDF2: A-stable for the rails' undamped high modes
    assert st.symbolic_analyses > 1      # the contact pattern moved with the wheels
    np.testing.assert_allclose(ida.time, newmark.time, rtol=0, atol=1e-9)
    assert abs(newmark.time[-1] - STRETCH_S) < 1e-9


def test_girder_deflection_agrees_within_the_integrators_errors(runs):
    # girder mid-span deflection change from the static start on the span the car enters (the
    # other spans move by under a tenth of it), within 1 % of its peak change
    newmark, ida, _, _, coarse = runs
    k = _probe(newmark, "girder.vertical.span1")
    dn = newmark.probe_disp[:, k] - newmark.probe_disp[0, k]
    di = ida.probe_disp[:, k] - ida.probe_disp[0, k]
    dc = coarse.probe_disp[:, k] - coarse.probe_disp[0, k]
    peak = np.abs(dn).max()
    diff = np.abs(dn - di).max()
    tol = _tolerance(dc, dn, peak, "girder")
    print(f"\ngirder span 1: peak change {peak * 1e3:.4f} mm, max difference {100 * diff / peak:.4f} % "
          f"(tolerance {100 * tol:.4f} %)")
    assert peak > 1e-4
    assert diff <= 0.01 * peak and diff <= tol * peak


@pytest.mark.parametrize("probe", ["deck.vertical.span1", "deck.lateral.span1"])
def test_deck_acceleration_agrees_within_the_integrators_errors(runs, probe):
    newmark, ida, _, _, coarse = runs
    k = _probe(newmark, probe)
    an, ai = newmark.probe_acc[:, k], ida.probe_acc[:, k]
    peak = np.abs(an).max()
    diff = np.abs(an - ai).max()
    tol = _tolerance(coarse.probe_acc[:, k], an, peak, "deck")
    print(f"\n{probe}: peak {peak:.4g} m/s^2, max difference {100 * diff / peak:.3f} % (tolerance {100 * tol:.2f} %)")
    assert peak > 0
    assert diff <= 0.05 * peak and diff <= tol * peak


@pytest.mark.parametrize("component", ["carbody_acc_z", "carbody_acc_y"])
def test_carbody_acceleration_agrees_within_the_integrators_errors(runs, component):
    newmark, ida, _, _, coarse = runs
    an, ai = getattr(newmark, component)[:, 0], getattr(ida, component)[:, 0]
    peak = np.abs(an).max()
    diff = np.abs(an - ai).max()
    tol = _tolerance(getattr(coarse, component)[:, 0], an, peak, component)
    print(f"\n{component}: peak {peak:.4g} m/s^2, max difference {100 * diff / peak:.3f} % (tolerance {100 * tol:.3f} %)")
    assert peak > 0
    assert diff <= 0.05 * peak and diff <= tol * peak
