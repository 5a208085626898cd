// The hertz-creep wheel–rail contact law (contact.hpp): Hertz compression against its
// closed form, the contact ellipse, Kalker's coefficients and the Shen–Hedrick–Elkins saturation
// against hand-computed values, every sign, the derivatives, Klingel's kinematic wavelength of a
// free wheelset and of a bogie on rigid track, loss of contact over a deep dip, and the hertz-creep
// static wheel loads against the rigid-support (corresponding) ones.
#include <cmath>
#include <cstdio>
#include <functional>

#include "check.hpp"
#include "tblad/contact.hpp"
#include "tblad/errors.hpp"
#include "tblad/newmark.hpp"
#include "tblad/vehicle.hpp"

using namespace tblad;

namespace {
constexpr double g = kGravity;
const double kPstatic = (40990.0 / 8 + 4360.0 / 4 + 1770.0 / 2) * g;  // B car, N per wheel

void expect_field(const std::function<void()>& fn, const std::string& field) {
  try {
    fn();
    FAIL_CHECK("no InputError (expected field " << field << ")");
  } catch (const InputError& e) {
    if (e.field() != field) {
      FAIL_CHECK("InputError names \"" << e.field() << "\", expected \"" << field << "\"");
    }
  }
}

WheelsetContactState static_state(double P, double V) {
  const double d = hertz_constant(0.42) * std::pow(P, 2.0 / 3.0);
  WheelsetContactState s;
  s.dz[0] = s.dz[1] = -d;
  s.speed = V;
  return s;
}
}  // namespace

TEST(hertz_static_compression_closed_form) {
  // G = 4.57e-8·R^−0.149 and δ = G·P^{2/3}, so P(δ) = (δ/G)^{3/2}, dP/dδ = 3P/(2δ).
  const double G = hertz_constant(0.42);
  CHECK_REL(G, 4.57e-8 * std::pow(0.42, -0.149), 1e-15);
  const double delta = G * std::pow(kPstatic, 2.0 / 3.0);
  std::printf("  G = %.4e m/N^(2/3); static compression at P = %.0f N: %.4f mm\n", G, kPstatic,
              delta * 1e3);
  HertzCreepParams p;
  WheelsetRef w;
  WheelsetContactForces f;
  hertz_creep_forces(p, w, static_state(kPstatic, 10.0), f);
  CHECK_REL(f.P[0], kPstatic, 1e-12);
  CHECK_REL(f.P[1], kPstatic, 1e-12);
  CHECK((f.in_contact[0] && f.in_contact[1]));
  CHECK_REL(f.dP_ddz[0], -1.5 * kPstatic / delta, 1e-12);
  // no creepage, centred: no tangential force
  CHECK((f.Fy[0] == 0.0 && f.Fy[1] == 0.0 && f.Mz == 0.0));
  // separation: P = 0, in_contact false, no force of any kind (the flange apart)
  WheelsetContactState s = static_state(kPstatic, 10.0);
  s.dz[1] = +1e-5;
  s.dy_dot = 0.1;
  hertz_creep_forces(p, w, s, f);
  CHECK((f.P[1] == 0.0 && !f.in_contact[1] && f.dP_ddz[1] == 0.0));
  CHECK((f.Fy[1] == 0.0 && f.Fx[1] == 0.0));
  CHECK((f.in_contact[0] && f.Fy[0] != 0.0));
}

TEST(contact_ellipse_against_hertz_closed_forms) {
  const double E = 2.06e11, nu = 0.3, Es = E / (2 * (1 - nu * nu));
  // Equal curvatures (rail head radius = wheel radius): a circle, a = (3PR/4E*)^{1/3}, δ = a²/R.
  {
    const double R = 0.42, P = 7e4;
    const ContactEllipse c = hertz_contact_ellipse(P, R, R, E, nu);
    const double a = std::cbrt(3 * P * R / (4 * Es));
    CHECK_REL(c.a, a, 1e-12);
    CHECK_REL(c.b, a, 1e-12);
    CHECK_REL(c.approach, a * a / R, 1e-9);
    CHECK_REL(c.p0, 3 * P / (2 * M_PI * a * a), 1e-12);
  }
  // The B car's wheel (0.42 m) on a 0.3 m rail head: b/a ≈ (A/B)^{2/3} (Johnson 1985, §4.2; the
  // approximation is within ~2 % for B/A < 5), and √(ab) ≈ (3PRe/4E*)^{1/3} with Re = ½(AB)^{-1/2}
  // (exact for a circle, within ~1 % at this ratio: Johnson's F1 ≈ 1).
  {
    const double P = kPstatic, A = 0.5 / 0.42, B = 0.5 / 0.3;
    const ContactEllipse c = hertz_contact_ellipse(P, 0.42, 0.3, E, nu);
    CHECK(c.a > c.b);  // the smaller curvature is along x: the long axis is the rolling direction
    CHECK_REL(c.b / c.a, std::pow(A / B, 2.0 / 3.0), 0.02);
    const double Re = 0.5 / std::sqrt(A * B);
    CHECK_REL(std::sqrt(c.a * c.b), std::cbrt(3 * P * Re / (4 * Es)), 0.01);
    // the ellipse satisfies Johnson's (4.39): A = (p0/E*)(b/(e²a²))(K − E), B with (a²/b²)E − K
    const double e = std::sqrt(1 - (c.b / c.a) * (c.b / c.a));
    const double K = std::comp_ellint_1(e), Ee = std::comp_ellint_2(e);
    const double pre = (c.p0 / Es) * c.b / (e * e * c.a * c.a);
    CHECK_REL(pre * (K - Ee), A, 1e-8);
    CHECK_REL(pre * ((c.a * c.a) / (c.b * c.b) * Ee - K), B, 1e-8);
    const double dG = hertz_constant(0.42) * std::pow(P, 2.0 / 3.0);
    std::printf("  a = %.3f mm, b = %.3f mm (a/b = %.3f), p0 = %.0f MPa; Hertz approach %.4f mm "
                "vs G·P^(2/3) = %.4f mm\n",
                c.a * 1e3, c.b * 1e3, c.a / c.b, c.p0 / 1e6, c.approach * 1e3, dG * 1e3);
    // If the rail head were flatter than the wheel the long axis turns lateral.
    const ContactEllipse d = hertz_contact_ellipse(P, 0.42, 0.8, E, nu);
    CHECK(d.b > d.a);
  }
}

TEST(kalker_table_and_interpolation) {
  // Nodes of Kalker's table (1990, Table E3), ν = 0.25: a/b = 1: C11 4.12, C22 3.67, C23 1.47, C33 1.19
  KalkerCoefficients k = kalker_coefficients(1.0, 0.25);
  CHECK_NEAR(k.C11, 4.12, 1e-12);
  CHECK_NEAR(k.C22, 3.67, 1e-12);
  CHECK_NEAR(k.C23, 1.47, 1e-12);
  CHECK_NEAR(k.C33, 1.19, 1e-12);
  k = kalker_coefficients(0.1, 0.0);  // a/b = 0.1, ν = 0: C11 = C22 = 2.51 (→ π²/4 for a/b → 0)
  CHECK_NEAR(k.C11, 2.51, 1e-12);
  CHECK_NEAR(k.C22, 2.51, 1e-12);
  k = kalker_coefficients(10.0, 0.5);  // b/a = 0.1, ν = 0.5: C11 12.9, C22 16.0, C33 0.228
  CHECK_NEAR(k.C11, 12.9, 1e-12);
  CHECK_NEAR(k.C22, 16.0, 1e-12);
  CHECK_NEAR(k.C33, 0.228, 1e-12);
  // halfway between nodes: a/b = 0.85 (ν = 0.25): C11 = (3.91 + 4.01)/2
  CHECK_NEAR(kalker_coefficients(0.85, 0.25).C11, 0.5 * (3.91 + 4.01), 1e-12);
  // b/a = 0.85: the table's other half, C22 = (3.81 + 3.99)/2
  CHECK_NEAR(kalker_coefficients(1 / 0.85, 0.25).C22, 0.5 * (3.81 + 3.99), 1e-12);
  // ν = 0.3 = 0.25 + 0.2·(0.5 − 0.25): C11(a/b = 1) = 4.12 + 0.2·(5.20 − 4.12)
  CHECK_NEAR(kalker_coefficients(1.0, 0.3).C11, 4.12 + 0.2 * (5.20 - 4.12), 1e-12);
  expect_field([] { kalker_coefficients(0.05, 0.25); }, "a_over_b");
  expect_field([] { kalker_coefficients(1.0, 0.6); }, "poisson");
}

