// The 3-D frame bridge: frequencies against closed forms (Euler–Bernoulli beams: Blevins, Formulas
// for Natural Frequency and Mode Shape, Table 8-1 and §8.4 for continuous spans; St-Venant torsion
// f_n = n/(2L)·√(GJ/ρIp)), the rigid links of the bearings against a two-DOF closed form, the static
// influence line against Timoshenko's formula, Rayleigh damping (Eq. 18), mass normalisation, the
// modal moving-force run against the full FE Newmark run, and the errors on bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "check.hpp"
#include "tblad/bridge.hpp"
#include "tblad/damping.hpp"
#include "tblad/errors.hpp"

using namespace tblad;

namespace {

constexpr double kE = 3.45e10, kG = 1.4375e10;

GirderSpec beam_girder() {
  GirderSpec g;
  g.E = kE;
  g.G = kG;
  g.A = 5.0;
  g.Iy = 2.5;
  g.Iz = 25.0;
  g.J = 5.0;
  g.mass = 13000.0;
  g.polar_mass = 8.0e4;
  g.added_mass = 6000.0;
  g.added_polar_mass = 4.0e4;
  return g;
}

// Fork supports on rigid ground: one bearing on the shear-centre line (bearing_depth 0) rigid in
// y, z and roll; x rigid at the left end only; bending rotations free.
SupportSpec fork(bool fix_x) {
  SupportSpec s;
  BearingSpec b;
  b.y = 0.0;
  b.stiffness.k = {fix_x ? kRigid : 0.0, kRigid, kRigid, kRigid, 0.0, 0.0};
  s.bearings = {b};
  return s;
}

FrameBridgeSpec fork_supported(const std::vector<double>& spans, double h) {
  FrameBridgeSpec s;
  s.spans = spans;
  s.girder = beam_girder();
  s.element_length = h;
  for (size_t i = 0; i <= spans.size(); ++i) s.supports.push_back(fork(i == 0));
  return s;
}

std::vector<double> of_kind(const FrameModes& m, const std::string& kind) {
  std::vector<double> f;
  for (int i = 0; i < m.frequencies_hz.size(); ++i)
    if (m.kinds[i] == kind) f.push_back(m.frequencies_hz[i]);
  return f;
}

// f_n = (λ_n L)²/(2π L²)·√(EI/m)
double beam_frequency(double lambda_l, double L, double EI, double m) {
  return lambda_l * lambda_l / (2 * M_PI * L * L) * std::sqrt(EI / m);
}

// A 3 × 27 m continuous girder on two bearings per line (±1.6 m, 1.05 m under the shear centre),
// piers 6.4 m on pile springs, rigid abutments: the shape of the case bridge (the case file itself
// is checked from Python, tests/python/test_bridge.py).
FrameBridgeSpec viaduct(double h) {
  FrameBridgeSpec s;
  s.spans = {27, 27, 27};
  s.girder = beam_girder();
  s.girder.Iy = 2.6;
  s.bearing_depth = 1.05;
  s.element_length = h;
  PierSpec p;
  p.height = 6.4;
  p.width_x = 2.0;
  p.width_y = 3.6;
  p.E = 3.25e10;
  p.G = 3.25e10 / 2.4;
  p.density = 2600;
  Spring6 fnd;
  fnd.k = {2.4e9, 2.4e9, 1.2e10, 8.2e10, 3.1e10, 3.0e10};
  for (int i = 0; i < 4; ++i) {
    SupportSpec sup;
    for (double y : {-1.6, 1.6}) {
      BearingSpec b;
      b.y = y;
      b.stiffness.k = {i == 0 ? 5e9 : 0.0, 2.5e9, 1.0e10, 0.0, 0.0, 0.0};
      sup.bearings.push_back(b);
    }
    sup.has_pier = (i == 1 || i == 2);
    sup.pier = p;
    sup.foundation = fnd;
    s.supports.push_back(sup);
  }
  return s;
}

MovingForceTrain paper_train(double speed_kmh) {
  // six 22.5 m cars, four 132 kN axles each: 2s = 15.6 m, 2d = 2.5 m (tblad.moving_load.train_axles)
  MovingForceTrain t;
  for (int c = 0; c < 6; ++c)
    for (double o : {0.0, 2.5, 15.6, 18.1}) {
      t.offsets.push_back(22.5 * c + o);
      t.loads.push_back(132e3);
    }
  t.speed = speed_kmh / 3.6;
  return t;
}

double max_abs(const Mat& m, int col) { return m.col(col).cwiseAbs().maxCoeff(); }

// Relative frequency error of cubic Hermite beam elements (consistent mass) of length h for a mode
// of wavenumber k: (kh)⁴/1440, the leading term (the eigenvalue's is (kh)⁴/720).
double hermite_frequency_error(double k, double h) { return std::pow(k * h, 4) / 1440.0; }

}  // namespace

