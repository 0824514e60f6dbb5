// Collision checks of a placed hand: exact point distances to primitives, FCL for shape pairs.
#include "hand/fitting/hand_collision.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace graspga::hand {
namespace {

/// Signed distance to the 2-D or 3-D slab box of half-sizes `half` at the origin.
template <int N>
double box_distance(const Eigen::Matrix<double, N, 1>& q, const Eigen::Matrix<double, N, 1>& half) {
  const Eigen::Matrix<double, N, 1> d = q.cwiseAbs() - half;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

std::shared_ptr<fcl::CollisionGeometryd> fcl_shape(const CollisionShape& shape) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case CollisionShape::Kind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(shape.size.x(), shape.size.y());
    case CollisionShape::Kind::kConvex: {
      auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
      for (Eigen::Index v = 0; v < shape.hull.vertices.cols(); ++v) {
        vertices->push_back(shape.hull.vertices.col(v));
      }
      auto faces = std::make_shared<std::vector<int>>();  // FCL's: count, then the indices
      for (Eigen::Index f = 0; f < shape.hull.faces.cols(); ++f) {
        faces->insert(faces->end(),
                      {3, shape.hull.faces(0, f), shape.hull.faces(1, f), shape.hull.faces(2, f)});
      }
      return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(shape.hull.faces.cols()),
                                            faces);
    }
    case CollisionShape::Kind::kSphere:
      break;
  }
  return std::make_shared<fcl::Sphered>(shape.size.x());
}

/// The radius of a sphere about the shape's origin that holds the shape.
double bounding_radius(const CollisionShape& shape) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return 0.5 * shape.size.norm();
    case CollisionShape::Kind::kCylinder:
      return std::hypot(shape.size.x(), 0.5 * shape.size.y());
    case CollisionShape::Kind::kConvex:
      return shape.hull.vertices.colwise().norm().maxCoeff();
    case CollisionShape::Kind::kSphere:
      break;
  }
  return shape.size.x();
}

}  // namespace

double signed_distance(const CollisionShape& shape, const Eigen::Vector3d& point) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return box_distance<3>(point, 0.5 * shape.size);
    case CollisionShape::Kind::kCylinder:
      return box_distance<2>(Eigen::Vector2d(std::hypot(point.x(), point.y()), point.z()),
                             Eigen::Vector2d(shape.size.x(), 0.5 * shape.size.y()));
    case CollisionShape::Kind::kConvex:
      // The farthest face plane: inside, minus the distance to the nearest face (exact, the
      // polytope being convex); outside, the distance to that plane, a lower bound.
      return (shape.plane_normals.transpose() * point - shape.plane_offsets).maxCoeff();
    case CollisionShape::Kind::kSphere:
      break;
  }
  return point.norm() - shape.size.x();
}

ChunkedPoints::ChunkedPoints(const Eigen::Matrix3Xd& points) {
  const Eigen::Index n = points.cols();
  points_.resize(3, n);
  const Eigen::Index chunks = (n + kChunk - 1) / kChunk;
  lower_.resize(3, chunks);
  upper_.resize(3, chunks);
  if (n == 0) return;
  // Morton codes of the points quantised to 2^10 cells an axis of their bounding box.
  const Eigen::Vector3d low = points.rowwise().minCoeff();
  const Eigen::Vector3d extent = (points.rowwise().maxCoeff() - low).cwiseMax(1e-12);
  std::vector<std::pair<std::uint32_t, Eigen::Index>> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint32_t code = 0;
    const Eigen::Vector3d cell = (points.col(i) - low).cwiseQuotient(extent) * 1023.0;
    for (int bit = 9; bit >= 0; --bit) {
      for (int axis = 0; axis < 3; ++axis) {
        code = (code << 1) | ((static_cast<std::uint32_t>(cell[axis]) >> bit) & 1u);
      }
    }
    order[static_cast<std::size_t>(i)] = {code, i};
  }
  std::sort(order.begin(), order.end());
  for (Eigen::Index i = 0; i < n; ++i)
    points_.col(i) = points.col(order[static_cast<std::size_t>(i)].second);
  for (Eigen::Index c = 0; c < chunks; ++c) {
    const auto block = points_.middleCols(begin(c), end(c) - begin(c));
    lower_.col(c) = block.rowwise().minCoeff();
    upper_.col(c) = block.rowwise().maxCoeff();
  }
  const Eigen::Index groups = (chunks + kGroup - 1) / kGroup;
  groups_lower_.resize(3, groups);
  groups_upper_.resize(3, groups);
  for (Eigen::Index g = 0; g < groups; ++g) {
    const Eigen::Index count = std::min(chunks, (g + 1) * kGroup) - g * kGroup;
    groups_lower_.col(g) = lower_.middleCols(g * kGroup, count).rowwise().minCoeff();
    groups_upper_.col(g) = upper_.middleCols(g * kGroup, count).rowwise().maxCoeff();
  }
}

