// The coupled train–track–bridge step on small systems with known answers: static equilibrium
// (the deck and ground carry the weights), and a heavy wheelset crawling over a simply supported
// span against Frýba's moving-force series.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "check.hpp"
#include "tblad/analytic.hpp"
#include "tblad/coupled.hpp"
#include "tblad/errors.hpp"
#include "tblad/track.hpp"

using namespace tblad;

namespace {
constexpr double kL = 27.0, kMass = 1.0e4, kF1 = 4.0;

double ei() { return std::pow(2 * M_PI * kF1, 2) * kMass * std::pow(kL / M_PI, 4); }

// Simply supported span, vertical bending modes sin(nπx/L)·√(2/(mL)) (mass-normalised), no lateral
// or torsional motion (their shapes are zero: the deck is rigid in those directions).
ModalBridge ss_bridge(int modes, double xi) {
  ModalBridge b;
  const int ns = 109;
  b.x = Vec::LinSpaced(ns, 0.0, kL);
  b.frequencies_hz.resize(modes);
  b.damping_ratios = Vec::Constant(modes, xi);
  b.w = Mat::Zero(ns, modes);
  b.w_slope = Mat::Zero(ns, modes);
  b.v = Mat::Zero(ns, modes);
  b.theta = Mat::Zero(ns, modes);
  for (int n = 1; n <= modes; ++n) {
    const double k = n * M_PI / kL;
    b.frequencies_hz[n - 1] = k * k * std::sqrt(ei() / kMass) / (2 * M_PI);
    b.kinds.push_back("vertical");
    for (int i = 0; i < ns; ++i) {
      b.w(i, n - 1) = std::sqrt(2.0 / (kMass * kL)) * std::sin(k * b.x[i]);
      b.w_slope(i, n - 1) = std::sqrt(2.0 / (kMass * kL)) * k * std::cos(k * b.x[i]);
    }
  }
  return b;
}

// One rigid wheelset (y, z, roll) of mass m: the simplest vehicle.
VehicleModel wheelset(double m) {
  VehicleModel v;
  v.name = "wheelset";
  v.M = Mat::Zero(3, 3);
  v.M.diagonal() << m, m, m * 0.75 * 0.75 / 2;
  v.C = Mat::Zero(3, 3);
  v.K = Mat::Zero(3, 3);
  v.gravity = Vec::Zero(3);
  v.gravity[1] = -m * 9.81;
  v.dof_names = {"ws.y", "ws.z", "ws.roll"};
  WheelsetRef w;
  w.dof_y = 0;
  w.dof_z = 1;
  w.dof_roll = 2;
  v.wheelsets.push_back(w);
  v.total_mass = m;
  return v;
}

TrackSpec slab_spec(double approach) {
  TrackSpec s;
  s.type = TrackType::Slab;
  s.approach = approach;
  s.spans = {kL};
  return s;
}
}  // namespace

TEST(static_equilibrium_carries_the_weights_to_deck_and_ground) {
  // Gravity only, the train at rest: the contact forces sum to the train's weight, and the forces
  // that the lowest connections (pads/isolators on the deck or the ground) pass down sum to the
  // weights of the train and of the track (girder equilibrium: that is what the bearings carry,
  // apart from the girder's own dead load). Tolerance 1e-6 relative: a linear solve whose stiffest
  // springs (the rail-end clamps) are 1e4 times the largest track stiffness.
  for (auto type : {TrackType::Slab, TrackType::Ladder}) {
    const ModalBridge br = ss_bridge(8, 0.02);
    TrackSpec spec = slab_spec(10.0);
    spec.type = type;
    const TrackBridgeModel tb = build_track(spec, &br);
    Train train;
    train.vehicles = {wheelset(7000.0), wheelset(7000.0)};
    train.offsets = {0.0, 6.0};
    CoupledOptions o;
    o.speed = 1.0;
    o.x_front_start = 10.0;
    o.x_last_end = 12.0;
    o.max_steps = 1;
    RailIrregularity irr;
    const CoupledResult r = simulate_coupled(tb, train, irr, o);
    CHECK_REL(r.static_contact_force, 2 * 7000.0 * 9.81, 1e-9);
    double down = 0.0, track_weight = 0.0;
    for (const auto& c : tb.connections)
      if ((c.below == "deck" || c.below == "ground") &&
          (c.kind == "pad.vertical" || c.kind == "isolator.vertical"))
        down -= c.force(r.static_track_state, Vec::Zero(tb.ndof));
    track_weight = -tb.gravity.sum();  // moments of a consistent load vector cancel over free beams
    // the rail ends are clamped to the rigid rails beyond the modelled track: they carry a little
    down += r.static_rail_end_reaction;
    std::printf("  %s: contact %.3f kN, into deck+ground+rail ends %.3f kN (ends %.3f) = train %.3f + track %.3f kN\n",
                to_string(type), r.static_contact_force / 1e3, down / 1e3,
                r.static_rail_end_reaction / 1e3, r.train_weight / 1e3, track_weight / 1e3);
    CHECK_REL(down, r.train_weight + track_weight, 1e-6);
  }
}

