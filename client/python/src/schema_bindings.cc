// The request-field table (core/request/plan_parameters.h): graspga.schema(), and checking one
// value the way every graspga front end checks it.

#include <pybind11/stl.h>

#include "bindings.h"

namespace graspga::python {

py::object field_to_python(const FieldValue& value) {
  return std::visit([](const auto& v) { return py::object(py::cast(v)); }, value);
}

FieldValue field_from_python(const RequestField& field, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) {
    throw FieldError(field.name,
                     "expected " +
                         std::string(field.type == FieldType::kChoice ? "a name" : "a number") +
                         ", got " + std::string(py::str(py::repr(value))));
  }
  if (py::isinstance<py::int_>(value)) {
    try {
      return value.cast<std::int64_t>();
    } catch (const py::cast_error&) {
      throw FieldError(field.name,
                       std::string(py::str(value)) + " is outside " + field.range_text());
    }
  }
  if (py::isinstance<py::float_>(value)) {
    const double real = value.cast<double>();
    // An integral float where an integer is wanted (numpy, JSON 100.0) is that integer.
    if (field.type == FieldType::kInteger && std::isfinite(real) && real == std::floor(real) &&
        std::abs(real) < 9.0e15) {
      return static_cast<std::int64_t>(real);
    }
    return real;
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (field.type == FieldType::kTuples && py::isinstance<py::sequence>(value)) {
    // A list of tuples, [(0, 0, -1, 0.1), ...]; each number an int or a float.
    RealTuples tuples;
    for (const py::handle tuple : value.cast<py::sequence>()) {
      if (!py::isinstance<py::sequence>(tuple) || py::isinstance<py::str>(tuple)) {
        throw FieldError(field.name, "expected a list of " + field.syntax + " tuples, got " +
                                         std::string(py::str(py::repr(value))));
      }
      std::vector<double> numbers;
      for (const py::handle number : tuple.cast<py::sequence>()) {
        if (py::isinstance<py::bool_>(number) ||
            !(py::isinstance<py::int_>(number) || py::isinstance<py::float_>(number) ||
              PyNumber_Check(number.ptr()))) {
          throw FieldError(field.name, "expected numbers " + field.syntax + ", got " +
                                           std::string(py::str(py::repr(tuple))));
        }
        numbers.push_back(number.cast<double>());
      }
      tuples.push_back(std::move(numbers));
    }
    return tuples;
  }
  throw FieldError(field.name, field.type == FieldType::kTuples
                                   ? "expected a list of " + field.syntax + " tuples, got " +
                                         std::string(py::str(py::repr(value)))
                                   : "expected an integer, a number or a name, got " +
                                         std::string(py::str(py::repr(value))));
}

PlanParameters parameters_from_options(const py::dict& options, unsigned use, const char* what) {
  PlanParameters parameters;
  for (auto item : options) {
    const std::string key = py::str(item.first);
    const RequestField* field = find_request_field(key);
    const bool taken = field != nullptr && key.find('-') == std::string::npos &&
                       (field->use & use) != 0 && (field->use & kUseSampling) == 0;
    if (!taken) {
      std::string names;
      for (const RequestField& f : request_fields()) {
        if ((f.use & use) != 0 && (f.use & kUseSampling) == 0)
          names += (names.empty() ? "" : ", ") + f.name;
      }
      throw py::type_error("unknown " + std::string(what) + " option '" + key + "' (expected " +
                           names + ")");
    }
    set_field(parameters, *field, field_from_python(*field, item.second));
  }
  return parameters;
}

namespace {

py::dict field_dict(const RequestField& field) {
  const PlanParameters defaults;
  py::dict out;
  out["name"] = field.name;
  out["flag"] = field.flag();
  out["wire"] = field.wire.empty() ? py::object(py::none()) : py::object(py::str(field.wire));
  out["type"] = to_string(field.type);
  out["default"] = field_to_python(field.get(defaults));
  const bool numeric = field.type == FieldType::kInteger || field.type == FieldType::kReal;
  out["min"] = numeric ? field_to_python(field.min) : py::object(py::none());
  out["max"] = numeric ? field_to_python(field.max) : py::object(py::none());
  out["min_open"] = field.min_open;
  out["max_open"] = field.max_open;
  out["choices"] = field.choices;
  out["unit"] = field.unit;
  out["help"] = field.help;
  out["aliases"] = field.aliases;
  out["arity"] = field.arity;          // tuples: numbers per tuple
  out["max_items"] = field.max_items;  // tuples: most tuples (0: any); text: most characters
  out["syntax"] = field.syntax;        // tuples: one tuple as a flag takes it
  out["offline"] = (field.use & kUseOffline) != 0;
  out["service"] = (field.use & kUseService) != 0;
  out["sampling"] = (field.use & kUseSampling) != 0;
  return out;
}

const RequestField& field_named(const std::string& name) {
  const RequestField* field = find_request_field(name);
  if (field == nullptr) throw std::invalid_argument("unknown request field '" + name + "'");
  return *field;
}

}  // namespace

void bind_schema(py::module_& m) {
  m.def(
      "schema",
      [] {
        py::list fields;
        for (const RequestField& field : request_fields()) fields.append(field_dict(field));
        return fields;
      },
      R"(Every request field, in order: name, flag, wire ("group.member" of the goal, or None),
type (integer, real, choice, text, tuples), default, min, max, min_open, max_open, choices,
unit, help, aliases, arity, max_items and syntax (tuples: numbers per tuple, most tuples, one
tuple as a flag takes it, "NX,NY,NZ,D"; text: most characters), and where it is taken: offline,
service, sampling (a parameter of drawing the points).)");
  m.def(
      "check_field",
      [](const std::string& name, const py::object& value) {
        const RequestField& field = field_named(name);
        return field_to_python(check_field_value(field, field_from_python(field, value)));
      },
      py::arg("name"), py::arg("value"),
      "The value checked as every graspga front end checks it (choices in their canonical "
      "spelling). Raises ValueError 'NAME: ...'.");
  m.def(
      "parse_field",
      [](const std::string& name, const std::string& text) {
        const RequestField& field = field_named(name);
        return field_to_python(parse_field_text(field, text));
      },
      py::arg("name"), py::arg("text"), "Command-line text as the field's checked value.");
}

}  // namespace graspga::python
