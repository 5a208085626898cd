#pragma once
/// \file coupled_model.hpp
/// The coupled run as data and a step (in the spirit of Pinocchio's Model/Data):
///  - CoupledModel: immutable once built — the track–bridge matrices with the rail continuation,
///    their factorised Newmark effective stiffness, the vehicles' effective flexibilities, the
///    wheelsets' slots, the contact law and the options;
///  - CoupledState: what changes — time, displacements, velocities, accelerations and the wheel
///    forces, with the wheels' placement on the track at that time;
///  - static_start(): the train at rest at its start under gravity;
///  - newmark_step(): one step of the coupled Newmark integration with the contact solve;
///  - the IDA cross-check integrates the same equations through CoupledModel::contact_forces.
/// Kernels take `const CoupledModel&` and a `CoupledState&`: two models can run side by side.
#include <memory>
#include <vector>

#include "tblad/band_matrix.hpp"
#include "tblad/contact_law.hpp"
#include "tblad/coupled.hpp"
#include "tblad/newmark.hpp"
#include "tblad/rail_continuation.hpp"

namespace tblad {

/// One wheelset of the train and its place in the global vehicle DOF vector.
struct WheelsetSlot {
  int vehicle = 0, wheelset = 0;
  int base = 0;                       ///< offset of the vehicle's DOFs in the vehicles' vector
  const WheelsetRef* ref = nullptr;
  double x_rel = 0.0;                 ///< position relative to the train's front reference (m, ≤ 0 behind)
};

/// A channel's point on the continued rail beyond the modelled track, as place() condenses it:
/// within reach of an end it loads the end node (in the channel's functional) and the segment's
/// interior DOFs idx[0 .. n) with the weights w; farther out, the infinite track's point
/// flexibility far_h (scaled).
struct ContinuedPoint {
  int seg = -1;  ///< the rail segment r·4 + d·2 + e (rail, direction, end), −1 none
  int n = 0;
  int idx[4];
  double w[4];
  double scale = 0;
  double far_h = 0;
};

/// Where the wheels are at one instant: their positions, the irregularity under them, and the rail
/// functionals of every channel (with the continued rail's static flexibility Hvirt for the wheels
/// beyond the modelled track).
struct Placement {
  double ref = 0.0;                  ///< train reference position (m)
  std::vector<double> x;             ///< (nws) wheelset positions (m)
  std::vector<IrrSample> irr;        ///< (nws) irregularity under each wheelset
  std::vector<char> outside;         ///< (nws) 1 where the wheelset is beyond the modelled track
  std::vector<Functional> G;         ///< (nch) rail value of each channel (m): G·u_tb
  std::vector<Functional> D1;        ///< (nch) its slope d/dx (for the convective rate V·∂/∂x)
  std::vector<Functional> rail_lateral[2];  ///< (nws) each rail's lateral at the wheelset (the per-wheel Fy)
  Mat Hvirt;                         ///< (nch, nch) static flexibility of the continued rail (m/N)
  std::vector<std::pair<int, int>> hvirt_nz;  ///< Hvirt's nonzero entries (row, column), each once
  std::vector<std::vector<ContinuedPoint>> continued;  ///< (nch) place()'s scratch: each channel's continued-rail points
};

/// The mutable state of a coupled run.
struct CoupledState {
  long n = 0;            ///< step index
  double t = 0.0;        ///< time (s)
  Vec u_tb, v_tb, a_tb;  ///< track–bridge displacement (m, rad, modal), velocity, acceleration (ntb)
  Vec u_v, v_v, a_v;     ///< vehicles' (nv), in the vehicles' DOF order
  std::vector<WheelForces> forces;  ///< (nws) the rails' forces on the wheelsets
  /// (nch) the continued rail's quasi-static deflection under each channel, Hvirt·λ (m, + down for
  /// the vertical channels), with its Newmark rate and acceleration: a wheel on the continued rail
  /// sees its rail move at that rate (zero on the modelled track).
  Vec h, h_rate, h_acc;
  Vec d;                 ///< (nch) the channels' relative displacements at t (m)
  Placement place;       ///< the wheels' placement at t
};

/// What one step reports.
struct StepReport {
  int iterations = 0;         ///< true track–bridge solves of the contact iteration
  int newton_iterations = 0;  ///< Newton iterations of the channel problem, summed over them
  bool converged = false;
  int substep_depth = 0;      ///< 0: the step converged at dt; k ≥ 1: it needed sub-steps down to dt/2^k
  double residual = 0.0;      ///< largest channel residual at the end (N for a force law, m for a constraint)
  int worst_channel = -1;     ///< channel of that residual (wheelset·3 + channel)
};

/// Work arrays of the step, reused (allocation-free in the loop).
struct StepWorkspace {
  Vec r_tb, u_free, u_cur, load, w_tb, pred_m, pred_c, rhs_v, comb_v;
  Vec u_vfree, uv_cur, r_v, v_wheel;
  Vec lam, dlam, h, h_rate;
  std::vector<double> rhs_saved;  ///< r_tb's entries under the wheels' load (load_track_rhs)
  /// The channel flexibility and the Newton matrix, banded (CoupledModel::channel_band)
  BandMatrix A, J;
  std::vector<ChannelKinematics> kin, kin_trial;
  std::vector<ChannelResidual> res, res_trial, res_line;
  Vec nt_adl, nt_step, nt_lam, nt_adl_t, nt_astep, nt_r;  ///< the channel Newton's vectors
  /// The channels' rail functionals located in the track flexibility (RailFlexibility::locate):
  /// channel a's terms at located[located_at[a] ..)
  std::vector<RailFlexibility::Located> located;
  std::vector<int> located_at;
  std::vector<WheelForces> forces;
  StepTimes times;  ///< wall time by part, summed over the steps
  Placement place;  ///< the placement of the step being solved (swapped into the state when it is taken)
  std::unique_ptr<StepWorkspace> finer;  ///< the sub-steps' workspace (options.substep_levels)
};

class CoupledModel {
 public:
  /// Validates and assembles; the arguments must outlive the model. `law` overrides
  /// `options.contact` when given. Throws InputError naming the field.
  CoupledModel(const TrackBridgeModel& track, const Train& train, const RailIrregularity& irregularity,
               const CoupledOptions& options, std::shared_ptr<const ContactLaw> law = nullptr);

