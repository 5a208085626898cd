// The track: layout, rail interpolation, the assembled track–bridge matrices (symmetry,
// positive definiteness, the units' independence), gravity, and the static rail deflection under a
// wheel against the beam on an elastic (Winkler) foundation (Hetényi 1946; Esveld, Modern Railway
// Track, §7.3): w(x) = P·β/(2k)·e^{−β|x|}(cos β|x| + sin β|x|), β = (k/(4EI))^{1/4}, k = k_pad/a.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <string>

#include "check.hpp"
#include "tblad/errors.hpp"
#include "tblad/linear_solver.hpp"
#include "tblad/plane_beam.hpp"
#include "tblad/track.hpp"

using namespace tblad;

namespace {

Vec solve(const SparseMatrix& a, const Vec& b) {
  auto s = make_solver(SolverKind::Cholmod);
  s->compute(a);
  Vec x;
  s->solve(b, x);
  return x;
}

bool factorises(const SparseMatrix& a) {
  try {
    make_solver(SolverKind::Cholmod)->compute(a);
    return true;
  } catch (const SimulationError&) {
    return false;
  }
}

double asymmetry(const SparseMatrix& a) {
  const SparseMatrix t = a.transpose();
  return (a - t).norm() / std::max(1e-300, a.norm());
}

// A simply supported single span: analytic mass-normalised modes, n = 1..nv vertical
// w = √(2/(mL)) sin(nπx/L), lateral v of the same form, torsion θ = √(2/(I_p L)) sin(nπx/L).
ModalBridge simple_span(double L, int nv) {
  const double m = 2.0e4, Ip = 2.0e5;  // kg/m, kg·m²/m
  const double f1v = 5.82, f1l = 4.64, f1t = 12.0;
  const int ns = 271;
  ModalBridge b;
  b.x = Vec::LinSpaced(ns, 0.0, L);
  struct Mode { double f; int kind, n; };
  std::vector<Mode> modes;
  for (int n = 1; n <= nv; ++n) {
    modes.push_back({f1v * n * n, 0, n});
    modes.push_back({f1l * n * n, 1, n});
    modes.push_back({f1t * n, 2, n});
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& p, const Mode& q) { return p.f < q.f; });
  const int nm = static_cast<int>(modes.size());
  b.frequencies_hz.resize(nm);
  b.damping_ratios = Vec::Constant(nm, 0.02);
  b.w = b.v = b.theta = b.w_slope = b.v_slope = Mat::Zero(ns, nm);
  for (int j = 0; j < nm; ++j) {
    const auto& md = modes[j];
    b.frequencies_hz[j] = md.f;
    b.kinds.push_back(md.kind == 0 ? "vertical" : md.kind == 1 ? "lateral" : "torsional");
    const double kx = md.n * M_PI / L;
    for (int i = 0; i < ns; ++i) {
      const double s = std::sin(kx * b.x[i]), c = std::cos(kx * b.x[i]);
      if (md.kind == 0) {
        b.w(i, j) = std::sqrt(2 / (m * L)) * s;
        b.w_slope(i, j) = std::sqrt(2 / (m * L)) * kx * c;
      } else if (md.kind == 1) {
        b.v(i, j) = std::sqrt(2 / (m * L)) * s;
        b.v_slope(i, j) = std::sqrt(2 / (m * L)) * kx * c;
      } else {
        b.theta(i, j) = std::sqrt(2 / (Ip * L)) * s;
      }
    }
  }
  return b;
}