TEST(kalker_and_shen_hedrick_elkins_forces_by_hand) {
  // A circular contact (rail head radius = wheel radius = 0.42 m) with ν = 0.25 so that Kalker's
  // node values apply without interpolation: a = (3PR/4E*)^{1/3}, f11 = G a² C11, f22 = G a² C22
  // with C11 = 4.12, C22 = 3.67, G = E/(2(1+ν)).
  HertzCreepParams p;
  p.rail_profile_radius = 0.42;
  p.poisson = 0.25;
  p.gravitational_stiffness = false;
  p.flange_clearance = 1.0;  // no flange here
  const double P = 5e4, V = 10.0, b0 = 0.7465, r0 = 0.42, lam = p.conicity, mu = p.friction;
  const double Es = p.young / (2 * (1 - 0.25 * 0.25)), Gs = p.young / 2.5;
  const double a = std::cbrt(3 * P * 0.42 / (4 * Es));
  const double f11 = Gs * a * a * 4.12, f22 = Gs * a * a * 3.67;
  const CreepCoefficients cc = kalker_creep_coefficients(p, P);
  CHECK_REL(cc.f11, f11, 1e-12);
  CHECK_REL(cc.f22, f22, 1e-12);
  std::printf("  P = %.0f N: a = %.3f mm, f11 = %.4g N, f22 = %.4g N\n", P, a * 1e3, f11, f22);
  WheelsetRef w;
  WheelsetContactState s = static_state(P, V);  // hertz_constant(0.42) gives P back
  // (1) lateral creepage only, small: ξy = dy_dot/V − yaw; u = f22|ξy|/(μP) = 0.1;
  //     ε = 1 − u/3 + u²/27, Fy = −ε f22 ξy on each wheel
  {
    const double xi = 0.1 * mu * P / f22;
    s.yaw = -xi;  // ξy = +xi
    WheelsetContactForces f;
    hertz_creep_forces(p, w, s, f);
    const double u = 0.1, eps = 1 - u / 3 + u * u / 27;
    CHECK_REL(f.creep_y, xi, 1e-12);
    CHECK_REL(f.Fy[0], -eps * f22 * xi, 1e-12);
    CHECK_REL(f.Fy[1], -eps * f22 * xi, 1e-12);
    CHECK((f.Fx[0] == 0.0 && f.Mz == 0.0));
  }
  // (2) combined: yaw_dot gives ξx = ∓b0·yaw_dot/V (left −, right +) and dy_dot gives ξy, with the
  //     resultant at u = 1.5: ε = 1 − 0.5 + 2.25/27 = 0.58333…; Mz = b0 (Fx_R − Fx_L)
  {
    s = static_state(P, V);
    const double Flin = 1.5 * mu * P;
    const double fx = 0.6 * Flin, fy = 0.8 * Flin;  // |(fx, fy)| = Flin
    // left wheel: Fx_lin = −f11 ξx_L = fx → ξx_L = −fx/f11 = −b0·yaw_dot/V
    s.yaw_dot = fx / f11 * V / b0;
    s.dy_dot = -fy / f22 * V;  // Fy_lin = −f22 ξy = fy
    WheelsetContactForces f;
    hertz_creep_forces(p, w, s, f);
    const double eps = 1 - 0.5 + 1.5 * 1.5 / 27;
    CHECK_REL(f.creep_x[0], -fx / f11, 1e-12);
    CHECK_REL(f.creep_x[1], +fx / f11, 1e-12);
    CHECK_REL(f.Fx[0], eps * fx, 1e-12);
    CHECK_REL(f.Fx[1], -eps * fx, 1e-12);
    CHECK_REL(f.Fy[0], eps * fy, 1e-12);
    CHECK_REL(std::hypot(f.Fx[0], f.Fy[0]), 0.875 * mu * P, 1e-12);  // F' = μP(u − u²/3 + u³/27)
    CHECK_REL(f.Mz, b0 * (f.Fx[1] - f.Fx[0]), 1e-12);
    CHECK(f.Mz < 0);  // yaw rate +: longitudinal creep resists it
  }
  // (3) saturated: u = 5 ≥ 3, the resultant is μP exactly, in the direction of the linear force
  {
    s = static_state(P, V);
    s.yaw = -5 * mu * P / f22;
    WheelsetContactForces f;
    hertz_creep_forces(p, w, s, f);
    CHECK_REL(f.Fy[0], -mu * P, 1e-12);
    CHECK_REL(shen_hedrick_elkins_factor(5 * mu * P, mu * P), 0.2, 1e-12);
    CHECK_REL(shen_hedrick_elkins_factor(0.0, mu * P), 1.0, 1e-15);
  }
  // (4) lateral displacement with no yaw: the left wheel rolls on r0 + λdy, faster than the
  //     wheelset: ξx_L = −λ dy/r0 < 0 → Fx_L > 0 (forward), Fx_R < 0; the yaw moment steers the
  //     wheelset back to the right: Mz < 0 (Klingel's mechanism).
  {
    s = static_state(P, V);
    s.dy = 2e-3;
    WheelsetContactForces f;
    hertz_creep_forces(p, w, s, f);
    CHECK_REL(f.creep_x[0], -lam * 2e-3 / r0, 1e-12);
    CHECK((f.Fx[0] > 0 && f.Fx[1] < 0 && f.Mz < 0));
    const double u = f11 * lam * 2e-3 / r0 / (mu * P);
    CHECK_REL(f.Mz, -2 * b0 * (1 - u / 3 + u * u / 27) * f11 * lam * 2e-3 / r0, 1e-12);
  }
}

