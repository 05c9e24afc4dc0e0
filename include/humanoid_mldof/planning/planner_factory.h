// The multi-level planners by name (the CLI tools, the ROS node and the benchmark choose them by
// name).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "humanoid_mldof/planning/multilevel_planner.h"

namespace humanoid_mldof {
namespace planning {

/// The four planner names, in a fixed order.
const std::vector<std::string>& plannerNames();
/// Creates a planner by name ("multilevel-connect", "multilevel-rrt", "full-connect",
/// "full-rrt") on context->si, seeded. Throws PlanningError for an unknown name.
std::shared_ptr<MultiLevelPlannerBase> makePlanner(const std::string& name,
                                                   PlanningContextPtr context,
                                                   std::uint_fast32_t seed);

}  // namespace planning
}  // namespace humanoid_mldof