// The case study's 3 × 27 m continuous girder as a test bridge (the bridge developer's calibrated
// model replaces it): the continuous beam's modes from a Hermite FE eigen-analysis (vertical first
// frequency 5.82 Hz, the lateral ones scaled to 4.64 Hz), torsion per span as sines from 12 Hz.
ModalBridge three_spans(int per_family) {
  const double m = 2.0e4, Ip = 2.0e5, L = 27.0;
  PlaneBeamSpec ps;
  ps.spans = {L, L, L};
  ps.mass = m;
  ps.EI = std::pow(2 * M_PI * 5.82, 2) * m * std::pow(L / M_PI, 4);  // f1 of the continuous beam = that of one span
  ps.element_length = 0.5;
  PlaneBeam beam(ps);
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat> eig(Mat(beam.stiffness()), Mat(beam.mass()));
  const int nn = static_cast<int>(beam.nodes().size());
  std::vector<int> node_dof(2 * nn, -1);
  {  // recover the node → DOF map from element DOF lists
    for (int e = 0; e + 1 < nn; ++e)
      for (int a = 0; a < 4; ++a) node_dof[2 * e + a] = beam.element_dofs(e)[a];
  }
  const int nt = per_family;  // torsion modes: the first per span, then the second …
  const int nm = 2 * per_family + nt;
  ModalBridge b;
  b.x.resize(nn);
  for (int i = 0; i < nn; ++i) b.x[i] = beam.nodes()[i];
  b.frequencies_hz.resize(nm);
  b.damping_ratios = Vec::Constant(nm, 0.02);
  b.w = b.v = b.theta = b.w_slope = b.v_slope = Mat::Zero(nn, nm);
  int j = 0;
  for (int fam = 0; fam < 2; ++fam)
    for (int k = 0; k < per_family; ++k, ++j) {
      const double scale = fam == 0 ? 1.0 : 4.64 / 5.82;
      b.frequencies_hz[j] = std::sqrt(eig.eigenvalues()[k]) / (2 * M_PI) * scale;
      b.kinds.push_back(fam == 0 ? "vertical" : "lateral");
      for (int i = 0; i < nn; ++i) {
        const double w = node_dof[2 * i] >= 0 ? eig.eigenvectors()(node_dof[2 * i], k) : 0.0;
        const double t = eig.eigenvectors()(node_dof[2 * i + 1], k);
        (fam == 0 ? b.w : b.v)(i, j) = w;
        (fam == 0 ? b.w_slope : b.v_slope)(i, j) = t;
      }
    }
  for (int k = 0; k < nt; ++k, ++j) {
    const int span = k % 3, n = k / 3 + 1;
    b.frequencies_hz[j] = 12.0 * n;
    b.kinds.push_back("torsional");
    for (int i = 0; i < nn; ++i) {
      const double s = b.x[i] - span * L;
      if (s >= 0 && s <= L) b.theta(i, j) = std::sqrt(2 / (Ip * L)) * std::sin(n * M_PI * s / L);
    }
  }
  // ascending frequencies
  std::vector<int> order(nm);
  for (int i = 0; i < nm; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int p, int q) { return b.frequencies_hz[p] < b.frequencies_hz[q]; });
  ModalBridge s = b;
  s.kinds.clear();
  for (int i = 0; i < nm; ++i) {
    s.frequencies_hz[i] = b.frequencies_hz[order[i]];
    s.kinds.push_back(b.kinds[order[i]]);
    s.w.col(i) = b.w.col(order[i]);
    s.v.col(i) = b.v.col(order[i]);
    s.theta.col(i) = b.theta.col(order[i]);
    s.w_slope.col(i) = b.w_slope.col(order[i]);
    s.v_slope.col(i) = b.v_slope.col(order[i]);
  }
  return s;
}

TrackSpec case_spec(TrackType type) {
  TrackSpec s;
  s.type = type;
  s.spans = {27.0, 27.0, 27.0};
  return s;
}

int count(const TrackBridgeModel& m, const std::string& kind, const std::string& below = "") {
  int n = 0;
  for (const auto& c : m.connections)
    if (c.kind == kind && (below.empty() || c.below == below)) ++n;
  return n;
}

int dof_count(const TrackBridgeModel& m, const std::string& part) {
  for (const auto& [name, n] : m.dof_counts)
    if (name == part) return n;
  return -1;
}

}  // namespace

// Layout of the case study: 4 units per 27 m span with 0.5 m gaps and 0.25 m margins,
// the pattern continued on the 30 m approaches, 10 fasteners per unit at 0.3125 + 0.625k.
TEST(ladder_layout_of_the_case_study) {
  const ModalBridge br = three_spans(6);
  const TrackBridgeModel m = build_track(case_spec(TrackType::Ladder), &br);
  CHECK_NEAR(m.x_begin, -30.0, 1e-12);
  CHECK_NEAR(m.x_end, 111.0, 1e-12);
  int on_bridge = 0;
  for (const auto& s : m.sleepers) on_bridge += s.on_bridge;
  CHECK(on_bridge == 12);
  CHECK(m.sleepers.size() == 20u);  // 4 whole slots of 6.75 m fit in each 30 m approach
  CHECK_NEAR(m.sleepers[4].x_begin, 0.25, 1e-12);
  CHECK_NEAR(m.sleepers[5].x_begin, 7.0, 1e-12);
  CHECK_NEAR(m.sleepers[3].x_begin, -6.5, 1e-12);
  CHECK_NEAR(m.sleepers[0].x_begin, -26.75, 1e-12);
  // bays: 0.625 on a unit, 1.125 across a gap
  std::set<long> bays;
  for (size_t i = 1; i < m.fastener_x.size(); ++i) bays.insert(std::lround((m.fastener_x[i] - m.fastener_x[i - 1]) * 1e4));
  CHECK(bays == (std::set<long>{6250, 11250}));
  // the partial slots at the track ends: rails fastened to the ground at the virtual unit's
  // fasteners (4 per end: −27.5625 … −29.4375 and 108.5625 … 110.4375)
  CHECK_NEAR(m.fastener_x.front(), -29.4375, 1e-12);
  CHECK_NEAR(m.fastener_x.back(), 110.4375, 1e-12);
  CHECK(m.fastener_x.size() == 20u * 10u + 8u);
  CHECK(count(m, "isolator.vertical") == 20 * 10);
  CHECK(count(m, "isolator.vertical", "deck") == 12 * 10);
  CHECK(count(m, "isolator.shear") == 20 * 10);
  CHECK(count(m, "buffer.lateral") == 20 * 2);
  CHECK(count(m, "pad.vertical", "sleeper") == 2 * 200);
  CHECK(count(m, "pad.vertical", "ground") == 2 * 8);
  // at least 2 rail elements per bay, nodes at every fastener
  for (double x : m.fastener_x)
    CHECK((std::binary_search(m.rail_nodes.begin(), m.rail_nodes.end(), x) ||
          std::fabs(*std::lower_bound(m.rail_nodes.begin(), m.rail_nodes.end(), x - 1e-9) - x) < 1e-9));
  for (size_t i = 1; i < m.rail_nodes.size(); ++i) CHECK(m.rail_nodes[i] - m.rail_nodes[i - 1] <= 0.3125 + 1e-12);
}

