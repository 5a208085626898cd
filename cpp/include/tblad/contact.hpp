#pragma once
/// \file contact.hpp
/// Wheel–rail contact laws (MODEL.md §3). `corresponding` (wheels follow the rails) is a kinematic
/// constraint that the coupled solver imposes itself; `hertz-creep` is a force law evaluated here:
/// nonlinear Hertz springs vertically (P = (δ/G)^{3/2}, zero on separation), Kalker linear creep
/// with Shen–Hedrick–Elkins saturation laterally and longitudinally, gravitational stiffness from
/// the conicity λ, and a flange spring beyond a clearance.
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
  double Mz = 0.0;           ///< yaw moment on the wheelset from longitudinal creep (N·m, about +z)
  bool in_contact[2] = {true, true};
  double dP_ddz[2] = {0, 0};     ///< ∂P/∂dz (N/m, ≤ 0)
  double dFy_ddy = 0.0;          ///< ∂(Fy0 + Fy1)/∂dy (N/m)
  double dFy_ddy_dot = 0.0;      ///< ∂(Fy0 + Fy1)/∂dy_dot (N·s/m)
};

/// Hertz constant G (m/N^{2/3}) for wheel radius R (m): G = 4.57·R^−0.149·1e−8 (for the conical tread).
double hertz_constant(double wheel_radius);

/// Evaluates the hertz-creep law for one wheelset.
void hertz_creep_forces(const HertzCreepParams& params, const WheelsetRef& wheelset,
                        const WheelsetContactState& state, WheelsetContactForces& out);

}  // namespace tblad
