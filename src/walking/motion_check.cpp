#include "humanoid_mldof/walking/motion_check.h"

namespace humanoid_mldof {
namespace walking {

std::optional<MotionCollision> checkMotion(collision::WholeBodyChecker& checker,
                                           const WalkMotion& motion) {
  model::JointVector q(motion.q.rows());
  for (std::size_t k = 0; k < motion.frames.size(); ++k) {
    q = motion.q.col(k);
    std::string link = checker.firstCollidingLink(motion.frames[k].base, q);
    if (!link.empty()) return MotionCollision{k, motion.frames[k].t, std::move(link)};
  }
  return std::nullopt;
}

}  // namespace walking
}  // namespace humanoid_mldof
