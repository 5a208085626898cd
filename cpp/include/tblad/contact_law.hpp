#pragma once
/// \file contact_law.hpp
/// The wheel–rail contact law as a plug-in of the coupled step.
///
/// Each wheelset meets its rails in three *channels*: 0 the left wheel's vertical, 1 the right
/// wheel's vertical, 2 the wheelset's lateral (against the mean of the two rails). A channel has a
/// relative displacement d (wheel minus rail, irregularity included: d_z > 0 is separation, d_y > 0
/// the wheelset left of the rails), its rate, and a force λ (0, 1: the normal force P on the wheel,
/// N, + compression; 2: the lateral force on the wheelset, N, + left). A law states the residual
/// R(λ, d, ḋ) whose zero it imposes, and its partial derivatives:
///   - a force law (hertz-creep): R = λ − φ(d, ḋ);
///   - a kinematic constraint (corresponding): R = d (the wheels follow the rails).
/// The coupled step solves R = 0 for all wheelsets together, with the track's and the vehicles'
/// flexibility linking λ and d, and knows no law by name: a new law is a new implementation of
/// this interface (see contact_corresponding.cpp, contact_hertz_creep.cpp).
#include <memory>
#include <string>

#include "tblad/contact.hpp"
#include "tblad/vehicle_model.hpp"

namespace tblad {

constexpr int kContactChannels = 3;  ///< per wheelset: left vertical, right vertical, lateral

/// The forces of the rails on one wheelset (the rails receive the opposite).
struct WheelForces {
  double P[2] = {0, 0};   ///< vertical force per wheel (N, + up on the wheel; 0 left, 1 right)
  double Fy[2] = {0, 0};  ///< lateral force on each wheel (N, + left)
  double Mz = 0.0;        ///< yaw moment on the wheelset's yaw DOF (N·m, about +z)
};

/// The kinematics of one wheelset's three channels.
struct ChannelKinematics {
  double d[kContactChannels] = {0, 0, 0};     ///< wheel − rail (m): dz_left, dz_right (+ separation), dy (+ left)
  double rate[kContactChannels] = {0, 0, 0};  ///< their rates (m/s), convective part V·∂/∂x included
  double yaw = 0.0, yaw_rate = 0.0;           ///< wheelset (or bogie) yaw (rad, about +z) and rate (rad/s)
  double speed = 0.0;                         ///< forward speed V (m/s), > 0
  double x = 0.0;                             ///< wheelset position (m), for messages
};

/// A law's residual at (λ, kinematics) with its partial derivatives (row: residual, column: channel).
struct ChannelResidual {
  double r[kContactChannels] = {0, 0, 0};  ///< the residual (N for a force law, m for a constraint)
  double dr_dlam[kContactChannels][kContactChannels] = {};   ///< ∂R/∂λ
  double dr_dd[kContactChannels][kContactChannels] = {};     ///< ∂R/∂d (1/m·unit)
  double dr_drate[kContactChannels][kContactChannels] = {};  ///< ∂R/∂ḋ (s/m·unit)
  WheelForces forces;           ///< the wheel forces that go with λ at these kinematics
  bool in_contact[2] = {true, true};  ///< false where the wheel is separated from its rail
};

/// A wheel–rail contact law.
class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  /// Name for messages and results ("corresponding", "hertz-creep", …).
  virtual std::string name() const = 0;
  /// True for a kinematic constraint (R = d): λ are multipliers, the wheelsets' rates are projected
  /// onto the rails' after each step (post_step), and IDA cannot integrate it (an index-3 DAE).
  virtual bool is_constraint() const = 0;
  /// Throws InputError naming the field for bad parameters.
  virtual void validate() const {}
  /// The residual and its derivatives for one wheelset at channel forces λ (N) and kinematics k.
  virtual void evaluate(const WheelsetRef& wheelset, const double lam[kContactChannels],
                        const ChannelKinematics& k, ChannelResidual& out) const = 0;
  /// Force laws only: the wheel forces as a function of the kinematics (for IDA); the channel
  /// forces λ = (P_left, P_right, Fy_left + Fy_right). A constraint throws InputError.
  virtual void forces(const WheelsetRef& wheelset, const ChannelKinematics& k, WheelForces& out) const;
  /// Static start: the wheels are first placed on the rails with closed gaps (d = 0) and the static
  /// loads P solved; a law may then ask the vehicles to sink by the compression (m, ≥ 0) it needs to
  /// carry P (Hertz: G·P^{2/3}). Each vehicle sinks rigidly by its wheels' mean.
  virtual double static_compression(const WheelsetRef& wheelset, double P) const {
    (void)wheelset;
    (void)P;
    return 0.0;
  }
  /// Whether the step should project each wheelset's vertical, roll and lateral rates and
  /// accelerations onto the rails' motion after it (constraints: removes the index-3 drift).
  virtual bool project_rates_after_step() const { return is_constraint(); }
};

/// `corresponding`: the wheelsets' vertical, roll and lateral motions follow the rails at their
/// contact points (R = d); the lateral force is split equally between the two wheels.
std::shared_ptr<const ContactLaw> make_corresponding_law();

/// `hertz-creep`: nonlinear Hertz springs (unilateral: zero force in separation), Kalker linear
/// creep with Shen–Hedrick–Elkins saturation, gravitational stiffness and a flange spring
/// (hertz_creep_forces in contact.hpp); R = λ − (P_left, P_right, Fy_left + Fy_right).
std::shared_ptr<const ContactLaw> make_hertz_creep_law(const HertzCreepParams& params);

}  // namespace tblad