  const TrackBridgeModel& track;
  const Train& train;
  const RailIrregularity& irregularity;
  const CoupledOptions options;
  const NewmarkCoefficients newmark;
  std::shared_ptr<const ContactLaw> law;

  int ntb = 0, nv = 0, nveh = 0, nws = 0, nch = 0;
  std::vector<int> vbase;              ///< (nveh + 1) offsets of the vehicles' DOFs
  std::vector<WheelsetSlot> slots;     ///< (nws)
  double ref0 = 0.0;                   ///< train reference at t = 0 (m)
  double front_rel = 0.0, rear_rel = 0.0;
  long steps = 0;                      ///< steps of the run
  std::vector<Mat> vehicle_flexibility;  ///< (nveh) (K + a0·M + a1·C)⁻¹ of each vehicle
  Mat Av;                              ///< (nch, nch) vehicles' flexibility between channels
  /// Wheelsets s, t interact in the channel problem only if |s − t| ≤ wheelset_band (the same car,
  /// within the track flexibility's window, or both within the continued rail's reach of one end;
  /// the wheelsets' relative positions are fixed), so the channel matrices have the half-bandwidth
  /// channel_band = 3·wheelset_band + 2 (at most nch − 1).
  int wheelset_band = 0, channel_band = 0;
  BandMatrix Av_band;                  ///< Av within the channel band (the step's channel matrix starts from it)
  SparseMatrix K_tb;                   ///< track–bridge stiffness with the continuation's end springs
  /// The track's M and C stored by rows: the step's predictor M·p + C·q gathers row by row, each
  /// row's sum in the order of the column-major product (the same result to the bit, without the
  /// column product's scattered read-modify-write of the result)
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> M_rows, C_rows;
  RailContinuation continuation;
  std::vector<std::pair<int, Eigen::RowVector2d>> end_springs;  ///< w DOF, row of the vertical end force
  std::unique_ptr<LinearSolver> solver;  ///< K_tb + a0·M + a1·C, factorised once
  std::unique_ptr<RailFlexibility> flexibility;  ///< its inverse between rail DOFs within the window
  Vec gravity_tb, gravity_v;           ///< gravity loads (N)
  double setup_seconds = 0.0;
  SetupTimes setup_times, setup_cpu_times;  ///< the constructor's parts, wall and process CPU (static_start: 0 here)

