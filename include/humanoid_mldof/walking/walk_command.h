// The walking module's names for the shared command vocabulary (common/walk_command.h).
#pragma once

#include "humanoid_mldof/common/walk_command.h"

namespace humanoid_mldof {
namespace walking {

using common::WalkCommand;
using common::WalkCommands;

}  // namespace walking
}  // namespace humanoid_mldof
