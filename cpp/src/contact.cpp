// The hertz-creep wheel–rail contact law (contact.hpp; signs in docs/vehicle.md).
#include "tblad/contact.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "tblad/errors.hpp"

namespace tblad {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Kalker's table (Kalker 1990, Table E3; the same values as in his 1967 thesis), columns
// g = a/b = 0.1 … 1.0, then a/b = 1/0.9 … 1/0.1 (the table's b/a = 0.9 … 0.1); rows ν = 0, 0.25, 0.5.
constexpr int kCols = 19;
constexpr double kNu[3] = {0.0, 0.25, 0.5};
constexpr double kC11[3][kCols] = {
    {2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37, 4.84,
     5.57, 6.96, 10.7},
    {3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12, 4.22, 4.36, 4.54, 4.78, 5.10, 5.57,
     6.34, 7.78, 11.7},
    {4.85, 4.81, 4.80, 4.82, 4.83, 4.91, 4.97, 5.05, 5.12, 5.20, 5.30, 5.42, 5.58, 5.80, 6.11, 6.57,
     7.34, 8.82, 12.9}};
constexpr double kC22[3][kCols] = {
    {2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37, 4.84,
     5.57, 6.96, 10.7},
    {2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67, 3.81, 3.99, 4.21, 4.50, 4.90, 5.48,
     6.40, 8.14, 12.8},
    {2.53, 2.66, 2.81, 2.98, 3.14, 3.31, 3.48, 3.65, 3.82, 3.98, 4.16, 4.39, 4.67, 5.04, 5.56, 6.31,
     7.51, 9.79, 16.0}};
constexpr double kC23[3][kCols] = {
    {0.334, 0.483, 0.607, 0.720, 0.827, 0.930, 1.03, 1.13, 1.23, 1.33, 1.44, 1.58, 1.76, 2.01, 2.35,
     2.88, 3.79, 5.72, 12.2},
    {0.473, 0.603, 0.715, 0.823, 0.929, 1.03, 1.14, 1.25, 1.36, 1.47, 1.59, 1.75, 1.95, 2.23, 2.62,
     3.24, 4.32, 6.63, 14.6},
    {0.731, 0.809, 0.889, 0.977, 1.07, 1.18, 1.29, 1.40, 1.51, 1.63, 1.77, 1.94, 2.18, 2.50, 2.96,
     3.70, 5.01, 7.89, 18.0}};
constexpr double kC33[3][kCols] = {
    {6.42, 3.46, 2.49, 2.02, 1.74, 1.56, 1.43, 1.34, 1.27, 1.21, 1.16, 1.10, 1.05, 1.01, 0.958,
     0.912, 0.868, 0.828, 0.795},
    {8.28, 4.27, 2.96, 2.32, 1.93, 1.68, 1.50, 1.37, 1.27, 1.19, 1.11, 1.04, 0.965, 0.892, 0.819,
     0.747, 0.674, 0.601, 0.526},
    {11.7, 5.66, 3.72, 2.77, 2.22, 1.86, 1.60, 1.42, 1.27, 1.16, 1.06, 0.954, 0.852, 0.751, 0.650,
     0.549, 0.446, 0.341, 0.228}};

// Position in the table: column index c and fraction t in [0, 1] towards c + 1.
void table_position(double a_over_b, int& c, double& t) {
  if (a_over_b <= 1.0) {
    const double g = a_over_b;  // nodes 0.1, 0.2, … 1.0 at columns 0 … 9
    c = std::min(8, static_cast<int>(std::floor(g * 10.0 + 1e-12)) - 1);
    c = std::max(c, 0);
    t = (g - 0.1 * (c + 1)) / 0.1;
  } else {
    const double g = 1.0 / a_over_b;  // b/a: nodes 1.0 (col 9), 0.9 (col 10) … 0.1 (col 18)
    // column 9 + k holds b/a = 1 − 0.1 k
    int k = static_cast<int>(std::floor((1.0 - g) * 10.0 + 1e-12));
    k = std::min(std::max(k, 0), 8);
    c = 9 + k;
    t = ((1.0 - 0.1 * k) - g) / 0.1;
  }
  t = std::min(std::max(t, 0.0), 1.0);
}

double interp(const double (&tab)[3][kCols], int c, double t, double nu) {
  const int r = nu <= 0.25 ? 0 : 1;
  const double s = (nu - kNu[r]) / (kNu[r + 1] - kNu[r]);
  const double lo = tab[r][c] + t * (tab[r][c + 1] - tab[r][c]);
  const double hi = tab[r + 1][c] + t * (tab[r + 1][c + 1] - tab[r + 1][c]);
  return lo + s * (hi - lo);
}

// Shape of the Hertz ellipse, independent of the load: eccentricity e of the ellipse and the
// complete elliptic integrals K(e), E(e) for the curvature ratio rho = A_max/A_min ≥ 1.
struct EllipseShape {
  double e = 0, K = 0, E = 0;
};
EllipseShape ellipse_shape(double rho) {
  EllipseShape s;
  if (rho <= 1.0 + 1e-12) {
    s.e = 0.0;
    s.K = s.E = M_PI / 2;
    return s;
  }
  // f(e) = [E/(1−e²) − K]/(K − E) rises from 1 (e → 0) to ∞ (e → 1): bisection on e.
  double lo = 1e-6, hi = 1.0 - 1e-14;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double e = 0.5 * (lo + hi);
    const double K = std::comp_ellint_1(e), E = std::comp_ellint_2(e);
    const double f = (E / (1.0 - e * e) - K) / (K - E);
    (f < rho ? lo : hi) = e;
  }
  s.e = 0.5 * (lo + hi);
  s.K = std::comp_ellint_1(s.e);
  s.E = std::comp_ellint_2(s.e);
  return s;
}

