// Plane Hermite beams: static deflections against the closed forms (Timoshenko & Gere), and one
// constant force crossing a simply supported beam against Frýba's modal series (Frýba 1999, §1).
#include <cmath>
#include <cstdio>

#include "check.hpp"
#include "tblad/analytic.hpp"
#include "tblad/damping.hpp"
#include "tblad/errors.hpp"
#include "tblad/ida.hpp"
#include "tblad/linear_solver.hpp"
#include "tblad/moving_load.hpp"

using namespace tblad;

namespace {
constexpr double kL = 25.0, kMass = 1.0e4, kF1 = 4.0, kP = 1.0e5;
double ei_for_f1() {  // f1 = (π/L)²·√(EI/m)/(2π)
  const double w1 = 2 * M_PI * kF1;
  return w1 * w1 * kMass * std::pow(kL / M_PI, 4);
}
Vec static_solve(const PlaneBeam& b, const Vec& f) {
  auto s = make_solver(SolverKind::Cholmod);
  s->compute(b.stiffness());
  Vec u;
  s->solve(f, u);
  return u;
}

struct Run {
  double max_error_rel;   // max |w_FE − w_Frýba| / δ_static over the record
  double peak_fe, peak_ref;
  double t_peak_ref;
};

Run compare(double alpha_speed, double xi, double element_length, double dt) {
  const double EI = ei_for_f1();
  PlaneBeamSpec spec;
  spec.spans = {kL};
  spec.EI = EI;
  spec.mass = kMass;
  spec.element_length = element_length;
  PlaneBeam beam(spec);
  // Rayleigh damping with ξ on the first two modes (f2 = 4 f1 for a simply supported beam)
  RayleighCoefficients rc;
  if (xi > 0) rc = rayleigh_from_frequencies(kF1, 4 * kF1, xi, xi);
  MovingForceTrain train;
  train.offsets = {0.0};
  train.loads = {kP};
  train.speed = alpha_speed * 2 * kF1 * kL;
  MovingLoadSystem sys(beam, train, rc.alpha, rc.beta);
  NewmarkOptions o;
  o.dt = dt;
  const double t_end = kL / train.speed + 2.0 / kF1;  // two periods of free vibration after exit
  const int steps = static_cast<int>(std::ceil(t_end / dt));
  const auto mid = beam.vertical_at(kL / 2);
  std::vector<double> times;
  std::vector<double> w;
  integrate_newmark(sys, o, 0.0, Vec::Zero(beam.size()), Vec::Zero(beam.size()), steps,
                    [&](int, double t, const Vec& u, const Vec&, const Vec&) {
                      times.push_back(t);
                      w.push_back(-gather(mid, u));  // deflection positive down
                    });
  FrybaBeam fb;
  fb.L = kL;
  fb.EI = EI;
  fb.m = kMass;
  fb.rayleigh_alpha = rc.alpha;
  fb.rayleigh_beta = rc.beta;
  fb.modes = 200;
  const auto ref = fryba_moving_forces(fb, {kP}, {0.0}, train.speed, 0.0, kL / 2, times);
  const double dst = kP * kL * kL * kL / (48 * EI);
  Run r{0, 0, 0, 0};
  for (size_t i = 0; i < times.size(); ++i) {
    r.max_error_rel = std::max(r.max_error_rel, std::fabs(w[i] - ref.deflection[i]) / dst);
    r.peak_fe = std::max(r.peak_fe, w[i]);
    if (ref.deflection[i] > r.peak_ref) {
      r.peak_ref = ref.deflection[i];
      r.t_peak_ref = times[i];
    }
  }
  r.peak_fe /= dst;
  r.peak_ref /= dst;
  return r;
}
}  // namespace

