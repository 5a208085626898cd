"""The static wheel load on discretely supported rails against the exact periodic-support solution.

Winkler's w(0) = Pβ/(2k) (Hetényi) smears the pads into a continuous foundation k = k_pad/a; the
track model puts them where they are, one every a = 0.625 m. The gap between the two is the
discrete support's effect, a modelling difference, not an error of the code. Here it is computed
exactly instead of allowed for: an infinite Euler–Bernoulli beam on point springs k_s at x_j = j·a
under a point load P at x0, solved by Fourier transform and Poisson summation (the periodic springs
couple each wavenumber η only to η + m·ξ1, ξ1 = 2π/a):

    w(x0) = (P/2π) ∫_{−π/a}^{π/a} [S(η) − k |T(η)|² / (1 + k S(η))] dη,
    S(η) = Σ_m 1/(EI q_m⁴),  T(η) = Σ_m e^{−i q_m x0}/(EI q_m⁴),  q_m = η + m ξ1,  k = k_s/a,

(the spring forces' transform ρ(η) = Σ_j R_j e^{−iηja} = k P T/(1 + k S) follows from
R_j = k_s w(ja) and Poisson's formula Σ_j e^{iθja} = ξ1 Σ_m δ(θ − m ξ1)). Above a spring (x0 = 0)
T = S; mid-bay (x0 = a/2) T = e^{−iηa/2} Σ_m (−1)^m/(EI q_m⁴). The m = 0 term, 1/(EIη⁴), is taken
out of the integrand analytically so that nothing cancels near η = 0. Independent of the track
code: no element, no assembly, one quadrature.

The Hermite rail elements are exact for static point loads at nodes, so the track model's
deflection must equal this solution to round-off; Winkler's then differs from both by the discrete
support's effect, which is therefore a computed number here (−0.537 % above a fastener, +0.979 %
mid-bay at βa = 0.86) and not an allowance. < 1 s.
"""
import math

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from tblad import track as T

P, A, K_PAD, EI = 70e3, 0.625, 60e6, 2.06e11 * 3.217e-5  # N, m, N/m per pad, N·m² (UIC60, Euler)


def periodic_support_deflection(P_n, EI_nm2, k_spring_n_per_m, a_m, x0_m, *, n_eta=200, m_max=4000):
    """Deflection (m, in the load's direction) under a point load P_n at x0_m of an infinite
    Euler–Bernoulli beam on point springs at j·a_m (x0_m = 0: above a spring, a_m/2: mid-bay), by
    the formula of the module docstring: Gauss–Legendre in η over half the Brillouin zone (the
    integrand is even), the sums over m truncated at |m| ≤ m_max (tail ~ m_max⁻³ of the m = ±1
    term, below 1e-11; that term is itself ~1e-3 of w)."""
    if x0_m not in (0.0, a_m / 2):
        raise ValueError(f"x0_m: must be 0 (above a spring) or a_m/2 (mid-bay), got {x0_m!r}")
    k = k_spring_n_per_m / a_m
    xi1 = 2 * math.pi / a_m
    g, wg = np.polynomial.legendre.leggauss(n_eta)
    eta, w_eta = 0.5 * (math.pi / a_m) * (g + 1), 0.5 * (math.pi / a_m) * wg
    m = np.arange(-m_max, m_max + 1)
    m = m[m != 0]
    q4 = EI_nm2 * (eta[:, None] + m[None, :] * xi1) ** 4
    c = np.cos(m * xi1 * x0_m)[None, :]  # e^{−i m ξ1 x0}: ±1 at these two places
    s1 = (1 / q4).sum(axis=1)  # S − 1/(EIη⁴)
    t1 = (c / q4).sum(axis=1)  # T·e^{iηx0} − 1/(EIη⁴)
    e4 = EI_nm2 * eta**4
    # [S − k|T|²/(1 + kS)]·EIη⁴ / EIη⁴ with S² − |T|² = (s1 − t1)(2/(EIη⁴) + s1 + t1), no cancellation
    f = (1 + e4 * s1 + k * (s1 - t1) * (2 + e4 * (s1 + t1))) / (e4 + k * (1 + e4 * s1))
    return P_n / (2 * math.pi) * 2 * float(np.sum(w_eta * f))