// Memo of the load-independent part of the contact (the ellipse shape and Kalker's C's depend only
// on the radii and ν): hertz_creep_forces is called per wheelset per Newton iteration, and the
// bisection above is what would dominate its cost. The memo is a cache of a pure function, one per
// thread; results do not depend on it.
struct ShapeMemo {
  double r_w = kNaN, r_rail = kNaN, nu = kNaN;
  EllipseShape shape;
  KalkerCoefficients C;
  bool along_x = true;  // long semi-axis along x (rolling direction)
  double a_over_b = 1.0;
};
const ShapeMemo& shape_for(double r_w, double r_rail, double nu) {
  thread_local ShapeMemo m;
  if (!(m.r_w == r_w && m.r_rail == r_rail && m.nu == nu)) {
    const double A = 0.5 / r_w, B = 0.5 / r_rail;
    m.along_x = A <= B;
    m.shape = ellipse_shape(std::max(A, B) / std::min(A, B));
    const double k = std::sqrt(1.0 - m.shape.e * m.shape.e);  // short/long
    m.a_over_b = m.along_x ? 1.0 / k : k;
    m.C = kalker_coefficients(m.a_over_b, nu);
    m.r_w = r_w;
    m.r_rail = r_rail;
    m.nu = nu;
  }
  return m;
}

ContactEllipse ellipse_from_shape(const ShapeMemo& m, double P, double r_w, double r_rail,
                                  double E, double nu) {
  ContactEllipse c;
  if (!(P > 0)) return c;
  const double A = 0.5 / r_w, B = 0.5 / r_rail;
  const double Amin = std::min(A, B);
  const double Estar = E / (2.0 * (1.0 - nu * nu));
  const EllipseShape& s = m.shape;
  double c_long;
  if (s.e == 0.0) {
    c_long = std::cbrt(3.0 * P / (4.0 * Estar * 2.0 * Amin));  // circle: (3PR/4E*)^{1/3}, R = 1/(2A)
  } else {
    c_long = std::cbrt(3.0 * P * (s.K - s.E) / (2.0 * M_PI * Estar * s.e * s.e * Amin));
  }
  const double c_short = c_long * std::sqrt(1.0 - s.e * s.e);
  c.a = m.along_x ? c_long : c_short;
  c.b = m.along_x ? c_short : c_long;
  c.p0 = 3.0 * P / (2.0 * M_PI * c.a * c.b);
  c.approach = c.p0 * c_short * s.K / Estar;
  return c;
}

// The wheelset's lateral force and yaw moment derivatives, summed over its wheels in the order
// [dy, ẏ, ψ, ψ̇], into the contact forces' fields.
void store_lateral_derivatives(const double (&dFy)[4], const double (&dMz)[4], WheelsetContactForces& out) {
  out.dFy_ddy = dFy[0];
  out.dFy_ddy_dot = dFy[1];
  out.dFy_dyaw = dFy[2];
  out.dFy_dyaw_dot = dFy[3];
  out.dMz_ddy = dMz[0];
  out.dMz_ddy_dot = dMz[1];
  out.dMz_dyaw = dMz[2];
  out.dMz_dyaw_dot = dMz[3];
}

