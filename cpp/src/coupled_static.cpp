/// \file coupled_static.cpp
/// The static start of the coupled run: the train at rest on the track under gravity.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "tblad/coupled_model.hpp"
#include "tblad/errors.hpp"

namespace tblad {

namespace {

// The static equilibrium with the wheels held on the rails (closed gaps): the KKT system
// [K_tb 0 Gᵀ; 0 K_v −Wᵀ; G −W −Hvirt] [u_tb; u_v; λ] = [g_tb; g_v; −r], solved by UMFPACK.
void solve_static(const CoupledModel& m, CoupledState& s) {
  const int ntb = m.ntb, nv = m.nv, nch = m.nch;
  const Placement& p = s.place;
  const int n = ntb + nv + nch;
  TripletList t;
  for (int k = 0; k < m.K_tb.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(m.K_tb, k); it; ++it) t.add(it.row(), it.col(), it.value());
  for (int i = 0; i < m.nveh; ++i) {
    const auto& K = m.train.vehicles[i].K;
    for (int r = 0; r < K.rows(); ++r)
      for (int c = 0; c < K.cols(); ++c) t.add(ntb + m.vbase[i] + r, ntb + m.vbase[i] + c, K(r, c));
  }
  for (int w = 0; w < m.nws; ++w) {
    const auto& ws = *m.slots[w].ref;
    for (int c = 0; c < kContactChannels; ++c) {
      const int row = ntb + nv + kContactChannels * w + c;
      const Functional& f = p.G[kContactChannels * w + c];
      for (int a = 0; a < f.n; ++a) {
        t.add(row, f.dofs[a], f.w[a]);
        t.add(f.dofs[a], row, f.w[a]);
      }
      std::pair<int, double> dir[2];
      int nd = 0;
      if (c == 2) {
        dir[nd++] = {ws.dof_y, 1.0};
      } else {
        dir[nd++] = {ws.dof_z, 1.0};
        dir[nd++] = {ws.dof_roll, c == 0 ? ws.b0 : -ws.b0};
      }
      for (int k = 0; k < nd; ++k) {
        t.add(row, ntb + m.slots[w].base + dir[k].first, -dir[k].second);
        t.add(ntb + m.slots[w].base + dir[k].first, row, -dir[k].second);
      }
      for (int q = 0; q < nch; ++q)
        if (p.Hvirt(kContactChannels * w + c, q) != 0.0) t.add(row, ntb + nv + q, -p.Hvirt(kContactChannels * w + c, q));
    }
  }
  Vec rhs = Vec::Zero(n);
  rhs.head(ntb) = m.gravity_tb;
  rhs.segment(ntb, nv) = m.gravity_v;
  for (int w = 0; w < m.nws; ++w)
    for (int c = 0; c < kContactChannels; ++c) rhs[ntb + nv + kContactChannels * w + c] = -m.irregularity_value(p, w, c);
  SparseMatrix kkt = t.build(n);
  auto lu = make_solver(SolverKind::Umfpack);
  try {
    lu->compute(kkt);
  } catch (const SimulationError&) {
    throw SimulationError("static equilibrium: the train–track–bridge system is singular (a vehicle "
                          "DOF without stiffness once the wheels are held by the rails?)");
  }
  Vec x;
  lu->solve(rhs, x);
  s.u_tb = x.head(ntb);
  s.u_v = x.segment(ntb, nv);
  for (int w = 0; w < m.nws; ++w) {
    WheelForces& f = s.forces[w];
    f.P[0] = x[ntb + nv + kContactChannels * w + 0];
    f.P[1] = x[ntb + nv + kContactChannels * w + 1];
    f.Fy[0] = f.Fy[1] = 0.5 * x[ntb + nv + kContactChannels * w + 2];
    f.Mz = 0;
  }
  m.hvirt_apply(s.place, x.tail(nch), s.h);
}

// The static start under a force law. solve_static holds the wheels on the rails; a force law
// then carries the static loads through its own forces, which at those kinematics differ from the
// constraint's multipliers (the lateral one above all: at a centred wheelset the law's lateral
// force is zero, the constraint's is whatever holds the wheelset on the rails' lateral
// irregularity). Newton on the static equations with the law's forces, from the constrained
// solution (sunk by the law's compression), over x = [u_tb; u_v; λ]:
//   R_tb = g_tb − K_tb·u_tb + (track load of the wheel forces)       = 0,
//   R_v  = g_v  − K_v·u_v   + (vehicle load of the wheel forces)      = 0,
//   R_λ  = φ(d(x), ψ(x)) − λ                                          = 0,
// with λ = (P_left, P_right, ΣFy) per wheelset as in the step, the wheel forces P = λ_0, λ_1,
// Fy_left,right = (λ_2 ± ΔFy)/2 and the yaw moment Mz, ΔFy and Mz the law's at (d, ψ), and
// d = W·u_v − G·u_tb − irregularity + Hvirt·λ the channels' relative displacements. The law is
// evaluated at zero channel and yaw rates (the rates the step sees at the start of a train that has
// rested in this state), at the run's speed V: the creepages that are not rates — the rolling-radius
// difference's, the yaw angle's, the cone's spin — stay, so the start is in equilibrium under the
// law exactly as the first step evaluates it, and the accelerations at t = 0 vanish to the
// iteration's tolerance where the track has no irregularity.
namespace static_law {

// The law's outputs F_o = (P_left, P_right, ΣFy, ΔFy = Fy_left − Fy_right, Mz) at the kinematics.
void outputs(const WheelForces& f, double* F) {
  F[0] = f.P[0];
  F[1] = f.P[1];
  F[2] = f.Fy[0] + f.Fy[1];
  F[3] = f.Fy[0] - f.Fy[1];
  F[4] = f.Mz;
}

// ∂F_o/∂(d_0, d_1, d_2, ψ) at rates zero: rows 0–2 × the d columns from the law's evaluate (its
// exact derivatives, λ = φ by the implicit function), the rest by central differences of forces.
void sensitivities(const ContactLaw& law, const WheelsetRef& ws, const ChannelKinematics& k, bool has_yaw,
                   double L[5][4]) {
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 4; ++c) L[r][c] = 0.0;
  WheelForces f0;
  law.forces(ws, k, f0);
  double F0[5];
  outputs(f0, F0);
  const double lam[kContactChannels] = {F0[0], F0[1], F0[2]};
  ChannelResidual res;
  law.evaluate(ws, lam, k, res);
  Eigen::Matrix3d Rl, Rd;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Rl(i, j) = res.dr_dlam[i][j];
      Rd(i, j) = res.dr_dd[i][j];
    }
  const Eigen::Matrix3d dld = -Rl.partialPivLu().solve(Rd);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) L[i][j] = dld(i, j);
  const double h[4] = {1e-9, 1e-9, 1e-9, 1e-8};  // m, m, m, rad
  for (int c = 0; c < 4; ++c) {
    if (c == 3 && !has_yaw) continue;
    ChannelKinematics kp = k, km = k;
    double* qp = c < 3 ? &kp.d[c] : &kp.yaw;
    double* qm = c < 3 ? &km.d[c] : &km.yaw;
    *qp += h[c];
    *qm -= h[c];
    const double step = *qp - *qm;
    WheelForces fp, fm;
    law.forces(ws, kp, fp);
    law.forces(ws, km, fm);
    double Fp[5], Fm[5];
    outputs(fp, Fp);
    outputs(fm, Fm);
    for (int r = 0; r < 5; ++r) {
      if (r < 3 && c < 3) continue;
      if (r == 4 && !has_yaw) continue;
      L[r][c] = (Fp[r] - Fm[r]) / step;
    }
  }
}

