// The body parts whose collision preview can trigger a DOF level (paper: the head first; torso
// and hands for the levels that move the chest and the arms), and their names in the YAML.
#pragma once

#include <string>

namespace humanoid_mldof {
namespace common {

///   Head      = link "head" and its descendants
///   Torso     = links "torso" and "base_link" (the chest and the waist)
///   LeftHand  = link "l_wrist" and its descendants (hand, gripper)
///   RightHand = link "r_wrist" and its descendants
///   LeftElbow = link "l_forearm" (driven by the elbow joint) and its descendants
///   RightElbow = link "r_forearm" and its descendants
enum class BodyPart { Head = 0, Torso = 1, LeftHand = 2, RightHand = 3, LeftElbow = 4, RightElbow = 5 };
constexpr int kNumBodyParts = 6;

/// "head", "torso", "left_hand", "right_hand", "left_elbow", "right_elbow".
std::string toString(BodyPart part);
/// The part named `name` (one of toString's names) into *part; false for any other name.
bool bodyPartFromName(const std::string& name, BodyPart* part);
/// "head, torso, left_hand, right_hand, left_elbow, right_elbow" (for error messages).
std::string bodyPartNames();

}  // namespace common
}  // namespace humanoid_mldof