// The flange spring of wheel i (0 left, 1 right): the left flange meets the left rail when the
// wheelset moves left (dy, m) beyond the clearance c, the right one beyond −c; the force on the
// wheel Ff (N, + left) and its derivative dFf = ∂Ff/∂dy (N/m). Zero inside the clearance.
void flange_force(const HertzCreepParams& p, int i, double dy, double& Ff, double& dFf) {
  const double c = p.flange_clearance, kf = p.flange_stiffness;
  Ff = dFf = 0.0;
  if (i == 0 && dy > c) {
    Ff = -kf * (dy - c);
    dFf = -kf;
  } else if (i == 1 && dy < -c) {
    Ff = -kf * (dy + c);
    dFf = -kf;
  }
}

// hertz_creep_forces with a contact-geometry table (contact.hpp). Derivatives in the directions
// k = 0 dy, 1 dy_dot, 2 yaw, 3 yaw_dot, 4 the wheel's own dz.
void table_forces(const HertzCreepParams& p, const WheelsetRef& ws, const WheelsetContactState& st,
                  WheelsetContactForces& out) {
  using T = ContactGeometryTable;
  T::Point g;
  p.geometry->evaluate(st.dy, g);
  const double V = st.speed, b0 = ws.b0, r0 = ws.r0, mu = p.friction;
  const double Gs = p.young / (2.0 * (1.0 + p.poisson));
  const double dr = g.v[T::kRadius0] - g.v[T::kRadius1];
  const double ddr = g.dv[T::kRadius0] - g.dv[T::kRadius1];
  out.creep_y = st.dy_dot / V - st.yaw;
  const double dxiy[5] = {0.0, 1.0 / V, -1.0, 0.0, 0.0};
  double dFy[4] = {0, 0, 0, 0}, dMz[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? 1.0 : -1.0;
    const double G = g.v[T::kG0 + i], dG = g.dv[T::kG0 + i];
    const double delta = -st.dz[i];
    double P = 0.0, x = 0.0, dP[5] = {0, 0, 0, 0, 0};
    if (delta > 0.0) {
      x = delta / G;         // P^{2/3}
      P = x * std::sqrt(x);  // (δ/G)^{3/2}
      dP[4] = -1.5 * std::sqrt(delta) / (G * std::sqrt(G));
      dP[0] = -1.5 * P * dG / G;
      out.in_contact[i] = true;
    } else {
      out.in_contact[i] = false;
    }
    out.P[i] = P;
    out.dP_ddz[i] = dP[4];
    out.dP_ddy[i] = dP[0];
    const double xix = -s * (b0 * st.yaw_dot / V + dr / (2.0 * r0));
    out.creep_x[i] = xix;
    const double dxix[5] = {-s * ddr / (2.0 * r0), 0.0, 0.0, -s * b0 / V, 0.0};
    // spin creepage (Garg & Dukkipati's linear wheelset; signs in hertz_creep_forces): δ the
    // track-frame contact angle, γ = δ − s·roll the wheel's own (relative to its axle), both from
    // the table at dy, + where the contact plane rises toward the wheel's field side
    const double dl = g.v[T::kDelta0 + i], ddl = g.dv[T::kDelta0 + i];
    const double cd = std::cos(dl), sd = std::sin(dl);
    double phi = 0.0, dphi[5] = {0, 0, 0, 0, 0};
    if (p.spin) {
      const double gam = dl - s * g.v[T::kRoll], dgam = ddl - s * g.dv[T::kRoll];
      phi = st.yaw_dot * cd / V - s * std::sin(gam) / r0;
      dphi[0] = -st.yaw_dot * sd * ddl / V - s * std::cos(gam) * dgam / r0;
      dphi[3] = cd / V;
    }
    out.creep_spin[i] = phi;
    double Fx = 0.0, Fyc = 0.0, Ms = 0.0;
    double dFx[5] = {0, 0, 0, 0, 0}, dFyc[5] = {0, 0, 0, 0, 0}, dMs[5] = {0, 0, 0, 0, 0};
    if (P > 0.0) {
      const double P23 = x;
      const double ab = g.v[T::kAb0 + i], dab = g.dv[T::kAb0 + i];
      const double C11 = g.v[T::kC11_0 + i], dC11 = g.dv[T::kC11_0 + i];
      const double C22 = g.v[T::kC22_0 + i], dC22 = g.dv[T::kC22_0 + i];
      const double c11 = Gs * ab * C11, c22 = Gs * ab * C22;
      const double f11 = c11 * P23, f22 = c22 * P23;
      // spin coefficients f23 = G_s·(a·b)^{3/2}·C23 ∝ P, f33 = G_s·(a·b)²·C33 ∝ P^{4/3}
      double f23 = 0.0, f33 = 0.0, C23 = 0.0, dC23 = 0.0, C33 = 0.0, dC33 = 0.0, sab = std::sqrt(ab);
      if (p.spin) {
        C23 = g.v[T::kC23_0 + i];
        dC23 = g.dv[T::kC23_0 + i];
        C33 = g.v[T::kC33_0 + i];
        dC33 = g.dv[T::kC33_0 + i];
        f23 = Gs * ab * sab * C23 * P;
        f33 = Gs * ab * ab * C33 * P23 * P23;
      }
      const double fx = -f11 * xix, fy = -f22 * out.creep_y - f23 * phi;  // Kalker linear
      const double ml = f23 * out.creep_y - f33 * phi;                     // spin moment, linear
      const double F = std::sqrt(fx * fx + fy * fy);
      double deps = 0.0;
      const double eps = shen_hedrick_elkins_factor(F, mu * P, &deps);
      Fx = eps * fx;
      Fyc = eps * fy;
      Ms = eps * ml;
      for (int k = 0; k < 5; ++k) {
        double df11 = f11 * (2.0 / 3.0) * dP[k] / P, df22 = f22 * (2.0 / 3.0) * dP[k] / P;
        double df23 = f23 * dP[k] / P, df33 = f33 * (4.0 / 3.0) * dP[k] / P;
        if (k == 0) {
          df11 += Gs * (dab * C11 + ab * dC11) * P23;
          df22 += Gs * (dab * C22 + ab * dC22) * P23;
          if (p.spin) {
            df23 += Gs * (1.5 * sab * dab * C23 + ab * sab * dC23) * P;
            df33 += Gs * (2.0 * ab * dab * C33 + ab * ab * dC33) * P23 * P23;
          }
        }
        const double dfx = -(df11 * xix + f11 * dxix[k]);
        const double dfy = -(df22 * out.creep_y + f22 * dxiy[k]) - (df23 * phi + f23 * dphi[k]);
        const double dml = df23 * out.creep_y + f23 * dxiy[k] - (df33 * phi + f33 * dphi[k]);
        const double dF = F > 0.0 ? (fx * dfx + fy * dfy) / F : 0.0;
        // ε(F, μP) with u = F/(μP): ∂ε/∂P = −(dε/dF)·F/P
        const double de = deps * dF - deps * F / P * dP[k];
        dFx[k] = eps * dfx + fx * de;
        dFyc[k] = eps * dfy + fy * de;
        dMs[k] = eps * dml + ml * de;
      }
    }
    out.M_spin[i] = Ms;
    // the normal force along the contact normal: lateral component −s·P·tan δ on the wheel
    double Fg = 0.0, dFg[5] = {0, 0, 0, 0, 0};
    if (p.gravitational_stiffness) {
      const double td = std::tan(dl);
      Fg = -s * P * td;
      for (int k = 0; k < 5; ++k) dFg[k] = -s * dP[k] * td;
      dFg[0] += -s * P * (1.0 + td * td) * ddl;
    }
    double Ff = 0.0, dFf = 0.0;
    flange_force(p, i, st.dy, Ff, dFf);
    out.Fx[i] = Fx;
    out.Fy[i] = Fyc + Fg + Ff;
    // yaw: −y·Fx of the longitudinal force and the spin moment's component about z (cos δ)
    out.Mz += -s * b0 * Fx + cd * Ms;
    out.dFy_ddz[i] = dFyc[4] + dFg[4];
    out.dMz_ddz[i] = -s * b0 * dFx[4] + cd * dMs[4];
    for (int k = 0; k < 4; ++k) {
      dFy[k] += dFyc[k] + dFg[k];
      dMz[k] += -s * b0 * dFx[k] + cd * dMs[k];
    }
    dMz[0] += -sd * ddl * Ms;
    dFy[0] += dFf;
  }
  store_lateral_derivatives(dFy, dMz, out);
}

}  // namespace

