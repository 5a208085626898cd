// A new integrator added without touching the coupled step: an explicit central-difference scheme
// written here, in the test alone, drives the coupled train–track equations through the same
// SecondOrderSystem the IDA cross-check integrates (CoupledSystem), and agrees with the coupled
// Newmark step on the same small case.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/coupled_system.hpp"
#include "tblad/errors.hpp"
#include "tblad/linear_solver.hpp"
#include "tblad/track.hpp"

using namespace tblad;

namespace {

// The explicit central-difference scheme in its velocity form (Newmark γ = 1/2, β = 0, with a
// velocity predictor for the rate-dependent forces):
//   u_{n+1} = u_n + dt·v_n + dt²/2·a_n,   v* = v_n + dt·a_n,
//   M·a_{n+1} = f(t_{n+1}, u_{n+1}, v*) − C·v* − K·u_{n+1},   v_{n+1} = v_n + dt/2·(a_n + a_{n+1}).
// Second order; stable for dt < 2/ω_max (the undamped system's highest frequency). M is
// factorised once; each step costs one force evaluation and one solve with M.
class CentralDifference {
 public:
  CentralDifference(SecondOrderSystem& sys, double dt, double t0, const Vec& u0, const Vec& v0)
      : sys_(sys), dt_(dt), t0_(t0), u_(u0), v_(v0) {
    solver_ = make_solver(SolverKind::Cholmod);
    solver_->analyze(sys.mass());
    solver_->factorize(sys.mass());
    a_ = acceleration(t0, u_, v_);
  }
  void step() {
    ++n_;
    const double t = t0_ + n_ * dt_;
    u_ += dt_ * v_ + 0.5 * dt_ * dt_ * a_;
    const Vec v_pred = v_ + dt_ * a_;
    const Vec a1 = acceleration(t, u_, v_pred);
    v_ += 0.5 * dt_ * (a_ + a1);
    a_ = a1;
    if (!u_.allFinite()) throw SimulationError("central difference: non-finite state at t = " + std::to_string(t));
  }
  /// The undamped system's highest circular frequency ω_max (rad/s) = √λ_max(M⁻¹K), by power
  /// iteration (Rayleigh quotient of the last iterate; 200 iterations, far past its convergence here).
  static double highest_omega(SecondOrderSystem& sys) {
    auto m = make_solver(SolverKind::Cholmod);
    m->compute(sys.mass());
    Vec x = Vec::Ones(sys.size()), y;
    for (int k = 1; k < sys.size(); k += 2) x[k] = -1.0;  // rich in the highest modes
    double lam = 0;
    for (int it = 0; it < 200; ++it) {
      m->solve(sys.stiffness() * x, y);
      lam = x.dot(sys.stiffness() * x) / x.dot(sys.mass() * x);
      x = y / y.norm();
    }
    return std::sqrt(lam);
  }
  double time() const { return t0_ + n_ * dt_; }
  const Vec& u() const { return u_; }
  const Vec& v() const { return v_; }

 private:
  Vec acceleration(double t, const Vec& u, const Vec& v) {
    Vec f = Vec::Zero(u.size());
    sys_.force(t, u, v, f);
    f -= sys_.damping() * v + sys_.stiffness() * u;
    Vec a;
    solver_->solve(f, a);
    return a;
  }
  SecondOrderSystem& sys_;
  double dt_, t0_;
  long n_ = 0;
  Vec u_, v_, a_;
  std::unique_ptr<LinearSolver> solver_;
};

// A slab track on rigid ground over [−10, 30] m: rails (60.64 kg/m) on pads of 60 MN/m.
TrackBridgeModel ground_track() { return tblad_test::ground_track(20.0, 10.0, 60.0e6, 60.64); }

// A 1 mm, 2 m vertical sine in both rails.
RailIrregularity sine_profile() { return tblad_test::sine_rails(0.5e-3, 2.0); }

// One 1000 kg wheelset, alone.
Train one_wheelset() {
  Train train;
  train.vehicles = {tblad_test::rigid_wheelset(1000.0)};
  train.offsets = {0.0};
  return train;
}

// The wheelset's run: 10 m/s from x = 2 m to 8 m on 2 MN/m linear wheel springs, the step's contact
// iteration converged to 1e-7 N (far below the compared errors).
CoupledOptions spring_wheelset_options() {
  CoupledOptions o;
  o.speed = 10.0;
  o.x_front_start = 2.0;
  o.x_last_end = 8.0;
  o.law = std::make_shared<tblad_test::LinearSpringLaw>(2.0e6);
  o.force_tolerance = 1e-7;
  return o;
}

struct History {
  std::vector<double> z, P;  // the wheelset's vertical displacement (m, up), the left wheel load (N)
};

// The coupled Newmark step (the engine's integrator) from the static start, sampled every step.
History newmark_history(const TrackBridgeModel& tb, const Train& train, const RailIrregularity& irr,
                        CoupledOptions o, double t_end) {
  const CoupledModel model(tb, train, irr, o);
  CoupledState s = static_start(model);
  StepWorkspace ws;
  History h;
  const long steps = std::lround(t_end / o.dt);
  for (long n = 1; n <= steps; ++n) {
    newmark_step(model, s, ws);
    h.z.push_back(s.u_v[1]);
    h.P.push_back(s.forces[0].P[0]);
  }
  return h;
}

}  // namespace

