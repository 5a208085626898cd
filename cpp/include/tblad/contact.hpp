#pragma once
/// \file contact.hpp
/// Wheel–rail contact laws. `corresponding` (wheels follow the rails) is a kinematic
/// constraint that the coupled solver imposes itself; `hertz-creep` is a force law evaluated here:
/// nonlinear Hertz springs vertically (P = (δ/G)^{3/2}, zero on separation), Kalker linear creep
/// with Shen–Hedrick–Elkins saturation laterally and longitudinally (with the spin creepage when
/// HertzCreepParams::spin is on), gravitational stiffness from the conicity λ, and a flange spring
/// beyond a clearance.
#include <memory>

#include "tblad/contact_geometry.hpp"
#include "tblad/vehicle_model.hpp"

namespace tblad {

struct HertzCreepParams {
  double conicity = 0.05;            ///< tread conicity λ (–)
  double friction = 0.3;             ///< friction coefficient μ (–) for the SHE saturation
  double wheel_radius = 0.42;        ///< R of the Hertz constant G = 4.57·R^−0.149·1e−8 m/N^{2/3}
  double young = 2.06e11;            ///< E (Pa) for the contact ellipse / Kalker coefficients
  double poisson = 0.3;              ///< ν (–)
  double rail_profile_radius = 0.3;  ///< rail head transverse radius (m) for the contact ellipse
  double flange_clearance = 0.01;    ///< lateral clearance before flange contact (m)
  double flange_stiffness = 1.0e8;   ///< flange contact stiffness (N/m) beyond the clearance
  /// Include the gravitational (conicity) stiffness −P_i·λ·dy/b0 in the lateral force (default on).
  bool gravitational_stiffness = true;
  /// Include the spin creepage φ_i (Kalker's f23, f33: the lateral force −f23·φ and the spin
  /// moment f23·ξy − f33·φ; hertz_creep_forces). False: the lateral creep force is −f22·ξy alone.
  bool spin = false;
  /// Profile-based contact geometry (contact_geometry.hpp); null: the conical tread above. With a
  /// table, the rolling radii, contact angles and Hertz/Kalker coefficients come from it at the
  /// wheelset's dy (conicity, wheel_radius and rail_profile_radius are then unused; the flange
  /// spring stays, acting beyond flange_clearance); its E and ν must be `young` and `poisson`.
  std::shared_ptr<const ContactGeometryTable> geometry;
  /// Throws InputError naming the field.
  void validate() const;
};

/// Relative kinematics of one wheelset and its two rails at the contact points (index 0 = left,
/// y = +b0; 1 = right). "rail" values include the irregularity.
struct WheelsetContactState {
  double dz[2] = {0, 0};     ///< wheel contact point height minus rail top (m); < 0 = compression
  double dz_dot[2] = {0, 0}; ///< its rate (m/s)
  double dy = 0.0;           ///< wheelset lateral minus the mean of the two rails' lateral (m)
  double dy_dot = 0.0;       ///< its rate (m/s)
  double yaw = 0.0;          ///< wheelset yaw (rad; its bogie's where it has none)
  double yaw_dot = 0.0;      ///< yaw rate (rad/s)
  double speed = 0.0;        ///< forward speed V (m/s), > 0
};

/// Forces of the rails on the wheelset (the rails receive the opposite), with the derivatives the
/// coupled solver's Newton iteration uses.
struct WheelsetContactForces {
  double P[2] = {0, 0};      ///< normal (vertical) wheel–rail force per wheel (N, ≥ 0, compression)
  double Fy[2] = {0, 0};     ///< lateral force on each wheel (N, +y): creep + gravitational + flange
  double Mz = 0.0;           ///< yaw moment on the wheelset from longitudinal creep and spin (N·m, about +z)
  bool in_contact[2] = {true, true};
  double dP_ddz[2] = {0, 0};     ///< ∂P/∂dz (N/m, ≤ 0)
  double dFy_ddy = 0.0;          ///< ∂(Fy0 + Fy1)/∂dy (N/m)
  double dFy_ddy_dot = 0.0;      ///< ∂(Fy0 + Fy1)/∂dy_dot (N·s/m)
  // Added with the implementation (contact.cpp); see docs/vehicle.md for every sign.
  double Fx[2] = {0, 0};         ///< longitudinal creep force on each wheel (N, +x)
  double creep_x[2] = {0, 0};    ///< longitudinal creepage ξx per wheel (–)
  double creep_y = 0.0;          ///< lateral creepage ξy (–), the same on both wheels
  double dFy_dyaw = 0.0;         ///< ∂(Fy0 + Fy1)/∂yaw (N/rad)
  double dFy_dyaw_dot = 0.0;     ///< ∂(Fy0 + Fy1)/∂yaw_dot (N·s/rad)
  double dMz_ddy = 0.0;          ///< ∂Mz/∂dy (N·m/m)
  double dMz_ddy_dot = 0.0;      ///< ∂Mz/∂dy_dot (N·m·s/m)
  double dMz_dyaw = 0.0;         ///< ∂Mz/∂yaw (N·m/rad)
  double dMz_dyaw_dot = 0.0;     ///< ∂Mz/∂yaw_dot (N·m·s/rad)
  /// Through the normal loads (the creep coefficients grow as P^{2/3}, the saturation limit μP and
  /// the gravitational force as P): ∂(Fy0 + Fy1)/∂dz_i (N/m) and ∂Mz/∂dz_i (N·m/m).
  double dFy_ddz[2] = {0, 0};
  double dMz_ddz[2] = {0, 0};
  /// ∂P_i/∂dy (N/m): with a contact-geometry table the Hertz constant G_i varies with dy (0 for the
  /// conical tread).
  double dP_ddy[2] = {0, 0};
  /// Spin (HertzCreepParams::spin; zero with it off): the spin creepage per wheel φ_i (1/m) and
  /// the spin moment on the wheel about its contact normal n_i after the saturation (N·m; n_i points
  /// from the rail into the wheel, its z component cos δ_i; hertz_creep_forces).
  double creep_spin[2] = {0, 0};
  double M_spin[2] = {0, 0};
};

/// Hertz constant G (m/N^{2/3}) for wheel radius R (m): G = 4.57·R^−0.149·1e−8 (for the conical tread).
double hertz_constant(double wheel_radius);

/// Evaluates the hertz-creep law for one wheelset (signs: docs/vehicle.md, "hertz-creep").
/// Per wheel i (0 left, 1 right; s_i = +1, −1):
///  - normal: δ_i = −dz_i; P_i = (δ_i/G)^{3/2} if δ_i > 0, else P_i = 0 and in_contact[i] = false;
///  - creepages (wheel minus rail velocity at the contact, over V):
///    ξx_i = −s_i·(b0·yaw_dot/V + λ·dy/r0), ξy = dy_dot/V − yaw;
///  - spin creepage (params.spin; else 0), the wheel's angular velocity relative to the rail,
///    (roll rate, Ω = V/r0 about the axle, yaw_dot), along the contact normal over V — the linear
///    wheelset formulation of Garg & Dukkipati (Dynamics of Railway Vehicle Systems, 1984):
///    φ_i = (yaw_dot·cos δ_i − s_i·Ω·sin γ_i)/V (1/m). δ_i is the contact angle in the track frame
///    and γ_i the wheel's own (relative to its axle: γ_i = δ_i − s_i·roll); both are positive, on
///    either wheel, where the contact plane rises toward that wheel's field side (outward: +y on the
///    left wheel, −y on the right), so the normal on wheel i is n_i = (0, −s_i·sin δ_i, cos δ_i).
///    The roll rate is about x and has no component along n_i. The cone: δ_i = γ_i = atan λ
///    (constant), φ_i = yaw_dot·cos δ/V − s_i·sin δ/r0 (small angles: Garg & Dukkipati's
///    yaw_dot/V ∓ δ/r0);
///  - Kalker linear forces and spin moment F_lin = (−f11·ξx_i, −f22·ξy − f23·φ_i),
///    M_lin = f23·ξy − f33·φ_i, with f11 = G_s·a·b·C11, f22 = G_s·a·b·C22, f23 = G_s·(ab)^{3/2}·C23,
///    f33 = G_s·(ab)²·C33 from the Hertz ellipse of P_i; Shen–Hedrick–Elkins (1983) on the resultant
///    of the two forces, the spin term inside the lateral one: F = |F_lin|, u = F/(μP_i),
///    ε = 1 − u/3 + u²/27 for u < 3, 1/u beyond (shen_hedrick_elkins_factor), (Fx, Fy_creep) = ε·F_lin;
///    the spin moment takes the same factor, M_spin = ε·M_lin;
///  - gravitational (standard small-angle form): −P_i·λ·dy/b0;
///  - flange: left −k_f·(dy − c) for dy > c, right −k_f·(dy + c) for dy < −c;
///  - Fy_i = creep + gravitational + flange; Mz = b0·(Fx_1 − Fx_0) + Σ_i cos δ_i·M_spin,i (the
///    moment −y·Fx about the centre and the spin moments' components about z).
///
/// With a contact-geometry table (params.geometry), at the table's functions of dy per wheel:
///  - normal: P_i = (δ_i/G_i(dy))^{3/2} (the vertical channels are the conical option's: the
///    rolling-radius change does not shift dz);
///  - ξx_i = −s_i·(b0·yaw_dot/V + Δr(dy)/(2·r0)), Δr = r_L − r_R (the cone: Δr = 2λ·dy);
///  - φ_i with δ_i(dy) and γ_i = δ_i(dy) − s_i·roll(dy) from the table;
///  - f11 = G_s·(ab/P^{2/3})_i·C11_i·P_i^{2/3}, f22, f23, f33 likewise with C22_i, C23_i, C33_i
///    (the ellipse of the table's relative curvatures A_i, B_i);
///  - gravitational: the normal force along the contact normal, −s_i·P_i·tan δ_i(dy) (δ in the
///    track frame; the static parts cancel between equally loaded wheels of a symmetric pair);
///  - flange spring as above.
/// Throws InputError for bad parameters or a speed ≤ 0.
void hertz_creep_forces(const HertzCreepParams& params, const WheelsetRef& wheelset,
                        const WheelsetContactState& state, WheelsetContactForces& out);

/// hertz_creep_forces for parameters the caller has validated (HertzCreepParams::validate, as the
/// hertz-creep law does once at its construction): the same forces, without re-checking them.
void hertz_creep_forces_validated(const HertzCreepParams& params, const WheelsetRef& wheelset,
                                  const WheelsetContactState& state, WheelsetContactForces& out);

/// Semi-axes of the Hertz contact ellipse (m) between identical elastic bodies.
struct ContactEllipse {
  double a = 0.0;         ///< semi-axis along x, the rolling direction (m)
  double b = 0.0;         ///< semi-axis along y, lateral (m)
  double p0 = 0.0;        ///< peak pressure 3P/(2πab) (Pa)
  double approach = 0.0;  ///< Hertz normal approach δ (m) of the ellipse theory (for comparison with G·P^{2/3})
};

/// Hertz ellipse for normal load P (N) of a wheel of rolling radius `rolling_radius` (m; conical
/// tread: no transverse curvature) on a rail head of transverse radius `rail_profile_radius` (m)
/// (straight along x): relative curvatures A = 1/(2 r_w) along x, B = 1/(2 R_rail) along y,
/// E* = E/(2(1 − ν²)). The eccentricity e solves B/A (or A/B) = [E(e)/(1 − e²) − K(e)]/[K(e) − E(e)],
/// the long semi-axis c_l³ = 3P(K − E)/(2π E* e² A_min) lies along the direction of smaller curvature,
/// the short one is c_l·√(1 − e²) (Johnson, Contact Mechanics, 1985, §4.2); δ = p0·c_s·K(e)/E*.
ContactEllipse hertz_contact_ellipse(double P, double rolling_radius, double rail_profile_radius,
                                     double young, double poisson);

/// Kalker's linear creep coefficients C11, C22, C23, C33 (–), from his table (Kalker 1967 thesis;
/// Kalker 1990, "Three-dimensional elastic bodies in rolling contact", Table E3), linearly
/// interpolated in the table's own ratio (a/b for a ≤ b, b/a for a ≥ b) and in ν between 0, 0.25, 0.5.
/// a: semi-axis along the rolling direction. Throws InputError outside 0.1 ≤ a/b ≤ 10 or 0 ≤ ν ≤ 0.5.
struct KalkerCoefficients {
  double C11 = 0.0, C22 = 0.0, C23 = 0.0, C33 = 0.0;
};
KalkerCoefficients kalker_coefficients(double a_over_b, double poisson);

/// Kalker's creep coefficients of one wheel (N; f23 in N·m, f33 in N·m²) at normal load P:
/// f11 = G_s·a·b·C11, f22 = G_s·a·b·C22, f23 = G_s·(ab)^{3/2}·C23, f33 = G_s·(ab)²·C33,
/// G_s = E/(2(1 + ν)) (hertz_creep_forces uses f23, f33 when HertzCreepParams::spin is on).
struct CreepCoefficients {
  double f11 = 0.0, f22 = 0.0, f23 = 0.0, f33 = 0.0;
  ContactEllipse ellipse;
};
CreepCoefficients kalker_creep_coefficients(const HertzCreepParams& params, double P);

/// Shen–Hedrick–Elkins (1983) reduction factor ε = F'/F of a linear creep force resultant F (N)
/// for the limit μP (N): ε = 1 − u/3 + u²/27 for u = F/(μP) < 3, ε = 1/u beyond; ε(0) = 1.
/// `deps_dF` (optional) receives dε/dF (1/N).
double shen_hedrick_elkins_factor(double F, double muP, double* deps_dF = nullptr);

/// Load-independent Hertz and Kalker coefficients of a contact with relative curvatures A (along
/// the rolling direction) and B (lateral), both 1/m > 0 (Johnson 1985 §4.2, as hertz_contact_ellipse):
/// the approach δ = G·P^{2/3}, the ellipse's a·b = ab·P^{2/3} and Kalker's C11, C22, C23, C33 at its a/b.
/// Throws InputError when the ellipse is outside Kalker's table (0.1 ≤ a/b ≤ 10).
struct HertzCoefficients {
  double G = 0.0;         ///< m/N^{2/3}
  double ab = 0.0;        ///< m²/N^{2/3}
  double a_over_b = 1.0;  ///< (–)
  double C11 = 0.0, C22 = 0.0, C23 = 0.0, C33 = 0.0;
};
HertzCoefficients hertz_coefficients(double A, double B, double young, double poisson);

/// Kinematics of one wheelset's DOFs (from the vehicle's state) and of its two rails at the wheelset.
struct WheelsetKinematics {
  double y = 0, y_dot = 0;       ///< wheelset lateral (m, + left) and rate
  double z = 0, z_dot = 0;       ///< wheelset vertical (m, + up) from the position where the wheels
                                 ///< touch undeformed, smooth rails without compression, and rate
  double roll = 0, roll_dot = 0; ///< wheelset roll (rad, about +x: left side up) and rate
  double yaw = 0, yaw_dot = 0;   ///< wheelset (or bogie) yaw (rad, about +z) and rate
};
struct RailKinematics {
  double z[2] = {0, 0}, z_dot[2] = {0, 0};  ///< rail top height at the wheel, irregularity included (m, + up)
  double y[2] = {0, 0}, y_dot[2] = {0, 0};  ///< rail lateral at the wheel, irregularity included (m, + left)
};

/// The contact state of a conical-tread wheelset on its rails (small angles):
/// dy = y − (y_rail,L + y_rail,R)/2;
/// dz_L = z + b0·roll − λ·dy − z_rail,L,  dz_R = z − b0·roll + λ·dy − z_rail,R
/// (the left rolling radius grows by λ·dy as the wheelset moves left, lowering that contact point);
/// the rates likewise; yaw as given.
WheelsetContactState conical_tread_state(const HertzCreepParams& params, const WheelsetRef& wheelset,
                                         const WheelsetKinematics& w, const RailKinematics& rails,
                                         double speed);

/// Generalised forces of the contact on the wheelset DOFs (the rails receive the opposite):
/// fy = Fy_0 + Fy_1 on dof_y; fz = P_0 + P_1 on dof_z; m_roll = b0·(P_0 − P_1) + r0·(Fy_0 + Fy_1)
/// on dof_roll (the forces act at (0, ±b0, −r0) from the wheelset CG); m_yaw = Mz on dof_yaw
/// (the bogie's yaw when yaw_is_bogie).
struct WheelsetGeneralizedForces {
  double fy = 0, fz = 0, m_roll = 0, m_yaw = 0;
};
WheelsetGeneralizedForces generalized_forces(const WheelsetRef& wheelset,
                                             const WheelsetContactForces& forces);

}  // namespace tblad
