/// \file coupled_step.cpp
/// One step of the coupled Newmark integration (paper Eq. 19) with the wheel–rail contact solve.
///
/// Both subsystems are linear in the wheel forces within a step: with λ the channel forces,
///   d(λ) = d_free + A·λ,  ḋ(λ) = ḋ_free + a1·A·λ,  A = W·K̂v⁻¹·Wᵀ + G·K̂tb⁻¹·Gᵀ + Hvirt,
/// where the vehicles' part is exact and the track's uses K̂tb⁻¹ between rail DOFs within a window
/// (RailFlexibility). The law's residual R(λ, d(λ), ḋ(λ)) = 0 is solved on this channel model by a
/// Newton iteration globalised by a backtracking (Armijo) line search on ½‖R‖²; the true track and
/// vehicle responses to the forces found are then solved, the true kinematics evaluated, and the
/// channel problem solved again about them until the true residual is below the tolerance.
/// The channel matrices are banded (the wheels in train order interact only with their neighbours,
/// CoupledModel::channel_band): their assembly and LU cost is linear in the number of cars.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "tblad/coupled_model.hpp"
#include "tblad/errors.hpp"

namespace tblad {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point& t0) {  // seconds since t0, and t0 moved to now
  const Clock::time_point t1 = Clock::now();
  const double s = std::chrono::duration<double>(t1 - t0).count();
  t0 = t1;
  return s;
}

constexpr int kNewtonMax = 60;       // Newton iterations of one channel problem
constexpr int kLineSearchMax = 30;   // halvings of the step
constexpr double kArmijo = 1e-4;

// Residuals of all wheelsets at channel forces lam and kinematics kin; returns max |R|.
double evaluate_all(const CoupledModel& m, const Vec& lam, const std::vector<ChannelKinematics>& kin,
                    std::vector<ChannelResidual>& res, int* worst = nullptr) {
  res.resize(m.nws);
  double norm = 0.0;
  for (int s = 0; s < m.nws; ++s) {
    const double l[3] = {lam[3 * s], lam[3 * s + 1], lam[3 * s + 2]};
    m.law->evaluate(*m.slots[s].ref, l, kin[s], res[s]);
    for (int c = 0; c < kContactChannels; ++c) {
      const double r = std::fabs(res[s].r[c]);
      if (!(r <= norm)) {  // NaN propagates as the worst
        norm = r;
        if (worst) *worst = 3 * s + c;
      }
    }
  }
  return norm;
}

double merit(const std::vector<ChannelResidual>& res) {
  double f = 0.0;
  for (const auto& r : res)
    for (int c = 0; c < kContactChannels; ++c) f += r.r[c] * r.r[c];
  return 0.5 * f;
}

// Kinematics of the channel model at Δλ: d + A·Δ, ḋ + a1·A·Δ.
void shift(const std::vector<ChannelKinematics>& base, const Vec& Adl, double a1,
           std::vector<ChannelKinematics>& out) {
  out = base;
  for (size_t s = 0; s < base.size(); ++s)
    for (int c = 0; c < kContactChannels; ++c) {
      out[s].d[c] += Adl[3 * s + c];
      out[s].rate[c] += a1 * Adl[3 * s + c];
    }
}

