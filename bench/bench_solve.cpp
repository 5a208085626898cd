// Micro-benchmark of the coupled step's true solves (bench/README.md, "bench_solve"): the case's
// track–bridge system K̂ = K_tb + a0·M + a1·C, exactly as CoupledModel assembles and factorises it
// (the continued rails' end springs included), factorised once by each candidate and solved N
// times per repeat; the candidates take turns within each repeat so that a loaded machine slows
// them alike. Prints µs per solve (median, min and max over the repeats) and the ratio of the
// medians to today's solver (CHOLMOD, CHOLMOD_AUTO, cholmod_solve2) measured in the same run, and
// each candidate's difference from it and its residual.
//
//   bench_solve --modes FILE [--rail-element 0.15625] [--approach 30] [--track ladder|slab]
//               [--dt 0.001] [--gamma G] [--contact corresponding|hertz-creep] [--cars 6]
//               [--solves 2000] [--repeat 7]
//
// The candidates: CHOLMOD forced simplicial (LDLᵀ) and forced supernodal (LLᵀ, BLAS dtrsv/dgemv
// per supernode), each through cholmod_solve2 with CHOLMOD_A; the simplicial factor solved by the
// stages CHOLMOD_LD and CHOLMOD_Lt on vectors permuted here, and by triangular loops of this file
// over the factor's columns with the permutation folded into the first and last pass (what
// keeping the state permuted would save at most); a profile (envelope) LDLᵀ of the whole matrix in
// reverse Cuthill–McKee order with the wide DOFs last (one factor, their fill in its rows); a
// banded LDLᵀ with the wide DOFs as a dense border solved by their Schur complement; and the
// library's SolverKind::CholmodSimplicial, which the coupled model uses (CoupledModel::solver).
// Then the factor solved by this file's loops split along the elimination tree into two subtree
// groups and a top, on one and on two threads (SplitTwo below: whether a second core pays).
// Last, not a replacement for the others: a correction solve's sparse load (the wheels' DOFs at
// mid-run) solved on its reach in the elimination tree only (cholmod_solve2 with Bset), what a
// channel iteration that reads u only at the wheels would pay per iteration; its difference from
// today's full solve of the same load is taken on that reach, and it has no residual ("nan").
#include <cholmod.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numeric>
#include <queue>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench_inputs.hpp"
#include "tblad/cholmod_view.hpp"
#include "tblad/coupled.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/errors.hpp"
#include "tblad/linear_solver.hpp"
#include "tblad/track.hpp"
#include "tblad/vehicle.hpp"

using namespace tblad;
using namespace tblad::bench;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// a's lower triangle analysed and factorised with c's settings (the caller frees the factor).
cholmod_factor* factorise(const SparseMatrix& a, cholmod_common& c) {
  cholmod_sparse s = cholmod_lower_view(a);
  cholmod_factor* f = cholmod_analyze(&s, &c);
  if (!f) fail("CHOLMOD: analysis failed");
  cholmod_factorize(&s, f, &c);
  if (c.status != CHOLMOD_OK || f->minor < f->n) fail("CHOLMOD: not positive definite");
  return f;
}

// ----------------------------------------------------------------------------- CHOLMOD variants
// How a CHOLMOD factor is solved: cholmod_solve2(CHOLMOD_A) as the library does; its stages on
// vectors permuted here; or this file's own loops over the simplicial LDLᵀ factor.
enum class CholmodSolve { A, Stages, OwnLoops };

class CholmodVariant {
 public:
  /// `nmethods`: CHOLMOD's orderings to try (0: its default, AMD and METIS only where AMD fills
  /// much; CHOLMOD_MAXMETHODS: every one it has, keeping the least fill); `ll`: simplicial LLᵀ.
  CholmodVariant(int supernodal, CholmodSolve how, int nmethods = 0, bool ll = false) : how_(how) {
    cholmod_start(&c_);
    c_.supernodal = supernodal;
    c_.print = 0;
    c_.nmethods = nmethods;
    c_.final_ll = ll;
  }
  ~CholmodVariant() {
    if (factor_) cholmod_free_factor(&factor_, &c_);
    for (cholmod_dense** d : {&x_, &y_, &e_, &x2_, &y2_, &e2_})
      if (*d) cholmod_free_dense(d, &c_);
    cholmod_finish(&c_);
  }
  CholmodVariant(const CholmodVariant&) = delete;
  CholmodVariant& operator=(const CholmodVariant&) = delete;

  void compute(const SparseMatrix& a) {
    factor_ = factorise(a, c_);
    n_ = static_cast<int>(a.rows());
    if (how_ == CholmodSolve::OwnLoops) {
      if (factor_->is_super || factor_->is_ll) fail("own loops: need the simplicial LDL' factor");
      const int* lp = static_cast<const int*>(factor_->p);
      const int* lnz = static_cast<const int*>(factor_->nz);
      const int* li = static_cast<const int*>(factor_->i);
      const double* lx = static_cast<const double*>(factor_->x);
      // packed copy: column j's off-diagonal rows and values, D separately
      cp_.assign(n_ + 1, 0);
      ci_.clear();
      cx_.clear();
      inv_d_.resize(n_);
      for (int j = 0; j < n_; ++j) {
        inv_d_[j] = 1.0 / lx[lp[j]];
        for (int p = lp[j] + 1; p < lp[j] + lnz[j]; ++p) {
          ci_.push_back(li[p]);
          cx_.push_back(lx[p]);
        }
        cp_[j + 1] = static_cast<int>(ci_.size());
      }
      perm_.assign(static_cast<const int*>(factor_->Perm), static_cast<const int*>(factor_->Perm) + n_);
      w_.resize(n_);
    }
    if (how_ == CholmodSolve::Stages) {
      perm_.assign(static_cast<const int*>(factor_->Perm), static_cast<const int*>(factor_->Perm) + n_);
      w_.resize(n_);
    }
  }
  void solve(const Vec& b, Vec& x) {
    x.resize(n_);
    if (how_ == CholmodSolve::OwnLoops) return own(b, x);
    cholmod_dense bd{};
    bd.nrow = n_;
    bd.ncol = 1;
    bd.nzmax = n_;
    bd.d = n_;
    bd.xtype = CHOLMOD_REAL;
    bd.dtype = CHOLMOD_DOUBLE;
    if (how_ == CholmodSolve::A) {
      bd.x = const_cast<double*>(b.data());
      cholmod_dense* xp = x_;
      if (!cholmod_solve2(CHOLMOD_A, factor_, &bd, nullptr, &xp, nullptr, &y_, &e_, &c_)) fail("solve2");
      x_ = xp;
      std::copy(static_cast<double*>(x_->x), static_cast<double*>(x_->x) + n_, x.data());
      return;
    }
    // stages on the permuted vector: L·D (or L) then Lᵀ (or D·Lᵀ for LDLᵀ: CHOLMOD_LD, CHOLMOD_Lt)
    for (int k = 0; k < n_; ++k) w_[k] = b[perm_[k]];
    bd.x = w_.data();
    cholmod_dense* xp = x_;
    if (!cholmod_solve2(CHOLMOD_LD, factor_, &bd, nullptr, &xp, nullptr, &y_, &e_, &c_)) fail("solve2 LD");
    x_ = xp;
    cholmod_dense* xq = x2_;
    if (!cholmod_solve2(CHOLMOD_Lt, factor_, x_, nullptr, &xq, nullptr, &y2_, &e2_, &c_)) fail("solve2 Lt");
    x2_ = xq;
    const double* z = static_cast<const double*>(x2_->x);
    for (int k = 0; k < n_; ++k) x[perm_[k]] = z[k];
  }
  /// The DOFs first .. n−1 (the modal ones) are named in describe(): where the ordering puts them.
  void name_last(int first) { first_named_ = first; }
  std::string describe() const {
    char buf[240];
    static const char* ordering[] = {"natural", "given", "AMD", "METIS", "NESDIS", "COLAMD", "postordered"};
    const int o = factor_->ordering;
    std::snprintf(buf, sizeof buf, "%s, %s order, nnz(L) %.0f, factorisation flops / nnz(L) %.0f, %.3g multiply-adds per solve",
                  factor_->is_super ? "supernodal LL'" : factor_->is_ll ? "simplicial LL'" : "simplicial LDL'",
                  o >= 0 && o < 7 ? ordering[o] : "?", c_.lnz, c_.fl / c_.lnz, 2.0 * c_.lnz);
    if (first_named_ >= 0 && first_named_ < n_) {  // positions of the modal DOFs in the elimination
      const int* perm = static_cast<const int*>(factor_->Perm);
      int lo = n_, hi = -1;
      for (int k = 0; k < n_; ++k)
        if (perm[k] >= first_named_) {
          lo = std::min(lo, k);
          hi = std::max(hi, k);
        }
      std::string out = buf;
      std::snprintf(buf, sizeof buf, ", modes eliminated %d..%d of %d", lo, hi, n_);
      return out + buf;
    }
    return buf;
  }