double hertz_constant(double wheel_radius) {
  check::positive("wheel_radius", wheel_radius, "m");
  return 4.57e-8 * std::pow(wheel_radius, -0.149);
}

void HertzCreepParams::validate() const {
  check::positive("conicity", conicity, "(–): a conical tread needs λ > 0");
  check::positive("friction", friction, "(–)");
  check::positive("wheel_radius", wheel_radius, "m");
  check::positive("young", young, "Pa");
  if (!(poisson >= 0.0 && poisson <= 0.5))
    throw InputError("poisson", "must be in [0, 0.5] (Kalker's table), got " + std::to_string(poisson));
  check::positive("rail_profile_radius", rail_profile_radius, "m");
  check::non_negative("flange_clearance", flange_clearance, "m");
  check::non_negative("flange_stiffness", flange_stiffness, "N/m");
  const double A = 0.5 / wheel_radius, B = 0.5 / rail_profile_radius;
  const double rho = std::max(A, B) / std::min(A, B);
  // Kalker's table ends at a/b = 0.1 and 10; b/a ≈ (A/B)^{2/3} (Johnson 1985 §4.2) gives the
  // curvature ratio ~ 30 there.
  if (rho > 25.0)
    throw InputError("rail_profile_radius",
                     "the ratio of the wheel radius and the rail head radius gives a contact "
                     "ellipse outside Kalker's table (0.1 ≤ a/b ≤ 10)");
  if (geometry && !(geometry->young() == young && geometry->poisson() == poisson))
    throw InputError("geometry", "the contact-geometry table was built with E = " +
                                     std::to_string(geometry->young()) + " Pa, ν = " +
                                     std::to_string(geometry->poisson()) + "; the law's young = " +
                                     std::to_string(young) + " Pa, poisson = " + std::to_string(poisson));
}

