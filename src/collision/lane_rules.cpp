#include "mortonplan/collision/lane_rules.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mortonplan/collision/detail/bvh.hpp"
#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan {
namespace {

/// Pieces of a motion that break the rule but are shorter than this are forgiven [map units].
constexpr double kSeam = 1e-4;

struct Span {
  double lo, hi;
};

constexpr double kInf = std::numeric_limits<double>::infinity();
/// The tolerance of a speed test [map units], the global speed limit's (MotionValidator).
constexpr double kSpeedSlack = 1e-9;

/// A stretch: a triangle of a lanelet with the direction of its centre line there and its limit.
struct Stretch {
  Vec2 v[3];
  double orient;  ///< +1 counter-clockwise, -1 clockwise
  Vec2 dir;       ///< m_i+1 - m_i (not normalised; zero: any direction)
  bool both_ways;
  double limit;  ///< [map units per time step]; +inf: none (or speed limits off)
  std::int64_t lanelet;
};

/// The polyline's points at the normalised arc-length parameters `at` (each in [0, 1], sorted,
/// containing the polyline's own parameters).
std::vector<Vec2> resample(const std::vector<Vec2>& line, const std::vector<double>& own,
                           const std::vector<double>& at) {
  std::vector<Vec2> out;
  out.reserve(at.size());
  std::size_t seg = 0;
  for (double u : at) {
    while (seg + 2 < line.size() && own[seg + 1] < u) ++seg;
    const double a = own[seg], b = own[seg + 1];
    if (u == a) {
      out.push_back(line[seg]);
    } else if (u == b) {
      out.push_back(line[seg + 1]);
    } else {
      out.push_back(lerp(line[seg], line[seg + 1], (u - a) / (b - a)));
    }
  }
  return out;
}

/// Normalised arc-length parameter of each point (0 .. 1; all 0 for a line of zero length).
std::vector<double> arc_parameters(const std::vector<Vec2>& line) {
  std::vector<double> u(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i) u[i] = u[i - 1] + norm(line[i] - line[i - 1]);
  const double total = u.back();
  for (double& x : u) x = total > 0.0 ? x / total : 0.0;
  if (total > 0.0) u.back() = 1.0;
  return u;
}

bool segments_cross(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
  const double o1 = cross(q - p, a - p), o2 = cross(q - p, b - p);
  const double o3 = cross(b - a, p - a), o4 = cross(b - a, q - a);
  return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

/// The parameter span of a + u (b - a), u in [0, 1], inside the closed triangle; false when empty.
bool triangle_span(const Stretch& t, Vec2 a, Vec2 b, Span& out) {
  return detail::convex_span(t.v, t.orient, a, b, &out.lo, &out.hi);
}

/// Sorts spans by their start and merges those that overlap or touch.
template <class Less>
void merge(std::vector<Span>& spans, Less less) {
  std::sort(spans.begin(), spans.end(), less);
  std::size_t n = 0;
  for (const Span& sp : spans) {
    if (n > 0 && sp.lo <= spans[n - 1].hi) {
      spans[n - 1].hi = std::max(spans[n - 1].hi, sp.hi);
    } else {
      spans[n++] = sp;
    }
  }
  spans.resize(n);
}

struct Scratch {
  std::vector<Span> good, bad, merged_bad;
  std::vector<std::uint32_t> bad_slot;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

std::optional<double> lanelet_speed_limit_mps(const Lanelet& lanelet, std::span<const TrafficSign> signs) {
  std::optional<double> limit = lanelet.speed_limit;
  const auto lower = [&](double v) {
    if (!limit || v < *limit) limit = v;
  };
  for (const std::int64_t ref : lanelet.traffic_sign_refs)
    for (const TrafficSign& sign : signs) {
      if (sign.id != ref) continue;
      for (const TrafficSignElement& e : sign.elements) {
        if (!is_speed_limit_sign(e.sign_id) || e.additional_values.empty()) continue;
        const auto v = parse_double(trim(e.additional_values.front(), kXmlWhitespace));
        if (v && v.value > 0.0) lower(v.value);  // the reader refuses others; a hand-made one is skipped
      }
    }
  return limit;
}

namespace {

/// The angle between direction u and d [rad], in [0, pi].
double angle_between(Vec2 u, Vec2 d) { return std::atan2(std::abs(cross(u, d)), dot(u, d)); }

}  // namespace

struct LaneRules::Impl {
  Options options;
  double cos_max = 0.0;            ///< cos(max angle), exactly 0 at 90 deg
  std::vector<Stretch> stretches;  ///< in BVH slot order
  detail::Bvh bvh;
  std::size_t limited = 0;  ///< lanelets with a speed limit

  bool direction_agrees(const Stretch& t, Vec2 d) const {
    if (!options.direction || (t.dir.x == 0.0 && t.dir.y == 0.0)) return true;
    const double along = dot(d, t.dir), need = norm(d) * norm(t.dir) * cos_max;
    return along >= need || (t.both_ways && -along >= need);
  }
  static bool speed_agrees(const Stretch& t, double len, double dt) { return len <= t.limit * dt + kSpeedSlack; }
  bool agrees(const Stretch& t, Vec2 d, double len, double dt) const {
    return direction_agrees(t, d) && speed_agrees(t, len, dt);
  }
  static double angle_deg(const Stretch& t, Vec2 d) { return angle_between(t.dir, d) * 180.0 / std::numbers::pi; }

  void add_lanelet(const Lanelet& l, std::span<const TrafficSign> signs) {
    const std::optional<double> mps = lanelet_speed_limit_mps(l, signs);
    limited += mps.has_value();
    const double limit = options.speed_limits && mps ? *mps * options.dt : kInf;
    bool both_ways = false;
    if (options.opposite_both_ways)
      for (const auto* n : {&l.adjacent_left, &l.adjacent_right})
        both_ways = both_ways || (*n && !(*n)->same_direction);
    std::vector<Vec2> left = l.left_bound, right = l.right_bound;
    if (left.size() != right.size()) {
      const std::vector<double> ul = arc_parameters(left), ur = arc_parameters(right);
      std::vector<double> at(ul);
      at.insert(at.end(), ur.begin(), ur.end());
      std::sort(at.begin(), at.end());
      at.erase(std::unique(at.begin(), at.end()), at.end());
      left = resample(l.left_bound, ul, at);
      right = resample(l.right_bound, ur, at);
    }
    for (std::size_t i = 0; i + 1 < left.size(); ++i) {
      const Vec2 A = right[i], B = right[i + 1], C = left[i + 1], D = left[i];
      // A bow tie (an edge crossing the opposite one) is no region: no stretch.
      if (segments_cross(A, B, C, D) || segments_cross(B, C, D, A)) continue;
      const Vec2 dir = (C + B) * 0.5 - (D + A) * 0.5;
      // The diagonal that separates the other two corners lies inside the quad.
      const double b_side = cross(C - A, B - A), d_side = cross(C - A, D - A);
      const bool use_ac = (b_side > 0 && d_side < 0) || (b_side < 0 && d_side > 0);
      const std::pair<std::array<Vec2, 3>, std::array<Vec2, 3>> tris =
          use_ac ? std::pair{std::array<Vec2, 3>{A, B, C}, std::array<Vec2, 3>{A, C, D}}
                 : std::pair{std::array<Vec2, 3>{A, B, D}, std::array<Vec2, 3>{B, C, D}};
      for (const std::array<Vec2, 3>& v : {tris.first, tris.second}) {
        const double area2 = cross(v[1] - v[0], v[2] - v[0]);
        if (area2 == 0.0) continue;  // no area: covers no stretch of a motion worth a rule
        stretches.push_back({{v[0], v[1], v[2]}, area2 > 0.0 ? 1.0 : -1.0, dir, both_ways, limit, l.id});
      }
    }
  }

  /// The first piece of a -> b that breaks the rule and is at least kSeam long, as [lo, hi].
  static Aabb3 query_box(Vec2 a, Vec2 b) {
    Aabb3 q;
    q.xy.expand(a);
    q.xy.expand(b);
    q.t0 = q.t1 = 0.0;
    return q;
  }

  std::optional<Span> broken(Vec2 a, Vec2 b, double dt, std::uint32_t* slot) const {
    const Vec2 d = b - a;
    const double len = norm(d);
    if (len == 0.0 || stretches.empty()) return std::nullopt;
    Scratch& sc = scratch();
    sc.good.clear();
    sc.bad.clear();
    sc.bad_slot.clear();
    bvh.visit(query_box(a, b), [&](std::uint32_t s) {
      Span sp;
      if (!triangle_span(stretches[s], a, b, sp)) return false;
      if (agrees(stretches[s], d, len, dt)) {
        sc.good.push_back(sp);
      } else {
        sc.bad.push_back(sp);
        sc.bad_slot.push_back(s);
      }
      return false;
    });
    if (sc.bad.empty()) return std::nullopt;
    const auto by_lo = [](const Span& x, const Span& y) { return x.lo < y.lo; };
    merge(sc.good, by_lo);
    sc.merged_bad = sc.bad;
    merge(sc.merged_bad, by_lo);
    // The first piece of the disagreeing spans' union that the agreeing spans leave uncovered.
    const double tol = kSeam / len;  // [parameter]
    std::optional<Span> first;
    std::size_t g = 0;
    for (const Span& bad : sc.merged_bad) {
      double at = bad.lo;
      while (g < sc.good.size() && sc.good[g].hi < at) ++g;
      for (std::size_t k = g; k < sc.good.size() && sc.good[k].lo <= bad.hi && at < bad.hi; ++k) {
        if (sc.good[k].lo - at >= tol) {
          first = Span{at, sc.good[k].lo};
          break;
        }
        at = std::max(at, sc.good[k].hi);
      }
      if (!first && bad.hi - at >= tol) first = Span{at, bad.hi};
      if (first) break;
    }
    if (first && slot) {
      const double mid = 0.5 * (first->lo + first->hi);
      for (std::size_t k = 0; k < sc.bad.size(); ++k)
        if (sc.bad[k].lo <= mid && mid <= sc.bad[k].hi) *slot = sc.bad_slot[k];
    }
    return first;
  }
};

LaneRules::LaneRules() : impl_(std::make_unique<Impl>()) {}

LaneRules::LaneRules(std::span<const Lanelet> lanelets, std::span<const TrafficSign> signs, const Options& options,
                     const Deadline& deadline)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.options.max_angle_deg = std::clamp(options.max_angle_deg, 0.0, 180.0);
  m.cos_max = m.options.max_angle_deg == 90.0 ? 0.0 : std::cos(m.options.max_angle_deg * std::numbers::pi / 180.0);
  if (m.options.max_angle_deg == 180.0) m.cos_max = -1.0;
  if (!options.direction && !options.speed_limits) return;
  for (const Lanelet& l : lanelets) {
    deadline.check("the lane rules build");
    m.add_lanelet(l, signs);
  }
  if (!options.direction &&
      std::all_of(m.stretches.begin(), m.stretches.end(), [](const Stretch& t) { return t.limit == kInf; }))
    m.stretches.clear();  // no limit to keep and no direction: nothing binds
  std::vector<Aabb3> boxes(m.stretches.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (const Vec2& v : m.stretches[i].v) boxes[i].xy.expand(v);
    boxes[i].t0 = boxes[i].t1 = 0.0;
  }
  m.bvh = detail::Bvh(boxes, 4, &deadline);
  std::vector<Stretch> sorted;
  sorted.reserve(m.stretches.size());
  for (std::uint32_t i : m.bvh.order()) sorted.push_back(m.stretches[i]);
  m.stretches = std::move(sorted);
}

LaneRules::~LaneRules() = default;
LaneRules::LaneRules(LaneRules&&) noexcept = default;
LaneRules& LaneRules::operator=(LaneRules&&) noexcept = default;

bool LaneRules::empty() const { return impl_->stretches.empty(); }
std::size_t LaneRules::stretch_count() const { return impl_->stretches.size(); }
const LaneRules::Options& LaneRules::options() const { return impl_->options; }

std::size_t LaneRules::limited_lanelets() const { return impl_->limited; }

bool LaneRules::allows(Vec2 a, Vec2 b, double dt) const { return !impl_->broken(a, b, dt, nullptr).has_value(); }

std::optional<LaneRules::Breach> LaneRules::breach(Vec2 a, Vec2 b, double dt) const {
  std::uint32_t slot = 0;
  const std::optional<Span> piece = impl_->broken(a, b, dt, &slot);
  if (!piece) return std::nullopt;
  const Stretch& t = impl_->stretches[slot];
  const Vec2 d = b - a;
  const bool direction = !impl_->direction_agrees(t, d);
  return Breach{0.5 * (piece->lo + piece->hi), t.lanelet,    direction ? Rule::Direction : Rule::SpeedLimit,
                Impl::angle_deg(t, d),         norm(d) / dt, t.limit};
}

double LaneRules::speed_bound(Vec2 a, Vec2 b) const {
  const Impl& m = *impl_;
  double bound = kInf;
  if (!m.options.speed_limits || m.stretches.empty()) return bound;
  m.bvh.visit(Impl::query_box(a, b), [&](std::uint32_t s) {
    const Stretch& t = m.stretches[s];
    Span sp;
    if (t.limit < bound && triangle_span(t, a, b, sp)) bound = t.limit;
    return false;
  });
  return bound;
}

Vec2 LaneRules::steer_direction(Vec2 p, Vec2 d) const {
  const Impl& m = *impl_;
  if (!m.options.direction || m.stretches.empty() || (d.x == 0.0 && d.y == 0.0)) return d;
  // The stretch at p whose direction (either way, where it may be driven both ways) is nearest d.
  double best = kInf;
  Vec2 toward{};
  bool agreed = false;
  m.bvh.visit(Impl::query_box(p, p), [&](std::uint32_t s) {
    const Stretch& t = m.stretches[s];
    Span sp;
    if (!triangle_span(t, p, p, sp)) return false;
    if (m.direction_agrees(t, d)) {
      agreed = true;
      return true;  // stops the visit
    }
    for (const Vec2 u : {t.dir, t.both_ways ? Vec2{-t.dir.x, -t.dir.y} : t.dir}) {
      const double a = angle_between(u, d);
      if (a < best) {
        best = a;
        toward = u;
      }
    }
    return false;
  });
  if (agreed || best == kInf) return d;
  // Turn the unit direction of `toward` by 0.9 of the allowed angle, on d's side of it.
  const double turn = 0.9 * m.options.max_angle_deg * std::numbers::pi / 180.0;
  const double side = cross(toward, d) >= 0.0 ? 1.0 : -1.0;
  return rotate(toward * (norm(d) / norm(toward)), std::cos(turn), side * std::sin(turn));
}

}  // namespace mortonplan
