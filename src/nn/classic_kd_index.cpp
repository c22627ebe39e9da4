#include "mortonplan/nn/classic_kd_index.hpp"

#include <cassert>

namespace mortonplan {

ClassicKdIndex::ClassicKdIndex(double time_weight, double) : w_(time_weight) {}

std::uint32_t ClassicKdIndex::add(const StateXYT& s) {
  const auto i = static_cast<std::uint32_t>(states_.size());
  states_.push_back(s);
  tree_.insert(s.x, s.y, w_ * s.t, s.t);
  return i;
}

void ClassicKdIndex::remove(std::uint32_t i) {
  assert(i < states_.size());
  tree_.remove(i);
}

std::size_t ClassicKdIndex::size() const { return states_.size(); }

std::optional<NearestResult> ClassicKdIndex::nearest_before(const StateXYT& q) const {
  const auto i = tree_.nearest_before(q.x, q.y, w_ * q.t, q.t);
  if (!i) return std::nullopt;
  // The distance in the planners' metric, as every index reports it (the tree's scaled time
  // coordinate rounds differently).
  return NearestResult{*i, distance2_xyt(states_[*i], q, w_)};
}

}  // namespace mortonplan