TEST(spin_creepage_kalker_force_and_moment_by_hand) {
  // The spin creepage of the cone (Garg & Dukkipati's linear wheelset; contact.hpp):
  // φ_i = (ψ̇·cos δ − s_i·(V/r0)·sin δ)/V with δ = atan λ on both wheels (s = +1 left, −1 right),
  // and Kalker's linear lateral force and spin moment Fy = −f22·ξy − f23·φ, Mz = f23·ξy − f33·φ,
  // saturated by Shen–Hedrick–Elkins on the resultant with Fx = −f11·ξx. The circular contact of
  // kalker_and_shen_hedrick_elkins_forces_by_hand (ν = 0.25: Kalker's node values C11 = 4.12,
  // C22 = 3.67, C23 = 1.47, C33 = 1.19, no interpolation): f23 = G·a³·C23, f33 = G·a⁴·C33. The
  // tolerance 1e-12 is round-off: the same closed form evaluated in another order.
  HertzCreepParams p;
  p.rail_profile_radius = 0.42;
  p.poisson = 0.25;
  p.gravitational_stiffness = false;
  p.flange_clearance = 1.0;
  p.spin = true;
  const double P = 5e4, V = 10.0, b0 = 0.7465, r0 = 0.42, lam = p.conicity, mu = p.friction;
  const double Es = p.young / (2 * (1 - 0.25 * 0.25)), Gs = p.young / 2.5;
  const double a = std::cbrt(3 * P * 0.42 / (4 * Es));
  const double f11 = Gs * a * a * 4.12, f22 = Gs * a * a * 3.67;
  const double f23 = Gs * a * a * a * 1.47, f33 = Gs * a * a * a * a * 1.19;
  const CreepCoefficients cc = kalker_creep_coefficients(p, P);
  CHECK_REL(cc.f23, f23, 1e-12);
  CHECK_REL(cc.f33, f33, 1e-12);
  const double delta = std::atan(lam);
  WheelsetRef w;
  auto expected = [&](const WheelsetContactState& s, double Fx[2], double Fy[2], double Ms[2], double& Mz,
                      double& u_max) {
    Mz = 0.0;
    u_max = 0.0;
    for (int i = 0; i < 2; ++i) {
      const double sg = i == 0 ? 1.0 : -1.0;
      const double xix = -sg * (b0 * s.yaw_dot / V + lam * s.dy / r0), xiy = s.dy_dot / V - s.yaw;
      const double phi = (s.yaw_dot * std::cos(delta) - sg * (V / r0) * std::sin(delta)) / V;
      const double fx = -f11 * xix, fy = -f22 * xiy - f23 * phi, ml = f23 * xiy - f33 * phi;
      const double u = std::hypot(fx, fy) / (mu * P);
      const double eps = u < 3 ? 1 - u / 3 + u * u / 27 : 1 / u;
      Fx[i] = eps * fx;
      Fy[i] = eps * fy;
      Ms[i] = eps * ml;
      Mz += -sg * b0 * Fx[i] + std::cos(delta) * Ms[i];
      u_max = std::max(u_max, u);
    }
  };
  // (1) small creepages: a yaw rate and a lateral creepage of 1e-4, the cone's spin λ/r0 ≈ 0.12/m
  {
    WheelsetContactState s = static_state(P, V);
    s.yaw_dot = 1e-3;
    s.yaw = -1e-4;
    WheelsetContactForces f;
    hertz_creep_forces(p, w, s, f);
    double Fx[2], Fy[2], Ms[2], Mz, u;
    expected(s, Fx, Fy, Ms, Mz, u);
    std::printf("  spin: phi = %.5f, %.5f 1/m; f23 = %.4g N m, f33 = %.4g N m^2; u = %.3f\n",
                f.creep_spin[0], f.creep_spin[1], f23, f33, u);
    CHECK(u < 0.5);
    for (int i = 0; i < 2; ++i) {
      const double sg = i == 0 ? 1.0 : -1.0;
      CHECK_REL(f.creep_spin[i], s.yaw_dot * std::cos(delta) / V - sg * std::sin(delta) / r0, 1e-12);
      CHECK_REL(f.Fx[i], Fx[i], 1e-12);
      CHECK_REL(f.Fy[i], Fy[i], 1e-12);
      CHECK_REL(f.M_spin[i], Ms[i], 1e-12);
    }
    CHECK_REL(f.Mz, Mz, 1e-12);
  }
  // (2) saturation: a large spin alone (yaw rate 2 rad/s: φ ≈ 0.2/m, u ≈ 3.6 > 3): the resultant
  //     of the forces is μP exactly, Fx·Fy in the linear force's direction, the moment ε·M_lin
  {
    WheelsetContactState s = static_state(P, V);
    s.yaw_dot = 2.0;
    WheelsetContactForces f;
    hertz_creep_forces(p, w, s, f);
    double Fx[2], Fy[2], Ms[2], Mz, u;
    expected(s, Fx, Fy, Ms, Mz, u);
    CHECK(u > 3);
    for (int i = 0; i < 2; ++i) {
      CHECK_REL(f.Fy[i], Fy[i], 1e-12);
      CHECK_REL(f.M_spin[i], Ms[i], 1e-12);
    }
    CHECK_REL(std::hypot(f.Fx[1], f.Fy[1]), mu * P, 1e-12);
    CHECK_REL(f.Mz, Mz, 1e-12);
    // |F| → μP as the spin grows (ε = 1/u)
    s.yaw_dot = 200.0;
    hertz_creep_forces(p, w, s, f);
    CHECK_REL(std::hypot(f.Fx[0], f.Fy[0]), mu * P, 1e-12);
  }
  // (3) the spin off: the lateral creep force is −ε·f22·ξy, as before the spin was added
  {
    HertzCreepParams q = p;
    q.spin = false;
    WheelsetContactState s = static_state(P, V);
    s.yaw = -1e-4;
    WheelsetContactForces f;
    hertz_creep_forces(q, w, s, f);
    const double u = f22 * 1e-4 / (mu * P);
    CHECK_REL(f.Fy[0], -(1 - u / 3 + u * u / 27) * f22 * 1e-4, 1e-12);
    CHECK((f.creep_spin[0] == 0.0 && f.M_spin[0] == 0.0 && f.Mz == 0.0));
  }
}

TEST(spin_in_the_conical_limit_of_a_table_with_constant_contact_angle) {
  // The conical-tread limit of the table form: a table with r = r0 ± λy, a contact angle constant
  // at δ = atan λ on both wheels, no roll, and the cone's curvatures and G is the conical option's
  // contact in the spin terms (γ = δ − s·roll = atan λ): with the gravitational term off (the two
  // forms write it differently: −s·P·tan δ against −P·λ·dy/b0) the forces, the moment and their
  // derivatives agree to 1e-10 relative (the table's columns are linear in y or constant, which
  // the monotone cubic reproduces exactly; what is left is round-off).
  HertzCreepParams p;
  p.gravitational_stiffness = false;
  p.spin = true;
  WheelsetRef w;
  ContactGeometryColumns c;
  const int n = 41;
  const double d = std::atan(p.conicity), A = 0.5 / p.wheel_radius, B = 0.5 / p.rail_profile_radius;
  const double G = hertz_constant(p.wheel_radius);
  for (int k = 0; k < n; ++k) {
    const double y = -0.02 + 0.04 * k / (n - 1);
    c.y.push_back(y);
    c.r_left.push_back(w.r0 + p.conicity * y);
    c.r_right.push_back(w.r0 - p.conicity * y);
    c.delta_left.push_back(d);
    c.delta_right.push_back(d);
    c.roll.push_back(0.0);
    c.yc_left.push_back(w.b0 + y);
    c.yc_right.push_back(-w.b0 + y);
    c.A_left.push_back(A);
    c.A_right.push_back(A);
    c.B_left.push_back(B);
    c.B_right.push_back(B);
    c.G_left.push_back(G);
    c.G_right.push_back(G);
  }
  HertzCreepParams q = p;
  q.geometry = std::make_shared<const ContactGeometryTable>(std::move(c), p.young, p.poisson);
  for (double dy : {0.0, 2.3e-3, -0.0121}) {
    for (double yaw_dot : {1e-3, 0.4}) {
      WheelsetContactState s = static_state(kPstatic, 20.0);
      s.dz[1] *= 0.8;
      s.dy = dy;
      s.dy_dot = 0.01;
      s.yaw = 2e-4;
      s.yaw_dot = yaw_dot;
      WheelsetContactForces a, b;
      hertz_creep_forces(p, w, s, a);
      hertz_creep_forces(q, w, s, b);
      for (int i = 0; i < 2; ++i) {
        CHECK_REL(b.creep_spin[i], a.creep_spin[i], 1e-10);
        CHECK_NEAR(b.Fy[i], a.Fy[i], 1e-10 * std::max(1.0, std::fabs(a.Fy[i])));
        CHECK_NEAR(b.M_spin[i], a.M_spin[i], 1e-10 * std::max(1.0, std::fabs(a.M_spin[i])));
        CHECK_NEAR(b.dFy_ddz[i], a.dFy_ddz[i], 1e-10 * std::max(1.0, std::fabs(a.dFy_ddz[i])));
        CHECK_NEAR(b.dMz_ddz[i], a.dMz_ddz[i], 1e-10 * std::max(1.0, std::fabs(a.dMz_ddz[i])));
      }
      CHECK_NEAR(b.Mz, a.Mz, 1e-10 * std::max(1.0, std::fabs(a.Mz)));
      CHECK_NEAR(b.dFy_ddy, a.dFy_ddy, 1e-10 * std::max(1.0, std::fabs(a.dFy_ddy)));
      CHECK_NEAR(b.dFy_dyaw_dot, a.dFy_dyaw_dot, 1e-10 * std::fabs(a.dFy_dyaw_dot));
      CHECK_NEAR(b.dMz_ddy, a.dMz_ddy, 1e-10 * std::max(1.0, std::fabs(a.dMz_ddy)));
      CHECK_NEAR(b.dMz_dyaw_dot, a.dMz_dyaw_dot, 1e-10 * std::fabs(a.dMz_dyaw_dot));
    }
  }
}

