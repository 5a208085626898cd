#pragma once
/// \file coupled.hpp
/// The coupled train–track–bridge run (paper Eq. 19): vehicles ↔ rails through the
/// wheel–rail contact at moving points, track ↔ bridge through the assembled connections.
///
/// Newmark (γ = 1/2, β = 1/4 by default) advances both subsystems. The track–bridge effective
/// stiffness K + M/(βdt²) + γC/(βdt) is time-invariant: it is factorised once (CHOLMOD) and every
/// step costs two sparse solves. Within a step both subsystems are linear in the contact forces λ,
/// so the contact problem reduces to the small system of the contact channels,
///   s_wheel(λ) − s_rail(λ) = 0  (corresponding)   or   λ = φ(s_wheel − s_rail, rates) (hertz-creep),
/// whose matrix A = W·K̂v⁻¹·Wᵀ + G·K̂tb⁻¹·Gᵀ uses the vehicles' exact effective flexibility and the
/// track's effective flexibility between rail DOFs within a window (precomputed once). The true
/// track response is then solved, and the channel residual corrected until below the tolerance:
/// the converged per-step residual and the iteration counts are reported.
#include <array>
#include <utility>
#include <string>
#include <vector>
#include <functional>

#include <memory>

#include "tblad/contact.hpp"
#include "tblad/contact_law.hpp"
#include "tblad/ida.hpp"
#include "tblad/newmark.hpp"
#include "tblad/track_model.hpp"
#include "tblad/vehicle_model.hpp"

