// Newmark on a single-DOF oscillator against its closed forms (Clough & Penzien, Dynamics of
// Structures, §2–3) and the period elongation of the average-acceleration scheme.
#include <cmath>

#include "check.hpp"
#include "tblad/errors.hpp"
#include "tblad/ida.hpp"
#include "tblad/newmark.hpp"

using namespace tblad;

namespace {
SparseMatrix scalar(double v) {
  TripletList t;
  t.add(0, 0, v);
  return t.build(1);
}

class Sdof : public LinearSystem {
 public:
  Sdof(double m, double c, double k, double f0, double Omega)
      : LinearSystem(scalar(m), c > 0 ? scalar(c) : SparseMatrix(1, 1), scalar(k)),
        f0_(f0), Omega_(Omega) {}
  void force(double t, const Vec&, const Vec&, Vec& f) override { f[0] = f0_ * std::sin(Omega_ * t); }

 private:
  double f0_, Omega_;
};

// Largest error of u over `steps` steps against the exact response u_exact(t).
template <class F>
double max_error(SecondOrderSystem& s, const NewmarkOptions& o, double u0, double v0, int steps, F exact) {
  double err = 0.0;
  integrate_newmark(s, o, 0.0, Vec::Constant(1, u0), Vec::Constant(1, v0), steps,
                    [&](int, double t, const Vec& u, const Vec&, const Vec&) {
                      err = std::max(err, std::fabs(u[0] - exact(t)));
                    });
  return err;
}
}  // namespace

TEST(free_undamped_vibration_matches_cosine) {
  // u = u0 cos ωt. With 200 steps per period the trapezoidal rule's phase error after 2 periods
  // is 2π·2·(ωdt)²/12 ≈ 1.3e-3 rad, so a 2e-3 amplitude-relative tolerance.
  const double m = 2.0, k = 800.0, w = std::sqrt(k / m), T = 2 * M_PI / w;
  Sdof s(m, 0, k, 0, 0);
  NewmarkOptions o;
  o.dt = T / 200;
  const double e = max_error(s, o, 0.01, 0.0, 400, [&](double t) { return 0.01 * std::cos(w * t); });
  CHECK(e < 2e-3 * 0.01);
}

TEST(free_damped_vibration_matches_closed_form) {
  // u = e^{−ξωt}(u0 cos ω_d t + (v0 + ξωu0)/ω_d sin ω_d t), ξ = 5 %
  const double m = 1.0, k = 400.0, w = 20.0, xi = 0.05, c = 2 * xi * w * m;
  const double wd = w * std::sqrt(1 - xi * xi), T = 2 * M_PI / w;
  Sdof s(m, c, k, 0, 0);
  NewmarkOptions o;
  o.dt = T / 400;
  const double u0 = 0.0, v0 = 1.0;
  const double e = max_error(s, o, u0, v0, 1200, [&](double t) {
    return std::exp(-xi * w * t) * (u0 * std::cos(wd * t) + (v0 + xi * w * u0) / wd * std::sin(wd * t));
  });
  CHECK(e < 1e-3 * v0 / w);  // phase error 3 periods × (ωdt)²/12·2π ≈ 2.4e-4 of the amplitude v0/ω
}

TEST(forced_harmonic_response_matches_closed_form) {
  // Undamped, from rest, u = (f0/k)/(1 − r²)·(sin Ωt − r sin ωt), r = Ω/ω = 0.6.
  const double m = 1.0, k = 100.0, w = 10.0, r = 0.6, Om = r * w, f0 = 5.0;
  Sdof s(m, 0, k, f0, Om);
  NewmarkOptions o;
  o.dt = 2 * M_PI / w / 500;
  const double amp = f0 / k / (1 - r * r);
  const double e = max_error(s, o, 0, 0, 2500, [&](double t) {
    return amp * (std::sin(Om * t) - r * std::sin(w * t));
  });
  CHECK(e < 2e-3 * amp);
}