TEST(an_explicit_integrator_written_in_the_test_runs_the_coupled_equations) {
  // A 1000 kg wheelset on the tests' linear wheel springs (2 MN/m per channel, fixtures.hpp) rolls
  // at 10 m/s over a 1 mm, 2 m vertical sine (5 Hz against the wheelset's 10 Hz bounce) for 0.2 s.
  // The explicit scheme above integrates the CoupledSystem of the model — the same coupled
  // equations, the wheels placed and loaded by the model, nothing of the coupled step — at half
  // its stability limit 2/ω_max (ω_max of M⁻¹K by power iteration: the rail elements' highest
  // modes), from static_start's state. Against it the coupled Newmark step at 0.5, 0.25 and
  // 0.125 ms: both schemes are second order, so the difference must fall about 4× per halving of
  // Newmark's dt (the explicit run's own error, at a step some hundred times shorter, is ~1e4×
  // below Newmark's finest) — checked as a ratio in [3, 5] — and be below 1 % of the dynamic
  // load's RMS at 0.125 ms. The coupled step's contact tolerance is tightened from 0.1 N to
  // 1e-7 N: at 0.1 N its iteration error (0.06 N RMS, measured) would hide the dt² convergence.
  // This test found that the static start gave a force law's wheelsets the profile's
  // accelerations instead of the equations' (measured then: 0.039 N at 0.125 ms, falling only 2×
  // per halving — first order); static_start now starts from consistent accelerations.
  const TrackBridgeModel tb = ground_track();
  const Train train = one_wheelset();
  const RailIrregularity irr = sine_profile();
  CoupledOptions o = spring_wheelset_options();
  const double t_end = 0.2;

  // the explicit run, sampled every 0.125 ms (25 of its steps)
  o.dt = 1.25e-4;
  const CoupledModel model(tb, train, irr, o);
  CoupledSystem sys(model);
  Vec u0, v0;
  sys.state_vectors(static_start(model), u0, v0);
  // the stable step: half of 2/ω_max, rounded down to a whole fraction of the sampling step
  const double w_max = CentralDifference::highest_omega(sys);
  const int sub = static_cast<int>(std::ceil(o.dt / (1.0 / w_max)));
  const double dt_explicit = o.dt / sub;
  std::printf("  explicit: omega_max %.4g rad/s, dt %.4g s (limit 2/omega_max = %.4g s)\n", w_max, dt_explicit,
              2 / w_max);
  CentralDifference cd(sys, dt_explicit, 0.0, u0, v0);
  History ex;
  for (long n = 1; n <= std::lround(t_end / o.dt); ++n) {
    for (int k = 0; k < sub; ++k) cd.step();
    sys.evaluate(cd.time(), cd.u(), cd.v());
    ex.z.push_back(cd.u()[model.ntb + 1]);
    ex.P.push_back(sys.forces()[0].P[0]);
  }
  const double P0 = 1000.0 * 9.81 / 2;
  double rms_dyn = 0;
  for (double p : ex.P) rms_dyn += (p - P0) * (p - P0);
  rms_dyn = std::sqrt(rms_dyn / ex.P.size());
  CHECK(rms_dyn > 0.05 * P0);  // the sine does load the wheel

  std::vector<double> err;
  for (double dt : {5e-4, 2.5e-4, 1.25e-4}) {
    o.dt = dt;
    const History nm = newmark_history(tb, train, irr, o, t_end);
    const int stride = static_cast<int>(std::lround(dt / 1.25e-4));
    REQUIRE(static_cast<long>(nm.P.size()) * stride == static_cast<long>(ex.P.size()));
    double e = 0;
    for (size_t i = 0; i < nm.P.size(); ++i) {
      const double d = nm.P[i] - ex.P[(i + 1) * stride - 1];
      e += d * d;
    }
    err.push_back(std::sqrt(e / nm.P.size()));
    std::printf("  Newmark dt %.3g ms against the explicit run: RMS dP %.4g N (%.3g %% of the dynamic RMS %.4g N)\n",
                dt * 1e3, err.back(), 100 * err.back() / rms_dyn, rms_dyn);
  }
  CHECK(err[0] / err[1] > 3.0);
  CHECK(err[0] / err[1] < 5.0);
  CHECK(err[1] / err[2] > 3.0);
  CHECK(err[1] / err[2] < 5.0);
  CHECK(err[2] < 0.01 * rms_dyn);
}

