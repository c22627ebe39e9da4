#pragma once
// The Morton stores a planner can be given by name (the `store` parameter): the paper's software
// store (linear: one set, a sequential tag scan), the set-associative software store (hashed) and
// the modelled hardware store (cam, CamStore); none: no store (the planner's loop without a memo,
// the baseline of the same planner). docs/memo.md describes each.

#include <array>
#include <cstdint>

#include "mortonplan/core/choice.hpp"

namespace mortonplan {

enum class StoreKind : std::uint8_t { None, Linear, Hashed, Cam };

inline constexpr std::array<Choice<StoreKind>, 4> kStoreChoices{
    {{"none", StoreKind::None}, {"linear", StoreKind::Linear}, {"hashed", StoreKind::Hashed}, {"cam", StoreKind::Cam}}};

}  // namespace mortonplan
