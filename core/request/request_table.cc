// The request-field table: every field a request may carry, its type, default, range, help
// and the PlanParameters member it sets (docs/run-schema.md is generated from it).
#include <limits>
#include <string>
#include <vector>

#include "core/common/number_text.h"
#include "core/request/plan_parameters.h"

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
  Row& text(std::string default_value, std::size_t max_length) {
    field_.type = FieldType::kText;
    field_.default_value = std::move(default_value);
    field_.max_items = max_length;
    return *this;
  }
  /// Tuples of `arity` reals, written "syntax" on a command line; none by default.
  Row& tuples(int arity, std::string syntax, std::size_t max_items,
              std::function<std::string(const std::vector<double>&)> check) {
    field_.type = FieldType::kTuples;
    field_.default_value = RealTuples{};
    field_.arity = arity;
    field_.syntax = std::move(syntax);
    field_.max_items = max_items;
    field_.check_tuple = std::move(check);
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
      } else if constexpr (std::is_same_v<T, std::string>) {
        return member(p);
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
      } else if constexpr (std::is_same_v<T, std::string>) {
        member(p) = std::get<std::string>(value);
      } else if constexpr (std::is_floating_point_v<T>) {
        member(p) = static_cast<T>(std::get<double>(value));
      } else {
        member(p) = static_cast<T>(std::get<std::int64_t>(value));
      }
    };
    return field_;
  }

  /// A kTuples field's accessors: `get` turns the members into tuples, `set` tuples into them.
  RequestField bind_tuples(std::function<RealTuples(const PlanParameters&)> get,
                           std::function<void(PlanParameters&, const RealTuples&)> set) {
    field_.get = [get](const PlanParameters& p) -> FieldValue { return get(p); };
    field_.set = [set](PlanParameters& p, const FieldValue& value) {
      set(p, std::get<RealTuples>(value));
    };
    return field_;
  }

 private:
  RequestField field_;
};

constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();
constexpr double kMaxLength = 1e9;
constexpr std::size_t kMaxRegions = 64;

/// Checks of one tuple: a direction that is not zero, a box with its corners in order, an
/// approach angle in (0, 180].
std::string nonzero_direction(const std::vector<double>& t, const char* what) {
  return t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0 ? std::string(what) + " is zero" : "";
}

std::string ordered_box(const std::vector<double>& t) {
  for (int axis = 0; axis < 3; ++axis) {
    if (t[static_cast<std::size_t>(axis)] > t[static_cast<std::size_t>(axis + 3)]) {
      const char name = "xyz"[axis];
      return std::string(1, name) + "0 = " + shortest_text(t[static_cast<std::size_t>(axis)]) +
             " is above " + name + "1 = " + shortest_text(t[static_cast<std::size_t>(axis + 3)]);
    }
  }
  return "";
}

std::string approach_cone(const std::vector<double>& t) {
  std::string problem = nonzero_direction(t, "the direction DX,DY,DZ");
  if (problem.empty() && !(t[3] > 0.0 && t[3] <= 180.0)) {
    problem = "the angle " + shortest_text(t[3]) + " deg is outside (0, 180]";
  }
  return problem;
}

RealTuples halfspace_tuples(const PlanParameters& p) {
  RealTuples tuples;
  for (const auto& h : p.hand.excluded_halfspaces) {
    tuples.push_back({h.normal.x(), h.normal.y(), h.normal.z(), h.offset});
  }
  return tuples;
}

void set_halfspaces(PlanParameters& p, const RealTuples& tuples) {
  p.hand.excluded_halfspaces.clear();
  for (const auto& t : tuples) {
    p.hand.excluded_halfspaces.push_back({Eigen::Vector3d(t[0], t[1], t[2]), t[3]});
  }
}

RealTuples box_tuples(const PlanParameters& p) {
  RealTuples tuples;
  for (const auto& b : p.hand.excluded_boxes) {
    tuples.push_back({b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()});
  }
  return tuples;
}

void set_boxes(PlanParameters& p, const RealTuples& tuples) {
  p.hand.excluded_boxes.clear();
  for (const auto& t : tuples) {
    p.hand.excluded_boxes.push_back(
        {Eigen::Vector3d(t[0], t[1], t[2]), Eigen::Vector3d(t[3], t[4], t[5])});
  }
}

RealTuples approach_tuples(const PlanParameters& p) {
  if (!p.hand.approach) return {};
  const ApproachCone& a = *p.hand.approach;
  return {{a.direction.x(), a.direction.y(), a.direction.z(), a.max_angle_deg}};
}

void set_approach(PlanParameters& p, const RealTuples& tuples) {
  p.hand.approach.reset();
  if (!tuples.empty()) {
    const auto& t = tuples.front();
    p.hand.approach = ApproachCone{Eigen::Vector3d(t[0], t[1], t[2]), t[3]};
  }
}

