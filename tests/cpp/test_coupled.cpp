// The coupled train–track–bridge step on small systems with known answers: static equilibrium
// (the deck and ground carry the weights), a heavy wheelset crawling over a simply supported span
// against Frýba's moving-force series, the contact forces' Jacobian against differences of the
// forces, and Newmark against the IDA cross-check.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "check.hpp"
#include "fixtures.hpp"
#include "tblad/analytic.hpp"
#include "tblad/coupled.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/errors.hpp"
#include "tblad/ida.hpp"
#include "tblad/vehicle.hpp"
#include "tblad/track.hpp"

using namespace tblad;

namespace {
constexpr double kL = 27.0, kMass = 1.0e4, kF1 = 4.0;

double ei() { return std::pow(2 * M_PI * kF1, 2) * kMass * std::pow(kL / M_PI, 4); }

ModalBridge ss_bridge(int modes, double xi, double L = kL, double m = kMass, double f1 = kF1, int ns = 109) {
  return tblad_test::ss_vertical_bridge(modes, xi, L, m, f1, ns);
}

VehicleModel wheelset(double m) { return tblad_test::rigid_wheelset(m); }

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
  // girder's mid-span deflection follows Frýba's series for a moving force of the same weight (the
  // girder's mass plus the rails'). Tolerance: the two ways the models differ, bounded, as a
  // fraction of the static deflection δst = PL³/(48EI):
  // * the rails spread the load over the pads as a beam on an elastic foundation (Winkler,
  //   β = (k/(4EI_r))^¼): the pad forces' second moment is zero, so on the span the spreading
  //   changes nothing to second order, but at a support, where the mid-span influence line has the
  //   slope 3δst/L and stops, the spread part on the span, first moment P/(4β), deflects mid-span
  //   by 3/(4βL) δst = 2.0 % (the point force: nothing);
  // * the undamped reference carries the free vibration of its first mode, α/(1 − α²)·(96/π⁴) δst
  //   = 1.0 % during the passage (Frýba 1999, Eq. 1.24), which the track's dampers remove.
  // Their sum, 3.0 % (measured 2.5 %, at the span's end).
  const double P = 1e5;
  const ModalBridge br = ss_bridge(12, 0.0);
  const TrackSpec tb_spec = slab_spec(15.0);
  const TrackBridgeModel tb = build_track(tb_spec, &br);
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
  const double beta_w = std::pow(tb_spec.fastener.vertical.k / tb_spec.fastener.spacing /
                                     (4 * tb_spec.rail.E * tb_spec.rail.I_vertical), 0.25);
  const double alpha_s = o.speed / (2 * kF1 * kL);
  const double tol = 3 / (4 * beta_w * kL) + alpha_s / (1 - alpha_s * alpha_s) * 96 / std::pow(M_PI, 4);
  std::printf("  tolerance %.3f %% of δst (beta = %.4f 1/m)\n", 100 * tol, beta_w);
  CHECK(err < tol * dst);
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

namespace {

// The paper's 27-DOF car entirely on the modelled track: a 20 m simply supported span (6 modes,
// 2 % damping) with 10 m slab-track approaches (half-bay rail elements, 0.3125 m), a 0.5 mm × 2 m vertical irregularity on both rails
// (and, with `lateral`, a 1 mm × 7 m lateral one, to work the creep forces), hertz-creep contact at
// 20 m/s, the front wheelset starting at 9 m (the rear one at −9.1 m, on the approach).
struct ShortSpan {
  ModalBridge br;
  TrackBridgeModel tb;
  Train train;
  RailIrregularity irr;
  CoupledOptions o;
  explicit ShortSpan(bool lateral = false) {
    const double L = 20.0;
    br = ss_bridge(6, 0.02, L, 1.0e4, 6.0, 81);
    TrackSpec spec;
    spec.type = TrackType::Slab;
    spec.approach = 10.0;
    spec.spans = {L};
    spec.rail.element_length = 0.3125;  // half-bay rail elements: the mesh this cross-check was sized for
    tb = build_track(spec, &br);
    train = uniform_train(metro_b_car(), 1, 22.5);
    irr.x0 = -15.0;
    irr.dx = 0.02;
    const int n = 2501;
    irr.z_left = irr.z_right = irr.y_left = irr.y_right = Vec::Zero(n);
    for (int i = 0; i < n; ++i) {
      const double x = irr.x0 + i * irr.dx;
      irr.z_left[i] = irr.z_right[i] = 0.5e-3 * std::sin(2 * M_PI * x / 2.0);
      if (lateral) irr.y_left[i] = irr.y_right[i] = 1e-3 * std::sin(2 * M_PI * x / 7.0);
    }
    o.contact = ContactModel::HertzCreep;
    o.speed = 20.0;
    o.dt = 2e-4;
    o.x_front_start = 9.0;
    o.x_last_end = 100.0;
    o.max_steps = 1500;  // 0.3 s: the front wheelset stays on the modelled track
  }
};

}  // namespace

TEST(contact_jacobian_matches_finite_differences_of_the_contact_forces) {
  // CoupledModel::contact_jacobian (IDA's Newton matrix) against central differences of the
  // generalised contact forces (contact_forces through add_track_load / add_vehicle_load) in every
  // DOF the Jacobian touches and every vehicle DOF, at a state off equilibrium: random
  // displacements (10 µm) and velocities (10 mm/s) about the static start, a lateral
  // irregularity, so every wheel is loaded, creeps unsaturated or partly saturated and yaws. The
  // channel derivatives are the law's exact ones, ΔFy, Mz and the yaw columns forward differences
  // (relative truncation ~1e-6); the central differences here are good to ~1e-7 of a column's
  // largest entry: tolerance 1e-5 of it, and 1e-3 of each entry above 1e-3 of it. With the spin
  // creepage off and on (on: the spin's lateral force and yaw moment through the same channels).
  for (bool spin : {false, true}) {
    ShortSpan c(true);
    c.o.hertz.spin = spin;
    const CoupledModel cm(c.tb, c.train, c.irr, c.o);
    const CoupledState s = static_start(cm);
    const int N = cm.ntb + cm.nv;
    Vec u(N), v(N);
    u << s.u_tb, s.u_v;
    v << s.v_tb, s.v_v;
    unsigned seed = 12345;
    auto rnd = [&]() {  // uniform in [−1, 1), deterministic
      seed = seed * 1664525u + 1013904223u;
      return 2.0 * (seed >> 8) / 16777216.0 - 1.0;
    };
    for (int i = 0; i < N; ++i) {
      u[i] += 1e-5 * rnd();
      v[i] += 1e-2 * rnd();
    }
    const double t = 0.1;
    auto force = [&](const Vec& uu, const Vec& vv) {
      Placement p;
      std::vector<WheelForces> f;
      const Vec ut = uu.head(cm.ntb), vt = vv.head(cm.ntb), uv = uu.tail(cm.nv), vv2 = vv.tail(cm.nv);
      cm.contact_forces(t, ut, vt, uv, vv2, p, f);
      Vec r = Vec::Zero(N), rt = Vec::Zero(cm.ntb);
      cm.add_track_load(p, f, rt);
      r.head(cm.ntb) = rt;
      cm.add_vehicle_load(f, r, cm.ntb);
      return r;
    };
    {  // every wheel loaded and creeping
      Placement p;
      std::vector<WheelForces> f;
      cm.contact_forces(t, u.head(cm.ntb), v.head(cm.ntb), u.tail(cm.nv), v.tail(cm.nv), p, f);
      for (const auto& w : f) {
        CHECK((w.P[0] > 0 && w.P[1] > 0));
        CHECK(std::fabs(w.Fy[0] + w.Fy[1]) > 10.0);
      }
    }
    Placement p;
    TripletList du, dv;
    cm.contact_jacobian(t, u.head(cm.ntb), v.head(cm.ntb), u.tail(cm.nv), v.tail(cm.nv), p, du, dv);
    const SparseMatrix Ju = du.build(N), Jv = dv.build(N);
    std::vector<char> col(N, 0);
    for (const auto& e : du.entries()) col[e.col()] = 1;
    for (const auto& e : dv.entries()) col[e.col()] = 1;
    for (int i = 0; i < cm.nv; ++i) col[cm.ntb + i] = 1;
    int ncols = 0;
    double worst = 0.0, worst_entry = 0.0;
    for (int c0 = 0; c0 < N; ++c0) {
      if (!col[c0]) continue;
      ++ncols;
      for (int w = 0; w < 2; ++w) {
        const double h = w == 0 ? 1e-9 : 1e-7;  // m (rad), m/s (rad/s)
        Vec up = u, um = u, vp = v, vm = v;
        (w == 0 ? up : vp)[c0] += h;
        (w == 0 ? um : vm)[c0] -= h;
        const Vec fd = (force(up, vp) - force(um, vm)) / (2 * h);
        const Vec an = w == 0 ? Vec(Ju.col(c0)) : Vec(Jv.col(c0));
        const double scale = fd.cwiseAbs().maxCoeff();
        if (scale == 0.0) {
          CHECK(an.cwiseAbs().maxCoeff() == 0.0);
          continue;
        }
        const double e = (fd - an).cwiseAbs().maxCoeff() / scale;
        worst = std::max(worst, e);
        CHECK(e < 1e-5);
        for (int r = 0; r < N; ++r)
          if (std::fabs(fd[r]) > 1e-3 * scale) {
            const double er = std::fabs(fd[r] - an[r]) / std::fabs(fd[r]);
            worst_entry = std::max(worst_entry, er);
            CHECK(er < 1e-3);
          }
      }
    }
    std::printf("  spin %d: %d columns: largest difference %.2e of a column's largest entry, %.2e of an entry\n",
                spin, ncols, worst, worst_entry);
    CHECK(ncols > cm.nv);
  }
}

TEST_IDA(newmark_and_ida_agree_on_one_car_over_a_short_span) {
  // 0.3 s of the short span (ShortSpan): Newmark (0.2 ms) against IDA (rtol 1e-7, atol 1e-11, BDF2
  // with the contact Jacobian), recorded every 1 ms. Measured with this model: Newmark's
  // difference from IDA halves with dt or faster (first order at least: its backward-difference
  // contact rates), 0.018 / 0.009 / 0.004 % of the deflection change at dt 0.2 / 0.1 / 0.05 ms,
  // 1.24 / 0.49 / 0.19 % of the girder's peak acceleration and 0.075 / 0.038 / 0.019 % of the car
  // body's, while IDA at rtol 1e-8 moves them by 0.01 % of the peak: the differences are Newmark's
  // error. Tolerances about twice those at 0.2 ms: 0.05 % (deflection), 2.5 % (girder
  // acceleration), 0.2 % (car body). IDA takes ~2.5 s here (10 775 steps, 114 Newton failures);
  // without the contact Jacobian ~6 s (15 999 steps, 4870 Newton failures); with BDF5 and the
  // velocities in the error test (the earlier settings) it holds its step near 2e-7 s.
  REQUIRE(ida_available());  // TEST_IDA: skipped at registration in a build without IDA
  ShortSpan c;
  c.o.record_every = 5;
  const CoupledResult rn = simulate_coupled(c.tb, c.train, c.irr, c.o);
  IdaOptions io;
  io.rtol = 1e-7;
  io.atol = 1e-11;
  const CoupledResult ri = simulate_coupled(c.tb, c.train, c.irr, c.o, &io);
  CHECK(rn.time.size() == ri.time.size());
  int k = -1;
  for (size_t i = 0; i < rn.probe_names.size(); ++i)
    if (rn.probe_names[i] == "girder.vertical.span1") k = static_cast<int>(i);
  CHECK(k >= 0);
  if (k < 0 || rn.time.size() != ri.time.size()) return;
  double dmax = 0, derr = 0, amax = 0, aerr = 0, cmax = 0, cerr = 0;
  for (long i = 0; i < rn.time.size(); ++i) {
    const double dn = rn.probe_disp(i, k) - rn.probe_disp(0, k), di = ri.probe_disp(i, k) - ri.probe_disp(0, k);
    dmax = std::max(dmax, std::fabs(dn));
    derr = std::max(derr, std::fabs(dn - di));
    amax = std::max(amax, std::fabs(rn.probe_acc(i, k)));
    aerr = std::max(aerr, std::fabs(rn.probe_acc(i, k) - ri.probe_acc(i, k)));
    cmax = std::max(cmax, std::fabs(rn.carbody_acc_z(i, 0)));
    cerr = std::max(cerr, std::fabs(rn.carbody_acc_z(i, 0) - ri.carbody_acc_z(i, 0)));
  }
  const IdaStats& st = ri.ida;
  std::printf("  girder deflection change: max %.4e m, difference %.3f %%; girder acceleration: max %.4f m/s², "
              "difference %.2f %%; car body: max %.4f m/s², difference %.3f %%\n",
              dmax, 100 * derr / dmax, amax, 100 * aerr / amax, cmax, 100 * cerr / cmax);
  std::printf("  IDA %.1f s: %ld steps (mean %.2e s, order %d), %ld residuals, %ld Newton iterations, %ld "
              "Newton failures, %ld error-test failures, %ld Jacobians, %ld KLU analyses\n",
              ri.wall_seconds, st.steps, st.mean_step, st.last_order, st.residual_evaluations,
              st.nonlinear_iterations, st.nonlinear_failures, st.error_test_failures, st.jacobian_evaluations,
              st.symbolic_analyses);
  CHECK(derr < 5e-4 * dmax);
  CHECK(aerr < 0.025 * amax);
  CHECK(cerr < 2e-3 * cmax);
  // the contact Jacobian was used and its moving pattern re-analysed as the wheels crossed nodes
  CHECK(st.force_jacobian);
  CHECK(st.symbolic_analyses > 1);
  CHECK(st.last_order <= 2);
}

TEST(the_channels_read_each_rails_profile_and_the_mean_alignment_under_their_wheelset) {
  // The channels' kinematics with the track and the car at rest in their undeformed state: the
  // gaps are minus the irregularity under each wheelset, d = −(z_left, z_right, ½(y_left + y_right))
  // — the vertical channels read their own rail, the lateral one the mid-line of the two rails'
  // alignments — and the rates minus the speed times its slope, ḋ = −V·(∂z_l/∂x, ∂z_r/∂x,
  // ½(∂y_l/∂x + ∂y_r/∂x)) (the material derivative of a fixed profile along the moving contact).
  // The four profiles are different straight lines, which the profile's cubic Hermite interpolation
  // with central-difference slopes reproduces exactly: tolerance 1e-15 m (1e-12 of the largest
  // value, 1 mm) for d and 1e-12 m/s for ḋ (V·slope ~ 1e-3 m/s).
  ShortSpan c;
  const int n = static_cast<int>(c.irr.z_left.size());
  const double a[4] = {1.0e-3, -0.5e-3, 0.3e-3, -0.7e-3}, b[4] = {2e-5, -3e-5, 5e-5, 1e-5};  // m, m/m
  Vec* prof[4] = {&c.irr.z_left, &c.irr.z_right, &c.irr.y_left, &c.irr.y_right};
  for (int k = 0; k < 4; ++k) {
    *prof[k] = Vec::Zero(n);
    for (int i = 0; i < n; ++i) (*prof[k])[i] = a[k] + b[k] * (c.irr.x0 + i * c.irr.dx);
  }
  const CoupledModel cm(c.tb, c.train, c.irr, c.o);
  const double V = c.o.speed;
  for (double ref : {9.0, 12.345, 20.0}) {
    Placement p;
    cm.place(ref, p);
    std::vector<ChannelKinematics> kin;
    cm.kinematics(p, Vec::Zero(cm.ntb), Vec::Zero(cm.ntb), Vec::Zero(cm.nv), Vec::Zero(cm.nv), Vec(), Vec(), kin);
    REQUIRE(static_cast<int>(kin.size()) == cm.nws);
    for (int s = 0; s < cm.nws; ++s) {
      const double x = p.x[s];
      CAPTURE(x);
      const double irr[3] = {a[0] + b[0] * x, a[1] + b[1] * x, 0.5 * (a[2] + b[2] * x + a[3] + b[3] * x)};
      const double slope[3] = {b[0], b[1], 0.5 * (b[2] + b[3])};
      for (int ch = 0; ch < kContactChannels; ++ch) {
        CHECK_NEAR(cm.irregularity_value(p, s, ch), irr[ch], 1e-15);
        CHECK_NEAR(cm.irregularity_slope(p, s, ch), slope[ch], 1e-15);
        CHECK_NEAR(kin[s].d[ch], -irr[ch], 1e-15);
        CHECK_NEAR(kin[s].rate[ch], -V * slope[ch], 1e-12);
      }
    }
  }
}

TEST(the_record_holds_the_start_and_every_record_every_th_step) {
  // The recorder's rows: the static start at t = 0 and then every record_every-th step, t_i =
  // i·record_every·dt (steps/record_every + 1 rows), with the front wheelset at x_front_start + V·t_i
  // (the train moves at the constant speed V) and its wheels loaded in every row. Times to 1e-12 s
  // (t_n = n·dt from the step index, no accumulated round-off), positions to 1e-12 m.
  const ModalBridge br = ss_bridge(4, 0.02);
  const TrackBridgeModel tb = build_track(slab_spec(10.0), &br);
  Train train;
  train.vehicles = {wheelset(7000.0)};
  train.offsets = {0.0};
  CoupledOptions o;
  o.speed = 20.0;
  o.dt = 1e-3;
  o.x_front_start = 5.0;
  o.x_last_end = 30.0;
  o.max_steps = 20;
  o.record_every = 5;
  RailIrregularity irr;
  const CoupledResult r = simulate_coupled(tb, train, irr, o);
  CHECK(r.steps == 20);
  REQUIRE(r.time.size() == 5);
  REQUIRE(r.wheel_x.rows() == 5);
  for (long i = 0; i < r.time.size(); ++i) {
    CAPTURE(i);
    CHECK_NEAR(r.time[i], i * 5 * o.dt, 1e-12);
    CHECK_NEAR(r.wheel_x(i, 0), o.x_front_start + o.speed * i * 5 * o.dt, 1e-12);
    CHECK(r.wheel_P(i, 0) > 0.0);
  }
  CHECK(r.contact_losses.empty());
}

TEST(a_wheelset_on_resting_rails_follows_their_profiles_material_derivatives) {
  // project_wheelset_rates (the constraint's wheelsets follow the rails) with the track at rest:
  // the channels' rates and accelerations are the material derivatives of the profile under the
  // wheels, V·z' and V²·z'' (no rail motion), and the wheelset's DOFs take them as the mean of
  // the two rails (bounce), their difference over the contact base 2·b0 (roll) and the mean
  // alignment (lateral). The profiles are different parabolas z = c·x², which the profile's cubic
  // Hermite interpolation with central-difference slopes reproduces exactly (away from the ends),
  // up to round-off: the slope is a sum of terms ~6·z/h, about 1e3 times the result (tolerance
  // 1e-10 of it), the curvature of terms ~6·z/h², about 1e6 times the result (tolerance 1e-8).
  ShortSpan c;
  const int n = static_cast<int>(c.irr.z_left.size());
  const double q[4] = {2e-6, -1e-6, 3e-6, 1e-6};  // 1/m: z_left, z_right, y_left, y_right = q·x²
  Vec* prof[4] = {&c.irr.z_left, &c.irr.z_right, &c.irr.y_left, &c.irr.y_right};
  for (int k = 0; k < 4; ++k) {
    *prof[k] = Vec::Zero(n);
    for (int i = 0; i < n; ++i) {
      const double x = c.irr.x0 + i * c.irr.dx;
      (*prof[k])[i] = q[k] * x * x;
    }
  }
  const CoupledModel cm(c.tb, c.train, c.irr, c.o);
  const double V = c.o.speed;
  CoupledState st;
  st.u_tb = st.v_tb = st.a_tb = Vec::Zero(cm.ntb);
  st.u_v = st.v_v = st.a_v = Vec::Zero(cm.nv);
  cm.place(12.0, st.place);
  cm.project_wheelset_rates(st, false);
  int checked = 0;
  for (int s = 0; s < cm.nws; ++s) {
    if (st.place.outside[s]) continue;
    const auto& ws = *cm.slots[s].ref;
    const int o = cm.slots[s].base;
    const double x = st.place.x[s];
    CAPTURE(x);
    double rate[4], acc[4];
    for (int k = 0; k < 4; ++k) {
      rate[k] = V * 2 * q[k] * x;
      acc[k] = V * V * 2 * q[k];
    }
    CHECK_REL(st.v_v[o + ws.dof_z], 0.5 * (rate[0] + rate[1]), 1e-10);
    CHECK_REL(st.v_v[o + ws.dof_roll], (rate[0] - rate[1]) / (2 * ws.b0), 1e-10);
    CHECK_REL(st.v_v[o + ws.dof_y], 0.5 * (rate[2] + rate[3]), 1e-10);
    CHECK_REL(st.a_v[o + ws.dof_z], 0.5 * (acc[0] + acc[1]), 1e-8);
    CHECK_REL(st.a_v[o + ws.dof_roll], (acc[0] - acc[1]) / (2 * ws.b0), 1e-8);
    CHECK_REL(st.a_v[o + ws.dof_y], 0.5 * (acc[2] + acc[3]), 1e-8);
    ++checked;
  }
  CHECK(checked == cm.nws);
}

TEST(the_continued_rails_flexibility_under_wheels_beyond_the_track_is_symmetric_and_positive) {
  // Two wheelsets on the rails continued beyond the modelled track's start (0.5 and 3 m before
  // its first rail node: the car's rear bogie): the continued rail's static flexibility between
  // their channels, Placement::Hvirt (m/N), is a flexibility matrix: symmetric (Maxwell–Betti)
  // and positive definite on those channels (a wheel's load pushes its own rail down: every
  // diagonal entry > 0, and the strain energy ½·λᵀHλ > 0). Zero elsewhere: the wheels on the
  // modelled track see the modelled rail. Symmetry to 1e-12 of the largest entry (the same
  // products summed in two orders).
  ShortSpan c;
  const CoupledModel cm(c.tb, c.train, c.irr, c.o);
  Placement p;
  cm.place(c.tb.rail_nodes.front() - 3.0 - cm.slots.back().x_rel, p);
  std::vector<int> out;
  for (int s = 0; s < cm.nws; ++s)
    if (p.outside[s]) out.push_back(s);
  REQUIRE(out.size() == 2);
  const double hmax = p.Hvirt.cwiseAbs().maxCoeff();
  CHECK(hmax > 0.0);
  CHECK((p.Hvirt - p.Hvirt.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * hmax);
  std::vector<int> ch;
  for (int s : out)
    for (int k = 0; k < kContactChannels; ++k) ch.push_back(kContactChannels * s + k);
  Mat H(ch.size(), ch.size());
  for (size_t i = 0; i < ch.size(); ++i)
    for (size_t j = 0; j < ch.size(); ++j) H(i, j) = p.Hvirt(ch[i], ch[j]);
  for (size_t i = 0; i < ch.size(); ++i) CHECK(H(i, i) > 0.0);
  const Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (H + H.transpose()));
  std::printf("  Hvirt of the two wheelsets beyond the start: eigenvalues %.3e .. %.3e m/N\n",
              es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff());
  CHECK(es.eigenvalues().minCoeff() > 0.0);
  double elsewhere = 0.0;
  for (int a = 0; a < cm.nch; ++a)
    for (int b = 0; b < cm.nch; ++b)
      if (!p.outside[a / kContactChannels] || !p.outside[b / kContactChannels])
        elsewhere = std::max(elsewhere, std::fabs(p.Hvirt(a, b)));
  CHECK(elsewhere == 0.0);
}