TEST(static_point_load_and_self_weight_match_closed_forms) {
  const double EI = 2.0e9, m = 5000.0, g = 9.81, L = 20.0;
  PlaneBeamSpec spec;
  spec.spans = {L};
  spec.EI = EI;
  spec.mass = m;
  spec.element_length = 1.0;
  PlaneBeam beam(spec);
  // point load P at a = 6 m: w(L/2) = P·b·(3L² − 4b²)/(48EI) for b = L − a ≥ … use the general
  // formula w(x ≥ a) = P·a·(L − x)·(2Lx − x² − a²)/(6EIL); Hermite elements are exact at nodes.
  const double P = 1e5, a = 6.0, x = 10.0;
  Vec f = Vec::Zero(beam.size());
  scatter(beam.vertical_at(a), -P, f);
  Vec u = static_solve(beam, f);
  const double exact = P * a * (L - x) * (2 * L * x - x * x - a * a) / (6 * EI * L);
  CHECK_REL(-gather(beam.vertical_at(x), u), exact, 1e-10);  // exact up to round-off
  // self-weight q = m·g: 5qL⁴/(384EI) at mid-span. The consistent load vector of a uniform load is
  // M·(g on w DOFs) only for a lumped pattern, so build it from the element load vector qL/2, qL²/12.
  Vec fw = Vec::Zero(beam.size());
  const auto& nodes = beam.nodes();
  for (int e = 0; e + 1 < static_cast<int>(nodes.size()); ++e) {
    const double le = nodes[e + 1] - nodes[e], q = -m * g;
    const double fe[4] = {q * le / 2, q * le * le / 12, q * le / 2, -q * le * le / 12};
    for (int k = 0; k < 4; ++k)
      if (beam.element_dofs(e)[k] >= 0) fw[beam.element_dofs(e)[k]] += fe[k];
  }
  u = static_solve(beam, fw);
  CHECK_REL(-gather(beam.vertical_at(L / 2), u), 5 * m * g * std::pow(L, 4) / (384 * EI), 1e-10);
}

TEST(two_span_continuous_beam_reactions) {
  // Uniform load on two equal spans: the mid-support reaction is 10qL/8 (Timoshenko).
  const double EI = 1e9, L = 10.0, q = 1e4;
  PlaneBeamSpec spec;
  spec.spans = {L, L};
  spec.EI = EI;
  spec.mass = 1.0;
  spec.element_length = 0.5;
  PlaneBeam beam(spec);
  // Deflection at the centre of span 1 for a unit point load at the centre of span 2 is, by
  // Maxwell–Betti, equal to that at span 2 for a load in span 1: symmetry check of K⁻¹.
  Vec f1 = Vec::Zero(beam.size()), f2 = Vec::Zero(beam.size());
  scatter(beam.vertical_at(5.0), -q, f1);
  scatter(beam.vertical_at(15.0), -q, f2);
  const Vec u1 = static_solve(beam, f1), u2 = static_solve(beam, f2);
  CHECK_REL(gather(beam.vertical_at(15.0), u1), gather(beam.vertical_at(5.0), u2), 1e-12);
  // Point load P at the centre of span 1 of a two-span beam: w(centre) = 23PL³/(1536EI).
  CHECK_REL(-gather(beam.vertical_at(5.0), u1), 23 * q * L * L * L / (1536 * EI), 1e-10);
}

TEST(moving_force_matches_fryba_series_with_convergence) {
  // Tolerance: 1 % of the static mid-span deflection at the converged mesh/dt (the issue's
  // requirement); coarser levels are printed to show the convergence.
  std::printf("  alpha   xi    h(m)   dt(s)     max|err|/d_st  peakFE/d_st peakRef/d_st t_peak(s) exit(s)\n");
  for (double xi : {0.0, 0.02}) {
    for (double alpha : {0.1, 0.25, 0.5, 1.0, 2.0}) {
      double prev_err = 1e9, coarsest_err = 0.0;
      for (int level = 0; level < 4; ++level) {
        const double h = 25.0 / (8 << level);          // 8, 16, 32, 64 elements
        const double dt = 1.0 / kF1 / (50 << level);   // 50 … 400 steps per period
        const Run r = compare(alpha, xi, h, dt);
        const double exit = kL / (alpha * 2 * kF1 * kL);
        std::printf("  %5.2f  %4.2f  %6.4f  %8.2e  %12.5f  %10.5f  %10.5f  %8.4f  %7.4f\n", alpha,
                    xi, h, dt, r.max_error_rel, r.peak_fe, r.peak_ref, r.t_peak_ref, exit);
        if (level == 0) coarsest_err = r.max_error_rel;
        if (level == 3) {
          CHECK(r.max_error_rel < 0.01);
          CHECK(r.max_error_rel < prev_err * 1.05);  // converging, not diverging
          CHECK(r.max_error_rel < coarsest_err);     // the coarsest column's error is the larger
          // the peaks differ by no more than the largest pointwise difference (|max f − max g| ≤
          // max |f − g|, both over d_st): the printed peaks agree within the finest error
          CHECK(std::abs(r.peak_fe - r.peak_ref) <= r.max_error_rel * (1 + 1e-12));
        }
        prev_err = r.max_error_rel;
      }
    }
  }
  // At α = 2 the maximum comes after the force has left the beam (Frýba Fig. 1.3): check that the
  // test really covers the free vibration after exit.
  const Run r = compare(2.0, 0.0, 25.0 / 32, 1.0 / kF1 / 200);
  CHECK(r.t_peak_ref > kL / (2.0 * 2 * kF1 * kL));
}