KalkerCoefficients kalker_coefficients(double a_over_b, double poisson) {
  if (!(a_over_b >= 0.1 - 1e-12 && a_over_b <= 10.0 + 1e-9))
    throw InputError("a_over_b", "Kalker's table covers 0.1 ≤ a/b ≤ 10, got " + std::to_string(a_over_b));
  if (!(poisson >= 0.0 && poisson <= 0.5))
    throw InputError("poisson", "Kalker's table covers 0 ≤ ν ≤ 0.5, got " + std::to_string(poisson));
  int c;
  double t;
  table_position(a_over_b, c, t);
  KalkerCoefficients k;
  k.C11 = interp(kC11, c, t, poisson);
  k.C22 = interp(kC22, c, t, poisson);
  k.C23 = interp(kC23, c, t, poisson);
  k.C33 = interp(kC33, c, t, poisson);
  return k;
}

ContactEllipse hertz_contact_ellipse(double P, double rolling_radius, double rail_profile_radius,
                                     double young, double poisson) {
  check::non_negative("P", P, "N");
  check::positive("rolling_radius", rolling_radius, "m");
  check::positive("rail_profile_radius", rail_profile_radius, "m");
  check::positive("young", young, "Pa");
  if (!(poisson >= 0.0 && poisson <= 0.5))
    throw InputError("poisson", "must be in [0, 0.5], got " + std::to_string(poisson));
  const ShapeMemo& m = shape_for(rolling_radius, rail_profile_radius, poisson);
  return ellipse_from_shape(m, P, rolling_radius, rail_profile_radius, young, poisson);
}

