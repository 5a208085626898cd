#include "tblad/ida.hpp"

#include <sstream>

#include "tblad/errors.hpp"

#ifdef TBLAD_WITH_IDA
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <memory>

#include "tblad/linear_solver.hpp"
#endif

namespace tblad {

#ifndef TBLAD_WITH_IDA

bool ida_available() { return false; }

void integrate_ida(SecondOrderSystem&, const IdaOptions&, double, const Vec&, const Vec&,
                   const std::vector<double>&, const StepObserver&) {
  throw SimulationError("tblad was built without SUNDIALS IDA (configure with -DTBLAD_WITH_IDA=ON)");
}

#else

bool ida_available() { return true; }

namespace {

struct IdaData {
  SecondOrderSystem* system;
  int n;
  Vec u, v, vdot, f;
  SparseMatrix pattern;  // sparsity of [[I, I], [K, M + C]] in CSC
};

int residual(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user) {
  auto* d = static_cast<IdaData*>(user);
  const int n = d->n;
  Eigen::Map<const Vec> y(N_VGetArrayPointer(yy), 2 * n), ydot(N_VGetArrayPointer(yp), 2 * n);
  Eigen::Map<Vec> r(N_VGetArrayPointer(rr), 2 * n);
  d->u = y.head(n);
  d->v = y.tail(n);
  d->vdot = ydot.tail(n);
  d->f.setZero();
  d->system->force(t, d->u, d->v, d->f);
  r.head(n) = ydot.head(n) - d->v;
  r.tail(n) = d->system->mass() * d->vdot + d->system->damping() * d->v +
              d->system->stiffness() * d->u - d->f;
  return r.allFinite() ? 0 : 1;  // 1: recoverable error, IDA retries with a smaller step
}

// J = dF/dy + cj dF/dẏ = [[cj I, −I], [K, C + cj M]]
int jacobian(sunrealtype, sunrealtype cj, N_Vector, N_Vector, N_Vector, SUNMatrix J, void* user,
             N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<IdaData*>(user);
  const int n = d->n;
  TripletList t;
  for (int i = 0; i < n; ++i) {
    t.add(i, i, cj);
    t.add(i, n + i, -1.0);
  }
  const SparseMatrix& K = d->system->stiffness();
  const SparseMatrix lower = d->system->damping() + cj * d->system->mass();
  for (int c = 0; c < n; ++c) {
    for (SparseMatrix::InnerIterator it(K, c); it; ++it) t.add(n + it.row(), c, it.value());
    for (SparseMatrix::InnerIterator it(lower, c); it; ++it) t.add(n + it.row(), n + c, it.value());
  }
  // keep the stored pattern (KLU's symbolic analysis is reused): explicit zeros stay.
  SparseMatrix a = t.build(2 * n);
  SparseMatrix full = d->pattern;
  for (int c = 0; c < 2 * n; ++c) {
    SparseMatrix::InnerIterator ia(a, c);
    for (SparseMatrix::InnerIterator ip(full, c); ip; ++ip) {
      ip.valueRef() = 0.0;
      while (ia && ia.row() < ip.row()) ++ia;
      if (ia && ia.row() == ip.row()) ip.valueRef() = ia.value();
    }
  }
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rowval = SUNSparseMatrix_IndexValues(J);
  sunrealtype* data = SUNSparseMatrix_Data(J);
  for (int c = 0; c <= 2 * n; ++c) colptr[c] = full.outerIndexPtr()[c];
  for (int k = 0; k < full.nonZeros(); ++k) {
    rowval[k] = full.innerIndexPtr()[k];
    data[k] = full.valuePtr()[k];
  }
  return 0;
}

void ida_check(int flag, const char* what) {
  if (flag < 0) {
    std::ostringstream s;
    s << "SUNDIALS IDA: " << what << " failed with flag " << flag;
    throw SimulationError(s.str());
  }
}

}  // namespace

void integrate_ida(SecondOrderSystem& system, const IdaOptions& options, double t0, const Vec& u0,
                   const Vec& v0, const std::vector<double>& output_times,
                   const StepObserver& observer) {
  const int n = system.size();
  if (u0.size() != n) throw InputError("u0", "must have length " + std::to_string(n));
  if (v0.size() != n) throw InputError("v0", "must have length " + std::to_string(n));
  check::positive("rtol", options.rtol, "(relative)");
  check::positive("atol", options.atol, "(m, m/s)");
  double prev = t0;
  for (size_t i = 0; i < output_times.size(); ++i) {
    if (!(output_times[i] > prev))
      throw InputError("output_times", "must be increasing and after t0");
    prev = output_times[i];
  }

  IdaData d{&system, n, u0, v0, Vec::Zero(n), Vec::Zero(n), {}};
  {  // union pattern of the Jacobian for every cj
    TripletList t;
    for (int i = 0; i < n; ++i) {
      t.add(i, i, 1.0);
      t.add(i, n + i, 1.0);
      t.add(n + i, n + i, 1.0);
    }
    const SparseMatrix sum = system.stiffness().cwiseAbs() + system.mass().cwiseAbs() +
                             system.damping().cwiseAbs();
    for (int c = 0; c < n; ++c)
      for (SparseMatrix::InnerIterator it(sum, c); it; ++it) {
        t.add(n + it.row(), c, 1.0);
        t.add(n + it.row(), n + c, 1.0);
      }
    d.pattern = t.build(2 * n);
  }

  // consistent initial derivative: M·v̇0 = f − C·v0 − K·u0
  Vec f0 = Vec::Zero(n);
  system.force(t0, u0, v0, f0);
  Vec rhs = f0 - system.damping() * v0 - system.stiffness() * u0, a0;
  auto ms = make_solver(SolverKind::Cholmod);
  ms->compute(system.mass());
  ms->solve(rhs, a0);

  SUNContext ctx = nullptr;
  ida_check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  N_Vector yy = N_VNew_Serial(2 * n, ctx), yp = N_VNew_Serial(2 * n, ctx);
  Eigen::Map<Vec>(N_VGetArrayPointer(yy), 2 * n) << u0, v0;
  Eigen::Map<Vec>(N_VGetArrayPointer(yp), 2 * n) << v0, a0;
  void* mem = IDACreate(ctx);
  SUNMatrix A = SUNSparseMatrix(2 * n, 2 * n, d.pattern.nonZeros(), CSC_MAT, ctx);
  SUNLinearSolver LS = SUNLinSol_KLU(yy, A, ctx);
  auto cleanup = [&]() {
    IDAFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(yy);
    N_VDestroy(yp);
    SUNContext_Free(&ctx);
  };
  try {
    ida_check(IDAInit(mem, residual, t0, yy, yp), "IDAInit");
    ida_check(IDASStolerances(mem, options.rtol, options.atol), "IDASStolerances");
    ida_check(IDASetUserData(mem, &d), "IDASetUserData");
    ida_check(IDASetLinearSolver(mem, LS, A), "IDASetLinearSolver");
    ida_check(IDASetJacFn(mem, jacobian), "IDASetJacFn");
    ida_check(IDASetMaxNumSteps(mem, options.max_steps), "IDASetMaxNumSteps");
    if (options.max_step > 0) ida_check(IDASetMaxStep(mem, options.max_step), "IDASetMaxStep");
    Vec u(n), v(n), a(n);
    for (size_t i = 0; i < output_times.size(); ++i) {
      sunrealtype tret = 0;
      const int flag = IDASolve(mem, output_times[i], &tret, yy, yp, IDA_NORMAL);
      if (flag < 0) {
        std::ostringstream s;
        s << "SUNDIALS IDA: IDASolve failed with flag " << flag << " before t = " << output_times[i]
          << " s (reached " << tret << " s)";
        throw SimulationError(s.str());
      }
      Eigen::Map<const Vec> y(N_VGetArrayPointer(yy), 2 * n), ydot(N_VGetArrayPointer(yp), 2 * n);
      u = y.head(n);
      v = y.tail(n);
      a = ydot.tail(n);
      if (observer) observer(static_cast<int>(i) + 1, tret, u, v, a);
    }
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
}

#endif

}  // namespace tblad