struct HandCollision::Placed {
  const CollisionShape* shape;
  int link;
  int finger;
  double radius;
  Eigen::Isometry3d pose;  // shape frame in the object's frame
  std::unique_ptr<fcl::CollisionObjectd> object;
};

struct HandCollision::Region {
  std::string name;
  std::unique_ptr<fcl::CollisionObjectd> object;
};

HandCollision::HandCollision(const HandModel& model, const HandConstraints& scene) : model_(model) {
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const HandLink& link = model.links()[l];
    for (const CollisionShape& shape : link.shapes) {
      shapes_.push_back({&shape, static_cast<int>(l), link.finger, bounding_radius(shape),
                         Eigen::Isometry3d::Identity(),
                         std::make_unique<fcl::CollisionObjectd>(fcl_shape(shape))});
    }
  }
  for (std::size_t i = 0; i < scene.excluded_halfspaces.size(); ++i) {
    // Excluded: n . p > d, the solid half-space -n . p <= -d that FCL's Halfspace(-n, -d) is.
    const ExcludedHalfspace& h = scene.excluded_halfspaces[i];
    const double length = h.normal.norm();
    auto solid = std::make_shared<fcl::Halfspaced>(-h.normal / length, -h.offset / length);
    regions_.push_back({"excluded half-space " + std::to_string(i),
                        std::make_unique<fcl::CollisionObjectd>(solid)});
  }
  for (std::size_t i = 0; i < scene.excluded_boxes.size(); ++i) {
    const ExcludedBox& b = scene.excluded_boxes[i];
    const Eigen::Vector3d size = (b.max - b.min).cwiseMax(1e-12);
    auto box = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = 0.5 * (b.min + b.max);
    regions_.push_back(
        {"excluded box " + std::to_string(i), std::make_unique<fcl::CollisionObjectd>(box, pose)});
  }
}

HandCollision::~HandCollision() = default;

void HandCollision::place(const Eigen::Isometry3d& palm,
                          const std::vector<Eigen::Isometry3d>& frames) {
  for (Placed& placed : shapes_) {
    placed.pose = palm * frames[static_cast<std::size_t>(placed.link)] * placed.shape->origin;
    placed.object->setTransform(placed.pose);
    placed.object->computeAABB();
  }
}

double HandCollision::clearance(const ChunkedPoints& object, std::string* link) const {
  double least = std::numeric_limits<double>::infinity();
  const Eigen::Matrix3Xd& points = object.points();
  for (const Placed& placed : shapes_) {
    const Eigen::Vector3d centre = placed.pose.translation();
    const Eigen::Matrix3d to_shape = placed.pose.linear().transpose();
    // The bounding sphere bounds the distance from below: boxes and points it puts past
    // `least` cannot lower it.
    object.visit_near(
        centre, [&] { return least + placed.radius; },
        [&](Eigen::Index i) {
          const Eigen::Vector3d offset = points.col(i) - centre;
          if (offset.norm() - placed.radius >= least) return false;
          const double distance = signed_distance(*placed.shape, to_shape * offset);
          if (distance < least) {
            least = distance;
            if (link) *link = model_.links()[static_cast<std::size_t>(placed.link)].name;
          }
          return false;
        });
  }
  return least;
}

