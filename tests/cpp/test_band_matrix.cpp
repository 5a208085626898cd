// BandMatrix (LAPACK band storage, dgbtrf / dgbtrs), the coupled step's channel matrices, against
// the same matrix held dense: its band as asked for (clamped to n − 1), its product and its solve.
#include <algorithm>
#include <cstdio>

#include <Eigen/Dense>

#include "check.hpp"
#include "tblad/band_matrix.hpp"

using namespace tblad;

namespace {

// A dense n × n matrix with kl sub- and ku super-diagonals (the rest zero), strictly diagonally
// dominant (so nonsingular, and its LU's round-off is of the order of the machine epsilon), with
// entries that are neither symmetric nor equal, so that a transposed or shifted entry shows.
Mat banded(int n, int kl, int ku) {
  Mat a = Mat::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - kl); j <= std::min(n - 1, i + ku); ++j)
      a(i, j) = i == j ? 10.0 + i : 1.0 / (1.0 + 3 * i + 7 * j);
  return a;
}

}  // namespace

TEST(band_matrix_products_and_solves_equal_the_dense_ones) {
  // For every size 1..6 and every band asked for, up to past n − 1 (the coupled step asks for
  // 3·wheelset_band + 2, which reaches nch − 1 when every wheelset interacts with every other):
  // lower() / upper() are the band clamped to [0, n − 1]; the band matrix filled from the dense one
  // through at() gives the dense product A·x, and after factor() the dense solve A⁻¹·b. Tolerances:
  // the product is a sum of at most 6 terms of order 10, exact to a few ulps (1e-13 absolute); the
  // solve of a strictly diagonally dominant matrix (condition number < 3 here) to 1e-12 of |x|.
  int cases = 0;
  for (int n = 1; n <= 6; ++n)
    for (int kl = 0; kl <= n + 1; ++kl)
      for (int ku = 0; ku <= n + 1; ++ku) {
        CAPTURE(n);
        CAPTURE(kl);
        CAPTURE(ku);
        const int kl_eff = std::min(kl, n - 1), ku_eff = std::min(ku, n - 1);
        const Mat a = banded(n, kl_eff, ku_eff);
        BandMatrix b;
        b.resize(n, kl, ku);
        CHECK(b.size() == n);
        CHECK(b.lower() == kl_eff);
        CHECK(b.upper() == ku_eff);
        for (int i = 0; i < n; ++i) {
          CHECK(b.row_first(i) == std::max(0, i - kl_eff));
          CHECK(b.row_last(i) == std::min(n - 1, i + ku_eff));
          for (int j = 0; j < n; ++j) {
            CHECK(b.in_band(i, j) == (j - i <= ku_eff && i - j <= kl_eff));
            if (b.in_band(i, j)) b.at(i, j) = a(i, j);
          }
        }
        Vec x(n), y;
        for (int i = 0; i < n; ++i) x[i] = 1.0 - 0.3 * i + (i % 2 ? 0.5 : 0.0);
        b.multiply(x, y);
        const Vec y_dense = a * x;
        REQUIRE(y.size() == n);
        CHECK_NEAR((y - y_dense).cwiseAbs().maxCoeff(), 0.0, 1e-13);
        REQUIRE(b.factor());
        Vec sol = y_dense;
        b.solve(sol);
        const Vec sol_dense = a.partialPivLu().solve(y_dense);
        CHECK_NEAR((sol - sol_dense).cwiseAbs().maxCoeff(), 0.0, 1e-12 * sol_dense.cwiseAbs().maxCoeff());
        CHECK_NEAR((sol - x).cwiseAbs().maxCoeff(), 0.0, 1e-12 * x.cwiseAbs().maxCoeff());
        ++cases;
      }
  std::printf("  %d sizes and bands, products and solves equal the dense ones\n", cases);
}

TEST(a_singular_band_matrix_is_reported_by_factor) {
  // A zero column makes the matrix singular: dgbtrf's info > 0, which factor() reports as false
  // (the coupled step then leaves the Newton iteration and reports the residual).
  BandMatrix b;
  b.resize(3, 1, 1);
  b.at(0, 0) = 1.0;
  b.at(1, 0) = 2.0;
  b.at(2, 2) = 3.0;
  CHECK(!b.factor());
}
