// The DDS client: submit goals to graspga-server, stream feedback, cancel, get results; and the
// observer behind `graspga monitor`. Every wait releases the GIL.

#include <pybind11/stl.h>

#include <map>
#include <nlohmann/json.hpp>

#include "bindings.h"
#include "graspga_client.h"
#include "io/run_json.h"
#include "numpy_eigen.h"
#include "observer.h"
#include "protocol/action_topics.h"

namespace graspga::python {

namespace {

using namespace std::chrono_literals;
using client::Client;
using client::GoalHandle;
using dds::status_name;

std::chrono::milliseconds millis(double seconds) {
  if (!(seconds >= 0.0)) throw std::invalid_argument("timeout must be >= 0 seconds");
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

py::dict grasp_dict(const ::graspga_interfaces::msg::dds_::Grasp_& grasp) {
  const GraspRecord record = dds::from_wire_grasp(grasp);
  py::dict out;
  py::tuple indices(record.indices.size());
  for (std::size_t i = 0; i < record.indices.size(); ++i) indices[i] = record.indices[i];
  out["indices"] = indices;
  out["contacts"] = to_array(std::vector<double>(grasp.contacts().begin(), grasp.contacts().end()));
  out["normals"] = to_array(std::vector<double>(grasp.normals().begin(), grasp.normals().end()));
  out["epsilon"] = record.epsilon;
  const Eigen::Quaterniond& q = record.pose.orientation;
  py::dict pose;
  pose["position"] =
      py::make_tuple(record.pose.position.x(), record.pose.position.y(), record.pose.position.z());
  pose["orientation"] = py::make_tuple(q.x(), q.y(), q.z(), q.w());
  out["pose"] = pose;
  return out;
}

py::dict feedback_dict(const client::Feedback& f) {
  py::dict out;
  out["generation"] = f.generation();
  out["evaluations"] = f.evaluations();
  out["best_epsilon"] = f.best_epsilon();
  out["mean_fitness"] = f.mean_fitness();
  out["unique_force_closure"] = f.unique_force_closure();
  out["elapsed_s"] = f.elapsed_s();
  out["best_grasp"] = grasp_dict(f.best_grasp());
  return out;
}

py::dict cancel_dict(const client::CancelOutcome& outcome) {
  py::dict out;
  out["return_code"] = outcome.return_code;
  py::list ids;
  for (const auto& id : outcome.goals_canceling) ids.append(dds::to_string(id));
  out["goals_canceling"] = ids;
  return out;
}

/// A server's advertised state: id, host, pid, workers, max_queued, accepting, incarnation,
/// running and queued goal ids, and the epochs it holds them at.
py::dict server_dict(const ::graspga_interfaces::msg::dds_::ServerState_& state) {
  py::dict out;
  out["id"] = dds::to_string(state.server_id().uuid());
  out["host"] = state.host();
  out["pid"] = state.pid();
  out["workers"] = state.workers();
  out["max_queued"] = state.max_queued();
  out["accepting"] = state.accepting();
  out["incarnation"] = state.incarnation();
  py::list running, queued;
  py::dict epochs;
  for (const auto* claims : {&state.running(), &state.queued()}) {
    for (const auto& claim : *claims) {
      const std::string id = dds::to_string(claim.goal_id().uuid());
      (claims == &state.running() ? running : queued).append(id);
      epochs[id.c_str()] = claim.epoch();
    }
  }
  out["running"] = running;
  out["queued"] = queued;
  out["epochs"] = epochs;
  return out;
}

py::list server_list(const std::vector<::graspga_interfaces::msg::dds_::ServerState_>& states) {
  py::list out;
  for (const auto& state : states) out.append(server_dict(state));
  return out;
}

/// The result as a dict; `record` is the graspga.run/1 JSON text (complete when the goal is
/// known).
py::dict result_dict(const client::ResultMessage& result, const dds::GoalSummary* goal) {
  py::dict out;
  out["goal_id"] = dds::to_string(result.goal_id().uuid());
  out["status"] = static_cast<int>(result.status());
  out["status_name"] = status_name(result.status());
  out["server_id"] = dds::to_string(result.server_id().uuid());
  out["message"] = result.result().message();
  out["unique_force_closure"] = result.result().unique_force_closure();
  out["best_epsilon"] =
      result.result().grasps().empty() ? 0.0 : result.result().grasps().front().epsilon();
  // An attached goal's record carries what the result holds; its object and request fields are
  // not known to this client (empty name, no points, default fields): record_complete says so.
  const dds::GoalSummary unknown;
  out["record"] = py::str(
      run_to_json(dds::run_record_from_result(goal == nullptr ? unknown : *goal, result.result(),
                                              result.status() == dds::kStatusCanceled))
          .dump());
  out["record_complete"] = goal != nullptr;
  const auto& normals = result.result().estimated_normals();
  out["estimated_normals"] = normals.empty() ? py::none() : py::object(to_array(normals));
  return out;
}

/// A goal handle that stays safe after its client is closed (then every call raises).
struct PyGoal {
  std::weak_ptr<Client> client;
  std::shared_ptr<GoalHandle> handle;
  std::optional<dds::GoalSummary> goal;  ///< What was sent (absent for attached goals).

  std::shared_ptr<Client> lock() const {
    auto alive = client.lock();
    if (!alive) throw std::runtime_error("the graspga client of this goal is closed");
    return alive;
  }
};

struct PyClient {
  std::shared_ptr<Client> client;
  Client& get() const {
    if (!client) throw std::runtime_error("the graspga client is closed");
    return *client;
  }
};

client::Goal make_wire_goal(const py::object& positions, const py::object& normals,
                            const std::string& name, const std::string& source, const py::dict& o) {
  // numpy's memory straight into the goal's arrays: one copy of a 10^6-point object, not two.
  return dds::make_goal(name, source, to_flat(positions, "positions"), to_flat(normals, "normals"),
                        parameters_from_options(o, kUseService, "goal"));
}

/// The goal's wire fields by name, as sent (unchecked).
py::dict goal_parameters(const client::Goal& goal) {
  py::dict out;
  for (const auto& [field, value] : dds::goal_field_values(goal)) {
    out[field->name.c_str()] = field_to_python(value);
  }
  return out;
}

/// The observer, and what it needs to give a result its record: the summaries of the goals it
/// saw submitted, until their results come.
struct PyObserver {
  std::unique_ptr<client::Observer> observer;
  std::map<dds::Uuid, dds::GoalSummary> goals;
};

}  // namespace

void bind_client(py::module_& m) {
  m.def("default_domain_id", &dds::default_domain_id, "ROS_DOMAIN_ID if set, else 0.");
  m.def("parse_domain_id", &dds::parse_domain_id, py::arg("text"),
        "A domain id (0..232) from text; ValueError naming the value otherwise.");
  m.attr("DEFAULT_ACTION_NAME") = dds::kDefaultActionName;

  py::class_<PyGoal>(m, "GoalHandle", "A goal submitted to (or attached on) a graspga server.")
      .def_property_readonly("id", [](const PyGoal& g) { return dds::to_string(g.handle->id()); })
      .def(
          "wait_accepted",
          [](const PyGoal& g, double timeout) {
            auto keep = g.lock();
            client::Acceptance a;
            {
              py::gil_scoped_release release;
              a = g.handle->wait_accepted(millis(timeout));
            }
            return a == client::Acceptance::kAccepted   ? "accepted"
                   : a == client::Acceptance::kRejected ? "rejected"
                                                        : "pending";
          },
          py::arg("timeout"), "'accepted', 'rejected' or 'pending' (no answer within the timeout).")
      .def_property_readonly(
          "parameters",
          [](const PyGoal& g) -> py::object {
            if (!g.goal) return py::none();
            py::dict out;
            for (const RequestField& field : request_fields()) {
              if (!field.wire.empty()) {
                out[field.name.c_str()] = field_to_python(field.get(g.goal->parameters));
              }
            }
            return out;
          },
          "The request fields the goal carries, by name, as sent (None for an attached goal).")
      .def_property_readonly("rejection_reason",
                             [](const PyGoal& g) { return g.handle->rejection_reason(); })
      .def_property_readonly("status",
                             [](const PyGoal& g) { return static_cast<int>(g.handle->status()); })
      .def_property_readonly(
          "server_id", [](const PyGoal& g) { return dds::to_string(g.handle->server_id()); },
          "The id of the server that accepted the goal (zeros until then).")
      .def_property_readonly(
          "failovers",
          [](const PyGoal& g) {
            py::list out;
            for (const auto& f : g.handle->failovers()) {
              py::dict item;
              item["from"] = dds::to_string(f.from);
              item["to"] = dds::to_string(f.to);
              item["lost_after_s"] = f.lost_after_s;
              out.append(item);
            }
            return out;
          },
          "Each move of the goal to another server after its server was lost: from, to, "
          "lost_after_s.")
      .def(
          "next_feedback",
          [](const PyGoal& g, double timeout) -> py::object {
            auto keep = g.lock();
            std::optional<client::Feedback> f;
            {
              py::gil_scoped_release release;
              f = g.handle->next_feedback(millis(timeout));
            }
            return f ? py::object(feedback_dict(*f)) : py::none();
          },
          py::arg("timeout"), "The next feedback dict, or None within the timeout.")
      .def(
          "wait_result",
          [](const PyGoal& g, double timeout) -> py::object {
            auto keep = g.lock();
            std::optional<client::ResultMessage> r;
            {
              py::gil_scoped_release release;
              r = g.handle->wait_result(millis(timeout));
            }
            return r ? py::object(result_dict(*r, g.goal ? &*g.goal : nullptr)) : py::none();
          },
          py::arg("timeout"),
          "The result dict (status, status_name, message, record, estimated_normals) or None.")
      .def(
          "cancel",
          [](const PyGoal& g, double timeout) {
            auto keep = g.lock();
            client::CancelOutcome outcome;
            {
              py::gil_scoped_release release;
              outcome = g.handle->cancel(millis(timeout));
            }
            return cancel_dict(outcome);
          },
          py::arg("timeout") = 5.0,
          "Asks the server to cancel; returns its reply (return_code -1: none).");

  py::class_<PyClient>(m, "Client", "A DDS participant talking to graspga-server.")
      .def(py::init([](int domain, const std::string& action_name, const std::string& profile,
                       const std::string& security) {
             py::gil_scoped_release release;
             return PyClient{std::make_shared<Client>(domain, action_name, profile, security)};
           }),
           py::arg("domain"), py::arg("action_name") = dds::kDefaultActionName,
           py::arg("profile") = "", py::arg("security") = "",
           "security: a DDS-Security directory (docs/security.md); empty: unsecured.")
      .def(
          "wait_for_server",
          [](const PyClient& c, double timeout) {
            Client& client = c.get();
            py::gil_scoped_release release;
            return client.wait_for_server(millis(timeout));
          },
          py::arg("timeout"))
      .def(
          "set_server_grace",
          [](const PyClient& c, double seconds) { c.get().set_server_grace(millis(seconds)); },
          py::arg("seconds"),
          "How long waits go on with every server lost before they raise ServerLost (10 s).")
      .def_property_readonly(
          "servers", [](const PyClient& c) { return server_list(c.get().servers()); },
          "Every live server's advertised state.")
      .def(
          "submit",
          [](const PyClient& c, const py::object& positions, const py::object& normals,
             const std::string& name, const std::string& source, const py::object& goal_id,
             const py::object& result_timeout, const py::kwargs& options) {
            Client& client = c.get();
            client::Goal wire = make_wire_goal(positions, normals, name, source, options);
            PyGoal goal{c.client, nullptr, dds::summarize_goal(wire)};
            std::optional<dds::Uuid> id;
            if (!goal_id.is_none()) id = dds::parse_uuid(py::str(goal_id));
            std::optional<double> timeout;
            if (!result_timeout.is_none()) {
              timeout = result_timeout.cast<double>();
              if (!(*timeout >= 0.0))
                throw std::invalid_argument("result_timeout must be >= 0 seconds (0: no limit)");
            }
            {
              py::gil_scoped_release release;
              goal.handle = client.submit(std::move(wire), id, true, timeout);
            }
            return goal;
          },
          py::arg("positions"), py::arg("normals") = py::none(), py::arg("name") = "object",
          py::arg("source") = "python", py::arg("goal_id") = py::none(),
          py::arg("result_timeout") = py::none(),
          R"(Publishes a goal. Options: the request fields that travel (graspga.schema(), by name or
alias). normals=None asks the server to estimate them. result_timeout: seconds for the whole goal
(None: its time limit + 60, or 3600; 0: no limit); past it, waits raise ResultTimeout.)")
      .def(
          "attach",
          [](const PyClient& c, const std::string& goal_id) {
            return PyGoal{c.client, c.get().attach(dds::parse_uuid(goal_id)), std::nullopt};
          },
          py::arg("goal_id"))
      .def(
          "cancel_all",
          [](const PyClient& c, double timeout) {
            Client& client = c.get();
            client::CancelOutcome outcome;
            {
              py::gil_scoped_release release;
              outcome = client.cancel_all(millis(timeout));
            }
            return cancel_dict(outcome);
          },
          py::arg("timeout") = 5.0)
      .def(
          "close",
          [](PyClient& c) {
            std::shared_ptr<Client> last = std::move(c.client);
            py::gil_scoped_release release;  // DDS threads may wait for the GIL in callbacks
            last.reset();
          },
          "Deletes the DDS entities now (goal handles of this client then raise).");

