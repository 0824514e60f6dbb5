#pragma once
// numpy (N, 3) float64 arrays <-> the core's 3 x N column-major Eigen matrices (the same memory
// layout: x0 y0 z0 x1 y1 z1 ...).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspga::python {

namespace py = pybind11;
using PointArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// An (N, 3) float64 array of `object` (a view when it is one already), or nullopt for None
/// or an empty array.
/// @throws std::invalid_argument naming `what` if the shape is not (N, 3).
inline std::optional<PointArray> point_array(const py::object& object, const std::string& what) {
  if (object.is_none()) return std::nullopt;
  PointArray array = PointArray::ensure(object);
  if (!array) throw std::invalid_argument(what + " must be an array of numbers");
  if (array.size() == 0) return std::nullopt;
  if (array.ndim() != 2 || array.shape(1) != 3) {
    throw std::invalid_argument(what + " must have shape (N, 3), got " +
                                (array.ndim() == 2 ? "(" + std::to_string(array.shape(0)) + ", " +
                                                         std::to_string(array.shape(1)) + ")"
                                                   : std::to_string(array.ndim()) + " dimensions"));
  }
  return array;
}

/// An (N, 3) array as a 3 x N matrix (copied). An empty array or None gives 3 x 0.
/// @throws std::invalid_argument naming `what` if the shape is not (N, 3).
inline Eigen::Matrix3Xd to_matrix(const py::object& object, const std::string& what) {
  const auto array = point_array(object, what);
  if (!array) return Eigen::Matrix3Xd(3, 0);
  return Eigen::Map<const Eigen::Matrix3Xd>(array->data(), 3, array->shape(0));
}

/// An (N, 3) array as its flat x y z numbers (copied once). An empty array or None gives none.
/// @throws std::invalid_argument as to_matrix().
inline std::vector<double> to_flat(const py::object& object, const std::string& what) {
  const auto array = point_array(object, what);
  if (!array) return {};
  return std::vector<double>(array->data(), array->data() + array->size());
}

/// A 3 x N matrix as a new (N, 3) array.
inline PointArray to_array(const Eigen::Matrix3Xd& matrix) {
  PointArray array({static_cast<py::ssize_t>(matrix.cols()), py::ssize_t{3}});
  std::copy(matrix.data(), matrix.data() + matrix.size(), array.mutable_data());
  return array;
}

/// A flat x y z sequence as a new (N, 3) array.
inline PointArray to_array(const std::vector<double>& flat) {
  PointArray array({static_cast<py::ssize_t>(flat.size() / 3), py::ssize_t{3}});
  std::copy(flat.begin(), flat.end(), array.mutable_data());
  return array;
}

}  // namespace graspga::python
