#include "humanoid_mldof/walking/walk_bound.h"

#include <algorithm>
#include <cmath>

namespace humanoid_mldof {
namespace walking {

namespace {
// One waist change as the sequencer times it: stop, change on the quintic profile, stand.
double standingWaistChangeTime(double dz, const WalkingConfig& c) {
  return 2.0 * c.stop_standing_time + waistChangeTime(dz, c);
}
}  // namespace

double walkDurationLowerBound(const SolePose& start, const SolePose& goal, double waist_drop,
                              const WalkingConfig& c, double joint_motion_s, double step_lateral) {
  const double d = std::hypot(goal.x - start.x, goal.y - start.y);
  const double turn = std::fabs(wrapAngle(goal.yaw - start.yaw));
  const double t = c.initial_standing_time + c.final_standing_time + std::max(0.0, joint_motion_s);
  const double stride = std::hypot(c.max_forward, std::max(0.0, step_lateral));
  const int n =
      static_cast<int>(std::max(std::ceil(d / stride - 1e-9), std::ceil(turn / c.max_turn - 1e-9)));
  // n steps of the base and the closing step that brings the feet side by side; the first and
  // the last transfer are the gentle start and stop.
  auto stepping = [&c](int steps) {
    return steps == 0 ? 0.0
                      : 2.0 * c.start_stop_transfer_time + (steps + 1) * c.singleSupportTime() +
                            steps * c.doubleSupportTime();
  };
  if (waist_drop <= 1e-9) return t + stepping(n);
  // The waist goes down and back up: standing (two stops), or walking two ramps (footsteps.h),
  // each over the steps of one move and at least the change's quintic time long; a ramp's steps
  // last a step period each, the first step of a segment its start transfer and single support,
  // so a ramp takes at least this many steps. The walk takes the cheaper way.
  const double change = waistChangeTime(waist_drop, c);
  const int ramp_steps =
      1 + std::max(
              0, static_cast<int>(std::ceil(
                     (change - c.start_stop_transfer_time - c.singleSupportTime()) / c.step_period -
                     1e-9)));
  const double standing = 2.0 * standingWaistChangeTime(waist_drop, c) + stepping(n);
  const double walking = stepping(std::max(n, 2 * ramp_steps));
  return t + std::min(standing, walking);
}

double stepLateralLimit(const model::RobotModel& model, const WalkingConfig& config) {
  const double width = nominalFootOffset(model, model::Side::Left).y -
                       nominalFootOffset(model, model::Side::Right).y;
  return std::clamp(width - config.min_foot_separation, 0.0, config.max_lateral);
}

double jointMotionLowerBound(const WalkCommands& commands, const model::JointVector& start_posture,
                             const model::RobotModel& model, const WalkingConfig& config) {
  model::JointVector q = start_posture, far = start_posture;
  for (const WalkCommand& cmd : commands) {
    if (cmd.type != WalkCommand::Type::Joints) continue;
    for (const auto& [name, target] : cmd.joints) {
      const int j = model.jointIndex(name);
      if (j < 0) continue;  // planFootsteps rejects it
      q[j] = target;
      if (std::fabs(target - start_posture[j]) > std::fabs(far[j] - start_posture[j]))
        far[j] = target;
    }
  }
  JointMotion out, back;
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    if (far[j] != start_posture[j]) {
      out.joints.push_back(static_cast<int>(j));
      out.from.push_back(start_posture[j]);
      out.to.push_back(far[j]);
    }
    if (q[j] != far[j]) {
      back.joints.push_back(static_cast<int>(j));
      back.from.push_back(far[j]);
      back.to.push_back(q[j]);
    }
  }
  double t = 0.0;
  for (const JointMotion* m : {&out, &back})
    if (!m->joints.empty()) t += jointMotionDuration(*m, model, config);
  return t;
}

WalkFigures walkFigures(const WalkCommands& commands, const SolePose& start, double start_waist,
                        const model::RobotModel& model, const WalkingConfig& config,
                        const model::JointVector* start_posture) {
  const FootstepPlan plan =
      planFootsteps(commands, start, start_waist, model, config, start_posture);
  WalkFigures f;
  f.steps = static_cast<int>(plan.footsteps.size());
  f.duration_s = plan.duration;
  double lowest = start_waist, z = start_waist;
  for (const WalkCommand& cmd : commands)
    if (cmd.type != WalkCommand::Type::Joints) lowest = std::min(lowest, z += cmd.dz);
  f.lower_bound_s =
      walkDurationLowerBound(plan.start_base, plan.final_base, start_waist - lowest, config,
                             jointMotionLowerBound(commands, plan.start_posture, model, config),
                             stepLateralLimit(model, config));
  return f;
}

}  // namespace walking
}  // namespace humanoid_mldof
