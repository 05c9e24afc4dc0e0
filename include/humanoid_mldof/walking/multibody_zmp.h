// The ZMP of the whole multibody motion (not the cart-table model), and the support polygon.
//
// For links i with mass m_i, CoM c_i(t) (odom) and angular momentum about their CoM
// H_i = R_i I_i R_i^T w_i, the floor (z = 0) moment about p vanishes in x and y when
//   p_x = (sum m_i (z''_i + g) x_i - sum m_i x''_i z_i - sum H'_{i,y}) / sum m_i (z''_i + g)
//   p_y = (sum m_i (z''_i + g) y_i - sum m_i y''_i z_i + sum H'_{i,x}) / sum m_i (z''_i + g)
// Accelerations are central finite differences of the link CoM positions over the motion's ticks,
// w_i from the relative rotation of neighbouring ticks, H'_i a central difference of H_i (the
// first and last tick use one-sided neighbours; the motion starts and ends at rest).
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/pattern_generator.h"

namespace humanoid_mldof {
namespace walking {

constexpr double kGravity = 9.80665;  // [m/s^2]

/// A convex polygon on the floor, counter-clockwise vertices.
struct SupportPolygon {
  std::vector<Eigen::Vector2d> vertices;
  /// Distance from p to the polygon's boundary: positive inside, negative outside.
  double signedMargin(const Eigen::Vector2d& p) const;
};

/// Convex hull (counter-clockwise, no collinear points) of a point set; throws WalkingError for
/// fewer than 3 non-collinear points.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

/// The rectangle of a sole (length along its x, width along its y) on the floor.
std::vector<Eigen::Vector2d> soleCorners(const Eigen::Isometry3d& sole, double length,
                                         double width);

/// Convex hull of the supporting sole(s): one sole in single support, both in double support.
SupportPolygon supportPolygon(Support support, const Eigen::Isometry3d& l_sole,
                              const Eigen::Isometry3d& r_sole, const model::RobotModel& model);

/// Multibody ZMP of every frame of the motion (odom, on the floor), from a forward-kinematics
/// pass per frame. `angular_momentum` = false drops the sum H'_i terms.
std::vector<Eigen::Vector2d> multibodyZmp(const model::RobotModel& model, const WalkMotion& motion,
                                          bool angular_momentum = true);

/// The multibody ZMP of frames first .. motion.size() - 1 only (element k is frame first + k),
/// equal to those of multibodyZmp(model, motion): the finite differences read the frames
/// before `first`. For a walk changed from a frame on (PatternGenerator::stopWalk), whose
/// earlier frames' ZMP is known. Throws WalkingError for first > motion.size().
std::vector<Eigen::Vector2d> multibodyZmpFrom(const model::RobotModel& model,
                                              const WalkMotion& motion, std::size_t first,
                                              bool angular_momentum = true);

/// The least signed margin of the multibody ZMP in each frame's support polygon over frames
/// [from, end) of the motion (multibodyZmpFrom(model, motion, from)) [m]; +inf for no frame.
double minZmpSupportMargin(const model::RobotModel& model, const WalkMotion& motion,
                           std::size_t from = 0,
                           std::size_t end = std::numeric_limits<std::size_t>::max());

/// Same from raw data: per tick the odom pose of every link of RobotModel::links() (as
/// base_in_odom * forwardKinematics(q)), at a fixed time step dt.
std::vector<Eigen::Vector2d> multibodyZmp(const model::RobotModel& model,
                                          const std::vector<model::LinkPoses>& link_poses_odom,
                                          double dt, bool angular_momentum = true);

}  // namespace walking
}  // namespace humanoid_mldof
