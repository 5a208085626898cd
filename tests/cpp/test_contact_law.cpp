// The contact-law interface of the coupled step: a law written here (a toy linear spring) runs
// through the same step without any change to it; a wheel that lifts off a step in the rail and
// lands again against the closed forms of free flight and of a rigid mass landing on Hertz
// springs; non-convergence reported with time, wheel and place.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "check.hpp"
#include "fixtures.hpp"
#include "tblad/contact.hpp"
#include "tblad/contact_geometry.hpp"
#include "tblad/contact_law.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/errors.hpp"
#include "tblad/track.hpp"
#include "tblad/vehicle.hpp"

using namespace tblad;

namespace {

VehicleModel wheelset(double m) { return tblad_test::rigid_wheelset(m); }
using tblad_test::LinearSpringLaw;  // a law of the tests' own (fixtures.hpp)

using tblad_test::ground_track;  // a slab on rigid ground (fixtures.hpp)

}  // namespace

TEST(a_law_of_ones_own_runs_through_the_coupled_step) {
  // Toy law: linear wheel springs k = 2 MN/m, far softer than the track (point stiffness ~1e8 N/m).
  // (a) The static start sinks the wheelset by P/k (the law's static_compression) and the wheel
  // loads are m·g/2 — exactly, a linear solve. (b) Released 1 mm above that equilibrium, the
  // wheelset bounces at ω² = 2·k_s/m with k_s the spring in series with the track's static point
  // stiffness at the wheel (measured from the static state): period to 1 % (the trapezoidal rule's
  // period elongation at 400 steps per period is 1e-5; the track's own inertia adds ~0.1 %).
  const double m = 1000.0, k = 2.0e6;
  const TrackBridgeModel tb = ground_track(20.0, 10.0, 60.0e6, 60.64);
  Train train;
  train.vehicles = {wheelset(m)};
  train.offsets = {0.0};
  CoupledOptions o;
  o.speed = 1e-3;  // at rest, in effect
  o.dt = 1e-3;
  o.x_front_start = 10.0;
  o.x_last_end = 10.5;
  o.law = std::make_shared<LinearSpringLaw>(k);
  RailIrregularity irr;
  const CoupledModel model(tb, train, irr, o);
  CHECK(model.law->name() == "linear-spring");
  CoupledResult rep;
  CoupledState s = static_start(model, &rep);
  const double P = m * 9.81 / 2;
  CHECK_REL(rep.static_P[0], P, 1e-9);
  CHECK_REL(rep.static_P[1], P, 1e-9);
  // the rail under the wheel and the wheel's sink below it
  const double rail = s.place.G[0].dot(s.u_tb);
  const double wheel = model.wheel_value(0, 0, s.u_v);
  CHECK_REL(rail - wheel, P / k, 1e-9);
  const double k_track = P / -rail;  // static point stiffness of one rail at the wheel
  // release 1 mm up and count the period of the bounce
  s.u_v[1] += 1e-3;
  StepWorkspace ws;
  const double ks = 1.0 / (1.0 / k + 1.0 / k_track);
  const double T = 2 * M_PI / std::sqrt(2 * ks / m);
  std::vector<double> up_crossings;
  double z_prev = s.u_v[1] - (wheel);
  for (int n = 0; n < static_cast<int>(3.2 * T / o.dt); ++n) {
    newmark_step(model, s, ws);
    const double z = s.u_v[1] - wheel;
    if (z_prev < 0 && z >= 0) up_crossings.push_back(s.t - o.dt * z / (z - z_prev));
    z_prev = z;
  }
  CHECK(up_crossings.size() >= 3);
  const double T_num = (up_crossings.back() - up_crossings.front()) / (up_crossings.size() - 1);
  std::printf("  toy law: k_track %.4g N/m, period %.6f s, closed form %.6f s\n", k_track, T_num, T);
  CHECK_REL(T_num, T, 0.01);
}

