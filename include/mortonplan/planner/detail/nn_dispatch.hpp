#pragma once
// detail::with_nn_index: the one place where a run-time NnKind (RrtParams' `nn`) becomes the
// compile-time nearest index of the RRT loop (detail::run_rrt<NN>). Internal.

#include "mortonplan/nn/classic_kd_index.hpp"
#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/nn_kind.hpp"

namespace mortonplan::detail {

/// run.template operator()<NN>() with NN the index `kind` names: KdTreeIndex (kd) or ClassicKdIndex
/// (classic). Called once per solve, so the hot loop sees a concrete type.
template <class Run>
auto with_nn_index(NnKind kind, Run&& run) {
  switch (kind) {
    case NnKind::Classic:
      return run.template operator()<ClassicKdIndex>();
    case NnKind::Kd:
      break;
  }
  return run.template operator()<KdTreeIndex>();
}

}  // namespace mortonplan::detail