// The case study's DOF counts and assembly time, ladder and slab (3 × 27 m, 30 m approaches).
TEST(case_study_sizes_and_assembly_time) {
  const ModalBridge br = three_spans(6);
  for (TrackType type : {TrackType::Ladder, TrackType::Slab}) {
    const TrackBridgeModel m = build_track(case_spec(type), &br);
    std::printf("  %s: rails %d, sleepers %d, modes %d, total %d DOFs; nnz(K) %ld; %zu connections; assembled in %.1f ms\n",
                m.track_type.c_str(), dof_count(m, "rails"), dof_count(m, "sleepers"), dof_count(m, "modes"), m.ndof,
                static_cast<long>(m.K.nonZeros()), m.connections.size(), 1e3 * m.assembly_seconds);
    CHECK(dof_count(m, "rails") + dof_count(m, "sleepers") + dof_count(m, "modes") == m.ndof);
    CHECK(m.first_modal_dof == m.ndof - br.modes());
    CHECK(dof_count(m, "modes") == 18);
    // rails: 4 beams × 2 DOFs × nodes
    CHECK(dof_count(m, "rails") == 8 * static_cast<int>(m.rail_nodes.size()));
    if (type == TrackType::Ladder) CHECK(dof_count(m, "sleepers") == 20 * (4 * 21 + 2));
    else CHECK(dof_count(m, "sleepers") == 0);
    CHECK((m.assembly_seconds > 0.0 && m.assembly_seconds < 5.0));
  }
}

// Symmetric M, C, K; K and K + M positive definite once supported (CHOLMOD Cholesky succeeds);
// M positive definite.
TEST(matrices_symmetric_and_positive_definite) {
  const ModalBridge br = three_spans(6);
  for (TrackType type : {TrackType::Ladder, TrackType::Slab}) {
    for (const ModalBridge* b : {&br, static_cast<const ModalBridge*>(nullptr)}) {
      const TrackBridgeModel m = build_track(case_spec(type), b);
      CHECK((m.M.rows() == m.ndof && m.K.cols() == m.ndof && m.gravity.size() == m.ndof));
      CHECK(asymmetry(m.M) == 0.0);  // exactly: see add_outer_symmetric in track.cpp
      CHECK(asymmetry(m.C) == 0.0);
      CHECK(asymmetry(m.K) == 0.0);
      CHECK(factorises(m.K));
      CHECK(factorises(SparseMatrix(m.K + m.M)));
      CHECK(factorises(m.M));
    }
  }
  // the modal block: identity mass, ω² stiffness, 2ξω damping
  const TrackBridgeModel m = build_track(case_spec(TrackType::Slab), &br);
  for (int j = 0; j < br.modes(); ++j) {
    const int d = m.first_modal_dof + j;
    const double w = 2 * M_PI * br.frequencies_hz[j];
    CHECK_NEAR(m.M.coeff(d, d), 1.0, 1e-14);
    CHECK_REL(m.C.coeff(d, d) - [&] {  // connection damping adds on top of the modal 2ξω
      double s = 0;
      for (const auto& c : m.connections)
        for (size_t i = 0; i < c.dofs.size(); ++i)
          if (c.dofs[i] == d) s += c.c * c.g[i] * c.g[i];
      return s;
    }(), 2 * 0.02 * w, 1e-9);
  }
}

// Hermite interpolation along the rails reproduces a cubic exactly and is a partition of unity;
// outside the modelled track the rail is rigid (no DOFs).
TEST(rail_at_interpolates_with_hermite_shapes) {
  const TrackBridgeModel m = build_track(case_spec(TrackType::Slab), nullptr);
  Vec u = Vec::Zero(m.ndof);
  auto p = [](double x) { return 1e-3 * (0.3 + 0.02 * x - 1e-3 * x * x + 2e-5 * x * x * x); };
  auto dp = [](double x) { return 1e-3 * (0.02 - 2e-3 * x + 6e-5 * x * x); };
  for (size_t i = 0; i < m.rail_nodes.size(); ++i) {
    u[m.rail_dofs[1][1][2 * i]] = p(m.rail_nodes[i]);
    u[m.rail_dofs[1][1][2 * i + 1]] = dp(m.rail_nodes[i]);
  }
  double worst = 0;
  for (double x = m.x_begin; x <= m.x_end; x += 0.0371) {
    const PointInterpolation q = m.rail_at(1, RailDirection::Lateral, x);
    worst = std::max(worst, std::fabs(gather(q, u) - p(x)));
    double sum_w = 0;  // Σ of the translation weights = 1
    for (int i = 0; i < q.n; ++i)
      if ((q.dofs[i] - m.rail_dofs[1][1][0]) % 2 == 0) sum_w += q.weights[i];
    CHECK_NEAR(sum_w, 1.0, 1e-12);
  }
  CHECK(worst < 1e-15);
  CHECK((gather(m.rail_at(1, RailDirection::Lateral, m.x_end), u) == p(m.x_end) || std::fabs(gather(m.rail_at(1, RailDirection::Lateral, m.x_end), u) - p(m.x_end)) < 1e-16));
  CHECK(m.rail_at(0, RailDirection::Vertical, m.x_begin - 0.01).n == 0);
  CHECK(m.rail_at(0, RailDirection::Vertical, m.x_end + 0.01).n == 0);
  // at a node: weight 1 on that node's w
  const PointInterpolation q = m.rail_at(0, RailDirection::Vertical, m.rail_nodes[17]);
  CHECK((q.n == 1 && q.dofs[0] == m.rail_dofs[0][0][34] && q.weights[0] == 1.0));
  CHECK_THROWS(m.rail_at(2, RailDirection::Vertical, 0.0), InputError);
  // speed: a wheel per step reads a rail in well under a microsecond
  const auto t0 = std::chrono::steady_clock::now();
  double acc = 0;
  const int n = 1000000;
  for (int i = 0; i < n; ++i) acc += m.rail_at(i & 1, RailDirection::Vertical, -29.0 + 1e-4 * i).weights[0];
  const double ns = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n * 1e9;
  std::printf("  rail_at: %.0f ns per call (%zu nodes), checksum %.3f\n", ns, m.rail_nodes.size(), acc);
  CHECK(ns < 2000.0);
}