TEST(a_stiff_toy_spring_reproduces_the_corresponding_constraint) {
  // Penalty limit: linear wheel springs of 1e11 N/m (compliance 1e-3 of the track's) against the
  // corresponding constraint on a wheelset crossing a 1 mm vertical sine (wavelength 2 m) at
  // 10 m/s. Measured: the difference does not change with k from 1e9 to 1e11 (4.9e-3, 4.6e-3,
  // 4.7e-3) but halves with dt — it is the two time discretisations (the constraint's projected
  // wheelset rates against the spring's free trapezoidal wheelset), both converging to the same
  // solution. Checked: RMS |ΔP| below 1 % of the RMS dynamic load at dt = 0.25 ms, and falling
  // at least as fast as dt (ratio < 0.6 per halving).
  const TrackBridgeModel tb = ground_track(20.0, 10.0, 60.0e6, 60.64);
  Train train;
  train.vehicles = {wheelset(1000.0)};
  train.offsets = {0.0};
  const RailIrregularity irr = tblad_test::sine_rails(0.5e-3, 2.0);
  CoupledOptions o;
  o.speed = 10.0;
  o.dt = 2.5e-4;
  o.x_front_start = 2.0;
  o.x_last_end = 18.0;
  const CoupledResult rc = simulate_coupled(tb, train, irr, o);
  CHECK(rc.contact_law == "corresponding");
  double d_prev = 0;
  for (double dt : {2.5e-4, 1.25e-4}) {
    o.dt = dt;
    o.law = nullptr;
    const CoupledResult rc2 = simulate_coupled(tb, train, irr, o);
    o.law = std::make_shared<LinearSpringLaw>(1e11);
    o.force_tolerance = 1e-3;
    const CoupledResult rs = simulate_coupled(tb, train, irr, o);
    CHECK(rs.contact_law == "linear-spring");
    double d2 = 0, p2 = 0;
    for (int i = 0; i < rc2.wheel_P.rows(); ++i) {
      d2 += std::pow(rs.wheel_P(i, 0) - rc2.wheel_P(i, 0), 2);
      p2 += std::pow(rc2.wheel_P(i, 0) - rc2.static_P[0], 2);
    }
    const double rel = std::sqrt(d2 / p2);
    std::printf("  dt %.3g s: spring 1e11 N/m vs corresponding: RMS |ΔP| / RMS dynamic P = %.3e\n", dt, rel);
    CHECK(p2 > 0);
    if (d_prev > 0) CHECK(rel < 0.6 * d_prev);
    else CHECK(rel < 0.01);
    d_prev = rel;
  }
  // Softer springs, 1e9 and 1e10 N/m, at dt = 0.25 ms (rc: corresponding at that dt). The penalty's
  // own error at the sine's ω = 2πV/λ is, to first order, the shift of the wheel force's quasi-static
  // amplification 1/(1 − ω²/ω_c²), ω_c² = 2k_s/m, k_s = k in series with the track:
  // m·ω²/(2k) = 4.9e-4 / 4.9e-5 of the dynamic load, independent of the track's stiffness. Checked:
  // each within the 1 % of the 1e11 spring, and the penalty's estimate < 0.2 of the difference
  // found, which is therefore the two time discretisations', not the spring's compliance.
  o.dt = 2.5e-4;
  const double omega = 2 * M_PI * o.speed / 2.0;
  for (double k : {1e9, 1e10}) {
    o.law = std::make_shared<LinearSpringLaw>(k);
    const CoupledResult rs = simulate_coupled(tb, train, irr, o);
    double d2 = 0, p2 = 0;
    for (int i = 0; i < rc.wheel_P.rows(); ++i) {
      d2 += std::pow(rs.wheel_P(i, 0) - rc.wheel_P(i, 0), 2);
      p2 += std::pow(rc.wheel_P(i, 0) - rc.static_P[0], 2);
    }
    const double rel = std::sqrt(d2 / p2), penalty = 1000.0 * omega * omega / (2 * k);
    std::printf("  dt 0.00025 s: spring %.0e N/m vs corresponding: %.3e (penalty estimate %.1e)\n", k, rel, penalty);
    CHECK(rel < 0.01);
    CHECK(penalty < 0.2 * rel);
  }
}

