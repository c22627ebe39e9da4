#include "mortonplan/planner/refine.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "mortonplan/core/vehicle.hpp"

namespace mortonplan {
namespace {

// Relative margin a shortcut must gain in length_xyt, so rounding never counts as progress.
constexpr double kGainTol = 1e-12;

double dist_xy(const StateXYT& a, const StateXYT& b) { return norm(b.xy() - a.xy()); }
double dist_xyt(const StateXYT& a, const StateXYT& b, double w) {
  const double dt = (b.t - a.t) * w;
  return std::sqrt(norm2(b.xy() - a.xy()) + dt * dt);
}

// Uniform in [0, 1) from the top 53 bits: identical on every platform (unlike std distributions).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

class Refiner {
 public:
  Refiner(const MotionValidator& v, const RefineOptions& o, RefineStats& s) : validator_(v), opt_(o), stats_(s) {}

  /// A shortcut motion is taken only when the validator accepts it, and none once the deadline
  /// passed (a clock read costs about 60 ns against a few microseconds for a check).
  bool ok(const StateXYT& a, const StateXYT& b) {
    if (stats_.stopped_at_deadline || opt_.deadline.expired()) {
      stats_.stopped_at_deadline = true;
      return false;
    }
    ++stats_.checks;
    return !validator_.motion_fault(a, b).has_value();
  }

  /// One greedy pass. Invariant: the rest of the path is cur -> p[k] -> ... -> p[n-1] and the motion
  /// cur -> p[k] is either a motion of p or one the validator accepted.
  Path greedy_pass(const Path& p) {
    const std::size_t n = p.size();
    Path out;
    out.reserve(n);
    out.push_back(p[0]);
    StateXYT cur = p[0];
    std::size_t k = 1;
    while (k < n) {
      const std::size_t j = farthest_vertex(p, cur, k);
      if (j > k) ++stats_.shortcuts;
      if (j == n - 1) {
        out.push_back(p[n - 1]);
        break;
      }
      if (const auto q = farthest_interior(cur, p[j], p[j + 1])) {
        if (j == k) ++stats_.shortcuts;
        cur = *q;
      } else {
        cur = p[j];
      }
      out.push_back(cur);
      k = j + 1;
    }
    return out;
  }

  /// Random shortcuts between two points drawn uniformly by length_xyt along the path.
  void random_phase(Path& p) {
    std::mt19937_64 rng(opt_.seed);
    const double w = opt_.time_weight;
    std::vector<double> cum;
    bool dirty = true;
    for (std::size_t attempt = 0; attempt < opt_.random_attempts; ++attempt) {
      if (p.size() < 3) return;
      if (dirty) {
        cum.assign(p.size(), 0.0);
        for (std::size_t i = 1; i < p.size(); ++i) cum[i] = cum[i - 1] + dist_xyt(p[i - 1], p[i], w);
        dirty = false;
      }
      const double total = cum.back();
      double u = unit(rng) * total, v = unit(rng) * total;
      if (u > v) std::swap(u, v);
      const std::size_t ka = segment_at(cum, u), kb = segment_at(cum, v);
      if (kb <= ka) continue;  // both in one segment: nothing to cut
      // The new sub-path pa -> pb replaces pa -> p[ka+1] -> ... -> p[kb] -> pb.
      StateXYT pa = p[ka], pb = p[kb + 1];
      bool insert_a = false, insert_b = false;
      if (opt_.interior_steps > 0) {
        const double la = cum[ka + 1] - cum[ka], lb = cum[kb + 1] - cum[kb];
        const double sa = la > 0 ? (u - cum[ka]) / la : 0.0, sb = lb > 0 ? (v - cum[kb]) / lb : 1.0;
        if (sa > 0.0 && sa < 1.0) pa = lerp(p[ka], p[ka + 1], sa), insert_a = true;
        if (sb > 0.0 && sb < 1.0) pb = lerp(p[kb], p[kb + 1], sb), insert_b = true;
        if (!insert_a) pa = p[ka];
        if (!insert_b) pb = p[kb + 1];
      }
      // Length test first (cheap): the old piece from pa to pb against the straight motion.
      double old_xy = dist_xy(pa, p[ka + 1]) + dist_xy(p[kb], pb);
      double old_xyt = dist_xyt(pa, p[ka + 1], w) + dist_xyt(p[kb], pb, w);
      for (std::size_t i = ka + 1; i < kb; ++i) {
        old_xy += dist_xy(p[i], p[i + 1]);
        old_xyt += dist_xyt(p[i], p[i + 1], w);
      }
      const double new_xyt = dist_xyt(pa, pb, w);
      if (!(new_xyt < old_xyt - kGainTol * (1.0 + old_xyt)) || dist_xy(pa, pb) > old_xy) continue;
      if (!ok(pa, pb)) continue;
      if (insert_a && !ok(p[ka], pa)) continue;
      if (insert_b && !ok(pb, p[kb + 1])) continue;
      Path next;
      next.reserve(p.size() + 2);
      next.insert(next.end(), p.begin(), p.begin() + static_cast<std::ptrdiff_t>(ka + 1));
      if (insert_a) next.push_back(pa);
      if (insert_b) next.push_back(pb);
      next.insert(next.end(), p.begin() + static_cast<std::ptrdiff_t>(kb + 1), p.end());
      p = std::move(next);
      dirty = true;
      ++stats_.shortcuts;
    }
  }