// The connections couple the deck's modes at the track's eccentric position (Eq. 9–12):
// an isolator's g holds −vertical_at(x, e ± b_r), a shear spring's −lateral_at(x, h_s).
TEST(connections_use_the_eccentric_deck_rows) {
  const ModalBridge br = simple_span(27.0, 4);
  TrackSpec s;
  s.spans = {27.0};
  const TrackBridgeModel m = build_track(s, &br);
  int checked = 0;
  for (const auto& c : m.connections) {
    if (c.below != "deck") continue;
    Eigen::RowVectorXd expect;
    if (c.kind == "isolator.vertical") expect = -br.vertical_at(c.x, 2.05 + (c.rail == 0 ? 0.7465 : -0.7465));
    else expect = -br.lateral_at(c.x, 1.25);
    Eigen::RowVectorXd got = Eigen::RowVectorXd::Zero(br.modes());
    for (size_t i = 0; i < c.dofs.size(); ++i)
      if (c.dofs[i] >= m.first_modal_dof) got[c.dofs[i] - m.first_modal_dof] = c.g[i];
    CHECK((got - expect).norm() <= 1e-14 * expect.norm());
    ++checked;
  }
  CHECK(checked == 4 * (10 + 10 + 2));
  // probes
  {
    const Probe& d = m.probe("deck.vertical.span1");
    const Eigen::RowVectorXd row = br.vertical_at(13.5, 2.05);
    double e = 0;
    for (size_t i = 0; i < d.dofs.size(); ++i) e += std::fabs(d.weights[i] - row[d.dofs[i] - m.first_modal_dof]);
    CHECK((e < 1e-15 && d.dofs.size() == static_cast<size_t>((row.array() != 0.0).count())));
  }
  const Probe& g = m.probe("girder.vertical.span1");
  Eigen::RowVectorXd w = br.w_at(13.5);
  double err = 0;
  for (size_t i = 0; i < g.dofs.size(); ++i) err += std::fabs(g.weights[i] - w[g.dofs[i] - m.first_modal_dof]);
  CHECK(err < 1e-15);
  for (const char* name : {"deck.vertical.span1", "deck.lateral.span1", "girder.vertical.span1", "sleeper.vertical.span1",
                           "sleeper.lateral.span1", "rail.vertical.left.span1", "rail.lateral.left.span1"})
    CHECK(m.probe(name).name == name);
  CHECK(m.probes.size() == 7u);
  CHECK_THROWS(m.probe("deck.vertical.span2"), InputError);
  const TrackBridgeModel slab = build_track([] { TrackSpec t; t.type = TrackType::Slab; t.spans = {27.0}; return t; }(), &br);
  CHECK(slab.probes.size() == 5u);
  CHECK_THROWS(slab.probe("sleeper.vertical.span1"), InputError);
}

// Gravity: −g·M·r sums to the track's weight over the vertical translations; in static equilibrium
// the deck and ground connections carry it all.
TEST(gravity_is_the_track_weight_and_is_carried) {
  for (TrackType type : {TrackType::Ladder, TrackType::Slab}) {
    const TrackBridgeModel m = build_track(case_spec(type), nullptr);
    const double mass = 2 * 60.64 * (m.x_end - m.x_begin) + 2800.0 * m.sleepers.size();
    double fz = 0;
    for (int r = 0; r < 2; ++r)
      for (size_t i = 0; i < m.rail_nodes.size(); ++i) fz += m.gravity[m.rail_dofs[r][0][2 * i]];
    for (const auto& s : m.sleepers)
      for (int b = 0; b < 2; ++b)
        for (size_t i = 0; i < s.beam_nodes.size(); ++i) fz += m.gravity[s.beam_dofs[b][2 * i]];
    CHECK_REL(fz, -9.81 * mass, 1e-12);
    const Vec u = solve(m.K, m.gravity);
    double carried = 0;
    const Vec v = Vec::Zero(m.ndof);
    for (const auto& c : m.connections)
      if ((c.kind == "pad.vertical" || c.kind == "isolator.vertical") && c.below != "sleeper") carried += c.force(u, v);
    CHECK_REL(carried, -9.81 * mass, 1e-9);  // force on the ground = +force: −weight, compression
  }
}