// Solves the channel problem R(λ0 + Δ, kin + A·Δ) = 0 for Δ (Newton with line search).
// Returns the Newton iterations used; `dl` receives Δ, `res` the residuals at it.
int solve_channels(const CoupledModel& m, StepWorkspace& w, const std::vector<ChannelKinematics>& kin0,
                   const Vec& lam0, double tol, Vec& dl, std::vector<ChannelResidual>& res) {
  const int nch = m.nch;
  // ∂ḋ/∂d of the rate scheme: backward difference 1/dt, Newmark a1 = γ/(β·dt)
  const double a1 = m.options.contact_rate_backward ? 1.0 / m.newmark.dt : m.newmark.a1;
  dl.setZero(nch);
  // the iteration's vectors live in the workspace (no allocation once their sizes are reached)
  Vec &Adl = w.nt_adl, &step = w.nt_step, &lam_t = w.nt_lam, &Adl_t = w.nt_adl_t, &Astep = w.nt_astep;
  Vec& R = w.nt_r;
  Adl.setZero(nch);
  step.resize(nch);
  Adl_t.resize(nch);
  Astep.resize(nch);
  R.resize(nch);
  std::vector<ChannelKinematics>& kin_t = w.kin_trial;
  std::vector<ChannelResidual>& res_t = w.res_line;
  lam_t = lam0;
  double norm = evaluate_all(m, lam_t, kin0, res);
  double f = merit(res);
  int k = 0;
  // Newton with the Jacobian refreshed only when the last step reduced |R| by less than a factor
  // 4 (a chord step costs a back-substitution, a fresh one a banded LU)
  const int wb = m.wheelset_band;
  bool fresh = false;
  double last_norm = norm;
  for (; k < kNewtonMax && norm > tol; ++k) {
    for (int s = 0; s < m.nws; ++s)
      for (int c = 0; c < kContactChannels; ++c) R[3 * s + c] = res[s].r[c];
    const bool refresh = k == 0 || norm > 0.25 * last_norm;
    last_norm = norm;
    if (refresh) {
      // J = ∂R/∂λ + (∂R/∂d + a1·∂R/∂ḋ)·A, row blocks per wheelset; A's row of a channel of
      // wheelset s is nonzero only over the wheelsets s − wb .. s + wb
      if (w.J.size() != nch || w.J.lower() != w.A.lower())
        w.J.resize(nch, w.A.lower(), w.A.upper());
      else
        w.J.set_zero();
      for (int s = 0; s < m.nws; ++s) {
        const ChannelResidual& r = res[s];
        const int j0 = kContactChannels * std::max(0, s - wb);
        const int j1 = kContactChannels * std::min(m.nws - 1, s + wb) + kContactChannels - 1;
        for (int p = 0; p < kContactChannels; ++p) {
          const int row = 3 * s + p;
          for (int c = 0; c < kContactChannels; ++c) {
            w.J.at(row, 3 * s + c) += r.dr_dlam[p][c];
            const double g = r.dr_dd[p][c] + a1 * r.dr_drate[p][c];
            if (g == 0.0) continue;
            for (int j = j0; j <= j1; ++j) w.J.at(row, j) += g * w.A.at(3 * s + c, j);
          }
        }
      }
      if (!w.J.factor()) break;  // singular: the outer iteration reports the residual
    }
    fresh = refresh;
    step.noalias() = -R;
    w.J.solve(step);
    if (!step.allFinite()) break;
    w.A.multiply(step, Astep);
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < kLineSearchMax; ++ls) {
      Adl_t.noalias() = Adl + alpha * Astep;
      lam_t.noalias() = lam0 + dl + alpha * step;
      shift(kin0, Adl_t, a1, kin_t);
      const double n_t = evaluate_all(m, lam_t, kin_t, res_t);
      const double f_t = merit(res_t);
      if (std::isfinite(f_t) && (f_t <= (1.0 - 2.0 * kArmijo * alpha) * f || n_t <= tol)) {
        dl += alpha * step;
        Adl = Adl_t;
        res.swap(res_t);
        norm = n_t;
        f = f_t;
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) {
      if (!fresh) {
        last_norm = 0.0;  // retry with a fresh Jacobian
        continue;
      }
      ++k;
      break;  // no descent: the outer iteration reports the residual
    }
  }
  return k;
}

