// Hand fitting: finger assignments ranked by rigid alignment, then a bounded Levenberg-Marquardt
// over the palm pose and the joints, then the accept rule.
#include "hand/fitting/hand_fitting.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace graspga::hand {
namespace {

constexpr double kHandScale = 0.05;    // metres: a finger's reach, to weigh turns against shifts
constexpr double kConverged = 1e-10;   // metres: a tip error below this ends the iterations
constexpr double kRotationStep = 0.6;  // radians between the starts about the opposition axis
constexpr int kStallWindow = 10;       // iterations over which a stalled solve is recognised
constexpr double kStallShare = 0.01;   // the share of the cost such a window must at least take

HandConstraints scene_in_metres(HandConstraints scene, double metres_per_unit) {
  for (ExcludedHalfspace& h : scene.excluded_halfspaces) h.offset *= metres_per_unit;
  for (ExcludedBox& b : scene.excluded_boxes) {
    b.min *= metres_per_unit;
    b.max *= metres_per_unit;
  }
  return scene;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f mm", metres * 1e3);
  return text;
}

}  // namespace

Eigen::Isometry3d rigid_alignment(const std::vector<Eigen::Vector3d>& from,
                                  const std::vector<Eigen::Vector3d>& to) {
  Eigen::Vector3d mean_from = Eigen::Vector3d::Zero(), mean_to = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mean_from += from[i];
    mean_to += to[i];
  }
  mean_from /= static_cast<double>(from.size());
  mean_to /= static_cast<double>(to.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    covariance += (to[i] - mean_to) * (from[i] - mean_from).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) sign(2, 2) = -1.0;
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = svd.matrixU() * sign * svd.matrixV().transpose();
  result.translation() = mean_to - result.linear() * mean_from;
  return result;
}

HandFitter::HandFitter(const HandModel& model, const Eigen::Matrix3Xd& object_points,
                       FitSettings settings)
    : model_(model),
      kinematics_(model),
      collision_(model, scene_in_metres(settings.scene, settings.metres_per_unit)),
      points_m_(object_points * settings.metres_per_unit),
      settings_(std::move(settings)) {
  const Eigen::VectorXd middle = model.middle_pose();
  for (std::size_t f = 0; f < model.fingers().size(); ++f) {
    canonical_tips_.push_back(kinematics_.tip_in_palm(static_cast<int>(f), middle));
  }
}

std::vector<Eigen::Vector3d> HandFitter::tips(const HandState& state) {
  std::vector<Eigen::Vector3d> result;
  for (std::size_t f = 0; f < model_.fingers().size(); ++f) {
    result.push_back(state.palm * kinematics_.tip_in_palm(static_cast<int>(f), state.joints));
  }
  return result;
}

double HandFitter::cost(const std::vector<Eigen::Vector3d>& targets, const HandState& state) {
  double sum = 0.0;
  for (std::size_t f = 0; f < model_.fingers().size(); ++f) {
    const Eigen::Vector3d tip =
        state.palm * kinematics_.tip_in_palm(static_cast<int>(f), state.joints);
    sum += (tip - targets[f]).squaredNorm();
  }
  return sum;
}

void HandFitter::hold_limits(const HandState& state, const Eigen::VectorXd& residual,
                             Eigen::MatrixXd& jacobian) const {
  // Joints held at a limit that the gradient presses them against are left out of the step
  // (an active set), so the others converge instead of being clamped back each time.
  const Eigen::VectorXd gradient = jacobian.transpose() * residual;
  for (std::size_t j = 0; j < model_.joints().size(); ++j) {
    const HandJoint& joint = model_.joints()[j];
    const auto c = static_cast<Eigen::Index>(6 + j);
    const double q = state.joints[static_cast<Eigen::Index>(j)];
    if ((q <= joint.lower && gradient[c] > 0.0) || (q >= joint.upper && gradient[c] < 0.0)) {
      jacobian.col(c).setZero();
    }
  }
}

template <typename Objective>
std::optional<HandState> HandFitter::damped_step(const HandState& state,
                                                 const Eigen::MatrixXd& jacobian,
                                                 const Eigen::VectorXd& residual, double& damping,
                                                 double& current, const Objective& objective) {
  const auto joints = static_cast<Eigen::Index>(model_.joints().size());
  Eigen::VectorXd weights = Eigen::VectorXd::Constant(6 + joints, kHandScale * kHandScale);
  weights.head<3>().setOnes();
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
  const Eigen::VectorXd gradient = jacobian.transpose() * residual;
  while (damping < 1e10) {
    Eigen::MatrixXd damped = normal;
    damped.diagonal() += damping * weights;
    const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
    HandState trial = state;
    trial.palm.translation() += step.head<3>();
    const Eigen::Vector3d turn = step.segment<3>(3);
    if (turn.norm() > 0.0) {
      trial.palm.linear() =
          (Eigen::AngleAxisd(turn.norm(), turn.normalized()) * trial.palm.linear()).eval();
    }
    trial.joints = model_.clamp(trial.joints + step.tail(joints));
    const double trial_cost = objective(trial);
    if (trial_cost < current) {
      current = trial_cost;
      damping = std::max(damping * 0.3, 1e-12);
      return trial;
    }
    damping *= 5.0;
  }
  return std::nullopt;
}

