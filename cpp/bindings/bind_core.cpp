// Bindings of the foundation: errors, Newmark options, moving loads, Frýba series, Rayleigh.
// Shapes are checked here and raise ValueError naming the argument; the time loops run in C++ with
// the GIL released.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "tblad/analytic.hpp"
#include "tblad/damping.hpp"
#include "tblad/errors.hpp"
#include "tblad/ida.hpp"
#include "tblad/moving_load.hpp"

namespace py = pybind11;
using namespace tblad;

void bind_core(py::module_& m) {
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  m.attr("has_ida") = ida_available();

  py::enum_<SolverKind>(m, "SolverKind")
      .value("cholmod", SolverKind::Cholmod)
      .value("umfpack", SolverKind::Umfpack)
      .value("cholmod_simplicial", SolverKind::CholmodSimplicial);
  py::enum_<MassKind>(m, "MassKind")
      .value("consistent", MassKind::Consistent)
      .value("lumped", MassKind::Lumped);

  py::class_<NewmarkOptions>(m, "NewmarkOptions",
                             "Newmark parameters: gamma = 1/2, beta = 1/4 (constant average "
                             "acceleration, no numerical damping), dt in s")
      .def(py::init<>())
      .def_readwrite("gamma", &NewmarkOptions::gamma)
      .def_readwrite("beta", &NewmarkOptions::beta)
      .def_readwrite("dt", &NewmarkOptions::dt)
      .def_readwrite("max_iterations", &NewmarkOptions::max_iterations)
      .def_readwrite("tolerance", &NewmarkOptions::tolerance)
      .def_readwrite("solver", &NewmarkOptions::solver);

  py::class_<RayleighCoefficients>(m, "RayleighCoefficients")
      .def_readonly("alpha", &RayleighCoefficients::alpha, "mass-proportional coefficient (1/s)")
      .def_readonly("beta", &RayleighCoefficients::beta, "stiffness-proportional coefficient (s)")
      .def("ratio_at", [](const RayleighCoefficients& r, double omega) {
             check::positive("omega", omega, "rad/s");
             return r.ratio_at(omega);
           }, py::arg("omega"),
           "damping ratio at circular frequency omega (rad/s)");
  m.def("rayleigh_from_frequencies", &rayleigh_from_frequencies, py::arg("f1"), py::arg("f2"),
        py::arg("xi1"), py::arg("xi2"), "Eq. (18): Rayleigh alpha (1/s), beta (s) from f1 < f2 (Hz)");

  py::class_<MovingLoadRecord>(m, "MovingLoadRecord")
      .def_readonly("times", &MovingLoadRecord::times)
      .def_readonly("deflection", &MovingLoadRecord::deflection)
      .def_readonly("acceleration", &MovingLoadRecord::acceleration)
      .def_readonly("dofs", &MovingLoadRecord::dofs)
      .def_readonly("steps", &MovingLoadRecord::steps)
      .def_readonly("wall_seconds", &MovingLoadRecord::wall_seconds);

  m.def(
      "run_moving_load",
      [](std::vector<double> spans, double EI, double mass, double element_length,
         MassKind mass_kind, std::vector<double> offsets, std::vector<double> loads, double speed,
         double x_start, double alpha, double beta, NewmarkOptions options, double t_end,
         std::vector<double> record_x) {
        PlaneBeamSpec spec;
        spec.spans = std::move(spans);
        spec.EI = EI;
        spec.mass = mass;
        spec.element_length = element_length;
        spec.mass_kind = mass_kind;
        MovingForceTrain train;
        train.offsets = std::move(offsets);
        train.loads = std::move(loads);
        train.speed = speed;
        train.x_start = x_start;
        py::gil_scoped_release release;
        return run_moving_load(spec, train, alpha, beta, options, t_end, record_x);
      },
      py::arg("spans"), py::arg("EI"), py::arg("mass"), py::arg("element_length"),
      py::arg("mass_kind"), py::arg("offsets"), py::arg("loads"), py::arg("speed"),
      py::arg("x_start"), py::arg("alpha"), py::arg("beta"), py::arg("options"), py::arg("t_end"),
      py::arg("record_x"));

  m.def(
      "fryba_moving_forces",
      [](double L, double EI, double mass, double alpha, double beta, int modes,
         std::vector<double> loads, std::vector<double> offsets, double speed, double x_start,
         double x, std::vector<double> times) {
        FrybaBeam b;
        b.L = L;
        b.EI = EI;
        b.m = mass;
        b.rayleigh_alpha = alpha;
        b.rayleigh_beta = beta;
        b.modes = modes;
        FrybaResult r;
        {
          py::gil_scoped_release release;
          r = fryba_moving_forces(b, loads, offsets, speed, x_start, x, times);
        }
        return py::make_tuple(r.deflection, r.acceleration);
      },
      py::arg("L"), py::arg("EI"), py::arg("mass"), py::arg("alpha"), py::arg("beta"),
      py::arg("modes"), py::arg("loads"), py::arg("offsets"), py::arg("speed"), py::arg("x_start"),
      py::arg("x"), py::arg("times"));
}
