// The traffic rules on every shared CommonRoad scenario, under the defaults `plan` uses: every
// returned path passes the validator and an independent check written here from
// docs/semantics.md ("Traffic rules"): lane direction and speed limits by dense sampling against
// the lanelets' quads (point in quadrilateral, no triangles, no clipping), traffic lights by the
// crossing of each stop line computed in closed form and the light's colour by a walk of its cycle,
// and the goal's speed and heading from the last motions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/service/run_config.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

double cross2(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

/// p inside the quadrilateral q (either orientation), `margin` inside its edges (negative: outside
/// by at most that much counts as inside). For convex quads; a non-convex one is tested as the
/// union of its two triangles along each diagonal (over-approximating, which only weakens the check).
bool in_quad(const Vec2 (&q)[4], Vec2 p, double margin) {
  const auto in_tri = [&](Vec2 a, Vec2 b, Vec2 c) {
    const double area = cross2(b - a, c - a);
    if (area == 0.0) return false;
    const double s = area > 0 ? 1.0 : -1.0;
    for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const Vec2 e = v - u;
      if (s * cross2(e, p - u) / std::hypot(e.x, e.y) < margin) return false;
    }
    return true;
  };
  return in_tri(q[0], q[1], q[2]) || in_tri(q[0], q[2], q[3]) || in_tri(q[1], q[2], q[3]) || in_tri(q[0], q[1], q[3]);
}

struct Quad {
  Vec2 v[4];
  Vec2 dir;      // the centre line's direction there
  double limit;  // [m/s]; +inf: none
  bool known;    // false: a lanelet whose bounds differ in point count (taken as agreeing)
};

double limit_of(const Scenario& s, const Lanelet& l) {
  double limit = l.speed_limit ? *l.speed_limit : INFINITY;
  for (const std::int64_t ref : l.traffic_sign_refs)
    for (const TrafficSign& t : s.traffic_signs)
      if (t.id == ref)
        for (const TrafficSignElement& e : t.elements)
          if ((e.sign_id == "274" || e.sign_id == "R2-1") && !e.additional_values.empty())
            limit = std::min(limit, std::stod(e.additional_values[0]));
  return limit;
}

std::vector<Quad> quads_of(const Scenario& s) {
  std::vector<Quad> out;
  for (const Lanelet& l : s.lanelets) {
    const double limit = limit_of(s, l);
    if (l.left_bound.size() != l.right_bound.size()) {
      // Unknown directions: the lanelet's bounding quads only, taken as agreeing.
      for (std::size_t i = 0; i + 1 < std::max(l.left_bound.size(), l.right_bound.size()); ++i) {
        const std::size_t a = std::min(i, l.left_bound.size() - 1), b = std::min(i, l.right_bound.size() - 1);
        const std::size_t a1 = std::min(i + 1, l.left_bound.size() - 1), b1 = std::min(i + 1, l.right_bound.size() - 1);
        out.push_back({{l.right_bound[b], l.right_bound[b1], l.left_bound[a1], l.left_bound[a]}, {}, limit, false});
      }
      continue;
    }
    for (std::size_t i = 0; i + 1 < l.left_bound.size(); ++i) {
      const Vec2 m0 = (l.left_bound[i] + l.right_bound[i]) * 0.5,
                 m1 = (l.left_bound[i + 1] + l.right_bound[i + 1]) * 0.5;
      out.push_back(
          {{l.right_bound[i], l.right_bound[i + 1], l.left_bound[i + 1], l.left_bound[i]}, m1 - m0, limit, true});
    }
  }
  return out;
}

/// The colour of `light` during step k, by walking its cycle from the offset.
LightColor colour(const TrafficLight& light, long long k) {
  long long length = 0;
  for (const LightPhase& p : light.cycle) length += p.duration;
  long long at = ((k - light.time_offset) % length + length) % length;
  for (const LightPhase& p : light.cycle) {
    if (at < p.duration) return p.color;
    at -= p.duration;
  }
  return LightColor::Inactive;
}