HertzCoefficients hertz_coefficients(double A, double B, double young, double poisson) {
  check::positive("A", A, "1/m (relative curvature along the rolling direction)");
  check::positive("B", B, "1/m (lateral relative curvature)");
  check::positive("young", young, "Pa");
  if (!(poisson >= 0.0 && poisson <= 0.5))
    throw InputError("poisson", "must be in [0, 0.5] (Kalker's table), got " + std::to_string(poisson));
  HertzCoefficients h;
  const bool along_x = A <= B;  // the long semi-axis lies along the direction of smaller curvature
  const double Amin = std::min(A, B);
  const EllipseShape s = ellipse_shape(std::max(A, B) / Amin);
  const double k = std::sqrt(1.0 - s.e * s.e);  // short/long
  h.a_over_b = along_x ? 1.0 / k : k;
  if (!(h.a_over_b >= 0.1 - 1e-12 && h.a_over_b <= 10.0 + 1e-9))
    throw InputError("B", "the curvatures A = " + std::to_string(A) + ", B = " + std::to_string(B) +
                              " 1/m give a contact ellipse a/b = " + std::to_string(h.a_over_b) +
                              " outside Kalker's table (0.1 ≤ a/b ≤ 10)");
  const KalkerCoefficients C = kalker_coefficients(h.a_over_b, poisson);
  h.C11 = C.C11;
  h.C22 = C.C22;
  h.C23 = C.C23;
  h.C33 = C.C33;
  // the ellipse at P = 1 N: semi-axes ∝ P^{1/3}, the approach ∝ P^{2/3}
  const double Estar = young / (2.0 * (1.0 - poisson * poisson));
  const double c_long = s.e == 0.0 ? std::cbrt(3.0 / (4.0 * Estar * 2.0 * Amin))
                                   : std::cbrt(3.0 * (s.K - s.E) / (2.0 * M_PI * Estar * s.e * s.e * Amin));
  const double c_short = c_long * k;
  const double p0 = 3.0 / (2.0 * M_PI * c_long * c_short);
  h.ab = c_long * c_short;
  h.G = p0 * c_short * s.K / Estar;
  return h;
}

CreepCoefficients kalker_creep_coefficients(const HertzCreepParams& p, double P) {
  CreepCoefficients f;
  if (!(P > 0)) return f;
  const ShapeMemo& m = shape_for(p.wheel_radius, p.rail_profile_radius, p.poisson);
  f.ellipse = ellipse_from_shape(m, P, p.wheel_radius, p.rail_profile_radius, p.young, p.poisson);
  const double G = p.young / (2.0 * (1.0 + p.poisson));
  const double ab = f.ellipse.a * f.ellipse.b;
  f.f11 = G * ab * m.C.C11;
  f.f22 = G * ab * m.C.C22;
  f.f23 = G * std::pow(ab, 1.5) * m.C.C23;
  f.f33 = G * ab * ab * m.C.C33;
  return f;
}

double shen_hedrick_elkins_factor(double F, double muP, double* deps_dF) {
  if (!(muP > 0)) {  // no normal load: no tangential force
    if (deps_dF) *deps_dF = 0.0;
    return 0.0;
  }
  const double u = F / muP;
  if (u < 3.0) {
    if (deps_dF) *deps_dF = (-1.0 / 3.0 + 2.0 * u / 27.0) / muP;
    return 1.0 - u / 3.0 + u * u / 27.0;
  }
  if (deps_dF) *deps_dF = -muP / (F * F);
  return muP / F;
}

void hertz_creep_forces(const HertzCreepParams& params, const WheelsetRef& ws,
                        const WheelsetContactState& st, WheelsetContactForces& out) {
  params.validate();
  hertz_creep_forces_validated(params, ws, st, out);
}