bool HandCollision::penetrated(const ChunkedPoints& object, double depth, std::string* link,
                               double* found) const {
  const Eigen::Matrix3Xd& points = object.points();
  for (const Placed& placed : shapes_) {
    // A point deeper than `depth` is within radius - depth of the shape's origin.
    const double reach = placed.radius - depth;
    if (reach <= 0.0) continue;
    const Eigen::Vector3d centre = placed.pose.translation();
    const Eigen::Matrix3d to_shape = placed.pose.linear().transpose();
    const bool hit = object.visit_near(
        centre, [reach] { return reach; },
        [&](Eigen::Index i) {
          const Eigen::Vector3d offset = points.col(i) - centre;
          if (offset.squaredNorm() >= reach * reach) return false;
          const double distance = signed_distance(*placed.shape, to_shape * offset);
          if (distance >= -depth) return false;
          if (link) *link = model_.links()[static_cast<std::size_t>(placed.link)].name;
          if (found) *found = -distance;
          return true;
        });
    if (hit) return true;
  }
  return false;
}

void HandCollision::penetrations(const ChunkedPoints& object,
                                 std::vector<Penetration>& found) const {
  found.clear();
  constexpr double kStep = 1e-7;  // metres: the central differences of the gradient
  const Eigen::Matrix3Xd& points = object.points();
  for (const Placed& placed : shapes_) {
    const Eigen::Vector3d centre = placed.pose.translation();
    const Eigen::Matrix3d to_shape = placed.pose.linear().transpose();
    object.visit_near(
        centre, [&] { return placed.radius; },
        [&](Eigen::Index i) {
          const Eigen::Vector3d offset = points.col(i) - centre;
          if (offset.squaredNorm() >= placed.radius * placed.radius) return false;
          const Eigen::Vector3d local = to_shape * offset;
          const double distance = signed_distance(*placed.shape, local);
          if (distance >= 0.0) return false;
          Eigen::Vector3d gradient;
          for (int axis = 0; axis < 3; ++axis) {
            const Eigen::Vector3d step = Eigen::Vector3d::Unit(axis) * kStep;
            gradient[axis] = (signed_distance(*placed.shape, local + step) -
                              signed_distance(*placed.shape, local - step)) /
                             (2.0 * kStep);
          }
          found.push_back({placed.link, points.col(i), placed.pose.linear() * gradient, distance});
          return false;
        });
  }
}

std::string HandCollision::finger_collision() const {
  const fcl::CollisionRequestd request;
  for (std::size_t a = 0; a < shapes_.size(); ++a) {
    for (std::size_t b = a + 1; b < shapes_.size(); ++b) {
      if (shapes_[a].finger < 0 || shapes_[b].finger < 0 ||
          shapes_[a].finger == shapes_[b].finger) {
        continue;
      }
      const double reach = shapes_[a].radius + shapes_[b].radius;
      if ((shapes_[a].pose.translation() - shapes_[b].pose.translation()).squaredNorm() >
          reach * reach) {
        continue;
      }
      fcl::CollisionResultd result;
      if (fcl::collide(shapes_[a].object.get(), shapes_[b].object.get(), request, result) > 0) {
        return model_.links()[static_cast<std::size_t>(shapes_[a].link)].name + " and " +
               model_.links()[static_cast<std::size_t>(shapes_[b].link)].name;
      }
    }
  }
  return "";
}

std::string HandCollision::scene_collision(double tolerance) const {
  fcl::CollisionRequestd request;
  request.enable_contact = true;
  request.num_max_contacts = 8;
  for (const Region& region : regions_) {
    for (const Placed& placed : shapes_) {
      fcl::CollisionResultd result;
      if (fcl::collide(placed.object.get(), region.object.get(), request, result) == 0) continue;
      double depth = 0.0;
      for (std::size_t c = 0; c < result.numContacts(); ++c) {
        depth = std::max(depth, result.getContact(c).penetration_depth);
      }
      if (depth > tolerance) {
        return model_.links()[static_cast<std::size_t>(placed.link)].name + " enters " +
               region.name;
      }
    }
  }
  return "";
}

}  // namespace graspga::hand