TEST(gravitational_stiffness_and_flange_by_hand) {
  // With ξy = 0 (yaw = dy_dot/V) the lateral creep force vanishes, so each wheel's lateral force
  // is the gravitational term −P_i λ dy/b0, plus on the left wheel the flange −k_f (dy − c) once dy
  // exceeds the clearance c.
  HertzCreepParams p;
  WheelsetRef w;
  const double PL = 8e4, PR = 6e4, V = 10;
  const double G = hertz_constant(0.42);
  WheelsetContactState s;
  s.dz[0] = -G * std::pow(PL, 2.0 / 3.0);
  s.dz[1] = -G * std::pow(PR, 2.0 / 3.0);
  s.speed = V;
  s.dy = 0.004;
  s.dy_dot = 0.05;
  s.yaw = s.dy_dot / V;
  WheelsetContactForces f;
  hertz_creep_forces(p, w, s, f);
  CHECK_NEAR(f.creep_y, 0.0, 1e-15);
  CHECK_REL(f.Fy[0], -PL * p.conicity * s.dy / w.b0, 1e-9);
  CHECK_REL(f.Fy[1], -PR * p.conicity * s.dy / w.b0, 1e-9);
  s.dy = 0.012;  // 2 mm into the left flange (c = 10 mm)
  hertz_creep_forces(p, w, s, f);
  CHECK_REL(f.Fy[0], -PL * p.conicity * s.dy / w.b0 - p.flange_stiffness * 0.002, 1e-9);
  CHECK_REL(f.Fy[1], -PR * p.conicity * s.dy / w.b0, 1e-9);
  s.dy = -0.013;  // right flange
  hertz_creep_forces(p, w, s, f);
  CHECK_REL(f.Fy[1], -PR * p.conicity * s.dy / w.b0 + p.flange_stiffness * 0.003, 1e-9);
  // Generalised forces on the wheelset: the contact forces act at (0, ±b0, −r0) from its CG.
  const WheelsetGeneralizedForces q = generalized_forces(w, f);
  CHECK_REL(q.fz, f.P[0] + f.P[1], 1e-15);
  CHECK_REL(q.m_roll, w.b0 * (f.P[0] - f.P[1]) + w.r0 * (f.Fy[0] + f.Fy[1]), 1e-15);
}

TEST(derivatives_against_finite_differences) {
  // ∂(Fy0+Fy1)/∂(dy, dy_dot, yaw, yaw_dot), ∂Mz/∂(…) and ∂P/∂dz by central differences, in the
  // linear, the partly saturated and the fully saturated ranges and in flange contact. The
  // tolerance (1e-5 relative to the largest derivative of the row) is the central-difference
  // truncation at these steps; the flange kink is avoided by staying 2 mm inside it.
  // With the spin on (the cone's spin λ/r0 and the yaw rate's in the lateral force and the yaw
  // moment), the same, and ∂(Fy0+Fy1)/∂dz_0, ∂Mz/∂dz_0 likewise (1e-6: the Hertz step h = 1e-9 m).
  WheelsetRef w;
  struct Case {
    double dy, dy_dot, yaw, yaw_dot;
  } cases[] = {{1e-4, 1e-4, 1e-5, 1e-4}, {3e-3, 0.02, -2e-3, 0.01}, {4e-3, 0.3, 0.01, -0.2},
               {0.012, -0.01, 1e-3, 0.005}};
  for (int spin = 0; spin < 2; ++spin)
  for (const auto& c : cases) {
    HertzCreepParams p;
    p.spin = spin == 1;
    WheelsetContactState s = static_state(kPstatic, 8.0);
    s.dz[0] *= 1.1;
    s.dy = c.dy;
    s.dy_dot = c.dy_dot;
    s.yaw = c.yaw;
    s.yaw_dot = c.yaw_dot;
    WheelsetContactForces f;
    hertz_creep_forces(p, w, s, f);
    const double an_fy[4] = {f.dFy_ddy, f.dFy_ddy_dot, f.dFy_dyaw, f.dFy_dyaw_dot};
    const double an_mz[4] = {f.dMz_ddy, f.dMz_ddy_dot, f.dMz_dyaw, f.dMz_dyaw_dot};
    double* vars[4] = {&s.dy, &s.dy_dot, &s.yaw, &s.yaw_dot};
    double num_fy[4], num_mz[4];
    for (int k = 0; k < 4; ++k) {
      const double x0 = *vars[k], h = 1e-4 * std::max(std::fabs(x0), 1e-4);
      WheelsetContactForces fp, fm;
      *vars[k] = x0 + h;
      hertz_creep_forces(p, w, s, fp);
      *vars[k] = x0 - h;
      hertz_creep_forces(p, w, s, fm);
      *vars[k] = x0;
      num_fy[k] = (fp.Fy[0] + fp.Fy[1] - fm.Fy[0] - fm.Fy[1]) / (2 * h);
      num_mz[k] = (fp.Mz - fm.Mz) / (2 * h);
    }
    // compare in units of each variable's typical scale
    const double scale[4] = {1e-3, 1e-2, 1e-3, 1e-2};
    double mfy = 0, mmz = 0;
    for (int k = 0; k < 4; ++k) {
      mfy = std::max(mfy, std::fabs(num_fy[k]) * scale[k]);
      mmz = std::max(mmz, std::fabs(num_mz[k]) * scale[k]);
    }
    for (int k = 0; k < 4; ++k) {
      CHECK_NEAR(an_fy[k] * scale[k], num_fy[k] * scale[k], 1e-5 * mfy);
      CHECK_NEAR(an_mz[k] * scale[k], num_mz[k] * scale[k], 1e-5 * mmz);
    }
    const double h = 1e-9;
    WheelsetContactForces fp, fm;
    const double z0 = s.dz[0];
    s.dz[0] = z0 + h;
    hertz_creep_forces(p, w, s, fp);
    s.dz[0] = z0 - h;
    hertz_creep_forces(p, w, s, fm);
    CHECK_REL(f.dP_ddz[0], (fp.P[0] - fm.P[0]) / (2 * h), 1e-6);
    const double nfz = (fp.Fy[0] + fp.Fy[1] - fm.Fy[0] - fm.Fy[1]) / (2 * h), nmz = (fp.Mz - fm.Mz) / (2 * h);
    CHECK_NEAR(f.dFy_ddz[0], nfz, 1e-6 * std::max(std::fabs(nfz), 1.0));
    CHECK_NEAR(f.dMz_ddz[0], nmz, 1e-6 * std::max(std::fabs(nmz), 1.0));
  }
}

