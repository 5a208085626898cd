#include "tblad/coupled.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <functional>
#include <sstream>

#include "tblad/beam.hpp"
#include "tblad/errors.hpp"
#include "tblad/linear_solver.hpp"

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

// Irregularity value, slope d/dx and curvature d²/dx² at x for the four components (zL, zR, yL, yR):
// cubic Hermite between samples with central-difference slopes (Catmull–Rom), so the profile a
// wheel follows is C¹ and its second derivative (the wheel's acceleration V²·r'') bounded.
struct IrrSample {
  double val[4] = {0, 0, 0, 0};
  double slope[4] = {0, 0, 0, 0};
  double curv[4] = {0, 0, 0, 0};
};

IrrSample sample_irregularity(const RailIrregularity& irr, double x) {
  IrrSample s;
  if (irr.empty()) return s;
  const double h = irr.dx;
  const double u = (x - irr.x0) / h;
  const Eigen::Index n = irr.z_left.size();
  Eigen::Index i = static_cast<Eigen::Index>(std::floor(u));
  i = std::clamp<Eigen::Index>(i, 0, n - 2);
  const double loc = std::clamp(x - (irr.x0 + h * static_cast<double>(i)), 0.0, h);
  const Vector4 N = hermite_shape(loc, h), N1 = hermite_shape_d1(loc, h), N2 = hermite_shape_d2(loc, h);
  const Vec* a[4] = {&irr.z_left, &irr.z_right, &irr.y_left, &irr.y_right};
  for (int k = 0; k < 4; ++k) {
    const Vec& y = *a[k];
    auto slope = [&](Eigen::Index j) {
      const Eigen::Index lo = std::max<Eigen::Index>(0, j - 1), hi = std::min<Eigen::Index>(n - 1, j + 1);
      return (y[hi] - y[lo]) / (h * static_cast<double>(hi - lo));
    };
    const Vector4 d(y[i], slope(i), y[i + 1], slope(i + 1));
    s.val[k] = N.dot(d);
    s.slope[k] = N1.dot(d);
    s.curv[k] = N2.dot(d);
  }
  return s;
}

// Hermite interpolation of derivative `order` (1: d/dx, 2: d²/dx²) of a rail beam at x; n = 0
// outside the rail mesh (rigid rails there).
PointInterpolation rail_derivative_at(const TrackBridgeModel& tb, int rail, RailDirection dir, double x,
                                      int order) {
  PointInterpolation p;
  const auto& nodes = tb.rail_nodes;
  if (nodes.size() < 2 || x < nodes.front() || x > nodes.back()) return p;
  auto it = std::upper_bound(nodes.begin(), nodes.end(), x);
  const int e = std::clamp(static_cast<int>(it - nodes.begin()) - 1, 0, static_cast<int>(nodes.size()) - 2);
  const double L = nodes[e + 1] - nodes[e];
  const Vector4 n = order == 1 ? hermite_shape_d1(x - nodes[e], L) : hermite_shape_d2(x - nodes[e], L);
  const auto& dofs = tb.rail_dofs[rail][static_cast<int>(dir)];
  for (int a = 0; a < 4; ++a) {
    const int d = dofs[2 * e + a];
    if (d < 0) continue;
    p.dofs[p.n] = d;
    p.weights[p.n] = n[a];
    ++p.n;
  }
  return p;
}

// A linear functional over the track–bridge DOFs: Σ w·u[dof].
struct Functional {
  int n = 0;
  int dofs[8];
  double w[8];
  void add(const PointInterpolation& p, double scale) {
    for (int i = 0; i < p.n; ++i) {
      dofs[n] = p.dofs[i];
      w[n] = scale * p.weights[i];
      ++n;
    }
  }
  double dot(const Vec& u) const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += w[i] * u[dofs[i]];
    return s;
  }
  void scatter(double f, Vec& r) const {
    for (int i = 0; i < n; ++i) r[dofs[i]] += f * w[i];
  }
};

// K̂⁻¹ of the track–bridge system between the rail DOFs of nodes within a window, in 8×8 node blocks
// (local DOF = 2·(2·rail + direction) + {0: w, 1: θ}).
class RailFlexibility {
 public:
  using Block = Eigen::Matrix<double, 8, 8>;
  RailFlexibility(const TrackBridgeModel& tb, LinearSolver& solver, double window) {
    const int nn = static_cast<int>(tb.rail_nodes.size());
    nodes_ = tb.rail_nodes;
    if (nn == 0) return;
    dof_node_.assign(tb.ndof, -1);
    dof_local_.assign(tb.ndof, -1);
    for (int r = 0; r < 2; ++r)
      for (int d = 0; d < 2; ++d)
        for (int i = 0; i < nn; ++i)
          for (int k = 0; k < 2; ++k) {
            const int dof = tb.rail_dofs[r][d][2 * i + k];
            if (dof < 0) continue;
            dof_node_[dof] = i;
            dof_local_[dof] = 2 * (2 * r + d) + k;
          }
    lo_.resize(nn);
    hi_.resize(nn);
    for (int i = 0; i < nn; ++i) {
      lo_[i] = static_cast<int>(std::lower_bound(nodes_.begin(), nodes_.end(), nodes_[i] - window) - nodes_.begin());
      hi_[i] = static_cast<int>(std::upper_bound(nodes_.begin(), nodes_.end(), nodes_[i] + window) - nodes_.begin()) - 1;
    }
    offset_.resize(nn + 1);
    offset_[0] = 0;
    for (int i = 0; i < nn; ++i) offset_[i + 1] = offset_[i] + (hi_[i] - lo_[i] + 1);
    blocks_.assign(offset_[nn], Block::Zero());
    // columns of K̂⁻¹ for every rail DOF, in batches of nodes
    const int batch = 16;
    for (int j0 = 0; j0 < nn; j0 += batch) {
      const int j1 = std::min(nn, j0 + batch);
      Mat rhs = Mat::Zero(tb.ndof, 8 * (j1 - j0)), sol;
      std::vector<int> col_dof(8 * (j1 - j0), -1);
      for (int j = j0; j < j1; ++j)
        for (int r = 0; r < 2; ++r)
          for (int d = 0; d < 2; ++d)
            for (int k = 0; k < 2; ++k) {
              const int dof = tb.rail_dofs[r][d][2 * j + k];
              const int c = 8 * (j - j0) + 2 * (2 * r + d) + k;
              if (dof >= 0) rhs(dof, c) = 1.0;
              col_dof[c] = dof;
            }
      solver.solve(rhs, sol);
      for (int j = j0; j < j1; ++j)
        for (int lj = 0; lj < 8; ++lj) {
          const int c = 8 * (j - j0) + lj;
          if (col_dof[c] < 0) continue;
          for (int i = lo_[j]; i <= hi_[j]; ++i) {
            // block (i, j) is stored in row i if j is in i's window (windows are symmetric in x)
            if (j < lo_[i] || j > hi_[i]) continue;
            Block& b = blocks_[offset_[i] + (j - lo_[i])];
            for (int r = 0; r < 2; ++r)
              for (int d = 0; d < 2; ++d)
                for (int k = 0; k < 2; ++k) {
                  const int dof = tb.rail_dofs[r][d][2 * i + k];
                  if (dof >= 0) b(2 * (2 * r + d) + k, lj) = sol(dof, c);
                }
          }
        }
    }
  }
  // K̂⁻¹(a, b) for two rail DOFs, 0 outside the window.
  double at(int a, int b) const {
    const int i = dof_node_[a], j = dof_node_[b];
    if (i < 0 || j < 0) return 0.0;
    if (j < lo_[i] || j > hi_[i]) return 0.0;
    return blocks_[offset_[i] + (j - lo_[i])](dof_local_[a], dof_local_[b]);
  }
  double between(const Functional& f, const Functional& g) const {
    double s = 0;
    for (int a = 0; a < f.n; ++a)
      for (int b = 0; b < g.n; ++b) s += f.w[a] * g.w[b] * at(f.dofs[a], g.dofs[b]);
    return s;
  }

