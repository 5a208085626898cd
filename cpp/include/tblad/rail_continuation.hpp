#pragma once
/// \file rail_continuation.hpp
/// The track–bridge flexibility that the coupled step's contact problem uses, and the rails
/// continued beyond the modelled track (the same rail on the same pads to rigid ground, statically
/// condensed onto the end nodes).
#include <string>
#include <vector>

#include "tblad/coupled_kinematics.hpp"
#include "tblad/linear_solver.hpp"

namespace tblad {

// K̂⁻¹ of the track–bridge system between the rail DOFs of nodes within a window, in 8×8 node blocks
// (local DOF = 2·(2·rail + direction) + {0: w, 1: θ}), in m/N, 1/N and rad/(N·m). K̂ = `keff`, the
// effective stiffness that `solver` holds factorised. Computed by the banded method (linear in the
// track's length: the local track DOFs banded, the bridge's modes and a ladder frame's rigid DOFs a
// low-rank correction), or, where the track is not banded, column by column with `solver`; both
// give K̂⁻¹ to round-off.
class RailFlexibility {
 public:
  using Block = Eigen::Matrix<double, 8, 8>;
  RailFlexibility(const TrackBridgeModel& tb, const SparseMatrix& keff, LinearSolver& solver, double window);
  // K̂⁻¹(a, b) for two rail DOFs (modal DOFs on a track without rails), 0 outside the window.
  double at(int a, int b) const {
    if (dense_.size()) return dense_(a - dense_first_, b - dense_first_);
    const int i = dof_node_[a], j = dof_node_[b];
    if (i < 0 || j < 0) return 0.0;
    if (j < lo_[i] || j > hi_[i]) return 0.0;
    return blocks_[offset_[i] + (j - lo_[i])](dof_local_[a], dof_local_[b]);
  }
  double between(const Functional& f, const Functional& g) const {
    double s = 0;
    for (int a = 0; a < f.n; ++a)
      for (int b = 0; b < g.n; ++b) s += f.w[a] * g.w[b] * at(f.dofs[a], g.dofs[b]);
    return s;
  }
  /// A functional's term located in the stored blocks: its rail node (−1: none) and local DOF.
  struct Located {
    int node = -1, local = 0;
  };
  /// Locates f's terms into out[0 .. f.n) (once per placement, for between() below).
  void locate(const Functional& f, Located* out) const {
    for (int a = 0; a < f.n; ++a)
      out[a] = dense_.size() ? Located{-1, 0} : Located{dof_node_[f.dofs[a]], dof_local_[f.dofs[a]]};
  }
  /// between(f, g) with the terms located by locate(): the same sum in the same order (the terms
  /// outside the window, zero, left out: adding them changes no bit), without the per-term lookups.
  double between(const Functional& f, const Located* lf, const Functional& g, const Located* lg) const {
    if (dense_.size()) return between(f, g);
    double s = 0;
    for (int a = 0; a < f.n; ++a) {
      const int i = lf[a].node;
      if (i < 0) continue;
      const int lo = lo_[i], hi = hi_[i], la = lf[a].local;
      const Block* row = blocks_.data() + offset_[i];
      const double wa = f.w[a];
      for (int b = 0; b < g.n; ++b) {
        const int j = lg[b].node;
        if (j < lo || j > hi) continue;
        s += wa * g.w[b] * row[j - lo](la, lg[b].local);
      }
    }
    return s;
  }
  /// "banded", "columns" (the general method) or "modes" (a track without rails), and the banded
  /// method's sizes: the local DOFs' half-bandwidth, the widest window pair in their order, the
  /// number of global DOFs.
  const std::string& method() const { return method_; }
  int band() const { return band_; }
  int window_band() const { return window_band_; }
  int global_dofs() const { return n_global_; }

 private:
  std::vector<double> nodes_;
  std::vector<int> dof_node_, dof_local_, lo_, hi_, offset_;
  std::vector<Block> blocks_;
  std::string method_;
  int band_ = 0, window_band_ = 0, n_global_ = 0;
  bool pair(int i, int j) const;
  bool banded(const TrackBridgeModel& tb, const SparseMatrix& keff);
  // the banded method's stages (rail_continuation.cpp)
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Banded;
  bool banded_order(const TrackBridgeModel& tb, const SparseMatrix& keff, Banded& f) const;
  void banded_factor(const SparseMatrix& keff, Banded& f) const;
  void banded_window(const TrackBridgeModel& tb, const Banded& f);
  void banded_low_rank(const TrackBridgeModel& tb, Banded& f);
  void by_columns(const TrackBridgeModel& tb, LinearSolver& solver);
  // A track without rails (the wheels on the deck) reads the modal coordinates: K̂⁻¹ between all
  // of them, dense (modes × modes, one solve per mode), and no window.
  void by_modes(const TrackBridgeModel& tb, LinearSolver& solver);
  int dense_first_ = 0;  // the first modal DOF
  Mat dense_;
};


// The rails beyond the modelled track: the same rail on the same pads to rigid ground.
struct RailSegment {  // the continued rail beyond one end, statically condensed
  std::vector<double> nodes;  // local ξ ≥ 0 outward from the end node (m), every quarter fastener spacing
  std::vector<double> pads;   // local ξ of its pads (m)
  double k_pad = 0.0;         // stiffness of each pad (N/m), made statically equivalent to the approach
  double EI = 0.0;            // bending stiffness of the rail (N·m²)
  // Inverse stiffness of the interior DOFs (all but the end node's; DOF 2·node + {0: w, 1: θ} − 2),
  // its top-left block over the DOFs of the elements within `reach` (all a wheel can load), in m/N,
  // m/(N·m) = 1/N and rad/(N·m)
  Mat Kinv;
  Mat T;                      // interior response to a unit end displacement: −Kii⁻¹·Ki0 (all interior DOFs)
  double reach = 0.0;         // ξ up to which a wheel is coupled to the end node (m)
  bool valid = false;
};
struct RailContinuation {
  Eigen::Matrix2d K_end[2][2][2];  // [rail][direction][end 0 = x_begin, 1 = x_end], on [w, θ]
  double h_inf[2][2];              // [rail][direction] static point flexibility (m/N)
  RailSegment seg[2][2][2];        // [rail][direction][end]
};

/// The continuation at both ends of both rails in both directions (its pads made statically
/// equivalent to the modelled approach track).
RailContinuation rail_continuation(const TrackBridgeModel& tb);

}  // namespace tblad
