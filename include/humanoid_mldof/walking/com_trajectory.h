// CoM trajectory from the footstep plan by ZMP preview control.
//
// ZMP reference: FootstepPlan's phases (support-sole centre in single support, linear transfer
// in double support), extended beyond the end by the preview horizon with its final value.
// CoM height z_c(t) = waist height + CoM height of RobotModel::standingPosture(waist) in
// base_link, plus the shift of the plan's upper-body posture at t (start_posture, joint
// motions) against half-sitting. The cart-table ZMP uses the effective height z_c g / (g + z_c''), so a waist
// change is modelled too. Gain scheduling: the gains are those of the current z_c (quantised,
// PreviewGainCache); when they switch, the integral of the error is re-initialised so that the
// jerk is continuous (bumpless transfer). Heights only change while standing still.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/preview_control.h"
#include "humanoid_mldof/walking/walking_config.h"

namespace humanoid_mldof {
namespace walking {

/// Samples at t_i = i * dt, i = 0 .. plan.num_ticks (num_ticks + 1 samples), world frame.
struct CoMTrajectory {
  double dt = 0.005;
  std::vector<Eigen::Vector3d> com, com_vel, com_acc;  // CoM position / velocity / acceleration
  std::vector<Eigen::Vector2d> zmp_ref;                // reference
  std::vector<Eigen::Vector2d> zmp_cart;               // ZMP of the cart-table model
  std::vector<Support> support;
  std::vector<double> waist_height;  // base_link above the soles [m]
  std::size_t gain_sets = 0;         // distinct gain sets used (gain scheduling)

  std::size_t size() const { return com.size(); }
  /// max_i |zmp_cart - zmp_ref| [m].
  double maxZmpTrackingError() const;
};

/// CoM height above the soles for a waist height (standing posture) [m].
double comHeight(const model::RobotModel& model, double waist_height);

CoMTrajectory generateCoM(const FootstepPlan& plan, const model::RobotModel& model,
                          const WalkingConfig& config);
/// Same with a caller-owned gain cache (reuse it across plans to skip the DARE).
CoMTrajectory generateCoM(const FootstepPlan& plan, const model::RobotModel& model,
                          const WalkingConfig& config, PreviewGainCache* cache);

}  // namespace walking
}  // namespace humanoid_mldof
