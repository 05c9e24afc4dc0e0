#pragma once

#include <stdexcept>

namespace humanoid_mldof {
namespace world {

// Every bad map or scenario input is reported with this; the message names the file/field and
// the reason.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace world
}  // namespace humanoid_mldof