TEST(simply_supported_vertical_lateral_torsional_frequencies_match_closed_forms) {
  const double L = 20.0;
  FrameBridge b(fork_supported({L}, 0.5));
  const FrameModes m = solve_modes(b, 0, 120.0);
  const auto s = b.spec().girder.section();
  const auto fv = of_kind(m, "vertical"), fl = of_kind(m, "lateral"), ft = of_kind(m, "torsional");
  CHECK(fv.size() >= 3);
  CHECK(fl.size() >= 1);
  CHECK(ft.size() >= 2);
  // Hermite cubics with consistent mass overestimate a mode of wavenumber k by (kh)⁴/1440 (the
  // leading term of the element's dispersion relation; next term O(h⁶)): 2.6e-8 / 4.2e-7 /
  // 2.1e-6 for n = 1, 2, 3 at h = L/40; tolerance 1.5× that bound (as for torsion below) + 1e-9
  // (the eigen-solver's rounding); λL = nπ.
  for (int n = 1; n <= 3 && n <= static_cast<int>(fv.size()); ++n) {
    const double ref = beam_frequency(n * M_PI, L, s.E * s.Iy, s.mass);
    const double bound = hermite_frequency_error(n * M_PI / L, 0.5);
    std::printf("  vertical %d: %.6f Hz vs %.6f Hz (%.2e, bound %.1e)\n", n, fv[n - 1], ref, fv[n - 1] / ref - 1, bound);
    CHECK_REL(fv[n - 1], ref, 1.5 * bound + 1e-9);
  }
  for (int n = 1; n <= static_cast<int>(fl.size()) && n <= 2; ++n) {
    const double ref = beam_frequency(n * M_PI, L, s.E * s.Iz, s.mass);
    const double bound = hermite_frequency_error(n * M_PI / L, 0.5);
    std::printf("  lateral %d: %.6f Hz vs %.6f Hz (%.2e, bound %.1e)\n", n, fl[n - 1], ref, fl[n - 1] / ref - 1, bound);
    CHECK_REL(fl[n - 1], ref, 1.5 * bound + 1e-9);
  }
  // Linear torsion elements with consistent inertia overestimate by ≈ (nπh/L)²/24: 2.6e-4 for
  // n = 1, 1.0e-3 for n = 2 at h = L/40; tolerance 1.5× that bound.
  for (int n = 1; n <= 2; ++n) {
    const double ref = n / (2 * L) * std::sqrt(s.G * s.J / s.polar_mass);
    const double bound = std::pow(n * M_PI * 0.5 / L, 2) / 24.0;
    std::printf("  torsion %d: %.6f Hz vs %.6f Hz (%.2e, bound %.1e)\n", n, ft[n - 1], ref,
                ft[n - 1] / ref - 1, bound);
    CHECK_REL(ft[n - 1], ref, 1.5 * bound);
  }
}

// Root of the frequency determinant of three equal simply supported continuous spans (span 1):
// per span w = A sin βx + B cos βx + C sinh βx + D cosh βx; w = 0 at both ends of every span,
// w'' = 0 at the outer ends, w' and w'' continuous over the two inner supports (12 × 12).
double three_span_determinant(double b) {
  auto basis = [b](int d, double x) {
    Eigen::RowVector4d r;
    const double s = std::sin(b * x), c = std::cos(b * x), sh = std::sinh(b * x), ch = std::cosh(b * x);
    if (d == 0) r << s, c, sh, ch;
    if (d == 1) r << b * c, -b * s, b * ch, b * sh;
    if (d == 2) r << -b * b * s, -b * b * c, b * b * sh, b * b * ch;
    return r;
  };
  Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Zero();
  int row = 0;
  for (int sp = 0; sp < 3; ++sp) {
    a.block<1, 4>(row++, 4 * sp) = basis(0, 0);
    a.block<1, 4>(row++, 4 * sp) = basis(0, 1);
  }
  a.block<1, 4>(row++, 0) = basis(2, 0);
  a.block<1, 4>(row++, 8) = basis(2, 1);
  for (int sp = 0; sp < 2; ++sp)
    for (int d : {1, 2}) {
      a.block<1, 4>(row, 4 * sp) = basis(d, 1);
      a.block<1, 4>(row++, 4 * sp + 4) = -basis(d, 0);
    }
  return a.determinant();
}

