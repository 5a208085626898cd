/// \file coupled_model.cpp
/// The coupled model: validation and assembly (vehicles, rail continuation, the factorised
/// track–bridge effective stiffness), and the kernels that read and load the track at the wheels.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <sstream>

#include "tblad/beam.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/vehicle.hpp"  // kGravity
#include "tblad/errors.hpp"

namespace tblad {

void RailIrregularity::validate() const {
  if (empty()) {
    if (z_right.size() || y_left.size() || y_right.size())
      throw InputError("irregularity.z_left", "is empty while other components are not");
    return;
  }
  check::positive("irregularity.dx", dx, "m");
  check::finite("irregularity.x0", x0, "m");
  const auto n = z_left.size();
  if (n < 2) throw InputError("irregularity.z_left", "needs at least 2 samples");
  if (z_right.size() != n || y_left.size() != n || y_right.size() != n)
    throw InputError("irregularity", "z_left, z_right, y_left, y_right must have equal lengths");
  const char* names[4] = {"irregularity.z_left", "irregularity.z_right", "irregularity.y_left",
                          "irregularity.y_right"};
  const Vec* arrays[4] = {&z_left, &z_right, &y_left, &y_right};
  for (int k = 0; k < 4; ++k)
    if (!arrays[k]->allFinite()) throw InputError(names[k], "contains NaN or infinity");
}

namespace {

std::shared_ptr<const ContactLaw> choose_law(const CoupledOptions& o, std::shared_ptr<const ContactLaw> law) {
  if (law) return law;
  if (o.law) return o.law;
  if (o.contact == ContactModel::HertzCreep) return make_hertz_creep_law(o.hertz);
  return make_corresponding_law();
}

void validate_options(const TrackBridgeModel& tb, const Train& train, const RailIrregularity& irr,
                      const CoupledOptions& opt) {
  check::positive("speed", opt.speed, "m/s");
  NewmarkOptions nmo;
  nmo.dt = opt.dt;
  nmo.gamma = opt.gamma;
  nmo.beta = opt.beta;
  validate(nmo);
  irr.validate();
  check::positive("force_tolerance", opt.force_tolerance, "N");
  check::positive("gap_tolerance", opt.gap_tolerance, "m");
  check::positive("flexibility_window", opt.flexibility_window, "m");
  check::non_negative("gravity", opt.gravity, "m/s^2");
  if (opt.max_iterations < 1) throw InputError("max_iterations", "must be >= 1");
  if (opt.record_every < 1) throw InputError("record_every", "must be >= 1");
  if (opt.substep_levels < 0 || opt.substep_levels > 8)
    throw InputError("substep_levels", "must be 0 .. 8 (a failed step retried down to dt/2^levels), got " +
                                           std::to_string(opt.substep_levels));
  if (opt.max_steps < 0)
    throw InputError("max_steps", "must be >= 0 (0: no limit), got " + std::to_string(opt.max_steps));
  check::finite("x_front_start", opt.x_front_start, "m");
  check::finite("x_last_end", opt.x_last_end, "m");
  if (train.vehicles.empty()) throw InputError("train", "has no vehicles");
  if (train.offsets.size() != train.vehicles.size())
    throw InputError("train.offsets", "needs one offset per vehicle");
  if (tb.ndof <= 0 || tb.M.rows() != tb.ndof)
    throw InputError("track", "the track–bridge model is empty or inconsistent");
  double hmin = 1e300;
  for (size_t i = 1; i < tb.rail_nodes.size(); ++i) hmin = std::min(hmin, tb.rail_nodes[i] - tb.rail_nodes[i - 1]);
  if (opt.speed * opt.dt > 0.5 * hmin) {
    std::ostringstream s;
    s << "too coarse: the wheels travel V·dt = " << opt.speed * opt.dt
      << " m per step, more than half the smallest rail element (" << hmin << " m); use dt <= "
      << 0.5 * hmin / opt.speed << " s";
    throw InputError("dt", s.str());
  }
}

}  // namespace

CoupledModel::CoupledModel(const TrackBridgeModel& tb, const Train& tr, const RailIrregularity& irr,
                           const CoupledOptions& opt, std::shared_ptr<const ContactLaw> custom)
    : track(tb), train(tr), irregularity(irr), options(opt), newmark(opt.dt, opt.gamma, opt.beta),
      law(choose_law(opt, std::move(custom))) {
  const auto t_start = std::chrono::steady_clock::now();
  validate_options(tb, tr, irr, opt);
  law->validate();
  const double a0 = newmark.a0, a1 = newmark.a1;

  // wall and process CPU time (s) since the last call, into a part of setup_times / setup_cpu_times
  auto lap = [last = std::chrono::steady_clock::now(), last_cpu = std::clock()](double& wall, double& cpu) mutable {
    const auto now = std::chrono::steady_clock::now();
    const std::clock_t c = std::clock();
    wall = std::chrono::duration<double>(now - last).count();
    cpu = static_cast<double>(c - last_cpu) / CLOCKS_PER_SEC;
    last = now;
    last_cpu = c;
  };
  // ---- vehicles: global DOF vector, slots, effective flexibility
  nveh = static_cast<int>(tr.vehicles.size());
  vbase.assign(nveh + 1, 0);
  for (int i = 0; i < nveh; ++i) {
    const auto& vm = tr.vehicles[i];
    const int n = vm.size();
    if (n == 0 || vm.C.rows() != n || vm.K.rows() != n || vm.gravity.size() != n)
      throw InputError("train.vehicles[" + std::to_string(i) + "]", "M, C, K and gravity sizes differ");
    vbase[i + 1] = vbase[i] + n;
  }
  nv = vbase[nveh];
  for (int i = 0; i < nveh; ++i) {
    check::non_negative("train.offsets[" + std::to_string(i) + "]", tr.offsets[i], "m");
    const auto& vm = tr.vehicles[i];
    if (vm.wheelsets.empty()) throw InputError("train.vehicles[" + std::to_string(i) + "]", "has no wheelsets");
    for (size_t w = 0; w < vm.wheelsets.size(); ++w) {
      const auto& ws = vm.wheelsets[w];
      if (ws.dof_z < 0 || ws.dof_roll < 0 || ws.dof_y < 0)
        throw InputError("train.vehicles[" + std::to_string(i) + "].wheelsets[" + std::to_string(w) + "]",
                         "needs lateral, vertical and roll DOFs");
      slots.push_back({i, static_cast<int>(w), vbase[i], &ws, ws.x - tr.offsets[i]});
    }
  }
  nws = static_cast<int>(slots.size());
  nch = kContactChannels * nws;
  // the channel problem is dense: A_v, the continued rail's flexibility, the step's A and J (and the
  // states' copies), about 6 (3·nws)² doubles, allocated below and per step
  check::dense_size(6.0 * 8.0 * nch * static_cast<double>(nch), "train",
                    "the contact problem of the train's " + std::to_string(nws) + " wheelsets",
                    "run fewer vehicles");
  front_rel = -1e300;
  rear_rel = 1e300;
  for (const auto& s : slots) {
    front_rel = std::max(front_rel, s.x_rel);
    rear_rel = std::min(rear_rel, s.x_rel);
  }
  ref0 = opt.x_front_start - front_rel;
  if (!(opt.x_last_end > opt.x_front_start + (rear_rel - front_rel)))
    throw InputError("x_last_end", "must lie ahead of the last wheelset's start position");
  const double travel = opt.x_last_end - (ref0 + rear_rel);
  steps = static_cast<long>(check::step_count(travel / opt.speed, opt.dt, "dt"));
  if (opt.max_steps > 0) steps = std::min(steps, opt.max_steps);
  // the record (Recorder): time, two values per probe, two car-body channels per vehicle, P, Q per
  // wheel and x per wheelset, every record_every steps — known before anything large is allocated
  check::record_size(steps / std::max(1, opt.record_every),
                     1 + 2 * static_cast<long long>(tb.probes.size()) + 2LL * nveh + 5LL * nws, "dt");
  if (!irr.empty()) {
    const double xmin = ref0 + rear_rel, xmax = ref0 + front_rel + opt.speed * opt.dt * steps;
    if (xmin < irr.x0 - 1e-9 || xmax > irr.x_last() + 1e-9) {
      std::ostringstream s;
      s << "the profile covers " << irr.x0 << " .. " << irr.x_last() << " m but the wheels run over "
        << xmin << " .. " << xmax << " m";
      throw InputError("irregularity", s.str());
    }
  }
  vehicle_flexibility.resize(nveh);
  for (int i = 0; i < nveh; ++i) {
    const auto& vm = tr.vehicles[i];
    const Mat keff = vm.K + a0 * vm.M + a1 * vm.C;
    Eigen::LDLT<Mat> ldlt(keff);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
      throw InputError("train.vehicles[" + std::to_string(i) + "]",
                       "effective stiffness not positive definite (a DOF without mass?)");
    vehicle_flexibility[i] = ldlt.solve(Mat::Identity(vm.size(), vm.size()));
  }
  // A_v: channel-to-channel vehicle flexibility (only within one vehicle); the wheel-side
  // direction of channel 0 is z + b0·roll, of 1 z − b0·roll, of 2 y.
  auto wheel_dir = [&](int s, int c, std::pair<int, double>* d) {
    const auto& ws = *slots[s].ref;
    if (c == 2) {
      d[0] = {ws.dof_y, 1.0};
      return 1;
    }
    d[0] = {ws.dof_z, 1.0};
    d[1] = {ws.dof_roll, c == 0 ? ws.b0 : -ws.b0};
    return 2;
  };
  Av = Mat::Zero(nch, nch);
  for (int s = 0; s < nws; ++s)
    for (int t = 0; t < nws; ++t) {
      if (slots[s].vehicle != slots[t].vehicle) continue;
      const Mat& ki = vehicle_flexibility[slots[s].vehicle];
      for (int c = 0; c < kContactChannels; ++c)
        for (int d = 0; d < kContactChannels; ++d) {
          std::pair<int, double> da[2], db[2];
          const int na = wheel_dir(s, c, da), nb = wheel_dir(t, d, db);
          double v = 0;
          for (int i = 0; i < na; ++i)
            for (int j = 0; j < nb; ++j) v += da[i].second * db[j].second * ki(da[i].first, db[j].first);
          Av(kContactChannels * s + c, kContactChannels * t + d) = v;
        }
    }

  // ---- track–bridge: the rails continue beyond the modelled track as the same rails on the same
  // pads to rigid ground: their static end stiffness (a semi-infinite discretely supported rail,
  // condensed onto the end node's w and θ) is added at each rail end, and a wheel beyond the
  // modelled track rests on the point flexibility of that infinite track, so it passes from one to
  // the other without a step in its static level.
  ntb = tb.ndof;
  K_tb = tb.K;
  M_rows = tb.M;
  C_rows = tb.C;
  M_rows.makeCompressed();
  C_rows.makeCompressed();
  lap(setup_times.vehicles, setup_cpu_times.vehicles);
  continuation = rail_continuation(tb);
  {  // the channel matrices' band (coupled_model.hpp)
    double reach = 0.0;
    for (const auto& r : continuation.seg)
      for (const auto& d : r)
        for (const auto& e : d)
          if (e.valid) reach = std::max(reach, e.reach);
    const double coupled = std::max(opt.flexibility_window, reach);
    for (int s = 0; s < nws; ++s)
      for (int t = s + 1; t < nws; ++t)
        if (slots[s].vehicle == slots[t].vehicle || std::fabs(slots[s].x_rel - slots[t].x_rel) <= coupled)
          wheelset_band = std::max(wheelset_band, t - s);
    channel_band = std::min(nch - 1, kContactChannels * wheelset_band + kContactChannels - 1);
    Av_band.resize(nch, channel_band, channel_band);
    for (int a = 0; a < nch; ++a) {
      const int b1 = std::min(nch - 1, a + channel_band);
      for (int b = std::max(0, a - channel_band); b <= b1; ++b) Av_band.at(a, b) = Av(a, b);
    }
  }
  lap(setup_times.continuation, setup_cpu_times.continuation);
  {
    TripletList ends;
    const int nn = static_cast<int>(tb.rail_nodes.size());
    for (int r = 0; r < 2 && nn > 0; ++r)
      for (int d = 0; d < 2; ++d)
        for (int e = 0; e < 2; ++e) {
          const int node = e == 0 ? 0 : nn - 1;
          const int dd[2] = {tb.rail_dofs[r][d][2 * node], tb.rail_dofs[r][d][2 * node + 1]};
          const Eigen::Matrix2d& k = continuation.K_end[r][d][e];
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) ends.add(dd[a], dd[b], k(a, b));
          if (d == 0) end_springs.push_back({dd[0], k.row(0)});
        }
    K_tb += ends.build(tb.ndof);
  }
  SparseMatrix keff_tb = K_tb + a0 * tb.M + a1 * tb.C;
  keff_tb.makeCompressed();
  // factorised once, solved 2–3 times a step: simplicial, whose solve is the faster here (bench_solve:
  // for the case's 109 modes CHOLMOD_AUTO chooses supernodal, whose solve is ×2.9–3.4 slower with
  // the netlib BLAS or OpenBLAS)
  solver = make_solver(SolverKind::CholmodSimplicial);
  solver->compute(keff_tb);
  lap(setup_times.factorisation, setup_cpu_times.factorisation);
  flexibility = std::make_unique<RailFlexibility>(tb, keff_tb, *solver, opt.flexibility_window);
  lap(setup_times.flexibility, setup_cpu_times.flexibility);
  // gravity is the run's (opt.gravity): the track's and the vehicles' loads, built with their own
  // g (TrackBridgeModel::gravity_ms2, kGravity), are rescaled to it, never scaled twice; a track
  // built with g = 0 (no self-weight, a test's choice) stays unloaded
  gravity_tb = tb.gravity_ms2 > 0.0 ? Vec((opt.gravity / tb.gravity_ms2) * tb.gravity) : tb.gravity;
  gravity_v.resize(nv);
  for (int i = 0; i < nveh; ++i)
    gravity_v.segment(vbase[i], tr.vehicles[i].size()) = (opt.gravity / kGravity) * tr.vehicles[i].gravity;
  setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

// ----------------------------------------------------------------------------- placement
namespace {

// A point on the continued rail beyond the modelled track (statically condensed): within `reach`
// of an end it loads the end node through t(ξ) (part of its functional G) and the rail segment
// between itself and the end through the segment's flexibility; farther out, the infinite track's
// point flexibility.
void continued_point(const TrackBridgeModel& tb, const RailContinuation& cont, int r, int d, double x,
                     double scale, Functional& f, std::vector<ContinuedPoint>* vp) {
  const auto& rn = tb.rail_nodes;
  const int e = x < rn.front() ? 0 : 1;
  const RailSegment& sg = cont.seg[r][d][e];
  const double xi = e == 0 ? rn.front() - x : x - rn.back();
  ContinuedPoint v;
  v.scale = scale;
  if (!sg.valid || xi > sg.reach) {
    v.far_h = scale * scale * cont.h_inf[r][d];
    if (vp) vp->push_back(v);
    return;
  }
  auto it = std::upper_bound(sg.nodes.begin(), sg.nodes.end(), xi);
  const int el = std::clamp(static_cast<int>(it - sg.nodes.begin()) - 1, 0, static_cast<int>(sg.nodes.size()) - 2);
  const double h = sg.nodes[el + 1] - sg.nodes[el];
  const Vector4 N = hermite_shape(xi - sg.nodes[el], h);
  // aux DOF a = 2·node + k; the end node is 0, 1; interior index = a − 2
  double tw = 0, tt = 0;
  v.seg = r * 4 + d * 2 + e;
  for (int k = 0; k < 4; ++k) {
    const int a = 2 * el + k;
    if (a < 2) {
      (a == 0 ? tw : tt) += N[k];
    } else {
      v.idx[v.n] = a - 2;
      v.w[v.n] = N[k];
      ++v.n;
      tw += N[k] * sg.T(a - 2, 0);
      tt += N[k] * sg.T(a - 2, 1);
    }
  }
  const double sgn = e == 0 ? -1.0 : 1.0;  // local θ = dw/dξ; ξ runs along −x at x_begin
  const int node = e == 0 ? 0 : static_cast<int>(rn.size()) - 1;
  PointInterpolation pi;
  pi.push(tb.rail_dofs[r][d][2 * node], tw);
  pi.push(tb.rail_dofs[r][d][2 * node + 1], sgn * tt);
  f.add(pi, scale);
  if (vp) vp->push_back(v);
}

}  // namespace

void CoupledModel::place(double ref, Placement& p) const {
  const TrackBridgeModel& tb = track;
  p.ref = ref;
  p.x.resize(nws);
  p.irr.resize(nws);
  p.outside.resize(nws);
  p.G.resize(nch);
  p.D1.resize(nch);
  for (auto& r : p.rail_lateral) r.resize(nws);
  if (p.Hvirt.rows() != nch) {
    p.Hvirt.setZero(nch, nch);
    p.hvirt_nz.clear();
  }
  for (const auto& e : p.hvirt_nz) p.Hvirt(e.first, e.second) = 0.0;  // the last placement's entries
  p.hvirt_nz.clear();
  std::vector<std::vector<ContinuedPoint>>& vparts = p.continued;  // (cleared, their storage kept)
  if (vparts.size() != static_cast<size_t>(nch)) vparts.resize(nch);
  for (auto& v : vparts) v.clear();
  for (int s = 0; s < nws; ++s) {
    const double x = ref + slots[s].x_rel;
    p.x[s] = x;
    p.irr[s] = sample_irregularity(irregularity, x);
    Functional* f = &p.G[kContactChannels * s];
    Functional* d1 = &p.D1[kContactChannels * s];
    for (int c = 0; c < kContactChannels; ++c) f[c].n = d1[c].n = 0;
    p.rail_lateral[0][s].n = p.rail_lateral[1][s].n = 0;
    p.outside[s] = !tb.reads_wheel_at(x);
    if (!p.outside[s]) {
      // ch0 rail 0 vertical, ch1 rail 1 vertical, ch2 the mean lateral of both rails
      f[0].add(tb.rail_at(0, RailDirection::Vertical, x), 1.0);
      f[1].add(tb.rail_at(1, RailDirection::Vertical, x), 1.0);
      f[2].add(tb.rail_at(0, RailDirection::Lateral, x), 0.5);
      f[2].add(tb.rail_at(1, RailDirection::Lateral, x), 0.5);
      d1[0].add(rail_derivative_at(tb, 0, RailDirection::Vertical, x, 1), 1.0);
      d1[1].add(rail_derivative_at(tb, 1, RailDirection::Vertical, x, 1), 1.0);
      for (int r = 0; r < 2; ++r) {
        d1[2].add(rail_derivative_at(tb, r, RailDirection::Lateral, x, 1), 0.5);
        p.rail_lateral[r][s].add(tb.rail_at(r, RailDirection::Lateral, x), 1.0);
      }
      continue;
    }
    continued_point(tb, continuation, 0, 0, x, 1.0, f[0], &vparts[kContactChannels * s]);
    continued_point(tb, continuation, 1, 0, x, 1.0, f[1], &vparts[kContactChannels * s + 1]);
    continued_point(tb, continuation, 0, 1, x, 0.5, f[2], &vparts[kContactChannels * s + 2]);
    continued_point(tb, continuation, 1, 1, x, 0.5, f[2], &vparts[kContactChannels * s + 2]);
    for (int r = 0; r < 2; ++r) continued_point(tb, continuation, r, 1, x, 1.0, p.rail_lateral[r][s], nullptr);
  }
  for (int a_ch = 0; a_ch < nch; ++a_ch)
    for (const ContinuedPoint& a : vparts[a_ch]) {
      p.Hvirt(a_ch, a_ch) += a.far_h;
      p.hvirt_nz.emplace_back(a_ch, a_ch);
      if (a.seg < 0) continue;
      for (int q = 0; q < nch; ++q)
        for (const ContinuedPoint& b : vparts[q]) {
          if (b.seg != a.seg) continue;
          const RailSegment& sg = continuation.seg[a.seg / 4][(a.seg / 2) % 2][a.seg % 2];
          double v = 0;
          for (int i = 0; i < a.n; ++i)
            for (int j = 0; j < b.n; ++j) v += a.w[i] * b.w[j] * sg.Kinv(a.idx[i], b.idx[j]);
          p.Hvirt(a_ch, q) += a.scale * b.scale * v;
          p.hvirt_nz.emplace_back(a_ch, q);
        }
    }
  std::sort(p.hvirt_nz.begin(), p.hvirt_nz.end());
  p.hvirt_nz.erase(std::unique(p.hvirt_nz.begin(), p.hvirt_nz.end()), p.hvirt_nz.end());
}

const CoupledModel* CoupledModel::finer() const {
  if (options.substep_levels <= 0) return nullptr;
  if (!finer_) {
    CoupledOptions o = options;
    o.dt = 0.5 * options.dt;
    o.substep_levels = options.substep_levels - 1;
    o.record_every = 2 * options.record_every;  // (the sub-steps record nothing; keeps the size checks)
    o.max_steps = 0;
    finer_ = std::make_unique<CoupledModel>(track, train, irregularity, o, law);
  }
  return finer_.get();
}

void CoupledModel::hvirt_apply(const Placement& p, const Vec& lam, Vec& out) const {
  out.setZero(nch);
  for (const auto& e : p.hvirt_nz) out[e.first] += p.Hvirt(e.first, e.second) * lam[e.second];
}

double CoupledModel::wheel_value(int s, int c, const Vec& uv) const {
  const auto& ws = *slots[s].ref;
  const int o = slots[s].base;
  if (c == 2) return uv[o + ws.dof_y];
  return uv[o + ws.dof_z] + (c == 0 ? ws.b0 : -ws.b0) * uv[o + ws.dof_roll];
}

double CoupledModel::irregularity_value(const Placement& p, int s, int c) const {
  const auto& q = p.irr[s];
  return c == 0 ? q.val[0] : c == 1 ? q.val[1] : 0.5 * (q.val[2] + q.val[3]);
}

double CoupledModel::irregularity_slope(const Placement& p, int s, int c) const {
  const auto& q = p.irr[s];
  return c == 0 ? q.slope[0] : c == 1 ? q.slope[1] : 0.5 * (q.slope[2] + q.slope[3]);
}

namespace {
// The functionals wheelset s loads the track through, with their forces on the track (N, − the
// rails' forces on the wheels): the vertical channels' rails and each rail's lateral.
template <class Fn>
void each_track_load(const Placement& p, const std::vector<WheelForces>& f, int s, Fn&& fn) {
  fn(p.G[kContactChannels * s + 0], -f[s].P[0]);
  fn(p.G[kContactChannels * s + 1], -f[s].P[1]);
  fn(p.rail_lateral[0][s], -f[s].Fy[0]);
  fn(p.rail_lateral[1][s], -f[s].Fy[1]);
}
}  // namespace

void CoupledModel::add_track_load(const Placement& p, const std::vector<WheelForces>& f, Vec& r) const {
  for (int s = 0; s < nws; ++s) each_track_load(p, f, s, [&](const Functional& g, double v) { g.scatter(v, r); });
}

void CoupledModel::load_track_rhs(const Placement& p, const std::vector<WheelForces>& f, Vec& r, Vec& scratch,
                                  std::vector<double>& saved) const {
  if (scratch.size() != ntb) scratch.setZero(ntb);
  add_track_load(p, f, scratch);
  saved.clear();  // (push_back within its capacity after the first steps)
  for (int s = 0; s < nws; ++s)
    each_track_load(p, f, s, [&](const Functional& g, double) {
      for (int q = 0; q < g.n; ++q) {
        const int i = g.dofs[q];
        saved.push_back(r[i]);
        r[i] += scratch[i];  // r + load at its first visit; + 0 at a DOF visited again
        scratch[i] = 0.0;
      }
    });
}

void CoupledModel::restore_track_rhs(const Placement& p, const std::vector<WheelForces>& f, Vec& r,
                                     const std::vector<double>& saved) const {
  size_t n = saved.size();
  for (int s = nws - 1; s >= 0; --s) {  // in the reverse order: a DOF visited twice ends with its first value
    const Functional* g[4];
    int k = 0;
    each_track_load(p, f, s, [&](const Functional& h, double) { g[k++] = &h; });
    for (int j = k - 1; j >= 0; --j)
      for (int q = g[j]->n - 1; q >= 0; --q) r[g[j]->dofs[q]] = saved[--n];
  }
}

void CoupledModel::add_vehicle_load(const std::vector<WheelForces>& f, Vec& r, int offset) const {
  for (int s = 0; s < nws; ++s) {
    const auto& ws = *slots[s].ref;
    const int o = offset + slots[s].base;
    r[o + ws.dof_z] += f[s].P[0] + f[s].P[1];
    r[o + ws.dof_roll] += ws.b0 * (f[s].P[0] - f[s].P[1]);
    r[o + ws.dof_y] += f[s].Fy[0] + f[s].Fy[1];
    if (ws.dof_yaw >= 0) r[o + ws.dof_yaw] += f[s].Mz;
  }
}

void CoupledModel::kinematics(const Placement& p, const Vec& u_tb, const Vec& v_tb, const Vec& u_v,
                              const Vec& v_v, const Vec& h, const Vec& h_rate,
                              std::vector<ChannelKinematics>& out) const {
  const double V = options.speed;
  out.resize(nws);
  for (int s = 0; s < nws; ++s) {
    ChannelKinematics& k = out[s];
    const auto& ws = *slots[s].ref;
    const int o = slots[s].base;
    k.speed = V;
    k.x = p.x[s];
    for (int c = 0; c < kContactChannels; ++c) {
      const int ch = kContactChannels * s + c;
      double rail = p.G[ch].dot(u_tb) + irregularity_value(p, s, c);
      // d/dt along the moving contact: ∂/∂t + V·∂/∂x of the rail's deflection and the profile
      double rail_rate = p.G[ch].dot(v_tb) + V * p.D1[ch].dot(u_tb) + V * irregularity_slope(p, s, c);
      if (h.size()) {
        rail -= h[ch];
        rail_rate -= h_rate[ch];
      }
      k.d[c] = wheel_value(s, c, u_v) - rail;
      k.rate[c] = wheel_value(s, c, v_v) - rail_rate;
    }
    if (ws.dof_yaw >= 0) {
      k.yaw = u_v[o + ws.dof_yaw];
      k.yaw_rate = v_v[o + ws.dof_yaw];
    } else {
      k.yaw = k.yaw_rate = 0.0;
    }
  }
}

void CoupledModel::state_kinematics(double t, const Vec& u_tb, const Vec& v_tb, const Vec& u_v,
                                    const Vec& v_v, Placement& p, std::vector<ChannelKinematics>& kin) const {
  place(ref0 + options.speed * t, p);
  for (int s = 0; s < nws; ++s)
    if (p.outside[s]) {
      std::ostringstream m;
      m << "the IDA cross-check needs every wheel on the modelled track; " << describe_channel(p, 3 * s)
        << " at t = " << t << " s";
      throw SimulationError(m.str());
    }
  kinematics(p, u_tb, v_tb, u_v, v_v, Vec(), Vec(), kin);
}

void CoupledModel::contact_forces(double t, const Vec& u_tb, const Vec& v_tb, const Vec& u_v,
                                  const Vec& v_v, Placement& p, std::vector<WheelForces>& f) const {
  std::vector<ChannelKinematics> kin;
  state_kinematics(t, u_tb, v_tb, u_v, v_v, p, kin);
  f.resize(nws);
  for (int s = 0; s < nws; ++s) law->forces(*slots[s].ref, kin[s], f[s]);
}

namespace {

// A sparse direction over the combined DOF vector [u_tb; u_v]: (dof, weight) pairs (as many as
// the rail functionals hold: a support whose wheels read the deck's modes has one per mode).
struct Direction {
  int n = 0;
  std::vector<int> dof;
  std::vector<double> w;
  void add(int d, double x) {
    dof.push_back(d);
    w.push_back(x);
    ++n;
  }
  void add(const Functional& f, double scale) {
    for (int i = 0; i < f.n; ++i) add(f.dofs[i], scale * f.w[i]);
  }
};

// out += c·a·bᵀ
void add_outer(TripletList& out, const Direction& a, const Direction& b, double c) {
  if (c == 0.0) return;
  for (int i = 0; i < a.n; ++i)
    for (int j = 0; j < b.n; ++j) out.add(a.dof[i], b.dof[j], c * a.w[i] * b.w[j]);
}

}  // namespace

void CoupledModel::contact_jacobian(double t, const Vec& u_tb, const Vec& v_tb, const Vec& u_v,
                                    const Vec& v_v, Placement& p, TripletList& dfdu,
                                    TripletList& dfdv) const {
  if (law->is_constraint())
    throw InputError("contact", "contact_jacobian needs a force law ('" + law->name() + "' is a constraint)");
  std::vector<ChannelKinematics> kin;
  state_kinematics(t, u_tb, v_tb, u_v, v_v, p, kin);
  const double V = options.speed;
  // outputs: 0 P_left, 1 P_right, 2 ΣFy, 3 ΔFy = Fy_left − Fy_right, 4 Mz;
  // inputs: 0..2 d_c, 3..5 ḋ_c, 6 yaw ψ, 7 yaw rate ψ̇
  constexpr int kOut = 5, kIn = 8;
  auto outputs = [](const WheelForces& f, double* F) {
    F[0] = f.P[0];
    F[1] = f.P[1];
    F[2] = f.Fy[0] + f.Fy[1];
    F[3] = f.Fy[0] - f.Fy[1];
    F[4] = f.Mz;
  };
  for (int s = 0; s < nws; ++s) {
    const WheelsetRef& ws = *slots[s].ref;
    const int o = ntb + slots[s].base;
    const bool has_yaw = ws.dof_yaw >= 0;
    // load directions b_o and the inputs' directions
    Direction g[3], conv[3], yaw, delta;
    g[0].add(o + ws.dof_z, 1.0);
    g[0].add(o + ws.dof_roll, ws.b0);
    g[1].add(o + ws.dof_z, 1.0);
    g[1].add(o + ws.dof_roll, -ws.b0);
    g[2].add(o + ws.dof_y, 1.0);
    for (int c = 0; c < kContactChannels; ++c) {
      g[c].add(p.G[kContactChannels * s + c], -1.0);
      conv[c].add(p.D1[kContactChannels * s + c], -V);  // ∂ḋ_c/∂u_tb: the rail's convective rate
    }
    if (has_yaw) yaw.add(o + ws.dof_yaw, 1.0);
    delta.add(p.rail_lateral[0][s], -0.5);
    delta.add(p.rail_lateral[1][s], 0.5);
    const Direction* b[kOut] = {&g[0], &g[1], &g[2], &delta, &yaw};

    double L[kOut][kIn] = {};
    // the law's own derivatives of the channel forces λ = (P_left, P_right, ΣFy)
    WheelForces f0;
    law->forces(ws, kin[s], f0);
    double F0[kOut];
    outputs(f0, F0);
    const double lam[kContactChannels] = {F0[0], F0[1], F0[2]};
    ChannelResidual res;
    law->evaluate(ws, lam, kin[s], res);
    Eigen::Matrix3d Rl, Rd, Rr;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Rl(i, j) = res.dr_dlam[i][j];
        Rd(i, j) = res.dr_dd[i][j];
        Rr(i, j) = res.dr_drate[i][j];
      }
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(Rl);
    const Eigen::Matrix3d dld = -lu.solve(Rd), dlr = -lu.solve(Rr);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        L[i][j] = dld(i, j);
        L[i][3 + j] = dlr(i, j);
      }
    // forward differences of law->forces for what the interface does not give
    const double h[kIn] = {1e-9, 1e-9, 1e-9, 1e-7, 1e-7, 1e-7, 1e-8, 1e-6};  // m, m/s, rad, rad/s
    for (int i = 0; i < kIn; ++i) {
      if (i >= 6 && !has_yaw) continue;
      ChannelKinematics k = kin[s];
      double* q = i < 3 ? &k.d[i] : i < 6 ? &k.rate[i - 3] : i == 6 ? &k.yaw : &k.yaw_rate;
      const double q0 = *q;
      *q = q0 + h[i];
      const double step = *q - q0;
      WheelForces f1;
      law->forces(ws, k, f1);
      double F1[kOut];
      outputs(f1, F1);
      for (int r = 0; r < kOut; ++r) {
        if (r < 3 && i < 6) continue;  // the law's exact derivatives
        if (r == 4 && !has_yaw) continue;
        L[r][i] = (F1[r] - F0[r]) / step;
      }
    }
    // ∂f/∂u = Σ_o b_o [Σ_c L[o][c] g_cᵀ + Σ_c L[o][3+c] conv_cᵀ + L[o][6] e_ψᵀ], ∂f/∂v likewise
    for (int r = 0; r < kOut; ++r) {
      if (b[r]->n == 0) continue;
      for (int c = 0; c < kContactChannels; ++c) {
        add_outer(dfdu, *b[r], g[c], L[r][c]);
        add_outer(dfdu, *b[r], conv[c], L[r][3 + c]);
        add_outer(dfdv, *b[r], g[c], L[r][3 + c]);
      }
      if (has_yaw) {
        add_outer(dfdu, *b[r], yaw, L[r][6]);
        add_outer(dfdv, *b[r], yaw, L[r][7]);
      }
    }
  }
}