  /// out = Hvirt·lam over Hvirt's nonzero entries (the continued rail's deflection under the
  /// channels' forces, m).
  void hvirt_apply(const Placement& p, const Vec& lam, Vec& out) const;
  /// The wheels' placement with the train reference at `ref` (m).
  void place(double ref, Placement& p) const;
  /// Channel value of the wheel side (m): z ± b0·roll for the vertical channels, y for the lateral.
  double wheel_value(int slot, int channel, const Vec& u_v) const;
  /// Irregularity of a channel under its wheelset (m) and its slope d/dx (–).
  double irregularity_value(const Placement& p, int slot, int channel) const;
  double irregularity_slope(const Placement& p, int slot, int channel) const;
  /// Adds the wheel forces' generalised forces: on the track (−, into r of size ntb) and on the
  /// vehicles (+, into r at `offset`).
  void add_track_load(const Placement& p, const std::vector<WheelForces>& f, Vec& r) const;
  void add_vehicle_load(const std::vector<WheelForces>& f, Vec& r, int offset) const;
  /// r += the track load of add_track_load, added only where the load is nonzero (the same sums
  /// as adding a zeroed vector loaded by add_track_load, without a pass over all DOFs): r's entries
  /// there are kept in `saved` for restore_track_rhs; `scratch` (ntb) holds the load meanwhile
  /// (zero, or resized to zero, on entry; zero again on return).
  void load_track_rhs(const Placement& p, const std::vector<WheelForces>& f, Vec& r, Vec& scratch,
                      std::vector<double>& saved) const;
  /// Undoes load_track_rhs (the same p and f): r back to its entries before it, bit for bit.
  void restore_track_rhs(const Placement& p, const std::vector<WheelForces>& f, Vec& r,
                         const std::vector<double>& saved) const;
  /// The kinematics of every wheelset's channels for a state (u, v) of both subsystems and the
  /// continued rail's deflection h and its rate (nch each, or empty: none).
  void kinematics(const Placement& p, const Vec& u_tb, const Vec& v_tb, const Vec& u_v, const Vec& v_v,
                  const Vec& h, const Vec& h_rate, std::vector<ChannelKinematics>& out) const;
  /// The channels' kinematics of the state (u, v) at time t with the wheels placed at t; throws
  /// SimulationError if a wheel is beyond the modelled track (the state-force form, for IDA).
  void state_kinematics(double t, const Vec& u_tb, const Vec& v_tb, const Vec& u_v, const Vec& v_v,
                        Placement& p, std::vector<ChannelKinematics>& kin) const;
  /// Force laws: the wheel forces as functions of the state (u, v) at time t (IDA).
  void contact_forces(double t, const Vec& u_tb, const Vec& v_tb, const Vec& u_v, const Vec& v_v,
                      Placement& p, std::vector<WheelForces>& f) const;
  /// Force laws (IDA's Newton matrix): the Jacobian of the generalised contact forces of
  /// contact_forces — on the track as add_track_load, on the vehicles as add_vehicle_load — with
  /// respect to the state, added into dfdu (∂f/∂u) and dfdv (∂f/∂v); rows and columns on the
  /// combined DOF vector [track–bridge (ntb); vehicles (nv)]. Per wheelset, with g_c the channel's
  /// direction (the wheel's z ± b0·roll or y minus the rail functional G_c) so that d_c = g_c·u −
  /// irregularity and ḋ_c = g_c·v − V·D1_c·u_tb − V·slope:
  ///   ∂f/∂u = Σ_o b_o [Σ_c (∂F_o/∂d_c) g_cᵀ − V (∂F_o/∂ḋ_c) D1_cᵀ + (∂F_o/∂ψ) e_ψᵀ],
  ///   ∂f/∂v = Σ_o b_o [Σ_c (∂F_o/∂ḋ_c) g_cᵀ + (∂F_o/∂ψ̇) e_ψᵀ],
  /// over the outputs F_o = P_left, P_right, ΣFy, ΔFy = Fy_left − Fy_right and Mz with their load
  /// directions b_o (g_0, g_1, g_2, the rails' lateral difference −½(L_left − L_right), the yaw
  /// DOF e_ψ). ∂(P_left, P_right, ΣFy)/∂(d, ḋ) come from the law's evaluate (λ = φ(d, ḋ) by the
  /// implicit function: −(∂R/∂λ)⁻¹·∂R/∂(d, ḋ)); what its interface does not give — the ΔFy and Mz
  /// rows and the yaw columns — by forward differences of law->forces. Nothing else depends on the
  /// state: the placement, the rail functionals and the irregularity follow from t alone.
  void contact_jacobian(double t, const Vec& u_tb, const Vec& v_tb, const Vec& u_v, const Vec& v_v,
                        Placement& p, TripletList& dfdu, TripletList& dfdv) const;
  /// Corresponding-type laws: the wheelsets' vertical, roll and lateral rates and accelerations set
  /// to the material derivatives of the rail-plus-irregularity motion at their contact points
  /// (`all`: also the wheelsets on the continued rail).
  void project_wheelset_rates(CoupledState& s, bool all) const;
  /// Message fragment "wheelset k of car i at x = … m" for a channel.
  std::string describe_channel(const Placement& p, int channel) const;
  /// The model of the same run at dt/2 with one sub-step level less (built on first use), or
  /// nullptr when options.substep_levels is 0.
  const CoupledModel* finer() const;

 private:
  mutable std::unique_ptr<CoupledModel> finer_;
};

/// The state at t = 0: the static equilibrium of the train at rest at x_front_start under gravity
/// (or the unloaded state when options.static_start is false), with the moving start applied. The
/// wheels are first held on the rails; a force law's equilibrium is then solved with the law's own
/// forces (Newton, coupled_static.cpp), so that the start is in equilibrium under the law. Throws
/// SimulationError naming the wheel, its place and the residual if that Newton does not converge.
CoupledState static_start(const CoupledModel& model, CoupledResult* report = nullptr);

/// Advances `s` by one Newmark step; a step whose contact iteration does not converge is retried
/// in sub-steps (options.substep_levels). Throws SimulationError (NaN) and, with
/// options.stop_on_nonconvergence, a SimulationError naming time, wheel, place and residual;
/// without it, an unconverged step is taken with its last iterate.
StepReport newmark_step(const CoupledModel& model, CoupledState& s, StepWorkspace& ws);

}  // namespace tblad