 private:
  void own(const Vec& b, Vec& x) {
    double* y = w_.data();
    for (int k = 0; k < n_; ++k) y[k] = b[perm_[k]];
    for (int j = 0; j < n_; ++j) {  // L forward, by columns
      const double yj = y[j];
      for (int p = cp_[j]; p < cp_[j + 1]; ++p) y[ci_[p]] -= cx_[p] * yj;
    }
    for (int j = 0; j < n_; ++j) y[j] *= inv_d_[j];
    for (int j = n_ - 1; j >= 0; --j) {  // Lᵀ backward, a dot product per column
      double s = y[j];
      for (int p = cp_[j]; p < cp_[j + 1]; ++p) s -= cx_[p] * y[ci_[p]];
      y[j] = s;
      x[perm_[j]] = s;
    }
  }
  CholmodSolve how_;
  int first_named_ = -1;
  cholmod_common c_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr, *x2_ = nullptr, *y2_ = nullptr, *e2_ = nullptr;
  int n_ = 0;
  std::vector<int> cp_, ci_, perm_;
  std::vector<double> cx_;
  Vec inv_d_, w_;
};

// ----------------------------------------------------------------------------- orderings
// The matrix graph and its wide DOFs, for the two orderings below (George & Liu 1981, ch. 4):
// adj, the neighbours of each DOF (from the lower triangle, sorted, unique); border, the DOFs wider
// than `wide` neighbours peeled off one at a time, each lowering its neighbours' degree (so that a
// DOF wide only through the border stays local); deg, the degrees among the local DOFs.
struct BorderedGraph {
  std::vector<std::vector<int>> adj;
  std::vector<int> deg;
  std::vector<char> border;
};

BorderedGraph bordered_graph(const SparseMatrix& a, int wide_degree) {
  const int n = static_cast<int>(a.rows());
  BorderedGraph g;
  g.adj.resize(n);
  for (int j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (i <= j) continue;  // the lower triangle (what the factorisation reads)
      g.adj[i].push_back(j);
      g.adj[j].push_back(i);
    }
  g.deg.resize(n);
  std::priority_queue<std::pair<int, int>> wide;
  for (int i = 0; i < n; ++i) {
    std::sort(g.adj[i].begin(), g.adj[i].end());
    g.adj[i].erase(std::unique(g.adj[i].begin(), g.adj[i].end()), g.adj[i].end());
    g.deg[i] = static_cast<int>(g.adj[i].size());
    if (g.deg[i] > wide_degree) wide.push({g.deg[i], -i});
  }
  g.border.assign(n, 0);
  while (!wide.empty()) {
    const auto [d, mi] = wide.top();
    wide.pop();
    const int i = -mi;
    if (g.border[i] || d != g.deg[i]) continue;  // taken, or an outdated entry
    if (d <= wide_degree) break;
    g.border[i] = 1;
    for (int v : g.adj[i])
      if (!g.border[v] && --g.deg[v] > wide_degree) wide.push({g.deg[v], -v});
  }
  return g;
}

// Appends the Cuthill–McKee order from `root` of its part of the unplaced local DOFs to `order`
// (pos: each DOF's place, −1 unplaced): breadth first, each DOF's unplaced neighbours by rising
// degree.
void cuthill_mckee_from(const BorderedGraph& g, int root, std::vector<int>& pos, std::vector<int>& order,
                        std::vector<int>& nb) {
  size_t head = order.size();
  pos[root] = static_cast<int>(order.size());
  order.push_back(root);
  while (head < order.size()) {
    const int u = order[head++];
    nb.clear();
    for (int v : g.adj[u])
      if (!g.border[v] && pos[v] < 0) nb.push_back(v);
    std::sort(nb.begin(), nb.end(),
              [&](int p, int q) { return g.deg[p] != g.deg[q] ? g.deg[p] < g.deg[q] : p < q; });
    for (int v : nb) {
      pos[v] = static_cast<int>(order.size());
      order.push_back(v);
    }
  }
}

