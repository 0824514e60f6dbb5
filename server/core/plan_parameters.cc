#include "core/plan_parameters.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <type_traits>

namespace graspga {
namespace {

/// Builds one row of the table; bind() attaches the member it reads and writes.
class Row {
 public:
  Row(std::string name, std::string help) {
    field_.name = std::move(name);
    field_.help = std::move(help);
  }
  Row& wire(std::string path) {
    field_.wire = std::move(path);
    return *this;
  }
  Row& integer(std::int64_t default_value, std::int64_t min, std::int64_t max) {
    field_.type = FieldType::kInteger;
    field_.default_value = default_value;
    field_.min = min;
    field_.max = max;
    return *this;
  }
  Row& real(double default_value, double min, double max, bool min_open = false,
            bool max_open = false) {
    field_.type = FieldType::kReal;
    field_.default_value = default_value;
    field_.min = min;
    field_.max = max;
    field_.min_open = min_open;
    field_.max_open = max_open;
    return *this;
  }
  template <std::size_t N>
  Row& choice(const std::array<std::string_view, N>& names, std::string_view default_value) {
    field_.type = FieldType::kChoice;
    field_.choices.assign(names.begin(), names.end());
    field_.default_value = std::string(default_value);
    return *this;
  }
  Row& unit(std::string unit) {
    field_.unit = std::move(unit);
    return *this;
  }
  Row& alias(std::string alias) {
    field_.aliases.push_back(std::move(alias));
    return *this;
  }
  Row& only(unsigned use) {
    field_.use = use;
    return *this;
  }

  /// `member` maps a (const or not) PlanParameters to the member: an arithmetic one for
  /// integers and reals, an enumeration spelled by `choices` (in enumerator order) for choices.
  template <typename Member>
  RequestField bind(Member member) {
    const std::vector<std::string> choices = field_.choices;
    field_.get = [member, choices](const PlanParameters& p) -> FieldValue {
      using T = std::decay_t<decltype(member(p))>;
      if constexpr (std::is_enum_v<T>) {
        return choices.at(static_cast<std::size_t>(member(p)));
      } else if constexpr (std::is_floating_point_v<T>) {
        return static_cast<double>(member(p));
      } else {
        return static_cast<std::int64_t>(member(p));
      }
    };
    field_.set = [member, choices](PlanParameters& p, const FieldValue& value) {
      using T = std::decay_t<decltype(member(p))>;
      if constexpr (std::is_enum_v<T>) {
        const std::string& name = std::get<std::string>(value);
        for (std::size_t i = 0; i < choices.size(); ++i) {
          if (choices[i] == name) member(p) = static_cast<T>(i);
        }
      } else if constexpr (std::is_floating_point_v<T>) {
        member(p) = static_cast<T>(std::get<double>(value));
      } else {
        member(p) = static_cast<T>(std::get<std::int64_t>(value));
      }
    };
    return field_;
  }

