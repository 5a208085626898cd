#pragma once
/// \file band_matrix.hpp
/// A general square band matrix in LAPACK's band storage, with its LU factorisation with partial
/// pivoting (LAPACK dgbtrf / dgbtrs). The coupled step's channel matrices are banded: a wheel
/// couples only with the wheels within the track flexibility's window, its own car (the vehicle's
/// flexibility) and the continued rail's reach, so with the channels in train order their cost is
/// linear in the number of cars instead of cubic.
#include <vector>

#include "tblad/sparse.hpp"

namespace tblad {

class BandMatrix {
 public:
  /// n × n with kl sub- and ku super-diagonals (clamped to n − 1); all entries zero.
  void resize(int n, int kl, int ku);
  void set_zero();
  int size() const { return n_; }
  int lower() const { return kl_; }
  int upper() const { return ku_; }
  /// Whether (i, j) lies within the band.
  bool in_band(int i, int j) const { return j - i <= ku_ && i - j <= kl_; }
  /// Entry (i, j), which must lie within the band (the caller checks with in_band).
  double& at(int i, int j) { return ab_[static_cast<size_t>(j) * ld_ + (kl_ + ku_ + i - j)]; }
  double at(int i, int j) const { return ab_[static_cast<size_t>(j) * ld_ + (kl_ + ku_ + i - j)]; }
  /// y = this · x.
  void multiply(const Vec& x, Vec& y) const;
  /// Columns of row i within the band: [first, last].
  int row_first(int i) const { return i - kl_ > 0 ? i - kl_ : 0; }
  int row_last(int i) const { return i + ku_ < n_ - 1 ? i + ku_ : n_ - 1; }
  /// LU with partial pivoting in place; false if the matrix is singular (a zero pivot).
  bool factor();
  /// Solves this · x = b with the factors (b overwritten by x).
  void solve(Vec& b) const;

 private:
  int n_ = 0, kl_ = 0, ku_ = 0, ld_ = 1;  // ld = 2·kl + ku + 1: the kl rows above for the LU's fill
  std::vector<double> ab_;
  std::vector<int> piv_;
};

}  // namespace tblad
