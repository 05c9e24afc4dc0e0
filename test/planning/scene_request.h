// A plan request for a shipped scenario (config/scenarios/NAME.yaml) with the default planner
// configuration, the default robot and the scenario's map: what several post-processing tests
// plan before they compare their pieces.
#pragma once

#include <string>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/world/scenario.h"

namespace humanoid_mldof {
namespace test {

inline planning::PlanRequest sceneRequest(const std::string& scene) {
  planning::PlanRequest req;
  req.scenario =
      world::loadScenario(common::shareDirectory() + "/config/scenarios/" + scene + ".yaml");
  req.config = planning::loadPlannerConfig(planning::defaultPlannerConfigPath());
  req.robot = model::RobotModel::loadDefault();
  req.map = collision::MapSnapshot::create(world::buildOctree(req.scenario));
  return req;
}

/// A planning context for req's robot, map, configuration and bounds (the one plan() builds when
/// the request has none): where a test post-processes the plans' paths itself.
inline planning::PlanningContextPtr sceneContext(const planning::PlanRequest& req) {
  return planning::makePlanningContext(req.robot, req.map, req.config, req.scenario.bounds);
}

}  // namespace test
}  // namespace humanoid_mldof