struct Evaluation {
  Vec R;                                // (n) the residual [R_tb; R_v; R_λ] (N, N·m, modal)
  std::vector<ChannelKinematics> kin;   // (nws) at zero rates
  std::vector<WheelForces> law_forces;  // (nws) the law's forces at kin
  double channel = 0.0;                 // the largest |R_λ| (N)
  int worst = -1;                       // its channel
  double equations = 0.0;               // the largest |R_tb|, |R_v| (N, N·m; the modal DOFs' forces)
  double residual = 0.0;                // the larger of the two
};

void evaluate(const CoupledModel& m, const Placement& p, const Vec& x, Evaluation& e) {
  const int ntb = m.ntb, nv = m.nv, nch = m.nch;
  const Vec u_tb = x.head(ntb), u_v = x.segment(ntb, nv), lam = x.tail(nch);
  Vec h;
  m.hvirt_apply(p, lam, h);
  m.kinematics(p, u_tb, Vec::Zero(ntb), u_v, Vec::Zero(nv), h, Vec::Zero(nch), e.kin);
  std::vector<WheelForces> used(m.nws);
  e.law_forces.resize(m.nws);
  e.R.setZero(ntb + nv + nch);
  e.channel = 0.0;
  e.worst = -1;
  for (int w = 0; w < m.nws; ++w) {
    ChannelKinematics& k = e.kin[w];
    for (int c = 0; c < kContactChannels; ++c) k.rate[c] = 0.0;
    k.yaw_rate = 0.0;
    m.law->forces(*m.slots[w].ref, k, e.law_forces[w]);
    double F[5];
    outputs(e.law_forces[w], F);
    WheelForces& f = used[w];
    f.P[0] = lam[kContactChannels * w];
    f.P[1] = lam[kContactChannels * w + 1];
    f.Fy[0] = 0.5 * (lam[kContactChannels * w + 2] + F[3]);
    f.Fy[1] = 0.5 * (lam[kContactChannels * w + 2] - F[3]);
    f.Mz = F[4];
    for (int c = 0; c < kContactChannels; ++c) {
      const double r = F[c] - lam[kContactChannels * w + c];
      e.R[ntb + nv + kContactChannels * w + c] = r;
      if (std::fabs(r) > e.channel) {
        e.channel = std::fabs(r);
        e.worst = kContactChannels * w + c;
      }
    }
  }
  Vec r_tb = m.gravity_tb - m.K_tb * u_tb;
  m.add_track_load(p, used, r_tb);
  Vec r_v = m.gravity_v;
  m.add_vehicle_load(used, r_v, 0);
  for (int i = 0; i < m.nveh; ++i) {
    const int o = m.vbase[i], nd = m.vbase[i + 1] - o;
    r_v.segment(o, nd) -= m.train.vehicles[i].K * u_v.segment(o, nd);
  }
  e.R.head(ntb) = r_tb;
  e.R.segment(ntb, nv) = r_v;
  e.equations = std::max(ntb ? r_tb.cwiseAbs().maxCoeff() : 0.0, nv ? r_v.cwiseAbs().maxCoeff() : 0.0);
  e.residual = std::max(e.channel, e.equations);
}