def _track_deflection(x0):
    m = T.build_track({"type": "slab", "spans_m": [27.0]})
    f = T.point_load(m, m.rail_at(0, "vertical", x0), -P)
    u = spla.spsolve(sp.csc_matrix(m.K), f)
    d, w = m.rail_at(0, "vertical", x0)
    return -float(w @ u[d])


def test_the_periodic_support_formula_against_its_limits():
    """The formula itself: the quadrature converged (200 against 400 nodes: 1e-12), and two
    limits in closed form. Springs 16 times denser at the same k (βa = 0.054) give Winkler's
    Pβ/(2k), to the first-order discrete-support term (4·4β⁴/(ξ1⁴ + 4β⁴) ≈ 2e-8 there; 1e-6
    asserted). A rail with no bending stiffness (EI × 1e-9) leaves the load to the spring under
    it, w(0) = P/k_s (the neighbours' share falls with EI: 6.5e-9 here; 1e-6 asserted)."""
    for x0 in (0.0, A / 2):
        w200 = periodic_support_deflection(P, EI, K_PAD, A, x0)
        w400 = periodic_support_deflection(P, EI, K_PAD, A, x0, n_eta=400)
        assert w400 == pytest.approx(w200, rel=1e-12)
    k = K_PAD / A
    beta = (k / (4 * EI)) ** 0.25
    dense = periodic_support_deflection(P, EI, K_PAD / 16, A / 16, 0.0)
    assert dense == pytest.approx(P * beta / (2 * k), rel=1e-6)
    soft = periodic_support_deflection(P, EI * 1e-9, K_PAD, A, 0.0)
    assert soft == pytest.approx(P / K_PAD, rel=1e-6)


@pytest.mark.validation
def test_static_wheel_equals_the_exact_discrete_support_solution_and_winklers_gap_is_its_effect():
    """The track model (slab on rigid ground, Euler rail, quarter-bay elements, one 70 kN wheel
    13.4 m into a 27 m span, > 40 m from the track's ends, where e^{−βd} < 1e-25) against the
    periodic-support solution: 1e-9 relative (the same static problem; measured ~3e-14, the sparse
    solve's round-off). Winkler's w(0) then differs from the model by exactly the discrete
    support's effect, a closed-form number held to its printed digits: −0.537 % above a fastener,
    +0.979 % mid-bay (the doc's −0.54 / +0.98 %); its first-order estimate (the m = ±1 aliases of
    the Winkler deflection, ∓4·4β⁴/(ξ1⁴ + 4β⁴) = ∓0.57 %) gets the sign of both and, above a
    fastener, the size to 10 % (mid-bay the second-order term adds +0.4 %)."""
    k = K_PAD / A
    beta = (k / (4 * EI)) ** 0.25
    winkler = P * beta / (2 * k)
    x_above = 0.3125 + 21 * A  # the pads sit at 0.3125 + j·a
    model = {"above": _track_deflection(x_above), "mid": _track_deflection(x_above + A / 2)}
    exact = {"above": periodic_support_deflection(P, EI, K_PAD, A, 0.0),
             "mid": periodic_support_deflection(P, EI, K_PAD, A, A / 2)}
    xi1 = 2 * math.pi / A
    first_order = 16 * beta**4 / (xi1**4 + 4 * beta**4)
    print(f"\nβa = {beta * A:.3f}; Winkler {1e3 * winkler:.4f} mm; first-order effect ∓{100 * first_order:.2f} %")
    for where in ("above", "mid"):
        print(f"{where}: model {1e3 * model[where]:.6f} mm, periodic {1e3 * exact[where]:.6f} mm "
              f"({model[where] / exact[where] - 1:.1e}); against Winkler {100 * (exact[where] / winkler - 1):+.3f} %")
        assert model[where] == pytest.approx(exact[where], rel=1e-9)
    assert exact["above"] / winkler - 1 == pytest.approx(-0.00537, abs=5e-6)
    assert exact["mid"] / winkler - 1 == pytest.approx(+0.00979, abs=5e-6)
    assert exact["above"] / winkler - 1 == pytest.approx(-first_order, rel=0.1)
    assert exact["mid"] > winkler > exact["above"]