TEST(a_wheel_lifts_off_a_rail_step_and_lands_as_a_rigid_mass_on_hertz_springs) {
  // A 1000 kg wheelset without suspension at 20 m/s meets a 5 mm step down in both rails (a ramp
  // of 0.2 ms). It leaves the rails, flies, lands, and — the Hertz springs being undamped —
  // bounces back up: the first flight and the first landing are checked.
  // Closed forms (rigid rail): the rail drops away in 0.2 ms, far faster than the Hertz springs
  // (quarter period ~1.6 ms) can push the wheel, so the wheel starts its free fall at rest from
  // its compressed position δ0 = G·P0^{2/3} below the old rail top: the flight lasts
  // t_f = √(2·D'/g), D' = D − δ0, the landing speed is v_l = √(2·g·D'), and the peak compression
  // δ_m follows from
  // ½·m·v_l² + m·g·δ_m = 2·(2/5)·δ_m^{5/2}/G^{3/2}, the peak force per wheel P_m = (δ_m/G)^{3/2}.
  // The rail here is made near-rigid: 10 kg/m, its bending stiffness ×1000 on pads of 2e11 N/m
  // (with the real rail, bending between the fasteners alone is as compliant as the Hertz spring
  // and the peak drops by 23 %). Its compliance is then < 1 % of the Hertz spring's at the peak,
  // and the ramp 0.6 % of the flight: flight time and distance within 2 %, peak force within 2 %
  // and not above the rigid-rail value.
  const double m = 1000.0, D = 5e-3, V = 20.0, g = 9.81;
  const TrackBridgeModel tb = ground_track(20.0, 10.0, 2.0e11, 10.0, 3.217e-2);
  Train train;
  train.vehicles = {wheelset(m)};
  train.offsets = {0.0};
  // the step as a half-cosine ramp over 4 mm, sampled every 0.2 mm (an unresolved jump would be
  // interpolated with an overshoot that kicks the wheel)
  RailIrregularity irr;
  irr.x0 = 0.0;
  irr.dx = 2e-4;
  const int n = 60001;
  const double x_step = 5.0, ramp = 4e-3;
  irr.z_left = irr.z_right = irr.y_left = irr.y_right = Vec::Zero(n);
  for (int i = 0; i < n; ++i) {
    const double u = std::clamp((irr.x0 + i * irr.dx - x_step) / ramp, 0.0, 1.0);
    irr.z_left[i] = irr.z_right[i] = -D * 0.5 * (1 - std::cos(M_PI * u));
  }
  CoupledOptions o;
  o.speed = V;
  o.dt = 2e-5;
  o.contact = ContactModel::HertzCreep;
  o.x_front_start = 3.0;
  o.x_last_end = 8.0;
  const CoupledResult r = simulate_coupled(tb, train, irr, o);
  const double G = hertz_constant(o.hertz.wheel_radius);
  const double P0 = m * g / 2, d0 = G * std::pow(P0, 2.0 / 3.0);
  const double Dp = D - d0;
  const double v_l = std::sqrt(2 * g * Dp);
  const double t_f = v_l / g;
  // peak compression by bisection of the energy balance
  double lo = 0, hi = 1e-2;
  for (int it = 0; it < 200; ++it) {
    const double dm = 0.5 * (lo + hi);
    const double e = 0.5 * m * v_l * v_l + m * g * dm - 2 * 0.4 * std::pow(dm, 2.5) / std::pow(G, 1.5);
    (e > 0 ? lo : hi) = dm;
  }
  const double P_m = std::pow(lo / G, 1.5);
  CHECK(r.contact_losses.size() >= 2);
  // the first landing's peak: between the first landing and the next lift-off
  double t_land = 0, t_next = 1e9;
  for (const auto& e : r.contact_losses)
    if (e.side == 0) {
      if (t_land == 0) t_land = e.t_end;
      else if (e.t_start > t_land) t_next = std::min(t_next, e.t_start);
    }
  double P_peak = 0;
  for (int i = 0; i < r.wheel_P.rows(); ++i)
    if (r.time[i] >= t_land && r.time[i] <= t_next) P_peak = std::max(P_peak, r.wheel_P(i, 0));
  for (const auto& e : r.contact_losses) {
    if (e.t_start > t_land) continue;  // the bounces after the first landing
    std::printf("  side %d: lift-off t %.5f s at x %.4f m, landing t %.5f s at x %.4f m; flight %.5f s "
                "(closed form %.5f s)\n", e.side, e.t_start, e.x, e.t_end, e.x_end, e.t_end - e.t_start, t_f);
    CHECK_REL(e.t_end - e.t_start, t_f, 0.02);
    CHECK_NEAR(e.x, x_step, 0.05);
    CHECK_REL(e.x_end - e.x, V * t_f, 0.02);
  }
  std::printf("  landing: peak wheel force %.1f kN, rigid-rail closed form %.1f kN (v_landing %.4f m/s)\n",
              P_peak / 1e3, P_m / 1e3, v_l);
  CHECK(P_peak <= P_m * 1.005);
  CHECK_REL(P_peak, P_m, 0.02);
}