/// Red or red-and-yellow at instant t: during the step of t, or of t - 1 when t is integral (a
/// phase binds on its closed interval).
bool red_at(const TrafficLight& light, double t) {
  const auto binds = [&](long long k) {
    const LightColor c = colour(light, k);
    return c == LightColor::Red || c == LightColor::RedYellow;
  };
  const auto k = static_cast<long long>(std::floor(t));
  return light.active && (binds(k) || (static_cast<double>(k) == t && binds(k - 1)));
}

std::string independent_check(const Scenario& s, const PlanningProblem& problem, const Constraints& c,
                              const Path& path) {
  const std::vector<Quad> quads = quads_of(s);
  const double cos_max = c.lane_angle_deg == 90.0 ? 0.0 : std::cos(c.lane_angle_deg * std::numbers::pi / 180.0);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const StateXYT& a = path[i];
    const StateXYT& b = path[i + 1];
    const Vec2 d = b.xy() - a.xy();
    const double len = std::hypot(d.x, d.y), mps = len / (b.t - a.t) / s.dt;
    const std::string at = "motion " + std::to_string(i);
    if (len > 0.0 && (c.lane_direction || c.speed_limits)) {
      const auto agrees = [&](const Quad& q) {
        if (!q.known) return true;
        const bool dir_ok = !c.lane_direction || (q.dir.x == 0 && q.dir.y == 0) ||
                            d.x * q.dir.x + d.y * q.dir.y >= len * std::hypot(q.dir.x, q.dir.y) * cos_max;
        const bool speed_ok = !c.speed_limits || mps <= q.limit * (1 + 1e-9) + 1e-9 / s.dt;
        return dir_ok && speed_ok;
      };
      // The quads near the motion.
      std::vector<const Quad*> near;
      for (const Quad& q : quads) {
        double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
        for (const Vec2& v : q.v) {
          lo_x = std::min(lo_x, v.x), hi_x = std::max(hi_x, v.x), lo_y = std::min(lo_y, v.y),
          hi_y = std::max(hi_y, v.y);
        }
        if (hi_x >= std::min(a.x, b.x) - 1 && lo_x <= std::max(a.x, b.x) + 1 && hi_y >= std::min(a.y, b.y) - 1 &&
            lo_y <= std::max(a.y, b.y) + 1)
          near.push_back(&q);
      }
      // 400 samples; the rule forgives pieces under 1e-4, so only samples 1e-3 inside count.
      for (int k = 0; k <= 400; ++k) {
        const Vec2 p = a.xy() + d * (k / 400.0);
        bool in_bad = false, in_good = false;
        for (const Quad* qp : near) {
          const Quad& q = *qp;
          if (agrees(q)) {
            in_good = in_good || in_quad(q.v, p, -1e-3);
          } else {
            in_bad = in_bad || in_quad(q.v, p, 1e-3);
          }
        }
        if (in_bad && !in_good) return "lane rule broken at sample " + std::to_string(k) + " of " + at;
      }
    }
    if (c.traffic_lights) {
      for (const Lanelet& l : s.lanelets) {
        std::vector<std::int64_t> refs = l.traffic_light_refs;
        if (l.stop_line)
          refs.insert(refs.end(), l.stop_line->traffic_light_refs.begin(), l.stop_line->traffic_light_refs.end());
        if (refs.empty()) continue;
        const Vec2 q0 = l.stop_line && l.stop_line->points.size() == 2 ? l.stop_line->points[0] : l.left_bound.back();
        const Vec2 q1 = l.stop_line && l.stop_line->points.size() == 2 ? l.stop_line->points[1] : l.right_bound.back();
        // The motion's crossing with the line (radius 0), in closed form.
        const Vec2 e = q1 - q0;
        const double den = cross2(d, e);
        if (den == 0.0) continue;  // parallel: touches only when collinear, not checked here
        const double u = cross2(q0 - a.xy(), e) / den, v = cross2(q0 - a.xy(), d) / den;
        if (u < 0 || u > 1 || v < 0 || v > 1) continue;
        const double t = a.t + u * (b.t - a.t);
        for (const std::int64_t ref : refs)
          for (const TrafficLight& light : s.traffic_lights)
            if (light.id == ref && red_at(light, t))
              return "across the stop line of lanelet " + std::to_string(l.id) + " at red, t=" + std::to_string(t);
      }
    }
  }
  if ((c.goal_velocity || c.goal_orientation) && path.size() >= 2) {
    const StateXYT& a = path[path.size() - 2];
    const StateXYT& b = path.back();
    const double mps = std::hypot(b.x - a.x, b.y - a.y) / (b.t - a.t) / s.dt;
    double heading = NAN;
    for (std::size_t i = path.size() - 1; i > 0 && std::isnan(heading); --i)
      if (path[i].x != path[i - 1].x || path[i].y != path[i - 1].y)
        heading = std::atan2(path[i].y - path[i - 1].y, path[i].x - path[i - 1].x);
    bool some = false;
    for (const GoalState& g : problem.goals) {
      if (!g.reached(b)) continue;
      bool ok = !c.goal_velocity || !g.velocity || (g.velocity->lo <= mps && mps <= g.velocity->hi);
      if (c.goal_orientation && g.orientation) {
        bool in = false;
        for (int k = -3; k <= 3; ++k) {
          const double h = heading + 2 * std::numbers::pi * k;
          in = in || (g.orientation->lo - 1e-12 <= h && h <= g.orientation->hi + 1e-12);
        }
        ok = ok && in;
      }
      some = some || ok;
    }
    if (!some) return "arrives at " + std::to_string(mps) + " m/s heading " + std::to_string(heading);
  }
  return "";
}