  py::class_<PyObserver>(m, "Observer", "Reads every goal event, status, feedback and result.")
      .def(py::init([](int domain, const std::string& action_name, const std::string& profile,
                       const std::string& security) {
             py::gil_scoped_release release;
             return PyObserver{
                 std::make_unique<client::Observer>(domain, action_name, profile, security), {}};
           }),
           py::arg("domain"), py::arg("action_name") = dds::kDefaultActionName,
           py::arg("profile") = "", py::arg("security") = "",
           "security: a DDS-Security directory; topics its permissions deny are not read.")
      .def_property_readonly(
          "readable_topics", [](const PyObserver& o) { return o.observer->readable_topics(); },
          "The DDS topics this observer reads (when secured: those its permissions allow).")
      .def_property_readonly("server_available",
                             [](const PyObserver& o) { return o.observer->server_available(); })
      .def_property_readonly(
          "servers", [](const PyObserver& o) { return server_list(o.observer->servers()); },
          "Every live server's advertised state.")
      .def(
          "next",
          [](PyObserver& self, double timeout) -> py::object {
            std::optional<client::ObservedEvent> event;
            {
              py::gil_scoped_release release;
              event = self.observer->next(millis(timeout));
            }
            if (!event) return py::none();
            py::dict out;
            std::visit(
                [&](const auto& message) {
                  using T = std::decay_t<decltype(message)>;
                  if constexpr (std::is_same_v<T, client::ObservedEvent::GoalRequest>) {
                    const auto& goal = message.goal();
                    out["kind"] = "goal";
                    out["goal_id"] = dds::to_string(message.goal_id().uuid());
                    out["name"] = goal.target().name();
                    out["source"] = goal.target().source();
                    out["positions"] = to_array(goal.target().positions());
                    out["normals"] = goal.target().normals().empty()
                                         ? py::object(py::none())
                                         : py::object(to_array(goal.target().normals()));
                    out["parameters"] = goal_parameters(goal);
                    try {
                      self.goals[message.goal_id().uuid()] = dds::summarize_goal(goal);
                    } catch (const FieldError&) {
                      // the server rejects it: no result will need its record
                    }
                  } else if constexpr (std::is_same_v<T, client::ObservedEvent::Event>) {
                    out["kind"] = "goal_event";
                    out["goal_id"] = dds::to_string(message.goal_id().uuid());
                    out["accepted"] = message.accepted();
                    out["reason"] = message.reason();
                    out["server_id"] = dds::to_string(message.server_id().uuid());
                  } else if constexpr (std::is_same_v<T, client::ObservedEvent::Status>) {
                    out["kind"] = "status";
                    py::list statuses;
                    for (const auto& s : message.status_list()) {
                      statuses.append(py::make_tuple(dds::to_string(s.goal_info().goal_id().uuid()),
                                                     status_name(s.status())));
                    }
                    out["statuses"] = statuses;
                  } else if constexpr (std::is_same_v<T, client::ObservedEvent::FeedbackMessage>) {
                    out["kind"] = "feedback";
                    out["goal_id"] = dds::to_string(message.goal_id().uuid());
                    out["feedback"] = feedback_dict(message.feedback());
                  } else if constexpr (std::is_same_v<T, client::ObservedEvent::ServerChange>) {
                    out["kind"] = "server";
                    out["alive"] = message.alive;
                    out["server"] = server_dict(message.state);
                  } else {
                    out["kind"] = "result";
                    const auto summary = self.goals.find(message.goal_id().uuid());
                    out["result"] = result_dict(
                        message, summary == self.goals.end() ? nullptr : &summary->second);
                    if (summary != self.goals.end()) self.goals.erase(summary);
                  }
                },
                event->message);
            return out;
          },
          py::arg("timeout"),
          "The next event dict (kind: goal, goal_event, status, feedback, result, server) or None. "
          "A "
          "result's record is there when the goal was seen submitted.");
}

}  // namespace graspga::python
