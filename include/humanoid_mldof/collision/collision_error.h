// Errors of the collision module.
#pragma once

#include <stdexcept>

namespace humanoid_mldof {
namespace collision {

/// Thrown for bad input to the collision module (empty map, bad options, unknown body part...).
/// what() names the argument and the reason.
class CollisionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace collision
}  // namespace humanoid_mldof
