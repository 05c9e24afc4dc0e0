// The walking module's error: bad commands, bad configuration, infeasible steps.
#pragma once

#include <stdexcept>
#include <string>

namespace humanoid_mldof {
namespace walking {

/// Thrown before any motion is produced. what() names the offending command (its index in the
/// command list) or the configuration file/field, and the reason.
class WalkingError : public std::runtime_error {
 public:
  /// command_index: index into the WalkCommands, or -1 when no single command is to blame
  /// (configuration, start state).
  explicit WalkingError(const std::string& what, int command_index = -1)
      : std::runtime_error(what), command_index_(command_index) {}
  int commandIndex() const { return command_index_; }

 private:
  int command_index_;
};

}  // namespace walking
}  // namespace humanoid_mldof
