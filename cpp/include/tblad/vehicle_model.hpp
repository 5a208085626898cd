#pragma once
/// \file vehicle_model.hpp
/// What the coupled solver needs of an assembled vehicle (a car, or any rail vehicle built by the
/// multibody assembler of vehicle.hpp): its linear M, C, K, its gravity load, and where its
/// wheelsets are and which DOFs move them.
#include <string>
#include <vector>

#include "tblad/sparse.hpp"

namespace tblad {

/// One wheelset as the wheel–rail contact sees it. DOF indices are into the vehicle's DOF vector;
/// −1 where the vehicle has no such DOF.
struct WheelsetRef {
  double x = 0.0;        ///< longitudinal position relative to the vehicle's reference point (m, + forward)
  int dof_y = -1;        ///< wheelset lateral displacement (m, + left)
  int dof_z = -1;        ///< wheelset vertical displacement (m, + up)
  int dof_roll = -1;     ///< wheelset roll (rad, about +x)
  int dof_yaw = -1;      ///< the wheelset's yaw (rad, about +z): its own DOF, or its bogie's yaw
  bool yaw_is_bogie = false;  ///< true when dof_yaw is the bogie's (the 27-DOF car has no wheelset yaw)
  double b0 = 0.7465;    ///< lateral half-distance of the two contact points (m)
  double r0 = 0.42;      ///< nominal rolling radius (m)
  double static_load_left = 0.0, static_load_right = 0.0;  ///< static wheel loads (N)
  std::string body;      ///< name of the wheelset body: its DOFs are those named "<body>.*"
};

struct VehicleModel {
  std::string name;
  int size() const { return static_cast<int>(M.rows()); }
  /// Mass, damping and stiffness (kg, kg·m², N·s/m, N/m …), (nd, nd), symmetric.
  Mat M, C, K;
  /// Gravity load (N, N·m), (nd): −m·g on every vertical DOF.
  Vec gravity;
  /// Name of every DOF, e.g. "carbody.z", "bogie1.yaw", "wheelset3.roll", (nd).
  std::vector<std::string> dof_names;
  std::vector<WheelsetRef> wheelsets;
  /// DOFs of the car body for the comfort outputs (−1 if absent).
  int carbody_y = -1, carbody_z = -1, carbody_roll = -1, carbody_pitch = -1, carbody_yaw = -1;
  /// Total mass (kg).
  double total_mass = 0.0;
};

/// A train: vehicles at longitudinal offsets, all at the same speed.
struct Train {
  std::vector<VehicleModel> vehicles;
  /// Distance of each vehicle's reference point behind the train's front reference (m), ≥ 0.
  std::vector<double> offsets;
};

}  // namespace tblad