 private:
  std::vector<double> nodes_;
  std::vector<int> dof_node_, dof_local_, lo_, hi_, offset_;
  std::vector<Block> blocks_;
};

// One wheelset of the train and its place in the global vehicle DOF vector.
struct Slot {
  int vehicle = 0, wheelset = 0;
  int base = 0;          // offset of the vehicle's DOFs
  const WheelsetRef* ref = nullptr;
  double x_rel = 0.0;    // position relative to the train's front reference (m, ≤ 0 behind)
};

// The rails beyond the modelled track: the same rail on the same pads to rigid ground.
struct RailSegment {  // the continued rail beyond one end, statically condensed
  std::vector<double> nodes;  // local ξ ≥ 0 outward from the end node (m)
  Mat Kinv;                   // inverse stiffness of the interior DOFs (all but the end node's)
  Mat T;                      // interior response to a unit end displacement: −Kii⁻¹·Ki0
  double reach = 0.0;         // ξ up to which a wheel is coupled to the end node (m)
  bool valid = false;
};
struct RailContinuation {
  Eigen::Matrix2d K_end[2][2][2];  // [rail][direction][end 0 = x_begin, 1 = x_end], on [w, θ]
  double h_inf[2][2];              // [rail][direction] static point flexibility (m/N)
  RailSegment seg[2][2][2];        // [rail][direction][end]
};

// Dense stiffness of a rail on pads over local [x0, x1] with nodes every h; pads at `pads`.
Mat aux_rail(double EI, double kpad, const std::vector<double>& nodes, const std::vector<double>& pads) {
  const int nn = static_cast<int>(nodes.size());
  Mat K = Mat::Zero(2 * nn, 2 * nn);
  for (int e = 0; e + 1 < nn; ++e)
    K.block<4, 4>(2 * e, 2 * e) += plane_beam_stiffness(EI, nodes[e + 1] - nodes[e]);
  for (double xp : pads) {
    auto it = std::upper_bound(nodes.begin(), nodes.end(), xp);
    const int e = std::clamp(static_cast<int>(it - nodes.begin()) - 1, 0, nn - 2);
    const Vector4 n = hermite_shape(xp - nodes[e], nodes[e + 1] - nodes[e]);
    K.block<4, 4>(2 * e, 2 * e) += kpad * n * n.transpose();
  }
  return K;
}

RailContinuation rail_continuation(const TrackBridgeModel& tb) {
  RailContinuation rc;
  // the static point flexibility of the modelled approach track at the middle of each approach:
  // the continuation's pads are made equivalent to it (for a ladder track the two-level support is
  // far softer than the rails' own pads), so a wheel keeps its static level across the transition
  std::unique_ptr<LinearSolver> stat;
  const auto& fx = tb.fastener_x;
  const auto& rn = tb.rail_nodes;
  for (int r = 0; r < 2; ++r)
    for (int d = 0; d < 2; ++d) {
      for (int e = 0; e < 2; ++e) rc.K_end[r][d][e].setZero();
      rc.h_inf[r][d] = 0.0;
    }
  if (rn.size() < 2 || fx.size() < 2) return rc;
  const char* kinds[2] = {"pad.vertical", "pad.lateral"};
  for (int r = 0; r < 2; ++r)
    for (int d = 0; d < 2; ++d) {
      const double EI = tb.rail_EI[d];
      if (!(EI > 0)) continue;
      for (int e = 0; e < 2; ++e) {
        const double x_end = e == 0 ? rn.front() : rn.back();
        // the pad nearest that end and the spacing of the last two fasteners there
        double kpad = 0, best = 1e300;
        for (const auto& c : tb.connections)
          if (c.kind == kinds[d] && c.rail == r && std::fabs(c.x - x_end) < best) {
            best = std::fabs(c.x - x_end);
            kpad = c.k;
          }
        if (!(kpad > 0)) continue;
        const double s = e == 0 ? fx[1] - fx[0] : fx[fx.size() - 1] - fx[fx.size() - 2];
        const double first = e == 0 ? s - (fx.front() - x_end) : s - (x_end - fx.back());
        const double h = s / 4;
        // mean point flexibility of an infinite rail on pads k (above a fastener and mid-bay)
        auto flexibility = [&](double k, double L) {
          double hsum = 0;
          for (double off : {0.0, 0.5 * s}) {
            std::vector<double> n2, p2;
            const int m = static_cast<int>(std::round(L / h));
            for (int i = -m; i <= m; ++i) n2.push_back(i * h);
            for (double xp = off - s * std::floor((L - off) / s); xp <= L; xp += s) p2.push_back(xp);
            const Mat K2 = aux_rail(EI, k, n2, p2);
            Vec f = Vec::Zero(K2.rows());
            f[2 * m] = 1.0;
            hsum += K2.ldlt().solve(f)[2 * m];  // free ends ≥ 10/β away: they do not matter
          }
          return 0.5 * hsum;
        };
        {
          const double xa = e == 0 ? 0.5 * (x_end + tb.bridge_begin) : 0.5 * (x_end + tb.bridge_end);
          const bool has_approach = e == 0 ? tb.bridge_begin - x_end > 4.0 : x_end - tb.bridge_end > 4.0;
          if (has_approach) {
            if (!stat) {
              stat = make_solver(SolverKind::Cholmod);
              stat->compute(tb.K);
            }
            const PointInterpolation pi = tb.rail_at(r, static_cast<RailDirection>(d), xa);
            Vec f = Vec::Zero(tb.ndof), u;
            scatter(pi, 1.0, f);
            stat->solve(f, u);
            const double h_model = gather(pi, u);
            for (int it = 0; it < 4 && h_model > 0; ++it) {
              const double beta_k = std::pow(kpad / s / (4 * EI), 0.25);
              const double ratio = flexibility(kpad, std::max(30.0, 10.0 / beta_k)) / h_model;
              kpad *= std::pow(ratio, 4.0 / 3.0);  // Winkler: h ∝ k^(−3/4)
              if (std::fabs(ratio - 1) < 1e-3) break;
            }
          }
        }
        const double beta = std::pow(kpad / s / (4 * EI), 0.25);
        const double L = std::max(30.0, 10.0 / beta);
        std::vector<double> nodes, pads;
        for (int i = 0; i * h <= L + 1e-9; ++i) nodes.push_back(i * h);
        for (double xp = first; xp <= L - s; xp += s) pads.push_back(xp);
        const Mat K = aux_rail(EI, kpad, nodes, pads);
        const int n = static_cast<int>(K.rows());
        // condense onto the end node (local ξ outward; at x_begin outward is −x: θ flips sign)
        const Mat Kii = K.bottomRightCorner(n - 2, n - 2);
        const Mat Ki0 = K.bottomLeftCorner(n - 2, 2);
        Eigen::Matrix2d Kc = K.topLeftCorner(2, 2) - Ki0.transpose() * Kii.ldlt().solve(Ki0);
        if (e == 0) {
          Kc(0, 1) = -Kc(0, 1);
          Kc(1, 0) = -Kc(1, 0);
        }
        rc.K_end[r][d][e] = Kc;
        RailSegment& sg = rc.seg[r][d][e];
        sg.nodes = nodes;
        sg.Kinv = Kii.ldlt().solve(Mat::Identity(n - 2, n - 2));
        sg.T = -sg.Kinv * Ki0;
        sg.reach = 0.5 * L;
        sg.valid = true;
        if (e == 1) {
          rc.h_inf[r][d] = flexibility(kpad, L);
        }
      }
    }
  return rc;
}

