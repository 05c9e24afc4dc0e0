#include "humanoid_mldof/planning/level_set.h"

#include <algorithm>
#include <cmath>

namespace humanoid_mldof {
namespace planning {

namespace {

// Joints closer to nominal than this are at nominal (inputs sum in floating point).
constexpr double kNominalTolerance = 1e-9;

std::vector<double> motionOf(const DofLevel& lv, const std::vector<double>& u, int dim) {
  std::vector<double> m(dim, 0.0);
  for (std::size_t k = 0; k < u.size(); ++k) m[lv.dof_indices[k]] = u[k];
  return m;
}

}  // namespace

LevelSet::LevelSet(const PlannerConfig& config, int dimension, std::vector<double> nominal_joints)
    : levels_(config.levels), dimension_(dimension), nominal_joints_(std::move(nominal_joints)) {
  if (levels_.size() > 31)
    throw PlanningError(config.source + ": levels: at most 31 levels (" +
                        std::to_string(levels_.size()) + " given)");
  joint_dofs_.resize(levels_.size());
  level_motion_.resize(levels_.size());
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    const DofLevel& lv = levels_[i];
    (lv.joint_level ? joint_levels_ : base_levels_).push_back(static_cast<int>(i));
    for (int d : lv.dof_indices)
      if (d >= kNumBaseDofs) joint_dofs_[i].push_back(d);
    for (const auto& u : lv.inputs) {
      const std::vector<double> m = motionOf(lv, u, dimension_);
      auto it = std::find(motions_.begin(), motions_.end(), m);
      if (it == motions_.end()) it = motions_.insert(motions_.end(), m);
      level_motion_[i].push_back(static_cast<int>(it - motions_.begin()));
    }
  }
  // Combination i < levels.size() is levels[i] alone (on levels[0] for a joint-group level).
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    if (levels_[i].joint_level)
      index(0, 1u << i, 0);
    else
      index(static_cast<int>(i), 0, 0);
  }
}

int LevelSet::index(int base, std::uint32_t active, std::uint32_t returning) {
  const auto key = std::make_tuple(base, active, returning);
  if (auto it = index_.find(key); it != index_.end()) return it->second;
  auto c = std::make_unique<LevelCombo>();
  c->base = base;
  c->active = active;
  c->returning = returning;
  const DofLevel& b = levels_[base];
  std::vector<int> members = {base};
  for (int j : joint_levels_)
    if ((active | returning) & (1u << j)) members.push_back(j);
  // DOFs: the union, in global order.
  std::vector<int> dofs;
  for (int li : members)
    for (int d : levels_[li].dof_indices)
      if (std::find(dofs.begin(), dofs.end(), d) == dofs.end()) dofs.push_back(d);
  if (members.size() > 1) std::sort(dofs.begin(), dofs.end());  // alone: the level as written
  DofLevel& lv = c->level;
  lv.name = b.name;
  for (int li : members) {
    if (li == base) continue;
    lv.name += "+" + levels_[li].name + ((returning & (1u << li)) ? "(return)" : "");
  }
  lv.trigger = b.trigger;
  lv.triggers = b.triggers;
  lv.preview_distance = b.preview_distance;
  lv.joint_level = members.size() > 1;
  lv.dof_indices = dofs;
  for (int li : members)
    for (const std::string& d : levels_[li].dofs)
      if (std::find(lv.dofs.begin(), lv.dofs.end(), d) == lv.dofs.end()) lv.dofs.push_back(d);
  // Inputs: the joint-group members' ordinary inputs (so levels[i] alone keeps its input order),
  // the base level's, then the base level's free-space ones.
  c->input_of_motion.assign(motions_.size(), -1);
  auto add = [&](int li, std::size_t k) {
    const int m = level_motion_[li][k];
    if (c->input_of_motion[m] >= 0) return;
    std::vector<double> u;
    for (int d : dofs) u.push_back(motions_[m][d]);
    c->input_of_motion[m] = static_cast<int>(lv.inputs.size());
    lv.inputs.push_back(u);
    c->motion.push_back(m);
    c->returning_input.push_back(li != base && (returning & (1u << li)) != 0);
  };
  std::vector<int> order(members.begin() + 1, members.end());
  order.push_back(base);
  for (int li : order)
    for (std::size_t k = 0; k < levels_[li].inputs.size(); ++k)
      if (!levels_[li].freeSpaceOnly(k)) add(li, k);
  const std::size_t fs_begin = lv.inputs.size();
  for (std::size_t k = 0; k < b.inputs.size(); ++k)
    if (b.freeSpaceOnly(k)) add(base, k);
  if (lv.inputs.size() > fs_begin) lv.free_space_begin = fs_begin;
  const int i = static_cast<int>(combos_.size());
  combos_.push_back(std::move(c));
  index_[key] = i;
  return i;
}

int LevelSet::full() {
  std::uint32_t all = 0;
  for (int j : joint_levels_) all |= 1u << j;
  return index(base_levels_.back(), all, 0);
}

bool LevelSet::offNominal(const std::vector<double>& x, int level) const {
  for (int d : joint_dofs_[level])
    if (std::fabs(x[d] - nominal_joints_[d - kNumBaseDofs]) > kNominalTolerance) return true;
  return false;
}

bool LevelSet::towardNominal(const std::vector<double>& from, const std::vector<double>& to,
                             const LevelCombo& c, int input) const {
  const std::vector<double>& m = motions_[c.motion[input]];
  for (int d = kNumBaseDofs; d < dimension_; ++d) {
    if (m[d] == 0.0) continue;
    const double nom = nominal_joints_[d - kNumBaseDofs];
    if (!(std::fabs(to[d] - nom) < std::fabs(from[d] - nom) - kNominalTolerance)) return false;
  }
  return true;
}

std::vector<std::string> LevelSet::activeGroups(int i) const {
  std::vector<std::string> names;
  for (int j : joint_levels_)
    if (combos_.at(i)->active & (1u << j)) names.push_back(levels_[j].name);
  return names;
}

}  // namespace planning
}  // namespace humanoid_mldof