 private:
  /// The segment index k with cum[k] <= s < cum[k+1] (the last segment for s = total).
  static std::size_t segment_at(const std::vector<double>& cum, double s) {
    const auto it = std::upper_bound(cum.begin(), cum.end(), s);
    const std::size_t idx = static_cast<std::size_t>(it - cum.begin());
    return std::clamp<std::size_t>(idx == 0 ? 0 : idx - 1, 0, cum.size() - 2);
  }

  /// The largest j in [k, n-1] found for which cur -> p[j] is valid (j = k is trusted). Validity is
  /// not monotone in j: exponential then binary search is a heuristic, every j > k returned is verified.
  std::size_t farthest_vertex(const Path& p, const StateXYT& cur, std::size_t k) {
    const std::size_t last = p.size() - 1;
    std::size_t lo = k, hi = last + 1;  // lo verified (or trusted), hi failed (or past the end)
    for (std::size_t step = 1; lo < last;) {
      const std::size_t c = std::min(lo + step, last);
      if (ok(cur, p[c])) {
        lo = c;
        step *= 2;
      } else {
        hi = c;
        break;
      }
    }
    while (hi <= last && hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (ok(cur, p[mid]))
        lo = mid;
      else
        hi = mid;
    }
    return lo;
  }

  /// The farthest point q on b -> c (at its interpolated time) found by bisection such that
  /// cur -> q and q -> c are both valid; nullopt when none was found or it would not shorten.
  std::optional<StateXYT> farthest_interior(const StateXYT& cur, const StateXYT& b, const StateXYT& c) {
    std::optional<StateXYT> best;
    double lo = 0.0, hi = 1.0;
    for (std::size_t i = 0; i < opt_.interior_steps; ++i) {
      const double mid = 0.5 * (lo + hi);
      const StateXYT q = lerp(b, c, mid);
      if (ok(cur, q) && ok(q, c)) {
        lo = mid;
        best = q;
      } else {
        hi = mid;
      }
    }
    if (!best) return std::nullopt;
    const double w = opt_.time_weight;
    const double old_xyt = dist_xyt(cur, b, w) + dist_xyt(b, *best, w);
    if (!(dist_xyt(cur, *best, w) < old_xyt - kGainTol * (1.0 + old_xyt))) return std::nullopt;
    if (dist_xy(cur, *best) > dist_xy(cur, b) + dist_xy(b, *best)) return std::nullopt;
    return best;
  }

