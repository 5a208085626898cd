/// \file band_matrix.cpp
/// BandMatrix: LAPACK band storage and its LU (dgbtrf, dgbtrs).
#include "tblad/band_matrix.hpp"

#include <algorithm>

extern "C" {
void dgbtrf_(const int* m, const int* n, const int* kl, const int* ku, double* ab, const int* ldab, int* ipiv,
             int* info);
void dgbtrs_(const char* trans, const int* n, const int* kl, const int* ku, const int* nrhs, const double* ab,
             const int* ldab, const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_len);
}

namespace tblad {

void BandMatrix::resize(int n, int kl, int ku) {
  n_ = n;
  kl_ = std::max(0, std::min(kl, n - 1));
  ku_ = std::max(0, std::min(ku, n - 1));
  ld_ = 2 * kl_ + ku_ + 1;
  ab_.assign(static_cast<size_t>(ld_) * static_cast<size_t>(std::max(n, 1)), 0.0);
  piv_.assign(static_cast<size_t>(std::max(n, 1)), 0);
}

void BandMatrix::set_zero() { std::fill(ab_.begin(), ab_.end(), 0.0); }

void BandMatrix::multiply(const Vec& x, Vec& y) const {
  y.setZero(n_);
  for (int j = 0; j < n_; ++j) {
    const double xj = x[j];
    if (xj == 0.0) continue;
    const double* col = ab_.data() + static_cast<size_t>(j) * ld_ + kl_ + ku_ - j;
    const int i0 = std::max(0, j - ku_), i1 = std::min(n_ - 1, j + kl_);
    for (int i = i0; i <= i1; ++i) y[i] += col[i] * xj;
  }
}

bool BandMatrix::factor() {
  if (n_ == 0) return true;
  int info = 0;
  dgbtrf_(&n_, &n_, &kl_, &ku_, ab_.data(), &ld_, piv_.data(), &info);
  return info == 0;
}

void BandMatrix::solve(Vec& b) const {
  if (n_ == 0) return;
  const char trans = 'N';
  const int nrhs = 1;
  int info = 0;
  dgbtrs_(&trans, &n_, &kl_, &ku_, &nrhs, ab_.data(), &ld_, piv_.data(), b.data(), &n_, &info, 1);
}

}  // namespace tblad