namespace {
struct Winkler {
  double beta, k, EI, P;
  double w(double x) const {  // downward positive, m
    const double s = beta * std::fabs(x);
    return P * beta / (2 * k) * std::exp(-s) * (std::cos(s) + std::sin(s));
  }
};

struct WheelOnSlab {
  double w_max;      // deflection under the load (m, down)
  double pad_max;    // largest pad compression force (N)
  double pad_ref;    // Winkler's k·a·w(x_pad − x0) at that pad (N)
  double pad_sum;    // sum of pad forces (N, compression)
  double max_err;    // max |w − w_Winkler| over ±5 m (m)
};

WheelOnSlab wheel_on_slab(double P, double x0, double spacing_factor, double element_length, const Winkler& ref) {
  TrackSpec s;
  s.type = TrackType::Slab;
  s.spans = {27.0};
  s.fastener.spacing = 0.625 * spacing_factor;
  s.fastener.vertical.k = 60e6 * spacing_factor;  // the same k = k_pad/a
  s.rail.element_length = element_length;
  const TrackBridgeModel m = build_track(s, nullptr);
  Vec f = Vec::Zero(m.ndof);
  scatter(m.rail_at(0, RailDirection::Vertical, x0), -P, f);
  const Vec u = solve(m.K, f);
  WheelOnSlab out{};
  out.w_max = -gather(m.rail_at(0, RailDirection::Vertical, x0), u);
  const Vec v = Vec::Zero(m.ndof);
  for (const auto& c : m.connections)
    if (c.kind == "pad.vertical" && c.rail == 0) {
      if (-c.force(u, v) > out.pad_max) {
        out.pad_max = -c.force(u, v);
        out.pad_ref = ref.k * s.fastener.spacing * ref.w(c.x - x0);
      }
      out.pad_sum += -c.force(u, v);
    }
  for (double x = x0 - 5; x <= x0 + 5; x += 0.01)
    out.max_err = std::max(out.max_err, std::fabs(-gather(m.rail_at(0, RailDirection::Vertical, x), u) - ref.w(x - x0)));
  return out;
}
}  // namespace

// One 70 kN wheel on the slab track on rigid ground against Winkler. The Hermite elements are exact
// for a statically loaded beam on point springs (the solution is cubic between nodes), so the
// difference is the discrete-support effect alone; βa = 0.86 here, beyond Timoshenko's π/4 limit of
// the continuous approximation, so a few % are expected. With 8× denser, 8× softer pads (same k)
// the discrete model must converge to Winkler (βa = 0.11: < 0.5 %).
TEST(wheel_load_on_rigid_ground_against_winkler) {
  const double P = 70e3, a = 0.625;
  Winkler ref;
  ref.k = 60e6 / a;
  ref.EI = 2.06e11 * 3.217e-5;
  ref.beta = std::pow(ref.k / (4 * ref.EI), 0.25);
  ref.P = P;
  const double w0 = ref.w(0), pad_ref = ref.k * a * w0;  // Winkler: P·β/(2k), and the pad over the load k·a·w(0)
  const double x_above = 0.3125 + 21 * a, x_mid = x_above + 0.5 * a;  // above a fastener (13.4375) / mid-bay
  const WheelOnSlab above = wheel_on_slab(P, x_above, 1.0, 0.3125, ref);
  const WheelOnSlab mid = wheel_on_slab(P, x_mid, 1.0, 0.3125, ref);
  std::printf("  beta = %.4f 1/m, beta*a = %.3f; Winkler w(0) = %.4f mm, pad force k*a*w(0) = %.2f kN\n", ref.beta,
              ref.beta * a, 1e3 * w0, 1e-3 * pad_ref);
  std::printf("  above a fastener: w = %.4f mm (%+.2f %%), max pad %.2f kN (%+.2f %% of k*a*w(0)), max |w - Winkler| %.4f mm\n",
              1e3 * above.w_max, 100 * (above.w_max / w0 - 1), 1e-3 * above.pad_max, 100 * (above.pad_max / pad_ref - 1),
              1e3 * above.max_err);
  std::printf("  mid-bay:          w = %.4f mm (%+.2f %%), max pad %.2f kN (%+.2f %% of k*a*w(a/2) = %.2f kN), max |w - Winkler| %.4f mm\n",
              1e3 * mid.w_max, 100 * (mid.w_max / w0 - 1), 1e-3 * mid.pad_max, 100 * (mid.pad_max / mid.pad_ref - 1),
              1e-3 * mid.pad_ref, 1e3 * mid.max_err);
  // equilibrium: the pads of the loaded rail carry the wheel
  CHECK_REL(above.pad_sum, P, 1e-9);
  CHECK_REL(mid.pad_sum, P, 1e-9);
  // the discrete support's effect, bounded: deflection and pad force within 3 % of Winkler's (at the
  // pad's own position: a load mid-bay shares itself between two pads). The deflection's effect is
  // computed exactly in tests/python/test_discrete_support.py (an infinite beam on point springs by
  // Poisson summation, equal to this model to 3e-14): -0.537 % above a fastener, +0.979 % mid-bay;
  // 3 % is an envelope of it (and of the pad force's, which has no such reference here), a guard
  // that the discrete support is what differs, not a measure of it
  CHECK_REL(above.w_max, w0, 0.03);
  CHECK_REL(mid.w_max, w0, 0.03);
  CHECK_REL(above.pad_max, pad_ref, 0.03);
  CHECK_REL(mid.pad_max, mid.pad_ref, 0.03);
  CHECK(above.pad_max > mid.pad_max);  // the largest pad force: the wheel right above a fastener
  CHECK(mid.w_max > above.w_max);  // a load mid-bay deflects more than one above a support
  // Hermite exactness: a 4× finer rail mesh changes nothing at the nodes
  const WheelOnSlab fine = wheel_on_slab(P, x_above, 1.0, 0.3125 / 4, ref);
  CHECK_REL(fine.w_max, above.w_max, 1e-9);
  CHECK_REL(fine.pad_max, above.pad_max, 1e-9);
  // towards continuous support: 8× denser pads, same k
  const WheelOnSlab dense = wheel_on_slab(P, 0.625 / 16 + 172 * 0.625 / 8, 1.0 / 8, 0.625 / 16, ref);
  std::printf("  8x denser pads: w = %.4f mm (%+.3f %%), max |w - Winkler| %.2e mm\n", 1e3 * dense.w_max,
              100 * (dense.w_max / w0 - 1), 1e3 * dense.max_err);
  CHECK_REL(dense.w_max, w0, 0.005);
  CHECK(dense.max_err < 0.005 * w0);
}

