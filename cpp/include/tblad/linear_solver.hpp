#pragma once
/// \file linear_solver.hpp
/// Sparse direct solvers behind one interface (after Chrono's FactorizeMatrix/SolveSystem):
/// analyse the pattern once, factorise when the values change, solve per step.
#include <memory>
#include <string>
#include "tblad/sparse.hpp"

namespace tblad {

enum class SolverKind {
  Cholmod,  ///< CHOLMOD Cholesky (supernodal or simplicial, CHOLMOD's choice), symmetric positive definite
  Umfpack,  ///< UMFPACK LU, for general square matrices
  /// CHOLMOD simplicial LDLᵀ, symmetric positive definite: for a matrix factorised once and solved
  /// many times (the coupled step's track–bridge system), whose solve by columns is the faster
  /// one where CHOLMOD_AUTO would choose supernodal for the factorisation's sake (bench_solve)
  CholmodSimplicial,
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// Symbolic analysis of the sparsity pattern of `a` (n×n). Call again only if the pattern changes.
  virtual void analyze(const SparseMatrix& a) = 0;
  /// Numeric factorisation of `a`, which must have the pattern last analysed.
  /// Throws SimulationError if the matrix is singular or (CHOLMOD) not positive definite.
  virtual void factorize(const SparseMatrix& a) = 0;
  /// Solves a·x = b with the last factorisation (b, x of length n).
  virtual void solve(const Vec& b, Vec& x) = 0;
  /// Solves for several right-hand sides at once (columns of b).
  virtual void solve(const Mat& b, Mat& x) = 0;
  virtual std::string name() const = 0;
  /// analyze() followed by factorize().
  void compute(const SparseMatrix& a) {
    analyze(a);
    factorize(a);
  }
};

/// Makes a solver of the given kind.
std::unique_ptr<LinearSolver> make_solver(SolverKind kind);

}  // namespace tblad
