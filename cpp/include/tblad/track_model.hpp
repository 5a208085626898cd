#pragma once
/// \file track_model.hpp
/// The assembled, time-invariant track–bridge system (paper Eq. 2–12): two rails in vertical and
/// lateral bending on discrete fasteners, ladder sleepers or slab track, coupled to the bridge's
/// modes at the track's eccentric position. The moving wheels read and load the rails through
/// rail_at(); everything else is fixed, so M, C, K are assembled and factorised once.
#include <string>
#include <vector>

#include "tblad/plane_beam.hpp"  // PointInterpolation
#include "tblad/sparse.hpp"

namespace tblad {

enum class RailDirection { Vertical = 0, Lateral = 1 };

/// A named linear functional of the DOF vector: value = Σ weights[i]·u[dofs[i]] (modal DOFs included).
struct Probe {
  std::string name;   ///< e.g. "deck.vertical@13.5", "sleeper.vertical.left@40.5"
  std::string unit;   ///< unit of the value (m for displacements; velocities/accelerations follow)
  std::vector<int> dofs;
  std::vector<double> weights;
  double value(const Vec& u) const {
    double s = 0;
    for (size_t i = 0; i < dofs.size(); ++i) s += weights[i] * u[dofs[i]];
    return s;
  }
};

/// A spring-damper of the track (pad, isolator, buffer pad) whose force is an output:
/// force = k·(Σ g_i u_i) + c·(Σ g_i v_i), positive in compression/… as its `kind` documents.
struct ConnectionForce {
  std::string kind;   ///< "pad.vertical", "pad.lateral", "isolator.vertical", "isolator.shear", "buffer.lateral"
  double x = 0.0;     ///< position along the track (m)
  int rail = -1;      ///< 0 left, 1 right, −1 none
  bool on_bridge = false;
  double k = 0.0, c = 0.0;
  std::vector<int> dofs;
  std::vector<double> g;
};

struct TrackBridgeModel {
  /// Total DOFs: track DOFs first, then the bridge's modal coordinates.
  int ndof = 0;
  int first_modal_dof = 0;  ///< index of modal coordinate 0; n_modes follow
  int n_modes = 0;
  SparseMatrix M, C, K;     ///< (ndof, ndof), symmetric; C, K positive semi-definite
  Vec gravity;              ///< (ndof) gravity load of the track's own masses (N), −m·g on vertical DOFs
  double x_begin = 0.0, x_end = 0.0;        ///< modelled track extent (m)
  double bridge_begin = 0.0, bridge_end = 0.0;  ///< deck extent (m)
  std::string track_type;   ///< "ladder" or "slab"
  /// Rail displacement at x for rail 0 (left, y = +b0) or 1 (right): vertical (m, up) or lateral
  /// (m, left). Outside [x_begin, x_end] the rail is rigid: n = 0.
  PointInterpolation rail_at(int rail, RailDirection dir, double x) const;
  /// The rail mesh per rail and direction: node x (m) and the free DOF of [w, θ] per node.
  std::vector<double> rail_nodes;                 ///< (nn) m, shared by the four rail beams
  std::vector<int> rail_dofs[2][2];               ///< [rail][direction] → 2·nn DOF indices
  /// Output probes (deck at mid-spans at the track, sleepers at mid-spans …) and connections.
  std::vector<Probe> probes;
  std::vector<ConnectionForce> connections;
  /// Finds a probe by name; throws InputError("probe", ...) if absent.
  const Probe& probe(const std::string& name) const;
  /// DOF counts by part, for reports: "rails", "sleepers", "modes".
  std::vector<std::pair<std::string, int>> dof_counts;
};

}  // namespace tblad
