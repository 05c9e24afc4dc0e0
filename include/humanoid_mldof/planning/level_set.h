// The active DOF level of a state as a COMBINATION of the configured levels: one base-type level
// (DOFs among x, y, theta, z: the last whose trigger previews, else levels[0]) plus every
// joint-group level whose trigger previews (several at once: the union), plus the joint-group
// levels that are not triggered but whose joints are off the nominal posture ("returning": only
// their inputs that bring the joints back toward nominal are used, so a group dropped when its
// preview clears returns to nominal through checked inputs).
//
// A combination is itself a DofLevel: the union of its members' DOFs and inputs (equal motions
// once; free-space inputs last). Combinations are made when first needed. Without joint-group
// levels the combinations are exactly the configured levels, index for index (the paper's rule
// unchanged); with them, combination i < levels.size() is still levels[i] alone (a joint-group
// level on top of levels[0]).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "humanoid_mldof/planning/planner_config.h"

namespace humanoid_mldof {
namespace planning {

struct LevelCombo {
  DofLevel level;              // the union (name e.g. "xyztheta+chest+left_arm(return)")
  int base = 0;                // the base-type level in force (index into config.levels)
  std::uint32_t active = 0;    // bit i: joint-group level config.levels[i] triggered
  std::uint32_t returning = 0; // bit i: joint-group level i not triggered, joints off nominal
  std::vector<int> motion;     // per input: its motion's id (LevelSet::motion)
  std::vector<bool> returning_input;  // per input: from a returning level (toward nominal only)
  std::vector<int> input_of_motion;   // per motion id: the input with that motion, or -1
};

class LevelSet {
 public:
  /// dimension: of x^G; nominal: x^G at the nominal posture (the joints returning levels aim at).
  LevelSet(const PlannerConfig& config, int dimension, std::vector<double> nominal_joints);

  /// The combination (base, active, returning) of the config's levels; made on first use.
  int index(int base, std::uint32_t active, std::uint32_t returning);
  const LevelCombo& combo(int i) const { return *combos_.at(i); }
  const DofLevel& level(int i) const { return combos_.at(i)->level; }
  int size() const { return static_cast<int>(combos_.size()); }
  /// The input of combination `to` with the same motion as input `input` of `from`, or -1.
  int sameInput(int from, int input, int to) const {
    return combos_[to]->input_of_motion[combos_[from]->motion[input]];
  }
  /// The full-DOF combination: the last base-type level and every joint-group level active.
  int full();

  const std::vector<int>& baseLevels() const { return base_levels_; }
  const std::vector<int>& jointLevels() const { return joint_levels_; }
  bool hasJointLevels() const { return !joint_levels_.empty(); }
  /// Global joint DOF indices (>= kNumBaseDofs) a joint-group level controls.
  const std::vector<int>& jointDofs(int level) const { return joint_dofs_.at(level); }
  /// Whether level `level`'s joints are off nominal in x (by more than a rounding error).
  bool offNominal(const std::vector<double>& x, int level) const;
  /// For a returning input: the joints it moves get strictly closer to nominal from `from` to
  /// `to`.
  bool towardNominal(const std::vector<double>& from, const std::vector<double>& to,
                     const LevelCombo& c, int input) const;
  /// The active joint-group levels of combination i as names (for pictures and tests).
  std::vector<std::string> activeGroups(int i) const;

 private:
  std::vector<DofLevel> levels_;  // the configured levels
  int dimension_;
  std::vector<double> nominal_joints_;
  std::vector<int> base_levels_, joint_levels_;
  std::vector<std::vector<int>> joint_dofs_;    // per config level
  std::vector<std::vector<double>> motions_;    // distinct input motions, per global DOF
  std::vector<std::vector<int>> level_motion_;  // per config level and input: motion id
  std::vector<std::unique_ptr<LevelCombo>> combos_;
  std::map<std::tuple<int, std::uint32_t, std::uint32_t>, int> index_;
};

}  // namespace planning
}  // namespace humanoid_mldof