TEST(a_force_laws_static_start_is_in_equilibrium_under_the_law) {
  // A metro B car (27 DOFs: bogie yaw, wheelset lateral and roll), loaded unevenly, on a straight,
  // smooth slab track on rigid ground with hertz-creep, spin off and on. The static start solves the static
  // equations with the law's own forces (Newton from the constrained solution). Checked:
  //  (a) at 80 km/h the static residual g + f(u0) − K·u0 is round-off on every DOF: it is what the
  //      start's equations M·a0 = g + f − C·v0 − K·u0 leave beside the moving start's rates (the
  //      wheelsets take the material rate V·∂/∂x of the deflected rail under them, v0 ≠ 0), so
  //      |M·a0 + C·v0| ≤ 1e-9 of the car's weight (the sums carry ~1e-16 of the forces in them,
  //      times the DOFs' couplings);
  //  (b) at rest in effect (V = 1 µm/s: the moving start's rates, ∝ V, 5e-8 of those at 80 km/h)
  //      the accelerations themselves vanish: |a0| ≤ 1e-9·g on the vehicle's DOFs, ≤ 1e-6·g on the
  //      track's (measured ≤ 1.3e-7 m/s²: the round-off residual, ~5e-9 N, over the small inertia of
  //      the rails' rotations).
  // Newton converges quadratically from the constrained start (measured: channel residual 1960 N,
  // 9.1 N, 1.9e-4 N, 1.6e-10 N).
  // The wheel loads sum to the car's weight to 1e-12 in both.
  const TrackBridgeModel tb = ground_track(20.0, 10.0, 60.0e6, 60.64);
  // Loads that the constrained start and the law carry differently: 500 kg on the front wheelset
  // (its wheels carry more than the others, so the car's sinking by the mean compression leaves
  // each wheel's compression off its load) and a steady lateral force of 500 N on the car body
  // (the constraint holds it by the lateral multipliers; the law by the wheelsets' lateral creep
  // and normal forces once they have shifted and yawed)
  VehicleModel car = metro_b_car();
  auto dof = [&](const std::string& name) {
    int d = -1;
    for (size_t k = 0; k < car.dof_names.size(); ++k)
      if (car.dof_names[k] == name) d = static_cast<int>(k);
    REQUIRE(d >= 0);
    return d;
  };
  const int wz = dof("wheelset1.z"), cy = dof("carbody.y");
  car.M(wz, wz) += 500.0;
  car.gravity[wz] -= 500.0 * 9.81;
  car.total_mass += 500.0;
  car.gravity[cy] += 500.0;
  const Train train = uniform_train(car, 1, 22.5);
  const double g = 9.81, W = train.vehicles[0].total_mass * g;
  RailIrregularity irr;  // none: straight and smooth
  for (double V : {80.0 / 3.6, 1e-6})
    for (bool spin : {false, true}) {
      CoupledOptions o;
      o.speed = V;
      o.dt = 1e-3;
      o.contact = ContactModel::HertzCreep;
      o.hertz.spin = spin;
      o.x_front_start = 24.0;
      o.x_last_end = V > 1.0 ? 25.0 : 24.0 - 18.1 + 0.01;  // the rear wheelset starts 18.1 m behind
      const CoupledModel model(tb, train, irr, o);
      CoupledResult rep;
      const CoupledState s = static_start(model, &rep);
      const Vec rv = car.M * s.a_v + car.C * s.v_v;
      const Vec rtb = model.track.M * s.a_tb + model.track.C * s.v_tb;
      double P = 0.0;
      for (const auto& f : s.forces) P += f.P[0] + f.P[1];
      const double av = s.a_v.cwiseAbs().maxCoeff(), atb = s.a_tb.cwiseAbs().maxCoeff();
      std::printf("  V %.3g m/s, spin %d: static residual vehicle %.3g N, track %.3g N; max |a0| vehicle "
                  "%.3g, track %.3g m/s^2; sum P - weight %.3g N\n",
                  V, spin, rv.cwiseAbs().maxCoeff(), rtb.cwiseAbs().maxCoeff(), av, atb, P - W);
      CHECK(rv.cwiseAbs().maxCoeff() <= 1e-9 * W);
      CHECK(rtb.cwiseAbs().maxCoeff() <= 1e-9 * W);
      CHECK_REL(P, W, 1e-12);
      CHECK_REL(rep.static_contact_force, P, 1e-12);
      if (V > 1.0) continue;
      CHECK(av <= 1e-9 * g);
      CHECK(atb <= 1e-6 * g);
    }
}