namespace {
// A vehicle on rigid, straight track with the hertz-creep contact at every wheelset: the rails'
// top follows rail_z(X) (both rails, m, + up; X along the track), their lateral position is 0.
// Gap per wheel (conical tread): conical_tread_state; forces on the DOFs: generalized_forces.
// The contact's linearisation at the reference state (central differences) is put into K and C
// and subtracted again in force(): M a + (C + Cc) v + (K + Kc) u = g + f_ext + f_c(u, v) + Kc u + Cc v,
// so Newmark's fixed-point iteration only has to resolve the nonlinear remainder. Kc, Cc are not
// symmetric (creep): the integrator runs with UMFPACK.
class RigidTrackVehicle : public SecondOrderSystem {
 public:
  using Profile = std::function<void(double X, double& z, double& dz_dX)>;
  RigidTrackVehicle(VehicleModel m, HertzCreepParams p, double V, double X0, Profile rail,
                    Vec f_ext, const Vec& u_ref)
      : m_(std::move(m)), p_(p), V_(V), X0_(X0), rail_(std::move(rail)), fext_(std::move(f_ext)) {
    const int n = m_.size();
    Mat Kc = Mat::Zero(n, n), Cc = Mat::Zero(n, n);
    const Vec v0 = Vec::Zero(n);
    for (int j = 0; j < n; ++j) {
      const double h = 1e-8, hv = 1e-6;
      Vec up = u_ref, um = u_ref;
      up[j] += h;
      um[j] -= h;
      Kc.col(j) = -(contact(0.0, up, v0) - contact(0.0, um, v0)) / (2 * h);
      Vec vp = v0, vm = v0;
      vp[j] += hv;
      vm[j] -= hv;
      Cc.col(j) = -(contact(0.0, u_ref, vp) - contact(0.0, u_ref, vm)) / (2 * hv);
    }
    Kc_ = Kc;
    Cc_ = Cc;
    M_ = m_.M.sparseView();
    C_ = (m_.C + Cc).sparseView();
    K_ = (m_.K + Kc).sparseView();
  }
  int size() const override { return m_.size(); }
  const SparseMatrix& mass() const override { return M_; }
  const SparseMatrix& damping() const override { return C_; }
  const SparseMatrix& stiffness() const override { return K_; }
  bool force_depends_on_state() const override { return true; }
  void force(double t, const Vec& u, const Vec& v, Vec& f) override {
    f += m_.gravity + fext_ + contact(t, u, v) + Kc_ * u + Cc_ * v;
  }
  /// Generalised contact forces (nd) and, optionally, the per-wheelset forces.
  Vec contact(double t, const Vec& u, const Vec& v,
              std::vector<WheelsetContactForces>* out = nullptr) const {
    Vec f = Vec::Zero(m_.size());
    if (out) out->clear();
    for (const WheelsetRef& w : m_.wheelsets) {
      WheelsetKinematics k;
      auto get = [&](int d, const Vec& x) { return d >= 0 ? x[d] : 0.0; };
      k.y = get(w.dof_y, u);
      k.y_dot = get(w.dof_y, v);
      k.z = get(w.dof_z, u);
      k.z_dot = get(w.dof_z, v);
      k.roll = get(w.dof_roll, u);
      k.roll_dot = get(w.dof_roll, v);
      k.yaw = get(w.dof_yaw, u);
      k.yaw_dot = get(w.dof_yaw, v);
      RailKinematics r;
      double z, dz;
      rail_(X0_ + V_ * t + w.x, z, dz);
      r.z[0] = r.z[1] = z;
      r.z_dot[0] = r.z_dot[1] = V_ * dz;
      const WheelsetContactState st = conical_tread_state(p_, w, k, r, V_);
      WheelsetContactForces cf;
      hertz_creep_forces(p_, w, st, cf);
      const WheelsetGeneralizedForces q = generalized_forces(w, cf);
      if (w.dof_y >= 0) f[w.dof_y] += q.fy;
      f[w.dof_z] += q.fz;
      if (w.dof_roll >= 0) f[w.dof_roll] += q.m_roll;
      if (w.dof_yaw >= 0) f[w.dof_yaw] += q.m_yaw;
      if (out) out->push_back(cf);
    }
    return f;
  }
  const VehicleModel& model() const { return m_; }

 private:
  VehicleModel m_;
  HertzCreepParams p_;
  double V_, X0_;
  Profile rail_;
  Vec fext_;
  Mat Kc_, Cc_;
  SparseMatrix M_, C_, K_;
};

// Static equilibrium of the vehicle on its Hertz springs, smooth rigid rails (Newton on
// K u − g − f_ext − f_c(u) = 0), from the rigid-support solution lowered by the static compression.
Vec hertz_static(const VehicleModel& m, const HertzCreepParams& p, const Vec& fext, double V) {
  const int n = m.size();
  Vec u = static_on_rigid_rails(m).u;
  const double d0 = hertz_constant(p.wheel_radius) * std::pow(m.wheelsets[0].static_load_left, 2.0 / 3.0);
  for (int i = 0; i < n; ++i)
    if (m.dof_names[i].size() > 2 && m.dof_names[i].substr(m.dof_names[i].size() - 2) == ".z") u[i] -= d0;
  auto flat = [](double, double& z, double& dz) { z = dz = 0; };
  for (int it = 0; it < 30; ++it) {
    RigidTrackVehicle sys(m, p, V, 0.0, flat, fext, u);
    const Vec r = m.K * u - m.gravity - fext - sys.contact(0.0, u, Vec::Zero(n));
    const Mat J = Mat(sys.stiffness());  // K + Kc at u
    const Vec du = J.fullPivLu().solve(-r);
    u += du;
    if (du.lpNorm<Eigen::Infinity>() < 1e-14) break;
  }
  return u;
}

// One free wheelset with its own yaw (built from data), loaded on the axle like a B-car wheelset
// (an extra downward force on its z DOF), or a bogie with 2 wheelsets held by stiff primary springs.
VehicleSpec free_wheelset() {
  VehicleSpec s;
  RigidBody w;
  w.name = "wheelset";
  w.mass = 1770;
  w.inertia_roll = 920;
  w.inertia_yaw = 920;
  w.cg = {0, 0, 0.42};
  w.dofs = {{false, true, true, true, false, true}};
  s.bodies.push_back(w);
  WheelsetSpec ws;
  ws.body = "wheelset";
  s.wheelsets.push_back(ws);
  return s;
}

// A lateral shift dy of a vehicle on its wheelsets with the roll λ·dy/b0 that the cones impose:
// a rigid motion about the axle height, so that no spring and no wheel–rail gap changes.
Vec shifted(const VehicleSpec& s, const Vec& u, double dy, double lam, double b0, double r0) {
  return u + rigid_motion(s, Eigen::Vector3d(0, dy, 0), Eigen::Vector3d(lam * dy / b0, 0, 0),
                          Eigen::Vector3d(0, 0, r0));
}

// Upward zero crossings of y(X) (linear interpolation), the wavelength as their mean spacing.
double wavelength(const std::vector<double>& X, const std::vector<double>& y, int& n_cross) {
  std::vector<double> xs;
  for (size_t i = 1; i < y.size(); ++i)
    if (y[i - 1] < 0 && y[i] >= 0) xs.push_back(X[i - 1] + (X[i] - X[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]));
  n_cross = static_cast<int>(xs.size());
  if (xs.size() < 2) return NAN;
  return (xs.back() - xs.front()) / (xs.size() - 1);
}
}  // namespace

