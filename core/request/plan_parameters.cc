#include "core/request/plan_parameters.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include "core/common/number_text.h"

namespace graspga {
namespace {

std::string normalized_name(std::string_view name) {
  if (name.substr(0, 2) == "--") name.remove_prefix(2);
  std::string text(name);
  for (char& c : text) c = c == '-' ? '_' : c;
  return text;
}

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool same_ignoring_case(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

std::string join_choices(const std::vector<std::string>& choices) {
  std::string text;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) text += i + 1 == choices.size() ? " or " : ", ";
    text += choices[i];
  }
  return text;
}

template <typename T>
bool within(const RequestField& field, T value) {
  const T lo = std::get<T>(field.min);
  const T hi = std::get<T>(field.max);
  return (field.min_open ? value > lo : value >= lo) && (field.max_open ? value < hi : value <= hi);
}

}  // namespace

PlanParameters::PlanParameters() {
  for (const RequestField& field : request_fields()) field.set(*this, field.default_value);
}

std::string to_string(FieldType type) {
  switch (type) {
    case FieldType::kInteger:
      return "integer";
    case FieldType::kReal:
      return "real";
    case FieldType::kChoice:
      return "choice";
    case FieldType::kText:
      return "text";
    case FieldType::kTuples:
      return "tuples";
  }
  return "integer";
}

std::string RequestField::flag() const {
  std::string text = "--" + name;
  for (char& c : text) c = c == '_' ? '-' : c;
  return text;
}

std::string RequestField::range_text() const {
  if (type == FieldType::kChoice) return join_choices(choices);
  if (type == FieldType::kText) {
    return "up to " + std::to_string(max_items) + " of A-Z a-z 0-9 _ / . -";
  }
  if (type == FieldType::kTuples) {
    if (max_items == 1) return syntax + ", at most once";
    return syntax + ", repeatable" +
           (max_items > 0 ? " (at most " + std::to_string(max_items) + ")" : "");
  }
  return std::string(min_open ? "(" : "[") + format_field_value(min) + ", " +
         format_field_value(max) + (max_open ? ")" : "]");
}

FieldError::FieldError(std::string field, std::string detail)
    : std::invalid_argument(field + ": " + detail),
      field_(std::move(field)),
      detail_(std::move(detail)) {}

const RequestField* find_request_field(std::string_view name) {
  const std::string key = normalized_name(name);
  for (const RequestField& field : request_fields()) {
    if (field.name == key) return &field;
    for (const std::string& alias : field.aliases) {
      if (alias == key) return &field;
    }
  }
  return nullptr;
}

FieldValue check_field_value(const RequestField& field, FieldValue value) {
  auto fail = [&](const std::string& detail) -> FieldError {
    return FieldError(field.name, detail);
  };
  switch (field.type) {
    case FieldType::kInteger: {
      const auto* integer = std::get_if<std::int64_t>(&value);
      if (integer == nullptr) throw fail("expected an integer, got " + format_field_value(value));
      if (!within(field, *integer)) {
        throw fail(format_field_value(value) + " is outside " + field.range_text());
      }
      return value;
    }
    case FieldType::kReal: {
      if (const auto* integer = std::get_if<std::int64_t>(&value)) {
        value = static_cast<double>(*integer);
      }
      const auto* real = std::get_if<double>(&value);
      if (real == nullptr) throw fail("expected a number, got '" + format_field_value(value) + "'");
      if (!std::isfinite(*real))
        throw fail("expected a finite number, got " + format_field_value(value));
      if (!within(field, *real)) {
        throw fail(format_field_value(value) + (field.unit.empty() ? "" : " " + field.unit) +
                   " is outside " + field.range_text());
      }
      return value;
    }
    case FieldType::kChoice: {
      const auto* text = std::get_if<std::string>(&value);
      if (text == nullptr) {
        throw fail("expected one of " + join_choices(field.choices) + ", got " +
                   format_field_value(value));
      }
      for (const std::string& choice : field.choices) {
        if (same_ignoring_case(choice, *text)) return choice;
      }
      throw fail("unknown value '" + *text + "' (expected " + join_choices(field.choices) + ")");
    }
    case FieldType::kText: {
      const auto* text = std::get_if<std::string>(&value);
      if (text == nullptr) throw fail("expected a name, got " + format_field_value(value));
      if (text->empty()) throw fail("is empty");
      if (text->size() > field.max_items) {
        throw fail("has " + std::to_string(text->size()) + " characters, more than " +
                   std::to_string(field.max_items));
      }
      for (const char c : *text) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '/' || c == '.' || c == '-';
        if (!ok) {
          throw fail("'" + *text + "' has the character '" + std::string(1, c) +
                     "' (allowed: A-Z a-z 0-9 _ / . -)");
        }
      }
      return value;
    }
    case FieldType::kTuples: {
      const auto* tuples = std::get_if<RealTuples>(&value);
      if (tuples == nullptr) {
        throw fail("expected tuples " + field.syntax + ", got " + format_field_value(value));
      }
      if (field.max_items > 0 && tuples->size() > field.max_items) {
        throw fail(std::to_string(tuples->size()) + " given, at most " +
                   std::to_string(field.max_items) + " allowed");
      }
      for (std::size_t i = 0; i < tuples->size(); ++i) {
        const std::vector<double>& t = (*tuples)[i];
        const std::string which = tuples->size() == 1 ? "" : "#" + std::to_string(i + 1) + ": ";
        if (t.size() != static_cast<std::size_t>(field.arity)) {
          throw fail(which + "expected " + std::to_string(field.arity) + " numbers " +
                     field.syntax + ", got " + std::to_string(t.size()));
        }
        for (const double x : t) {
          if (!std::isfinite(x))
            throw fail(which + "expected finite numbers, got " + shortest_text(x));
        }
        if (field.check_tuple) {
          const std::string problem = field.check_tuple(t);
          if (!problem.empty()) throw fail(which + problem);
        }
      }
      return value;
    }
  }
  return value;
}

