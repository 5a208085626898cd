"""The foundation from Python: the package, the moving-load run with its loop in C++, Frýba's series
and the errors on bad input."""
import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import tblad
from tblad import moving_load as ml


def test_package_attributes():
    assert isinstance(tblad.__version__, str) and tblad.__version__.count(".") == 2
    assert isinstance(tblad.has_ida, bool)


def test_rayleigh_coefficients_of_the_paper():
    # Eq. (18) with ξ = 2 %, 4.64 Hz and 5.82 Hz: α = 4π ξ f1 f2/(f1+f2) = 0.6489 1/s and
    # β = ξ/(π (f1+f2)) = 6.086e-4 s (the paper prints 6.091e-4: see docs/validation.md).
    alpha, beta = ml.rayleigh(4.64, 5.82, 0.02)
    assert alpha == pytest.approx(4 * np.pi * 0.02 * 4.64 * 5.82 / (4.64 + 5.82), rel=1e-12)
    assert alpha == pytest.approx(0.6489, abs=5e-5)
    assert beta == pytest.approx(6.086e-4, abs=5e-8)
    assert beta == pytest.approx(0.02 / (np.pi * (4.64 + 5.82)), rel=1e-12)
    # to the digits docs/validation.md §2 prints: α = 0.64886 1/s, β = 6.0862e-4 s
    assert alpha == pytest.approx(0.64886, abs=5e-6) and beta == pytest.approx(6.0862e-4, abs=5e-9)


def test_the_papers_printed_beta_and_alpha_follow_from_no_frequencies_its_printed_ones_round_from():
    # The paper prints α = 0.6489 and β = 6.091e-4 from Eq. (18) with ξ = 2 % and 4.64 / 5.82 Hz;
    # the formula gives β = 6.0862e-4. Could the frequencies it used be unrounded ones? Every pair
    # (f1, f2) that rounds to the printed ones (f1 in [4.635, 4.645], f2 in [5.815, 5.825] Hz) is
    # sampled on a 2001 × 2001 grid (0.005 mHz spacing; α and β vary by < 2e-7 relative between
    # grid points, far inside the printed digits' half-units). β alone, within its printed digits
    # (6.091e-4 ± 5e-8), needs f1 + f2 in [10.4510, 10.4527] Hz (β = ξ/(π(f1+f2))), the lower edge
    # of the rounding's [10.45, 10.47]; there α = 4πξ·f1f2/(f1+f2) is 0.6483-0.6484, never the
    # printed 0.6489 ± 5e-5. So no frequencies consistent with the printed ones give both printed
    # coefficients (docs/validation.md §2): the paper's β is its own slip, and the model uses the
    # formula's value.
    xi = 0.02
    f1 = np.linspace(4.635, 4.645, 2001)[:, None]
    f2 = np.linspace(5.815, 5.825, 2001)[None, :]
    alpha = 4 * np.pi * xi * f1 * f2 / (f1 + f2)
    beta = xi / (np.pi * (f1 + f2))
    beta_ok = np.abs(beta - 6.091e-4) <= 5e-8
    print("alpha where beta prints as 6.091e-4:", alpha[beta_ok].min(), alpha[beta_ok].max())
    assert beta_ok.any()  # β alone can be had, at the rounding's edge ...
    assert (f1 + f2 + 0 * beta)[beta_ok].max() < 10.4528
    assert alpha[beta_ok].max() < 0.6489 - 5e-5  # ... but not with α: 0.64843 at most
    assert not (beta_ok & (np.abs(alpha - 0.6489) <= 5e-5)).any()
    # the printed α alone does follow from the printed frequencies (0.64886 rounds to 0.6489)
    assert np.abs(4 * np.pi * xi * 4.64 * 5.82 / (4.64 + 5.82) - 0.6489) <= 5e-5