TEST(a_static_start_that_cannot_converge_names_time_wheel_place_and_residual) {
  // The static start's Newton reports as the step does: a force tolerance no iterate can meet
  // (1e-30 N, below the round-off of ~1e-10 N its iterates reach) gives the time, the wheel, its
  // place and the residual in the message.
  const TrackBridgeModel tb = ground_track(20.0, 10.0, 60.0e6, 60.64);
  const Train train = uniform_train(metro_b_car(), 1, 22.5);
  RailIrregularity irr;
  CoupledOptions o;
  o.speed = 80.0 / 3.6;
  o.contact = ContactModel::HertzCreep;
  o.force_tolerance = 1e-30;
  o.x_front_start = 24.0;
  o.x_last_end = 25.0;
  const CoupledModel model(tb, train, irr, o);
  try {
    static_start(model);
    FAIL_CHECK("no SimulationError");
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    std::printf("  %s\n", m.c_str());
    CHECK(m.find("static start did not converge at t = 0 s") != std::string::npos);
    CHECK(m.find("of wheelset ") != std::string::npos);
    CHECK(m.find(" at x = ") != std::string::npos);
    CHECK(m.find(" N after 50 Newton iterations (tolerance 1e-30)") != std::string::npos);
  }
}

TEST(non_convergence_names_time_wheel_place_and_residual) {
  // One true solve allowed (max_iterations = 1): the forces cannot follow the 1 mm × 2 m sine under
  // the wheel (they change by ~10 N a step against the 0.1 N tolerance), so no step converges. With
  // stop_on_nonconvergence the run stops with a SimulationError naming the time, the wheel and the
  // place; without, every step is recorded and the run completes.
  const TrackBridgeModel tb = ground_track(20.0, 10.0, 60.0e6, 60.64);
  Train train;
  train.vehicles = {wheelset(1000.0)};
  train.offsets = {0.0};
  RailIrregularity irr;
  irr.x0 = 0.0;
  irr.dx = 0.01;
  irr.z_left = irr.z_right = irr.y_left = irr.y_right = Vec::Zero(2001);
  for (int i = 0; i < 2001; ++i) irr.z_left[i] = irr.z_right[i] = 0.5e-3 * std::sin(2 * M_PI * i * irr.dx / 2.0);
  CoupledOptions o;
  o.speed = 10.0;
  o.dt = 1e-3;
  o.contact = ContactModel::HertzCreep;
  o.x_front_start = 5.0;
  o.x_last_end = 5.1;
  o.max_iterations = 1;
  bool thrown = false;
  try {
    simulate_coupled(tb, train, irr, o);
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    std::printf("  %s\n", msg.c_str());
    thrown = msg.find("t = ") != std::string::npos && msg.find("wheelset 0 of car 0") != std::string::npos &&
             msg.find("x = ") != std::string::npos && msg.find("residual") != std::string::npos;
  }
  CHECK(thrown);
  o.stop_on_nonconvergence = false;
  const CoupledResult r = simulate_coupled(tb, train, irr, o);
  CHECK(static_cast<long>(r.unconverged.size()) == r.steps);
  CHECK(r.unconverged.front().residual > o.force_tolerance);
}