// Solves one step from s into the workspace (w.place, w.u_cur, w.uv_cur, w.lam, w.forces, w.kin)
// without changing s.
StepReport attempt(const CoupledModel& m, const CoupledState& s, StepWorkspace& w) {
  const NewmarkCoefficients& nk = m.newmark;
  const double a0 = nk.a0, a1 = nk.a1, a2 = nk.a2, a3 = nk.a3, a4 = nk.a4, a5 = nk.a5;
  const int nch = m.nch, nws = m.nws;
  const double t1 = nk.dt * static_cast<double>(s.n + 1);
  StepTimes& tt = w.times;
  Clock::time_point tc = Clock::now();
  m.place(m.ref0 + m.options.speed * t1, w.place);
  const Placement& p = w.place;
  tt.placement += since(tc);

  // predictors (no contact forces)
  if (w.rhs_v.size() < m.nv) w.rhs_v.resize(m.nv);  // scratch: one vehicle's right-hand side
  if (w.comb_v.size() < m.nv) w.comb_v.resize(m.nv);  // scratch: one vehicle's Newmark combination
  // (each into the workspace: no temporaries)
  w.pred_m.resize(m.ntb);
  w.pred_c.resize(m.ntb);
  {  // both combinations in one pass over u, v, a (each element as Eigen's expressions evaluate it)
    const double *u = s.u_tb.data(), *v = s.v_tb.data(), *acc = s.a_tb.data();
    double *pm = w.pred_m.data(), *pc = w.pred_c.data();
    for (int i = 0; i < m.ntb; ++i) {
      pm[i] = a0 * u[i] + a2 * v[i] + a3 * acc[i];
      pc[i] = a1 * u[i] + a4 * v[i] + a5 * acc[i];
    }
  }
  // r = gravity + M·pred_m + C·pred_c, row by row: each row's terms added in the order the
  // column-major products r += M·pred_m; r += C·pred_c add them (the same sums to the bit)
  w.r_tb.resize(m.ntb);
  {
    const int *mo = m.M_rows.outerIndexPtr(), *mi = m.M_rows.innerIndexPtr();
    const int *co = m.C_rows.outerIndexPtr(), *ci = m.C_rows.innerIndexPtr();
    const double *mv = m.M_rows.valuePtr(), *cv = m.C_rows.valuePtr();
    const double *pm = w.pred_m.data(), *pc = w.pred_c.data(), *g = m.gravity_tb.data();
    double* r = w.r_tb.data();
    for (int i = 0; i < m.ntb; ++i) {
      double acc = g[i];
      for (int k = mo[i]; k < mo[i + 1]; ++k) acc += mv[k] * pm[mi[k]];
      for (int k = co[i]; k < co[i + 1]; ++k) acc += cv[k] * pc[ci[k]];
      r[i] = acc;
    }
  }
  // The iteration starts from the previous step's forces (they change little in a step, so the
  // channel model's error, proportional to the change, is small), a force law's and a
  // constraint's alike: the first true solve is the response to them, and one correction usually
  // meets the tolerance (2 true solves per step; from zero forces and the free response, the
  // first correction carries the whole wheel load and a second one is usually needed).
  const bool warm = m.options.warm_start;
  tt.predictor += since(tc);
  if (!warm) {
    m.solver->solve(w.r_tb, w.u_free);
    tt.response_solves += since(tc);
  }
  w.u_vfree.resize(m.nv);
  for (int i = 0; i < m.nveh; ++i) {
    const auto& vm = m.train.vehicles[i];
    const int o = m.vbase[i], nd = vm.size();
    auto ri = w.rhs_v.head(nd);
    ri = m.gravity_v.segment(o, nd);
    // (each combination evaluated into scratch first, as the product would into a temporary)
    auto ci = w.comb_v.head(nd);
    ci = a0 * s.u_v.segment(o, nd) + a2 * s.v_v.segment(o, nd) + a3 * s.a_v.segment(o, nd);
    ri.noalias() += vm.M * ci;
    ci = a1 * s.u_v.segment(o, nd) + a4 * s.v_v.segment(o, nd) + a5 * s.a_v.segment(o, nd);
    ri.noalias() += vm.C * ci;
    w.u_vfree.segment(o, nd).noalias() = m.vehicle_flexibility[i] * ri;
  }
  tt.vehicles += since(tc);
  // the channel flexibility at the current positions (banded: the vehicles' within a car, the
  // track's within the window, the continued rail's within its reach)
  const int kd = m.channel_band;
  w.A = m.Av_band;  // the vehicles' part, fixed (a copy into the same storage: no allocation)
  w.located_at.resize(nch + 1);
  w.located_at[0] = 0;
  for (int a = 0; a < nch; ++a) w.located_at[a + 1] = w.located_at[a] + p.G[a].n;
  if (w.located.size() < static_cast<size_t>(w.located_at[nch])) w.located.resize(w.located_at[nch]);
  for (int a = 0; a < nch; ++a) m.flexibility->locate(p.G[a], w.located.data() + w.located_at[a]);
  for (int a = 0; a < nch; ++a) {
    const int b1 = std::min(nch - 1, a + kd);
    const RailFlexibility::Located* la = w.located.data() + w.located_at[a];
    for (int b = a; b <= b1; ++b) {
      if (std::fabs(p.x[a / 3] - p.x[b / 3]) > m.options.flexibility_window) continue;
      const double v = m.flexibility->between(p.G[a], la, p.G[b], w.located.data() + w.located_at[b]);
      w.A.at(a, b) += v;
      if (b != a) w.A.at(b, a) += v;
    }
  }
  for (const auto& e : p.hvirt_nz) {
    if (!w.A.in_band(e.first, e.second))
      throw std::logic_error("coupled step: the continued rail couples channels beyond the channel band");
    w.A.at(e.first, e.second) += p.Hvirt(e.first, e.second);
  }
  tt.channel_matrix += since(tc);

  const bool constraint = m.law->is_constraint();
  const double tol = constraint ? m.options.gap_tolerance : m.options.force_tolerance;
  StepReport rep;
  int worst = -1;
  // the true track and vehicle responses to w.forces
  auto respond = [&]() {
    tt.contact_newton += since(tc);
    // r + the wheels' load, in place (written only under the wheels) and undone after the solve
    m.load_track_rhs(p, w.forces, w.r_tb, w.load, w.rhs_saved);
    m.solver->solve(w.r_tb, w.u_cur);
    m.restore_track_rhs(p, w.forces, w.r_tb, w.rhs_saved);
    w.r_v.setZero(m.nv);
    m.add_vehicle_load(w.forces, w.r_v, 0);
    w.uv_cur = w.u_vfree;
    for (int i = 0; i < m.nveh; ++i) {
      const int o = m.vbase[i], nd = m.train.vehicles[i].size();
      // (the product into scratch, then added: the sums of the aliasing-safe += of a product)
      auto ci = w.comb_v.head(nd);
      ci.noalias() = m.vehicle_flexibility[i] * w.r_v.segment(o, nd);
      w.uv_cur.segment(o, nd) += ci;
    }
    tt.response_solves += since(tc);
    if (!w.u_cur.allFinite() || !w.uv_cur.allFinite()) {
      std::ostringstream e;
      e << "coupled step: the state became NaN at t = " << t1 << " s (front wheelset at x = "
        << p.ref + m.front_rel << " m)";
      throw SimulationError(e.str());
    }
  };
  if (warm) {
    w.forces = s.forces;
    w.lam.resize(nch);
    for (int k = 0; k < nws; ++k) {
      w.lam[3 * k] = s.forces[k].P[0];
      w.lam[3 * k + 1] = s.forces[k].P[1];
      w.lam[3 * k + 2] = s.forces[k].Fy[0] + s.forces[k].Fy[1];
    }
    respond();
  } else {
    w.u_cur = w.u_free;
    w.uv_cur = w.u_vfree;
    w.lam.setZero(nch);
    w.forces.assign(nws, WheelForces());
  }
  for (int it = 1; it <= m.options.max_iterations; ++it) {
    rep.iterations = it;
    // the true kinematics of the current iterate (velocities by Newmark from the displacements)
    // (the track's velocity only at the DOFs the channels' rail functionals read: each entry as
    // the whole vector's expression a1·(u − u_n) − a4·v_n − a5·a_n gives it)
    if (w.w_tb.size() != m.ntb) w.w_tb.setZero(m.ntb);
    for (int ch = 0; ch < nch; ++ch) {
      const Functional& g = p.G[ch];
      for (int q = 0; q < g.n; ++q) {
        const int i = g.dofs[q];
        w.w_tb[i] = a1 * (w.u_cur[i] - s.u_tb[i]) - a4 * s.v_tb[i] - a5 * s.a_tb[i];
      }
    }
    w.v_wheel = a1 * (w.uv_cur - s.u_v) - a4 * s.v_v - a5 * s.a_v;
    m.hvirt_apply(p, w.lam, w.h);
    w.h_rate = a1 * (w.h - s.h) - a4 * s.h_rate - a5 * s.h_acc;
    m.kinematics(p, w.u_cur, w.w_tb, w.uv_cur, w.v_wheel, w.h, w.h_rate, w.kin);
    if (m.options.contact_rate_backward)
      for (int k = 0; k < nws; ++k)
        for (int c = 0; c < kContactChannels; ++c)
          w.kin[k].rate[c] = (w.kin[k].d[c] - s.d[kContactChannels * k + c]) / nk.dt;
    rep.residual = evaluate_all(m, w.lam, w.kin, w.res, &worst);
    rep.worst_channel = worst;
    tt.kinematics += since(tc);
    // the state is the response to λ; a constraint's first iterate is not taken even when its gap
    // is within the tolerance (the previous step's forces, or none): one correction on the channel
    // model is made first, so that the gaps end at the channel model's accuracy, not anywhere
    // within the tolerance (a gap error of 1e-11 m is a0·1e-11 in the accelerations: 0.06 m/s² at
    // dt = 25 µs). A force law's tolerance is on its forces: its first iterate may be taken.
    if ((it > 1 || (warm && !constraint)) && rep.residual <= tol) {
      rep.converged = true;
      break;
    }
    if (it == m.options.max_iterations) break;
    rep.newton_iterations += solve_channels(m, w, w.kin, w.lam, 0.01 * tol, w.dlam, w.res_trial);
    w.lam += w.dlam;
    for (int k = 0; k < nws; ++k) w.forces[k] = w.res_trial[k].forces;
    respond();
  }
  tt.contact_newton += since(tc);
  return rep;
}

