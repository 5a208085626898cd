#pragma once
/// \file ida.hpp
/// The same second-order system integrated by SUNDIALS IDA in first-order form
/// y = [u; v], F(t, y, ẏ) = [u̇ − v ; M·v̇ + C·v + K·u − f(t,u,v)] = 0, with the KLU sparse solver.
/// Available when built with TBLAD_WITH_IDA; otherwise ida_available() is false and
/// integrate_ida throws.
#include <vector>
#include "tblad/system.hpp"
#include "tblad/newmark.hpp"

namespace tblad {

struct IdaOptions {
  double rtol = 1e-8;       ///< relative tolerance
  double atol = 1e-12;      ///< absolute tolerance (m, m/s)
  double max_step = 0.0;    ///< largest internal step (s); 0 = IDA's choice
  long max_steps = 500000;  ///< internal steps allowed between two output times
};

bool ida_available();

/// Integrates from t0 with (u0, v0) and calls `observer` at each of `output_times` (increasing, > t0)
/// with (index from 1, t, u, v, a). The Jacobian ignores the force's state dependence (modified Newton).
void integrate_ida(SecondOrderSystem& system, const IdaOptions& options, double t0, const Vec& u0,
                   const Vec& v0, const std::vector<double>& output_times,
                   const StepObserver& observer);

}  // namespace tblad
