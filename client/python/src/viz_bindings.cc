// A recorded run as its viz topics' ROS 2 messages (viz/viz_recording.h): what graspga's MCAP
// export writes (graspga/mcap.py).

#include <pybind11/stl.h>

#include "bindings.h"
#include "io/run_json.h"
#include "numpy_eigen.h"
#include "viz/viz_recording.h"

namespace graspga::python {

void bind_viz(py::module_& m) {
  m.def(
      "recorded_run_messages",
      [](const std::string& record_json, const py::object& positions, const py::object& normals,
         const std::string& goal, std::int64_t start_ns, const std::string& action_name) {
        const RunRecord record = run_from_json(record_json, "run record");
        PointSet points;
        points.positions = to_matrix(positions, "positions");
        if (!normals.is_none()) points.normals = to_matrix(normals, "normals");
        if (points.normals.size() && points.normals.cols() != points.positions.cols())
          throw std::invalid_argument("normals: " + std::to_string(points.normals.cols()) +
                                      " for " + std::to_string(points.positions.cols()) +
                                      " positions");
        std::vector<viz::VizMessage> messages;
        {
          py::gil_scoped_release release;
          messages = viz::recorded_run_messages(record, points, goal, start_ns, action_name);
        }
        py::list out;
        for (const viz::VizMessage& message : messages) {
          out.append(py::make_tuple(
              message.topic, message.type, message.log_time_ns,
              py::bytes(reinterpret_cast<const char*>(message.cdr.data()), message.cdr.size())));
        }
        return out;
      },
      py::arg("record_json"), py::arg("positions"), py::arg("normals"), py::arg("goal"),
      py::arg("start_ns"), py::arg("action_name") = "graspga/plan_grasps",
      R"(The viz topics' messages of a graspga.run/1 record on its points (N x 3 positions and
normals, or None): (topic, type, log_time_ns, cdr bytes) in log-time order. Raises ValueError
naming the record's problem.)");
  m.def("viz_types", &viz::viz_types, "The ROS 2 types of the viz topics.");
  m.def("ros2msg_schema", &viz::ros2msg_schema, py::arg("type"),
        "The ros2msg schema text of a viz type, its dependencies appended as rosbag2 writes them.");
}

}  // namespace graspga::python
