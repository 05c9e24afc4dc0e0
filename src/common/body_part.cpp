#include "humanoid_mldof/common/body_part.h"

namespace humanoid_mldof {
namespace common {

std::string toString(BodyPart part) {
  switch (part) {
    case BodyPart::Head:
      return "head";
    case BodyPart::Torso:
      return "torso";
    case BodyPart::LeftHand:
      return "left_hand";
    case BodyPart::RightHand:
      return "right_hand";
    case BodyPart::LeftElbow:
      return "left_elbow";
    case BodyPart::RightElbow:
      return "right_elbow";
  }
  return "?";
}

bool bodyPartFromName(const std::string& name, BodyPart* part) {
  for (int i = 0; i < kNumBodyParts; ++i) {
    if (name == toString(static_cast<BodyPart>(i))) {
      *part = static_cast<BodyPart>(i);
      return true;
    }
  }
  return false;
}

std::string bodyPartNames() {
  std::string names;
  for (int i = 0; i < kNumBodyParts; ++i)
    names += (i ? ", " : "") + toString(static_cast<BodyPart>(i));
  return names;
}

}  // namespace common
}  // namespace humanoid_mldof
