/// \file coupled.cpp
/// The coupled run's drivers: the Newmark time loop and the IDA cross-check over one CoupledModel,
/// with the recorder that observes the steps.
#include "tblad/coupled.hpp"

#include <chrono>
#include <ctime>
#include <functional>

#include "tblad/coupled_model.hpp"
#include "tblad/coupled_system.hpp"
#include "tblad/errors.hpp"

namespace tblad {

namespace {

// Observes the run: the recorded channels every record_every steps, and every step the contact
// losses (a wheel whose normal force is ≤ 0: lift-off to landing, with times and places).
class Recorder {
 public:
  Recorder(const CoupledModel& m, CoupledResult& res, long nrec) : m_(m), res_(res) {
    const int np = static_cast<int>(m.track.probes.size());
    for (const auto& p : m.track.probes) res.probe_names.push_back(p.name);
    res.time = Vec::Zero(nrec);
    res.probe_disp = Mat::Zero(nrec, np);
    res.probe_acc = Mat::Zero(nrec, np);
    res.carbody_acc_z = Mat::Zero(nrec, m.nveh);
    res.carbody_acc_y = Mat::Zero(nrec, m.nveh);
    res.wheel_P = Mat::Zero(nrec, 2 * m.nws);
    res.wheel_Q = Mat::Zero(nrec, 2 * m.nws);
    res.wheel_x = Mat::Zero(nrec, m.nws);
    lost_since_.assign(2 * m.nws, -1);
    lost_t_.assign(2 * m.nws, 0.0);
    lost_x_.assign(2 * m.nws, 0.0);
  }
  void record(double t, const Vec& u_tb, const Vec& a_tb, const Vec& a_v, const Placement& p,
              const std::vector<WheelForces>& f) {
    if (rec_ >= res_.time.size()) return;
    res_.time[rec_] = t;
    const auto& probes = m_.track.probes;
    for (size_t k = 0; k < probes.size(); ++k) {
      res_.probe_disp(rec_, k) = probes[k].value(u_tb);
      res_.probe_acc(rec_, k) = probes[k].value(a_tb);
    }
    for (int i = 0; i < m_.nveh; ++i) {
      const auto& vm = m_.train.vehicles[i];
      if (vm.carbody_z >= 0) res_.carbody_acc_z(rec_, i) = a_v[m_.vbase[i] + vm.carbody_z];
      if (vm.carbody_y >= 0) res_.carbody_acc_y(rec_, i) = a_v[m_.vbase[i] + vm.carbody_y];
    }
    for (int s = 0; s < m_.nws; ++s) {
      res_.wheel_x(rec_, s) = p.x[s];
      for (int k = 0; k < 2; ++k) {
        res_.wheel_P(rec_, 2 * s + k) = f[s].P[k];
        res_.wheel_Q(rec_, 2 * s + k) = f[s].Fy[k];
      }
    }
    ++rec_;
  }
  void contact(long n, double t, const Placement& p, const std::vector<WheelForces>& f) {
    for (int s = 0; s < m_.nws; ++s)
      for (int k = 0; k < 2; ++k) {
        const int w = 2 * s + k;
        const bool lost = f[s].P[k] <= 0.0;
        if (lost && lost_since_[w] < 0) {
          lost_since_[w] = n;
          lost_t_[w] = t;
          lost_x_[w] = p.x[s];
        } else if (!lost && lost_since_[w] >= 0) {
          close(s, k, t, p.x[s]);
        }
      }
  }
  void finish(double t, const Placement& p) {
    for (int s = 0; s < m_.nws; ++s)
      for (int k = 0; k < 2; ++k)
        if (lost_since_[2 * s + k] >= 0) close(s, k, t, p.x[s]);
    res_.time.conservativeResize(rec_);
    res_.probe_disp.conservativeResize(rec_, Eigen::NoChange);
    res_.probe_acc.conservativeResize(rec_, Eigen::NoChange);
    res_.carbody_acc_z.conservativeResize(rec_, Eigen::NoChange);
    res_.carbody_acc_y.conservativeResize(rec_, Eigen::NoChange);
    res_.wheel_P.conservativeResize(rec_, Eigen::NoChange);
    res_.wheel_Q.conservativeResize(rec_, Eigen::NoChange);
    res_.wheel_x.conservativeResize(rec_, Eigen::NoChange);
  }

