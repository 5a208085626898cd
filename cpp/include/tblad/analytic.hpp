#pragma once
/// \file analytic.hpp
/// Closed-form reference solutions, independent of the finite elements: used by the validation
/// tests and offered to users as the classical moving-load references.
#include <vector>
#include "tblad/sparse.hpp"

namespace tblad {

/// Frýba's modal series for constant forces crossing a simply supported Euler–Bernoulli beam
/// (Frýba, Vibration of Solids and Structures under Moving Loads, 3rd ed. 1999, §1.1–1.3):
///   w(x,t) = Σ_n q_n(t)·sin(nπx/L),  q̈_n + 2ξ_nω_n q̇_n + ω_n² q_n = (2/(mL)) Σ_k P_k sin(nπ x_k(t)/L)
/// for each force on the beam, with ω_n = (nπ/L)²·√(EI/m), solved in closed form per mode and force
/// (forced phase while on the beam, then damped free vibration after it leaves).
struct FrybaBeam {
  double L = 0.0;   ///< span (m)
  double EI = 0.0;  ///< bending stiffness (N·m²)
  double m = 0.0;   ///< mass per length (kg/m)
  /// Modal damping: ξ_n = alpha/(2ω_n) + beta·ω_n/2 (Rayleigh), both 0 = undamped.
  double rayleigh_alpha = 0.0, rayleigh_beta = 0.0;
  int modes = 100;  ///< number of terms of the series
};

/// Deflection (m, positive downward) and acceleration (m/s², positive downward) at x (m) for each
/// time in `times` (s). Force k enters the beam at t = (offsets[k] − x_start)/speed.
struct FrybaResult {
  Vec deflection, acceleration;
};
FrybaResult fryba_moving_forces(const FrybaBeam& beam, const std::vector<double>& loads,
                                const std::vector<double>& offsets, double speed, double x_start,
                                double x, const std::vector<double>& times);

}  // namespace tblad