// J = ∂R/∂x (see above), assembled as triplets.
SparseMatrix jacobian(const CoupledModel& m, const Placement& p, const Evaluation& e) {
  const int ntb = m.ntb, nv = m.nv, nch = m.nch, n = ntb + nv + nch;
  TripletList t;
  for (int k = 0; k < m.K_tb.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(m.K_tb, k); it; ++it) t.add(it.row(), it.col(), -it.value());
  for (int i = 0; i < m.nveh; ++i) {
    const auto& K = m.train.vehicles[i].K;
    for (int r = 0; r < K.rows(); ++r)
      for (int c = 0; c < K.cols(); ++c) t.add(ntb + m.vbase[i] + r, ntb + m.vbase[i] + c, -K(r, c));
  }
  // a sparse row over x: (index, weight)
  using Row = std::vector<std::pair<int, double>>;
  auto add_outer = [&](const Row& a, const Row& b, double c) {
    if (c == 0.0) return;
    for (const auto& i : a)
      for (const auto& j : b) t.add(i.first, j.first, c * i.second * j.second);
  };
  for (int w = 0; w < m.nws; ++w) {
    const WheelsetRef& ws = *m.slots[w].ref;
    const int o = ntb + m.slots[w].base, l = ntb + nv + kContactChannels * w;
    const bool has_yaw = ws.dof_yaw >= 0;
    // ∂d_c/∂x: the wheel's channel value, minus the rail functional, plus Hvirt·λ
    Row dd[3], yaw;
    dd[0] = {{o + ws.dof_z, 1.0}, {o + ws.dof_roll, ws.b0}};
    dd[1] = {{o + ws.dof_z, 1.0}, {o + ws.dof_roll, -ws.b0}};
    dd[2] = {{o + ws.dof_y, 1.0}};
    for (int c = 0; c < kContactChannels; ++c) {
      const Functional& g = p.G[kContactChannels * w + c];
      for (int a = 0; a < g.n; ++a) dd[c].push_back({g.dofs[a], -g.w[a]});
      for (int q = 0; q < nch; ++q) {
        const double hv = p.Hvirt(kContactChannels * w + c, q);
        if (hv != 0.0) dd[c].push_back({ntb + nv + q, hv});
      }
    }
    if (has_yaw) yaw = {{o + ws.dof_yaw, 1.0}};
    double L[5][4];
    sensitivities(*m.law, ws, e.kin[w], has_yaw, L);
    // the rows the law's outputs load: R_λ (F_c − λ_c), the track (ΔFy along the rails' lateral
    // difference), the yaw DOF (Mz)
    Row out[5];
    for (int c = 0; c < kContactChannels; ++c) out[c] = {{l + c, 1.0}};
    for (int r = 0; r < 2; ++r) {
      const Functional& g = p.rail_lateral[r][w];
      for (int a = 0; a < g.n; ++a) out[3].push_back({g.dofs[a], r == 0 ? -0.5 * g.w[a] : 0.5 * g.w[a]});
    }
    if (has_yaw) out[4] = yaw;
    for (int r = 0; r < 5; ++r) {
      for (int c = 0; c < kContactChannels; ++c) add_outer(out[r], dd[c], L[r][c]);
      if (has_yaw) add_outer(out[r], yaw, L[r][3]);
    }
    // the loads of λ: −λ_c on the channel row, −P·G_c and −½λ_2 per rail on the track, the wheels'
    // generalised directions on the wheelset
    for (int c = 0; c < kContactChannels; ++c) t.add(l + c, l + c, -1.0);
    for (int c = 0; c < 2; ++c) {
      const Functional& g = p.G[kContactChannels * w + c];
      for (int a = 0; a < g.n; ++a) t.add(g.dofs[a], l + c, -g.w[a]);
      t.add(o + ws.dof_z, l + c, 1.0);
      t.add(o + ws.dof_roll, l + c, c == 0 ? ws.b0 : -ws.b0);
    }
    for (int r = 0; r < 2; ++r) {
      const Functional& g = p.rail_lateral[r][w];
      for (int a = 0; a < g.n; ++a) t.add(g.dofs[a], l + 2, -0.5 * g.w[a]);
    }
    t.add(o + ws.dof_y, l + 2, 1.0);
  }
  return t.build(n);
}

}  // namespace static_law