namespace tblad {

/// Rail irregularities sampled on a uniform grid x0 + i·dx (m), linear between samples; z up, y left.
/// Empty arrays = smooth rails.
struct RailIrregularity {
  double x0 = 0.0;  ///< m
  double dx = 0.05; ///< m, > 0
  Vec z_left, z_right, y_left, y_right;  ///< m, equal lengths
  bool empty() const { return z_left.size() == 0; }
  double x_last() const { return x0 + dx * static_cast<double>(z_left.size() - 1); }
  void validate() const;
};

enum class ContactModel { Corresponding, HertzCreep };

/// Newmark's γ (β = (γ + ½)²/4) that a case gives a kinematic-constraint contact law unless it sets
/// run.newmark_gamma: with γ = ½ the rigid contact's highest modes ring at half the sampling rate
/// and grow over a passage (docs/model.md, "Numerical damping for the constraint"). CoupledOptions'
/// own default stays γ = ½; the case reader and the benchmark apply this one.
inline constexpr double kConstraintNewmarkGamma = 0.51;

struct CoupledOptions {
  double speed = 0.0;        ///< train speed (m/s), > 0
  double dt = 1e-3;          ///< time step (s)
  double gamma = 0.5, beta = 0.25;  ///< Newmark: constant average acceleration
  /// Front wheelset position at t = 0 and the position the last wheelset must pass to end (m).
  double x_front_start = 0.0;
  double x_last_end = 0.0;
  ContactModel contact = ContactModel::Corresponding;
  HertzCreepParams hertz;
  /// Convergence of the contact channels per step: |Δλ| ≤ force_tolerance (N) and
  /// |channel residual| ≤ gap_tolerance (m) for corresponding.
  double force_tolerance = 0.1;
  double gap_tolerance = 1e-11;
  int max_iterations = 50;
  /// Window (m) of the precomputed track flexibility between rail points.
  double flexibility_window = 10.0;
  /// Start from the static equilibrium under gravity (the train at rest at x_front_start).
  bool static_start = true;
  /// Gravity on (m/s²); 0 for tests without weight.
  double gravity = 9.81;
  /// Record every n-th step.
  int record_every = 1;
  /// Stop after this many steps if > 0 (tests, benchmarks).
  long max_steps = 0;
  /// A step whose contact iteration does not converge: true stops the run with a SimulationError
  /// naming the time, the wheel, the place and the residual; false records it (CoupledResult::
  /// unconverged) and goes on with the last iterate.
  bool stop_on_nonconvergence = true;
  /// A step whose contact iteration does not converge is retried as two steps of dt/2 (each of
  /// which may be retried likewise) down to dt/2^substep_levels; only a step that fails at every
  /// level counts as unconverged. 0: no retry. The finer levels' models are built on first use.
  int substep_levels = 2;
  /// Rates of the contact channels seen by the law: true takes them by backward difference of the
  /// relative displacement, (d_{n+1} − d_n)/dt, false from the Newmark velocities. The creep forces
  /// act as a stiff damper between wheel and rail (c·dt/m of the rail's participating mass ≈ 30 at
  /// 40 km/h and dt = 1 ms); the trapezoidal rule leaves such a mode undamped (amplification → −1)
  /// and the lateral force then rings at half the sampling rate. The backward difference is
  /// L-stable for it (first order for the creepages only; everything else stays trapezoidal).
  bool contact_rate_backward = true;
  /// The contact iteration starts from the previous step's forces (true; a force law's and a
  /// constraint's) or from zero forces and the free response (false).
  bool warm_start = true;
  /// C++ API: a contact law of one's own; when set it replaces `contact` and `hertz`.
  std::shared_ptr<const ContactLaw> law;
  /// Polled every `interrupt_every` steps of the Newmark loop: true ends the run after that step,
  /// with what was computed so far and CoupledResult::interrupted set (the Python binding polls
  /// the interpreter's signals: Ctrl-C or SIGTERM stop the run at the next poll).
  std::function<bool()> interrupt;
  long interrupt_every = 100;
};

/// A step whose contact iteration did not converge (recorded when stop_on_nonconvergence is false).
struct UnconvergedStep {
  double t = 0.0;          ///< s
  double x = 0.0;          ///< position of the wheelset with the largest residual (m)
  int vehicle = 0, wheelset = 0, channel = 0;  ///< channel 0/1 left/right vertical, 2 lateral
  double residual = 0.0;   ///< N (force law) or m (constraint)
};

/// A wheel that lost contact (corresponding: tension P < 0 demanded; hertz-creep: P = 0).
struct ContactLoss {
  double t_start = 0.0, t_end = 0.0;  ///< s: lift-off and landing (the run's end if it did not land)
  double x = 0.0;                     ///< position of the wheel at lift-off (m)
  double x_end = 0.0;                 ///< position of the wheel at landing (m)
  int vehicle = 0, wheelset = 0, side = 0;  ///< side 0 = left, 1 = right
};

/// Time of the coupled run's setup by part (s); the rest of setup_seconds is the recorder's
/// allocation and the first record.
struct SetupTimes {
  double vehicles = 0.0;       ///< validation and the vehicles' effective flexibilities (dense, per vehicle)
  double continuation = 0.0;   ///< rail_continuation: the rails beyond the modelled track
  double factorisation = 0.0;  ///< the end springs, K_eff's assembly, its analysis and factorisation
  double flexibility = 0.0;    ///< the windowed track–bridge flexibility (RailFlexibility)
  double static_start = 0.0;   ///< static_start: the static solution the run starts from
};

/// The Newmark loop's wall time by part of the step (s, summed over the steps; the clock's own
/// cost, ~15 readings per step, is in them). Their sum is the loop's wall time to within the
/// interrupt polls.
struct StepTimes {
  double placement = 0.0;        ///< the wheels' positions, rail functionals, continued-rail flexibility
  double predictor = 0.0;        ///< the track–bridge Newmark right-hand side
  double vehicles = 0.0;         ///< the vehicles' right-hand sides and free responses
  double channel_matrix = 0.0;   ///< the banded channel flexibility A
  double contact_newton = 0.0;   ///< the channel problem: Newton matrices, banded LU, law evaluations
  double response_solves = 0.0;  ///< the true track–bridge solves (CHOLMOD) and vehicle responses
  double kinematics = 0.0;       ///< the true kinematics and residuals of each iterate
  double update = 0.0;           ///< the Newmark update of both subsystems and the rate projection
  double recording = 0.0;        ///< the recorder (channels, contact events)