TEST(the_coupled_system_refuses_a_kinematic_constraint) {
  // `corresponding` ties the wheels to the rails (an index-3 DAE): it has no force of the state,
  // and the second-order system form names the contact field instead of integrating nonsense.
  const TrackBridgeModel tb = ground_track();
  const Train train = one_wheelset();
  RailIrregularity irr;
  CoupledOptions o;
  o.speed = 10.0;
  o.x_front_start = 2.0;
  o.x_last_end = 3.0;
  o.contact = ContactModel::Corresponding;
  const CoupledModel model(tb, train, irr, o);
  CHECK_THROWS(CoupledSystem{model}, InputError);
}

TEST(the_coupled_step_is_newmarks_scheme_for_any_gamma_and_beta) {
  // The coupled step solves Newmark's equations of the coupled system; the generic Newmark
  // integrator (newmark.cpp, a separate implementation with its own constants, predictors and a
  // fixed-point iteration on the state-dependent contact forces) on the CoupledSystem of the same
  // model solves the same equations. With γ = 0.6, β = 0.35 (a5 = dt·(γ/(2β) − 1) = −dt/7: the
  // acceleration enters the damping predictor, which at γ = 1/2, β = 1/4 it does not) and damped
  // pads (so that the track's C is not zero), 1000 kg on the tests' linear wheel springs over a
  // 1 mm, 2 m sine at 10 m/s, 0.1 s at dt = 0.25 ms from the static start: the two runs agree to
  // their iterations' tolerances — the step's contact forces converged to 1e-7 N, the integrator's
  // displacements to a relative change of 1e-12 (1e-16 m here, 2e-10 N on the 2 MN/m springs) —
  // accumulated over 400 steps: 1e-5 N on the wheel load (1e-7 of the static 4905 N), 1e-11 m
  // on the wheelset's bounce.
  TrackSpec spec;
  spec.type = TrackType::Slab;
  spec.approach = 10.0;
  spec.spans = {20.0};
  spec.fastener.vertical.k = spec.fastener.lateral.k = 60.0e6;
  spec.fastener.vertical.c = spec.fastener.lateral.c = 5.0e4;
  spec.rail.mass = 60.64;
  const TrackBridgeModel tb = build_track(spec, nullptr);
  const Train train = one_wheelset();
  const RailIrregularity irr = sine_profile();
  CoupledOptions o = spring_wheelset_options();
  o.dt = 2.5e-4;
  o.gamma = 0.6;
  o.beta = 0.35;
  const CoupledModel model(tb, train, irr, o);
  REQUIRE(tb.C.nonZeros() > 0);
  const CoupledState s0 = static_start(model);
  CoupledSystem sys(model);
  Vec u0, v0;
  sys.state_vectors(s0, u0, v0);
  NewmarkOptions no;
  no.dt = o.dt;
  no.gamma = o.gamma;
  no.beta = o.beta;
  no.tolerance = 1e-12;
  NewmarkIntegrator nm(no);
  nm.initialize(sys, 0.0, u0, v0);
  CoupledState s = s0;
  StepWorkspace ws;
  double dP = 0.0, dz = 0.0, P_dyn = 0.0;
  const double P0 = 1000.0 * 9.81 / 2;
  for (int n = 1; n <= 400; ++n) {
    newmark_step(model, s, ws);
    nm.step(sys);
    sys.evaluate(nm.time(), nm.displacement(), nm.velocity());
    dP = std::max(dP, std::fabs(s.forces[0].P[0] - sys.forces()[0].P[0]));
    dz = std::max(dz, std::fabs(s.u_v[1] - nm.displacement()[model.ntb + 1]));
    P_dyn = std::max(P_dyn, std::fabs(s.forces[0].P[0] - P0));
  }
  std::printf("  gamma 0.6, beta 0.35: the coupled step against Newmark on the CoupledSystem: wheel load %.3g N "
              "apart (dynamic %.4g N), bounce %.3g m apart\n", dP, P_dyn, dz);
  CHECK(P_dyn > 0.05 * P0);  // the sine does load the wheel
  CHECK(dP < 1e-5);
  CHECK(dz < 1e-11);
}
