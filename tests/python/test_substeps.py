"""A step whose contact iteration does not converge is retried in sub-steps (run.substep_levels).

The case: one car of the TB/T-geometry variant (examples/paper_ladder_tbt3352.json) at 80 km/h on
the ladder with hertz-creep, whose steps need 2.4 true solves on average at dt = 1 ms. With
`max_iterations` 2 (two true solves per step allowed) about a third of the steps do not converge at
dt; at dt/2 the forces change half as much per step, and every half step converges in two. So:

- without sub-steps, those steps are unconverged (recorded with `on_nonconvergence: continue`);
- with sub-steps, none is: every failed step is taken as two converged steps of dt/2, and the run's
  indices agree with the fully converged run at dt (max_iterations 50) within 1 %. No closed form
  bounds this: a sub-stepped run mixes two step sizes, and at each switch the rails' modes near the
  sampling rate, which the trapezoidal rule leaves undamped, see a disturbance of the order of the
  step's change of acceleration. Measured: Q/P 0.13 %, ΔP/P 3.4e-4 (24 N of a 69.6 kN wheel), while
  the fully converged runs at dt and dt/2 differ by 0.16 % and 4e-8. The 1 % is an allowance, a
  fifth of the 5 % to which the indices' dt convergence is held (validation.md §6b);
- a step that fails at every level names the levels in its message.
"""
import pytest

from tblad import _core
from tblad import case_study as cs

TBT = "examples/paper_ladder_tbt3352.json"
KEYS = ["derailment_factor_max", "offload_factor_max", "carbody_acc_vertical_max_ms2",
        "carbody_acc_lateral_max_ms2"]


def _run(dt=1e-3, **run):
    case = cs.load_case(TBT)
    case["run"].update(run, on_nonconvergence="continue")
    return cs.run_case(case, speed_kmh=80.0, track_type="ladder", contact="hertz-creep", n_cars=1,
                       dt_s=dt).summary


@pytest.fixture(scope="module")
def runs():
    return {"full": _run(), "half": _run(dt=5e-4), "two": _run(max_iterations=2, substep_levels=0),
            "two_sub": _run(max_iterations=2, substep_levels=3)}


def test_failed_steps_converge_as_sub_steps(runs):
    assert runs["full"]["unconverged_steps"] == 0 and runs["full"]["substepped_steps"] == 0
    assert runs["two"]["unconverged_steps"] > 1000, runs["two"]["unconverged_steps"]
    sub = runs["two_sub"]
    print(f"max_iterations 2: {runs['two']['unconverged_steps']} unconverged without sub-steps; with "
          f"them {sub['unconverged_steps']}, {sub['substepped_steps']} steps split (finest level "
          f"{sub['substep_depth_max']})")
    assert sub["unconverged_steps"] == 0
    assert sub["substepped_steps"] > 1000
    assert sub["substep_depth_max"] >= 1
    for k in KEYS:
        full, half = runs["full"][k], runs["half"][k]
        rel = abs(sub[k] / full - 1)
        print(f"{k}: sub-stepped {sub[k]:.6g}, converged at dt {full:.6g} ({100 * rel:.3f} % off), "
              f"at dt/2 {half:.6g}")
        assert rel <= 0.01, (k, sub[k], full, half)


def test_a_step_that_fails_at_every_level_names_them():
    case = cs.load_case(TBT)
    case["run"].update(max_iterations=1, substep_levels=3)
    with pytest.raises(_core.SimulationError, match=r"did not converge at t = .* in sub-steps down to dt/8"):
        cs.run_case(case, speed_kmh=80.0, track_type="ladder", contact="hertz-creep", n_cars=1)


def test_substep_levels_out_of_range_is_refused():
    case = cs.load_case(TBT)
    case["run"]["substep_levels"] = 9
    with pytest.raises(ValueError, match=r"run\.substep_levels"):
        cs.build_case(case)
