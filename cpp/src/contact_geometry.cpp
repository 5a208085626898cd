// The contact-geometry table of the hertz-creep law (contact_geometry.hpp).
#include "tblad/contact_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tblad/contact.hpp"
#include "tblad/errors.hpp"

namespace tblad {
namespace {

// Fritsch–Carlson monotone slopes (as SciPy's PchipInterpolator): interior nodes the weighted
// harmonic mean of the neighbouring secants (0 at a local extremum), end nodes the shape-preserving
// three-point formula.
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& v) {
  const size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  std::vector<double> h(n - 1), del(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    del[k] = (v[k + 1] - v[k]) / h[k];
  }
  if (n == 2) {
    d[0] = d[1] = del[0];
    return d;
  }
  for (size_t k = 1; k + 1 < n; ++k) {
    if (del[k - 1] * del[k] <= 0.0) continue;
    const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
    d[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
  }
  auto end = [](double h0, double h1, double m0, double m1) {
    double e = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if ((e > 0) != (m0 > 0) || m0 == 0.0) return 0.0;
    if ((m0 > 0) != (m1 > 0) && std::fabs(e) > 3.0 * std::fabs(m0)) e = 3.0 * m0;
    return e;
  };
  d[0] = end(h[0], h[1], del[0], del[1]);
  d[n - 1] = end(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
  return d;
}

void check_column(const std::string& name, const std::vector<double>& c, size_t n, bool positive) {
  if (c.size() != n)
    throw InputError(name, "needs one value per y node (" + std::to_string(n) + "), got " +
                               std::to_string(c.size()));
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(c[k]) || (positive && !(c[k] > 0.0)))
      throw InputError(name + "[" + std::to_string(k) + "]",
                       std::string("must be finite") + (positive ? " and > 0" : "") + ", got " +
                           std::to_string(c[k]));
  }
}

}  // namespace

ContactGeometryTable::ContactGeometryTable(ContactGeometryColumns c, double young, double poisson)
    : columns_(std::move(c)), young_(young), poisson_(poisson) {
  check::positive("young", young, "Pa");
  if (!(poisson >= 0.0 && poisson <= 0.5))
    throw InputError("poisson", "must be in [0, 0.5] (Kalker's table), got " + std::to_string(poisson));
  const ContactGeometryColumns& k = columns_;
  const size_t n = k.y.size();
  if (n < 2) throw InputError("y", "needs at least 2 nodes, got " + std::to_string(n));
  check_column("y", k.y, n, false);
  for (size_t i = 1; i < n; ++i)
    if (!(k.y[i] > k.y[i - 1]))
      throw InputError("y[" + std::to_string(i) + "]", "must increase (m), got " + std::to_string(k.y[i]) +
                                                           " after " + std::to_string(k.y[i - 1]));
  check_column("r_left", k.r_left, n, true);
  check_column("r_right", k.r_right, n, true);
  check_column("delta_left", k.delta_left, n, false);
  check_column("delta_right", k.delta_right, n, false);
  for (size_t i = 0; i < n; ++i)
    if (!(std::fabs(k.delta_left[i]) < 1.5 && std::fabs(k.delta_right[i]) < 1.5))
      throw InputError("delta[" + std::to_string(i) + "]", "contact angles must be within ±1.5 rad");
  check_column("roll", k.roll, n, false);
  check_column("yc_left", k.yc_left, n, false);
  check_column("yc_right", k.yc_right, n, false);
  check_column("A_left", k.A_left, n, true);
  check_column("A_right", k.A_right, n, true);
  check_column("B_left", k.B_left, n, true);
  check_column("B_right", k.B_right, n, true);
  const bool given_G = !k.G_left.empty() || !k.G_right.empty();
  if (given_G) {
    check_column("G_left", k.G_left, n, true);
    check_column("G_right", k.G_right, n, true);
  }
  for (auto& v : values_) v.resize(n);
  for (size_t i = 0; i < n; ++i) {
    values_[kRadius0][i] = k.r_left[i];
    values_[kRadius1][i] = k.r_right[i];
    values_[kDelta0][i] = k.delta_left[i];
    values_[kDelta1][i] = k.delta_right[i];
    values_[kRoll][i] = k.roll[i];
    values_[kYc0][i] = k.yc_left[i];
    values_[kYc1][i] = k.yc_right[i];
    for (int w = 0; w < 2; ++w) {
      const double A = w == 0 ? k.A_left[i] : k.A_right[i], B = w == 0 ? k.B_left[i] : k.B_right[i];
      HertzCoefficients h;
      try {
        h = hertz_coefficients(A, B, young, poisson);
      } catch (const InputError&) {
        throw InputError(std::string(w == 0 ? "B_left[" : "B_right[") + std::to_string(i) + "]",
                         "the curvatures A = " + std::to_string(A) + ", B = " + std::to_string(B) +
                             " 1/m at y = " + std::to_string(k.y[i]) +
                             " m give a contact ellipse outside Kalker's table (0.1 ≤ a/b ≤ 10)");
      }
      values_[kG0 + w][i] = given_G ? (w == 0 ? k.G_left[i] : k.G_right[i]) : h.G;
      values_[kAb0 + w][i] = h.ab;
      values_[kC11_0 + w][i] = h.C11;
      values_[kC22_0 + w][i] = h.C22;
      values_[kC23_0 + w][i] = h.C23;
      values_[kC33_0 + w][i] = h.C33;
    }
  }
  for (int f = 0; f < kFields; ++f) slopes_[f] = pchip_slopes(k.y, values_[f]);
}

