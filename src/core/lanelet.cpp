#include "mortonplan/core/lanelet.hpp"

namespace mortonplan {

Polygon Lanelet::polygon() const {
  Polygon p;
  p.vertices.reserve(left_bound.size() + right_bound.size());
  p.vertices.insert(p.vertices.end(), right_bound.begin(), right_bound.end());
  p.vertices.insert(p.vertices.end(), left_bound.rbegin(), left_bound.rend());
  return p;
}

}  // namespace mortonplan
