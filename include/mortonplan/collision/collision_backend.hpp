#pragma once
// The collision checkers a planner can be given by name (the `collision` parameter): which broad
// phase picks the obstacle pieces that the exact narrow phase then decides. Every backend gives the
// same hit / no-hit answer for every query and the same earliest contact (docs/collision.md).

#include <array>
#include <cstdint>

#include "mortonplan/core/choice.hpp"

namespace mortonplan {

enum class CollisionBackend : std::uint8_t {
  Bvh,    ///< our bounding-volume hierarchy over the pieces' space-time boxes (the default)
  Fcl,    ///< FCL's dynamic AABB tree manager over the same boxes (the paper-style O(log L) baseline)
  Brute,  ///< no broad phase: the narrow phase of every piece (the reference)
};

inline constexpr std::array<Choice<CollisionBackend>, 3> kCollisionBackendChoices{
    {{"bvh", CollisionBackend::Bvh}, {"fcl", CollisionBackend::Fcl}, {"brute", CollisionBackend::Brute}}};

}  // namespace mortonplan