TEST(free_wheelset_oscillates_at_klingel_wavelength) {
  // Klingel (1883): a coned wheelset rolling without slip moves sinusoidally with wavelength
  // L = 2π√(r0 b0/λ). Integrated here with the full hertz-creep law (Newmark, rigid straight track)
  // at low speed, where the creep forces dominate the inertia: their ratio ε = m ω V/(2 f22) is
  // ~1e-3. Inertia and the gravitational stiffness act in quadrature with the creep forces (which
  // are proportional to velocities), so they move the frequency only at second order, ε² ~ 1e-6;
  // saturation scales f11 and f22 alike, and Klingel's wavelength holds neither; Newmark's period
  // error at ≥ 3000 steps a period is < 1e-6. Tolerance 1e-4 (0.01 %).
  const HertzCreepParams p;
  const VehicleSpec spec = free_wheelset();
  const VehicleModel m = assemble_vehicle(spec);
  const double r0 = 0.42, b0 = 0.7465, lam = p.conicity;
  const double L_k = 2 * M_PI * std::sqrt(r0 * b0 / lam);
  for (double V : {2.0, 5.0}) {
    Vec fext = Vec::Zero(m.size());
    fext[m.wheelsets[0].dof_z] = -(2 * kPstatic - 1770 * g);  // the car's share of the axle load
    const Vec u0 = shifted(spec, hertz_static(m, p, fext, V), 2e-3, lam, b0, r0);  // 2 mm off centre
    auto flat = [](double, double& z, double& dz) { z = dz = 0; };
    RigidTrackVehicle sys(m, p, V, 0.0, flat, fext, u0);
    NewmarkOptions o;
    o.dt = 1e-3;
    o.solver = SolverKind::Umfpack;
    const int steps = static_cast<int>(3.2 * L_k / V / o.dt);
    std::vector<double> X, y;
    int maxit = 0;
    NewmarkIntegrator nm(o);
    nm.initialize(sys, 0.0, u0, Vec::Zero(m.size()));
    for (int i = 0; i < steps; ++i) {
      nm.step(sys);
      maxit = std::max(maxit, nm.last_iterations());
      X.push_back(V * nm.time());
      y.push_back(nm.displacement()[m.wheelsets[0].dof_y]);
    }
    int nc = 0;
    const double L = wavelength(X, y, nc);
    double amp = 0;
    for (size_t i = y.size() * 2 / 3; i < y.size(); ++i) amp = std::max(amp, std::fabs(y[i]));
    std::printf("  V = %.0f m/s: wavelength %.4f m from %d crossings, Klingel %.4f m (%+.3f %%); "
                "amplitude after 3 waves %.2f mm; <= %d iterations per step\n",
                V, L, nc, L_k, 100 * (L / L_k - 1), amp * 1e3, maxit);
    CHECK(nc >= 3);
    CHECK_REL(L, L_k, 1e-4);
    CHECK(amp < 0.01);  // stays off the flange
  }
}

TEST(bogie_oscillates_at_rigid_bogie_klingel_wavelength) {
  // A bogie with a rigid wheelbase 2d rolling without slip (yaw moment balance of longitudinal and
  // lateral creep, lateral creep balance; e.g. Wickens, Fundamentals of Rail Vehicle Dynamics, 2003):
  //   L = 2π√(r0 b0/λ·(1 + (f22/f11)·d²/b0²)),
  // which is the 2π√(r0 b0/λ·(1 + d²/b0²)) when f11 = f22. Kalker's f22/f11 = C22/C11 is
  // 0.89 for this ellipse, so the two differ by 4 %: the test takes the general form, tolerance
  // 1 % (inertia, gravitational stiffness), and prints both. The B-car bogie, its wheelsets on stiff
  // lateral primary springs (1e10 N/m: bogie frame and wheelsets move as one laterally), the car
  // body's weight on the bogie centre, 5 m/s.
  HertzCreepParams p;
  CarParams c;
  c.primary_lateral_stiffness = 1e10;
  VehicleSpec full = two_bogie_car_spec(c);
  VehicleSpec s;
  s.name = "bogie";
  for (const auto& b : full.bodies)
    if (b.name == "bogie1" || b.name == "wheelset1" || b.name == "wheelset2") s.bodies.push_back(b);
  for (const auto& sp : full.springs)
    if (sp.name.rfind("primary.1", 0) == 0 || sp.name.rfind("primary.2", 0) == 0) s.springs.push_back(sp);
  for (const auto& w : full.wheelsets)
    if (w.body == "wheelset1" || w.body == "wheelset2") s.wheelsets.push_back(w);
  // the bogie's own frame: x from the bogie centre
  for (auto& b : s.bodies) b.cg.x() -= c.half_bogie_spacing;
  for (auto& sp : s.springs) sp.point_a.x() -= c.half_bogie_spacing, sp.point_b.x() -= c.half_bogie_spacing;
  const VehicleModel m = assemble_vehicle(s);
  CHECK(m.size() == 11);
  const double r0 = 0.42, b0 = 0.7465, d = c.half_wheelbase, lam = p.conicity;
  const CreepCoefficients cc = kalker_creep_coefficients(p, kPstatic);
  const double ratio = cc.f22 / cc.f11;
  const double L_k = 2 * M_PI * std::sqrt(r0 * b0 / lam * (1 + ratio * d * d / (b0 * b0)));
  const double L_eq = 2 * M_PI * std::sqrt(r0 * b0 / lam * (1 + d * d / (b0 * b0)));
  const double V = 5.0;
  Vec fext = Vec::Zero(m.size());
  for (int i = 0; i < m.size(); ++i)
    if (m.dof_names[i] == "bogie1.z") fext[i] = -c.carbody_mass * g / 2;
  const Vec u0 = shifted(s, hertz_static(m, p, fext, V), 2e-3, lam, b0, r0);
  auto flat = [](double, double& z, double& dz) { z = dz = 0; };
  RigidTrackVehicle sys(m, p, V, 0.0, flat, fext, u0);
  NewmarkOptions o;
  o.dt = 1e-3;
  o.solver = SolverKind::Umfpack;
  std::vector<double> X, y;
  int by = 0;
  for (int i = 0; i < m.size(); ++i)
    if (m.dof_names[i] == "bogie1.y") by = i;
  integrate_newmark(sys, o, 0.0, u0, Vec::Zero(m.size()), static_cast<int>(4.2 * L_k / V / o.dt),
                    [&](int, double t, const Vec& u, const Vec&, const Vec&) {
                      X.push_back(V * t);
                      y.push_back(u[by]);
                    });
  int nc = 0;
  const double L = wavelength(X, y, nc);
  std::printf("  bogie at V = %.0f m/s: wavelength %.3f m (%d crossings); rigid bogie with f22/f11 = "
              "%.3f: %.3f m (%+.2f %%); with f11 = f22: %.3f m (%+.2f %%); single wheelset %.3f m\n",
              V, L, nc, ratio, L_k, 100 * (L / L_k - 1), L_eq, 100 * (L / L_eq - 1),
              2 * M_PI * std::sqrt(r0 * b0 / lam));
  CHECK(nc >= 4);
  CHECK_REL(L, L_k, 0.01);
}

namespace {
struct CarRun {
  std::vector<double> t;
  std::vector<std::array<double, 8>> P;
  std::vector<std::array<bool, 8>> contact;
};
// The B car on rigid track from its Hertz static equilibrium, over the rail profile `rail`.
CarRun run_car(double V, double X0, const RigidTrackVehicle::Profile& rail, double t_end, double dt) {
  const HertzCreepParams p;
  const VehicleModel m = metro_b_car();
  const Vec fext = Vec::Zero(m.size());
  const Vec u0 = hertz_static(m, p, fext, V);
  RigidTrackVehicle sys(m, p, V, X0, rail, fext, u0);
  NewmarkOptions o;
  o.dt = dt;
  o.solver = SolverKind::Umfpack;
  CarRun r;
  std::vector<WheelsetContactForces> cf;
  integrate_newmark(sys, o, 0.0, u0, Vec::Zero(m.size()), static_cast<int>(std::lround(t_end / dt)),
                    [&](int, double t, const Vec& u, const Vec& v, const Vec&) {
                      sys.contact(t, u, v, &cf);
                      std::array<double, 8> P;
                      std::array<bool, 8> c;
                      for (int w = 0; w < 4; ++w)
                        for (int k = 0; k < 2; ++k) {
                          P[2 * w + k] = cf[w].P[k];
                          c[2 * w + k] = cf[w].in_contact[k];
                        }
                      r.t.push_back(t);
                      r.P.push_back(P);
                      r.contact.push_back(c);
                    });
  return r;
}
}  // namespace