TEST(TrafficRulesShared, EveryPathObeysEveryRulePresent) {
  const std::filesystem::path dir = std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent";
  int checked = 0, ruled = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".xml") continue;
    const Scenario s = read_commonroad(e.path());
    // The disc (the point-mass trajectories are judged in tests/planner/test_point_mass_planning.cpp).
    const Constraints c = without_vehicle(default_constraints(s));
    ruled += c.lane_direction;
    for (const char* planner : {"rrt", "st-connect", "st-rrt-star"}) {
      SCOPED_TRACE(e.path().filename().string() + " " + planner);
      const PlanResult r = test::plan(s, planner, 1, c, {{"time-limit", "5"}});
      if (r.status != PlanStatus::Solved) continue;
      ++checked;
      EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
      EXPECT_EQ(independent_check(s, s.problems[0], c, r.path), "");
    }
  }
  EXPECT_GT(ruled, 10);
  EXPECT_GT(checked, 30);
}

TEST(TrafficRulesShared, TheCheckFindsWhatThePapersSettingBreaks) {
  // Paths planned in the paper's setting (no traffic rules), judged under the rules: the check here
  // and the validator agree on which break them, and some do (so neither is vacuous).
  const std::filesystem::path dir = std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent";
  int broken = 0, agreed = 0, runs = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".xml") continue;
    const Scenario s = read_commonroad(e.path());
    const Constraints rules = without_vehicle(default_constraints(s));
    ConstraintOptions off;
    off.ignore_traffic_rules = true;
    const Constraints paper = apply_constraint_options(rules, s, off);
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const PlanResult r = test::plan(s, "rrt", seed, paper, {{"time-limit", "5"}});
      if (r.status != PlanStatus::Solved) continue;
      ++runs;
      const bool by_validator = !validate_path(MotionValidator(s, rules), s.problems[0], r.path).valid;
      const std::string why = independent_check(s, s.problems[0], rules, r.path);
      broken += by_validator;
      // A break the check finds is one the validator finds; the validator may find more (the check
      // samples, forgives 1e-3 at quad edges and skips stop lines touched along their length).
      if (!why.empty()) {
        EXPECT_TRUE(by_validator) << e.path().filename() << " seed " << seed << ": " << why;
      }
      agreed += by_validator == !why.empty();
    }
  }
  EXPECT_GT(broken, 5) << runs;
  EXPECT_GT(agreed, runs * 3 / 4) << broken << " broken of " << runs;
}

}  // namespace
}  // namespace mortonplan