// The ladder on rigid ground under one wheel: the isolators of all units carry the load, most of it
// the loaded unit's. The beams of a unit are independent in vertical bending (the frame carries only
// Y and φ), so one beam with its rail takes the wheel: estimate as a composite beam on an elastic
// foundation, EI = EI_rail + EI_beam on the beam's isolators smeared over their pitch
// (k = 17.8 MN/m / 1.25 m), w = P·β/(2k); the unit's finite length (≈ 4.4/β), the gaps and the pads'
// own compliance make it an estimate: 15 %.
TEST(wheel_load_on_a_ladder_unit) {
  TrackSpec s;
  s.spans = {27.0};
  const TrackBridgeModel m = build_track(s, nullptr);
  const double P = 70e3;
  const int u0 = 6;  // a unit on the (rigid) deck region
  const double x0 = m.sleepers[u0].x_begin + 0.3125 + 4 * 0.625;  // a fastener near the unit's middle
  Vec f = Vec::Zero(m.ndof);
  scatter(m.rail_at(0, RailDirection::Vertical, x0), -P, f);
  const Vec u = solve(m.K, f);
  const Vec v = Vec::Zero(m.ndof);
  double total = 0, on_unit = 0, pad_max = 0;
  for (const auto& c : m.connections) {
    if (c.kind == "isolator.vertical" || (c.kind == "pad.vertical" && c.below == "ground")) {
      total += -c.force(u, v);
      if (c.unit == u0) on_unit += -c.force(u, v);
    }
    if (c.kind == "pad.vertical" && c.rail == 0) pad_max = std::max(pad_max, -c.force(u, v));
  }
  const double w_rail = -gather(m.rail_at(0, RailDirection::Vertical, x0), u);
  const double w_beam = -gather(m.sleeper_vertical_at(u0, 0, x0), u);
  std::printf("  ladder: rail %.3f mm, beam %.3f mm under the wheel; max pad %.1f kN; loaded unit carries %.1f %%\n",
              1e3 * w_rail, 1e3 * w_beam, 1e-3 * pad_max, 100 * on_unit / total);
  CHECK_REL(total, P, 1e-9);
  CHECK(on_unit > 0.5 * P);
  const double EI = 2.06e11 * 3.217e-5 + 3.6e10 * 0.58 * std::pow(0.165, 3) / 12, k = 17.8e6 / 1.25;
  const double beta = std::pow(k / (4 * EI), 0.25), w_est = P * beta / (2 * k);
  std::printf("  composite beam on isolators: beta = %.3f 1/m, w = %.3f mm; beam/estimate = %.3f\n", beta, 1e3 * w_est,
              w_beam / w_est);
  CHECK_REL(w_beam, w_est, 0.15);
  CHECK(w_rail > w_beam);
}

namespace {
int unit_of(const TrackBridgeModel& m, int dof) {
  for (int u = 0; u < static_cast<int>(m.sleepers.size()); ++u)
    if (dof >= m.sleepers[u].first_dof && dof < m.sleepers[u].end_dof) return u;
  return -1;
}
}  // namespace

