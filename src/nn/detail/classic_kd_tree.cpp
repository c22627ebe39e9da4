// Compiled as C++17 (CMakeLists.txt: MORTONPLAN_CXX17_SOURCES): libkdtree++ 0.7.1 is not C++20.
#include "mortonplan/nn/detail/classic_kd_tree.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <iterator>
#include <kdtree++/kdtree.hpp>
#include <limits>
#include <vector>

namespace mortonplan::detail {
namespace {

// One tree node's value: the tree's coordinates, the unscaled time for the forward-time predicate
// and the point's insertion index.
struct Point {
  std::array<double, 3> c;  // (x, y, w*t) [map units]
  double t;                 // [time steps]
  std::uint32_t index;
};

struct PointCoordinate {
  using result_type = double;
  double operator()(const Point& p, std::size_t k) const { return p.c[k]; }
};

using Tree = KDTree::KDTree<3, Point, PointCoordinate>;

// The distance libkdtree++ computes (the square root of the per-axis squared differences, summed
// in axis order), so that a bound derived from it compares as the library's own.
double tree_distance(const Point& a, const Point& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < 3; ++k) d += (a.c[k] - b.c[k]) * (a.c[k] - b.c[k]);
  return std::sqrt(d);
}

// The forward-time rule and removal, tested on every node the search visits.
struct EarlierAndPresent {
  double t_query;
  const std::vector<unsigned char>* removed;
  bool operator()(const Point& p) const { return p.t < t_query && !(*removed)[p.index]; }
};

}  // namespace

struct ClassicKdTree::Impl {
  Tree tree;
  std::vector<unsigned char> removed;  // per point: 1 = removed, never returned
  // Point 0: the first insertion became the root and stays it (no erase, no rebalancing).
  Point root{};
};

ClassicKdTree::ClassicKdTree() : impl_(std::make_unique<Impl>()) {}
ClassicKdTree::~ClassicKdTree() = default;
ClassicKdTree::ClassicKdTree(ClassicKdTree&&) noexcept = default;
ClassicKdTree& ClassicKdTree::operator=(ClassicKdTree&&) noexcept = default;

void ClassicKdTree::insert(double x, double y, double wt, double t) {
  const Point p{{x, y, wt}, t, static_cast<std::uint32_t>(impl_->removed.size())};
  if (p.index == 0) impl_->root = p;
  impl_->tree.insert(p);
  impl_->removed.push_back(0);
}

void ClassicKdTree::remove(std::uint32_t i) {
  assert(i < impl_->removed.size());
  impl_->removed[i] = 1;
}

std::size_t ClassicKdTree::size() const { return impl_->removed.size(); }

std::optional<std::uint32_t> ClassicKdTree::nearest_before(double x, double y, double wt, double t_query) const {
  const Impl& m = *impl_;
  if (m.removed.empty()) return std::nullopt;
  const Point q{{x, y, wt}, t_query, 0};
  const EarlierAndPresent ok{t_query, &m.removed};
  // find_nearest_if(value, max, predicate) of 0.7.1 starts its descent below the root with the root
  // as the best so far but, when the root qualifies, leaves the bound at `max` (it assigns the root's
  // distance the other way round), so any qualifying point within `max` then replaces a nearer root
  // and the root is never looked at again. So the bound passed is the root's own distance when the
  // root qualifies (nudged up, so that the library's `root distance <= max` holds whatever the
  // rounding), which also gives the search its first pruning radius, and the root is compared once
  // more at the end. Otherwise nothing bounds the search.
  const bool root_ok = ok(m.root);
  const double root_d = root_ok ? tree_distance(m.root, q) : std::numeric_limits<double>::infinity();
  const double bound = root_ok ? std::nextafter(root_d * (1.0 + 1e-12), std::numeric_limits<double>::infinity())
                               : std::numeric_limits<double>::infinity();
  const auto found = m.tree.find_nearest_if(q, bound, ok);
  if (found.first == m.tree.end()) {
    assert(!root_ok);
    return std::nullopt;
  }
  const Point& p = *found.first;
  if (root_ok && p.index != 0 && !(tree_distance(p, q) < root_d)) return 0u;
  return p.index;
}

void ClassicKdTree::within_box(double x, double y, double wt, double range, std::vector<std::uint32_t>& out) const {
  const Impl& m = *impl_;
  if (m.removed.empty()) return;
  std::vector<Point> found;
  m.tree.find_within_range(Point{{x, y, wt}, 0.0, 0}, range, std::back_inserter(found));
  for (const Point& p : found)
    if (!m.removed[p.index]) out.push_back(p.index);
}

}  // namespace mortonplan::detail