TEST_IDA(ida_and_newmark_agree_on_the_moving_force) {
  REQUIRE(ida_available());  // TEST_IDA: skipped at registration in a build without IDA
  const double EI = ei_for_f1();
  PlaneBeamSpec spec;
  spec.spans = {kL};
  spec.EI = EI;
  spec.mass = kMass;
  spec.element_length = kL / 16;
  PlaneBeam beam(spec);
  const auto rc = rayleigh_from_frequencies(kF1, 4 * kF1, 0.02, 0.02);
  MovingForceTrain train;
  train.offsets = {0.0, 3.0};
  train.loads = {kP, kP};
  train.speed = 0.25 * 2 * kF1 * kL;
  MovingLoadSystem sys(beam, train, rc.alpha, rc.beta);
  const double dt = 1.0 / kF1 / 400, t_end = train.exit_time(kL) + 0.5;
  const int steps = static_cast<int>(t_end / dt);
  const auto mid = beam.vertical_at(kL / 2);
  std::vector<double> times, w_nm, w_ida;
  NewmarkOptions o;
  o.dt = dt;
  integrate_newmark(sys, o, 0, Vec::Zero(beam.size()), Vec::Zero(beam.size()), steps,
                    [&](int, double t, const Vec& u, const Vec&, const Vec&) {
                      times.push_back(t);
                      w_nm.push_back(-gather(mid, u));
                    });
  IdaOptions io;
  io.rtol = 1e-8;
  io.atol = 1e-12;
  io.max_step = dt * 4;
  integrate_ida(sys, io, 0, Vec::Zero(beam.size()), Vec::Zero(beam.size()), times,
                [&](int, double, const Vec& u, const Vec&, const Vec&) { w_ida.push_back(-gather(mid, u)); });
  double peak = 0, err = 0;
  for (size_t i = 0; i < times.size(); ++i) {
    peak = std::max(peak, std::fabs(w_nm[i]));
    err = std::max(err, std::fabs(w_nm[i] - w_ida[i]));
  }
  std::printf("  Newmark vs IDA: max difference %.3e m = %.4f %% of the peak %.4e m\n", err, 100 * err / peak, peak);
  CHECK(err < 0.005 * peak);  // the 0.5 %: both are converged well below it at this dt
}