TEST(the_corresponding_law_reports_contact_only_under_a_positive_load) {
  // The constraint's multipliers are the wheel loads: a wheel carrying P > 0 is in contact, one
  // carrying exactly 0 or pulling (P < 0) is not; the lateral multiplier is split equally.
  const auto law = make_corresponding_law();
  const WheelsetRef ws = tblad_test::rigid_wheelset(1000.0).wheelsets[0];
  ChannelKinematics k;
  ChannelResidual out;
  const double loaded[kContactChannels] = {5.0e4, 1.0, 2.0e3};
  law->evaluate(ws, loaded, k, out);
  CHECK(out.in_contact[0]);
  CHECK(out.in_contact[1]);
  CHECK(out.forces.P[0] == 5.0e4);
  CHECK(out.forces.Fy[0] == 1.0e3);
  CHECK(out.forces.Fy[1] == 1.0e3);
  const double unloaded[kContactChannels] = {0.0, 0.0, 0.0};
  law->evaluate(ws, unloaded, k, out);
  CHECK(!out.in_contact[0]);
  CHECK(!out.in_contact[1]);
  const double pulling[kContactChannels] = {-1.0, -1.0, 0.0};
  law->evaluate(ws, pulling, k, out);
  CHECK(!out.in_contact[0]);
  CHECK(!out.in_contact[1]);
}

