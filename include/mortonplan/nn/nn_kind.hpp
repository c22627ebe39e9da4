#pragma once
// The nearest-neighbour indexes a planner can be given by name (RrtParams' `nn` parameter): kd
// (KdTreeIndex, nanoflann's dynamic kd-tree, the forward-time rule inside its pruning) and classic
// (ClassicKdIndex, the unbalanced arrival-order kd-tree of the paper's baseline). The planners
// dispatch on it once per solve to a compile-time index type (planner/detail/nn_dispatch.hpp).

#include <array>
#include <cstdint>

#include "mortonplan/core/choice.hpp"

namespace mortonplan {

enum class NnKind : std::uint8_t { Kd, Classic };

inline constexpr std::array<Choice<NnKind>, 2> kNnChoices{{{"kd", NnKind::Kd}, {"classic", NnKind::Classic}}};

}  // namespace mortonplan