// ----------------------------------------------------------------------------- profile LDLᵀ
// One envelope (skyline) LDLᵀ of the whole matrix (George & Liu 1981, ch. 4): the DOFs wider than
// 16 neighbours last (peeled as the library's banded solver does), the others in reverse
// Cuthill–McKee order; row i holds L(i, f_i .. i−1) contiguously, so both triangular solves are
// contiguous dot products and axpys; the wide DOFs' rows reach back to their first coupled DOF.
class ProfileLdlt {
 public:
  void compute(const SparseMatrix& a) {
    n_ = static_cast<int>(a.rows());
    const BorderedGraph g = bordered_graph(a, 16);
    const auto& adj = g.adj;
    const auto& border = g.border;
    // Cuthill–McKee of the local DOFs from the least-degree DOF of each part's BFS end, reversed
    std::vector<int> order, pos(n_, -1), level(n_, -1), bfs, nb;
    for (int s = 0; s < n_; ++s) {
      if (border[s] || pos[s] >= 0) continue;
      int root = s;
      for (int k = 0; k < 2; ++k) {  // two sweeps: from a far end of the part
        bfs.assign(1, root);
        level[root] = 0;
        for (size_t h = 0; h < bfs.size(); ++h)
          for (int v : adj[bfs[h]])
            if (!border[v] && pos[v] < 0 && level[v] < 0) {
              level[v] = level[bfs[h]] + 1;
              bfs.push_back(v);
            }
        root = bfs.back();
        for (int u : bfs) level[u] = -1;
      }
      cuthill_mckee_from(g, root, pos, order, nb);
    }
    std::reverse(order.begin(), order.end());
    for (int i = 0; i < n_; ++i)
      if (border[i]) order.push_back(i);
    perm_ = order;
    std::vector<int> inv(n_);
    for (int k = 0; k < n_; ++k) inv[order[k]] = k;
    // the envelope: first column of each row
    first_.assign(n_, 0);
    for (int k = 0; k < n_; ++k) first_[k] = k;
    for (int j = 0; j < n_; ++j)
      for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
        const int i = static_cast<int>(it.row());
        if (i < j) continue;
        const int p = std::max(inv[i], inv[j]), q = std::min(inv[i], inv[j]);
        first_[p] = std::min(first_[p], q);
      }
    start_.assign(n_ + 1, 0);
    for (int k = 0; k < n_; ++k) start_[k + 1] = start_[k] + (k - first_[k]);
    env_.assign(start_[n_], 0.0);
    d_.assign(n_, 0.0);
    for (int j = 0; j < n_; ++j)
      for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
        const int i = static_cast<int>(it.row());
        if (i < j) continue;
        const int p = std::max(inv[i], inv[j]), q = std::min(inv[i], inv[j]);
        if (p == q) d_[p] += it.value();
        else env_[start_[p] + (q - first_[p])] += it.value();
      }
    // LDLᵀ by rows (the bordering method): L(i, j) = (A(i, j) − Σ_k L(i, k)·D(k)·L(j, k)) / D(j)
    std::vector<double> u;
    for (int i = 0; i < n_; ++i) {
      const int fi = first_[i];
      double* li = env_.data() + start_[i] - fi;  // li[j] = L(i, j), j in [fi, i)
      u.assign(i - fi, 0.0);
      for (int j = fi; j < i; ++j) {
        const double* lj = env_.data() + start_[j] - first_[j];
        double s = li[j];
        for (int k = std::max(fi, first_[j]); k < j; ++k) s -= u[k - fi] * lj[k];
        u[j - fi] = s;
        li[j] = s / d_[j];
      }
      double dii = d_[i];
      for (int j = fi; j < i; ++j) dii -= u[j - fi] * li[j];
      if (!(dii > 0)) fail("profile LDL': not positive definite");
      d_[i] = dii;
    }
    inv_d_.resize(n_);
    for (int i = 0; i < n_; ++i) inv_d_[i] = 1.0 / d_[i];
    w_.resize(n_);
  }
  void solve(const Vec& b, Vec& x) {
    x.resize(n_);
    double* v = w_.data();
    for (int k = 0; k < n_; ++k) v[k] = b[perm_[k]];
    for (int i = 0; i < n_; ++i) {
      const double* li = env_.data() + start_[i] - first_[i];
      double s = v[i];
      for (int j = first_[i]; j < i; ++j) s -= li[j] * v[j];
      v[i] = s;
    }
    for (int i = 0; i < n_; ++i) v[i] *= inv_d_[i];
    for (int i = n_ - 1; i >= 0; --i) {
      const double* li = env_.data() + start_[i] - first_[i];
      const double xi = v[i];
      for (int j = first_[i]; j < i; ++j) v[j] -= li[j] * xi;
      x[perm_[i]] = xi;
    }
  }
  std::string describe() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "envelope %d, %.3g multiply-adds per solve", start_[n_], 2.0 * start_[n_]);
    return buf;
  }

 private:
  int n_ = 0;
  std::vector<int> perm_, first_, start_;
  std::vector<double> env_, d_;
  Vec inv_d_, w_;
};

