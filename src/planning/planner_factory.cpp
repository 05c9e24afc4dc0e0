#include "humanoid_mldof/planning/planner_factory.h"

#include "humanoid_mldof/planning/multilevel_rrt.h"
#include "humanoid_mldof/planning/multilevel_rrt_connect.h"

namespace humanoid_mldof {
namespace planning {

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names = {"multilevel-connect", "multilevel-rrt",
                                                 "full-connect", "full-rrt"};
  return names;
}

std::shared_ptr<MultiLevelPlannerBase> makePlanner(const std::string& name,
                                                   PlanningContextPtr context,
                                                   std::uint_fast32_t seed) {
  std::shared_ptr<MultiLevelPlannerBase> p;
  if (!context) throw PlanningError("makePlanner: no planning context");
  if (name == "multilevel-connect")
    p = std::make_shared<MultiLevelRRTConnect>(context->si, context, false);
  else if (name == "full-connect")
    p = std::make_shared<MultiLevelRRTConnect>(context->si, context, true);
  else if (name == "multilevel-rrt")
    p = std::make_shared<MultiLevelRRT>(context->si, context, false);
  else if (name == "full-rrt")
    p = std::make_shared<MultiLevelRRT>(context->si, context, true);
  else
    throw PlanningError("unknown planner '" + name +
                        "' (multilevel-connect, multilevel-rrt, full-connect, full-rrt)");
  p->setSeed(seed);
  return p;
}

}  // namespace planning
}  // namespace humanoid_mldof
