#pragma once
/// \file sparse.hpp
/// Sparse matrix types and assembly helpers shared by every submodel.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

namespace tblad {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
/// Column-major compressed sparse matrix with int indices (what CHOLMOD/UMFPACK's int interfaces take).
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Triplet = Eigen::Triplet<double, int>;

/// Collects (row, col, value) entries; duplicates are summed when the matrix is built.
class TripletList {
 public:
  void add(int row, int col, double value) {
    if (value != 0.0) entries_.emplace_back(row, col, value);
  }
  /// Scatter a dense element matrix `ke` onto the global DOFs `dofs` (a DOF < 0 is a fixed one, skipped).
  template <class Derived, class Index>
  void add_block(const Eigen::MatrixBase<Derived>& ke, const std::vector<Index>& dofs) {
    for (int a = 0; a < static_cast<int>(dofs.size()); ++a) {
      if (dofs[a] < 0) continue;
      for (int b = 0; b < static_cast<int>(dofs.size()); ++b) {
        if (dofs[b] < 0) continue;
        add(static_cast<int>(dofs[a]), static_cast<int>(dofs[b]), ke(a, b));
      }
    }
  }
  /// Adds a spring of stiffness k between two linear combinations of DOFs: energy ½k(gᵀu)².
  void add_outer(const std::vector<int>& dofs, const std::vector<double>& g, double k) {
    for (size_t a = 0; a < dofs.size(); ++a)
      for (size_t b = 0; b < dofs.size(); ++b) add(dofs[a], dofs[b], k * g[a] * g[b]);
  }
  SparseMatrix build(int n) const { return build(n, n); }
  SparseMatrix build(int rows, int cols) const {
    SparseMatrix m(rows, cols);
    m.setFromTriplets(entries_.begin(), entries_.end());
    m.makeCompressed();
    return m;
  }
  const std::vector<Triplet>& entries() const { return entries_; }
  void append(const TripletList& other, int row_offset = 0, int col_offset = 0) {
    for (const auto& t : other.entries_)
      entries_.emplace_back(t.row() + row_offset, t.col() + col_offset, t.value());
  }
  void clear() { entries_.clear(); }

 private:
  std::vector<Triplet> entries_;
};

}  // namespace tblad
