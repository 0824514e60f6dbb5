#pragma once
/// @file
/// Every parameter of a planning request, and the one table that describes them: name, wire
/// field, type, default, range or choices, unit and help (docs/run-schema.md, "Request fields").
/// graspga-offline, graspga-request, the server's goal conversion, the Python front, the graspga
/// CLI, the HTTP API and the viewer's run form all name, default and validate the parameters
/// from request_fields(); adding a parameter is one row there plus its member here (and, if it
/// travels, one member in idl/graspga.idl).

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/quality/contact_model.h"
#include "core/quality/evaluator_factory.h"
#include "core/quality/grasp_measures.h"
#include "core/search/hand_constraints.h"
#include "core/search/search_types.h"

namespace graspga {

/// The length unit of an object's coordinates (and of every length in a request about it).
enum class LengthUnit { kMetre, kMillimetre };

/// Names of the units, in enumerator order.
inline constexpr std::array<std::string_view, 2> kLengthUnitNames = {"m", "mm"};

/// Metres per unit: 1 or 0.001.
double metres_per_unit(LengthUnit unit);

/// "m" / "mm".
std::string to_string(LengthUnit unit);

/// What one planning request asks for, besides the object itself. Default-constructed, every
/// member holds its field's default from request_fields().
struct PlanParameters {
  PlanParameters();

  ContactModel contact_model;
  SearchParameters search;
  HandConstraints hand;             ///< Limits of the hand and the scene (hand_constraints.h).
  std::string frame_id = "object";  ///< The frame the object's points are given in.
  LengthUnit unit = LengthUnit::kMetre;
  EvaluatorKind evaluator = EvaluatorKind::kFast;  ///< Local to graspga-offline / plan_offline.
  std::int64_t points = 1200;  ///< Surface samples a client draws from a mesh or built-in object.
  std::int64_t top_k = 20;     ///< Best distinct force-closure grasps reported.
  MeasureParameters measures;  ///< Quality measures of the reported grasps, and their order.
  std::int64_t feedback_every = 1;  ///< Feedback every N generations (the last always).
  double time_limit_s = 0.0;        ///< 0: none; else the server stops the search after this long.
  /// The robot hand fitted to the best grasps (docs/hands.md): a bundled hand's name or a hand
  /// description file; "none": contacts only.
  std::string hand_name = "none";
  std::int64_t hand_candidates = 300;  ///< Best distinct grasps the hand is tried on, in order;
                                       ///< 0 (a ROS 2 client's default): 300.
  double scale = 1.0;                  ///< Factor on the object's coordinates as loaded.
  double fit_size = 0.0;  ///< > 0: the object is scaled so that its bounding-box diagonal is this.
};

/// The kind of a field's values.
enum class FieldType {
  kInteger,  ///< Held as std::int64_t.
  kReal,     ///< Held as a finite double.
  kChoice,   ///< Held as the canonical spelling of one of `choices`.
  kText,     ///< Held as a string of at most `max_items` characters of a frame id's alphabet.
  kTuples,   ///< Held as RealTuples: tuples of `arity` finite reals, at most `max_items` of
             ///< them (0: any number); a flag gives one tuple and may be repeated.
};

/// "integer", "real", "choice", "text", "tuples".
std::string to_string(FieldType type);

/// A kTuples field's value: each tuple has the field's arity.
using RealTuples = std::vector<std::vector<double>>;

/// A field's value.
using FieldValue = std::variant<std::int64_t, double, std::string, RealTuples>;

/// Where a field is taken (bits of RequestField::use).
enum FieldUse : unsigned {
  kUseOffline = 1u,   ///< graspga-offline and Python's plan_offline.
  kUseService = 2u,   ///< Planning on a server: graspga-request, graspga plan, HTTP API, viewer.
  kUseSampling = 4u,  ///< How a client draws points from an object; APIs that take the points
                      ///< as arrays do not take it.
};

/// One parameter of a planning request.
struct RequestField {
  std::string name;  ///< The one name: record key, database column, Python and HTTP key;
                     ///< the command-line flag is --name with '_' as '-'.
  std::string wire;  ///< Member of PlanGrasps_Goal_ as "group.member"; empty if not sent.
  FieldType type = FieldType::kInteger;
  FieldValue default_value;
  FieldValue min, max;  ///< Bounds of integers and reals (inclusive unless open).
  bool min_open = false, max_open = false;
  std::vector<std::string> choices;  ///< kChoice: canonical spellings, matched ignoring case.
  std::string unit;                  ///< "deg", "s", or empty.
  std::string help;
  std::vector<std::string> aliases;  ///< Older spellings still accepted (flags and keys).
  unsigned use = kUseOffline | kUseService;
  int arity = 0;              ///< kTuples: reals per tuple.
  std::size_t max_items = 0;  ///< kTuples: most tuples (0: any); kText: most characters.
  std::string syntax;         ///< kTuples: one tuple as a flag takes it, "NX,NY,NZ,D".
  /// kTuples: what is wrong with one tuple of the right arity and finite reals, or empty.
  std::function<std::string(const std::vector<double>&)> check_tuple;

  std::function<FieldValue(const PlanParameters&)> get;
  std::function<void(PlanParameters&, const FieldValue&)> set;

  /// The command-line flag, "--" + name with '_' as '-'.
  std::string flag() const;
  /// "[2, 1000000]", "(0, 90)", "ga, random or explore", "NX,NY,NZ,D, repeatable".
  std::string range_text() const;
};

/// A value a field does not accept; what() is "NAME: DETAIL".
class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, std::string detail);
  const std::string& field() const { return field_; }
  /// The message without the field's name, for callers that name it their own way (a flag).
  const std::string& detail() const { return detail_; }

 private:
  std::string field_;
  std::string detail_;
};

/// The table, in the order fields are listed (help, schema, forms).
const std::vector<RequestField>& request_fields();

/// The field of that name or alias (a leading "--" and '-' for '_' are accepted too), or
/// nullptr.
const RequestField* find_request_field(std::string_view name);

/// The value checked against the field, choices in their canonical spelling.
/// @throws FieldError for a value of the wrong kind, a non-finite real, a value outside the
///         range or an unknown choice.
FieldValue check_field_value(const RequestField& field, FieldValue value);

/// Parses command-line text as the field's value and checks it; for kTuples, one tuple
/// ("0,0,-1,0.1"), returned as a value of one tuple.
/// @throws FieldError "NAME: expected an integer, got 'TEXT'" and the like.
FieldValue parse_field_text(const RequestField& field, const std::string& text);

/// Sets a checked value. @throws FieldError as check_field_value().
void set_field(PlanParameters& parameters, const RequestField& field, FieldValue value);

/// Shortest text that reads back to the same value ("0.9", "100", "ga"); tuples as
/// "0,0,-1,0.1;1,2,3,4", none as "none".
std::string format_field_value(const FieldValue& value);

/// Checks every field of `parameters` (e.g. after a caller set members directly), and the
/// limits fields set together (min_separation above max_span).
/// @throws FieldError for the first field out of its range.
void validate_plan_parameters(const PlanParameters& parameters);

}  // namespace graspga