// ----------------------------------------------------------------------------- banded + border
// A banded LDLᵀ with a dense border. A = [A_ll B; Bᵀ C] with the
// local DOFs l in Cuthill–McKee order (A_ll banded, half-bandwidth b) and the border g last; block
// Gaussian elimination (George & Liu 1981, ch. 6, on bordered systems) factorises A_ll = L·D·Lᵀ in
// band storage and the Schur complement S = C − Bᵀ·A_ll⁻¹·B (dense, Cholesky) once, and solves
//   y = A_ll⁻¹·b_l,  x_g = S⁻¹·(b_g − Bᵀ·y),  x_l = A_ll⁻¹·(b_l − B·x_g),
// two banded solves (contiguous dot products and axpys of length b along the rows of L) and one
// dense of the border's size, instead of one sparse solve whose factor holds the border's fill
// (every local DOF that a border DOF reaches through the structure, here the whole deck).
class BandedBorder {
 public:
  void compute(const SparseMatrix& a) {
    n_ = static_cast<int>(a.rows());
    order_matrix(a);
    factor(a);
  }
  void solve(const Vec& b, Vec& x) {
    x.resize(n_);
    solve_raw(b.data(), x.data());
  }
  std::string describe() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "band %d, %d border DOFs, %.3g multiply-adds per solve", b_, ng_, madds_);
    return buf;
  }

 private:
  // A DOF with more than this many neighbours among the local ones goes to the border: a beam
  // node has at most 6 beam neighbours and a few springs; a bridge mode or a ladder frame's rigid
  // DOF couples to every connection on its span.
  static constexpr int kWide = 16;

  // The border (the widest DOFs peeled off one at a time, each lowering its neighbours' degree, so
  // that a DOF wide only through the border stays local), the local DOFs' Cuthill–McKee order
  // from a pseudo-peripheral DOF of each connected part (George & Liu 1981, §4.3), the band.
  void order_matrix(const SparseMatrix& a) {
    const BorderedGraph g = bordered_graph(a, kWide);
    const auto& adj = g.adj;
    const auto& deg = g.deg;
    border_ = g.border;
    glist_.clear();
    gidx_.assign(n_, -1);
    for (int i = 0; i < n_; ++i)
      if (border_[i]) {
        gidx_[i] = static_cast<int>(glist_.size());
        glist_.push_back(i);
      }
    ng_ = static_cast<int>(glist_.size());
    // Cuthill–McKee over the local DOFs
    order_.clear();
    order_.reserve(n_ - ng_);
    pos_.assign(n_, -1);
    std::vector<int> level(n_, -1), nb, bfs;
    auto levels = [&](int root, int& last_width_node) {  // BFS from root over unplaced local DOFs
      bfs.clear();
      bfs.push_back(root);
      level[root] = 0;
      int ecc = 0;
      for (size_t h = 0; h < bfs.size(); ++h) {
        const int u = bfs[h];
        for (int v : adj[u])
          if (!border_[v] && pos_[v] < 0 && level[v] < 0) {
            level[v] = level[u] + 1;
            ecc = std::max(ecc, level[v]);
            bfs.push_back(v);
          }
      }
      last_width_node = -1;  // the least-degree DOF of the last level
      for (int u : bfs)
        if (level[u] == ecc && (last_width_node < 0 || deg[u] < deg[last_width_node])) last_width_node = u;
      for (int u : bfs) level[u] = -1;
      return ecc;
    };
    for (int s = 0; s < n_; ++s) {
      if (border_[s] || pos_[s] >= 0) continue;
      int root = s, far = -1;
      int ecc = levels(root, far);
      for (int k = 0; k < 8; ++k) {  // pseudo-peripheral: until the eccentricity stops growing
        int far2 = -1;
        const int e2 = levels(far, far2);
        if (e2 <= ecc) break;
        root = far;
        ecc = e2;
        far = far2;
      }
      cuthill_mckee_from(g, root, pos_, order_, nb);
    }
    nl_ = static_cast<int>(order_.size());
    b_ = 0;
    long nnz_b = 0;
    for (int i = 0; i < n_; ++i)
      for (int v : adj[i]) {
        if (v < i) continue;
        if (!border_[i] && !border_[v]) b_ = std::max(b_, std::abs(pos_[i] - pos_[v]));
        else if (border_[i] != border_[v]) ++nnz_b;
      }
    // per solve: two banded forward and backward passes, B and Bᵀ once each, the two triangular
    // solves with S's Cholesky factor
    double band = 0;
    for (int i = 0; i < nl_; ++i) band += std::min(i, b_);
    madds_ = 4.0 * band + 2.0 * static_cast<double>(nnz_b) + static_cast<double>(ng_) * ng_;
  }

  void factor(const SparseMatrix& a) {
    const int w = b_ + 1;
    lb_.assign(static_cast<size_t>(nl_) * w, 0.0);  // row i: L(i, i − b + t), t = 0 .. b (t = b: D)
    Mat c = Mat::Zero(ng_, ng_);
    TripletList bt;
    for (int j = 0; j < n_; ++j)
      for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
        const int i = static_cast<int>(it.row());
        if (i < j) continue;
        const double v = it.value();
        if (!border_[i] && !border_[j]) {
          const int p = std::max(pos_[i], pos_[j]), q = std::min(pos_[i], pos_[j]);
          if (p - q > b_) throw SimulationError("banded: pattern");
          lb_[static_cast<size_t>(p) * w + (q - p + b_)] += v;
        } else if (border_[i] && border_[j]) {
          c(gidx_[i], gidx_[j]) += v;
          if (i != j) c(gidx_[j], gidx_[i]) += v;
        } else if (border_[j]) {
          bt.add(pos_[i], gidx_[j], v);
        } else {
          bt.add(pos_[j], gidx_[i], v);
        }
      }
    bmat_ = bt.build(nl_, ng_);
    // A_ll = L·D·Lᵀ in place, row by row (unit L left of the diagonal, D on it)
    inv_d_.resize(nl_);
    std::vector<double> u(w), dj(nl_);
    for (int i = 0; i < nl_; ++i) {
      const int j0 = std::max(0, i - b_);
      double* li = &lb_[static_cast<size_t>(i) * w];
      for (int j = j0; j < i; ++j) {
        const double* lj = &lb_[static_cast<size_t>(j) * w];
        double s = li[j - i + b_];
        for (int k = std::max(j0, j - b_); k < j; ++k) s -= u[k - j0] * lj[k - j + b_];
        u[j - j0] = s;  // L(i, j)·D(j)
        li[j - i + b_] = s / dj[j];
      }
      double dii = li[b_];
      for (int j = j0; j < i; ++j) dii -= u[j - j0] * li[j - i + b_];
      if (!(dii > 0.0) || !std::isfinite(dii))
        throw SimulationError(
            "banded solver: the matrix is not positive definite (an unsupported rigid-body motion, a zero or "
            "negative stiffness or mass?)");
      dj[i] = dii;
      li[b_] = dii;
      inv_d_[i] = 1.0 / dii;
    }
    // S = C − Bᵀ·A_ll⁻¹·B, by blocks of the border's columns (A_ll⁻¹·B is dense: nl × block)
    y_.resize(nl_);
    t_.resize(nl_);
    r_.resize(ng_);
    constexpr int kBlock = 32;
    Mat w_blk;
    for (int g0 = 0; g0 < ng_; g0 += kBlock) {
      const int nc = std::min(kBlock, ng_ - g0);
      w_blk = Mat(bmat_.middleCols(g0, nc));
      for (int k = 0; k < nc; ++k) band_solve(w_blk.col(k).data());
      c.middleCols(g0, nc).noalias() -= bmat_.transpose() * w_blk;
    }
    schur_.compute(c);
    if (schur_.info() != Eigen::Success)
      throw SimulationError(
          "banded solver: the matrix is not positive definite (its border's Schur complement is not)");
  }

  // v ← A_ll⁻¹·v: L forward (a dot product along row i), D, Lᵀ backward (an axpy along row i).
  void band_solve(double* v) const {
    const int w = b_ + 1;
    for (int i = 0; i < nl_; ++i) {
      const int j0 = std::max(0, i - b_);
      const double* li = &lb_[static_cast<size_t>(i) * w] + (b_ - i);  // li[j] = L(i, j)
      double s = v[i];
      for (int j = j0; j < i; ++j) s -= li[j] * v[j];
      v[i] = s;
    }
    for (int i = 0; i < nl_; ++i) v[i] *= inv_d_[i];
    for (int i = nl_ - 1; i > 0; --i) {
      const int j0 = std::max(0, i - b_);
      const double* li = &lb_[static_cast<size_t>(i) * w] + (b_ - i);
      const double xi = v[i];
      for (int j = j0; j < i; ++j) v[j] -= li[j] * xi;
    }
  }

  void solve_raw(const double* b, double* x) {
    for (int i = 0; i < nl_; ++i) y_[i] = b[order_[i]];
    t_ = y_;
    band_solve(y_.data());
    for (int g = 0; g < ng_; ++g) r_[g] = b[glist_[g]];
    r_.noalias() -= bmat_.transpose() * y_;
    schur_.solveInPlace(r_);
    t_.noalias() -= bmat_ * r_;
    band_solve(t_.data());
    for (int i = 0; i < nl_; ++i) x[order_[i]] = t_[i];
    for (int g = 0; g < ng_; ++g) x[glist_[g]] = r_[g];
  }

  int n_ = 0, nl_ = 0, ng_ = 0, b_ = 0;
  double madds_ = 0;
  std::vector<char> border_;
  std::vector<int> order_, pos_, glist_, gidx_;
  std::vector<double> lb_;
  Vec inv_d_, y_, t_, r_;
  SparseMatrix bmat_;  // B: local rows (in band order) × border columns
  Eigen::LLT<Mat> schur_;
};

