#include "mortonplan/nn/kd_tree_index.hpp"

#include <array>
#include <cassert>

#include <nanoflann.hpp>

namespace mortonplan {
namespace {

// nanoflann dataset adaptor over our own point store (x, y, w*t).
struct PointCloud {
  std::vector<std::array<double, 3>> pts;
  std::vector<double> t;  // unscaled time, for the filter
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t idx, std::size_t dim) const { return pts[idx][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// Result set keeping the single nearest point that satisfies t < t_query.
class ForwardTimeResult {
 public:
  using DistanceType = double;
  using IndexType = std::size_t;

  ForwardTimeResult(const std::vector<double>& t, double t_query) : t_(t), tq_(t_query) {}
  bool full() const { return found_; }
  double worstDist() const { return best_; }
  bool addPoint(double dist, std::size_t index) {
    if (dist < best_ && t_[index] < tq_) {
      best_ = dist;
      index_ = index;
      found_ = true;
    }
    return true;
  }
  bool found() const { return found_; }
  std::size_t index() const { return index_; }

 private:
  const std::vector<double>& t_;
  double tq_;
  double best_ = std::numeric_limits<double>::infinity();
  std::size_t index_ = 0;
  bool found_ = false;
};

using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud,
                                                        3, std::size_t>;

}  // namespace

struct KdTreeIndex::Impl {
  double w;
  PointCloud cloud;
  Tree tree;
  explicit Impl(double time_weight)
      : w(time_weight), tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10), std::size_t{1} << 26) {}
};

KdTreeIndex::KdTreeIndex(double time_weight) : impl_(std::make_unique<Impl>(time_weight)) {}
KdTreeIndex::~KdTreeIndex() = default;
KdTreeIndex::KdTreeIndex(KdTreeIndex&&) noexcept = default;
KdTreeIndex& KdTreeIndex::operator=(KdTreeIndex&&) noexcept = default;

std::uint32_t KdTreeIndex::add(const StateXYT& s) {
  const std::size_t i = impl_->cloud.pts.size();
  impl_->cloud.pts.push_back({s.x, s.y, s.t * impl_->w});
  impl_->cloud.t.push_back(s.t);
  impl_->tree.addPoints(i, i);
  return static_cast<std::uint32_t>(i);
}

void KdTreeIndex::remove(std::uint32_t i) {
  assert(i < impl_->cloud.pts.size());
  impl_->tree.removePoint(i);
}

std::size_t KdTreeIndex::size() const { return impl_->cloud.pts.size(); }

std::optional<NearestResult> KdTreeIndex::nearest_before(const StateXYT& q) const {
  const double query[3] = {q.x, q.y, q.t * impl_->w};
  ForwardTimeResult result(impl_->cloud.t, q.t);
  impl_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  if (!result.found()) return std::nullopt;
  // Report the distance in the planners' metric (the tree's scaled coordinates round differently).
  const auto& p = impl_->cloud.pts[result.index()];
  const StateXYT s{p[0], p[1], impl_->cloud.t[result.index()]};
  return NearestResult{static_cast<std::uint32_t>(result.index()), distance2_xyt(s, q, impl_->w)};
}

}  // namespace mortonplan
