#pragma once
/// \file damping.hpp
/// Rayleigh damping C = αM + βK (paper Eq. 17–18) and its modal damping ratios.
namespace tblad {

struct RayleighCoefficients {
  double alpha = 0.0;  ///< mass-proportional coefficient (1/s)
  double beta = 0.0;   ///< stiffness-proportional coefficient (s)
  /// Damping ratio at circular frequency ω (rad/s): ξ = α/(2ω) + βω/2.
  double ratio_at(double omega) const { return alpha / (2.0 * omega) + beta * omega / 2.0; }
};

/// Eq. (18): the coefficients giving ratios xi1, xi2 at frequencies f1 < f2 (Hz).
/// Throws InputError naming f1/f2/xi1/xi2 if f1 ≥ f2, a value is ≤ 0 or a ratio is ≥ 1.
RayleighCoefficients rayleigh_from_frequencies(double f1, double f2, double xi1, double xi2);

}  // namespace tblad