  const MotionValidator& validator_;
  const RefineOptions& opt_;
  RefineStats& stats_;
};

/// Greedy passes until one gains nothing (relative 1e-9 in length_xyt) or max_rounds.
void greedy_rounds(Refiner& r, Path& p, const RefineOptions& opt) {
  for (std::size_t round = 0; round < opt.max_rounds; ++round) {
    const double before = length_xyt(p, opt.time_weight);
    const std::size_t size_before = p.size();
    p = r.greedy_pass(p);
    const double after = length_xyt(p, opt.time_weight);
    if (p.size() == size_before && !(after < before - 1e-9 * (1.0 + before))) break;
  }
}

}  // namespace

Path refine_path(const MotionValidator& validator, const Path& path, const RefineOptions& options, RefineStats* stats) {
  RefineStats local;
  RefineStats& st = stats ? *stats : local;
  st = RefineStats{};
  st.waypoints_before = path.size();
  st.length_xy_before = length_xy(path);
  st.length_xyt_before = length_xyt(path, options.time_weight);
  if (path.empty()) return path;
  // The part refined: waypoints 0 .. end; with keep_arrival, end is the start of the last motion that
  // moves in the plane, and the waypoints after it are kept as they are.
  std::size_t end = path.size() - 1;
  if (options.keep_arrival) {
    while (end > 0 && path[end].x == path[end - 1].x && path[end].y == path[end - 1].y) --end;
    if (end > 0) --end;
  }
  Path out(path.begin(), path.begin() + std::ptrdiff_t(end) + 1);
  if (out.size() >= 3) {
    Refiner r(validator, options, st);
    greedy_rounds(r, out, options);
    r.random_phase(out);
    greedy_rounds(r, out, options);
    assert(out.front() == path.front() && out.back() == path[end]);
  }
  out.insert(out.end(), path.begin() + std::ptrdiff_t(end) + 1, path.end());
  // Rounding guard: the contract promises no length increase in either metric.
  if (length_xy(out) > st.length_xy_before || length_xyt(out, options.time_weight) > st.length_xyt_before) {
    out = path;
    st.shortcuts = 0;
  }
  st.waypoints_after = out.size();
  st.length_xy_after = length_xy(out);
  st.length_xyt_after = length_xyt(out, options.time_weight);
  return out;
}

void refine_trajectory(const MotionValidator& validator, Path& path, std::vector<Vec2>& velocity,
                       double initial_heading, const RefineOptions& options, RefineStats* stats) {
  RefineStats local;
  RefineStats& st = stats ? *stats : local;
  st.waypoints_before = path.size();
  st.length_xy_before = length_xy(path);
  st.length_xyt_before = length_xyt(path, options.time_weight);
  const double amax = validator.constraints().max_accel;
  std::mt19937_64 rng(options.seed);
  Path cand;
  std::vector<Vec2> cand_v;
  for (std::size_t attempt = 0; attempt < options.random_attempts && path.size() >= 3; ++attempt) {
    if (options.deadline.expired()) {
      st.stopped_at_deadline = true;
      break;
    }
    const std::size_t n = path.size();
    std::size_t i = static_cast<std::size_t>(rng() % n), j = static_cast<std::size_t>(rng() % n);
    if (i > j) std::swap(i, j);
    if (j - i < 2) continue;
    const int steps = static_cast<int>(j - i);
    const PmConnection k = pm_connect(path[i].xy(), velocity[i], path[j].xy(), velocity[j], steps);
    if (norm(k.a1) > amax || norm(k.a2) > amax) continue;
    cand.assign(1, path[i]);
    cand_v.assign(1, velocity[i]);
    for (int s = 0; s < steps; ++s) {
      const Vec2 a = s < k.first ? k.a1 : k.a2;
      const Vec2 v = cand_v.back() + a;
      const Vec2 p = cand.back().xy() + (cand_v.back() + v) * 0.5;
      cand.push_back({p.x, p.y, path[i].t + s + 1});
      cand_v.push_back(v);
    }
    cand.back() = path[j];  // exactly the kept state (rounding of the steps)
    cand_v.back() = velocity[j];
    if (!(length_xy(cand) < length_xy(std::vector<StateXYT>(path.begin() + i, path.begin() + j + 1)))) continue;
    // The heading at rest before state i: the last heading moved in (the initial one before any).
    double heading = initial_heading;
    for (std::size_t q = i + 1; q-- > 0;)
      if (norm(velocity[q]) > 0.0) {
        heading = pm_orientation(velocity[q]);
        break;
      }
    bool ok = true;
    for (std::size_t s = 0; s + 1 < cand.size() && ok; ++s) {
      ++st.checks;
      ok = !validator.pm_step_fault(cand[s], cand_v[s], cand[s + 1], cand_v[s + 1], heading);
      heading = pm_heading(cand_v[s + 1], heading);
    }
    if (!ok) continue;
    std::copy(cand.begin() + 1, cand.end() - 1, path.begin() + i + 1);
    std::copy(cand_v.begin() + 1, cand_v.end() - 1, velocity.begin() + i + 1);
    ++st.shortcuts;
  }
  st.waypoints_after = path.size();
  st.length_xy_after = length_xy(path);
  st.length_xyt_after = length_xyt(path, options.time_weight);
}

}  // namespace mortonplan