// ----------------------------------------------------------------------------- sparse load
// The load of a correction solve, u = u_free + K̂⁻¹·f, is nonzero only on the rail DOFs under the
// wheels: CHOLMOD's simplicial solve with that pattern (Bset) computes the solution on its reach in
// the elimination tree only (Xset: exact there, the rest not computed) — what a channel iteration
// that needs u only at the wheels could use, a full solve still being needed for the step's state.
class SparseLoadSolve {
 public:
  SparseLoadSolve(const SparseMatrix& a, const Vec& pattern) {
    cholmod_start(&c_);
    c_.supernodal = CHOLMOD_SIMPLICIAL;
    c_.print = 0;
    factor_ = factorise(a, c_);
    n_ = static_cast<int>(a.rows());
    for (int i = 0; i < n_; ++i)
      if (pattern[i] != 0.0) rows_.push_back(i);
    bset_ = cholmod_allocate_sparse(n_, 1, rows_.size(), 1, 1, 0, CHOLMOD_PATTERN, &c_);
    int* bp = static_cast<int*>(bset_->p);
    int* bi = static_cast<int*>(bset_->i);
    bp[0] = 0;
    bp[1] = static_cast<int>(rows_.size());
    std::copy(rows_.begin(), rows_.end(), bi);
  }
  ~SparseLoadSolve() {
    if (bset_) cholmod_free_sparse(&bset_, &c_);
    if (xset_) cholmod_free_sparse(&xset_, &c_);
    for (cholmod_dense** d : {&x_, &y_, &e_})
      if (*d) cholmod_free_dense(d, &c_);
    if (factor_) cholmod_free_factor(&factor_, &c_);
    cholmod_finish(&c_);
  }
  SparseLoadSolve(const SparseLoadSolve&) = delete;
  SparseLoadSolve& operator=(const SparseLoadSolve&) = delete;
  /// x = K̂⁻¹·b on the reach (b must vanish off the pattern); x is 0 elsewhere.
  void solve(const Vec& b, Vec& x) {
    x.setZero(n_);
    cholmod_dense bd{};
    bd.nrow = n_;
    bd.ncol = 1;
    bd.nzmax = n_;
    bd.d = n_;
    bd.x = const_cast<double*>(b.data());
    bd.xtype = CHOLMOD_REAL;
    bd.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* xp = x_;
    cholmod_sparse* xs = xset_;
    if (!cholmod_solve2(CHOLMOD_A, factor_, &bd, bset_, &xp, &xs, &y_, &e_, &c_)) fail("solve2 with Bset");
    x_ = xp;
    xset_ = xs;
    const int* xi = static_cast<const int*>(xset_->i);
    const int nx = static_cast<const int*>(xset_->p)[1];
    const double* xv = static_cast<const double*>(x_->x);
    for (int k = 0; k < nx; ++k) x[xi[k]] = xv[xi[k]];
    reach_ = nx;
  }
  std::string describe() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "simplicial LDL', %zu loaded DOFs, solution on a reach of %d of %d DOFs",
                  rows_.size(), reach_, n_);
    return buf;
  }
  /// The DOFs of the last solution's reach.
  std::vector<int> reach() const {
    const int* xi = static_cast<const int*>(xset_->i);
    return std::vector<int>(xi, xi + static_cast<const int*>(xset_->p)[1]);
  }

 private:
  cholmod_common c_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_sparse *bset_ = nullptr, *xset_ = nullptr;
  cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;
  std::vector<int> rows_;
  int n_ = 0, reach_ = 0;
};

// ----------------------------------------------------------------------------- two threads
// The simplicial LDLᵀ factor (AMD, postordered) solved on two threads by splitting its elimination
// tree (parent of column j: the first row below the diagonal of L's column j): at a node v of the
// heaviest path from the root, v's child subtrees are independent in both triangular solves, so
// they are split into two groups of about equal work (greedy, the largest first), one per thread;
// v, its ancestors and what hangs off them ("top") are solved by one thread between. Forward:
// each group's columns update rows inside the group directly and rows of the top (its ancestors)
// into the group's own accumulator, added to the top afterwards in a fixed order; backward: the top
// first, then the groups (they only read the top). The same arithmetic whichever thread runs a
// group, so serial (threads = 1) and parallel results are identical bit for bit. The second
// thread spins on a ticket (a prototype: it burns its core while the benchmark runs), and the
// calling thread takes group B itself if the worker has not claimed it when group A is done.
class SplitTwo {
 public:
  explicit SplitTwo(int threads) : threads_(threads) { cholmod_start(&c_); c_.supernodal = CHOLMOD_SIMPLICIAL; c_.print = 0; }
  ~SplitTwo() {
    if (worker_.joinable()) {
      stop_.store(true, std::memory_order_release);
      worker_.join();
    }
    if (factor_) cholmod_free_factor(&factor_, &c_);
    cholmod_finish(&c_);
  }
  SplitTwo(const SplitTwo&) = delete;
  SplitTwo& operator=(const SplitTwo&) = delete;

