#include "mortonplan/nn/kd_tree_index.hpp"

#include <array>
#include <bit>
#include <cassert>
#include <chrono>
#include <limits>
// nanoflann's dynamic adaptor copies sub-indices whose root_bbox is not yet set (it is computed on
// the first build); GCC flags that copy where it inlines a constructor. Not a bug in our code.
// (clang has no such warning and would warn about the unknown group.)
#pragma GCC diagnostic push
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>
#pragma GCC diagnostic pop

namespace mortonplan {
namespace {

// The tree's own coordinates are (x, y, s*t): s (the split scale) only shapes the partition,
// since nanoflann cuts the dimension of widest spread. Distances are always computed in the
// planners' metric (x, y, w*t).
struct PointCloud {
  std::vector<std::array<double, 3>> pts;  // (x, y, s*t)
  std::vector<double> t;                   // unscaled time [time steps]
  std::vector<unsigned char> removed;      // 1 = removed, never returned
  double w_over_s = 1.0;                   // maps a difference of stored time coordinates to w * dt
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t idx, std::size_t dim) const { return pts[idx][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// Penalty for a cut or box bound strictly later than the query in time: every point beyond it has
// t >= bound > query t and can never be returned, so nanoflann prunes that branch. Finite, so sums
// stay finite; far above any real squared distance and above kNoResult.
constexpr double kLaterPenalty = 1e300;
constexpr double kNoResult = 1e299;

// Squared distance in (x, y, w*t), plus the forward-time pruning above. nanoflann uses
// accum_dist(a, b, dim) only for the distance from the query coordinate `a` to a cut/bound `b`;
// it must be a lower bound of the true distance to anything beyond b (underestimates are safe).
struct ForwardTimeL2 {
  using ElementType = double;
  using DistanceType = double;
  const PointCloud& data;
  explicit ForwardTimeL2(const PointCloud& d) : data(d) {}
  double evalMetric(const double* a, std::size_t b_idx, std::size_t) const {
    const auto& p = data.pts[b_idx];
    const double dx = a[0] - p[0], dy = a[1] - p[1], dt = (a[2] - p[2]) * data.w_over_s;
    return dx * dx + dy * dy + dt * dt;
  }
  template <class U, class V>
  double accum_dist(const U a, const V b, std::size_t dim) const {
    if (dim == 2) {
      if (b > a) return kLaterPenalty;
      const double d = (a - b) * data.w_over_s;
      return d * d;
    }
    return (a - b) * (a - b);
  }
};

// Result set keeping the single nearest point that satisfies t < t_query.
class ForwardTimeResult {
 public:
  using DistanceType = double;
  using IndexType = std::size_t;

  ForwardTimeResult(const PointCloud& c, double t_query) : t_(c.t), removed_(c.removed), tq_(t_query) {}
  bool full() const { return found_; }
  double worstDist() const { return best_; }
  bool addPoint(double dist, std::size_t index) {
    if (dist < best_ && t_[index] < tq_ && !removed_[index]) {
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
  const std::vector<unsigned char>& removed_;
  double tq_;
  double best_ = kNoResult;
  std::size_t index_ = 0;
  bool found_ = false;
};

using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<ForwardTimeL2, PointCloud, 3, std::size_t>;

// The metric (x, y, w*t) without the forward-time pruning, for range queries.
struct PlainL2 {
  using ElementType = double;
  using DistanceType = double;
  const PointCloud& data;
  explicit PlainL2(const PointCloud& d) : data(d) {}
  double evalMetric(const double* a, std::size_t b_idx, std::size_t n) const {
    return ForwardTimeL2(data).evalMetric(a, b_idx, n);
  }
  template <class U, class V>
  double accum_dist(const U a, const V b, std::size_t dim) const {
    const double d = dim == 2 ? (a - b) * data.w_over_s : a - b;
    return d * d;
  }
};

// Result set collecting every point not removed within radius r of q in the planners' metric. The
// tree's squared distances round differently from distance2_xyt: it accepts a hair wider and
// decides by distance2_xyt.
class WithinResult {
 public:
  using DistanceType = double;
  using IndexType = std::size_t;
  WithinResult(const PointCloud& c, const StateXYT& q, double w, double r, std::vector<NearestResult>& out)
      : c_(c), q_(q), w_(w), r2_(r * r), bound_(r * r * (1.0 + 1e-9) + 1e-300), out_(out) {}
  bool full() const { return true; }
  double worstDist() const { return bound_; }
  bool addPoint(double dist, std::size_t i) {
    if (dist > bound_ || c_.removed[i]) return true;
    const double d2 = distance2_xyt({c_.pts[i][0], c_.pts[i][1], c_.t[i]}, q_, w_);
    if (d2 <= r2_) out_.push_back({static_cast<std::uint32_t>(i), d2});
    return true;
  }

 private:
  const PointCloud& c_;
  StateXYT q_;
  double w_, r2_, bound_;
  std::vector<NearestResult>& out_;
};

using RangeTree = nanoflann::KDTreeSingleIndexDynamicAdaptor<PlainL2, PointCloud, 3, std::size_t>;

}  // namespace

// Points are handed to nanoflann in batches of this size; the newest < kBatch are scanned.
constexpr std::size_t kBatch = 32;
// Rebuilds of at least this many points (about 0.3 ms) are timed and may be put off (set_deadline).
constexpr std::size_t kWatchedRebuild = 4096;

struct KdTreeIndex::Impl {
  double w;
  double s;
  std::size_t flushed = 0;  // points [0, flushed) are in the tree
  PointCloud cloud;
  Tree tree;
  std::unique_ptr<RangeTree> range;  // enable_range_queries(): the same points, no time pruning
  std::size_t range_count = 0;       // points [0, range_count) are in `range`
  const Deadline* deadline = nullptr;
  double ns_per_point = 0.0;  // of the last rebuild of >= kWatchedRebuild points; 0 = none yet

  /// Whether the batch [flushed, n) may be handed to nanoflann now (see set_deadline).
  bool may_flush(std::size_t n) const {
    if (deadline == nullptr || !deadline->bounded()) return true;
    const std::size_t rebuild = rebuild_size(n);
    if (rebuild < kWatchedRebuild) return true;
    if (ns_per_point <= 0.0) return !deadline->expired();
    const auto predicted =
        std::chrono::nanoseconds(static_cast<long long>(ns_per_point * static_cast<double>(rebuild)));
    return Deadline::Clock::now() + predicted < deadline->end();
  }
  /// The largest sub-tree nanoflann rebuilds when the points [flushed, n) are added: 2^k for the
  /// count in (flushed, n] with the most trailing zero bits.
  std::size_t rebuild_size(std::size_t n) const {
    const std::size_t x = n & ~(std::bit_floor(n ^ flushed) - 1);
    return std::size_t{1} << std::countr_zero(x);
  }
  Impl(double time_weight, double split_scale)
      : w(time_weight),
        s(split_scale),
        cloud{{}, {}, {}, time_weight / split_scale},
        tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(8), std::size_t{1} << 26) {}
};

KdTreeIndex::KdTreeIndex(double time_weight, double time_split_scale)
    : impl_(std::make_unique<Impl>(time_weight, time_split_scale > 0.0 ? time_split_scale : time_weight)) {}
KdTreeIndex::~KdTreeIndex() = default;
KdTreeIndex::KdTreeIndex(KdTreeIndex&&) noexcept = default;
KdTreeIndex& KdTreeIndex::operator=(KdTreeIndex&&) noexcept = default;

std::uint32_t KdTreeIndex::add(const StateXYT& s) {
  PointCloud& c = impl_->cloud;
  const std::size_t i = c.pts.size();
  c.pts.push_back({s.x, s.y, s.t * impl_->s});
  c.t.push_back(s.t);
  c.removed.push_back(0);
  // nanoflann rebuilds its sub-trees once per addPoints call: insert in aligned batches.
  if (c.pts.size() - impl_->flushed >= kBatch && impl_->may_flush(c.pts.size())) {
    const std::size_t rebuild = impl_->rebuild_size(c.pts.size());
    const bool timed = impl_->deadline != nullptr && rebuild >= kWatchedRebuild;
    const auto start = timed ? Deadline::Clock::now() : Deadline::Clock::time_point{};
    impl_->tree.addPoints(impl_->flushed, c.pts.size() - 1);
    if (impl_->range && impl_->range_count < c.pts.size()) {
      impl_->range->addPoints(impl_->range_count, c.pts.size() - 1);
      impl_->range_count = c.pts.size();
    }
    impl_->flushed = c.pts.size();
    if (timed) {
      // n log n: a rebuild of twice the points costs a little more than twice; 1.25 covers it.
      const std::chrono::duration<double, std::nano> took = Deadline::Clock::now() - start;
      impl_->ns_per_point = 1.25 * took.count() / static_cast<double>(rebuild);
    }
  }
  return static_cast<std::uint32_t>(i);
}

void KdTreeIndex::set_deadline(const Deadline* deadline) { impl_->deadline = deadline; }

void KdTreeIndex::reserve(std::size_t n) {
  impl_->cloud.pts.reserve(n);
  impl_->cloud.t.reserve(n);
  impl_->cloud.removed.reserve(n);
}

void KdTreeIndex::remove(std::uint32_t i) {
  assert(i < impl_->cloud.pts.size());
  impl_->cloud.removed[i] = 1;
}

std::size_t KdTreeIndex::size() const { return impl_->cloud.pts.size(); }

std::optional<NearestResult> KdTreeIndex::nearest_before(const StateXYT& q) const {
  const double query[3] = {q.x, q.y, q.t * impl_->s};
  ForwardTimeResult result(impl_->cloud, q.t);
  // The pending (most recent) points first: they are scanned linearly and usually lie on the
  // tree's frontier, so they give the kd-tree search a tight initial bound.
  const PointCloud& c = impl_->cloud;
  for (std::size_t i = impl_->flushed; i < c.pts.size(); ++i)
    result.addPoint(ForwardTimeL2(c).evalMetric(query, i, 3), i);
  if (impl_->flushed > 0) impl_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  if (!result.found()) return std::nullopt;
  // Report the distance in the planners' metric (the scaled coordinates round differently).
  const auto& p = impl_->cloud.pts[result.index()];
  const StateXYT s{p[0], p[1], impl_->cloud.t[result.index()]};
  return NearestResult{static_cast<std::uint32_t>(result.index()), distance2_xyt(s, q, impl_->w)};
}

void KdTreeIndex::enable_range_queries() {
  if (impl_->range) return;
  // nanoflann's dynamic adaptor indexes every point the cloud already has when it is constructed.
  impl_->range =
      std::make_unique<RangeTree>(3, impl_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(8), std::size_t{1} << 26);
  impl_->range_count = impl_->cloud.pts.size();
}

void KdTreeIndex::within(const StateXYT& q, double r, std::vector<NearestResult>& out) const {
  assert(impl_->range && "enable_range_queries() first");
  const PointCloud& c = impl_->cloud;
  const double query[3] = {q.x, q.y, q.t * impl_->s};
  WithinResult result(c, q, impl_->w, r, out);
  for (std::size_t i = impl_->range_count; i < c.pts.size(); ++i)
    result.addPoint(PlainL2(c).evalMetric(query, i, 3), i);
  if (impl_->range_count > 0) impl_->range->findNeighbors(result, query, nanoflann::SearchParams());
}

}  // namespace mortonplan