// Takes the step solved by attempt(): the Newmark update of both subsystems, s advanced to t1.
void commit(const CoupledModel& m, CoupledState& s, StepWorkspace& w, double t1) {
  const NewmarkCoefficients& nk = m.newmark;
  const int nws = m.nws;
  Clock::time_point tc = Clock::now();
  std::swap(s.place, w.place);
  const Placement& p = s.place;
  // (the new displacements swapped in, not copied: the next attempt writes w.u_cur, w.uv_cur and
  // w.h before it reads them)
  nk.update(w.u_cur, s.u_tb, s.v_tb, s.a_tb);
  s.u_tb.swap(w.u_cur);
  nk.update(w.uv_cur, s.u_v, s.v_v, s.a_v);
  s.u_v.swap(w.uv_cur);
  m.hvirt_apply(p, w.lam, w.h);
  nk.update(w.h, s.h, s.h_rate, s.h_acc);
  s.h.swap(w.h);
  s.forces = w.forces;
  for (int k = 0; k < nws; ++k)
    for (int c = 0; c < kContactChannels; ++c) s.d[kContactChannels * k + c] = w.kin[k].d[c];
  s.n += 1;
  s.t = t1;
  if (m.law->project_rates_after_step()) m.project_wheelset_rates(s, false);
  w.times.update += since(tc);
}

