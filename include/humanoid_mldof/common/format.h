// Numbers in messages and plot labels.
#pragma once

#include <cstdio>
#include <string>

namespace humanoid_mldof {
namespace common {

/// A number as printf's "%g" writes it (6 significant digits, as std::ostream's default does).
inline std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

}  // namespace common
}  // namespace humanoid_mldof