// Newton on the static equations under the force law (static_law above), from the constrained
// state s (u_tb, u_v sunk by the law's compression, the constraint's forces); on return s holds the
// equilibrium, its forces (the law's), and h = Hvirt·λ. Converged when the law's forces and λ agree
// and the static equations hold within options.force_tolerance (N, N·m; the step's tolerance); then
// polished while Newton still gains, so that the start's accelerations are round-off. Throws SimulationError as the step does
// (time, wheel, place, residual) when it does not converge in max(50, options.max_iterations).
void solve_static_force_law(const CoupledModel& m, CoupledState& s) {
  const int ntb = m.ntb, nv = m.nv, nch = m.nch, n = ntb + nv + nch;
  const Placement& p = s.place;
  Vec x(n);
  x.head(ntb) = s.u_tb;
  x.segment(ntb, nv) = s.u_v;
  for (int w = 0; w < m.nws; ++w) {
    x[ntb + nv + kContactChannels * w] = s.forces[w].P[0];
    x[ntb + nv + kContactChannels * w + 1] = s.forces[w].P[1];
    x[ntb + nv + kContactChannels * w + 2] = s.forces[w].Fy[0] + s.forces[w].Fy[1];
  }
  const double tol = m.options.force_tolerance;
  static_law::Evaluation e;
  static_law::evaluate(m, p, x, e);
  auto lu = make_solver(SolverKind::Umfpack);
  double previous = std::numeric_limits<double>::infinity();
  bool converged = false;
  int it = 0;
  const int max_iterations = std::max(50, m.options.max_iterations);  // a step may be allowed fewer
  for (; it < max_iterations; ++it) {
    if (e.residual <= tol && (e.residual == 0.0 || e.residual > 0.25 * previous)) {
      converged = true;  // within the tolerance and Newton no longer gains: round-off
      break;
    }
    const SparseMatrix J = static_law::jacobian(m, p, e);  // UMFPACK's solve reads it again
    try {
      lu->compute(J);
    } catch (const SimulationError&) {
      throw SimulationError("static start under the " + m.law->name() +
                            " law: the static equations' Jacobian is singular (a vehicle DOF held by "
                            "no stiffness but the contact's?)");
    }
    Vec dx;
    lu->solve(-e.R, dx);
    // a step that makes the residual grow is halved (up to 1/1024): the Hertz springs and
    // the flange are stiff where a wheel is nearly unloaded
    double a = 1.0;
    static_law::Evaluation trial;
    for (int half = 0; half <= 10; ++half, a *= 0.5) {
      static_law::evaluate(m, p, x + a * dx, trial);
      if (trial.residual < e.residual || half == 10) break;
    }
    previous = e.residual;
    x += a * dx;
    e = std::move(trial);
  }
  if (!converged && e.residual <= tol) converged = true;
  if (!converged) {
    std::ostringstream msg;
    msg << "static start did not converge at t = 0 s: the " << m.law->name() << " residual of the "
        << (e.worst >= 0 ? m.describe_channel(p, e.worst) : std::string("contact")) << " is " << e.channel
        << " N, of the static equations " << e.equations
        << " N after " << max_iterations << " Newton iterations (tolerance " << tol << ")";
    throw SimulationError(msg.str());
  }
  s.u_tb = x.head(ntb);
  s.u_v = x.segment(ntb, nv);
  m.hvirt_apply(p, x.tail(nch), s.h);
  s.forces = e.law_forces;
}