TEST(period_elongation_matches_trapezoidal_formula) {
  // Average acceleration: ω̄·dt = 2·atan(ω·dt/2), so T̄/T = (ω dt/2)/atan(ω dt/2) exactly (no
  // amplitude decay). Measure T̄ from the zero crossings of a free vibration at coarse steps.
  for (double steps_per_period : {10.0, 20.0, 40.0}) {
    const double w = 2 * M_PI, T = 1.0;
    Sdof s(1.0, 0, w * w, 0, 0);
    NewmarkOptions o;
    o.dt = T / steps_per_period;
    const double expected = (w * o.dt / 2) / std::atan(w * o.dt / 2);
    std::vector<double> crossings;
    double prev_u = 1.0, prev_t = 0.0, umax = 0.0;
    integrate_newmark(s, o, 0.0, Vec::Constant(1, 1.0), Vec::Zero(1), 20 * static_cast<int>(steps_per_period),
                      [&](int, double t, const Vec& u, const Vec&, const Vec&) {
                        if (prev_u > 0 && u[0] <= 0)  // linear interpolation of the downward crossing
                          crossings.push_back(prev_t + (t - prev_t) * prev_u / (prev_u - u[0]));
                        prev_u = u[0];
                        prev_t = t;
                        umax = std::max(umax, std::fabs(u[0]));
                      });
    CHECK(crossings.size() >= 10);
    const double measured = (crossings.back() - crossings.front()) / (crossings.size() - 1) / T;
    // Linear interpolation of the crossings of the discrete sequence: 0.5 % at 10 steps a period.
    std::printf("  steps/period %.0f: T̄/T measured %.5f, formula %.5f\n", steps_per_period, measured, expected);
    CHECK_REL(measured, expected, 5e-3);
    CHECK(umax <= 1.0 + 1e-9);  // no amplification: the scheme conserves the discrete energy
  }
}

TEST(general_newmark_matches_an_independent_incremental_recursion) {
  // gamma = 0.6 and beta = 0.3025 = (gamma + 1/2)^2/4 (numerically dissipative, unconditionally
  // stable): with gamma = 1/2 the coefficients a4 = gamma/beta - 1 and a5 = dt (gamma/(2 beta) - 1)
  // are 1 and 0, so only such a run exercises them. Reference: Newmark's recursion in the
  // incremental form of Chopra, Dynamics of Structures, Table 5.4.2 (Delta p-hat, k-hat, Delta u,
  // Delta u-dot, Delta u-ddot), written here from the book, on a damped SDOF with initial
  // displacement and velocity under f0 sin(Omega t). Same scheme, different algebra: the two
  // agree to rounding; 1e-10 of the peak leaves room for 400 steps of it (~1e-14).
  const double m = 1.5, k = 600.0, w = std::sqrt(k / m), xi = 0.05, c = 2 * xi * w * m;
  const double f0 = 40.0, Om = 0.7 * w, gamma = 0.6, beta = 0.3025;
  Sdof s(m, c, k, f0, Om);
  NewmarkOptions o;
  o.dt = 2 * M_PI / w / 50;
  o.gamma = gamma;
  o.beta = beta;
  const double dt = o.dt, u0 = 0.02, v0 = -0.3;
  // the book's recursion
  double u = u0, v = v0, a = (f0 * std::sin(0.0) - c * v0 - k * u0) / m;
  const double A = m / (beta * dt) + gamma * c / beta;
  const double B = m / (2 * beta) + dt * (gamma / (2 * beta) - 1) * c;
  const double khat = k + gamma * c / (beta * dt) + m / (beta * dt * dt);
  std::vector<double> ref_u{u}, ref_a{a};
  for (int i = 0; i < 400; ++i) {
    const double dp = f0 * std::sin(Om * (i + 1) * dt) - f0 * std::sin(Om * i * dt);
    const double du = (dp + A * v + B * a) / khat;
    const double dv = gamma / (beta * dt) * du - gamma / beta * v + dt * (1 - gamma / (2 * beta)) * a;
    const double da = du / (beta * dt * dt) - v / (beta * dt) - a / (2 * beta);
    u += du;
    v += dv;
    a += da;
    ref_u.push_back(u);
    ref_a.push_back(a);
  }
  double peak_u = 0, peak_a = 0, err_u = 0, err_a = 0;
  integrate_newmark(s, o, 0.0, Vec::Constant(1, u0), Vec::Constant(1, v0), 400,
                    [&](int i, double, const Vec& uu, const Vec&, const Vec& aa) {
                      peak_u = std::max(peak_u, std::fabs(ref_u[i]));
                      peak_a = std::max(peak_a, std::fabs(ref_a[i]));
                      err_u = std::max(err_u, std::fabs(uu[0] - ref_u[i]));
                      err_a = std::max(err_a, std::fabs(aa[0] - ref_a[i]));
                    });
  std::printf("  gamma 0.6, beta 0.3025: max |u - u_ref| = %.2e of the peak, |a - a_ref| = %.2e\n",
              err_u / peak_u, err_a / peak_a);
  CHECK(err_u <= 1e-10 * peak_u);
  CHECK(err_a <= 1e-10 * peak_a);
  // the reference tells the parameters apart: the gamma = 1/2 run of the same problem differs from
  // it by far more than the tolerance (so a run that dropped gamma would fail above)
  NewmarkOptions half = o;
  half.gamma = 0.5;
  double diff = 0;
  integrate_newmark(s, half, 0.0, Vec::Constant(1, u0), Vec::Constant(1, v0), 400,
                    [&](int i, double, const Vec& uu, const Vec&, const Vec&) {
                      diff = std::max(diff, std::fabs(uu[0] - ref_u[i]));
                    });
  CHECK(diff > 1e-4 * peak_u);
}