TEST(hertz_static_loads_equal_the_corresponding_ones_at_low_speed) {
  // `corresponding` holds the wheels on the rails, so on smooth rigid track its wheel forces are
  // the static loads of static_on_rigid_rails (rails' reaction), trivially. The hertz-creep car must
  // give the same: statically, because the symmetric car's load distribution is statically
  // determined (Newton to round-off: 1e-9), and over a 2 s run at 5 m/s from that state (no
  // excitation: nothing may drift; 1e-6 of the load covers the solver tolerance).
  const VehicleModel m = metro_b_car();
  const HertzCreepParams p;
  const Vec u = hertz_static(m, p, Vec::Zero(m.size()), 5.0);
  auto flat = [](double, double& z, double& dz) { z = dz = 0; };
  RigidTrackVehicle sys(m, p, 5.0, 0.0, flat, Vec::Zero(m.size()), u);
  std::vector<WheelsetContactForces> cf;
  sys.contact(0.0, u, Vec::Zero(m.size()), &cf);
  for (size_t w = 0; w < 4; ++w) {
    CHECK_REL(cf[w].P[0], m.wheelsets[w].static_load_left, 1e-9);
    CHECK_REL(cf[w].P[1], m.wheelsets[w].static_load_right, 1e-9);
  }
  const CarRun r = run_car(5.0, 0.0, flat, 2.0, 1e-3);
  double dev = 0;
  for (const auto& P : r.P)
    for (int k = 0; k < 8; ++k) dev = std::max(dev, std::fabs(P[k] / kPstatic - 1));
  std::printf("  hertz-creep vs corresponding (static loads), 2 s at 5 m/s: max |P/P_static - 1| = %.1e\n", dev);
  CHECK(dev < 1e-6);
}

TEST(deep_dip_is_reported_as_loss_of_contact) {
  // A cosine dip of depth D = 3 mm over 0.5 m in both rails, far deeper than the static Hertz
  // compression (0.087 mm). At 20 m/s the rail falls away with up to D/2·(2π/Ld)²V² ≈ 950 m/s², far
  // faster than the unsprung wheelset can follow under its load (≈ 2P/m_w ≈ 80 m/s²): the wheels
  // leave the rails (P = 0, in_contact false) and land again. At 2 m/s (9.5 m/s²) they stay on.
  const double D = 3e-3, Ld = 0.5, Xd = 12.0;  // the dip starts 12 m from the car centre's start
  auto dip = [=](double X, double& z, double& dz) {
    if (X > Xd && X < Xd + Ld) {
      const double k = 2 * M_PI / Ld;
      z = -0.5 * D * (1 - std::cos(k * (X - Xd)));
      dz = -0.5 * D * k * std::sin(k * (X - Xd));
    } else {
      z = dz = 0;
    }
  };
  const double V = 20.0;
  // the front wheelset (x = 9.05 m) reaches the dip after (12 − 9.05)/V; the last one after 21.05/V
  const CarRun r = run_car(V, 0.0, dip, (Xd + Ld + 9.05 + 2.0) / V, 2e-5);
  double lost_time[8] = {0}, Pmax[8] = {0};
  double first_loss = -1;
  for (size_t i = 0; i < r.t.size(); ++i)
    for (int k = 0; k < 8; ++k) {
      if (!r.contact[i][k]) {
        lost_time[k] += 2e-5;
        CHECK(r.P[i][k] == 0.0);
        if (first_loss < 0) first_loss = r.t[i];
      }
      Pmax[k] = std::max(Pmax[k], r.P[i][k]);
    }
  std::printf("  dip %.1f mm x %.1f m at %.0f m/s: first loss at t = %.4f s (front wheelset at the "
              "dip from %.4f s)\n", D * 1e3, Ld, V, first_loss, (Xd - 9.05) / V);
  for (int k = 0; k < 8; ++k)
    std::printf("    wheel %d (%s %s): out of contact %.1f ms, landing peak P = %.0f kN (static %.0f kN)\n",
                k, k % 2 ? "right" : "left", ("ws" + std::to_string(k / 2 + 1)).c_str(),
                lost_time[k] * 1e3, Pmax[k] / 1e3, kPstatic / 1e3);
  for (int k = 0; k < 8; ++k) {
    CHECK(lost_time[k] > 1e-3);  // every wheel leaves the rail for more than 1 ms
    CHECK(Pmax[k] > 1.5 * kPstatic);  // and lands with an impact
  }
  CHECK((r.contact.back()[0] && r.contact.back()[7]));  // back on the rails at the end
  // the same dip at 2 m/s: no loss of contact
  const CarRun slow = run_car(2.0, 0.0, dip, (Xd + Ld + 9.05 + 0.5) / 2.0, 1e-3);
  bool all = true;
  for (const auto& c : slow.contact)
    for (bool b : c) all = all && b;
  CHECK(all);
}

TEST(bad_contact_input_names_the_field) {
  WheelsetRef w;
  WheelsetContactState s = static_state(kPstatic, 10.0);
  WheelsetContactForces f;
  auto with = [&](auto edit) {
    HertzCreepParams p;
    edit(p);
    hertz_creep_forces(p, w, s, f);
  };
  expect_field([&] { with([](HertzCreepParams& p) { p.conicity = 0; }); }, "conicity");
  expect_field([&] { with([](HertzCreepParams& p) { p.conicity = -0.05; }); }, "conicity");
  expect_field([&] { with([](HertzCreepParams& p) { p.friction = 0; }); }, "friction");
  expect_field([&] { with([](HertzCreepParams& p) { p.wheel_radius = -1; }); }, "wheel_radius");
  expect_field([&] { with([](HertzCreepParams& p) { p.poisson = 0.7; }); }, "poisson");
  expect_field([&] { with([](HertzCreepParams& p) { p.rail_profile_radius = 0; }); }, "rail_profile_radius");
  expect_field([&] { with([](HertzCreepParams& p) { p.rail_profile_radius = 100; }); }, "rail_profile_radius");
  expect_field([&] { with([](HertzCreepParams& p) { p.flange_clearance = -0.001; }); }, "flange_clearance");
  expect_field([&] { with([](HertzCreepParams& p) { p.flange_stiffness = NAN; }); }, "flange_stiffness");
  expect_field([&] { HertzCreepParams p; s.speed = 0; hertz_creep_forces(p, w, s, f); }, "speed");
  expect_field([] { hertz_constant(0); }, "wheel_radius");
}