// The table. Names are chosen once: they are the record's keys, the database's columns, the
// Python and HTTP keys, and (with '-' for '_') the command-line flags.
std::vector<RequestField> make_table() {
  std::vector<RequestField> fields;
  auto add = [&](RequestField field) { fields.push_back(std::move(field)); };

  add(Row("method",
          "search: the paper's genetic algorithm, random search at the same budget, explore "
          "(graspga's search for many distinct grasps) or climb (hill climbing for the best "
          "grasp; docs/search.md)")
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
  add(Row("fingers", "fingers of the hand: contacts per grasp (the paper's hand has 4)")
          .wire("hand.fingers")
          .integer(kDefaultFingers, kMinFingers, kMaxFingers)
          .bind([](auto& p) -> auto& { return p.search.fingers; }));
  add(Row("max_span", "largest distance between two contacts, in the object's unit; 0: no limit")
          .wire("hand.max_span")
          .real(0.0, 0.0, kMaxLength)
          .bind([](auto& p) -> auto& { return p.hand.max_span; }));
  add(Row("min_separation",
          "smallest distance between two contacts, in the object's unit; 0: no limit")
          .wire("hand.min_separation")
          .real(0.0, 0.0, kMaxLength)
          .bind([](auto& p) -> auto& { return p.hand.min_separation; }));
  add(Row("exclude_halfspace",
          "no contact at the points p with (NX,NY,NZ) . p > D, e.g. a table at height z0 is "
          "0,0,-1,-z0")
          .wire("hand.exclude_halfspace")
          .tuples(4, "NX,NY,NZ,D", kMaxRegions,
                  [](const std::vector<double>& t) {
                    return nonzero_direction(t, "the normal NX,NY,NZ");
                  })
          .bind_tuples(halfspace_tuples, set_halfspaces));
  add(Row("exclude_box", "no contact at the points inside the box [X0,X1] x [Y0,Y1] x [Z0,Z1]")
          .wire("hand.exclude_box")
          .tuples(6, "X0,Y0,Z0,X1,Y1,Z1", kMaxRegions, ordered_box)
          .bind_tuples(box_tuples, set_boxes));
  add(Row("approach",
          "contacts only where the inward normal is within DEG of the direction DX,DY,DZ")
          .wire("hand.approach")
          .tuples(4, "DX,DY,DZ,DEG", 1, approach_cone)
          .bind_tuples(approach_tuples, set_approach));
  add(Row("top_k", "best distinct force-closure grasps reported")
          .wire("search.top_k")
          .integer(20, 0, 1'000'000)
          .bind([](auto& p) -> auto& { return p.top_k; }));
  add(Row("volume_quality",
          "compute each reported grasp's wrench-space volume (GraspIt!'s volume quality)")
          .wire("search.volume_quality")
          .choice(kToggleNames, "off")
          .bind([](auto& p) -> auto& { return p.measures.volume; }));
  add(Row("robust_samples",
          "robust epsilon: samples of each reported grasp with its contacts moved to points "
          "within robust_radius (mean and 10th percentile); 0: none")
          .wire("search.robust_samples")
          .integer(0, 0, 100'000)
          .bind([](auto& p) -> auto& { return p.measures.robust_samples; }));
  add(Row("robust_radius",
          "robust epsilon: how far a contact may move, in the object's unit (> 0 with samples)")
          .wire("search.robust_radius")
          .real(0.0, 0.0, kMaxLength)
          .bind([](auto& p) -> auto& { return p.measures.robust_radius; }));
  add(Row("sort_by", "order of the reported grasps: by epsilon, volume or a robust figure")
          .wire("search.sort_by")
          .choice(kGraspSortKeyNames, "epsilon")
          .bind([](auto& p) -> auto& { return p.measures.sort_by; }));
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
  add(Row("frame_id", "the frame the object's points are given in (reported with every pose)")
          .wire("frame.frame_id")
          .text("object", 256)
          .bind([](auto& p) -> auto& { return p.frame_id; }));
  add(Row("unit", "length unit of the object's coordinates and of every length above")
          .wire("frame.unit")
          .choice(kLengthUnitNames, "m")
          .bind([](auto& p) -> auto& { return p.unit; }));
  add(Row("points", "surface samples drawn from a mesh or built-in object (not point files)")
          .integer(1200, 4, 100'000'000)
          .only(kUseOffline | kUseService | kUseSampling)
          .bind([](auto& p) -> auto& { return p.points; }));
  add(Row("hand",
          "robot hand fitted to the best grasps: allegro4, barrett3 or a hand description "
          "FILE.yaml (docs/hands.md; a server takes bundled hands only); none: contacts only")
          .wire("hand.hand_model")
          .text("none", 256)
          .bind([](auto& p) -> auto& { return p.hand_name; }));
  add(Row("hand_candidates",
          "best distinct force-closure grasps the hand is tried on, in order (0: 300); the top_k "
          "that fit are reported")
          .wire("hand.hand_candidates")
          .integer(300, 0, 1'000'000)
          .bind([](auto& p) -> auto& { return p.hand_candidates; }));
  add(Row("scale", "factor on the object's coordinates as loaded (not point arrays)")
          .real(1.0, 0.0, kMaxLength, true)
          .only(kUseOffline | kUseService | kUseSampling)
          .bind([](auto& p) -> auto& { return p.scale; }));
  add(Row("fit_size",
          "scale the object so that its bounding-box diagonal is this long, in the object's "
          "unit; 0: keep its size (not point arrays)")
          .real(0.0, 0.0, kMaxLength)
          .only(kUseOffline | kUseService | kUseSampling)
          .bind([](auto& p) -> auto& { return p.fit_size; }));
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

}  // namespace

const std::vector<RequestField>& request_fields() {
  static const std::vector<RequestField> table = make_table();
  return table;
}

}  // namespace graspga