TEST(the_hertz_creep_laws_residual_is_its_forces_and_its_derivatives_are_the_residuals) {
  // The hertz-creep law's residual R = λ − (P_left, P_right, Fy_left + Fy_right) against
  // hertz_creep_forces, and its ∂R/∂d, ∂R/∂ḋ (what the coupled step's Newton matrix is made of)
  // against central differences of that residual, with a
  // contact-geometry table whose Hertz constants change with dy (G_left = G0·(1 + 50·dy),
  // G_right = G0·(1 − 50·dy)), so that the wheel loads depend on the lateral channel too
  // (∂P_i/∂dy ≠ 0: the conical tread's are 0), its contact angles and radii with dy as well; the
  // wheels loaded unequally, the wheelset off centre, sliding and yawing. Steps 1e-9 m for the
  // vertical channels (compressions ~1e-4 m), 1e-8 m for the lateral one, 1e-7 m/s for the rates:
  // truncation ~(h/scale)² < 1e-8, round-off ~1e-16·|R|/h < 1e-6 of the derivatives; tolerance
  // 1e-5 of each column's largest entry.
  const WheelsetRef ws = tblad_test::rigid_wheelset(1000.0).wheelsets[0];
  const double G0 = hertz_constant(0.42);
  ContactGeometryColumns cols;
  for (int i = 0; i <= 40; ++i) {
    const double y = -0.01 + 5e-4 * i;
    cols.y.push_back(y);
    cols.r_left.push_back(0.42 + 0.05 * y);
    cols.r_right.push_back(0.42 - 0.05 * y);
    cols.delta_left.push_back(0.05 + 2.0 * y);
    cols.delta_right.push_back(0.05 - 2.0 * y);
    cols.roll.push_back(0.0);
    cols.yc_left.push_back(0.75 + y);
    cols.yc_right.push_back(-0.75 + y);
    cols.A_left.push_back(1.19);
    cols.A_right.push_back(1.19);
    cols.B_left.push_back(1.67);
    cols.B_right.push_back(1.67);
    cols.G_left.push_back(G0 * (1 + 50 * y));
    cols.G_right.push_back(G0 * (1 - 50 * y));
  }
  HertzCreepParams hp;
  hp.geometry = std::make_shared<const ContactGeometryTable>(cols, hp.young, hp.poisson);
  const auto law = make_hertz_creep_law(hp);
  ChannelKinematics k;
  k.speed = 10.0;
  k.d[0] = -1.1 * G0 * std::pow(5e4, 2.0 / 3.0);
  k.d[1] = -0.9 * G0 * std::pow(5e4, 2.0 / 3.0);
  k.d[2] = 2.3e-3;
  k.rate[2] = 0.02;
  k.yaw = 1e-3;
  k.yaw_rate = 0.01;
  const double lam[kContactChannels] = {4e4, 6e4, 1e3};
  ChannelResidual r0;
  law->evaluate(ws, lam, k, r0);
  CHECK((r0.in_contact[0] && r0.in_contact[1]));
  {  // the residual itself: λ minus the wheelset's forces of hertz_creep_forces at the same state,
     // the two wheel loads and the lateral force of the pair, Fy_left + Fy_right (the same
     // arithmetic: equal to 1e-12 of the loads)
    WheelsetContactState st;
    st.speed = k.speed;
    st.dz[0] = k.d[0];
    st.dz[1] = k.d[1];
    st.dy = k.d[2];
    st.dy_dot = k.rate[2];
    st.yaw = k.yaw;
    st.yaw_dot = k.yaw_rate;
    WheelsetContactForces f;
    hertz_creep_forces(hp, ws, st, f);
    CHECK(std::fabs(f.Fy[0]) > 100.0);
    CHECK(std::fabs(f.Fy[0] - f.Fy[1]) > 100.0);  // unequal: their sum and difference differ
    const double phi[kContactChannels] = {f.P[0], f.P[1], f.Fy[0] + f.Fy[1]};
    for (int c = 0; c < kContactChannels; ++c) CHECK_NEAR(r0.r[c], lam[c] - phi[c], 1e-12 * 5e4);
    CHECK(r0.forces.Fy[0] == f.Fy[0]);
    CHECK(r0.forces.Fy[1] == f.Fy[1]);
  }
  auto residual = [&](const ChannelKinematics& kk, int row) {
    ChannelResidual r;
    law->evaluate(ws, lam, kk, r);
    return r.r[row];
  };
  double worst = 0.0;
  for (int rates = 0; rates < 2; ++rates)
    for (int c = 0; c < kContactChannels; ++c) {
      const double h = rates ? 1e-7 : (c == 2 ? 1e-8 : 1e-9);
      ChannelKinematics kp = k, km = k;
      (rates ? kp.rate : kp.d)[c] += h;
      (rates ? km.rate : km.d)[c] -= h;
      double fd[kContactChannels], an[kContactChannels], scale = 0.0;
      for (int row = 0; row < kContactChannels; ++row) {
        fd[row] = (residual(kp, row) - residual(km, row)) / (2 * h);
        an[row] = rates ? r0.dr_drate[row][c] : r0.dr_dd[row][c];
        scale = std::max(scale, std::fabs(fd[row]));
      }
      CAPTURE(rates);
      CAPTURE(c);
      for (int row = 0; row < kContactChannels; ++row) {
        CAPTURE(row);
        CHECK_NEAR(an[row], fd[row], 1e-5 * std::max(scale, 1.0));
        worst = std::max(worst, std::fabs(an[row] - fd[row]) / std::max(scale, 1.0));
      }
      if (!rates) CHECK(scale > 1e5);  // every displacement column is a real dependence
    }
  std::printf("  largest difference from the central differences: %.2e of a column's largest entry\n", worst);
  CHECK(std::fabs(r0.dr_dd[0][2]) > 1e4);  // ∂P/∂dy through G(dy), both wheels
  CHECK(std::fabs(r0.dr_dd[1][2]) > 1e4);
}