// One step of m from s. Not converged at dt, it is retried as two steps of the finer model
// (dt/2, itself retrying likewise); taken only when converged, unless `take_unconverged` (the
// coarsest level: then it stops the run or is taken with its last iterate, as the options say).
StepReport advance(const CoupledModel& m, CoupledState& s, StepWorkspace& w, bool take_unconverged) {
  const double t1 = m.newmark.dt * static_cast<double>(s.n + 1);
  StepReport rep = attempt(m, s, w);
  if (rep.converged) {
    commit(m, s, w, t1);
    return rep;
  }
  if (const CoupledModel* f = m.finer()) {
    if (!w.finer) w.finer = std::make_unique<StepWorkspace>();
    CoupledState sf = s;
    sf.n = 2 * s.n;  // the finer model's step count: t = (dt/2)·n
    StepReport r1 = advance(*f, sf, *w.finer, false);
    StepReport r2 = r1.converged ? advance(*f, sf, *w.finer, false) : r1;
    w.times += w.finer->times;  // the sub-steps' time is this step's
    w.finer->times = StepTimes();
    rep.iterations += r1.iterations + (r1.converged ? r2.iterations : 0);
    rep.newton_iterations += r1.newton_iterations + (r1.converged ? r2.newton_iterations : 0);
    if (r1.converged && r2.converged) {
      sf.n = s.n + 1;
      sf.t = t1;
      s = std::move(sf);
      rep.converged = true;
      rep.residual = std::max(r1.residual, r2.residual);
      rep.substep_depth = 1 + std::max(r1.substep_depth, r2.substep_depth);
      return rep;
    }
  }
  if (!take_unconverged) return rep;
  if (m.options.stop_on_nonconvergence) {
    const bool constraint = m.law->is_constraint();
    std::ostringstream e;
    e << "coupled step did not converge at t = " << t1 << " s: the " << m.law->name() << " residual of the "
      << (rep.worst_channel >= 0 ? m.describe_channel(w.place, rep.worst_channel) : std::string("contact"))
      << " is " << rep.residual << (constraint ? " m" : " N") << " after " << m.options.max_iterations
      << " iterations (tolerance " << (constraint ? m.options.gap_tolerance : m.options.force_tolerance) << ")";
    if (m.options.substep_levels > 0)
      e << ", and in sub-steps down to dt/" << (1 << m.options.substep_levels);
    throw SimulationError(e.str());
  }
  commit(m, s, w, t1);
  return rep;
}

}  // namespace

StepReport newmark_step(const CoupledModel& m, CoupledState& s, StepWorkspace& w) {
  return advance(m, s, w, true);
}

}  // namespace tblad
