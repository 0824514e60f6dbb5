#pragma once
// One binding function per area, each a thin layer over the C++ API.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/request/plan_parameters.h"

namespace graspga::python {

namespace py = pybind11;

void bind_objects(py::module_& m);
void bind_core(py::module_& m);
void bind_client(py::module_& m);
void bind_schema(py::module_& m);
void bind_viz(py::module_& m);

/// A FieldValue as a Python int, float or str.
py::object field_to_python(const FieldValue& value);
/// A Python int, float or str as a value of `field` (bool refused; an integral float is an
/// integer where the field wants one). @throws FieldError.
FieldValue field_from_python(const RequestField& field, const py::handle& value);
/// PlanParameters from keyword options: names or aliases of fields whose use includes `use`
/// (sampling fields excluded: these APIs take the points). @throws py::type_error (TypeError)
/// naming an unknown option ("unknown WHAT option"), FieldError (ValueError) for a bad value.
PlanParameters parameters_from_options(const py::dict& options, unsigned use, const char* what);

}  // namespace graspga::python