  void compute(const SparseMatrix& a) {
    factor_ = factorise(a, c_);
    if (factor_->is_super || factor_->is_ll) fail("split: need the simplicial LDL' factor");
    n_ = static_cast<int>(a.rows());
    const int* lp = static_cast<const int*>(factor_->p);
    const int* lnz = static_cast<const int*>(factor_->nz);
    const int* li = static_cast<const int*>(factor_->i);
    const double* lx = static_cast<const double*>(factor_->x);
    perm_.assign(static_cast<const int*>(factor_->Perm), static_cast<const int*>(factor_->Perm) + n_);
    // elimination tree, subtree work and first descendant
    std::vector<int> parent(n_, -1), first(n_);
    std::vector<double> work(n_);
    std::iota(first.begin(), first.end(), 0);
    for (int j = 0; j < n_; ++j) {
      int par = n_;
      for (int p = lp[j] + 1; p < lp[j] + lnz[j]; ++p) par = std::min(par, li[p]);
      parent[j] = par < n_ ? par : -1;
      work[j] += lnz[j];
    }
    for (int j = 0; j < n_; ++j)
      if (parent[j] >= 0) {
        if (parent[j] <= j) fail("split: not an elimination tree");
        work[parent[j]] += work[j];
        first[parent[j]] = std::min(first[parent[j]], first[j]);
      }
    std::vector<std::vector<int>> children(n_);
    int root = -1;
    for (int j = 0; j < n_; ++j) {
      if (parent[j] >= 0) children[parent[j]].push_back(j);
      else if (root < 0 || work[j] > work[root]) root = j;
    }
    // postordered: a subtree is the column range [first, j] (its size is j − first + 1)
    std::vector<int> size(n_, 1);
    for (int j = 0; j < n_; ++j)
      if (parent[j] >= 0) size[parent[j]] += size[j];
    for (int j = 0; j < n_; ++j)
      if (j - first[j] + 1 != size[j]) fail("split: the factor is not postordered");
    // the top: from the root, the heaviest subtree of the frontier expanded (its root into the
    // top, its children into the frontier), step by step; at each step the frontier's subtrees
    // split into two groups (greedy, the largest first) and the step kept whose critical path,
    // the heavier group plus the top, is the shortest
    auto partition = [&](std::vector<int> f, std::vector<int>& a, std::vector<int>& b) {
      std::sort(f.begin(), f.end(), [&](int x, int y) { return work[x] > work[y]; });
      a.clear();
      b.clear();
      double wa = 0, wb = 0;
      for (int c : f) (wa <= wb ? (wa += work[c], a) : (wb += work[c], b)).push_back(c);
      return std::max(wa, wb);
    };
    std::vector<int> frontier = children[root], ga, gb, ta, tb;
    double top_work = work[root] - [&] { double t = 0; for (int c : frontier) t += work[c]; return t; }();
    double best = work[root];
    for (int step = 0; step < 4096 && !frontier.empty(); ++step) {
      const double crit = partition(frontier, ta, tb) + top_work;
      if (crit < best) {
        best = crit;
        ga = ta;
        gb = tb;
      }
      int heavy = frontier[0];
      for (int c : frontier)
        if (work[c] > work[heavy]) heavy = c;
      if (children[heavy].empty()) break;
      frontier.erase(std::find(frontier.begin(), frontier.end(), heavy));
      double below = 0;
      for (int c : children[heavy]) {
        frontier.push_back(c);
        below += work[c];
      }
      top_work += work[heavy] - below;
    }
    critical_ = static_cast<int>(best);
    in_group_.assign(n_, -1);
    auto mark = [&](const std::vector<int>& g, int id, std::vector<std::pair<int, int>>& ranges) {
      for (int c : g) {
        ranges.emplace_back(first[c], c + 1);
        for (int j = first[c]; j <= c; ++j) in_group_[j] = id;
      }
      std::sort(ranges.begin(), ranges.end());
    };
    mark(ga, 0, ranges_[0]);
    mark(gb, 1, ranges_[1]);
    // packed columns: the in-group (or top) entries first, then the entries into the top
    cp_.assign(n_ + 1, 0);
    cmid_.assign(n_, 0);
    ci_.clear();
    cx_.clear();
    inv_d_.resize(n_);
    for (int j = 0; j < n_; ++j) {
      inv_d_[j] = 1.0 / lx[lp[j]];
      const int g = in_group_[j];
      for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1) cmid_[j] = static_cast<int>(ci_.size());
        for (int p = lp[j] + 1; p < lp[j] + lnz[j]; ++p) {
          const bool inside = g < 0 || in_group_[li[p]] == g;
          if (inside == (pass == 0)) {
            ci_.push_back(li[p]);
            cx_.push_back(lx[p]);
          }
        }
      }
      cp_[j + 1] = static_cast<int>(ci_.size());
    }
    for (int j = 0; j < n_; ++j)
      if (in_group_[j] < 0) top_.push_back(j);
    group_work_[0] = group_work_[1] = 0;
    for (int j = 0; j < n_; ++j)
      if (in_group_[j] >= 0) group_work_[in_group_[j]] += cp_[j + 1] - cp_[j];
    y_.resize(n_);
    acc_[0] = Vec::Zero(n_);
    acc_[1] = Vec::Zero(n_);
    if (threads_ > 1) worker_ = std::thread([this] { run_worker(); });
  }
  void solve(const Vec& b, Vec& x) {
    x.resize(n_);
    b_ = &b;
    x_ = &x;
    phase(0);  // forward in the groups
    double* y = y_.data();
    for (int j : top_) {
      const double s = acc_[0][j] + acc_[1][j];
      acc_[0][j] = acc_[1][j] = 0.0;
      y[j] += s;
    }
    for (int j : top_) {  // forward, scaling, in the top
      const double yj = y[j];
      for (int p = cp_[j]; p < cp_[j + 1]; ++p) y[ci_[p]] -= cx_[p] * yj;
    }
    for (int j : top_) y[j] *= inv_d_[j];
    for (auto it = top_.rbegin(); it != top_.rend(); ++it) {
      const int j = *it;
      double s = y[j];
      for (int p = cp_[j]; p < cp_[j + 1]; ++p) s -= cx_[p] * y[ci_[p]];
      y[j] = s;
      x[perm_[j]] = s;
    }
    phase(1);  // backward in the groups
  }
  std::string describe() const {
    char buf[260];
    std::snprintf(buf, sizeof buf,
                  "simplicial LDL' (AMD), nnz(L) %.0f, critical path %d of %d columns' entries: groups %d / %d off-diagonal entries, "
                  "top %zu columns (%d entries), %d thread%s",
                  c_.lnz, critical_, static_cast<int>(c_.lnz), group_work_[0], group_work_[1], top_.size(), top_entries(), threads_,
                  threads_ > 1 ? "s" : "");
    return buf;
  }

 private:
  int top_entries() const {
    int e = 0;
    for (int j : top_) e += cp_[j + 1] - cp_[j];
    return e;
  }
  // one group's part of a phase: 0 the permuted load and forward substitution with its scaling,
  // 1 the backward substitution and the unpermuted result
  void group(int g, int ph) {
    double* y = y_.data();
    double* acc = acc_[g].data();
    const double* bb = b_->data();
    if (ph == 0) {
      for (const auto& r : ranges_[g])
        for (int j = r.first; j < r.second; ++j) y[j] = bb[perm_[j]];
      for (const auto& r : ranges_[g])
        for (int j = r.first; j < r.second; ++j) {
          const double yj = y[j];
          for (int p = cp_[j]; p < cmid_[j]; ++p) y[ci_[p]] -= cx_[p] * yj;
          for (int p = cmid_[j]; p < cp_[j + 1]; ++p) acc[ci_[p]] -= cx_[p] * yj;
        }
      for (const auto& r : ranges_[g])
        for (int j = r.first; j < r.second; ++j) y[j] *= inv_d_[j];
    } else {
      double* xx = x_->data();
      for (auto r = ranges_[g].rbegin(); r != ranges_[g].rend(); ++r)
        for (int j = r->second - 1; j >= r->first; --j) {
          double s = y[j];
          for (int p = cp_[j]; p < cp_[j + 1]; ++p) s -= cx_[p] * y[ci_[p]];
          y[j] = s;
          xx[perm_[j]] = s;
        }
    }
  }
  void phase(int ph) {
    if (ph == 0) {  // the top's load (the groups' loads are their own)
      const double* bb = b_->data();
      for (int j : top_) y_[j] = bb[perm_[j]];
    }
    if (threads_ == 1) {
      group(0, ph);
      group(1, ph);
      return;
    }
    // group B's ticket: odd = open for this phase, +1 = claimed; the worker claims only the
    // ticket it has read with acquire (so it sees this phase's inputs), the caller the same way
    ph_ = ph;
    const long open = task_.load(std::memory_order_relaxed) + 1;  // the last was even (claimed)
    task_.store(open, std::memory_order_release);
    group(0, ph);
    long expect = open;
    if (task_.compare_exchange_strong(expect, open + 1, std::memory_order_acq_rel)) {
      group(1, ph);  // the worker has not started it: done here (the same arithmetic)
    } else {
      while (done_.load(std::memory_order_acquire) != open) {
      }
    }
  }
  void run_worker() {
    for (;;) {
      if (stop_.load(std::memory_order_acquire)) return;
      long t = task_.load(std::memory_order_acquire);
      if (!(t & 1)) continue;
      if (task_.compare_exchange_strong(t, t + 1, std::memory_order_acq_rel)) {
        group(1, ph_);
        done_.store(t, std::memory_order_release);
      }
    }
  }
  int threads_;
  cholmod_common c_{};
  cholmod_factor* factor_ = nullptr;
  int n_ = 0, critical_ = 0, group_work_[2] = {0, 0};
  std::vector<int> perm_, in_group_, cp_, cmid_, ci_, top_;
  std::vector<std::pair<int, int>> ranges_[2];
  std::vector<double> cx_;
  Vec inv_d_, y_, acc_[2];
  const Vec* b_ = nullptr;
  Vec* x_ = nullptr;
  int ph_ = 0;
  std::atomic<long> task_{0}, done_{0};
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