TEST(fryba_series_is_zero_before_entry_and_its_acceleration_is_the_deflections_second_derivative) {
  // Two properties of the series that hold whatever its numbers: before the force reaches the
  // beam it has done nothing (deflection and acceleration exactly 0), and the acceleration it
  // returns is d²w/dt² of the deflection it returns, in the forced phase and in the free vibration
  // after exit, with damping (Rayleigh, ξ = 5 % on modes 1 and 2). Central differences of the
  // series' own deflection with h = 1e-5 s and 6 modes (ω₆ h = 0.009): truncation (ω₆h)²/12 ≈ 7e-6
  // of mode 6's share, rounding ~1e-16·w/h² ≈ 1e-6·w against |ẅ| ~ ω₁²·w ≈ 600 w; tolerance 1e-4
  // of the largest |ẅ| sampled. (A damping term of the forced or free phase off by a factor 2ξ
  // or ω changes ẅ by several per cent.)
  FrybaBeam fb;
  fb.L = kL;
  fb.EI = ei_for_f1();
  fb.m = kMass;
  fb.modes = 6;
  const auto rc = rayleigh_from_frequencies(kF1, 4 * kF1, 0.05, 0.05);
  fb.rayleigh_alpha = rc.alpha;
  fb.rayleigh_beta = rc.beta;
  const double v = 0.2 * 2 * kF1 * kL, x_start = -5.0, x = 0.4 * kL;
  const double t_in = -x_start / v, t_out = t_in + kL / v;
  const std::vector<double> before = {0.0, 0.5 * t_in, 0.999 * t_in, t_in};
  const FrybaResult r0 = fryba_moving_forces(fb, {kP}, {0.0}, v, x_start, x, before);
  for (size_t i = 0; i < before.size(); ++i) {
    CHECK(r0.deflection[i] == 0.0);
    CHECK(r0.acceleration[i] == 0.0);
  }
  const double h = 1e-5;
  const std::vector<double> at = {t_in + 0.13 * (t_out - t_in), t_in + 0.55 * (t_out - t_in),
                                  t_in + 0.91 * (t_out - t_in), t_out + 0.07 / kF1, t_out + 0.61 / kF1};
  std::vector<double> times;
  for (double t : at)
    for (double d : {-h, 0.0, h}) times.push_back(t + d);
  const FrybaResult r = fryba_moving_forces(fb, {kP}, {0.0}, v, x_start, x, times);
  double amax = 0.0;
  for (size_t j = 0; j < at.size(); ++j) amax = std::max(amax, std::fabs(r.acceleration[3 * j + 1]));
  for (size_t j = 0; j < at.size(); ++j) {
    const double fd = (r.deflection[3 * j + 2] - 2 * r.deflection[3 * j + 1] + r.deflection[3 * j]) / (h * h);
    CHECK_NEAR(r.acceleration[3 * j + 1], fd, 1e-4 * amax);
  }
  CHECK(amax > 0.0);
}

TEST(bad_beam_and_train_input_names_the_field) {
  PlaneBeamSpec spec;
  spec.spans = {-5.0};
  spec.EI = 1e9;
  spec.mass = 1e3;
  try {
    PlaneBeam b(spec);
    CHECK(false);
  } catch (const InputError& e) {
    CHECK(e.field() == "spans[0]");
  }
  spec.spans = {10.0};
  spec.EI = 0.0;
  CHECK_THROWS(PlaneBeam{spec}, InputError);
  spec.EI = 1e9;
  PlaneBeam b(spec);
  CHECK_THROWS(b.vertical_at(10.5), InputError);
  MovingForceTrain t;
  t.offsets = {0.0};
  t.loads = {1e5};
  t.speed = 0.0;
  CHECK_THROWS(t.validate(), InputError);
}

TEST(a_record_past_the_memory_limit_is_refused_before_it_is_allocated) {
  // record_from_rest keeps (steps + 1) rows of the time and, per recorded point, a deflection and
  // an acceleration: 1 + 2·points columns of doubles. Asked for 1e12 steps at one point, 8·(1e12 + 1)·3
  // bytes = 22 TiB, far past the 4 GiB limit (check::record_size), it throws InputError naming dt
  // with the rows and columns it would have needed, before allocating anything (allocated, the
  // 8 TB would fail or exhaust the machine).
  PlaneBeamSpec spec;
  spec.spans = {10.0};
  spec.EI = 1e9;
  spec.mass = 1e3;
  PlaneBeam beam(spec);
  MovingForceTrain train;
  train.offsets = {0.0};
  train.loads = {1e5};
  train.speed = 10.0;
  MovingLoadSystem sys(beam, train, 0.0, 0.0);
  const auto mid = beam.vertical_at(5.0);
  NewmarkOptions o;
  try {
    record_from_rest(sys, o, 1000000000000LL, 1, [&](size_t, const Vec& u) { return gather(mid, u); });
    CHECK(false);
  } catch (const InputError& e) {
    CHECK(e.field() == "dt");
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find("1000000000001 rows of 3 values") != std::string::npos);
  }
}
