// tblad._core: the pybind11 module. One binding file per area; each defines bind_<area>(m).
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bind_core(py::module_& m);
void bind_bridge(py::module_& m);
void bind_track(py::module_& m);
void bind_vehicle(py::module_& m);
void bind_coupled(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "tblad compiled core: Newmark/IDA integrators, beams, moving loads, coupled runs";
  m.attr("__version__") = TBLAD_VERSION;
  bind_core(m);
  bind_bridge(m);
  bind_track(m);
  bind_vehicle(m);
  bind_coupled(m);
}