double HandFitter::tip_rows(const std::vector<Eigen::Vector3d>& targets, const HandState& state,
                            Eigen::VectorXd& residual, Eigen::MatrixXd& jacobian) {
  double worst = 0.0;
  const Eigen::Matrix3d& turn = state.palm.linear();
  for (std::size_t f = 0; f < model_.fingers().size(); ++f) {
    const auto row = static_cast<Eigen::Index>(3 * f);
    const Eigen::Vector3d in_palm =
        kinematics_.tip_in_palm(static_cast<int>(f), state.joints, &finger_jacobian_);
    const Eigen::Vector3d turned = turn * in_palm;
    const Eigen::Vector3d error = turned + state.palm.translation() - targets[f];
    worst = std::max(worst, error.norm());
    residual.segment<3>(row) = error;
    jacobian.block<3, 3>(row, 0).setIdentity();
    jacobian.block<3, 3>(row, 3) = -skew(turned);
    const Finger& finger = model_.fingers()[f];
    for (std::size_t j = 0; j < finger.joints.size(); ++j) {
      jacobian.block<3, 1>(row, 6 + finger.joints[j]) =
          turn * finger_jacobian_.col(static_cast<Eigen::Index>(j));
    }
  }
  return worst;
}

HandState HandFitter::solve(const std::vector<Eigen::Vector3d>& targets, HandState state,
                            double* largest_error) {
  const auto fingers = static_cast<Eigen::Index>(model_.fingers().size());
  const auto joints = static_cast<Eigen::Index>(model_.joints().size());
  const Eigen::Index unknowns = 6 + joints;
  state.joints = model_.clamp(state.joints);
  Eigen::VectorXd residual(3 * fingers);
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(3 * fingers, unknowns);
  double damping = 1e-3;
  double current = cost(targets, state);
  double checkpoint = current;
  for (int iteration = 0; iteration < settings_.max_iterations; ++iteration) {
    ++iterations_;
    jacobian.setZero();
    const double worst = tip_rows(targets, state, residual, jacobian);
    if (worst < kConverged) break;
    // Stalled above the tolerance (a target out of reach): 10 iterations that took less than
    // 1 % of the cost end the solve. Converging solves lose far more than that.
    if (iteration % kStallWindow == kStallWindow - 1) {
      if (worst > settings_.tip_tolerance && checkpoint - current < kStallShare * checkpoint) break;
      checkpoint = current;
    }
    hold_limits(state, residual, jacobian);
    std::optional<HandState> next =
        damped_step(state, jacobian, residual, damping, current,
                    [this, &targets](const HandState& trial) { return cost(targets, trial); });
    if (!next) break;
    state = std::move(*next);
  }
  if (largest_error) {
    double worst = 0.0;
    const std::vector<Eigen::Vector3d> at = tips(state);
    for (std::size_t f = 0; f < at.size(); ++f)
      worst = std::max(worst, (at[f] - targets[f]).norm());
    *largest_error = worst;
  }
  return state;
}

double HandFitter::separation_cost(const std::vector<Eigen::Vector3d>& targets,
                                   const HandState& state) {
  kinematics_.link_frames(state.joints, frames_);
  collision_.place(state.palm, frames_);
  collision_.penetrations(points_m_, penetrations_);
  double sum = cost(targets, state);
  for (const auto& p : penetrations_) sum += p.distance * p.distance;
  return sum;
}

