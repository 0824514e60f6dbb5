// graspga._native: the C++ core, point-set sources and DDS client for Python.

#include <pybind11/stl.h>

#include "bindings.h"
#include "graspga_client.h"
#include "protocol/security.h"

PYBIND11_MODULE(_native, m) {
  m.doc() = "graspga's C++ core, point-set sources and DDS client (use the graspga package).";
  namespace py = pybind11;
  py::register_exception<graspga::client::ServerLost>(m, "ServerLost", PyExc_ConnectionError);
  py::register_exception<graspga::client::ResultTimeout>(m, "ResultTimeout", PyExc_TimeoutError);
  py::register_exception<graspga::dds::SecurityError>(m, "SecurityError", PyExc_RuntimeError);
  graspga::python::bind_schema(m);
  graspga::python::bind_objects(m);
  graspga::python::bind_core(m);
  graspga::python::bind_client(m);
  graspga::python::bind_viz(m);
}
