#include "tblad/linear_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>

#include "tblad/errors.hpp"

namespace tblad {
namespace {

class CholmodSolver final : public LinearSolver {
 public:
  CholmodSolver() { chol_.setMode(Eigen::CholmodSupernodalLLt); }
  void analyze(const SparseMatrix& a) override {
    chol_.analyzePattern(a);
    analysed_ = true;
  }
  void factorize(const SparseMatrix& a) override {
    if (!analysed_) analyze(a);
    chol_.factorize(a);
    if (chol_.info() != Eigen::Success)
      throw SimulationError(
          "CHOLMOD: the matrix is not positive definite (an unsupported rigid-body motion, a zero or "
          "negative stiffness or mass?)");
  }
  void solve(const Vec& b, Vec& x) override { x = chol_.solve(b); }
  void solve(const Mat& b, Mat& x) override { x = chol_.solve(b); }
  std::string name() const override { return "CHOLMOD supernodal Cholesky"; }

 private:
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> chol_;
  bool analysed_ = false;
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
    case SolverKind::Cholmod: return std::make_unique<CholmodSolver>();
    case SolverKind::Umfpack: return std::make_unique<UmfpackSolver>();
  }
  throw InputError("solver", "unknown solver kind");
}

}  // namespace tblad