// A force law's wheelsets ride on their contact springs as free bodies: the trapezoidal rule is
// second order only from the accelerations the equations give at t = 0,
//   M·a0 = f(0, u0, v0) − C·v0 − K·u0,
// as NewmarkIntegrator::initialize and IDA start. The profile's accelerations that the moving start
// gives the wheelsets are the constraint's (a wheel glued to the rail), not the springs': started
// with them, the run's error is first order in dt (tests/cpp/test_integrators.cpp measures it). The
// track–bridge and the vehicles are coupled only through f, so each block is solved alone: the
// track–bridge's sparse M once, each vehicle's dense M. The state's wheel forces become the law's
// at the start's kinematics.
void consistent_accelerations(const CoupledModel& m, const std::vector<ChannelKinematics>& kin, CoupledState& s) {
  // With backward-difference contact rates (the step's default) a channel's rate is (d − d_prev)/dt:
  // at the start, where the train has rested in its static state, it is 0, not the kinematic rate
  // of the moving start (whose creep forces the step would never produce: a spike at t = 0).
  std::vector<ChannelKinematics> k0 = kin;
  if (m.options.contact_rate_backward)
    for (auto& k : k0)
      for (int c = 0; c < kContactChannels; ++c) k.rate[c] = 0.0;
  std::vector<WheelForces> f(m.nws);
  for (int w = 0; w < m.nws; ++w) m.law->forces(*m.slots[w].ref, k0[w], f[w]);
  Vec r_tb = m.gravity_tb - m.track.C * s.v_tb - m.K_tb * s.u_tb;
  m.add_track_load(s.place, f, r_tb);
  auto solver = make_solver(SolverKind::Cholmod);
  try {
    solver->compute(m.track.M);
  } catch (const SimulationError&) {
    throw SimulationError("start: the track–bridge mass matrix is not positive definite (a DOF without mass)");
  }
  solver->solve(r_tb, s.a_tb);
  Vec r_v = m.gravity_v;
  m.add_vehicle_load(f, r_v, 0);
  for (int i = 0; i < m.nveh; ++i) {
    const VehicleModel& vm = m.train.vehicles[i];
    const int o = m.vbase[i], n = m.vbase[i + 1] - o;
    const Vec rhs = r_v.segment(o, n) - vm.C * s.v_v.segment(o, n) - vm.K * s.u_v.segment(o, n);
    const Eigen::LDLT<Mat> ldlt(vm.M);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all())
      throw SimulationError("start: the mass matrix of vehicle " + std::to_string(i) + " ('" + vm.name +
                            "') is not positive definite (a DOF without mass)");
    s.a_v.segment(o, n) = ldlt.solve(rhs);
  }
  s.forces = f;
}

}  // namespace

