// Bindings of the coupled run: options, irregularity arrays, the result as numpy arrays. The whole
// time loop runs in C++ with the GIL released.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "tblad/coupled.hpp"
#include "tblad/errors.hpp"

namespace py = pybind11;
using namespace tblad;

namespace {

// An irregularity component from a 1-D sequence or array; another shape names the field.
Vec profile(const py::object& o, const char* name) {
  auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!arr)
    throw py::type_error(std::string(name) + ": must be a 1-D array of numbers, got " +
                         std::string(py::str(py::type::of(o).attr("__name__"))));
  if (arr.ndim() != 1)
    throw InputError(name, "must be a 1-D array (samples), got ndim = " + std::to_string(arr.ndim()));
  Vec v(arr.shape(0));
  for (py::ssize_t i = 0; i < arr.shape(0); ++i) v[i] = arr.at(i);
  return v;
}

}  // namespace

#define TBLAD_PROFILE(name)                                                                     \
  def_property(                                                                                 \
      #name, [](const RailIrregularity& r) -> const Vec& { return r.name; },                   \
      [](RailIrregularity& r, const py::object& a) { r.name = profile(a, "irregularity." #name); }, \
      py::return_value_policy::reference_internal, "(n,) m")

void bind_coupled(py::module_& m) {
  m.attr("CONSTRAINT_NEWMARK_GAMMA") = kConstraintNewmarkGamma;
  py::enum_<ContactModel>(m, "ContactModel")
      .value("corresponding", ContactModel::Corresponding)
      .value("hertz_creep", ContactModel::HertzCreep);

  py::class_<RailIrregularity>(m, "RailIrregularity",
                               "rail irregularities on a uniform grid x0 + i*dx (m); z up, y left (m)")
      .def(py::init<>())
      .def_readwrite("x0", &RailIrregularity::x0)
      .def_readwrite("dx", &RailIrregularity::dx)
      .TBLAD_PROFILE(z_left)
      .TBLAD_PROFILE(z_right)
      .TBLAD_PROFILE(y_left)
      .TBLAD_PROFILE(y_right)
      .def("validate", &RailIrregularity::validate);

  py::class_<CoupledOptions>(m, "CoupledOptions")
      .def(py::init<>())
      .def_readwrite("speed", &CoupledOptions::speed, "m/s")
      .def_readwrite("dt", &CoupledOptions::dt, "s")
      .def_readwrite("gamma", &CoupledOptions::gamma)
      .def_readwrite("beta", &CoupledOptions::beta)
      .def_readwrite("x_front_start", &CoupledOptions::x_front_start, "m")
      .def_readwrite("x_last_end", &CoupledOptions::x_last_end, "m")
      .def_readwrite("contact", &CoupledOptions::contact)
      .def_readwrite("hertz", &CoupledOptions::hertz)
      .def_readwrite("force_tolerance", &CoupledOptions::force_tolerance, "N")
      .def_readwrite("gap_tolerance", &CoupledOptions::gap_tolerance, "m")
      .def_readwrite("max_iterations", &CoupledOptions::max_iterations)
      .def_readwrite("substep_levels", &CoupledOptions::substep_levels,
                     "a step that does not converge is retried in sub-steps down to dt/2^levels (0 .. 8; 0: no retry)")
      .def_readwrite("flexibility_window", &CoupledOptions::flexibility_window, "m")
      .def_readwrite("static_start", &CoupledOptions::static_start)
      .def_readwrite("gravity", &CoupledOptions::gravity, "m/s^2")
      .def_readwrite("record_every", &CoupledOptions::record_every)
      .def_readwrite("max_steps", &CoupledOptions::max_steps)
      .def_readwrite("stop_on_nonconvergence", &CoupledOptions::stop_on_nonconvergence,
                     "True: a step that does not converge stops the run; False: recorded, run goes on")
      .def_readwrite("warm_start", &CoupledOptions::warm_start,
                     "start each step's contact iteration from the previous step's forces (force laws and constraints; false: from zero forces and the free response)")
      .def_readwrite("contact_rate_backward", &CoupledOptions::contact_rate_backward,
                     "True: contact rates by backward difference (L-stable for the stiff creep damping)");

  py::class_<UnconvergedStep>(m, "UnconvergedStep")
      .def_readonly("t", &UnconvergedStep::t, "s")
      .def_readonly("x", &UnconvergedStep::x, "m, the wheelset with the largest residual")
      .def_readonly("vehicle", &UnconvergedStep::vehicle)
      .def_readonly("wheelset", &UnconvergedStep::wheelset)
      .def_readonly("channel", &UnconvergedStep::channel, "0/1 left/right vertical, 2 lateral")
      .def_readonly("residual", &UnconvergedStep::residual, "N (force law) or m (constraint)");

  py::class_<ContactLoss>(m, "ContactLoss")
      .def_readonly("t_start", &ContactLoss::t_start)
      .def_readonly("t_end", &ContactLoss::t_end)
      .def_readonly("x", &ContactLoss::x, "m, at lift-off")
      .def_readonly("x_end", &ContactLoss::x_end, "m, at landing")
      .def_readonly("vehicle", &ContactLoss::vehicle)
      .def_readonly("wheelset", &ContactLoss::wheelset)
      .def_readonly("side", &ContactLoss::side);

  // registered before CoupledResult, whose ida_stats returns it (its signature then names the Python type)
  py::class_<IdaStats>(m, "IdaStats", "what SUNDIALS IDA did in the cross-check")
      .def_readonly("steps", &IdaStats::steps)
      .def_readonly("residual_evaluations", &IdaStats::residual_evaluations)
      .def_readonly("jacobian_evaluations", &IdaStats::jacobian_evaluations)
      .def_readonly("nonlinear_iterations", &IdaStats::nonlinear_iterations)
      .def_readonly("nonlinear_failures", &IdaStats::nonlinear_failures)
      .def_readonly("step_solve_failures", &IdaStats::step_solve_failures)
      .def_readonly("error_test_failures", &IdaStats::error_test_failures)
      .def_readonly("symbolic_analyses", &IdaStats::symbolic_analyses)
      .def_readonly("last_order", &IdaStats::last_order)
      .def_readonly("last_step", &IdaStats::last_step, "s")
      .def_readonly("mean_step", &IdaStats::mean_step, "s")
      .def_readonly("force_jacobian", &IdaStats::force_jacobian)
      .def_readonly("residual_seconds", &IdaStats::residual_seconds, "s")
      .def_readonly("jacobian_seconds", &IdaStats::jacobian_seconds, "s assembling Newton's matrix")
      .def_readonly("factorisation_seconds", &IdaStats::factorisation_seconds, "s in KLU's analyses and factorisations")
      .def_readonly("solve_seconds", &IdaStats::solve_seconds, "s in the linear solves");

  py::class_<CoupledResult>(m, "CoupledResult", py::dynamic_attr())
      .def_readonly("time", &CoupledResult::time)
      .def_readonly("probe_names", &CoupledResult::probe_names)
      .def_readonly("probe_disp", &CoupledResult::probe_disp)
      .def_readonly("probe_acc", &CoupledResult::probe_acc)
      .def_readonly("carbody_acc_z", &CoupledResult::carbody_acc_z)
      .def_readonly("carbody_acc_y", &CoupledResult::carbody_acc_y)
      .def_readonly("wheel_P", &CoupledResult::wheel_P)
      .def_readonly("wheel_Q", &CoupledResult::wheel_Q)
      .def_readonly("wheel_x", &CoupledResult::wheel_x)
      .def_readonly("static_P", &CoupledResult::static_P)
      .def_readonly("contact_losses", &CoupledResult::contact_losses)
      .def_readonly("iterations_mean", &CoupledResult::iterations_mean)
      .def_readonly("iterations_max", &CoupledResult::iterations_max)
      .def_readonly("residual_max", &CoupledResult::residual_max)
      .def_readonly("newton_iterations_mean", &CoupledResult::newton_iterations_mean)
      .def_readonly("unconverged", &CoupledResult::unconverged)
      .def_readonly("substepped_steps", &CoupledResult::substepped_steps,
                    "steps whose contact iteration converged only when split into sub-steps")
      .def_readonly("substep_depth_max", &CoupledResult::substep_depth_max,
                    "the finest sub-step level used (1: dt/2, 2: dt/4, ...)")
      .def_readonly("contact_law", &CoupledResult::contact_law)
      .def_readonly("dofs_track_bridge", &CoupledResult::dofs_track_bridge)
      .def_readonly("dofs_vehicles", &CoupledResult::dofs_vehicles)
      .def_readonly("steps", &CoupledResult::steps)
      .def_readonly("wall_seconds", &CoupledResult::wall_seconds)
      .def_readonly("interrupted", &CoupledResult::interrupted, "stopped by Ctrl-C / SIGTERM before its end")
      .def_readonly("interrupted_at", &CoupledResult::interrupted_at, "s")
      .def_readonly("steps_planned", &CoupledResult::steps_planned, "the steps of the whole run")
      .def_readonly("setup_seconds", &CoupledResult::setup_seconds)
      .def_property_readonly(
          "step_times",
          [](const CoupledResult& r) {
            py::dict d;
            for (const auto& [name, seconds] : r.step_times.parts()) d[name] = seconds;
            return d;
          },
          "the Newmark loop's wall time by part of the step (s, summed over the steps; empty parts 0 "
          "for IDA): placement, predictor, vehicles, channel_matrix, contact_newton, response_solves, "
          "kinematics, update, recording")
      .def_readonly("static_contact_force", &CoupledResult::static_contact_force)
      .def_readonly("train_weight", &CoupledResult::train_weight)
      .def_readonly("ida_stats", &CoupledResult::ida, "IDA's step statistics (IDA runs)");

  py::class_<IdaOptions>(m, "IdaOptions", "SUNDIALS IDA tolerances for the cross-check integrator")
      .def(py::init<>())
      .def_readwrite("rtol", &IdaOptions::rtol)
      .def_readwrite("atol", &IdaOptions::atol, "m, m/s")
      .def_readwrite("max_step", &IdaOptions::max_step, "s; 0 = IDA's choice")
      .def_readwrite("max_steps", &IdaOptions::max_steps)
      .def_readwrite("max_order", &IdaOptions::max_order, "highest BDF order 1..5; 0 (default): 2 for the coupled run (A-stable)")
      .def_readwrite("error_test_velocities", &IdaOptions::error_test_velocities,
                     "include the velocities in the local error test (default False: displacements only)")
      .def_readwrite("force_jacobian", &IdaOptions::force_jacobian,
                     "put the contact forces' Jacobian into Newton's matrix (False: M, C, K only)");



  m.def(
      "simulate_coupled_ida",
      [](const TrackBridgeModel& track, const Train& train, const RailIrregularity& irr,
         const CoupledOptions& options, const IdaOptions& ida) {
        py::gil_scoped_release release;
        return simulate_coupled(track, train, irr, options, &ida);
      },
      py::arg("track"), py::arg("train"), py::arg("irregularity"), py::arg("options"), py::arg("ida"),
      "the same coupled equations integrated by SUNDIALS IDA (hertz-creep contact only), recorded "
      "every options.record_every * options.dt");

  m.def(
      "simulate_coupled",
      [](const TrackBridgeModel& track, const Train& train, const RailIrregularity& irr,
         const CoupledOptions& options) {
        // Ctrl-C / SIGTERM: the interpreter's signal handlers run when polled (every 100 steps,
        // a fraction of a second); a handler that raises ends the loop after that step, and the
        // exception is raised again once the partial result is returned to Python (its
        // `interrupted` flag set), so that the caller may write what was computed first
        CoupledOptions opt = options;
        std::shared_ptr<py::error_already_set> pending;
        opt.interrupt = [&pending]() {
          py::gil_scoped_acquire acquire;
          if (PyErr_CheckSignals() != 0) {
            pending = std::make_shared<py::error_already_set>();
            return true;
          }
          return false;
        };
        CoupledResult r;
        {
          py::gil_scoped_release release;
          r = simulate_coupled(track, train, irr, opt);
        }
        if (pending) {
          // the exception is kept on the result's Python object for the caller to re-raise
          py::object res = py::cast(std::move(r));
          res.attr("__dict__")["interrupt_exception"] = pending->value();
          return res;
        }
        return py::cast(std::move(r));
      },
      py::arg("track"), py::arg("train"), py::arg("irregularity"), py::arg("options"),
      "the coupled run (Newmark). Ctrl-C or SIGTERM (when its Python handler raises) stops it at the "
      "next poll: the partial result has interrupted = True and interrupt_exception = the exception, "
      "which the caller re-raises after writing what was computed");
}