// The ladder units are not connected to each other (paper §2): no entry of K, C or M couples two
// units; a load on one unit reaches its neighbour only through the rails (on rigid ground, with the
// rails' bending stiffness taken out of K, the neighbour does not move at all; on a bridge the deck
// is the other path).
TEST(ladder_units_couple_only_through_the_rails) {
  const ModalBridge br = simple_span(27.0, 3);
  TrackSpec s;
  s.spans = {27.0};
  {
    const TrackBridgeModel m = build_track(s, &br);
    int cross = 0, within = 0;
    for (const SparseMatrix* a : {&m.K, &m.C, &m.M})
      for (int j = 0; j < a->outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(*a, j); it; ++it) {
          const int ua = unit_of(m, it.row()), ub = unit_of(m, it.col());
          if (ua >= 0 && ub >= 0) (ua != ub ? cross : within) += 1;
        }
    CHECK(cross == 0);
    CHECK(within > 0);
  }
  const TrackBridgeModel m = build_track(s, nullptr);
  // the rails' bending stiffness, reassembled from the mesh
  TripletList kr;
  for (int r = 0; r < 2; ++r)
    for (int d = 0; d < 2; ++d)
      for (size_t e = 0; e + 1 < m.rail_nodes.size(); ++e) {
        const auto& dofs = m.rail_dofs[r][d];
        const std::vector<int> ed{dofs[2 * e], dofs[2 * e + 1], dofs[2 * e + 2], dofs[2 * e + 3]};
        kr.add_block(plane_beam_stiffness(2.06e11 * (d == 0 ? 3.217e-5 : 5.24e-6), m.rail_nodes[e + 1] - m.rail_nodes[e]), ed);
      }
  // K − K_rails leaves round-off (~1e-16 of the rails' 1e10 N/m entries) where the rails were: prune it
  const SparseMatrix k_no_rail = SparseMatrix(m.K - kr.build(m.ndof)).pruned(1.0, 1e-3);
  const int ua = 6, ub = 7;  // neighbours
  const SleeperUnit& A = m.sleepers[ua];
  const SleeperUnit& B = m.sleepers[ub];
  Vec f = Vec::Zero(m.ndof);
  scatter(m.sleeper_vertical_at(ua, 0, A.x_centre), -1e4, f);
  scatter(m.sleeper_lateral_at(ua, A.x_centre + 1.0), 1e4, f);
  auto motion = [&](const Vec& u, const SleeperUnit& su) {
    double x = 0;
    for (int d = su.first_dof; d < su.end_dof; ++d) x = std::max(x, std::fabs(u[d]));
    return x;
  };
  const Vec u_full = solve(m.K, f);
  // without the rails' bending the rail DOFs between fasteners (and the rails' rotations) carry no
  // stiffness at all: drop the DOFs with an empty diagonal and solve for the rest
  std::vector<int> keep, where(m.ndof, -1);
  for (int d = 0; d < m.ndof; ++d)
    if (k_no_rail.coeff(d, d) > 0) {
      where[d] = static_cast<int>(keep.size());
      keep.push_back(d);
    }
  TripletList kt;
  for (int j = 0; j < k_no_rail.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(k_no_rail, j); it; ++it)
      if (where[it.row()] >= 0 && where[it.col()] >= 0) kt.add(where[it.row()], where[it.col()], it.value());
  Vec fr(keep.size());
  for (size_t i = 0; i < keep.size(); ++i) fr[i] = f[keep[i]];
  const Vec ur = solve(kt.build(static_cast<int>(keep.size())), fr);
  Vec u_cut = Vec::Zero(m.ndof);
  for (size_t i = 0; i < keep.size(); ++i) u_cut[keep[i]] = ur[i];
  std::printf("  neighbour / loaded unit motion: with the rails %.3e, without the rails' bending %.3e\n",
              motion(u_full, B) / motion(u_full, A), motion(u_cut, B) / motion(u_cut, A));
  CHECK(motion(u_full, B) > 1e-3 * motion(u_full, A));
  CHECK(motion(u_cut, A) > 0);
  CHECK(motion(u_cut, B) == 0.0);
}

// Bad input names its field.
TEST(explicit_slab_phase_and_single_parameter_springs) {
  // A slab's explicit first fastener (0.2 m from the deck's start) phases every fastener: x = 0.2 +
  // k·0.625 over the whole track, one of them at 0.2 itself. A ladder's isolator in shear with a
  // stiffness and no damper is still connected (as many as with both); transverse buffers with
  // neither are not.
  TrackSpec slab;
  slab.type = TrackType::Slab;
  slab.spans = {27.0};
  slab.slab.first_fastener = 0.2;
  const TrackBridgeModel ms = build_track(slab, nullptr);
  bool at_phase = false;
  for (double x : ms.fastener_x) {
    const double k = (x - 0.2) / 0.625;
    CHECK_NEAR(k, std::round(k), 1e-9);
    at_phase = at_phase || std::fabs(x - 0.2) < 1e-12;
  }
  CHECK(at_phase);
  CHECK(ms.fastener_x.size() > 100u);
  TrackSpec lad;
  lad.spans = {27.0};
  const int shear = count(build_track(lad, nullptr), "isolator.shear");
  CHECK(shear > 0);
  TrackSpec t = lad;
  t.ladder.isolator_shear.c = 0.0;
  t.ladder.transverse_buffer.k = 0.0;
  t.ladder.transverse_buffer.c = 0.0;
  const TrackBridgeModel m = build_track(t, nullptr);
  CHECK(count(m, "isolator.shear") == shear);
  CHECK(count(m, "buffer.lateral") == 0);
}

