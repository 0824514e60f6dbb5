#pragma once
/// @file
/// The hand's collision checks at a configuration (docs/hands.md, "The accept rule"): object
/// points inside links (exact signed distances to boxes, cylinders and spheres), links of
/// different fingers against each other, and links against excluded half-spaces and boxes of the
/// scene (both with FCL).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "core/search/hand_constraints.h"
#include "hand/model/hand_model.h"

namespace graspga::hand {

/// Signed distance from `point` (in the shape's frame) to the shape: below 0 inside. Exact for
/// boxes, cylinders and spheres; for a convex hull exact inside and a lower bound outside (the
/// distance to its farthest face plane).
double signed_distance(const CollisionShape& shape, const Eigen::Vector3d& point);

/// An object's points in chunks of neighbours (in Morton order) with each chunk's bounding box,
/// so that a shape is tested only against the points of the chunks its bounding sphere reaches.
class ChunkedPoints {
 public:
  static constexpr Eigen::Index kChunk = 16;  ///< Points a chunk.
  static constexpr Eigen::Index kGroup = 8;   ///< Chunks a group, tested before its chunks.
  explicit ChunkedPoints(const Eigen::Matrix3Xd& points);

  /// Calls visit(i) for the points i (in order) of every chunk whose box is nearer to `p`
  /// than reach(), asked anew before each group and chunk (it may shrink as points are
  /// visited); stops when visit returns true. @return whether a visit stopped it.
  template <typename Reach, typename Visit>
  bool visit_near(const Eigen::Vector3d& p, const Reach& reach, const Visit& visit) const {
    for (Eigen::Index g = 0; g < groups_lower_.cols(); ++g) {
      const double group_reach = reach();
      if (box_distance(groups_lower_.col(g), groups_upper_.col(g), p) >= group_reach * group_reach)
        continue;
      const Eigen::Index last = std::min(chunks(), (g + 1) * kGroup);
      for (Eigen::Index c = g * kGroup; c < last; ++c) {
        const double chunk_reach = reach();
        if (squared_distance(c, p) >= chunk_reach * chunk_reach) continue;
        for (Eigen::Index i = begin(c); i < end(c); ++i) {
          if (visit(i)) return true;
        }
      }
    }
    return false;
  }

  const Eigen::Matrix3Xd& points() const { return points_; }  ///< Reordered by chunk.
  Eigen::Index chunks() const { return lower_.cols(); }
  /// The squared distance from `p` to chunk c's bounding box (0 inside it).
  double squared_distance(Eigen::Index c, const Eigen::Vector3d& p) const {
    return box_distance(lower_.col(c), upper_.col(c), p);
  }
  /// Chunk c's points: columns [begin(c), end(c)) of points().
  Eigen::Index begin(Eigen::Index c) const { return c * kChunk; }
  Eigen::Index end(Eigen::Index c) const { return std::min(points_.cols(), (c + 1) * kChunk); }

 private:
  template <typename Lower, typename Upper>
  static double box_distance(const Lower& lower, const Upper& upper, const Eigen::Vector3d& p) {
    return (lower - p).cwiseMax(p - upper).cwiseMax(0.0).squaredNorm();
  }

  Eigen::Matrix3Xd points_;
  Eigen::Matrix3Xd lower_, upper_;                ///< Each chunk's box.
  Eigen::Matrix3Xd groups_lower_, groups_upper_;  ///< Each group's box.
};

/// A hand's shapes placed in the object's frame, checked against the object and the scene.
class HandCollision {
 public:
  /// @param scene  its excluded half-spaces and boxes, in metres in the object's frame.
  HandCollision(const HandModel& model, const HandConstraints& scene);
  ~HandCollision();
  HandCollision(const HandCollision&) = delete;
  HandCollision& operator=(const HandCollision&) = delete;

  /// Places every shape: `frames` as HandKinematics::link_frames() gives them, `palm` the
  /// palm's pose in the object's frame.
  void place(const Eigen::Isometry3d& palm, const std::vector<Eigen::Isometry3d>& frames);

  /// The least signed distance of any placed shape to the points (metres), and the shape's link
  /// in `link` when asked; +infinity without points.
  double clearance(const ChunkedPoints& points, std::string* link = nullptr) const;

  /// Whether a point lies deeper than `depth` inside a placed shape: the first such point's
  /// depth in `found` and its link in `link`, when asked.
  bool penetrated(const ChunkedPoints& points, double depth, std::string* link = nullptr,
                  double* found = nullptr) const;

  /// An object point inside a placed shape.
  struct Penetration {
    int link = 0;             ///< Index in the model's links().
    Eigen::Vector3d point;    ///< The object point, object frame.
    Eigen::Vector3d outward;  ///< The distance's gradient at the point, object frame.
    double distance = 0.0;    ///< Signed distance, below 0.
  };
  /// Every (shape, point) pair with the point inside the shape.
  void penetrations(const ChunkedPoints& points, std::vector<Penetration>& found) const;

  /// The first pair of links of different fingers that touch, "index_link_3 and middle_link_3",
  /// or empty.
  std::string finger_collision() const;

  /// The first link that enters an excluded region deeper than `tolerance` (metres),
  /// "palm enters excluded half-space 0", or empty.
  std::string scene_collision(double tolerance) const;

 private:
  struct Placed;
  const HandModel& model_;
  std::vector<Placed> shapes_;
  struct Region;
  std::vector<Region> regions_;
};

}  // namespace graspga::hand