@pytest.mark.validation
@pytest.mark.parametrize("alpha_speed", [0.2, 1.0, 2.0])
def test_moving_force_against_fryba_from_python(alpha_speed):
    # One force over a simply supported beam (Frýba 1999 §1): at 64 elements and 400 steps per
    # period the C++ convergence study (tests/cpp/test_moving_load.cpp) shows < 0.7 % of the static
    # deflection; 1 % is the bound.
    L, m, f1, P = 25.0, 1e4, 4.0, 1e5
    EI = (2 * np.pi * f1) ** 2 * m * (L / np.pi) ** 4
    a, b = ml.rayleigh(f1, 4 * f1, 0.02)
    v = alpha_speed * 2 * f1 * L
    res = ml.run(spans_m=[L], EI_nm2=EI, mass_kg_per_m=m, axle_offsets_m=[0.0], axle_loads_n=[P],
                 speed_m_s=v, element_length_m=L / 64, rayleigh_alpha=a, rayleigh_beta=b,
                 dt_s=1 / f1 / 400, t_end_s=L / v + 0.5)
    ref, _ = ml.fryba_midspan(span_m=L, EI_nm2=EI, mass_kg_per_m=m, axle_offsets_m=[0.0],
                              axle_loads_n=[P], speed_m_s=v, times_s=res.time, rayleigh_alpha=a,
                              rayleigh_beta=b, modes=200)
    dst = P * L**3 / (48 * EI)
    assert res.deflection.shape == (res.time.size, 1)
    assert np.max(np.abs(res.deflection[:, 0] - ref)) < 0.01 * dst


@pytest.mark.slow
def test_bench_problem_against_the_benchs_scipy_loop():
    """The benchmark's problem (bench/README.md: 3 × 27 m beam, 0.5 m elements, six cars at 80 km/h,
    dt = 1 ms) run by the tblad engine and by the plain SciPy Newmark loop the benchmark times it
    against (bench/bench_scipy_moving_load.py: its own assembly, splu, the step in Python). The
    same scheme on the same discrete model, so the side-span maximum agrees to rounding: 1e-9
    (measured 7e-11); 322 DOFs and 9522 steps exactly, and the 1.4457 mm docs/validation.md §1
    prints. Times are the benchmark's, not checked here. About 1.5 s (the Python loop)."""
    path = Path(__file__).resolve().parents[2] / "bench" / "bench_scipy_moving_load.py"
    spec = importlib.util.spec_from_file_location("bench_scipy_moving_load", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    spans, m, f1, h, v, dt = [27.0] * 3, 18e3, 4.64, 0.5, 80 / 3.6, 1e-3
    EI = (2 * np.pi * f1) ** 2 * m * (27.0 / np.pi) ** 4
    K, M, _, _ = bench.beam_matrices(spans, EI, m, h)
    f = np.sqrt(scipy.linalg.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, 1])) / (2 * np.pi)
    alpha, beta = ml.rayleigh(f[0], f[1], 0.02)
    offsets, loads = ml.train_axles(6)
    _, steps, n, d_scipy = bench.scipy_run(spans, EI, m, h, offsets, loads, v, dt, alpha, beta)
    res = ml.run(spans_m=spans, EI_nm2=EI, mass_kg_per_m=m, axle_offsets_m=offsets, axle_loads_n=loads,
                 speed_m_s=v, element_length_m=h, rayleigh_alpha=alpha, rayleigh_beta=beta, dt_s=dt)
    d = res.deflection[:, 0].max()
    assert (res.dofs, res.steps) == (n, steps) == (322, 9522)
    assert d == pytest.approx(d_scipy, rel=1e-9)
    assert d * 1e3 == pytest.approx(1.4457, abs=5e-5)


def test_train_axles_layout():
    off, loads = ml.train_axles(2)
    np.testing.assert_allclose(off, [0, 2.5, 15.6, 18.1, 22.5, 25.0, 38.1, 40.6])
    assert loads.sum() == pytest.approx(8 * 132e3)


@pytest.mark.parametrize("kwargs, field", [
    (dict(spans_m=[-27.0]), "spans[0]"),
    (dict(EI_nm2=0.0), "EI"),
    (dict(dt_s=0.0), "dt"),
    (dict(dt_s=-1e-3), "dt"),
    (dict(record_x_m=[30.0]), "record_x[0]"),
    (dict(speed_m_s=-1.0), "speed"),
    (dict(axle_loads_n=[1e5, 1e5]), "loads"),
])
def test_bad_input_names_the_argument(kwargs, field):
    args = dict(spans_m=[27.0], EI_nm2=1e10, mass_kg_per_m=1e4, axle_offsets_m=[0.0],
                axle_loads_n=[1e5], speed_m_s=20.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match="^" + re.escape(field)):
        ml.run(**args)