 private:
  RequestField field_;
};

constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();

// The table. Names are chosen once: they are the record's keys, the database's columns, the
// Python and HTTP keys, and (with '-' for '_') the command-line flags.
std::vector<RequestField> make_table() {
  std::vector<RequestField> fields;
  auto add = [&](RequestField field) { fields.push_back(std::move(field)); };

  add(Row("method",
          "search: the paper's genetic algorithm, random search at the same budget, or explore, "
          "graspga's search for many distinct grasps (docs/search.md)")
          .wire("search.method")
          .choice(kSearchMethodNames, "ga")
          .bind([](auto& p) -> auto& { return p.search.method; }));
  add(Row("seed", "seed of the object's sampling and of the search")
          .wire("search.seed")
          .integer(1, 0, kMaxSeed)
          .bind([](auto& p) -> auto& { return p.search.seed; }));
  add(Row("population", "individuals per generation (random search: grasps per block)")
          .wire("search.population")
          .integer(100, 2, 1'000'000)
          .bind([](auto& p) -> auto& { return p.search.population; }));
  add(Row("generations", "generations after the initial population")
          .wire("search.generations")
          .integer(100, 1, 1'000'000)
          .bind([](auto& p) -> auto& { return p.search.generations; }));
  add(Row("crossover_probability", "one-point crossover probability")
          .wire("search.crossover_probability")
          .real(0.9, 0.0, 1.0)
          .alias("crossover")
          .bind([](auto& p) -> auto& { return p.search.crossover_probability; }));
  add(Row("mutation_probability", "flip mutation probability")
          .wire("search.mutation_probability")
          .real(0.48, 0.0, 1.0)
          .alias("mutation")
          .bind([](auto& p) -> auto& { return p.search.mutation_probability; }));
  add(Row("selection",
          "parent selection: GAlib's rank selector (the paper's), rank-proportional, or binary "
          "tournament")
          .wire("search.selection")
          .choice(kSelectionSchemeNames, "paper")
          .bind([](auto& p) -> auto& { return p.search.selection; }));
  add(Row("mutation_scheme",
          "GAlib's flip mutator (ceil(4 P) genes) or each gene with the mutation probability")
          .wire("search.mutation_scheme")
          .choice(kMutationSchemeNames, "galib")
          .bind([](auto& p) -> auto& { return p.search.mutation; }));
  add(Row("friction_half_angle_deg", "friction cone half-angle; mu = tan of it")
          .wire("contact_model.friction_half_angle_deg")
          .real(10.0, 0.0, 90.0, true, true)
          .unit("deg")
          .alias("half_angle")
          .bind([](auto& p) -> auto& { return p.contact_model.friction_half_angle_deg; }));
  add(Row("cone_edges", "pyramid edges per contact (the paper's pyramid has 4)")
          .wire("contact_model.cone_edges")
          .integer(8, 3, 64)
          .bind([](auto& p) -> auto& { return p.contact_model.cone_edges; }));
  add(Row("metric", "Ferrari-Canny wrench set: sum (L1) or each (Linf) of the normal forces <= 1")
          .wire("contact_model.metric")
          .choice(kQualityMetricNames, "L1")
          .bind([](auto& p) -> auto& { return p.contact_model.metric; }));
  add(Row("top_k", "best distinct force-closure grasps reported")
          .wire("search.top_k")
          .integer(20, 0, 1'000'000)
          .bind([](auto& p) -> auto& { return p.top_k; }));
  add(Row("feedback_every", "feedback every N generations (the last always)")
          .wire("search.feedback_every")
          .integer(1, 1, 1'000'000)
          .only(kUseService)
          .bind([](auto& p) -> auto& { return p.feedback_every; }));
  add(Row("time_limit_s", "the server stops the search after this long (status aborted); 0: none")
          .wire("search.time_limit_s")
          .real(0.0, 0.0, 1e9)
          .unit("s")
          .alias("time_limit")
          .only(kUseService)
          .bind([](auto& p) -> auto& { return p.time_limit_s; }));
  add(Row("points", "surface samples drawn from a mesh or built-in object (not point files)")
          .integer(1200, 4, 100'000'000)
          .only(kUseOffline | kUseService | kUseSampling)
          .bind([](auto& p) -> auto& { return p.points; }));
  add(Row("threads", "evaluation threads, 0: every core; the results do not change")
          .integer(0, 0, 1024)
          .only(kUseOffline)
          .bind([](auto& p) -> auto& { return p.search.threads; }));
  add(Row("evaluator", "exact fast evaluator, or the Qhull reference")
          .choice(kEvaluatorKindNames, "fast")
          .only(kUseOffline)
          .bind([](auto& p) -> auto& { return p.evaluator; }));
  return fields;
}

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
  return std::string(min_open ? "(" : "[") + format_field_value(min) + ", " +
         format_field_value(max) + (max_open ? ")" : "]");
}

FieldError::FieldError(std::string field, std::string detail)
    : std::invalid_argument(field + ": " + detail),
      field_(std::move(field)),
      detail_(std::move(detail)) {}

const std::vector<RequestField>& request_fields() {
  static const std::vector<RequestField> table = make_table();
  return table;
}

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
      return check_field_value(field, text);
  }
  return text;
}

void set_field(PlanParameters& parameters, const RequestField& field, FieldValue value) {
  field.set(parameters, check_field_value(field, std::move(value)));
}

std::string format_field_value(const FieldValue& value) {
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return std::to_string(*integer);
  if (const auto* text = std::get_if<std::string>(&value)) return *text;
  const double real = std::get<double>(value);
  char buffer[32];
  if (real == std::floor(real) && std::abs(real) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", real);  // 10, not 1e+01
    return buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, real);
    if (std::strtod(buffer, nullptr) == real) break;
  }
  return buffer;
}

void validate_plan_parameters(const PlanParameters& parameters) {
  for (const RequestField& field : request_fields())
    check_field_value(field, field.get(parameters));
}

}  // namespace graspga