TEST(bad_input_is_rejected_with_the_field_name) {
  NewmarkOptions o;
  o.dt = 0.0;
  CHECK_THROWS(NewmarkIntegrator{o}, InputError);
  o.dt = -1e-3;
  CHECK_THROWS(NewmarkIntegrator{o}, InputError);
  o.dt = 1e-3;
  o.beta = 0.1;
  try {
    NewmarkIntegrator nm(o);
    CHECK(false);
  } catch (const InputError& e) {
    CHECK(e.field() == "beta");
  }
}

TEST_IDA(ida_matches_the_damped_closed_form) {
  REQUIRE(ida_available());  // TEST_IDA: skipped at registration in a build without IDA
  const double m = 1.0, k = 400.0, w = 20.0, xi = 0.05, c = 2 * xi * w * m;
  const double wd = w * std::sqrt(1 - xi * xi);
  Sdof s(m, c, k, 0, 0);
  std::vector<double> times;
  for (int i = 1; i <= 100; ++i) times.push_back(0.01 * i);
  double err = 0.0;
  IdaOptions io;
  io.rtol = 1e-10;
  io.atol = 1e-14;
  integrate_ida(s, io, 0.0, Vec::Zero(1), Vec::Constant(1, 1.0), times,
                [&](int, double t, const Vec& u, const Vec&, const Vec&) {
                  err = std::max(err, std::fabs(u[0] - std::exp(-xi * w * t) / wd * std::sin(wd * t)));
                });
  CHECK(err < 1e-6 / w);  // rtol 1e-10: global error well under 1e-6 of the amplitude
}

TEST(the_stability_bound_on_beta_is_exact) {
  // β ≥ (γ + 1/2)²/4 (unconditional stability): accepted at the bound, refused just below it,
  // for γ = 1/2 (β ≥ 1/4) and γ = 0.6 (β ≥ 0.3025).
  NewmarkOptions o;
  o.dt = 1e-3;
  for (const auto& [gamma, bound] : {std::pair<double, double>{0.5, 0.25}, {0.6, 0.3025}}) {
    o.gamma = gamma;
    o.beta = bound;
    NewmarkIntegrator at_bound(o);
    o.beta = bound - 1e-4;
    CHECK_THROWS(NewmarkIntegrator{o}, InputError);
  }
}

