#pragma once
/// \file cholmod_view.hpp
/// CHOLMOD's view of a compressed symmetric matrix, for the code that calls CHOLMOD itself (the
/// library's solver, the solve benchmark). Kept out of linear_solver.hpp so that its users do not
/// see cholmod.h.
#include <cholmod.h>

#include "tblad/errors.hpp"
#include "tblad/sparse.hpp"

namespace tblad {

/// CHOLMOD's view (no copy) of the compressed symmetric matrix `a`, its lower triangle used
/// (stype −1). Throws SimulationError if `a` is not compressed.
inline cholmod_sparse cholmod_lower_view(const SparseMatrix& a) {
  if (!a.isCompressed()) throw SimulationError("CHOLMOD: the matrix must be compressed");
  cholmod_sparse s{};
  s.nrow = a.rows();
  s.ncol = a.cols();
  s.nzmax = a.nonZeros();
  s.p = const_cast<int*>(a.outerIndexPtr());
  s.i = const_cast<int*>(a.innerIndexPtr());
  s.x = const_cast<double*>(a.valuePtr());
  s.stype = -1;  // use the lower triangle
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

}  // namespace tblad