HandState HandFitter::separate(const std::vector<Eigen::Vector3d>& targets, HandState state) {
  const auto fingers = static_cast<Eigen::Index>(model_.fingers().size());
  const auto joints = static_cast<Eigen::Index>(model_.joints().size());
  double damping = 1e-3;
  double current = separation_cost(targets, state);
  Eigen::Matrix<double, 6, Eigen::Dynamic> segment_jacobian;
  for (int iteration = 0; iteration < settings_.separation_iterations && !penetrations_.empty();
       ++iteration) {
    ++iterations_;
    // separation_cost() left the state's frames and penetrations in frames_, penetrations_.
    const std::vector<HandCollision::Penetration> inside = penetrations_;
    const std::vector<Eigen::Isometry3d> frames = frames_;
    const Eigen::Index rows = 3 * fingers + static_cast<Eigen::Index>(inside.size());
    Eigen::VectorXd residual(rows);
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(rows, 6 + joints);
    const Eigen::Matrix3d& turn = state.palm.linear();
    tip_rows(targets, state, residual, jacobian);
    // A point at depth d inside a link: residual d. Moving the link's material point at p by v
    // changes the depth by n . v (n the distance's outward gradient), so its row is n . dv/dx.
    for (std::size_t k = 0; k < inside.size(); ++k) {
      const auto row = 3 * fingers + static_cast<Eigen::Index>(k);
      const HandCollision::Penetration& p = inside[k];
      residual[row] = -p.distance;
      const Eigen::Vector3d arm = p.point - state.palm.translation();
      jacobian.block<1, 3>(row, 0) = p.outward.transpose();
      jacobian.block<1, 3>(row, 3) = arm.cross(p.outward).transpose();
      const HandLink& link = model_.links()[static_cast<std::size_t>(p.link)];
      if (link.finger < 0) continue;
      kinematics_.segment_jacobian(link.finger, state.joints, link.segment, segment_jacobian);
      const Eigen::Vector3d in_palm = turn.transpose() * arm;
      const Eigen::Vector3d lever =
          in_palm - frames[static_cast<std::size_t>(p.link)].translation();
      const Finger& finger = model_.fingers()[static_cast<std::size_t>(link.finger)];
      for (std::size_t j = 0; j < finger.joints.size(); ++j) {
        const auto c = static_cast<Eigen::Index>(j);
        const Eigen::Vector3d velocity =
            segment_jacobian.block<3, 1>(0, c) + segment_jacobian.block<3, 1>(3, c).cross(lever);
        jacobian(row, 6 + finger.joints[j]) = p.outward.dot(turn * velocity);
      }
    }
    hold_limits(state, residual, jacobian);
    std::optional<HandState> next = damped_step(
        state, jacobian, residual, damping, current,
        [this, &targets](const HandState& trial) { return separation_cost(targets, trial); });
    if (!next) break;
    state = std::move(*next);
    separation_cost(targets, state);  // frames_ and penetrations_ of the state taken
  }
  return state;
}

std::string HandFitter::violation(const std::vector<Eigen::Vector3d>& targets,
                                  const HandState& state, double* clearance) {
  const std::vector<Eigen::Vector3d> at = tips(state);
  for (std::size_t f = 0; f < at.size(); ++f) {
    const double distance = (at[f] - targets[f]).norm();
    if (distance > settings_.tip_tolerance) {
      return model_.fingers()[f].description.tip + " is " + millimetres(distance) +
             " from its target";
    }
  }
  for (std::size_t j = 0; j < model_.joints().size(); ++j) {
    const HandJoint& joint = model_.joints()[j];
    const double q = state.joints[static_cast<Eigen::Index>(j)];
    if (!(q >= joint.lower && q <= joint.upper)) return joint.name + " is outside its limits";
  }
  kinematics_.link_frames(state.joints, frames_);
  collision_.place(state.palm, frames_);
  std::string link;
  double depth = 0.0;
  if (collision_.penetrated(points_m_, settings_.penetration_tolerance, &link, &depth)) {
    *clearance = -depth;
    return "an object point lies " + millimetres(depth) + " inside " + link;
  }
  if (std::string pair = collision_.finger_collision(); !pair.empty()) return pair + " collide";
  if (std::string region = collision_.scene_collision(settings_.penetration_tolerance);
      !region.empty()) {
    return region;
  }
  *clearance = collision_.clearance(points_m_);  // only for a fit that passes
  return "";
}