double bisect(double (*f)(double), double lo, double hi) {
  double flo = f(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi), fm = f(mid);
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

TEST(three_span_continuous_vertical_frequencies_match_closed_forms) {
  // Equal spans on rigid point supports: λL = π, 3.5564, 4.2975, 2π, the roots of the frequency
  // determinant (computed here; Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1).
  // (The value 4.0336 quoted in the issue is not a root: the determinant has none between 3.5565
  // and 4.2975.) Hermite elements of h = 0.5 m: the error (λh/L)⁴/1440 of each mode's wavenumber
  // λ/L (≤ 1.3e-7 here), held to 1.5× (+1e-9 for the bisection's and the eigen-solver's rounding).
  const double lam_ref[4] = {M_PI, 3.5564, 4.2975, 2 * M_PI};
  double lam[4];
  for (int n = 0; n < 4; ++n) {
    lam[n] = bisect(three_span_determinant, lam_ref[n] - 0.05, lam_ref[n] + 0.05);
    CHECK_NEAR(lam[n], lam_ref[n], 1e-4);
  }
  CHECK(three_span_determinant(3.6) * three_span_determinant(4.25) > 0);  // no root near 4.0336
  std::printf("  lambda L = %.6f %.6f %.6f %.6f\n", lam[0], lam[1], lam[2], lam[3]);
  const double L = 27.0;
  FrameBridge b(fork_supported({L, L, L}, 0.5));
  const FrameModes m = solve_modes(b, 0, 60.0);
  const auto s = b.spec().girder.section();
  const auto fv = of_kind(m, "vertical");
  CHECK(fv.size() >= 4);
  for (int n = 0; n < 4 && n < static_cast<int>(fv.size()); ++n) {
    const double ref = beam_frequency(lam[n], L, s.E * s.Iy, s.mass);
    const double bound = hermite_frequency_error(lam[n] / L, 0.5);
    std::printf("  vertical %d: %.5f Hz vs %.5f Hz (%.2e, bound %.1e)\n", n + 1, fv[n], ref, fv[n] / ref - 1, bound);
    CHECK_REL(fv[n], ref, 1.5 * bound + 1e-9);
  }
  // mass normalisation Φᵀ·M·Φ = I and Φᵀ·K·Φ = diag(ω²)
  const Mat I = m.shapes.transpose() * (b.mass() * m.shapes);
  CHECK_NEAR((I - Mat::Identity(I.rows(), I.cols())).cwiseAbs().maxCoeff(), 0.0, 1e-9);
  const Mat Kd = m.shapes.transpose() * (b.stiffness() * m.shapes);
  for (int i = 0; i < Kd.rows(); ++i)
    CHECK_REL(Kd(i, i), std::pow(2 * M_PI * m.frequencies_hz[i], 2), 1e-7);  // round-off of the dense solve
}

TEST(simply_supported_spans_with_joints_vibrate_as_single_spans) {
  // Two simply supported girders of 20 m and 30 m spans with a 0.2 m joint: girder lengths 19.9 m
  // and 29.9 m, bearings at the girder ends; λL = π of each girder.
  FrameBridgeSpec s = fork_supported({20.0, 30.0}, 0.5);
  s.continuous = false;
  s.joint_gap = 0.2;
  s.supports[1].bearings[0].stiffness.k[0] = kRigid;  // each girder needs its own x restraint
  FrameBridge b(s);
  CHECK(!b.on_deck(20.0));
  CHECK(b.on_deck(19.9));
  CHECK(b.on_deck(20.1));
  const FrameModes m = solve_modes(b, 0, 20.0);
  const auto sec = s.girder.section();
  const auto fv = of_kind(m, "vertical");
  CHECK(fv.size() >= 2);
  CHECK_REL(fv[0], beam_frequency(M_PI, 29.9, sec.E * sec.Iy, sec.mass), 1e-5);
  CHECK_REL(fv[1], beam_frequency(M_PI, 19.9, sec.E * sec.Iy, sec.mass), 1e-5);
}

TEST(bearing_rigid_links_give_the_two_dof_sway_roll_closed_form) {
  // A girder stiff enough to be rigid (E ×1e4) on one bearing per end at depth d below the shear
  // centre: lateral spring k and roll spring kr at each, vertical rigid. The deck's sway v and roll
  // θ: bearing motion v + d·θ (u_P = u + θ × r, r = (0, 0, −d)), so
  //   K = 2·[[k, k·d], [k·d, k·d² + kr]], M = diag(m·L, Ip·L),
  // and the two lowest frequencies are those of this 2 × 2 problem. The girder's own flexibility
  // (E × 1e4: first flexible mode ~1 kHz) lowers them by ~(f/f_flex)²·(k/k_girder) < 1e-5
  // (measured ≤ 6e-6): tolerance 3e-5.
  const double L = 10.0, d = 1.2, k = 4e8, kr = 6e8;
  FrameBridgeSpec s;
  s.spans = {L};
  s.girder = beam_girder();
  s.girder.E *= 1e4;
  s.girder.G *= 1e4;
  s.bearing_depth = d;
  s.element_length = 1.0;
  for (int i = 0; i < 2; ++i) {
    SupportSpec sup;
    BearingSpec b;
    b.stiffness.k = {i == 0 ? kRigid : 0.0, k, kRigid, kr, 0.0, 0.0};
    sup.bearings = {b};
    s.supports.push_back(sup);
  }
  FrameBridge bridge(s);
  const FrameModes m = solve_modes(bridge, 2, 0.0);
  const auto sec = s.girder.section();
  Eigen::Matrix2d K, M;
  K << 2 * k, 2 * k * d, 2 * k * d, 2 * (k * d * d + kr);
  M << sec.mass * L, 0, 0, sec.polar_mass * L;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(K, M);
  for (int i = 0; i < 2; ++i) {
    const double ref = std::sqrt(es.eigenvalues()[i]) / (2 * M_PI);
    std::printf("  sway-roll %d: %.6f Hz vs %.6f Hz (%s)\n", i + 1, m.frequencies_hz[i], ref,
                m.kinds[i].c_str());
    CHECK_REL(m.frequencies_hz[i], ref, 3e-5);
  }
  // The same with two bearings at ±a and vertical springs kv (no roll spring): the roll
  // stiffness of a support line is 2·kv·a², the vertical one 2·kv: the rigid girder's bounce and
  // pitch frequencies are √(4kv/(mL)) and √(4kv·(L/2)²/(mL³/12)) = √3× bounce, and its roll on
  // the 2·2 bearings √(4kv a²/(Ip L)). Lateral/longitudinal rigid as above.
  const double kv = 3e8, a = 1.5;
  for (auto& sup : s.supports) {
    BearingSpec l, r;
    l.y = a;
    r.y = -a;
    l.stiffness.k = {sup.bearings[0].stiffness.k[0], kRigid, kv, 0, 0, 0};
    r.stiffness.k = {0.0, 0.0, kv, 0, 0, 0};
    sup.bearings = {l, r};
  }
  s.bearing_depth = 0.0;
  FrameBridge b2(s);
  const FrameModes m2 = solve_modes(b2, 3, 0.0);
  const double bounce = std::sqrt(4 * kv / (sec.mass * L)) / (2 * M_PI);
  const double roll = std::sqrt(4 * kv * a * a / (sec.polar_mass * L)) / (2 * M_PI);
  std::vector<double> ref = {bounce, std::sqrt(3.0) * bounce, roll};
  std::sort(ref.begin(), ref.end());
  for (int i = 0; i < 3; ++i) {
    std::printf("  two bearings %d: %.6f Hz vs %.6f Hz (%s)\n", i + 1, m2.frequencies_hz[i], ref[i],
                m2.kinds[i].c_str());
    CHECK_REL(m2.frequencies_hz[i], ref[i], 3e-5);
  }
}

TEST(static_influence_line_matches_timoshenko) {
  // Simply supported 20 m beam: deflection at x under a unit force at a (x ≥ a):
  // a·(L − x)·(2Lx − x² − a²)/(6EIL); Hermite elements are exact at and between nodes for point
  // loads at nodes. Maxwell–Betti: influence(x ← a) = influence(a ← x).
  const double L = 20.0;
  FrameBridge b(fork_supported({L}, 0.5));
  const double EI = b.spec().girder.E * b.spec().girder.Iy;
  const Mat inf = b.deflection_influence({10.0, 6.0}, 0.0, {6.0, 10.0, 15.0}, 0.0);
  auto ref = [&](double a, double x) {
    if (x < a) std::swap(a, x);
    return a * (L - x) * (2 * L * x - x * x - a * a) / (6 * EI * L);
  };
  CHECK_REL(inf(0, 0), ref(6.0, 10.0), 1e-9);
  CHECK_REL(inf(0, 1), L * L * L / (48 * EI), 1e-9);
  CHECK_REL(inf(0, 2), ref(10.0, 15.0), 1e-9);
  CHECK_REL(inf(1, 1), inf(0, 0), 1e-9);
}

TEST(rayleigh_coefficients_of_the_paper) {
  // Eq. (18) with ξ1 = ξ2 = 0.02 at 4.64 and 5.82 Hz: α = 4πξ·f1f2/(f1+f2) = 0.64887 1/s,
  // β = ξ/(π(f1+f2)) = 6.0862e-4 s. The paper prints 6.091e-4, which no frequencies rounding to
  // its 4.64 / 5.82 Hz give together with its α (tests/python/test_foundation.py); the formula
  // gives 6.086e-4.
  const auto r = rayleigh_from_frequencies(4.64, 5.82, 0.02, 0.02);
  std::printf("  alpha = %.6f 1/s, beta = %.6e s\n", r.alpha, r.beta);
  CHECK_NEAR(r.alpha, 0.6489, 5e-5);
  CHECK_NEAR(r.beta, 6.086e-4, 5e-8);
  Vec f(3);
  f << 4.64, 5.82, 10.0;
  const Vec xi = rayleigh_modal_ratios(r, f);
  CHECK_NEAR(xi[0], 0.02, 1e-12);
  CHECK_NEAR(xi[1], 0.02, 1e-12);
  CHECK_NEAR(xi[2], r.alpha / (4 * M_PI * 10) + r.beta * M_PI * 10, 1e-14);
}

TEST(modal_bridge_of_the_frame_carries_nodal_shapes_and_slopes) {
  FrameBridge b(viaduct(1.0));
  const FrameModes m = solve_modes(b, 12, 0.0);
  const ModalBridge mb = make_modal_bridge(b, m, Vec::Constant(12, 0.02));
  CHECK(mb.x.size() == static_cast<int>(b.girder_nodes().size()));
  CHECK_NEAR(mb.x_end(), 81.0, 1e-12);
  // At a point inside an element, the ModalBridge's Hermite interpolation with the nodal slopes is
  // the element's own shape function: the same number as the frame's functional.
  for (double x : {13.3, 40.5, 66.75}) {
    const Vec fe = m.shapes.transpose() * b.reduce(b.deck_vertical(x, 0.0));
    const Eigen::RowVectorXd mo = mb.vertical_at(x, 0.0);
    CHECK_NEAR((fe.transpose() - mo).cwiseAbs().maxCoeff(), 0.0, 1e-12);
    const Vec fl = m.shapes.transpose() * b.reduce(b.deck_lateral(x, 0.0));
    CHECK_NEAR((fl.transpose() - mb.lateral_at(x, 0.0)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  }
  std::printf("  viaduct: %d full DOFs, %d reduced; modes:", b.full_dofs(), b.dofs());
  for (int i = 0; i < 6; ++i) std::printf(" %.3f (%s)", m.frequencies_hz[i], m.kinds[i].c_str());
  std::printf("\n");
}

// Zero-phase 4th-order Butterworth low-pass (two RBJ biquads, Q = 0.5412 and 1.3066, run forward
// and backward with odd-extension padding, as scipy.signal.filtfilt(butter(4, fc))): the deck
// acceleration "considering frequencies up to 30 Hz" of EN 1990 Annex A2 (A2.4.4.2.1).
Vec lowpass(const Vec& x, double dt, double fc) {
  const int pad = std::min<int>(static_cast<int>(x.size()) - 1, 3 * 9);
  Vec y(x.size() + 2 * pad);
  for (int i = 0; i < pad; ++i) {
    y[pad - 1 - i] = 2 * x[0] - x[i + 1];
    y[pad + x.size() + i] = 2 * x[x.size() - 1] - x[x.size() - 2 - i];
  }
  y.segment(pad, x.size()) = x;
  const double w0 = 2 * M_PI * fc * dt;
  auto biquad = [&](Vec& v, double q) {
    const double al = std::sin(w0) / (2 * q), c = std::cos(w0), a0 = 1 + al;
    const double b0 = (1 - c) / 2 / a0, b1 = (1 - c) / a0, b2 = b0, a1 = -2 * c / a0, a2 = (1 - al) / a0;
    double x1 = v[0], x2 = v[0], y1 = v[0], y2 = v[0];  // start in the steady state of v[0]
    for (int i = 0; i < v.size(); ++i) {
      const double xi = v[i], yi = b0 * xi + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = xi;
      y2 = y1;
      y1 = yi;
      v[i] = yi;
    }
  };
  for (int pass = 0; pass < 2; ++pass) {
    biquad(y, 0.54119610);
    biquad(y, 1.30656296);
    y.reverseInPlace();
  }
  return y.segment(pad, x.size());
}

TEST(modal_moving_load_converges_to_the_full_fe_newmark_run) {
  // Six cars of 4 × 132 kN at 80 km/h over the viaduct, the first axle 1 m before the deck at t = 0;
  // C = αM + βK on the FE model (α, β from 2 % at the two lowest frequencies) against the modal
  // run with ξ_n = α/(2ω_n) + βω_n/2 on all modes below a cut-off. Same Newmark (γ = 1/2,
  // β = 1/4, dt = 1 ms) in both, so with every mode they are the same computation: truncation is
  // the only difference. Every axle's arrival on the deck is a force step; the unfiltered peak
  // acceleration is set by those steps' high-frequency transients, which converge slowly with the
  // mode count; the 30 Hz content (EN 1990 A2) converges fast.
  FrameBridge b(viaduct(1.0));
  const FrameModes all = solve_modes(b, 0, 200.0);
  const auto r = rayleigh_from_frequencies(all.frequencies_hz[0], all.frequencies_hz[1], 0.02, 0.02);
  MovingForceTrain train = paper_train(80.0);
  train.x_start = -1.0;
  NewmarkOptions o;
  o.dt = 1e-3;
  const std::vector<double> rec = {13.5, 40.5, 67.5};
  const auto fe = run_frame_moving_load(b, train, 0.0, r, o, 0.0, rec, 0.0);
  std::printf("  FE: %d DOFs, %d steps, %.3f s; max deflection %.4f / %.4f / %.4f mm\n", fe.dofs,
              fe.steps, fe.wall_seconds, 1e3 * fe.deflection.col(0).maxCoeff(),
              1e3 * fe.deflection.col(1).maxCoeff(), 1e3 * fe.deflection.col(2).maxCoeff());
  std::vector<Vec> fe30;
  for (int c = 0; c < 3; ++c) fe30.push_back(lowpass(fe.acceleration.col(c), o.dt, 30.0));
  double err_d = 1, err_a30 = 1;
  for (double fc : {10.0, 20.0, 40.0, 60.0, 100.0, 200.0}) {
    const FrameModes m = solve_modes(b, 0, fc);
    const ModalBridge mb = make_modal_bridge(b, m, rayleigh_modal_ratios(r, m.frequencies_hz));
    const auto mo = run_modal_moving_load(mb, train, 0.0, o, 0.0, rec, 0.0);
    double err_a = 0;
    err_d = err_a30 = 0;
    for (int c = 0; c < 3; ++c) {
      err_d = std::max(err_d, std::fabs(mo.deflection.col(c).maxCoeff() / fe.deflection.col(c).maxCoeff() - 1));
      err_a = std::max(err_a, std::fabs(max_abs(mo.acceleration, c) / max_abs(fe.acceleration, c) - 1));
      const Vec a30 = lowpass(mo.acceleration.col(c), o.dt, 30.0);
      err_a30 = std::max(err_a30, std::fabs(a30.cwiseAbs().maxCoeff() / fe30[c].cwiseAbs().maxCoeff() - 1));
    }
    std::printf("  modes <= %3.0f Hz: %3d modes; peak errors: deflection %.2e, acceleration %.2e, "
                "30 Hz acceleration %.2e; %.3f s\n", fc, mb.modes(), err_d, err_a, err_a30, mo.wall_seconds);
    if (fc == 60.0) {
      CHECK(err_d < 0.01);    // the 1 % on the mid-span deflection
      CHECK(err_a30 < 0.05);  // and 5 % on the deck acceleration (up to 30 Hz)
    }
  }
  CHECK(err_d < 2e-3);
  CHECK(err_a30 < 0.01);
}

TEST(pier_section_properties_match_their_closed_forms) {
  // PierSpec::section for a 2.0 m (along) × 3.0 m (across) solid pier: A = bx·by, lateral bending
  // I = bx·by³/12, longitudinal I = by·bx³/12, Saint-Venant J of a rectangle a ≥ b (Roark)
  // a·b³·(1/3 − 0.21 (b/a)(1 − (b/a)⁴/12)), mass ρA and polar mass ρA(bx² + by²)/12.
  PierSpec p;
  p.width_x = 2.0;
  p.width_y = 3.0;
  p.E = 3.25e10;
  p.G = 3.25e10 / 2.4;
  p.density = 2600;
  const FrameSection s = p.section();
  const double r = 2.0 / 3.0;
  CHECK(s.E == p.E);
  CHECK(s.G == p.G);
  CHECK_REL(s.A, 6.0, 1e-15);
  CHECK_REL(s.Iz, 2.0 * 27.0 / 12.0, 1e-15);
  CHECK_REL(s.Iy, 3.0 * 8.0 / 12.0, 1e-15);
  CHECK_REL(s.J, 3.0 * 8.0 * (1.0 / 3.0 - 0.21 * r * (1.0 - std::pow(r, 4) / 12.0)), 1e-14);
  CHECK_REL(s.mass, 2600.0 * 6.0, 1e-15);
  CHECK_REL(s.polar_mass, 2600.0 * 6.0 * 13.0 / 12.0, 1e-15);
}

TEST(deck_readings_off_the_centre_line_follow_the_girders_twist) {
  // A deck point at lateral offset y moves vertically by y·θ and one at height z moves laterally by
  // −z·θ, θ the girder's rotation about x (rx), linear between the girder's nodes. In the first
  // torsional mode of a fork-supported span, the frame's readings at y and z minus those on the
  // centre line are y·θ(x) and −z·θ(x), θ interpolated from the rx of the mode's full shape.
  const double L = 20.0;
  FrameBridge b(fork_supported({L}, 0.5));
  const FrameModes m = solve_modes(b, 0, 120.0);
  int k = -1;
  for (int i = 0; i < static_cast<int>(m.kinds.size()) && k < 0; ++i)
    if (m.kinds[i] == "torsional") k = i;
  REQUIRE(k >= 0);
  const Vec phi = m.shapes.col(k), full = m.full_shapes(b).col(k);
  const auto& gx = b.girder_x();
  double theta_max = 0.0;
  for (double x : {3.3, 7.2, 10.0, 12.85, 16.6}) {
    int j = 0;
    while (j + 2 < gx.size() && gx[j + 1] <= x) ++j;
    const double t = (x - gx[j]) / (gx[j + 1] - gx[j]);
    const double theta = (1 - t) * full[FrameBridge::dof(b.girder_nodes()[j], 3)] +
                         t * full[FrameBridge::dof(b.girder_nodes()[j + 1], 3)];
    theta_max = std::max(theta_max, std::fabs(theta));
    const double w0 = b.reduce(b.deck_vertical(x, 0.0)).dot(phi);
    const double v0 = b.reduce(b.deck_lateral(x, 0.0)).dot(phi);
    for (double e : {-1.6, 2.05}) {
      CHECK_NEAR(b.reduce(b.deck_vertical(x, e)).dot(phi) - w0, e * theta, 1e-12 * std::fabs(e) * theta_max + 1e-15);
      CHECK_NEAR(b.reduce(b.deck_lateral(x, e)).dot(phi) - v0, -e * theta, 1e-12 * std::fabs(e) * theta_max + 1e-15);
    }
  }
  CHECK(theta_max > 0.0);
}

TEST(the_deck_ends_are_on_the_deck) {
  // Recording points exactly at the deck's ends are accepted, and a point a rounding error past an
  // end (4e-8 m, 5e-10 of the 81 m length; the tolerance is 1e-9 of it) reads the end.
  FrameBridge b(viaduct(1.0));
  const double Lb = b.length();
  CHECK_NEAR(b.reduce(b.deck_vertical(Lb + 4e-8, 0.0)).dot(Vec::Ones(b.dofs())),
             b.reduce(b.deck_vertical(Lb, 0.0)).dot(Vec::Ones(b.dofs())), 1e-9);
  CHECK_NEAR(b.reduce(b.deck_vertical(-4e-8, 0.0)).dot(Vec::Ones(b.dofs())),
             b.reduce(b.deck_vertical(0.0, 0.0)).dot(Vec::Ones(b.dofs())), 1e-9);
  CHECK_THROWS(b.deck_vertical(Lb + 1e-6, 0.0), InputError);
  const FrameModes m = solve_modes(b, 6, 0.0);
  const ModalBridge mb = make_modal_bridge(b, m, Vec::Constant(6, 0.02));
  NewmarkOptions o;
  o.dt = 1e-3;
  MovingForceTrain train = paper_train(80.0);
  const auto r = run_modal_moving_load(mb, train, 0.0, o, 0.02, {mb.x_begin(), 40.5, mb.x_end()}, 0.0);
  CHECK(r.deflection.cols() == 3);
  CHECK(r.deflection.rows() == r.times.size());
}

TEST(the_deck_over_a_rigid_bearing_does_not_move_vertically) {
  // A span on one bearing per line rigid in z at y = +1.6 m (and in y), with an elastic one at
  // y = -1.6 m carrying the twist: the deck point above the rigid bearing cannot move vertically,
  // so its influence line is 0 for loads anywhere, on and off the centre line. The rigid bearing
  // is a constraint uz + 1.6 rx = 0, which eliminates one of the girder's DOFs through the 1.6 m
  // lever arm: the reading there combines the remaining DOFs with weights other than +-1.
  FrameBridgeSpec s = fork_supported({20.0}, 0.5);
  for (size_t i = 0; i < s.supports.size(); ++i) {
    BearingSpec rigid, elastic;
    rigid.y = 1.6;
    rigid.stiffness.k = {i == 0 ? kRigid : 0.0, kRigid, kRigid, 0.0, 0.0, 0.0};
    elastic.y = -1.6;
    elastic.stiffness.k = {0.0, 0.0, 1.0e9, 0.0, 0.0, 0.0};
    s.supports[i].bearings = {rigid, elastic};
  }
  FrameBridge b(s);
  CHECK(b.eliminated() > 0);
  const Mat at_bearing = b.deflection_influence({0.0, 20.0}, 1.6, {3.0, 10.0, 17.5}, 0.8);
  const Mat mid = b.deflection_influence({10.0}, 1.6, {3.0, 10.0, 17.5}, 0.8);
  CHECK(mid.cwiseAbs().maxCoeff() > 0.0);
  CHECK_NEAR(at_bearing.cwiseAbs().maxCoeff(), 0.0, 1e-12 * mid.cwiseAbs().maxCoeff());
}

TEST(messages_count_what_is_needed) {
  // the support count's message names the number needed and the numbers given
  FrameBridgeSpec s = viaduct(1.0);
  s.supports.pop_back();
  std::string msg;
  try {
    FrameBridge b(s);
  } catch (const InputError& e) {
    msg = e.what();
  }
  INFO(msg);
  CHECK(msg.find("4 for 3 spans, got 3") != std::string::npos);
}

TEST(bad_input_names_the_field) {
  auto field_of = [](const FrameBridgeSpec& s) -> std::string {
    try {
      FrameBridge b(s);
    } catch (const InputError& e) {
      return e.field();
    }
    return "";
  };
  FrameBridgeSpec s = viaduct(1.0);
  s.girder.Iy = -1;
  CHECK(field_of(s) == "girder.Iy");
  s = viaduct(1.0);
  s.spans[1] = 0.0;
  CHECK(field_of(s) == "spans[1]");
  s = viaduct(1.0);
  s.supports.pop_back();
  CHECK(field_of(s) == "supports");
  s = viaduct(1.0);
  s.supports[2].bearings[1].stiffness.k[2] = -5.0;
  CHECK(field_of(s) == "supports[2].bearings[1].stiffness.kz");
  s = viaduct(1.0);
  s.supports[1].pier.width_y = 0.0;
  CHECK(field_of(s) == "supports[1].pier.width_y");
  s = viaduct(1.0);
  s.supports[1].bearings.clear();
  CHECK(field_of(s) == "supports[1].bearings");
  s = viaduct(1.0);
  s.girder.polar_mass = s.girder.added_polar_mass = 0.0;
  CHECK(field_of(s) == "girder.polar_mass");
  // a bridge free to slide along x: the eigen-solution names the rigid-body mode
  s = viaduct(1.0);
  for (auto& b : s.supports[0].bearings) b.stiffness.k[0] = 0.0;
  FrameBridge sliding(s);
  std::string msg;
  try {
    solve_modes(sliding, 5, 0.0);
  } catch (const InputError& e) {
    msg = e.what();
  }
  CHECK((msg.find("supports") == 0 && msg.find("longitudinal") != std::string::npos));
  FrameBridge b(viaduct(1.0));
  CHECK_THROWS(solve_modes(b, 0, 0.0), InputError);
  CHECK_THROWS(solve_modes(b, 0, 0.5), InputError);
  CHECK_THROWS(b.deck_vertical(90.0, 0.0), InputError);
  CHECK_THROWS(b.deflection_influence({-1.0}, 0.0, {1.0}, 0.0), InputError);
}