void CoupledModel::project_wheelset_rates(CoupledState& st, bool all) const {
  // The wheelsets on the modelled track follow the rails: their velocities and accelerations are
  // set to the material derivatives of the rail-plus-irregularity motion at the contact points,
  // d/dt = ∂/∂t + V·∂/∂x. Without this projection the index-3 constraint makes the trapezoidal
  // rule's multipliers (the wheel loads) drift into a growing (−1)ⁿ oscillation (Cardona &
  // Géradin 1989).
  const double V = options.speed;
  const Placement& p = st.place;
  for (int s = 0; s < nws; ++s) {
    if (p.outside[s] && !all) continue;  // on the (massless, compliant) continuation: an ODE
    const auto& ws = *slots[s].ref;
    const int o = slots[s].base;
    double rate[3], accel[3];
    for (int c = 0; c < kContactChannels; ++c) {
      // d2·u_tb, the rail's curvature under the wheel: the terms summed in the order a Functional
      // of them would sum them, without building one (no allocation in the step)
      double d2u = 0.0;
      auto add_d2 = [&](int r, RailDirection dir, double scale) {
        const PointInterpolation pi = rail_derivative_at(track, r, dir, p.x[s], 2);
        for (int i = 0; i < pi.n; ++i) d2u += (scale * pi.weights[i]) * st.u_tb[pi.dofs[i]];
      };
      if (c < 2) {
        add_d2(c, RailDirection::Vertical, 1.0);
      } else {
        for (int r = 0; r < 2; ++r) add_d2(r, RailDirection::Lateral, 0.5);
      }
      const Functional& g0 = p.G[kContactChannels * s + c];
      const Functional& d1 = p.D1[kContactChannels * s + c];
      const auto& q = p.irr[s];
      const double ir1 = c == 0 ? q.slope[0] : c == 1 ? q.slope[1] : 0.5 * (q.slope[2] + q.slope[3]);
      const double ir2 = c == 0 ? q.curv[0] : c == 1 ? q.curv[1] : 0.5 * (q.curv[2] + q.curv[3]);
      rate[c] = g0.dot(st.v_tb) + V * d1.dot(st.u_tb) + V * ir1;
      accel[c] = g0.dot(st.a_tb) + 2 * V * d1.dot(st.v_tb) + V * V * d2u + V * V * ir2;
    }
    st.v_v[o + ws.dof_z] = 0.5 * (rate[0] + rate[1]);
    st.v_v[o + ws.dof_roll] = (rate[0] - rate[1]) / (2 * ws.b0);
    st.v_v[o + ws.dof_y] = rate[2];
    st.a_v[o + ws.dof_z] = 0.5 * (accel[0] + accel[1]);
    st.a_v[o + ws.dof_roll] = (accel[0] - accel[1]) / (2 * ws.b0);
    st.a_v[o + ws.dof_y] = accel[2];
  }
}

std::string CoupledModel::describe_channel(const Placement& p, int ch) const {
  const int s = ch / kContactChannels, c = ch % kContactChannels;
  const char* names[3] = {"left wheel", "right wheel", "lateral"};
  std::ostringstream m;
  m << names[c] << " of wheelset " << slots[s].wheelset << " of car " << slots[s].vehicle << " at x = "
    << p.x[s] << " m";
  return m.str();
}

}  // namespace tblad