void hertz_creep_forces_validated(const HertzCreepParams& params, const WheelsetRef& ws,
                                  const WheelsetContactState& st, WheelsetContactForces& out) {
  check::positive("speed", st.speed, "m/s (the creepages divide by V)");
  check::positive("wheelset.b0", ws.b0, "m");
  check::positive("wheelset.r0", ws.r0, "m");
  out = WheelsetContactForces();
  if (params.geometry) {
    table_forces(params, ws, st, out);
    return;
  }
  // G and G^{3/2} of the wheel radius, memoised per thread (the law calls this per wheelset per
  // Newton iteration; the powers were a tenth of its cost)
  thread_local double memo_r = kNaN, memo_G = kNaN, memo_G15 = kNaN;
  if (!(memo_r == params.wheel_radius)) {
    memo_G = hertz_constant(params.wheel_radius);
    memo_G15 = memo_G * std::sqrt(memo_G);
    memo_r = params.wheel_radius;
  }
  const double G = memo_G, G15 = memo_G15;
  const ShapeMemo& shape = shape_for(params.wheel_radius, params.rail_profile_radius, params.poisson);
  const double Gs = params.young / (2.0 * (1.0 + params.poisson));
  // a·b of the Hertz ellipse per P^{2/3} (its semi-axes grow as P^{1/3}); with P = (δ/G)^{3/2},
  // P^{2/3} = δ/G, so the ellipse needs no cube root per call
  thread_local double memo_E = kNaN, memo_rw = kNaN, memo_rr = kNaN, memo_nu = kNaN, memo_ab = kNaN;
  if (!(memo_E == params.young && memo_rw == params.wheel_radius && memo_rr == params.rail_profile_radius &&
        memo_nu == params.poisson)) {
    const ContactEllipse e1 = ellipse_from_shape(shape, 1.0, params.wheel_radius, params.rail_profile_radius,
                                                 params.young, params.poisson);
    memo_ab = e1.a * e1.b;
    memo_E = params.young;
    memo_rw = params.wheel_radius;
    memo_rr = params.rail_profile_radius;
    memo_nu = params.poisson;
  }
  const double ab1 = memo_ab;
  const double lam = params.conicity, V = st.speed, b0 = ws.b0, r0 = ws.r0;
  out.creep_y = st.dy_dot / V - st.yaw;
  // ∂/∂(dy, dy_dot, yaw, yaw_dot) of the creepages
  const double dxiy[4] = {0.0, 1.0 / V, -1.0, 0.0};
  // the cone's contact angle, constant: γ = δ = atan λ on both wheels (hertz_creep_forces)
  const double cg = params.spin ? 1.0 / std::sqrt(1.0 + lam * lam) : 1.0, sg = lam * cg;
  double dFy[4] = {0, 0, 0, 0}, dMz[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? 1.0 : -1.0;  // left wheel at y = +b0, right at −b0
    // Normal: Hertz spring on the compression δ = −dz.
    const double delta = -st.dz[i];
    double P = 0.0, x = 0.0;
    if (delta > 0.0) {
      x = delta / G;  // P^{2/3}
      P = x * std::sqrt(x);  // (δ/G)^{3/2}
      out.dP_ddz[i] = -1.5 * std::sqrt(delta) / G15;
      out.in_contact[i] = true;
    } else {
      out.in_contact[i] = false;
    }
    out.P[i] = P;
    // Longitudinal creepage: (V − s·b0·yaw_dot − Ω·r_i)/V with Ω = V/r0, r_i = r0 + s·λ·dy.
    const double xix = -s * (b0 * st.yaw_dot / V + lam * st.dy / r0);
    out.creep_x[i] = xix;
    const double dxix[4] = {-s * lam / r0, 0.0, 0.0, -s * b0 / V};
    // Spin creepage (ψ̇·cos δ − s·Ω·sin δ)/V at the cone's constant δ (Garg & Dukkipati's linear
    // wheelset: ψ̇/V ∓ δ/r0 at small angles)
    const double phi = params.spin ? st.yaw_dot * cg / V - s * sg / r0 : 0.0;
    const double dphi[4] = {0.0, 0.0, 0.0, params.spin ? cg / V : 0.0};
    out.creep_spin[i] = phi;
    double Fx = 0.0, Fyc = 0.0, Ms = 0.0;
    double dFx[4] = {0, 0, 0, 0}, dFyc[4] = {0, 0, 0, 0}, dMs[4] = {0, 0, 0, 0};
    double dFx_dP = 0.0, dFyc_dP = 0.0, dMs_dP = 0.0;
    if (P > 0.0) {
      // Kalker's coefficients (kalker_creep_coefficients): f11, f22 ∝ P^{2/3} (a·b ∝ P^{2/3}),
      // f23 ∝ P, f33 ∝ P^{4/3}
      CreepCoefficients f;
      const double ab = ab1 * x;
      f.f11 = Gs * ab * shape.C.C11;
      f.f22 = Gs * ab * shape.C.C22;
      if (params.spin) {
        f.f23 = Gs * ab * std::sqrt(ab) * shape.C.C23;
        f.f33 = Gs * ab * ab * shape.C.C33;
      }
      const double fx = -f.f11 * xix, fy = -f.f22 * out.creep_y - f.f23 * phi;  // Kalker linear
      const double ml = f.f23 * out.creep_y - f.f33 * phi;  // spin moment, linear
      const double F = std::sqrt(fx * fx + fy * fy);  // no overflow at these magnitudes (< 1e7 N)
      double deps = 0.0;
      const double eps = shen_hedrick_elkins_factor(F, params.friction * P, &deps);
      Fx = eps * fx;
      Fyc = eps * fy;
      Ms = eps * ml;
      // d/dP: the ellipse's shape does not depend on P; ε depends on u = F/(μP):
      // ∂ε/∂P = (dε/dF)·(∂F/∂P − F/P)
      const double dfx_P = (2.0 / 3.0) * fx / P;
      const double dfy_P = (-(2.0 / 3.0) * f.f22 * out.creep_y - f.f23 * phi) / P;
      const double dml_P = (f.f23 * out.creep_y - (4.0 / 3.0) * f.f33 * phi) / P;
      const double dF_P = F > 0.0 ? (fx * dfx_P + fy * dfy_P) / F : 0.0;
      const double deps_dP = deps * (dF_P - F / P);
      dFx_dP = deps_dP * fx + eps * dfx_P;
      dFyc_dP = deps_dP * fy + eps * dfy_P;
      dMs_dP = deps_dP * ml + eps * dml_P;
      for (int k = 0; k < 4; ++k) {
        const double dfx = -f.f11 * dxix[k], dfy = -f.f22 * dxiy[k] - f.f23 * dphi[k];
        const double dml = f.f23 * dxiy[k] - f.f33 * dphi[k];
        const double dF = F > 0.0 ? (fx * dfx + fy * dfy) / F : 0.0;
        dFx[k] = eps * dfx + fx * deps * dF;
        dFyc[k] = eps * dfy + fy * deps * dF;
        dMs[k] = eps * dml + ml * deps * dF;
      }
    }
    out.M_spin[i] = Ms;
    // Gravitational stiffness, standard small-angle form: the normal force tilts with the roll
    // λ·dy/b0 that the cone imposes.
    double Fg = 0.0, dFg = 0.0;
    if (params.gravitational_stiffness) {
      Fg = -P * lam * st.dy / b0;
      dFg = -P * lam / b0;
    }
    double Ff = 0.0, dFf = 0.0;
    flange_force(params, i, st.dy, Ff, dFf);
    const double dFg_dP = params.gravitational_stiffness ? -lam * st.dy / b0 : 0.0;
    out.dFy_ddz[i] = (dFyc_dP + dFg_dP) * out.dP_ddz[i];
    out.dMz_ddz[i] = (-s * b0 * dFx_dP + cg * dMs_dP) * out.dP_ddz[i];
    out.Fx[i] = Fx;
    out.Fy[i] = Fyc + Fg + Ff;
    // moment about +z of Fx at y = s·b0 (−y·Fx) and the spin moment's z component (cos δ)
    out.Mz += -s * b0 * Fx + cg * Ms;
    for (int k = 0; k < 4; ++k) {
      dFy[k] += dFyc[k];
      dMz[k] += -s * b0 * dFx[k] + cg * dMs[k];
    }
    dFy[0] += dFg + dFf;
  }
  store_lateral_derivatives(dFy, dMz, out);
}