struct Candidate {
  std::string name, what;
  std::function<void(const Vec&, Vec&)> solve;
  double setup_s = 0;
  std::vector<double> us;  // µs per solve, one per repeat
  double diff = 0, residual = 0;
  const Vec* rhs = nullptr;  // its own right-hand side (the sparse load), or nullptr: the common one
  std::function<std::vector<int>()> reach;  // a partial solve's DOFs (its difference is on them)
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string modes_path;
  double rail_element = TrackSpec().rail.element_length, approach = 30.0, dt = 1e-3, gamma = -1.0;
  TrackType track_type = TrackType::Ladder;
  ContactModel contact = ContactModel::Corresponding;
  int cars = 6, solves = 2000, repeat = 7;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--modes") modes_path = value();
    else if (a == "--rail-element") rail_element = to_double(value(), "--rail-element");
    else if (a == "--approach") approach = to_double(value(), "--approach");
    else if (a == "--dt") dt = to_double(value(), "--dt");
    else if (a == "--gamma") gamma = to_double(value(), "--gamma");
    else if (a == "--cars") cars = static_cast<int>(to_double(value(), "--cars"));
    else if (a == "--solves") solves = static_cast<int>(to_double(value(), "--solves"));
    else if (a == "--repeat") repeat = static_cast<int>(to_double(value(), "--repeat"));
    else if (a == "--track") {
      try {
        track_type = track_type_from_string(value());
      } catch (const InputError&) {
        fail("--track: must be ladder or slab");
      }
    } else if (a == "--contact") {
      const std::string c = value();
      if (c == "corresponding") contact = ContactModel::Corresponding;
      else if (c == "hertz-creep") contact = ContactModel::HertzCreep;
      else fail("--contact: must be corresponding or hertz-creep, got '" + c + "'");
    } else if (a == "-h" || a == "--help") {
      std::printf(
          "usage: bench_solve --modes FILE [--rail-element M] [--approach M] [--track ladder|slab] [--dt S]\n"
          "                   [--gamma G] [--contact corresponding|hertz-creep] [--cars N] [--solves N] "
          "[--repeat N]\n");
      return 0;
    } else {
      fail("unknown argument '" + a + "' (--help)");
    }
  }
  if (modes_path.empty()) fail("--modes FILE is required (python3 bench/make_bench_modes.py)");
  if (!(rail_element > 0)) fail("--rail-element: must be > 0 m");
  if (!(dt > 0)) fail("--dt: must be > 0 s");
  if (gamma >= 0 ? !(gamma >= 0.5 && gamma <= 1.0) : gamma != -1.0) fail("--gamma: 0.5 .. 1");
  if (cars < 1 || solves < 1 || repeat < 1) fail("--cars, --solves, --repeat: integers >= 1");
  if (gamma < 0) gamma = contact == ContactModel::Corresponding ? kConstraintNewmarkGamma : 0.5;

  // the model as bench_coupled builds it (smooth rails: the matrix does not depend on them)
  const ModalBridge bridge = read_modes_csv(modes_path);
  TrackSpec spec;
  spec.type = track_type;
  spec.approach = approach;
  spec.spans = {27.0, 27.0, 27.0};
  spec.rail.element_length = rail_element;
  const TrackBridgeModel track = build_track(spec, &bridge);
  const Train train = uniform_train(metro_b_car(CarParams()), cars, CarParams().car_length);
  const RailIrregularity irr;
  CoupledOptions opt;
  opt.speed = 80.0 / 3.6;
  opt.dt = dt;
  opt.contact = contact;
  opt.gamma = gamma;
  opt.beta = (gamma + 0.5) * (gamma + 0.5) / 4.0;
  opt.x_front_start = track.bridge_begin - 1.0;
  opt.x_last_end = track.bridge_end + 1.0;
  const CoupledModel model(track, train, irr, opt);
  SparseMatrix keff = model.K_tb + model.newmark.a0 * track.M + model.newmark.a1 * track.C;  // as the model's
  keff.makeCompressed();
  const int n = static_cast<int>(keff.rows());
  std::printf("problem: %s track, %d bridge modes, rail elements %g m, approach %g m, dt %g s, gamma %g\n",
              to_string(track_type), bridge.modes(), rail_element, approach, dt, gamma);
  std::printf("dofs_track_bridge: %d (modal %d), nnz(K_eff) %ld\n", n, track.n_modes, static_cast<long>(keff.nonZeros()));
  std::printf("coupled model's solver: %s\n", model.solver->name().c_str());
  std::printf("solves per repeat: %d, repeats: %d\n", solves, repeat);
  std::fflush(stdout);

  std::vector<Candidate> cands;
  auto add = [&](const std::string& name, auto make) {
    Candidate c;
    c.name = name;
    const auto t0 = Clock::now();
    auto holder = make();
    c.setup_s = seconds_since(t0);
    c.what = holder->describe();
    auto shared = std::shared_ptr<std::remove_reference_t<decltype(*holder)>>(std::move(holder));
    c.solve = [shared](const Vec& b, Vec& x) { shared->solve(b, x); };
    cands.push_back(std::move(c));
  };
  struct Lib {
    std::unique_ptr<LinearSolver> s;
    void solve(const Vec& b, Vec& x) { s->solve(b, x); }
    std::string describe() const { return s->name(); }
  };
  auto lib = [&](SolverKind k) {
    auto h = std::make_unique<Lib>();
    h->s = make_solver(k);
    h->s->compute(keff);
    return h;
  };
  auto chol = [&](int super, CholmodSolve how, int nmethods = 0, bool ll = false) {
    auto h = std::make_unique<CholmodVariant>(super, how, nmethods, ll);
    h->compute(keff);
    h->name_last(track.first_modal_dof);
    return h;
  };
  add("today: CHOLMOD (AUTO), solve2 A", [&] { return lib(SolverKind::Cholmod); });
  add("CHOLMOD AUTO, solve2 A (its choice)", [&] { return chol(CHOLMOD_AUTO, CholmodSolve::A); });
  add("CHOLMOD simplicial, solve2 A", [&] { return chol(CHOLMOD_SIMPLICIAL, CholmodSolve::A); });
  add("CHOLMOD supernodal, solve2 A", [&] { return chol(CHOLMOD_SUPERNODAL, CholmodSolve::A); });
  add("CHOLMOD simplicial LL', solve2 A", [&] { return chol(CHOLMOD_SIMPLICIAL, CholmodSolve::A, 0, true); });
  add("CHOLMOD simplicial, every ordering, solve2 A",
      [&] { return chol(CHOLMOD_SIMPLICIAL, CholmodSolve::A, CHOLMOD_MAXMETHODS); });
  add("CHOLMOD simplicial, stages LD, Lt", [&] { return chol(CHOLMOD_SIMPLICIAL, CholmodSolve::Stages); });
  add("CHOLMOD simplicial factor, own loops", [&] { return chol(CHOLMOD_SIMPLICIAL, CholmodSolve::OwnLoops); });
  add("profile LDL', RCM, wide DOFs last", [&] {
    auto h = std::make_unique<ProfileLdlt>();
    h->compute(keff);
    return h;
  });
  add("banded LDL' + dense border (Schur)", [&] {
    auto h = std::make_unique<BandedBorder>();
    h->compute(keff);
    return h;
  });
  add("library: CholmodSimplicial", [&] { return lib(SolverKind::CholmodSimplicial); });
  for (int th : {1, 2})
    add(std::string("simplicial factor, own loops split in two subtrees, ") + (th == 1 ? "1 thread" : "2 threads"), [&, th] {
      auto h = std::make_unique<SplitTwo>(th);
      h->compute(keff);
      return h;
    });
  // the wheels' load at mid-run (every wheelset of the train on the track, forces of a loaded
  // wheel): its pattern for the sparse solve
  Vec load = Vec::Zero(n);
  {
    Placement p;
    model.place(model.ref0 + model.options.speed * 0.5 * static_cast<double>(model.steps) * dt, p);
    std::vector<WheelForces> f(model.nws);
    for (auto& w : f) {
      w.P[0] = w.P[1] = 7.0e4;
      w.Fy[0] = 5.0e3;
      w.Fy[1] = -5.0e3;
    }
    model.add_track_load(p, f, load);
  }
  {
    Candidate c;
    c.name = "simplicial, sparse load (the wheels at mid-run), on its reach";
    const auto t0 = Clock::now();
    auto h = std::make_shared<SparseLoadSolve>(keff, load);
    c.setup_s = seconds_since(t0);
    c.solve = [h](const Vec& rhs, Vec& x) { h->solve(rhs, x); };
    c.rhs = &load;
    Vec tmp;
    h->solve(load, tmp);
    c.what = h->describe();
    c.reach = [h] { return h->reach(); };
    cands.push_back(std::move(c));
  }

  // right-hand side: a fixed pseudo-random load (the solve's cost does not depend on its values)
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Vec b(n);
  for (int i = 0; i < n; ++i) b[i] = 1e4 * uni(rng);
  Vec x0, x;
  cands[0].solve(b, x0);
  const double anorm = [&] {  // ‖K̂‖∞ of the symmetric matrix (both triangles stored)
    Vec rows = Vec::Zero(n);
    for (int j = 0; j < n; ++j)
      for (SparseMatrix::InnerIterator it(keff, j); it; ++it) rows[it.row()] += std::fabs(it.value());
    return rows.maxCoeff();
  }();
  for (auto& c : cands) {
    if (c.rhs) {  // a partial solve: against today's full solve of the same load, on its reach
      Vec full;
      cands[0].solve(*c.rhs, full);
      c.solve(*c.rhs, x);
      double d = 0;
      for (int i : c.reach()) d = std::max(d, std::fabs(x[i] - full[i]));
      c.diff = d / full.lpNorm<Eigen::Infinity>();
      c.residual = std::nan("");
      continue;
    }
    c.solve(b, x);
    c.diff = (x - x0).lpNorm<Eigen::Infinity>() / x0.lpNorm<Eigen::Infinity>();
    const Vec r = keff * x - b;
    c.residual = r.lpNorm<Eigen::Infinity>() / (anorm * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>());
  }
  for (int r = 0; r < repeat; ++r)
    for (auto& c : cands) {
      const Vec& rhs = c.rhs ? *c.rhs : b;
      const auto t0 = Clock::now();
      for (int k = 0; k < solves; ++k) c.solve(rhs, x);
      c.us.push_back(seconds_since(t0) * 1e6 / solves);
    }
  const double ref = median(cands[0].us);
  std::printf("\n| candidate | factor | setup s | us/solve median | min | max | ratio to today | |x - x_today|/|x_today| | residual |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& c : cands) {
    const double med = median(c.us);
    std::printf("| %s | %s | %.4f | %.2f | %.2f | %.2f | %.3f | %.1e | %.1e |\n", c.name.c_str(), c.what.c_str(),
                c.setup_s, med, *std::min_element(c.us.begin(), c.us.end()), *std::max_element(c.us.begin(), c.us.end()),
                med / ref, c.diff, c.residual);
  }
  return 0;
}