FieldValue parse_field_text(const RequestField& field, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  switch (field.type) {
    case FieldType::kInteger: {
      const long long parsed = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE) {
        throw FieldError(field.name, "expected an integer, got '" + text + "'");
      }
      return check_field_value(field, static_cast<std::int64_t>(parsed));
    }
    case FieldType::kReal: {
      const double parsed = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(parsed)) {
        throw FieldError(field.name, "expected a finite number, got '" + text + "'");
      }
      return check_field_value(field, parsed);
    }
    case FieldType::kChoice:
    case FieldType::kText:
      return check_field_value(field, text);
    case FieldType::kTuples: {
      std::vector<double> tuple;
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = text.find(',', start);
        const std::string part = text.substr(start, comma - start);
        errno = 0;
        const double parsed = std::strtod(part.c_str(), &end);
        if (part.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(parsed)) {
          throw FieldError(field.name, "expected " + field.syntax + " (" +
                                           std::to_string(field.arity) +
                                           " numbers separated by commas), got '" + text + "'");
        }
        tuple.push_back(parsed);
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      return check_field_value(field, RealTuples{tuple});
    }
  }
  return text;
}

void set_field(PlanParameters& parameters, const RequestField& field, FieldValue value) {
  field.set(parameters, check_field_value(field, std::move(value)));
}

std::string format_field_value(const FieldValue& value) {
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return std::to_string(*integer);
  if (const auto* text = std::get_if<std::string>(&value)) return *text;
  if (const auto* tuples = std::get_if<RealTuples>(&value)) {
    if (tuples->empty()) return "none";
    std::string out;
    for (const auto& t : *tuples) {
      if (!out.empty()) out += ";";
      for (std::size_t i = 0; i < t.size(); ++i) out += (i ? "," : "") + shortest_text(t[i]);
    }
    return out;
  }
  return shortest_text(std::get<double>(value));
}

double metres_per_unit(LengthUnit unit) { return unit == LengthUnit::kMillimetre ? 1e-3 : 1.0; }

std::string to_string(LengthUnit unit) {
  return std::string(kLengthUnitNames[static_cast<std::size_t>(unit)]);
}

void validate_plan_parameters(const PlanParameters& parameters) {
  for (const RequestField& field : request_fields())
    check_field_value(field, field.get(parameters));
  const HandConstraints& hand = parameters.hand;
  if (hand.max_span > 0.0 && hand.min_separation > hand.max_span) {
    throw FieldError("min_separation", shortest_text(hand.min_separation) + " is above max_span " +
                                           shortest_text(hand.max_span) +
                                           ": no two contacts could keep both");
  }
  try {
    check_size_options(parameters.scale, parameters.fit_size);
    validate_measure_parameters(parameters.measures, parameters.contact_model,
                                parameters.search.fingers);
  } catch (const std::invalid_argument& error) {  // "FIELD: DETAIL"
    const std::string what = error.what();
    const auto colon = what.find(": ");
    throw FieldError(what.substr(0, colon), what.substr(colon + 2));
  }
}

}  // namespace graspga