TEST(a_system_whose_matrices_changed_before_the_run_is_factorised) {
  // The integrator refactors K_eff whenever the system's matrix revision differs from the one it
  // factorised: a system that starts at revision 1 (its matrices replaced once before the run)
  // must be factorised at the first step like one at revision 0, and give the same response.
  struct Revised : Sdof {
    using Sdof::Sdof;
    long matrix_revision() const override { return 1; }
  };
  const double m = 1.0, k = 400.0, c = 2 * 0.05 * 20.0;
  Sdof s0(m, c, k, 10.0, 7.0);
  Revised s1(m, c, k, 10.0, 7.0);
  NewmarkOptions o;
  o.dt = 1e-3;
  std::vector<double> u0, u1;
  integrate_newmark(s0, o, 0.0, Vec::Constant(1, 0.01), Vec::Zero(1), 200,
                    [&](int, double, const Vec& u, const Vec&, const Vec&) { u0.push_back(u[0]); });
  integrate_newmark(s1, o, 0.0, Vec::Constant(1, 0.01), Vec::Zero(1), 200,
                    [&](int, double, const Vec& u, const Vec&, const Vec&) { u1.push_back(u[0]); });
  CHECK(u0.size() == u1.size());
  double diff = 0.0;
  for (size_t i = 0; i < u0.size() && i < u1.size(); ++i) diff = std::max(diff, std::fabs(u0[i] - u1[i]));
  CHECK(diff == 0.0);
}

TEST(a_state_dependent_force_is_iterated_to_the_linear_answer_within_max_iterations) {
  // m ü + k u = −κ u with the spring κ on the right-hand side (a force of the state): each step's
  // fixed-point iteration contracts by κ/K̂ (K̂ = k + a0·m, a0 = 1/(β dt²)), here 1/2, toward the
  // Newmark step of the linear oscillator of stiffness k + κ, which is the reference (run as a
  // LinearSystem). Converged (relative change ≤ 1e-10, so the iterate is within 1e-10 of the fixed
  // point: the remaining error is the last change times r/(1 − r) = 1) it matches it to 1e-9 of the
  // amplitude. The count: with max_iterations = the iterations the step needs (measured with 50)
  // the step succeeds with that many; with one less it throws SimulationError; max_iterations = 1
  // is a valid choice, 0 is refused naming the field.
  struct SpringOnTheRight : Sdof {
    SpringOnTheRight(double m, double k, double kappa) : Sdof(m, 0.0, k, 0.0, 0.0), kappa_(kappa) {}
    void force(double, const Vec& u, const Vec&, Vec& f) override { f[0] = -kappa_ * u[0]; }
    bool force_depends_on_state() const override { return true; }
    double kappa_;
  };
  const double m = 1.0, k = 400.0, dt = 1e-2;
  const double khat = k + m / (0.25 * dt * dt), kappa = 0.5 * khat;
  SpringOnTheRight s(m, k, kappa);
  Sdof lin(m, 0.0, k + kappa, 0.0, 0.0);
  NewmarkOptions o;
  o.dt = dt;
  const Vec u0 = Vec::Constant(1, 0.01), v0 = Vec::Zero(1);
  NewmarkIntegrator ref(o);
  ref.initialize(lin, 0.0, u0, v0);
  ref.step(lin);
  CHECK(ref.last_iterations() == 1);
  NewmarkIntegrator it50(o);
  it50.initialize(s, 0.0, u0, v0);
  it50.step(s);
  const int needed = it50.last_iterations();
  std::printf("  contraction 1/2: %d fixed-point iterations to a relative change of 1e-10\n", needed);
  CHECK(needed > 2);
  CHECK(needed < o.max_iterations);
  CHECK_NEAR(it50.displacement()[0], ref.displacement()[0], 1e-9 * u0[0]);
  o.max_iterations = needed;
  NewmarkIntegrator exact(o);
  exact.initialize(s, 0.0, u0, v0);
  exact.step(s);
  CHECK(exact.last_iterations() == needed);
  CHECK(exact.displacement()[0] == it50.displacement()[0]);
  o.max_iterations = needed - 1;
  NewmarkIntegrator short_of(o);
  short_of.initialize(s, 0.0, u0, v0);
  CHECK_THROWS(short_of.step(s), SimulationError);
  o.max_iterations = 1;
  NewmarkIntegrator one(o);
  one.initialize(lin, 0.0, u0, v0);
  one.step(lin);
  CHECK(one.displacement()[0] == ref.displacement()[0]);
  o.max_iterations = 0;
  try {
    NewmarkIntegrator none(o);
    CHECK(false);
  } catch (const InputError& e) {
    CHECK(e.field() == "max_iterations");
  }
}
