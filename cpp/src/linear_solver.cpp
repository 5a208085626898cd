#include "tblad/linear_solver.hpp"

#include <algorithm>
#include <Eigen/UmfPackSupport>

#include "tblad/cholmod_view.hpp"
#include "tblad/errors.hpp"

namespace tblad {
namespace {

// CHOLMOD through its C API: the symbolic analysis is kept, the numeric factorisation redone on
// factorize(), and solve() reuses CHOLMOD's workspaces (cholmod_solve2), so a per-step solve
// allocates nothing. `supernodal`: CHOLMOD_AUTO (CHOLMOD's choice, by the factorisation's flops per
// nonzero of L: supernodal where the factorisation has dense blocks to hand to the BLAS) or
// CHOLMOD_SIMPLICIAL (LDLᵀ by columns, SolverKind::CholmodSimplicial).
class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(int supernodal) : simplicial_(supernodal == CHOLMOD_SIMPLICIAL) {
    cholmod_start(&c_);
    c_.supernodal = supernodal;
    c_.print = 0;
  }
  ~CholmodSolver() override {
    if (factor_) cholmod_free_factor(&factor_, &c_);
    if (x_) cholmod_free_dense(&x_, &c_);
    if (y_) cholmod_free_dense(&y_, &c_);
    if (e_) cholmod_free_dense(&e_, &c_);
    cholmod_finish(&c_);
  }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  void analyze(const SparseMatrix& a) override {
    if (factor_) cholmod_free_factor(&factor_, &c_);
    cholmod_sparse view = cholmod_lower_view(a);
    factor_ = cholmod_analyze(&view, &c_);
    if (!factor_) throw SimulationError("CHOLMOD: symbolic analysis failed");
    n_ = static_cast<int>(a.rows());
  }
  void factorize(const SparseMatrix& a) override {
    if (!factor_) analyze(a);
    cholmod_sparse view = cholmod_lower_view(a);
    cholmod_factorize(&view, factor_, &c_);
    if (c_.status != CHOLMOD_OK || factor_->minor < factor_->n || !ldlt_pivots_positive())
      throw SimulationError(
          "CHOLMOD: the matrix is not positive definite (an unsupported rigid-body motion, a zero or "
          "negative stiffness or mass?)");
  }
  void solve(const Vec& b, Vec& x) override {
    x.resize(n_);
    solve_raw(b.data(), x.data(), 1);
  }
  void solve(const Mat& b, Mat& x) override {
    x.resize(n_, b.cols());
    solve_raw(b.data(), x.data(), static_cast<int>(b.cols()));
  }
  std::string name() const override { return simplicial_ ? "CHOLMOD simplicial LDLT" : "CHOLMOD Cholesky"; }

 private:
  // A simplicial LDLᵀ factorisation goes on past a negative pivot (only a zero one stops it, where
  // LLᵀ stops at any pivot ≤ 0): D, the first entry of each column, must be > 0.
  bool ldlt_pivots_positive() const {
    if (factor_->is_super || factor_->is_ll) return true;
    const int* p = static_cast<const int*>(factor_->p);
    const double* x = static_cast<const double*>(factor_->x);
    for (size_t j = 0; j < factor_->n; ++j)
      if (!(x[p[j]] > 0.0)) return false;
    return true;
  }
  void solve_raw(const double* b, double* x, int ncols) {
    if (!factor_) throw SimulationError("CHOLMOD: solve before factorize");
    cholmod_dense bd{};
    bd.nrow = n_;
    bd.ncol = ncols;
    bd.nzmax = static_cast<size_t>(n_) * ncols;
    bd.d = n_;
    bd.x = const_cast<double*>(b);
    bd.xtype = CHOLMOD_REAL;
    bd.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* xp = x_;
    if (!cholmod_solve2(CHOLMOD_A, factor_, &bd, nullptr, &xp, nullptr, &y_, &e_, &c_))
      throw SimulationError("CHOLMOD: solve failed");
    x_ = xp;
    std::copy(static_cast<double*>(x_->x), static_cast<double*>(x_->x) + static_cast<size_t>(n_) * ncols, x);
  }
  bool simplicial_;
  cholmod_common c_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;
  int n_ = 0;
};

class UmfpackSolver final : public LinearSolver {
 public:
  void analyze(const SparseMatrix& a) override {
    lu_.analyzePattern(a);
    analysed_ = true;
  }
  void factorize(const SparseMatrix& a) override {
    if (!analysed_) analyze(a);
    lu_.factorize(a);
    if (lu_.info() != Eigen::Success) throw SimulationError("UMFPACK: the matrix is singular");
  }
  void solve(const Vec& b, Vec& x) override { x = lu_.solve(b); }
  void solve(const Mat& b, Mat& x) override { x = lu_.solve(b); }
  std::string name() const override { return "UMFPACK LU"; }

 private:
  Eigen::UmfPackLU<SparseMatrix> lu_;
  bool analysed_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_solver(SolverKind kind) {
  switch (kind) {
    case SolverKind::Cholmod: return std::make_unique<CholmodSolver>(CHOLMOD_AUTO);
    case SolverKind::Umfpack: return std::make_unique<UmfpackSolver>();
    case SolverKind::CholmodSimplicial: return std::make_unique<CholmodSolver>(CHOLMOD_SIMPLICIAL);
  }
  throw InputError("solver", "unknown solver kind");
}

}  // namespace tblad
