#pragma once
// One binding function per area, each a thin layer over the C++ API.

#include <pybind11/pybind11.h>

namespace graspga::python {

namespace py = pybind11;

void bind_objects(py::module_& m);
void bind_core(py::module_& m);
void bind_client(py::module_& m);

}  // namespace graspga::python
