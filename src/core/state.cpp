#include "mortonplan/core/state.hpp"

namespace mortonplan {

double length_xy(const Path& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += norm(path[i].xy() - path[i - 1].xy());
  return len;
}

double length_xyt(const Path& path, double time_weight) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec2 d = path[i].xy() - path[i - 1].xy();
    const double dt = (path[i].t - path[i - 1].t) * time_weight;
    len += std::sqrt(norm2(d) + dt * dt);
  }
  return len;
}

}  // namespace mortonplan