constexpr int kChannels = 3;  // per wheelset: left vertical, right vertical, lateral

}  // namespace

CoupledResult simulate_coupled(const TrackBridgeModel& tb, const Train& train,
                               const RailIrregularity& irr, const CoupledOptions& opt,
                               const IdaOptions* ida) {
  if (ida && opt.contact != ContactModel::HertzCreep)
    throw InputError("contact", "the IDA cross-check needs the hertz-creep contact (corresponding is a "
                                "kinematic constraint, an index-3 DAE)");
  const auto setup_start = std::chrono::steady_clock::now();
  // ---- validation
  check::positive("speed", opt.speed, "m/s");
  NewmarkOptions nmo;
  nmo.dt = opt.dt;
  nmo.gamma = opt.gamma;
  nmo.beta = opt.beta;
  validate(nmo);
  irr.validate();
  if (opt.contact == ContactModel::HertzCreep) opt.hertz.validate();
  check::positive("force_tolerance", opt.force_tolerance, "N");
  check::positive("gap_tolerance", opt.gap_tolerance, "m");
  check::positive("flexibility_window", opt.flexibility_window, "m");
  check::non_negative("gravity", opt.gravity, "m/s^2");
  if (opt.max_iterations < 1) throw InputError("max_iterations", "must be >= 1");
  if (opt.record_every < 1) throw InputError("record_every", "must be >= 1");
  if (train.vehicles.empty()) throw InputError("train", "has no vehicles");
  if (train.offsets.size() != train.vehicles.size())
    throw InputError("train.offsets", "needs one offset per vehicle");
  if (tb.ndof <= 0 || tb.M.rows() != tb.ndof)
    throw InputError("track", "the track–bridge model is empty or inconsistent");
  {
    double hmin = 1e300;
    for (size_t i = 1; i < tb.rail_nodes.size(); ++i) hmin = std::min(hmin, tb.rail_nodes[i] - tb.rail_nodes[i - 1]);
    if (opt.speed * opt.dt > 0.5 * hmin) {
      std::ostringstream s;
      s << "too coarse: the wheels travel V·dt = " << opt.speed * opt.dt
        << " m per step, more than half the smallest rail element (" << hmin
        << " m); use dt <= " << 0.5 * hmin / opt.speed << " s";
      throw InputError("dt", s.str());
    }
  }

  const double dt = opt.dt, g = opt.gamma, b = opt.beta, V = opt.speed;
  const double a0 = 1 / (b * dt * dt), a1 = g / (b * dt), a2 = 1 / (b * dt), a3 = 1 / (2 * b) - 1,
               a4 = g / b - 1, a5 = dt * (g / (2 * b) - 1);

  // ---- vehicles: global DOF vector, slots, effective flexibility
  const int nveh = static_cast<int>(train.vehicles.size());
  std::vector<int> vbase(nveh + 1, 0);
  for (int i = 0; i < nveh; ++i) {
    const auto& vm = train.vehicles[i];
    const int n = vm.size();
    if (n == 0 || vm.C.rows() != n || vm.K.rows() != n || vm.gravity.size() != n)
      throw InputError("train.vehicles[" + std::to_string(i) + "]", "M, C, K and gravity sizes differ");
    vbase[i + 1] = vbase[i] + n;
  }
  const int nv = vbase[nveh];
  std::vector<Slot> slots;
  for (int i = 0; i < nveh; ++i) {
    check::non_negative("train.offsets[" + std::to_string(i) + "]", train.offsets[i], "m");
    const auto& vm = train.vehicles[i];
    if (vm.wheelsets.empty()) throw InputError("train.vehicles[" + std::to_string(i) + "]", "has no wheelsets");
    for (size_t w = 0; w < vm.wheelsets.size(); ++w) {
      const auto& ws = vm.wheelsets[w];
      if (ws.dof_z < 0 || ws.dof_roll < 0 || ws.dof_y < 0)
        throw InputError("train.vehicles[" + std::to_string(i) + "].wheelsets[" + std::to_string(w) + "]",
                         "needs lateral, vertical and roll DOFs");
      slots.push_back({i, static_cast<int>(w), vbase[i], &ws, ws.x - train.offsets[i]});
    }
  }
  const int nws = static_cast<int>(slots.size());
  const int nch = kChannels * nws;
  double front_rel = -1e300, rear_rel = 1e300;
  for (const auto& s : slots) {
    front_rel = std::max(front_rel, s.x_rel);
    rear_rel = std::min(rear_rel, s.x_rel);
  }
  const double ref0 = opt.x_front_start - front_rel;  // train reference position at t = 0
  if (!(opt.x_last_end > opt.x_front_start + (rear_rel - front_rel)))
    throw InputError("x_last_end", "must lie ahead of the last wheelset's start position");
  const double travel = opt.x_last_end - (ref0 + rear_rel);
  long steps = static_cast<long>(std::ceil(travel / (V * dt) - 1e-9));
  if (opt.max_steps > 0) steps = std::min(steps, opt.max_steps);
  if (!irr.empty()) {
    const double xmin = ref0 + rear_rel, xmax = ref0 + front_rel + V * dt * steps;
    if (xmin < irr.x0 - 1e-9 || xmax > irr.x_last() + 1e-9) {
      std::ostringstream s;
      s << "the profile covers " << irr.x0 << " .. " << irr.x_last() << " m but the wheels run over "
        << xmin << " .. " << xmax << " m";
      throw InputError("irregularity", s.str());
    }
  }

  // per-vehicle effective matrices and their inverses (dense, small)
  std::vector<Mat> kinv(nveh);
  for (int i = 0; i < nveh; ++i) {
    const auto& vm = train.vehicles[i];
    const Mat keff = vm.K + a0 * vm.M + a1 * vm.C;
    Eigen::LDLT<Mat> ldlt(keff);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
      throw InputError("train.vehicles[" + std::to_string(i) + "]",
                       "effective stiffness not positive definite (a DOF without mass?)");
    kinv[i] = ldlt.solve(Mat::Identity(vm.size(), vm.size()));
  }
  // wheel-side generalised force directions of each channel on the vehicle DOFs (local indices)
  // ch0 = P_left: z + b0·roll; ch1 = P_right: z − b0·roll; ch2 = Fy: y.
  auto wheel_dir = [&](int s, int c, std::vector<std::pair<int, double>>& out) {
    out.clear();
    const auto& ws = *slots[s].ref;
    if (c == 0) { out.push_back({ws.dof_z, 1.0}); out.push_back({ws.dof_roll, ws.b0}); }
    if (c == 1) { out.push_back({ws.dof_z, 1.0}); out.push_back({ws.dof_roll, -ws.b0}); }
    if (c == 2) out.push_back({ws.dof_y, 1.0});
  };
  // A_v: channel-to-channel vehicle flexibility (only within one vehicle)
  Mat Av = Mat::Zero(nch, nch);
  {
    std::vector<std::pair<int, double>> da, db;
    for (int s = 0; s < nws; ++s)
      for (int t = 0; t < nws; ++t) {
        if (slots[s].vehicle != slots[t].vehicle) continue;
        const Mat& ki = kinv[slots[s].vehicle];
        for (int c = 0; c < kChannels; ++c)
          for (int d = 0; d < kChannels; ++d) {
            wheel_dir(s, c, da);
            wheel_dir(t, d, db);
            double v = 0;
            for (auto& p : da)
              for (auto& q : db) v += p.second * q.second * ki(p.first, q.first);
            Av(kChannels * s + c, kChannels * t + d) = v;
          }
      }
  }

  // ---- track–bridge: effective stiffness, factorised once
  // The rails continue beyond the modelled track as the same rails on the same pads to rigid
  // ground: their static end stiffness (a semi-infinite discretely supported rail, condensed onto
  // the end node's w and θ) is added at each rail end, and a wheel beyond the modelled track rests
  // on the point flexibility of that infinite track. A wheel then passes from one to the other
  // without a step in its static level.
  SparseMatrix Ktb = tb.K;
  const RailContinuation cont = rail_continuation(tb);
  std::vector<std::pair<int, Eigen::RowVector2d>> end_springs;  // w DOF, row of the vertical end force
  {
    TripletList ends;
    const int nn = static_cast<int>(tb.rail_nodes.size());
    for (int r = 0; r < 2 && nn > 0; ++r)
      for (int d = 0; d < 2; ++d)
        for (int e = 0; e < 2; ++e) {
          const int node = e == 0 ? 0 : nn - 1;
          const int dd[2] = {tb.rail_dofs[r][d][2 * node], tb.rail_dofs[r][d][2 * node + 1]};
          const Eigen::Matrix2d& k = cont.K_end[r][d][e];
          for (int a = 0; a < 2; ++a)
            for (int b2 = 0; b2 < 2; ++b2) ends.add(dd[a], dd[b2], k(a, b2));
          if (d == 0) end_springs.push_back({dd[0], k.row(0)});
        }
    Ktb += ends.build(tb.ndof);
  }
  SparseMatrix keff_tb = Ktb + a0 * tb.M + a1 * tb.C;
  keff_tb.makeCompressed();
  auto solver = make_solver(SolverKind::Cholmod);
  solver->compute(keff_tb);
  RailFlexibility flex(tb, *solver, opt.flexibility_window);

  // ---- state
  const int ntb = tb.ndof;
  Vec u_tb = Vec::Zero(ntb), v_tb = Vec::Zero(ntb), acc_tb = Vec::Zero(ntb);
  Vec u_v = Vec::Zero(nv), v_v = Vec::Zero(nv), acc_v = Vec::Zero(nv);
  const Vec grav_tb = (opt.gravity / 9.81) * tb.gravity;
  Vec grav_v(nv);
  for (int i = 0; i < nveh; ++i) grav_v.segment(vbase[i], train.vehicles[i].size()) = (opt.gravity / 9.81) * train.vehicles[i].gravity;

  // rail functionals of each channel at position x: ch0 rail0 vertical, ch1 rail1 vertical,
  // ch2 the mean lateral of both rails (the lateral force is split equally between the rails in
  // `corresponding`, per wheel from the law in `hertz-creep`).
  auto rail_functionals = [&](double x, Functional* f) {
    for (int c = 0; c < kChannels; ++c) f[c].n = 0;
    f[0].add(tb.rail_at(0, RailDirection::Vertical, x), 1.0);
    f[1].add(tb.rail_at(1, RailDirection::Vertical, x), 1.0);
    f[2].add(tb.rail_at(0, RailDirection::Lateral, x), 0.5);
    f[2].add(tb.rail_at(1, RailDirection::Lateral, x), 0.5);
  };
  std::vector<Functional> G(nch);
  std::vector<IrrSample> irs(nws);
  std::vector<double> xw(nws);
  // A wheel beyond the modelled track rests on the continued rail (statically condensed): within
  // `reach` of an end it loads the end node through t(ξ) (part of its functional G) and the rail
  // segment between itself and the end through the segment's flexibility; farther out, on the
  // infinite track's point flexibility. Hvirt holds these static flexibilities between channels.
  struct Virtual {
    int seg = -1;   // r·4 + d·2 + e, −1 none
    int n = 0;
    int idx[4];
    double w[4];
    double scale = 0;
    double far_h = 0;  // beyond reach: the infinite track's point flexibility (scaled)
  };
  std::vector<std::vector<Virtual>> vparts(nch);
  Mat Hvirt = Mat::Zero(nch, nch);
  std::vector<char> outside(nws, 0);
  auto continued_point = [&](int r, int d, double x, double scale, Functional& f, std::vector<Virtual>& vp) {
    const auto& rn = tb.rail_nodes;
    const int e = x < rn.front() ? 0 : 1;
    const RailSegment& sg = cont.seg[r][d][e];
    const double xi = e == 0 ? rn.front() - x : x - rn.back();
    Virtual v;
    v.scale = scale;
    if (!sg.valid || xi > sg.reach) {
      v.far_h = scale * scale * cont.h_inf[r][d];
      vp.push_back(v);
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
    pi.n = 2;
    pi.dofs[0] = tb.rail_dofs[r][d][2 * node];
    pi.weights[0] = tw;
    pi.dofs[1] = tb.rail_dofs[r][d][2 * node + 1];
    pi.weights[1] = sgn * tt;
    f.add(pi, scale);
    vp.push_back(v);
  };
  auto place = [&](double ref) {
    Hvirt.setZero();
    for (int s = 0; s < nws; ++s) {
      xw[s] = ref + slots[s].x_rel;
      irs[s] = sample_irregularity(irr, xw[s]);
      Functional* f = &G[kChannels * s];
      outside[s] = tb.rail_nodes.empty() || xw[s] < tb.rail_nodes.front() || xw[s] > tb.rail_nodes.back();
      for (int c = 0; c < kChannels; ++c) {
        f[c].n = 0;
        vparts[kChannels * s + c].clear();
      }
      if (!outside[s]) {
        rail_functionals(xw[s], f);
        continue;
      }
      continued_point(0, 0, xw[s], 1.0, f[0], vparts[kChannels * s]);
      continued_point(1, 0, xw[s], 1.0, f[1], vparts[kChannels * s + 1]);
      continued_point(0, 1, xw[s], 0.5, f[2], vparts[kChannels * s + 2]);
      continued_point(1, 1, xw[s], 0.5, f[2], vparts[kChannels * s + 2]);
    }
    for (int p = 0; p < nch; ++p)
      for (const Virtual& a : vparts[p]) {
        Hvirt(p, p) += a.far_h;
        if (a.seg < 0) continue;
        for (int q = 0; q < nch; ++q)
          for (const Virtual& b : vparts[q]) {
            if (b.seg != a.seg) continue;
            const RailSegment& sg = cont.seg[a.seg / 4][(a.seg / 2) % 2][a.seg % 2];
            double v = 0;
            for (int i = 0; i < a.n; ++i)
              for (int j = 0; j < b.n; ++j) v += a.w[i] * b.w[j] * sg.Kinv(a.idx[i], b.idx[j]);
            Hvirt(p, q) += a.scale * b.scale * v;
          }
      }
  };
  auto rail_single = [&](int rail, double x) {
    Functional f;
    if (!tb.rail_nodes.empty() && (x < tb.rail_nodes.front() || x > tb.rail_nodes.back())) {
      std::vector<Virtual> vp;
      continued_point(rail, 1, x, 1.0, f, vp);
    } else {
      f.add(tb.rail_at(rail, RailDirection::Lateral, x), 1.0);
    }
    return f;
  };
  auto irr_channel = [&](int s, int c) {
    const auto& q = irs[s];
    return c == 0 ? q.val[0] : c == 1 ? q.val[1] : 0.5 * (q.val[2] + q.val[3]);
  };
  auto irr_channel_rate = [&](int s, int c) {
    const auto& q = irs[s];
    return V * (c == 0 ? q.slope[0] : c == 1 ? q.slope[1] : 0.5 * (q.slope[2] + q.slope[3]));
  };
  auto wheel_value = [&](int s, int c, const Vec& uv) {
    const auto& ws = *slots[s].ref;
    const int o = slots[s].base;
    if (c == 2) return uv[o + ws.dof_y];
    return uv[o + ws.dof_z] + (c == 0 ? ws.b0 : -ws.b0) * uv[o + ws.dof_roll];
  };
  // generalised forces of λ on the vehicles (+) and the track (−)
  // wheel forces: P_left, P_right, Fy_left, Fy_right, Mz per wheelset
  struct WheelForces {
    double P[2], Fy[2], Mz;
  };
  std::vector<WheelForces> wf(nws);
  auto track_load = [&](Vec& r, const std::vector<WheelForces>& f) {
    for (int s = 0; s < nws; ++s) {
      G[kChannels * s + 0].scatter(-f[s].P[0], r);
      G[kChannels * s + 1].scatter(-f[s].P[1], r);
      rail_single(0, xw[s]).scatter(-f[s].Fy[0], r);
      rail_single(1, xw[s]).scatter(-f[s].Fy[1], r);
    }
  };
  // the same forces on the vehicles' DOFs, starting at `offset` in r
  auto vehicle_load = [&](Vec& r, const std::vector<WheelForces>& f, int offset) {
    for (int s = 0; s < nws; ++s) {
      const auto& ws = *slots[s].ref;
      const int o = offset + slots[s].base;
      r[o + ws.dof_z] += f[s].P[0] + f[s].P[1];
      r[o + ws.dof_roll] += ws.b0 * (f[s].P[0] - f[s].P[1]);
      r[o + ws.dof_y] += f[s].Fy[0] + f[s].Fy[1];
      if (ws.dof_yaw >= 0) r[o + ws.dof_yaw] += f[s].Mz;
    }
  };

  CoupledResult res;
  res.dofs_track_bridge = ntb;
  res.dofs_vehicles = nv;
  res.static_P = Vec::Zero(2 * nws);
  for (const auto& vm : train.vehicles) res.train_weight += vm.total_mass * opt.gravity;

  // ---- static equilibrium (corresponding constraint, KKT system solved by UMFPACK)
  double ref = ref0;
  place(ref);
  if (opt.static_start) {
    const int n = ntb + nv + nch;
    TripletList t;
    for (int k = 0; k < Ktb.outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(Ktb, k); it; ++it) t.add(it.row(), it.col(), it.value());
    for (int i = 0; i < nveh; ++i) {
      const auto& K = train.vehicles[i].K;
      for (int r = 0; r < K.rows(); ++r)
        for (int c = 0; c < K.cols(); ++c) t.add(ntb + vbase[i] + r, ntb + vbase[i] + c, K(r, c));
    }
    std::vector<std::pair<int, double>> dir;
    for (int s = 0; s < nws; ++s)
      for (int c = 0; c < kChannels; ++c) {
        const int row = ntb + nv + kChannels * s + c;
        const Functional& f = G[kChannels * s + c];
        for (int a = 0; a < f.n; ++a) {
          t.add(row, f.dofs[a], f.w[a]);
          t.add(f.dofs[a], row, f.w[a]);
        }
        wheel_dir(s, c, dir);
        for (auto& p : dir) {
          t.add(row, ntb + slots[s].base + p.first, -p.second);
          t.add(ntb + slots[s].base + p.first, row, -p.second);
        }
        for (int q = 0; q < nch; ++q)
          if (Hvirt(kChannels * s + c, q) != 0.0) t.add(row, ntb + nv + q, -Hvirt(kChannels * s + c, q));
      }
    Vec rhs = Vec::Zero(n);
    rhs.head(ntb) = grav_tb;
    rhs.segment(ntb, nv) = grav_v;
    for (int s = 0; s < nws; ++s)
      for (int c = 0; c < kChannels; ++c) rhs[ntb + nv + kChannels * s + c] = -irr_channel(s, c);
    SparseMatrix kkt = t.build(n);
    auto lu = make_solver(SolverKind::Umfpack);
    try {
      lu->compute(kkt);
    } catch (const SimulationError&) {
      throw SimulationError("static equilibrium: the train–track–bridge system is singular (a vehicle "
                            "DOF without stiffness once the wheels are held by the rails?)");
    }
    Vec x;
    lu->solve(rhs, x);
    u_tb = x.head(ntb);
    u_v = x.segment(ntb, nv);
    for (int s = 0; s < nws; ++s) {
      wf[s].P[0] = x[ntb + nv + kChannels * s + 0];
      wf[s].P[1] = x[ntb + nv + kChannels * s + 1];
      wf[s].Fy[0] = wf[s].Fy[1] = 0.5 * x[ntb + nv + kChannels * s + 2];
      wf[s].Mz = 0;
      res.static_P[2 * s] = wf[s].P[0];
      res.static_P[2 * s + 1] = wf[s].P[1];
      res.static_contact_force += wf[s].P[0] + wf[s].P[1];
    }
    if (opt.contact == ContactModel::HertzCreep) {
      // Sink every vehicle rigidly by its wheels' mean Hertz compression δ0 = G·P^{2/3}, so the
      // Hertz springs carry the static loads without changing any suspension force.
      const double Gh = hertz_constant(opt.hertz.wheel_radius);
      for (int i = 0; i < nveh; ++i) {
        double sum = 0;
        int cnt = 0;
        for (int s = 0; s < nws; ++s)
          if (slots[s].vehicle == i)
            for (int k = 0; k < 2; ++k) {
              sum += Gh * std::pow(std::max(0.0, wf[s].P[k]), 2.0 / 3.0);
              ++cnt;
            }
        const double d0 = cnt ? sum / cnt : 0.0;
        const auto& names = train.vehicles[i].dof_names;
        for (size_t k = 0; k < names.size(); ++k)
          if (names[k].size() > 2 && names[k].compare(names[k].size() - 2, 2, ".z") == 0)
            u_v[vbase[i] + static_cast<int>(k)] -= d0;
      }
    }
  } else {
    for (auto& f : wf) f = WheelForces{{0, 0}, {0, 0}, 0};
  }

  res.static_track_state = u_tb;
  for (const auto& e : end_springs)  // force on the rail −K_end·[w, θ]: the continuation carries +
    res.static_rail_end_reaction += e.second(0) * u_tb[e.first] + e.second(1) * u_tb[e.first + 1];
  res.static_rail_end_reaction = -res.static_rail_end_reaction;

  // The wheelsets follow the rails: their velocities and accelerations are set to the material
  // derivatives of the rail-plus-irregularity motion at the contact points (see below).
  auto project = [&](bool all) {
      // The wheelsets on the modelled track follow the rails: their velocities and accelerations are set to the material
      // derivatives of the rail-plus-irregularity motion at the contact points, d/dt = ∂/∂t + V·∂/∂x.
      // Without this projection the index-3 constraint makes the trapezoidal rule's multipliers
      // (the wheel loads) drift into a growing (−1)ⁿ oscillation (Cardona & Géradin 1989).
      for (int s = 0; s < nws; ++s) {
        if (outside[s] && !all) continue;  // on the (massless, compliant) continuation: an ODE
        const auto& ws = *slots[s].ref;
        const int o = slots[s].base;
        double rate[3], accel[3];
        for (int c = 0; c < kChannels; ++c) {
          Functional d1, d2;
          if (c < 2) {
            d1.add(rail_derivative_at(tb, c, RailDirection::Vertical, xw[s], 1), 1.0);
            d2.add(rail_derivative_at(tb, c, RailDirection::Vertical, xw[s], 2), 1.0);
          } else {
            for (int r = 0; r < 2; ++r) {
              d1.add(rail_derivative_at(tb, r, RailDirection::Lateral, xw[s], 1), 0.5);
              d2.add(rail_derivative_at(tb, r, RailDirection::Lateral, xw[s], 2), 0.5);
            }
          }
          const Functional& g0 = G[kChannels * s + c];
          const auto& q = irs[s];
          const double ir1 = c == 0 ? q.slope[0] : c == 1 ? q.slope[1] : 0.5 * (q.slope[2] + q.slope[3]);
          const double ir2 = c == 0 ? q.curv[0] : c == 1 ? q.curv[1] : 0.5 * (q.curv[2] + q.curv[3]);
          rate[c] = g0.dot(v_tb) + V * d1.dot(u_tb) + V * ir1;
          accel[c] = g0.dot(acc_tb) + 2 * V * d1.dot(v_tb) + V * V * d2.dot(u_tb) + V * V * ir2;
        }
        v_v[o + ws.dof_z] = 0.5 * (rate[0] + rate[1]);
        v_v[o + ws.dof_roll] = (rate[0] - rate[1]) / (2 * ws.b0);
        v_v[o + ws.dof_y] = rate[2];
        acc_v[o + ws.dof_z] = 0.5 * (accel[0] + accel[1]);
        acc_v[o + ws.dof_roll] = (accel[0] - accel[1]) / (2 * ws.b0);
        acc_v[o + ws.dof_y] = accel[2];
      }
      };
  // At t = 0 the train moves at V over the irregularity: start every wheelset with the rate and
  // acceleration of the profile under it, so the first step has no velocity jump.
  if (opt.contact == ContactModel::Corresponding) project(true);

  // ---- recording
  const long nrec = steps / opt.record_every + 1;
  const int np = static_cast<int>(tb.probes.size());
  for (const auto& p : tb.probes) res.probe_names.push_back(p.name);
  res.time = Vec::Zero(nrec);
  res.probe_disp = Mat::Zero(nrec, np);
  res.probe_acc = Mat::Zero(nrec, np);
  res.carbody_acc_z = Mat::Zero(nrec, nveh);
  res.carbody_acc_y = Mat::Zero(nrec, nveh);
  res.wheel_P = Mat::Zero(nrec, 2 * nws);
  res.wheel_Q = Mat::Zero(nrec, 2 * nws);
  res.wheel_x = Mat::Zero(nrec, nws);
  std::vector<int> lost_since(2 * nws, -1);
  std::vector<double> lost_t(2 * nws, 0), lost_x(2 * nws, 0);
  long rec = 0;
  auto record = [&](double t) {
    res.time[rec] = t;
    for (int p = 0; p < np; ++p) {
      res.probe_disp(rec, p) = tb.probes[p].value(u_tb);
      res.probe_acc(rec, p) = tb.probes[p].value(acc_tb);
    }
    for (int i = 0; i < nveh; ++i) {
      const auto& vm = train.vehicles[i];
      if (vm.carbody_z >= 0) res.carbody_acc_z(rec, i) = acc_v[vbase[i] + vm.carbody_z];
      if (vm.carbody_y >= 0) res.carbody_acc_y(rec, i) = acc_v[vbase[i] + vm.carbody_y];
    }
    for (int s = 0; s < nws; ++s) {
      res.wheel_x(rec, s) = xw[s];
      for (int k = 0; k < 2; ++k) {
        res.wheel_P(rec, 2 * s + k) = wf[s].P[k];
        res.wheel_Q(rec, 2 * s + k) = wf[s].Fy[k];
      }
    }
    ++rec;
  };
  record(0.0);

  if (ida) {
    // ---- the same equations as one second-order system, contact forces as state forces, by IDA
    class System final : public LinearSystem {
     public:
      using Eval = std::function<void(double, const Vec&, const Vec&, Vec&)>;
      System(SparseMatrix m, SparseMatrix c, SparseMatrix k, Eval e)
          : LinearSystem(std::move(m), std::move(c), std::move(k)), eval_(std::move(e)) {}
      void force(double t, const Vec& u, const Vec& v, Vec& f) override { eval_(t, u, v, f); }
      bool force_depends_on_state() const override { return true; }

     private:
      Eval eval_;
    };
    auto block = [&](const SparseMatrix& a, auto getter) {
      TripletList t;
      for (int k = 0; k < a.outerSize(); ++k)
        for (SparseMatrix::InnerIterator it(a, k); it; ++it) t.add(it.row(), it.col(), it.value());
      for (int i = 0; i < nveh; ++i) {
        const Mat& d = getter(train.vehicles[i]);
        for (int r = 0; r < d.rows(); ++r)
          for (int c = 0; c < d.cols(); ++c) t.add(ntb + vbase[i] + r, ntb + vbase[i] + c, d(r, c));
      }
      return t.build(ntb + nv);
    };
    SparseMatrix Mall = block(tb.M, [](const VehicleModel& v) -> const Mat& { return v.M; });
    SparseMatrix Call = block(tb.C, [](const VehicleModel& v) -> const Mat& { return v.C; });
    SparseMatrix Kall = block(Ktb, [](const VehicleModel& v) -> const Mat& { return v.K; });
    // contact forces of the state (u, v) at time t, into wf
    auto contact = [&](double t, const Vec& u, const Vec& v) {
      place(ref0 + V * t);
      for (int s = 0; s < nws; ++s)
        if (outside[s]) {
          std::ostringstream m;
          m << "the IDA cross-check needs every wheel on the modelled track; wheelset " << s
            << " is at x = " << xw[s] << " m at t = " << t << " s";
          throw SimulationError(m.str());
        }
      for (int s = 0; s < nws; ++s) {
        const auto& ws = *slots[s].ref;
        const int o = ntb + slots[s].base;
        WheelsetContactState st;
        st.speed = V;
        for (int k = 0; k < 2; ++k) {
          const int p = kChannels * s + k;
          const double sg = k == 0 ? ws.b0 : -ws.b0;
          st.dz[k] = u[o + ws.dof_z] + sg * u[o + ws.dof_roll] - (G[p].dot(u) + irr_channel(s, k));
          st.dz_dot[k] = v[o + ws.dof_z] + sg * v[o + ws.dof_roll] - (G[p].dot(v) + irr_channel_rate(s, k));
        }
        const int p = kChannels * s + 2;
        st.dy = u[o + ws.dof_y] - (G[p].dot(u) + irr_channel(s, 2));
        st.dy_dot = v[o + ws.dof_y] - (G[p].dot(v) + irr_channel_rate(s, 2));
        if (ws.dof_yaw >= 0) {
          st.yaw = u[o + ws.dof_yaw];
          st.yaw_dot = v[o + ws.dof_yaw];
        }
        WheelsetContactForces out;
        hertz_creep_forces(opt.hertz, ws, st, out);
        wf[s] = WheelForces{{out.P[0], out.P[1]}, {out.Fy[0], out.Fy[1]}, out.Mz};
      }
    };
    Vec grav_all(ntb + nv);
    grav_all << grav_tb, grav_v;
    System sys(Mall, Call, Kall, [&](double t, const Vec& u, const Vec& v, Vec& f) {
      contact(t, u, v);
      f += grav_all;
      Vec ftb = Vec::Zero(ntb);
      track_load(ftb, wf);
      f.head(ntb) += ftb;
      vehicle_load(f, wf, ntb);
    });
    std::vector<double> times;
    for (long n = opt.record_every; n <= steps; n += opt.record_every) times.push_back(dt * n);
    Vec u0(ntb + nv), v0 = Vec::Zero(ntb + nv);
    u0 << u_tb, u_v;
    const auto t_ida = std::chrono::steady_clock::now();
    res.setup_seconds = std::chrono::duration<double>(t_ida - setup_start).count();
    integrate_ida(sys, *ida, 0.0, u0, v0, times, [&](int, double t, const Vec& u, const Vec& v, const Vec& a) {
      u_tb = u.head(ntb);
      acc_tb = a.head(ntb);
      acc_v = a.tail(nv);
      contact(t, u, v);
      record(t);
    });
    res.time.conservativeResize(rec);
    res.steps = steps;
    res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_ida).count();
    return res;
  }

  // ---- time loop
  Vec r_tb(ntb), u_free(ntb), u_vfree(nv), lam(nch), s_free_r(nch), s_free_w(nch),
      resid(nch), dlam(nch), load(ntb);
  Mat A(nch, nch);
  long iter_total = 0;
  const auto loop_start = std::chrono::steady_clock::now();
  res.setup_seconds = std::chrono::duration<double>(loop_start - setup_start).count();
  std::vector<WheelForces> wf_new(nws);
  // the vehicles' response to wheel forces f: u_v = u_v* + K̂_v⁻¹·(f on the wheelset DOFs)
  auto vehicle_response = [&](const std::vector<WheelForces>& f, Vec& uv) {
    Vec r = Vec::Zero(nv);
    vehicle_load(r, f, 0);
    uv = u_vfree;
    for (int i = 0; i < nveh; ++i) {
      const int o = vbase[i], nd = train.vehicles[i].size();
      uv.segment(o, nd) += kinv[i] * r.segment(o, nd);
    }
  };
  for (long n = 1; n <= steps; ++n) {
    const double t1 = dt * static_cast<double>(n);
    ref = ref0 + V * t1;
    place(ref);
    // predictors (no contact forces)
    r_tb = grav_tb + tb.M * (a0 * u_tb + a2 * v_tb + a3 * acc_tb) + tb.C * (a1 * u_tb + a4 * v_tb + a5 * acc_tb);
    solver->solve(r_tb, u_free);
    for (int i = 0; i < nveh; ++i) {
      const auto& vm = train.vehicles[i];
      const int o = vbase[i], nd = vm.size();
      const Vec ri = grav_v.segment(o, nd) +
                     vm.M * (a0 * u_v.segment(o, nd) + a2 * v_v.segment(o, nd) + a3 * acc_v.segment(o, nd)) +
                     vm.C * (a1 * u_v.segment(o, nd) + a4 * v_v.segment(o, nd) + a5 * acc_v.segment(o, nd));
      u_vfree.segment(o, nd) = kinv[i] * ri;
    }
    // track flexibility between the channels at the current positions
    A = Av;
    for (int p = 0; p < nch; ++p)
      for (int q = p; q < nch; ++q) {
        if (std::fabs(xw[p / kChannels] - xw[q / kChannels]) > opt.flexibility_window) continue;
        const double v = flex.between(G[p], G[q]);
        A(p, q) += v;
        if (q != p) A(q, p) += v;
      }
    A += Hvirt;
    Eigen::LDLT<Mat> Afac(A);
    // channel values with the current track response (u_cur) and the vehicles' (linear in λ)
    Vec u_cur = u_free;
    lam.setZero();
    for (auto& f : wf_new) f = WheelForces{{0, 0}, {0, 0}, 0};
    Vec uv_cur = u_vfree;
    int it = 0;
    double last_resid = 0;
    bool converged = false;
    // Outer loop: true track solves; inner: the channel problem with the windowed flexibility.
    for (it = 1; it <= opt.max_iterations; ++it) {
      // true channel values for the current λ
      for (int s = 0; s < nws; ++s)
        for (int c = 0; c < kChannels; ++c) {
          const int p = kChannels * s + c;
          s_free_w[p] = wheel_value(s, c, uv_cur);
          s_free_r[p] = G[p].dot(u_cur) + irr_channel(s, c) - Hvirt.row(p).dot(lam);
        }
      if (opt.contact == ContactModel::Corresponding) {
        resid = s_free_r - s_free_w;  // gap to close
        last_resid = resid.lpNorm<Eigen::Infinity>();
        if (last_resid <= opt.gap_tolerance && it > 1) {
          converged = true;
          break;
        }
        dlam = Afac.solve(resid);
        lam += dlam;
        for (int s = 0; s < nws; ++s) {
          wf_new[s].P[0] = lam[kChannels * s];
          wf_new[s].P[1] = lam[kChannels * s + 1];
          wf_new[s].Fy[0] = wf_new[s].Fy[1] = 0.5 * lam[kChannels * s + 2];
          wf_new[s].Mz = 0;
        }
      } else {
        // hertz-creep: Newton on R(λ) = λ − φ(kinematics(λ)) with the linear model around the
        // true values: kin(λ + Δ) ≈ kin(λ) + A·Δ, rates with a1 (Newmark).
        Vec s_w0 = s_free_w, s_r0 = s_free_r;
        Vec lam0 = lam;
        Vec dl = Vec::Zero(nch);
        double step_norm = 0;
        for (int inner = 0; inner < 30; ++inner) {
          const Vec ds = A * dl;  // change of (wheel − rail) per channel
          Vec R(nch);
          Mat J = Mat::Identity(nch, nch);
          for (int s = 0; s < nws; ++s) {
            const auto& ws = *slots[s].ref;
            const int o = slots[s].base;
            WheelsetContactState st;
            st.speed = V;
            for (int k = 0; k < 2; ++k) {
              const int p = kChannels * s + k;
              const double d_old = wheel_value(s, k, u_v) - (G[p].dot(u_tb) + irr_channel(s, k));
              const double rate_old = (v_v[o + ws.dof_z] + (k == 0 ? ws.b0 : -ws.b0) * v_v[o + ws.dof_roll]) -
                                      (G[p].dot(v_tb) + irr_channel_rate(s, k));
              const double acc_old = (acc_v[o + ws.dof_z] + (k == 0 ? ws.b0 : -ws.b0) * acc_v[o + ws.dof_roll]) -
                                     G[p].dot(acc_tb);
              st.dz[k] = s_w0[p] - s_r0[p] + ds[p];
              // Newmark rate of the relative displacement: a1·(d − d_n) − a4·ḋ_n − a5·d̈_n
              st.dz_dot[k] = a1 * (st.dz[k] - d_old) - a4 * rate_old - a5 * acc_old;
            }
            {
              const int p = kChannels * s + 2;
              const double d_old = u_v[o + ws.dof_y] - (G[p].dot(u_tb) + irr_channel(s, 2));
              const double rate_old = v_v[o + ws.dof_y] - (G[p].dot(v_tb) + irr_channel_rate(s, 2));
              const double acc_old = acc_v[o + ws.dof_y] - G[p].dot(acc_tb);
              st.dy = s_w0[p] - s_r0[p] + ds[p];
              st.dy_dot = a1 * (st.dy - d_old) - a4 * rate_old - a5 * acc_old;
            }
            if (ws.dof_yaw >= 0) {
              st.yaw = uv_cur[o + ws.dof_yaw];
              st.yaw_dot = a1 * (st.yaw - u_v[o + ws.dof_yaw]) - a4 * v_v[o + ws.dof_yaw] - a5 * acc_v[o + ws.dof_yaw];
            }
            WheelsetContactForces out;
            hertz_creep_forces(opt.hertz, ws, st, out);
            wf_new[s].P[0] = out.P[0];
            wf_new[s].P[1] = out.P[1];
            wf_new[s].Fy[0] = out.Fy[0];
            wf_new[s].Fy[1] = out.Fy[1];
            wf_new[s].Mz = out.Mz;
            const double phi[3] = {out.P[0], out.P[1], out.Fy[0] + out.Fy[1]};
            const double dphi[3] = {out.dP_ddz[0], out.dP_ddz[1], out.dFy_ddy + a1 * out.dFy_ddy_dot};
            for (int c = 0; c < kChannels; ++c) {
              const int p = kChannels * s + c;
              R[p] = lam0[p] + dl[p] - phi[c];
              for (int q = 0; q < nch; ++q) J(p, q) -= dphi[c] * A(p, q);
            }
          }
          const Vec step = J.partialPivLu().solve(-R);
          dl += step;
          step_norm = step.lpNorm<Eigen::Infinity>();
          if (step_norm <= opt.force_tolerance) break;
        }
        dlam = dl;
        lam = lam0 + dl;
        last_resid = dlam.lpNorm<Eigen::Infinity>();
        if (last_resid <= opt.force_tolerance && it > 1) {
          converged = true;
          break;
        }
      }
      // true responses for the new forces
      load.setZero();
      track_load(load, wf_new);
      solver->solve(r_tb + load, u_cur);
      vehicle_response(wf_new, uv_cur);
      if (!u_cur.allFinite() || !uv_cur.allFinite()) break;
    }
    iter_total += it;
    res.iterations_max = std::max(res.iterations_max, it);
    if (!converged || !u_cur.allFinite() || !uv_cur.allFinite()) {
      std::ostringstream s;
      s << "coupled step did not converge at t = " << t1 << " s (front wheelset at x = "
        << ref + front_rel << " m): channel residual " << last_resid << " after " << opt.max_iterations
        << " iterations" << (u_cur.allFinite() ? "" : "; the state became NaN");
      throw SimulationError(s.str());
    }
    res.residual_max = std::max(res.residual_max, last_resid);
    // Newmark update
    Vec acc_new = a0 * (u_cur - u_tb) - a2 * v_tb - a3 * acc_tb;
    v_tb += dt * ((1 - g) * acc_tb + g * acc_new);
    acc_tb = acc_new;
    u_tb = u_cur;
    Vec accv_new = a0 * (uv_cur - u_v) - a2 * v_v - a3 * acc_v;
    v_v += dt * ((1 - g) * acc_v + g * accv_new);
    acc_v = accv_new;
    u_v = uv_cur;
    wf = wf_new;
    if (opt.contact == ContactModel::Corresponding) project(false);
    // contact losses
    for (int s = 0; s < nws; ++s)
      for (int k = 0; k < 2; ++k) {
        const int w = 2 * s + k;
        const bool lost = wf[s].P[k] <= 0.0;
        if (lost && lost_since[w] < 0) {
          lost_since[w] = static_cast<int>(n);
          lost_t[w] = t1;
          lost_x[w] = xw[s];
        } else if (!lost && lost_since[w] >= 0) {
          res.contact_losses.push_back({lost_t[w], t1, lost_x[w], slots[s].vehicle, slots[s].wheelset, k});
          lost_since[w] = -1;
        }
      }
    if (n % opt.record_every == 0) record(t1);
  }
  for (int s = 0; s < nws; ++s)
    for (int k = 0; k < 2; ++k)
      if (lost_since[2 * s + k] >= 0)
        res.contact_losses.push_back({lost_t[2 * s + k], dt * steps, lost_x[2 * s + k], slots[s].vehicle, slots[s].wheelset, k});
  res.time.conservativeResize(rec);
  res.steps = steps;
  res.iterations_mean = steps > 0 ? static_cast<double>(iter_total) / steps : 0.0;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  return res;
}

}  // namespace tblad