 private:
  void close(int s, int k, double t, double x) {
    const int w = 2 * s + k;
    ContactLoss e;
    e.t_start = lost_t_[w];
    e.t_end = t;
    e.x = lost_x_[w];
    e.x_end = x;
    e.vehicle = m_.slots[s].vehicle;
    e.wheelset = m_.slots[s].wheelset;
    e.side = k;
    res_.contact_losses.push_back(e);
    lost_since_[w] = -1;
  }
  const CoupledModel& m_;
  CoupledResult& res_;
  long rec_ = 0;
  std::vector<long> lost_since_;
  std::vector<double> lost_t_, lost_x_;
};

void run_ida(const CoupledModel& m, CoupledState& s, const IdaOptions& ida, Recorder& rec, CoupledResult& res) {
  if (m.law->is_constraint())
    throw InputError("contact", "the IDA cross-check needs a force law such as hertz-creep ('" + m.law->name() +
                                    "' is a kinematic constraint, an index-3 DAE)");
  CoupledSystem sys(m);
  std::vector<double> times;
  for (long n = m.options.record_every; n <= m.steps; n += m.options.record_every) times.push_back(m.options.dt * n);
  // the static start's state, with its moving start: the wheelsets move with the profile under them
  Vec u0, v0;
  sys.state_vectors(s, u0, v0);
  IdaOptions opt = ida;
  if (opt.max_order == 0) opt.max_order = 2;  // A-stable: the track's undamped high FE modes
  res.ida = integrate_ida(sys, opt, 0.0, u0, v0, times, [&](int, double t, const Vec& u, const Vec& v, const Vec& a) {
    sys.evaluate(t, u, v);
    rec.record(t, u.head(m.ntb), a.head(m.ntb), a.tail(m.nv), sys.placement(), sys.forces());
    s.place = sys.placement();
  });
  res.steps = m.steps;
}

}  // namespace

CoupledResult simulate_coupled(const TrackBridgeModel& tb, const Train& train, const RailIrregularity& irr,
                               const CoupledOptions& opt, const IdaOptions* ida) {
  const auto setup_start = std::chrono::steady_clock::now();
  if (ida && !opt.law && opt.contact != ContactModel::HertzCreep)
    throw InputError("contact", "the IDA cross-check needs the hertz-creep contact (corresponding is a "
                                "kinematic constraint, an index-3 DAE)");
  if (ida) validate(*ida);  // before the setup and the static start
  const CoupledModel m(tb, train, irr, opt);
  CoupledResult res;
  res.dofs_track_bridge = m.ntb;
  res.dofs_vehicles = m.nv;
  res.contact_law = m.law->name();
  for (const auto& vm : train.vehicles) res.train_weight += vm.total_mass * opt.gravity;
  res.setup_times = m.setup_times;
  res.setup_cpu_times = m.setup_cpu_times;
  if (m.flexibility) {
    res.flexibility_method = m.flexibility->method();
    res.flexibility_band = m.flexibility->band();
    res.flexibility_global_dofs = m.flexibility->global_dofs();
  }
  const auto static_begin = std::chrono::steady_clock::now();
  const std::clock_t static_cpu = std::clock();
  CoupledState s = static_start(m, &res);
  res.setup_times.static_start = std::chrono::duration<double>(std::chrono::steady_clock::now() - static_begin).count();
  res.setup_cpu_times.static_start = static_cast<double>(std::clock() - static_cpu) / CLOCKS_PER_SEC;
  Recorder rec(m, res, m.steps / opt.record_every + 1);
  rec.record(0.0, s.u_tb, s.a_tb, s.a_v, s.place, s.forces);
  const auto loop_start = std::chrono::steady_clock::now();
  res.setup_seconds = std::chrono::duration<double>(loop_start - setup_start).count();
  if (ida) {
    run_ida(m, s, *ida, rec, res);
    rec.finish(opt.dt * m.steps, s.place);
    res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
    return res;
  }
  StepWorkspace ws;
  long iter_total = 0, newton_total = 0;
  long done = m.steps;
  res.steps_planned = m.steps;
  for (long n = 1; n <= m.steps; ++n) {
    const StepReport r = newmark_step(m, s, ws);
    iter_total += r.iterations;
    newton_total += r.newton_iterations;
    res.iterations_max = std::max(res.iterations_max, r.iterations);
    if (r.substep_depth > 0) {
      ++res.substepped_steps;
      res.substep_depth_max = std::max(res.substep_depth_max, r.substep_depth);
    }
    if (r.converged) {
      res.residual_max = std::max(res.residual_max, r.residual);
    } else {
      UnconvergedStep u;
      u.t = s.t;
      u.residual = r.residual;
      if (r.worst_channel >= 0) {
        const int w = r.worst_channel / kContactChannels;
        u.x = s.place.x[w];
        u.vehicle = m.slots[w].vehicle;
        u.wheelset = m.slots[w].wheelset;
        u.channel = r.worst_channel % kContactChannels;
      }
      res.unconverged.push_back(u);
    }
    const auto rec_start = std::chrono::steady_clock::now();
    rec.contact(n, s.t, s.place, s.forces);
    if (n % opt.record_every == 0) rec.record(s.t, s.u_tb, s.a_tb, s.a_v, s.place, s.forces);
    ws.times.recording += std::chrono::duration<double>(std::chrono::steady_clock::now() - rec_start).count();
    if (opt.interrupt && n < m.steps && n % std::max(1L, opt.interrupt_every) == 0 && opt.interrupt()) {
      done = n;
      res.interrupted = true;
      res.interrupted_at = s.t;
      break;
    }
  }
  rec.finish(s.t, s.place);
  res.steps = done;
  res.iterations_mean = done > 0 ? static_cast<double>(iter_total) / done : 0.0;
  res.newton_iterations_mean = done > 0 ? static_cast<double>(newton_total) / done : 0.0;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  res.step_times = ws.times;
  return res;
}

}  // namespace tblad
