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

void ClassicKdIndex::within(const StateXYT& q, double r, std::vector<NearestResult>& out) const {
  std::vector<std::uint32_t> box;
  tree_.within_box(q.x, q.y, w_ * q.t, r * (1.0 + 1e-9) + 1e-300, box);
  for (const std::uint32_t i : box) {
    const double d2 = distance2_xyt(states_[i], q, w_);
    if (d2 <= r * r) out.push_back({i, d2});
  }
}

}  // namespace mortonplan
