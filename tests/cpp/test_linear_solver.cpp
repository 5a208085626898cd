// The sparse direct solvers behind LinearSolver: CHOLMOD's simplicial LDLᵀ (SolverKind::
// CholmodSimplicial, the coupled model's) against a closed form on a spring chain and against
// CHOLMOD's own choice (SolverKind::Cholmod, supernodal on the case's system) on the case's
// track–bridge system, as CoupledModel assembles and factorises it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "check.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/errors.hpp"
#include "tblad/linear_solver.hpp"
#include "tblad/track.hpp"
#include "tblad/vehicle.hpp"

using namespace tblad;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// n masses-free nodes between two fixed ends on n + 1 springs of stiffness k (N/m): K =
// k·tridiag(−1, 2, −1), whose inverse is (K⁻¹)_ij = min(i, j)·(n + 1 − max(i, j)) / ((n + 1)·k)
// (1-based; the discrete Green's function of the string), and whose displacement under a load q
// (N) on every node is u_i = q·i·(n + 1 − i) / (2k). Its eigenvalues 4k·sin²(mπ / (2(n + 1))),
// m = 1 .. n, give cond₂ = sin²(nπ / (2(n + 1))) / sin²(π / (2(n + 1))).
SparseMatrix spring_chain(int n, double k) {
  TripletList t;
  for (int i = 0; i < n; ++i) {
    t.add(i, i, 2 * k);
    if (i + 1 < n) {
      t.add(i, i + 1, -k);
      t.add(i + 1, i, -k);
    }
  }
  return t.build(n);
}

// A deck over [0, L] carrying `nv` vertical, `nl` lateral and `nt` torsional modes, mass-normalised
// sines w = √(2/(mL))·sin(jπx/L) (and of the same form with I_p for torsion), f_j = f1·j² (bending)
// and f1t·j (torsion): each mode reads every isolator and buffer on the deck, the coupling whose
// fill the solvers differ on.
ModalBridge sine_deck(double L, int nv, int nl, int nt) {
  const double m = 2.0e4, Ip = 2.0e5;  // kg/m, kg·m²/m
  const int ns = 325;
  ModalBridge b;
  b.x = Vec::LinSpaced(ns, 0.0, L);
  const int nm = nv + nl + nt;
  b.frequencies_hz.resize(nm);
  b.damping_ratios = Vec::Constant(nm, 0.02);
  b.w = Mat::Zero(ns, nm);
  b.v = Mat::Zero(ns, nm);
  b.theta = Mat::Zero(ns, nm);
  b.w_slope = Mat::Zero(ns, nm);
  b.v_slope = Mat::Zero(ns, nm);
  struct Mode { double f; int kind, j; };
  std::vector<Mode> modes;
  for (int j = 1; j <= nv; ++j) modes.push_back({2.6 * j * j, 0, j});
  for (int j = 1; j <= nl; ++j) modes.push_back({3.1 * j * j, 1, j});
  for (int j = 1; j <= nt; ++j) modes.push_back({9.0 * j, 2, j});
  std::sort(modes.begin(), modes.end(), [](const Mode& p, const Mode& q) { return p.f < q.f; });
  for (int c = 0; c < nm; ++c) {
    const Mode& md = modes[c];
    const double kx = md.j * M_PI / L;
    b.frequencies_hz[c] = md.f;
    b.kinds.push_back(md.kind == 0 ? "vertical" : md.kind == 1 ? "lateral" : "torsion");
    // an eccentric deck's modes are coupled: each has all three components, its own kind's
    // dominant (shares 1, 0.3, 0.3 of the mass-normalised amplitude)
    const double a = std::sqrt(2.0 / (m * L)), at = std::sqrt(2.0 / (Ip * L));
    const double cw = md.kind == 0 ? 1.0 : 0.3, cv = md.kind == 1 ? 1.0 : 0.3, ct = md.kind == 2 ? 1.0 : 0.3;
    for (int i = 0; i < ns; ++i) {
      const double s = std::sin(kx * b.x[i]), co = kx * std::cos(kx * b.x[i]);
      b.w(i, c) = cw * a * s;
      b.w_slope(i, c) = cw * a * co;
      b.v(i, c) = cv * a * s;
      b.v_slope(i, c) = cv * a * co;
      b.theta(i, c) = ct * at * s;
    }
  }
  return b;
}

double norm2_of_solve(LinearSolver& s, const Vec& b, Vec& x) {
  s.solve(b, x);
  return x.norm();
}

}  // namespace

TEST(simplicial_solves_the_spring_chain_closed_form) {
  // The spring chain's Green's function and uniform-load deflection (above), n = 60, k = 1e8 N/m,
  // by both CHOLMOD kinds, one and several right-hand sides. Tolerance 3(n + 1)·cond₂·ε relative
  // to the solution's largest entry: Cholesky's backward error γ_{3n+1} (Higham, Accuracy and
  // Stability of Numerical Algorithms, 2nd ed., Thm 10.4) times the condition number.
  const int n = 60;
  const double k = 1.0e8;
  const SparseMatrix K = spring_chain(n, k);
  const double s1 = std::sin(M_PI / (2.0 * (n + 1))), sn = std::sin(n * M_PI / (2.0 * (n + 1)));
  const double cond = sn * sn / (s1 * s1);
  const double tol = 3.0 * (n + 1) * cond * kEps;
  Mat green(n, n);
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) green(i - 1, j - 1) = std::min(i, j) * (n + 1.0 - std::max(i, j)) / ((n + 1.0) * k);
  const double q = 1.0e4;
  Vec uniform(n);
  for (int i = 1; i <= n; ++i) uniform[i - 1] = q * i * (n + 1.0 - i) / (2.0 * k);
  for (SolverKind kind : {SolverKind::CholmodSimplicial, SolverKind::Cholmod}) {
    auto s = make_solver(kind);
    INFO(s->name());
    s->compute(K);
    Mat x;
    s->solve(Mat(Mat::Identity(n, n)), x);
    const double e_green = (x - green).cwiseAbs().maxCoeff() / green.cwiseAbs().maxCoeff();
    Vec u;
    s->solve(Vec(Vec::Constant(n, q)), u);
    const double e_uniform = (u - uniform).cwiseAbs().maxCoeff() / uniform.cwiseAbs().maxCoeff();
    MESSAGE(s->name() << ": cond " << cond << ", errors Green " << e_green << ", uniform " << e_uniform << ", tol "
                      << tol);
    CHECK(e_green < tol);
    CHECK(e_uniform < tol);
  }
  CHECK(make_solver(SolverKind::CholmodSimplicial)->name() == "CHOLMOD simplicial LDLT");
}