TEST(a_unit_longer_than_its_slot_names_the_span) {
  TrackSpec t;
  t.spans = {27.0, 5.0};
  std::string msg;
  try {
    build_track(t, nullptr);
  } catch (const InputError& e) {
    CHECK(e.field() == "track.ladder.unit_length_m");
    msg = e.what();
  }
  INFO(msg);
  CHECK(msg.find("in span 2 (5 m)") != std::string::npos);
}

TEST(validation_names_the_field) {
  auto field_of = [](TrackSpec s, const ModalBridge* b = nullptr) -> std::string {
    try {
      build_track(s, b);
    } catch (const InputError& e) {
      return e.field();
    }
    return "";
  };
  TrackSpec s;
  s.spans = {27.0};
  CHECK(field_of(s).empty());
  { TrackSpec t = s; t.fastener.vertical.k = -1; CHECK(field_of(t) == "track.fastener.vertical.k_n_per_m"); }
  { TrackSpec t = s; t.ladder.isolator_vertical.c = -1; CHECK(field_of(t) == "track.ladder.isolator.vertical.c_ns_per_m"); }
  { TrackSpec t = s; t.fastener.spacing = 0; CHECK(field_of(t) == "track.fastener.spacing_m"); }
  { TrackSpec t = s; t.rail.element_length = 0.4; CHECK(field_of(t) == "track.rail.element_length_m"); }
  { TrackSpec t = s; t.ladder.unit_length = 28; t.ladder.fasteners_per_unit = 10; CHECK(field_of(t) == "track.ladder.unit_length_m"); }
  { TrackSpec t = s; t.ladder.fasteners_per_unit = 11; CHECK(field_of(t) == "track.ladder.fasteners_per_unit"); }
  { TrackSpec t = s; t.ladder.unit_starts = {0.25, 5.0}; CHECK(field_of(t) == "track.ladder.unit_starts_m[1]"); }
  { TrackSpec t = s; t.ladder.unit_starts = {-40.0}; CHECK(field_of(t) == "track.ladder.unit_starts_m[0]"); }
  { TrackSpec t = s; t.approach = -1; CHECK(field_of(t) == "track.approach_m"); }
  { TrackSpec t = s; t.spans = {}; CHECK(field_of(t) == "track.spans_m"); }
  { TrackSpec t = s; t.ladder.beam.mass = -3.0; CHECK(field_of(t) == "track.ladder.beam.mass_kg_per_m"); }
  { TrackSpec t = s; t.ladder.buffer_positions = {0.25, 1.5}; CHECK(field_of(t) == "track.ladder.transverse_buffer.positions[1]"); }
  { TrackSpec t = s; t.ladder.isolator_shear.k = 0; t.ladder.transverse_buffer.k = 0; CHECK(field_of(t) == "track.ladder.isolator.shear"); }
  const ModalBridge br = simple_span(27.0, 2);
  { TrackSpec t = s; t.spans = {27.0, 27.0}; CHECK(field_of(t, &br) == "track.spans_m"); }
  { TrackSpec t = s; t.spans = {}; CHECK(field_of(t, &br).empty()); }
  CHECK_THROWS(track_type_from_string("ballast"), InputError);
  // an explicit layout is taken as given
  TrackSpec t = s;
  t.ladder.unit_starts = {-6.5, 0.25, 7.0};
  const TrackBridgeModel m = build_track(t, &br);
  CHECK((m.sleepers.size() == 3u && m.fastener_x.size() == 30u));
  CHECK((m.sleepers[0].on_bridge == false && m.sleepers[1].on_bridge == true));
}

TEST(a_sleeper_reading_outside_the_units_names_what_is_wrong) {
  // sleeper_vertical_at / sleeper_lateral_at read a ladder unit's beams: a unit index outside
  // [0, number of units), a beam other than 0 (left) or 1 (right), or a point off that unit is
  // refused with InputError naming "unit", "beam" or "x"; the first and the last unit are read.
  TrackSpec s;
  s.spans = {27.0};
  const TrackBridgeModel m = build_track(s, nullptr);
  const int n = static_cast<int>(m.sleepers.size());
  REQUIRE(n > 2);
  auto field = [&](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.field();
    }
    return "";
  };
  const auto& first = m.sleepers[0];
  const auto& last = m.sleepers[n - 1];
  const double x0 = 0.5 * (first.x_begin + first.x_end), x1 = 0.5 * (last.x_begin + last.x_end);
  CHECK(field([&] { m.sleeper_vertical_at(0, 0, x0); }).empty());
  CHECK(field([&] { m.sleeper_vertical_at(n - 1, 1, x1); }).empty());
  CHECK(field([&] { m.sleeper_lateral_at(n - 1, x1); }).empty());
  CHECK(field([&] { m.sleeper_vertical_at(-1, 0, x0); }) == "unit");
  CHECK(field([&] { m.sleeper_vertical_at(n, 0, x1); }) == "unit");
  CHECK(field([&] { m.sleeper_lateral_at(-1, x0); }) == "unit");
  CHECK(field([&] { m.sleeper_lateral_at(n, x1); }) == "unit");
  CHECK(field([&] { m.sleeper_vertical_at(0, 2, x0); }) == "beam");
  CHECK(field([&] { m.sleeper_vertical_at(0, 0, x1); }) == "x");
}
