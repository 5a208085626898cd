// The Timoshenko rail element and the rail mesh (docs/track.md, "The rail: beam theory and mesh").
// Closed forms: the Timoshenko cantilever's tip deflection PL³/(3EI) + PL/(κGA); the simply supported
// Timoshenko beam's frequency equation (shear and rotary inertia), whose modes are exact sines:
// (κGA·k² − ρA·ω²)(EI·k² + κGA − ρI·ω²) = (κGA·k)², k = nπ/L; the pinned-pinned frequency of a rail on
// discrete supports of pitch a, which is that of one simply supported span (the supports sit at the
// mode's nodes, so their stiffness does not enter): Euler (π/a)²·√(EI/m)/2π.
#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "check.hpp"
#include "tblad/beam.hpp"
#include "tblad/errors.hpp"
#include "tblad/linear_solver.hpp"
#include "tblad/track.hpp"

using namespace tblad;

namespace {

// 60E1 (UIC60) as in RailSpec: vertical bending.
const double kE = 2.06e11, kI = 3.217e-5, kM = 60.64, kA = 7.67e-3, kG = kE / 2.6, kKappa = 0.4;
const double kEI = kE * kI, kKGA = kKappa * kG * kA, kRhoI = kM / kA * kI;

// The lower root ω (rad/s) of the simply supported Timoshenko beam's frequency equation for mode n.
double timoshenko_ss_omega(int n, double L, double EI, double kGA, double m, double rhoI) {
  const double k = n * M_PI / L;
  const double a = m * rhoI, b = -(m * (EI * k * k + kGA) + rhoI * kGA * k * k),
               c = kGA * k * k * (EI * k * k + kGA) - kGA * kGA * k * k;
  return std::sqrt((-b - std::sqrt(b * b - 4 * a * c)) / (2 * a));
}

// First `count` frequencies (Hz) of a simply supported beam of ne equal Timoshenko elements.
std::vector<double> ss_beam_frequencies(double L, int ne, int count) {
  const double h = L / ne, phi = timoshenko_phi(kEI, kKGA, h);
  const int nd = 2 * (ne + 1);
  Mat K = Mat::Zero(nd, nd), M = Mat::Zero(nd, nd);
  const Matrix4 ke = timoshenko_beam_stiffness(kEI, phi, h), me = timoshenko_beam_mass(kM, kRhoI, phi, h, MassKind::Consistent);
  for (int e = 0; e < ne; ++e) {
    K.block<4, 4>(2 * e, 2 * e) += ke;
    M.block<4, 4>(2 * e, 2 * e) += me;
  }
  std::vector<int> free;
  for (int i = 0; i < nd; ++i)
    if (i != 0 && i != nd - 2) free.push_back(i);  // w = 0 at both ends, ψ free
  const int nf = static_cast<int>(free.size());
  Mat Kf(nf, nf), Mf(nf, nf);
  for (int i = 0; i < nf; ++i)
    for (int j = 0; j < nf; ++j) {
      Kf(i, j) = K(free[i], free[j]);
      Mf(i, j) = M(free[i], free[j]);
    }
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat> eig(Kf, Mf);
  std::vector<double> f;
  for (int i = 0; i < count; ++i) f.push_back(std::sqrt(eig.eigenvalues()[i]) / (2 * M_PI));
  return f;
}

// Gauss–Legendre, 5 points on [0, 1]: exact for the degree-6 products of the cubic shape functions.
const double kGx[5] = {0.046910077030668, 0.230765344947158, 0.5, 0.769234655052842, 0.953089922969332};
const double kGw[5] = {0.118463442528095, 0.239314335249683, 0.284444444444444, 0.239314335249683, 0.118463442528095};

// dP/ds of the section-rotation shape functions (differentiated by hand from timoshenko_rotation_shape).
Vector4 rotation_shape_d1(double s, double L, double phi) {
  const double x = s / L, mu = 1 / (1 + phi);
  Vector4 n;
  n << mu * 6 * (2 * x - 1) / (L * L), mu * (6 * x - 4 - phi) / L, -mu * 6 * (2 * x - 1) / (L * L), mu * (6 * x - 2 + phi) / L;
  return n;
}

TrackSpec slab_on_ground(double h, BeamTheory beam) {
  TrackSpec s;
  s.type = TrackType::Slab;
  s.spans = {27.0};
  s.approach = 30.0;
  s.rail.element_length = h;
  s.rail.beam = beam;
  return s;
}

// |receptance| (m/N) of rail 0, vertical, at x on a model on rigid ground, at f (Hz): the rail-0
// vertical block alone (on rigid ground it couples to nothing else).
struct RailBlock {
  Eigen::SparseMatrix<std::complex<double>> K, M, C;
  std::vector<int> local;  // model DOF → block index, −1 outside
};
RailBlock rail_block(const TrackBridgeModel& m) {
  RailBlock b;
  const auto& dofs = m.rail_dofs[0][0];
  b.local.assign(m.ndof, -1);
  for (size_t i = 0; i < dofs.size(); ++i) b.local[dofs[i]] = static_cast<int>(i);
  const int n = static_cast<int>(dofs.size());
  auto sub = [&](const SparseMatrix& a) {
    std::vector<Eigen::Triplet<std::complex<double>>> t;
    for (int k = 0; k < a.outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(a, k); it; ++it)
        if (b.local[it.row()] >= 0 && b.local[it.col()] >= 0) t.emplace_back(b.local[it.row()], b.local[it.col()], it.value());
    Eigen::SparseMatrix<std::complex<double>> s(n, n);
    s.setFromTriplets(t.begin(), t.end());
    return s;
  };
  b.K = sub(m.K);
  b.M = sub(m.M);
  b.C = sub(m.C);
  return b;
}
double receptance(const TrackBridgeModel& m, const RailBlock& b, double x, double f) {
  const double w = 2 * M_PI * f;
  Eigen::SparseMatrix<std::complex<double>> A = b.K - (w * w) * b.M + std::complex<double>(0, w) * b.C;
  A.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<std::complex<double>>> lu(A);
  Eigen::VectorXcd g = Eigen::VectorXcd::Zero(A.rows());
  const PointInterpolation p = m.rail_at(0, RailDirection::Vertical, x);
  for (int i = 0; i < p.n; ++i) g[b.local[p.dofs[i]]] += p.weights[i];
  const Eigen::VectorXcd u = lu.solve(g);
  return std::abs(g.dot(u));
}

// Frequency (Hz) of the largest mid-bay receptance between f0 and f1: a scan, then golden sections.
double peak(const TrackBridgeModel& m, const RailBlock& b, double x, double f0, double f1) {
  double best = f0, hbest = 0;
  for (double f = f0; f <= f1; f += 4.0) {
    const double hf = receptance(m, b, x, f);
    if (hf > hbest) hbest = hf, best = f;
  }
  double lo = best - 4, hi = best + 4;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = hi - g * (hi - lo), d = lo + g * (hi - lo), hc = receptance(m, b, x, c), hd = receptance(m, b, x, d);
  while (hi - lo > 1e-3) {
    if (hc > hd) {
      hi = d, d = c, hd = hc, c = hi - g * (hi - lo), hc = receptance(m, b, x, c);
    } else {
      lo = c, c = d, hc = hd, d = lo + g * (hi - lo), hd = receptance(m, b, x, d);
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// One element, clamped at node 1, tip load P at node 2: the element's stiffness is the exact static
// one of a Timoshenko beam (its shape functions solve the unloaded equations), so the tip deflection is
// PL³/(3EI) + PL/(κGA) and the tip section rotation PL²/(2EI) to round-off, for a slender (φ = 0.005)
// and a shear-dominated (φ = 12) element.
TEST(timoshenko_cantilever_tip_deflection_one_element) {
  const double P = 1e4;
  for (double L : {2.0, 0.0171}) {
    const double phi = timoshenko_phi(kEI, kKGA, L);
    const Matrix4 k = timoshenko_beam_stiffness(kEI, phi, L);
    const Eigen::Matrix2d k22 = k.bottomRightCorner<2, 2>();
    const Eigen::Vector2d u = k22.lu().solve(Eigen::Vector2d(P, 0.0));
    std::printf("  L = %g m, phi = %.4g: tip %.6e m (closed form %.6e)\n", L, phi, u[0],
                P * L * L * L / (3 * kEI) + P * L / kKGA);
    CHECK_REL(u[0], P * L * L * L / (3 * kEI) + P * L / kKGA, 1e-12);
    CHECK_REL(u[1], P * L * L / (2 * kEI), 1e-12);
    // Euler element: the bending part alone
    const Eigen::Vector2d ue = plane_beam_stiffness(kEI, L).bottomRightCorner<2, 2>().lu().solve(Eigen::Vector2d(P, 0.0));
    CHECK_REL(ue[0], P * L * L * L / (3 * kEI), 1e-12);
  }
  CHECK(timoshenko_phi(kEI, HUGE_VAL, 0.3) == 0.0);
}

// φ = 0 (κGA = ∞) without rotary inertia recovers the Euler–Bernoulli element: stiffness and
// consistent mass bit for bit (the closed forms are written as Hermite's plus φ terms), lumped mass and
// shape functions to round-off; the section rotation shape functions become dN/ds.
TEST(phi_zero_recovers_the_euler_element) {
  for (double L : {0.3125, 0.15625, 0.078125, 1.7}) {
    CHECK(timoshenko_beam_stiffness(kEI, 0.0, L) == plane_beam_stiffness(kEI, L));
    CHECK(timoshenko_beam_mass(kM, 0.0, 0.0, L, MassKind::Consistent) == plane_beam_mass(kM, L, MassKind::Consistent));
    const Matrix4 dl = timoshenko_beam_mass(kM, 0.0, 0.0, L, MassKind::Lumped) - plane_beam_mass(kM, L, MassKind::Lumped);
    CHECK(dl.cwiseAbs().maxCoeff() <= 1e-15 * kM * L);
    // continuity: a small φ moves the matrices by O(φ)
    const Matrix4 ks = timoshenko_beam_stiffness(kEI, 1e-9, L) - plane_beam_stiffness(kEI, L);
    CHECK(ks.cwiseAbs().maxCoeff() <= 1e-8 * plane_beam_stiffness(kEI, L).cwiseAbs().maxCoeff());
    double worst = 0;
    for (int i = 0; i <= 20; ++i) {
      const double s = L * i / 20.0;
      worst = std::max(worst, (timoshenko_shape(s, L, 0.0) - hermite_shape(s, L)).cwiseAbs().maxCoeff());
      worst = std::max(worst, L * (timoshenko_shape_d1(s, L, 0.0) - hermite_shape_d1(s, L)).cwiseAbs().maxCoeff());
      worst = std::max(worst, L * L * (timoshenko_shape_d2(s, L, 0.0) - hermite_shape_d2(s, L)).cwiseAbs().maxCoeff());
      worst = std::max(worst, L * (timoshenko_rotation_shape(s, L, 0.0) - hermite_shape_d1(s, L)).cwiseAbs().maxCoeff());
    }
    CHECK(worst <= 1e-14 * std::max(1.0, L));
  }
}

// The element's matrices are the energy integrals of its own shape functions (5-point Gauss, exact
// for these polynomials): K = ∫EI·P'ᵀP' + κGA·(N' − P)ᵀ(N' − P), M = ∫m·NᵀN + ρI·PᵀP; the shear strain
// N' − P is constant along the element; rigid translation and rotation are free of strain.
TEST(element_matrices_are_the_integrals_of_the_shape_functions) {
  for (double L : {0.3125, 0.078125}) {
    const double phi = timoshenko_phi(kEI, kKGA, L);
    Matrix4 K = Matrix4::Zero(), M = Matrix4::Zero();
    for (int q = 0; q < 5; ++q) {
      const double s = kGx[q] * L, w = kGw[q] * L;
      const Vector4 N = timoshenko_shape(s, L, phi), N1 = timoshenko_shape_d1(s, L, phi);
      const Vector4 P = timoshenko_rotation_shape(s, L, phi), P1 = rotation_shape_d1(s, L, phi);
      K += w * (kEI * P1 * P1.transpose() + kKGA * (N1 - P) * (N1 - P).transpose());
      M += w * (kM * N * N.transpose() + kRhoI * P * P.transpose());
      const Vector4 g0 = timoshenko_shape_d1(0.0, L, phi) - timoshenko_rotation_shape(0.0, L, phi);
      CHECK((N1 - P - g0).cwiseAbs().maxCoeff() <= 1e-12 * g0.cwiseAbs().maxCoeff());
    }
    const Matrix4 Kc = timoshenko_beam_stiffness(kEI, phi, L), Mc = timoshenko_beam_mass(kM, kRhoI, phi, L, MassKind::Consistent);
    std::printf("  L = %g m (phi = %.3f): |K - integral|/|K| = %.2e, |M - integral|/|M| = %.2e\n", L, phi,
                (K - Kc).norm() / Kc.norm(), (M - Mc).norm() / Mc.norm());
    CHECK((K - Kc).norm() <= 1e-12 * Kc.norm());
    CHECK((M - Mc).norm() <= 1e-12 * Mc.norm());
    CHECK((Kc * Vector4(1, 0, 1, 0)).norm() <= 1e-9 * Kc.norm());
    CHECK((Kc * Vector4(0, 1, L, 1)).norm() <= 1e-9 * Kc.norm() * L);
    // a rigid translation carries the element's mass m·L, no more (the rotary part sees ψ = 0)
    CHECK_REL(Vector4(1, 0, 1, 0).dot(Mc * Vector4(1, 0, 1, 0)), kM * L, 1e-13);
    const Matrix4 Ml = timoshenko_beam_mass(kM, kRhoI, phi, L, MassKind::Lumped);
    CHECK_REL(Ml(0, 0) + Ml(2, 2), kM * L, 1e-14);
  }
}

// What the nodal interpolation leaves out of a point load's own deflection: the clamped element
// under a unit load at s. Checked against the condensation of two exact elements [0, s], [s, L]
// (their common node's flexibility with both ends clamped), the Euler limit s³b³/(3EI·L³) and the
// mid-element value L³/(192EI) + L/(4κGA).
TEST(clamped_point_flexibility_of_an_element) {
  const double L = 0.3125, phi = timoshenko_phi(kEI, kKGA, L);
  for (double s : {0.01, 0.07, 0.15625, 0.2, 0.3}) {
    const double b = L - s;
    const Matrix4 ka = timoshenko_beam_stiffness(kEI, timoshenko_phi(kEI, kKGA, s), s);
    const Matrix4 kb = timoshenko_beam_stiffness(kEI, timoshenko_phi(kEI, kKGA, b), b);
    const Eigen::Matrix2d kc = ka.bottomRightCorner<2, 2>() + kb.topLeftCorner<2, 2>();
    CHECK_REL(clamped_point_flexibility(s, L, kEI, phi), kc.inverse()(0, 0), 1e-10);
    CHECK_REL(clamped_point_flexibility(s, L, kEI, 0.0), s * s * s * b * b * b / (3 * kEI * L * L * L), 1e-13);
  }
  CHECK_REL(clamped_point_flexibility(L / 2, L, kEI, phi), L * L * L / (192 * kEI) + L / (4 * kKGA), 1e-13);
  CHECK((clamped_point_flexibility(0.0, L, kEI, phi) == 0.0 && clamped_point_flexibility(L, L, kEI, phi) == 0.0));
}

// A simply supported Timoshenko beam (the rail's section, shear and rotary inertia) against the
// closed-form frequency equation, modes 1–3, on 8, 16, 32 elements. The frequencies lie above the
// exact ones (consistent mass: an upper bound) and converge with h²: as h → 0, φ = 12EI/(κGA·h²)
// grows and the element becomes shear-governed, with linear-element accuracy. Checked: the error
// ratio between 16 and 32 elements is 4 ± 0.25 (the asymptotic order), and on 32 elements mode 1 is
// within 0.02 % (measured 0.0153 % on the 0.625 m span, 0.0004 % on 5 m), mode 3 within 0.35 %.
TEST(simply_supported_timoshenko_beam_frequencies) {
  for (double L : {0.625, 5.0}) {
    std::vector<double> exact;
    for (int n = 1; n <= 3; ++n) exact.push_back(timoshenko_ss_omega(n, L, kEI, kKGA, kM, kRhoI) / (2 * M_PI));
    std::printf("  L = %g m: closed form %.3f %.3f %.3f Hz (Euler f1 %.3f Hz)\n", L, exact[0], exact[1], exact[2],
                std::pow(M_PI / L, 2) * std::sqrt(kEI / kM) / (2 * M_PI));
    std::vector<double> prev;
    for (int ne : {8, 16, 32}) {
      const std::vector<double> f = ss_beam_frequencies(L, ne, 3);
      std::vector<double> err;
      for (int i = 0; i < 3; ++i) err.push_back(f[i] / exact[i] - 1);
      std::printf("    %2d elements: %.4f %.4f %.4f Hz, errors %.2e %.2e %.2e\n", ne, f[0], f[1], f[2], err[0], err[1], err[2]);
      for (double e : err) CHECK(e > 0);
      if (ne == 32) {
        // O(h²): each halving divides the error by 4 (± the next-order term, 0.25 on the rail's
        // 0.625 m span, 0.5 on the 5 m one), so the error at 32 elements is bounded by the error
        // measured at 16 over the order's least ratio, e16/3.75 (0.625 m: 1.63e-4 / 1.18e-3 /
        // 3.2e-3 for modes 1-3, measured 1.53e-4 / 1.11e-3 / 2.99e-3); this replaces the earlier
        // fixed 2e-4 and 3.5e-3, which were set above one run's values and followed from nothing
        const double tol = L < 1 ? 0.25 : 0.5;
        for (int i = 0; i < 3; ++i) {
          CHECK_NEAR(prev[i] / err[i], 4.0, tol);
          CHECK(err[i] <= prev[i] / (4.0 - tol));
        }
      }
      prev = err;
    }
  }
}

// rail_at and rail_derivative on Timoshenko rails reproduce any unloaded Timoshenko field exactly:
// ψ quadratic, w' = ψ − 2EI·a2/κGA (EIψ'' + κGA(w' − ψ) = 0), w cubic, set at the nodes and read
// anywhere (value, slope of the deflection line, its curvature); the Hermite reading of the same
// nodal values misses the shear part of the slope.
TEST(timoshenko_rail_at_reproduces_the_unloaded_field) {
  TrackSpec s = slab_on_ground(0.3125, BeamTheory::Timoshenko);
  s.spans = {10.0};
  s.approach = 5.0;
  const TrackBridgeModel m = build_track(s, nullptr);
  CHECK(m.rail_beam == BeamTheory::Timoshenko);
  CHECK_REL(m.rail_kGA[0], kKGA, 1e-14);
  CHECK_REL(m.rail_rhoI[0], kRhoI, 1e-14);
  const double a0 = 1e-4, a1 = 2e-5, a2 = -3e-6, b0 = 2e-4, EI = m.rail_EI[0], kGA = m.rail_kGA[0];
  const double g = -2 * EI * a2 / kGA;  // the constant shear strain
  auto psi = [&](double x) { return a0 + a1 * x + a2 * x * x; };
  auto w = [&](double x) { return b0 + (a0 + g) * x + a1 * x * x / 2 + a2 * x * x * x / 3; };
  auto w1 = [&](double x) { return psi(x) + g; };
  auto w2 = [&](double x) { return a1 + 2 * a2 * x; };
  Vec u = Vec::Zero(m.ndof);
  for (size_t i = 0; i < m.rail_nodes.size(); ++i) {
    u[m.rail_dofs[0][0][2 * i]] = w(m.rail_nodes[i]);
    u[m.rail_dofs[0][0][2 * i + 1]] = psi(m.rail_nodes[i]);
  }
  double e0 = 0, e1 = 0, e2 = 0, hermite_slope = 0;
  for (double x = m.x_begin; x <= m.x_end; x += 0.0137) {
    e0 = std::max(e0, std::fabs(gather(m.rail_at(0, RailDirection::Vertical, x), u) - w(x)));
    CHECK(gather(m.rail_derivative(0, RailDirection::Vertical, x, 0), u) == gather(m.rail_at(0, RailDirection::Vertical, x), u));
    e1 = std::max(e1, std::fabs(gather(m.rail_derivative(0, RailDirection::Vertical, x, 1), u) - w1(x)));
    e2 = std::max(e2, std::fabs(gather(m.rail_derivative(0, RailDirection::Vertical, x, 2), u) - w2(x)));
    const auto e = std::upper_bound(m.rail_nodes.begin(), m.rail_nodes.end(), x) - m.rail_nodes.begin() - 1;
    if (e >= 0 && e + 1 < static_cast<long>(m.rail_nodes.size())) {
      const double L = m.rail_nodes[e + 1] - m.rail_nodes[e];
      const Vector4 d(u[m.rail_dofs[0][0][2 * e]], u[m.rail_dofs[0][0][2 * e + 1]], u[m.rail_dofs[0][0][2 * e + 2]],
                      u[m.rail_dofs[0][0][2 * e + 3]]);
      hermite_slope = std::max(hermite_slope, std::fabs(hermite_shape_d1(x - m.rail_nodes[e], L).dot(d) - w1(x)));
    }
  }
  std::printf("  max errors: w %.2e m, w' %.2e, w'' %.2e 1/m; Hermite slope off by up to %.2e (shear strain %.2e)\n", e0,
              e1, e2, hermite_slope, g);
  CHECK((e0 < 1e-15 && e1 < 1e-15 && e2 < 1e-15));
  CHECK(hermite_slope > 0.1 * std::fabs(g));
  CHECK_THROWS(m.rail_derivative(0, RailDirection::Vertical, 1.0, 3), InputError);
  // Euler rails: rail_derivative is the Hermite reading (what the coupled run's rail_derivative_at does)
  const TrackBridgeModel me = build_track(slab_on_ground(0.3125, BeamTheory::Euler), nullptr);
  const PointInterpolation p = me.rail_derivative(1, RailDirection::Lateral, 3.21, 1);
  CHECK(p.n == 4);
}

// The rail_local_flexibility correction: with it the static point flexibility anywhere equals what a
// mesh with a node at that point gives (the elements are nodally exact statically), for both
// theories; without it the coarse Timoshenko mesh misses h/(4κGA) + h³/(192EI) at mid-element.
TEST(local_flexibility_completes_the_static_point_flexibility) {
  for (BeamTheory beam : {BeamTheory::Euler, BeamTheory::Timoshenko}) {
    const TrackBridgeModel coarse = build_track(slab_on_ground(0.3125, beam), nullptr);
    const TrackBridgeModel fine = build_track(slab_on_ground(0.15625, beam), nullptr);
    const double x = 0.3125 + 21 * 0.625 + 0.15625;  // mid-element of the coarse mesh, a node of the fine one
    auto flex = [&](const TrackBridgeModel& m) {
      const PointInterpolation p = m.rail_at(0, RailDirection::Vertical, x);
      Vec f = Vec::Zero(m.ndof);
      scatter(p, 1.0, f);
      auto s = make_solver(SolverKind::Cholmod);
      s->compute(m.K);
      Vec u;
      s->solve(f, u);
      return gather(p, u);
    };
    const double hc = flex(coarse), hf = flex(fine), loc = coarse.rail_local_flexibility(RailDirection::Vertical, x);
    const double expect = std::pow(0.3125, 3) / (192 * kEI) + (beam == BeamTheory::Timoshenko ? 0.3125 / (4 * kKGA) : 0.0);
    std::printf("  %s: coarse %.6e + local %.4e = %.6e m/N; node of the fine mesh %.6e m/N (missing %.2f %%)\n",
                to_string(beam), hc, loc, hc + loc, hf, 100 * loc / hf);
    CHECK_REL(loc, expect, 1e-12);
    CHECK_REL(hc + loc, hf, 1e-9);
    CHECK(fine.rail_local_flexibility(RailDirection::Vertical, x) == 0.0);
  }
}

// The pinned-pinned frequency of the discretely supported rail (slab track on rigid ground, 87 m,
// the peak of the mid-bay receptance near the track's middle) against the simply supported span
// a = 0.625 m: Euler 1329.35 Hz, Timoshenko (κ = 0.4, rotary inertia) 1003.99 Hz. The model differs
// from these by the mesh error (Euler O(h⁴), Timoshenko O(h²): measured +0.39 / +0.02 / +0.0016 %
// and +4.0 / +0.98 / +0.24 % on 0.3125 / 0.15625 / 0.078125 m) and by the finite track (the peak is a
// cluster of modes near the band edge, ~0.005 %). Tolerances: Euler on the default mesh 0.1 %,
// Timoshenko on 0.078125 m 0.4 %, and the Timoshenko error falls 4 ± 1 times per halving.
TEST(pinned_pinned_frequency_of_the_discretely_supported_rail) {
  const double a = 0.625, x = 0.3125 + 21 * a + a / 2;
  const double f_euler = std::pow(M_PI / a, 2) * std::sqrt(kEI / kM) / (2 * M_PI);
  const double f_tim = timoshenko_ss_omega(1, a, kEI, kKGA, kM, kRhoI) / (2 * M_PI);
  CHECK_NEAR(f_euler, 1329.35, 0.01);
  CHECK_NEAR(f_tim, 1003.99, 0.01);
  const TrackSpec def = slab_on_ground(RailSpec().element_length, BeamTheory::Euler);
  const TrackBridgeModel me = build_track(def, nullptr);
  const double pe = peak(me, rail_block(me), x, 1200, 1450);
  std::printf("  Euler (h = %g m): %.2f Hz (closed form %.2f, %+.3f %%)\n", def.rail.element_length, pe, f_euler,
              100 * (pe / f_euler - 1));
  CHECK_REL(pe, f_euler, 1e-3);
  std::vector<double> err;
  for (double h : {0.15625, 0.078125}) {
    const TrackBridgeModel mt = build_track(slab_on_ground(h, BeamTheory::Timoshenko), nullptr);
    const double pt = peak(mt, rail_block(mt), x, 900, 1150);
    err.push_back(pt / f_tim - 1);
    std::printf("  Timoshenko (h = %g m): %.2f Hz (closed form %.2f, %+.3f %%)\n", h, pt, f_tim, 100 * err.back());
  }
  CHECK(std::fabs(err[1]) < 4e-3);
  CHECK_NEAR(err[0] / err[1], 4.0, 1.0);
}

// Timoshenko rails in the assembled model: symmetric matrices, K positive definite on its pads,
// gravity still the rails' weight (a rigid translation has ψ = 0: no rotary term), the lateral
// direction with its own κ; a ladder track builds too.
TEST(timoshenko_rails_in_the_track_model) {
  for (TrackType type : {TrackType::Slab, TrackType::Ladder}) {
    TrackSpec s = slab_on_ground(0.15625, BeamTheory::Timoshenko);
    s.type = type;
    s.spans = {27.0, 27.0, 27.0};
    const TrackBridgeModel m = build_track(s, nullptr);
    const SparseMatrix kt = m.K.transpose(), mt = m.M.transpose();
    CHECK(((m.K - kt).norm() == 0.0 && (m.M - mt).norm() == 0.0));
    CHECK(make_solver(SolverKind::Cholmod) != nullptr);
    auto solver = make_solver(SolverKind::Cholmod);
    solver->compute(m.K);
    double rail_weight = 0;
    for (int r = 0; r < 2; ++r)
      for (size_t i = 0; i < m.rail_nodes.size(); ++i) rail_weight += m.gravity[m.rail_dofs[r][0][2 * i]];
    CHECK_REL(rail_weight, -9.81 * 2 * kM * (m.x_end - m.x_begin), 1e-12);
    CHECK_REL(m.rail_kGA[1], 0.6 * kG * kA, 1e-14);
    CHECK_REL(m.rail_rhoI[1], kM / kA * 5.24e-6, 1e-14);
  }
  // Euler stays the default and carries no shear data
  const TrackBridgeModel m = build_track(slab_on_ground(0.3125, BeamTheory::Euler), nullptr);
  CHECK((m.rail_beam == BeamTheory::Euler && std::isinf(m.rail_kGA[0]) && m.rail_rhoI[0] == 0.0));
  CHECK(RailSpec().beam == BeamTheory::Euler);
}

// Bad rail input names the case-file field.
TEST(timoshenko_fields_are_validated) {
  auto field_of = [](const TrackSpec& s) {
    try {
      s.validate();
    } catch (const InputError& e) {
      return std::string(e.field());
    }
    return std::string("(none)");
  };
  TrackSpec s = slab_on_ground(0.15625, BeamTheory::Timoshenko);
  CHECK(field_of(s) == "(none)");
  { TrackSpec t = s; t.rail.area = 0.0; CHECK(field_of(t) == "track.rail.area_m2"); }
  { TrackSpec t = s; t.rail.shear_modulus = -1.0; CHECK(field_of(t) == "track.rail.shear_modulus_pa"); }
  { TrackSpec t = s; t.rail.shear_coefficient_vertical = 1.2; CHECK(field_of(t) == "track.rail.shear_coefficient_vertical"); }
  { TrackSpec t = s; t.rail.shear_coefficient_lateral = 0.0; CHECK(field_of(t) == "track.rail.shear_coefficient_lateral"); }
  CHECK(beam_theory_from_string("timoshenko") == BeamTheory::Timoshenko);
  CHECK_THROWS(beam_theory_from_string("rayleigh"), InputError);
  CHECK_REL(RailSpec().G(), 2.06e11 / 2.6, 1e-15);
}