CoupledState static_start(const CoupledModel& m, CoupledResult* report) {
  CoupledState s;
  s.n = 0;
  s.t = 0.0;
  s.u_tb = Vec::Zero(m.ntb);
  s.v_tb = Vec::Zero(m.ntb);
  s.a_tb = Vec::Zero(m.ntb);
  s.u_v = Vec::Zero(m.nv);
  s.v_v = Vec::Zero(m.nv);
  s.a_v = Vec::Zero(m.nv);
  s.forces.assign(m.nws, WheelForces());
  s.h = Vec::Zero(m.nch);
  s.h_rate = Vec::Zero(m.nch);
  s.h_acc = Vec::Zero(m.nch);
  m.place(m.ref0, s.place);
  if (m.options.static_start) {
    solve_static(m, s);
    if (report) {
      report->static_P = Vec::Zero(2 * m.nws);
      for (int w = 0; w < m.nws; ++w)
        for (int k = 0; k < 2; ++k) {
          report->static_P[2 * w + k] = s.forces[w].P[k];
          report->static_contact_force += s.forces[w].P[k];
        }
    }
    // A law that needs a compression to carry the static loads (Hertz: δ0 = G·P^{2/3}) has every
    // vehicle sink rigidly by its wheels' mean, so no suspension force changes.
    for (int i = 0; i < m.nveh; ++i) {
      double sum = 0;
      int cnt = 0;
      for (int w = 0; w < m.nws; ++w)
        if (m.slots[w].vehicle == i)
          for (int k = 0; k < 2; ++k) {
            sum += m.law->static_compression(*m.slots[w].ref, s.forces[w].P[k]);
            ++cnt;
          }
      const double d0 = cnt ? sum / cnt : 0.0;
      if (d0 == 0.0) continue;
      const auto& names = m.train.vehicles[i].dof_names;
      for (size_t k = 0; k < names.size(); ++k)
        if (names[k].size() > 2 && names[k].compare(names[k].size() - 2, 2, ".z") == 0)
          s.u_v[m.vbase[i] + static_cast<int>(k)] -= d0;
    }
    // A force law: the equilibrium under its own forces, from the constrained one.
    if (!m.law->is_constraint()) {
      solve_static_force_law(m, s);
      if (report) {
        report->static_contact_force = 0.0;
        for (int w = 0; w < m.nws; ++w)
          for (int k = 0; k < 2; ++k) {
            report->static_P[2 * w + k] = s.forces[w].P[k];
            report->static_contact_force += s.forces[w].P[k];
          }
      }
    }
  } else if (report) {
    report->static_P = Vec::Zero(2 * m.nws);
  }
  if (report) {
    report->static_track_state = s.u_tb;
    double reaction = 0.0;
    for (const auto& e : m.end_springs)  // force on the rail −K_end·[w, θ]: the continuation carries +
      reaction += e.second(0) * s.u_tb[e.first] + e.second(1) * s.u_tb[e.first + 1];
    report->static_rail_end_reaction = -reaction;
  }
  // At t = 0 the train moves at V over the irregularity in contact with the rails: every wheelset
  // starts with the rate and acceleration of the profile under it, so the first step has no
  // velocity jump (for a force law, an impact on its contact springs).
  m.project_wheelset_rates(s, true);
  std::vector<ChannelKinematics> kin;
  m.kinematics(s.place, s.u_tb, s.v_tb, s.u_v, s.v_v, s.h, s.h_rate, kin);
  s.d.resize(m.nch);
  for (int w = 0; w < m.nws; ++w)
    for (int c = 0; c < kContactChannels; ++c) s.d[kContactChannels * w + c] = kin[w].d[c];
  if (!m.law->is_constraint()) consistent_accelerations(m, kin, s);
  return s;
}

}  // namespace tblad
