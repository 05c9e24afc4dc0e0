// Where the package's data (urdf/, config/) is found at run time.
#pragma once

#include <cstdlib>
#include <fstream>
#include <string>

namespace humanoid_mldof {
namespace common {

/// The package's share directory: $HUMANOID_MLDOF_SHARE_DIR when set; else the installed share
/// directory (CMAKE_INSTALL_PREFIX/share/humanoid_mldof) when it holds config/planner.yaml; else
/// the source tree (a devel build).
inline std::string shareDirectory() {
  if (const char* env = std::getenv("HUMANOID_MLDOF_SHARE_DIR"); env && *env) return env;
  const std::string installed = HUMANOID_MLDOF_INSTALL_SHARE_DIR;
  if (std::ifstream(installed + "/config/planner.yaml").good()) return installed;
  return HUMANOID_MLDOF_SOURCE_DIR;
}

}  // namespace common
}  // namespace humanoid_mldof