std::optional<HandConfiguration> HandFitter::fit(const std::vector<Eigen::Vector3d>& contacts,
                                                 const std::vector<Eigen::Vector3d>& normals,
                                                 FitOutcome* outcome) {
  const std::size_t fingers = model_.fingers().size();
  if (contacts.size() != fingers || normals.size() != fingers) {
    throw std::invalid_argument("hand " + model_.name() + " has " + std::to_string(fingers) +
                                " fingers; the grasp has " + std::to_string(contacts.size()) +
                                " contacts");
  }
  FitOutcome local;
  FitOutcome& report = outcome ? *outcome : local;
  report = FitOutcome{};
  iterations_ = 0;
  const double unit = settings_.metres_per_unit;

  // Every assignment: finger_of[k] is the finger at contact k. Targets per finger.
  struct Candidate {
    std::vector<int> finger_of;
    std::vector<Eigen::Vector3d> targets;  // by finger
    Eigen::Isometry3d start;
    double residual;
  };
  std::vector<Candidate> candidates;
  std::vector<int> finger_of(fingers);
  std::iota(finger_of.begin(), finger_of.end(), 0);
  do {
    Candidate candidate{finger_of, std::vector<Eigen::Vector3d>(fingers), {}, 0.0};
    for (std::size_t k = 0; k < fingers; ++k) {
      const auto f = static_cast<std::size_t>(finger_of[k]);
      // The sphere touches the contact from outside: its centre lies r along the outward normal.
      candidate.targets[f] =
          contacts[k] * unit - model_.fingers()[f].description.radius * normals[k].normalized();
    }
    candidate.start = rigid_alignment(canonical_tips_, candidate.targets);
    for (std::size_t f = 0; f < fingers; ++f) {
      candidate.residual +=
          (candidate.start * canonical_tips_[f] - candidate.targets[f]).squaredNorm();
    }
    candidates.push_back(std::move(candidate));
  } while (std::next_permutation(finger_of.begin(), finger_of.end()));
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.residual < b.residual; });

  double closest = std::numeric_limits<double>::infinity();
  int separations = 0;
  for (const Candidate& candidate : candidates) {
    ++report.assignments;
    // The opposition axis: from the thumb's target to the others' centroid, through the targets'.
    Eigen::Vector3d others = Eigen::Vector3d::Zero(), centre = Eigen::Vector3d::Zero();
    for (std::size_t f = 0; f < fingers; ++f) {
      centre += candidate.targets[f];
      if (static_cast<int>(f) != model_.thumb()) others += candidate.targets[f];
    }
    centre /= static_cast<double>(fingers);
    others /= static_cast<double>(fingers - 1);
    Eigen::Vector3d axis = others - candidate.targets[static_cast<std::size_t>(model_.thumb())];
    if (axis.norm() == 0.0) axis = Eigen::Vector3d::UnitZ();
    axis.normalize();
    for (int r = 0; r < settings_.palm_rotations; ++r) {
      // Starts 0, +step, -step, +2 step, ...
      const double angle = kRotationStep * ((r + 1) / 2) * (r % 2 == 1 ? 1.0 : -1.0);
      Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
      turn.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      turn.translation() = centre - turn.linear() * centre;
      HandState start{turn * candidate.start, model_.middle_pose()};
      ++report.solves;
      double error = 0.0;
      HandState state = solve(candidate.targets, start, &error);
      if (error > settings_.tip_tolerance) {
        if (error < closest) {
          closest = error;
          report.rejection = "the closest fingertip is " + millimetres(error) + " from its target";
        }
        continue;
      }
      double clearance = 0.0;
      std::string problem = violation(candidate.targets, state, &clearance);
      if (!problem.empty() && clearance < -settings_.penetration_tolerance &&
          separations < settings_.separations) {
        // The tips are on their targets but the hand is in the object: push it out.
        ++separations;
        state = separate(candidate.targets, state);
        problem = violation(candidate.targets, state, &clearance);
      }
      if (!problem.empty()) {
        if (closest > 0.0) {
          closest = 0.0;
          report.rejection = problem;
        }
        continue;
      }
      HandConfiguration configuration;
      configuration.hand = model_.name();
      configuration.palm.position = state.palm.translation() / unit;
      Eigen::Quaterniond q(state.palm.linear());
      if (q.w() < 0.0) q.coeffs() *= -1.0;
      configuration.palm.orientation = q.normalized();
      const Eigen::VectorXd pre =
          model_.clamp(state.joints + model_.description().pre_grasp_opening *
                                          (model_.open_pose() - state.joints));
      for (std::size_t j = 0; j < model_.joints().size(); ++j) {
        configuration.joint_names.push_back(model_.joints()[j].name);
        configuration.joint_positions.push_back(state.joints[static_cast<Eigen::Index>(j)]);
        configuration.pre_grasp_positions.push_back(pre[static_cast<Eigen::Index>(j)]);
      }
      const std::vector<Eigen::Vector3d> at = tips(state);
      for (std::size_t k = 0; k < fingers; ++k) {
        const auto f = static_cast<std::size_t>(candidate.finger_of[k]);
        configuration.fingers.push_back(model_.fingers()[f].description.name);
        configuration.tip_centres.push_back(at[f] / unit);
        configuration.tip_distances.push_back((at[f] - candidate.targets[f]).norm() / unit);
      }
      configuration.clearance = clearance / unit;
      report.rejection.clear();
      report.iterations = iterations_;
      return configuration;
    }
  }
  report.iterations = iterations_;
  return std::nullopt;
}

}  // namespace graspga::hand