TEST(contact_geometry_table_interpolates_by_monotone_hermite_with_its_exact_derivative) {
  // PCHIP (Fritsch–Carlson): reproduces linear data exactly (the slopes are the secants), passes
  // through the nodes, stays within the data where it rises steeply (no overshoot next to a
  // step), keeps the end values outside the grid, and its derivative is the cubic's own
  // (against central differences: the cubic's truncation h²·f'''/6 at h = 1e-9 m is ~1e-12 of the
  // slope on 1 mm cells, rounding 1e-16·|v|/h ~ 1e-7 of it; tolerance 1e-6).
  ContactGeometryColumns c;
  const int n = 9;
  for (int i = 0; i < n; ++i) {
    const double y = -4e-3 + 1e-3 * i;
    c.y.push_back(y);
    c.r_left.push_back(0.42 + 0.1 * y);                  // linear
    c.r_right.push_back(0.42 - 0.1 * y);
    c.delta_left.push_back(i < 6 ? 0.03 * i / 5 : 1.2);  // a step between nodes 5 and 6
    c.delta_right.push_back(0.0);
    c.roll.push_back(y * y);  // convex: the Hermite cubic is not exact, only C¹
    c.yc_left.push_back(0.75 + y);
    c.yc_right.push_back(-0.75 + y);
    c.A_left.push_back(1.19);
    c.A_right.push_back(1.19);
    c.B_left.push_back(1.67);
    c.B_right.push_back(1.67);
  }
  const ContactGeometryTable t(c, 2.06e11, 0.3);
  using T = ContactGeometryTable;
  T::Point p, pp, pm;
  for (double y = -3.95e-3; y < 3.95e-3; y += 0.37e-3) {
    t.evaluate(y, p);
    CHECK_NEAR(p.v[T::kRadius0], 0.42 + 0.1 * y, 1e-15);
    CHECK_NEAR(p.dv[T::kRadius0], 0.1, 1e-12);
    CHECK(p.v[T::kDelta0] >= -1e-15);
    CHECK(p.v[T::kDelta0] <= 1.2 + 1e-15);
    const double h = 1e-9;
    t.evaluate(y + h, pp);
    t.evaluate(y - h, pm);
    for (int f = 0; f < T::kFields; ++f) {
      const double num = (pp.v[f] - pm.v[f]) / (2 * h);
      CHECK_NEAR(p.dv[f], num, 1e-6 * std::max(1.0, std::fabs(num)));
    }
  }
  for (int i = 0; i < n; ++i) {
    t.evaluate(c.y[i], p);
    CHECK_NEAR(p.v[T::kDelta0], c.delta_left[i], 1e-15);
    CHECK_NEAR(p.v[T::kRoll], c.roll[i], 1e-18);
  }
  t.evaluate(-1.0, p);
  CHECK(p.v[T::kDelta0] == c.delta_left.front());
  CHECK(p.dv[T::kRadius0] == 0.0);
  t.evaluate(1.0, p);
  CHECK(p.v[T::kRadius0] == c.r_left.back());
  // the derived coefficients are Hertz's ellipse of the curvatures: the ellipse at 1 N
  const ContactEllipse e = hertz_contact_ellipse(1.0, 0.5 / 1.19, 0.5 / 1.67, 2.06e11, 0.3);
  CHECK_REL(p.v[T::kG0], e.approach, 1e-12);
  CHECK_REL(p.v[T::kAb0], e.a * e.b, 1e-12);
  // bad columns name the column and the node
  ContactGeometryColumns bad = c;
  bad.y[3] = bad.y[2];
  expect_field([&] { ContactGeometryTable(bad, 2.06e11, 0.3); }, "y[3]");
  bad = c;
  bad.B_right.pop_back();
  expect_field([&] { ContactGeometryTable(bad, 2.06e11, 0.3); }, "B_right");
  bad = c;
  bad.A_left[4] = 1e-4;  // a/b far outside Kalker's table
  expect_field([&] { ContactGeometryTable(bad, 2.06e11, 0.3); }, "B_left[4]");
}

TEST(the_conical_tread_as_a_table_gives_the_conical_law) {
  // ContactGeometryTable::conical is the conical option's geometry (r = r0 ± λy, tan δ = ±λy/b0,
  // the conical option's G, A, B): the forces and derivatives agree to 1e-10 relative (the one
  // nonlinear column, atan(λy/b0), is interpolated to O(h²) on 0.5 mm cells, its cubic term < 1e-9
  // of it), inside and beyond the flange clearance, in the linear and the saturated creep range.
  const HertzCreepParams p;
  WheelsetRef w;
  HertzCreepParams q;
  q.geometry = std::make_shared<const ContactGeometryTable>(ContactGeometryTable::conical(
      p.conicity, p.wheel_radius, p.rail_profile_radius, p.young, p.poisson, w.b0, w.r0, 0.02, 81));
  for (double dy : {0.0, 1.3e-3, -4.1e-3, 0.0115, -0.0132}) {
    for (double yaw : {1e-4, 0.01}) {
      WheelsetContactState s = static_state(kPstatic, 12.0);
      s.dz[0] *= 1.2;
      s.dy = dy;
      s.dy_dot = 0.02;
      s.yaw = yaw;
      s.yaw_dot = 0.01;
      WheelsetContactForces a, b;
      hertz_creep_forces(p, w, s, a);
      hertz_creep_forces(q, w, s, b);
      for (int i = 0; i < 2; ++i) {
        CHECK_REL(b.P[i], a.P[i], 1e-10);
        CHECK_NEAR(b.Fy[i], a.Fy[i], 1e-10 * std::max(1.0, std::fabs(a.Fy[i])));
        CHECK_NEAR(b.Fx[i], a.Fx[i], 1e-10 * std::max(1.0, std::fabs(a.Fx[i])));
        CHECK_REL(b.dP_ddz[i], a.dP_ddz[i], 1e-10);
        CHECK_NEAR(b.dFy_ddz[i], a.dFy_ddz[i], 1e-10 * std::max(1.0, std::fabs(a.dFy_ddz[i])));
        CHECK(b.dP_ddy[i] == 0.0);
      }
      CHECK_NEAR(b.Mz, a.Mz, 1e-10 * std::max(1.0, std::fabs(a.Mz)));
      CHECK_NEAR(b.dFy_ddy, a.dFy_ddy, 1e-10 * std::fabs(a.dFy_ddy));
      CHECK_NEAR(b.dFy_ddy_dot, a.dFy_ddy_dot, 1e-10 * std::fabs(a.dFy_ddy_dot));
      CHECK_NEAR(b.dFy_dyaw, a.dFy_dyaw, 1e-10 * std::fabs(a.dFy_dyaw));
      CHECK_NEAR(b.dMz_ddy, a.dMz_ddy, 1e-10 * std::fabs(a.dMz_ddy));
      CHECK_NEAR(b.dMz_dyaw_dot, a.dMz_dyaw_dot, 1e-10 * std::fabs(a.dMz_dyaw_dot));
    }
  }
  // a table of other elastic constants is refused
  HertzCreepParams r = q;
  r.young = 2.1e11;
  expect_field([&] { r.validate(); }, "geometry");
}

TEST(a_wheel_off_its_rail_passes_no_force) {
  // Coulomb's bound |F_t| <= mu·P: a wheel above its rail (dz > 0, P = 0) passes no tangential force
  // whatever its creepages, and no normal one. With the wheelset yawing, sliding sideways and
  // turning (yaw, dy_dot, yaw_dot; the flange out of reach), for the conical tread and for the
  // same tread as a contact-geometry table: with both wheels lifted (spin creepage on) every force
  // and moment is exactly 0; with only the right wheel lifted (spin off) its P, Fx, Fy and spin
  // moment are 0 and the wheelset's yaw moment is the left wheel's alone, Mz = −b0·Fx_left (the
  // same terms' arithmetic: 1e-12 relative).
  WheelsetRef w;
  HertzCreepParams cone;
  cone.flange_clearance = 1.0;  // no flange here
  HertzCreepParams table = cone;
  table.geometry = std::make_shared<const ContactGeometryTable>(ContactGeometryTable::conical(
      cone.conicity, cone.wheel_radius, cone.rail_profile_radius, cone.young, cone.poisson, w.b0, w.r0, 0.02, 81));
  const double P = 5e4, V = 10.0;
  for (const HertzCreepParams* base : {&cone, &table}) {
    for (int lifted : {2, 1}) {  // 2: both wheels, 1: the right one only
      HertzCreepParams p = *base;
      p.spin = lifted == 2;
      WheelsetContactState s = static_state(P, V);
      s.dz[1] = 1e-4;
      if (lifted == 2) s.dz[0] = 2e-4;
      s.yaw = 1e-3;
      s.yaw_dot = 0.05;
      s.dy_dot = 0.02;
      WheelsetContactForces f;
      hertz_creep_forces(p, w, s, f);
      CAPTURE(lifted);
      CAPTURE(base == &table);
      for (int i = 2 - lifted; i < 2; ++i) {
        CHECK(!f.in_contact[i]);
        CHECK(f.P[i] == 0.0);
        CHECK(f.Fx[i] == 0.0);
        CHECK(f.Fy[i] == 0.0);
        CHECK(f.M_spin[i] == 0.0);
      }
      if (lifted == 2) {
        CHECK(f.Mz == 0.0);
      } else {
        CHECK(f.P[0] > 0.0);
        CHECK(std::fabs(f.Fx[0]) > 1.0);
        CHECK_NEAR(f.Mz, -w.b0 * f.Fx[0], 1e-12 * std::fabs(w.b0 * f.Fx[0]));
      }
    }
  }
}