TEST(heavy_wheelset_crawling_over_a_span_matches_frybas_moving_force) {
  // A 100 kN load on a light wheelset at α = V/(2 f1 L) = 0.01 (the track spreads the load over
  // ~2 m, which at higher α changes the free vibration the passage leaves — physically) over slab track on a simply supported span: the
  // girder's mid-span deflection follows Frýba's series for a moving force of the same weight. The
  // track spreads the load over a few fasteners and adds 0.6 % of mass to the span; tolerance 3 %
  // of the static deflection PL³/(48EI).
  const double P = 1e5;
  const ModalBridge br = ss_bridge(12, 0.0);
  const TrackBridgeModel tb = build_track(slab_spec(15.0), &br);
  Train train;
  // a light wheelset (100 kg) carrying the 100 kN load: a moving force, as in Frýba's model
  train.vehicles = {wheelset(100.0)};
  train.vehicles[0].gravity[1] = -P;
  train.offsets = {0.0};
  CoupledOptions o;
  o.speed = 0.01 * 2 * kF1 * kL;
  o.dt = 5e-3;
  if (const char* g = std::getenv("TBLAD_TEST_GAMMA")) {
    o.gamma = std::atof(g);
    o.beta = 0.25 * (o.gamma + 0.5) * (o.gamma + 0.5);
  }
  o.x_front_start = -10.0;
  o.x_last_end = kL + 10.0;
  RailIrregularity irr;
  const CoupledResult r = simulate_coupled(tb, train, irr, o);
  int k = -1;
  for (size_t i = 0; i < r.probe_names.size(); ++i)
    if (r.probe_names[i] == "girder.vertical.span1") k = static_cast<int>(i);
  CHECK(k >= 0);
  if (k < 0) return;
  std::vector<double> times(r.time.data(), r.time.data() + r.time.size());
  FrybaBeam fb;
  fb.L = kL;
  fb.EI = ei();
  // the span carries the rails too (2 × 60.64 kg/m on stiff pads): the reference beam's mass per
  // length is the girder's plus the rails'
  fb.m = kMass + 2 * 60.64;
  fb.modes = 12;
  const auto ref = fryba_moving_forces(fb, {P}, {0.0}, o.speed, -10.0, kL / 2, times);
  const double dst = P * kL * kL * kL / (48 * ei());
  double err = 0, peak = 0, peak_ref = 0;
  for (long i = 0; i < r.time.size(); ++i) {
    const double d = -(r.probe_disp(i, k) - r.probe_disp(0, k));
    err = std::max(err, std::fabs(d - ref.deflection[i]));
    if (std::getenv("TBLAD_TEST_DUMP") && i % 100 == 0)
      std::printf("    t %.3f  fe %.5f  ref %.5f mm\n", r.time[i], d * 1e3, ref.deflection[i] * 1e3);
    peak = std::max(peak, d);
    peak_ref = std::max(peak_ref, ref.deflection[i]);
  }
  std::printf("  peak %.4f mm vs Frýba %.4f mm, max error %.3f %% of δst; iterations mean %.2f max %d\n",
              peak * 1e3, peak_ref * 1e3, 100 * err / dst, r.iterations_mean, r.iterations_max);
  CHECK(err < 0.03 * dst);
  // the wheel load stays at the static value on smooth rails at this crawl speed (inertia of the
  // wheelset on a 0.3 mm deflection over 4 s: negligible)
  double dp = 0;
  for (long i = 0; i < r.wheel_P.rows(); ++i) dp = std::max(dp, std::fabs(r.wheel_P(i, 0) + r.wheel_P(i, 1) - P));
  std::printf("  max |P_L + P_R − P| = %.1f N\n", dp);
  CHECK(dp < 0.01 * P);
}

TEST(bad_coupled_options_name_the_field) {
  const ModalBridge br = ss_bridge(4, 0.02);
  const TrackBridgeModel tb = build_track(slab_spec(10.0), &br);
  Train train;
  train.vehicles = {wheelset(7000.0)};
  train.offsets = {0.0};
  RailIrregularity irr;
  CoupledOptions o;
  o.speed = 20.0;
  o.x_front_start = -5;
  o.x_last_end = 30;
  o.dt = 0.05;  // 1 m per step: more than half a rail element
  try {
    simulate_coupled(tb, train, irr, o);
    CHECK(false);
  } catch (const InputError& e) {
    CHECK(e.field() == "dt");
  }
  o.dt = 1e-3;
  irr.x0 = 0.0;
  irr.dx = 0.1;
  irr.z_left = irr.z_right = irr.y_left = irr.y_right = Vec::Zero(100);  // covers 0..9.9 m only
  try {
    simulate_coupled(tb, train, irr, o);
    CHECK(false);
  } catch (const InputError& e) {
    CHECK(e.field() == "irregularity");
  }
  irr.z_left[3] = std::nan("");
  CHECK_THROWS(simulate_coupled(tb, train, irr, o), InputError);
}
