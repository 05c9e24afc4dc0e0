// The plan as JSON: what `plan --json` prints and `walk --plan-json` reads. This pair owns the
// schema:
//   {"solved": bool, "planner": str, "seed": int, "time_s", "nodes", "collision_checks",
//    "preview_checks", "level_switches", "path_length_m",
//    "path": [{"x", "y", "theta" [rad], "z" [m, waist height], "level"}, ...],
//    "commands": [{"type": "move", "dx", "dy", "dtheta" [rad]} | {"type": "waist", "dz"} |
//                 {"type": "joints", "joints": {URDF joint name: ABSOLUTE position [rad], ...}},
//                 ...],
//    "error": str | null,
//    and, when the caller walked the commands: "steps", "walk_duration_s" [s],
//    "walk_duration_bound_s" [s] (walking/walk_bound.h)}
// NaN numbers are written as null and read back as NaN (consumers reject them).
#pragma once

#include <string>

#include "humanoid_mldof/planning/plan.h"

namespace humanoid_mldof {
namespace planning {

/// The walk the plan's commands make (walking::walkFigures: the planning module does not walk).
struct WalkFiguresJson {
  int steps = 0;
  double duration_s = 0.0, bound_s = 0.0;
};

/// One line of JSON (no trailing newline). The trees and the path's joints are not written.
/// A joints command's joints are written as an object, so they come back ordered by name (they
/// all move at once: the order means nothing); a name given twice throws std::runtime_error.
std::string writePlanJson(const PlanResult& result, const WalkFiguresJson* walk = nullptr);

/// Parses writePlanJson's output. "commands" and "path" are required (each path state needs x, y,
/// theta, z); the other keys are optional ("solved" defaults to true: a hand-written plan is a
/// list of commands and a start). Throws std::runtime_error naming SOURCE and the first
/// bad key.
PlanResult readPlanJson(const std::string& text, const std::string& source);

}  // namespace planning
}  // namespace humanoid_mldof