WheelsetContactState conical_tread_state(const HertzCreepParams& params, const WheelsetRef& ws,
                                         const WheelsetKinematics& w, const RailKinematics& r,
                                         double speed) {
  const double lam = params.conicity, b0 = ws.b0;
  WheelsetContactState s;
  s.dy = w.y - 0.5 * (r.y[0] + r.y[1]);
  s.dy_dot = w.y_dot - 0.5 * (r.y_dot[0] + r.y_dot[1]);
  s.dz[0] = w.z + b0 * w.roll - lam * s.dy - r.z[0];
  s.dz[1] = w.z - b0 * w.roll + lam * s.dy - r.z[1];
  s.dz_dot[0] = w.z_dot + b0 * w.roll_dot - lam * s.dy_dot - r.z_dot[0];
  s.dz_dot[1] = w.z_dot - b0 * w.roll_dot + lam * s.dy_dot - r.z_dot[1];
  s.yaw = w.yaw;
  s.yaw_dot = w.yaw_dot;
  s.speed = speed;
  return s;
}

WheelsetGeneralizedForces generalized_forces(const WheelsetRef& ws, const WheelsetContactForces& f) {
  WheelsetGeneralizedForces g;
  g.fy = f.Fy[0] + f.Fy[1];
  g.fz = f.P[0] + f.P[1];
  g.m_roll = ws.b0 * (f.P[0] - f.P[1]) + ws.r0 * g.fy;
  g.m_yaw = f.Mz;
  return g;
}

}  // namespace tblad