TEST(simplicial_refuses_a_matrix_that_is_not_positive_definite) {
  // the chain with one spring's sign flipped at the diagonal: indefinite
  SparseMatrix K = spring_chain(10, 1.0e8);
  K.coeffRef(4, 4) = -2.0e8;
  auto s = make_solver(SolverKind::CholmodSimplicial);
  CHECK_THROWS(s->compute(K), SimulationError);
}

TEST(simplicial_equals_cholmod_on_the_case_system) {
  // The case's track (TrackSpec's defaults, track_ladder.json: the ladder on 3 × 27 m, 30 m
  // approaches) with quarter-bay rail elements (0.15625 m) over a deck of 109 modes (the case's
  // number: 37 vertical, 36 lateral, 36 torsional sines over the 81 m), its K̂ = K_tb + a0·M + a1·C
  // at dt = 0.5 ms, γ = 0.5 as CoupledModel assembles it; the model's own solver (simplicial)
  // against CHOLMOD's choice on the same matrix, for a pseudo-random load. Both are backward
  // stable factorisations of the same matrix, so their solutions differ by at most about
  // cond₂(K̂)·ε each; tolerance 8·cond₂(K̂)·ε relative to ‖x‖₂, as the track's flexibility tests,
  // with cond₂ from Gershgorin's bound on λ_max (‖K̂‖∞, an upper bound) over λ_min by inverse
  // iteration (100 steps with the factor; the estimate is the same to 6 digits after 50). The
  // matrix's pattern is the case's (99689 nonzeros, as bench_solve's), for which CHOLMOD_AUTO
  // chooses supernodal (its flops per nonzero of L above its switch of 40): two different
  // factorisations.
  TrackSpec spec;
  spec.rail.element_length = 0.15625;
  const ModalBridge deck = sine_deck(81.0, 37, 36, 36);
  const TrackBridgeModel track = build_track(spec, &deck);
  const Train train = uniform_train(metro_b_car(CarParams()), 1, CarParams().car_length);
  const RailIrregularity smooth;
  CoupledOptions opt;
  opt.speed = 80.0 / 3.6;
  opt.dt = 5e-4;
  opt.contact = ContactModel::HertzCreep;
  opt.gamma = 0.5;
  opt.beta = 0.25;
  opt.x_front_start = track.bridge_begin - 1.0;
  opt.x_last_end = track.bridge_end + 1.0;
  const CoupledModel model(track, train, smooth, opt);
  CHECK(model.solver->name() == "CHOLMOD simplicial LDLT");
  SparseMatrix keff = model.K_tb + model.newmark.a0 * track.M + model.newmark.a1 * track.C;
  keff.makeCompressed();
  const int n = static_cast<int>(keff.rows());
  auto chol = make_solver(SolverKind::Cholmod);
  chol->compute(keff);

  Vec rows = Vec::Zero(n);
  for (int j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(keff, j); it; ++it) rows[it.row()] += std::fabs(it.value());
  const double lmax = rows.maxCoeff();  // Gershgorin: λ_max ≤ max row sum of |K̂|
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Vec v(n), w;
  for (int i = 0; i < n; ++i) v[i] = uni(rng);
  v.normalize();
  double inv_lmin = 0, inv_lmin_50 = 0;
  for (int it = 0; it < 100; ++it) {  // inverse iteration: ‖K̂⁻¹v‖ → 1/λ_min
    inv_lmin = norm2_of_solve(*model.solver, v, w);
    v = w / inv_lmin;
    if (it == 49) inv_lmin_50 = inv_lmin;
  }
  const double cond = lmax * inv_lmin;
  const double tol = 8.0 * cond * kEps;

  Vec b(n);
  for (int i = 0; i < n; ++i) b[i] = 1.0e4 * uni(rng);
  Vec x_simplicial, x_cholmod;
  model.solver->solve(b, x_simplicial);
  chol->solve(b, x_cholmod);
  const double diff = (x_simplicial - x_cholmod).norm() / x_cholmod.norm();
  MESSAGE("case system: " << n << " DOFs (" << track.n_modes << " modal), nnz " << keff.nonZeros() << ", cond2 <= "
                          << cond << " (1/lambda_min after 50 and 100 iterations " << inv_lmin_50 << ", " << inv_lmin
                          << "); |x_simplicial - x_cholmod| / |x| = " << diff << ", tol " << tol);
  CHECK(track.n_modes == 109);
  CHECK(diff < tol);
  CHECK(diff > 0.0);  // different factorisations (supernodal against simplicial), not one twice
}