void ContactGeometryTable::evaluate(double y, Point& out) const {
  const std::vector<double>& x = columns_.y;
  const size_t n = x.size();
  if (!(y > x.front())) {  // the end values (also for a NaN y: the law's checks name the state)
    for (int f = 0; f < kFields; ++f) {
      out.v[f] = values_[f].front();
      out.dv[f] = 0.0;
    }
    return;
  }
  if (y >= x.back()) {
    for (int f = 0; f < kFields; ++f) {
      out.v[f] = values_[f].back();
      out.dv[f] = 0.0;
    }
    return;
  }
  const size_t k = std::min<size_t>(n - 2, std::upper_bound(x.begin(), x.end(), y) - x.begin() - 1);
  const double h = x[k + 1] - x[k], t = (y - x[k]) / h, t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  const double g00 = (6 * t2 - 6 * t) / h, g10 = 3 * t2 - 4 * t + 1, g01 = (-6 * t2 + 6 * t) / h,
               g11 = 3 * t2 - 2 * t;
  for (int f = 0; f < kFields; ++f) {
    const double y0 = values_[f][k], y1 = values_[f][k + 1];
    const double d0 = slopes_[f][k], d1 = slopes_[f][k + 1];
    out.v[f] = h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1;
    out.dv[f] = g00 * y0 + g10 * d0 + g01 * y1 + g11 * d1;
  }
}

ContactGeometryTable ContactGeometryTable::conical(double conicity, double wheel_radius,
                                                   double rail_profile_radius, double young,
                                                   double poisson, double b0, double r0, double y_max,
                                                   int n) {
  check::positive("conicity", conicity, "(–)");
  check::positive("wheel_radius", wheel_radius, "m");
  check::positive("rail_profile_radius", rail_profile_radius, "m");
  check::positive("b0", b0, "m");
  check::positive("r0", r0, "m");
  check::positive("y_max", y_max, "m");
  if (!(y_max < r0 / conicity))
    throw InputError("y_max", "must be below r0/conicity (the radii stay positive)");
  if (n < 2 || n > 100000) throw InputError("n", "must be in [2, 100000], got " + std::to_string(n));
  ContactGeometryColumns c;
  const double G = hertz_constant(wheel_radius);
  for (int i = 0; i < n; ++i) {
    const double y = -y_max + 2.0 * y_max * i / (n - 1);
    const double phi = conicity * y / b0;
    c.y.push_back(y);
    c.r_left.push_back(r0 + conicity * y);
    c.r_right.push_back(r0 - conicity * y);
    c.delta_left.push_back(std::atan(phi));
    c.delta_right.push_back(std::atan(-phi));
    c.roll.push_back(phi);
    c.yc_left.push_back(b0 + y);
    c.yc_right.push_back(-b0 + y);
    c.A_left.push_back(0.5 / wheel_radius);
    c.A_right.push_back(0.5 / wheel_radius);
    c.B_left.push_back(0.5 / rail_profile_radius);
    c.B_right.push_back(0.5 / rail_profile_radius);
    c.G_left.push_back(G);
    c.G_right.push_back(G);
  }
  return ContactGeometryTable(std::move(c), young, poisson);
}

}  // namespace tblad