  /// The parts by name, in the step's order (the binding's and the benchmark's one list).
  std::array<std::pair<const char*, double>, 9> parts() const {
    return {{{"placement", placement}, {"predictor", predictor}, {"vehicles", vehicles},
             {"channel_matrix", channel_matrix}, {"contact_newton", contact_newton},
             {"response_solves", response_solves}, {"kinematics", kinematics}, {"update", update},
             {"recording", recording}}};
  }
  StepTimes& operator+=(const StepTimes& o) {
    placement += o.placement;
    predictor += o.predictor;
    vehicles += o.vehicles;
    channel_matrix += o.channel_matrix;
    contact_newton += o.contact_newton;
    response_solves += o.response_solves;
    kinematics += o.kinematics;
    update += o.update;
    recording += o.recording;
    return *this;
  }
};

struct CoupledResult {
  Vec time;                               ///< (nt) s
  std::vector<std::string> probe_names;   ///< (np) the track model's probes
  Mat probe_disp, probe_acc;              ///< (nt, np) m and m/s² (z up / y left)
  Mat carbody_acc_z, carbody_acc_y;       ///< (nt, nveh) m/s² at the car-body CG
  Mat wheel_P, wheel_Q;                   ///< (nt, nwheels) N; wheel index = (vehicle·nws + ws)·2 + side
  Mat wheel_x;                            ///< (nt, nwheelsets_total) m, wheelset positions
  Vec static_P;                           ///< (nwheels) N, from the static solution
  std::vector<ContactLoss> contact_losses;
  double iterations_mean = 0.0;           ///< true track–bridge solves per step of the contact iteration
  int iterations_max = 0;
  double newton_iterations_mean = 0.0;    ///< Newton iterations of the channel problem per step
  std::vector<UnconvergedStep> unconverged;
  long substepped_steps = 0;              ///< steps that converged only when split into sub-steps
  int substep_depth_max = 0;              ///< the finest level used (1: dt/2, 2: dt/4, …)
  std::string contact_law;                ///< the law's name
  double residual_max = 0.0;              ///< largest converged channel residual (m or N)
  int dofs_track_bridge = 0, dofs_vehicles = 0;
  long steps = 0;
  double wall_seconds = 0.0, setup_seconds = 0.0;
  SetupTimes setup_times;                 ///< setup_seconds by part (wall)
  SetupTimes setup_cpu_times;             ///< the same parts' process CPU time (s)
  StepTimes step_times;                   ///< the Newmark loop's wall time by part (s; zero for IDA)
  /// How the windowed flexibility was computed ("banded", "columns", or "modes" on a track without
  /// rails), the banded method's half-bandwidth of the local track DOFs and its number of global
  /// DOFs (modes, ladder frames).
  std::string flexibility_method;
  int flexibility_band = 0, flexibility_global_dofs = 0;
  /// Static solution: the track–bridge state (ndof, m/rad) the run starts from,
  Vec static_track_state;
  /// its total contact force (N) and the total weight of the train (N).
  double static_contact_force = 0.0, train_weight = 0.0;
  /// The vertical force the rail-end clamps (the joints to the rigid rails beyond the modelled
  /// track) carry in the static state (N, + up on the rail).
  double static_rail_end_reaction = 0.0;
  /// The IDA cross-check's step statistics (zero for a Newmark run).
  IdaStats ida;
  /// The run was stopped by CoupledOptions::interrupt after `steps` of the model's steps, at
  /// `interrupted_at` (s); the channels hold what was computed up to there.
  bool interrupted = false;
  double interrupted_at = 0.0;
  long steps_planned = 0;  ///< the steps of the whole run
};

/// Runs the train over the track–bridge system. Throws InputError (bad options, an irregularity that
/// does not cover the wheels' path) or SimulationError (NaN, no convergence: with time and place).
/// With `ida` given, the same equations (after the same static start) are integrated by SUNDIALS IDA
/// instead of Newmark, as the independent cross-check: the contact forces are then evaluated as
/// forces of the state (hertz-creep only — `corresponding` is a constraint, an index-3 DAE that
/// IDA does not take), recorded every record_every·dt.
CoupledResult simulate_coupled(const TrackBridgeModel& track, const Train& train,
                               const RailIrregularity& irregularity, const CoupledOptions& options,
                               const IdaOptions* ida = nullptr);

}  // namespace tblad
