#include "mortonplan/planner/planning_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan {

namespace {
std::string rules_or_none(const Constraints& c) {
  const std::string rules = traffic_rules_text(c);
  return rules.empty() ? "none" : rules;
}
}  // namespace

const MotionValidator& lent_validator(const PlanRequest& request) {
  const MotionValidator& v = *request.validator;
  const std::string what = "plan request: the validator it lends was built for ";
  if (&v.scenario() != request.scenario) throw InputError(what + "another scenario object");
  if (!(v.constraints() == request.constraints))
    throw InputError(what + "other constraints than the request's (traffic rules: " + rules_or_none(v.constraints()) +
                     ", the request's: " + rules_or_none(request.constraints) + "; radius " +
                     format_shortest(v.constraints().radius) + ", the request's " +
                     format_shortest(request.constraints.radius) + ")");
  const CollisionBackend asked = CommonParams::collision_of(request.params);
  if (v.backend() != asked)
    throw InputError(what + "collision backend " +
                     std::string(choice_name<CollisionBackend>(kCollisionBackendChoices, v.backend())) +
                     ", the request's collision parameter is " +
                     std::string(choice_name<CollisionBackend>(kCollisionBackendChoices, asked)));
  return v;
}

PlanningSpace::PlanningSpace(const PlanRequest& request, const Deadline& deadline)
    : scenario_(request.scenario),
      problem_([&]() -> const PlanningProblem* {
        if (!request.scenario) throw InputError("plan request without a scenario");
        if (request.problem_index >= request.scenario->problems.size())
          throw InputError(request.scenario->source_file + ": planning problem index " +
                           std::to_string(request.problem_index) + " out of range");
        const PlanningProblem& p = request.scenario->problems[request.problem_index];
        if (p.goals.empty())
          throw InputError(request.scenario->source_file + ": planning problem " + std::to_string(p.id) +
                           " has no goal state");
        return &p;
      }()),
      deadline_(deadline),
      own_(request.validator
               ? nullptr
               : std::make_unique<const MotionValidator>(*request.scenario, request.constraints,
                                                         CommonParams::collision_of(request.params), deadline)),
      validator_(own_ ? own_.get() : &lent_validator(request)) {
  const Scenario& s = *scenario_;
  if (s.bounds && request.constraints.keep_in_bounds) {
    box_ = *s.bounds;
  } else if (request.constraints.road_keeping && !validator_->drivable_area().empty()) {
    box_ = validator_->drivable_area().bounds();
  } else {
    box_.expand(problem_->initial.xy());
    for (const GoalState& g : problem_->goals)
      if (g.has_position()) box_.expand(bounds(g.position));
    box_.expand(s.lanelet_bounds());
    // Every pose and occupancy of every obstacle: millions on a large scenario, so the deadline is
    // checked every 4096 of them.
    std::size_t seen = 0;
    const auto tick = [&] {
      if ((++seen & 4095u) == 0) deadline.check("the planning space's bounds");
    };
    for (const Obstacle& o : s.obstacles) {
      tick();
      if (o.motion == ObstacleMotion::Static) {
        box_.expand(bounds(transformed(o.shape, o.static_pose)));
      } else if (o.motion == ObstacleMotion::Trajectory) {
        for (const Pose& p : o.poses) {
          tick();
          box_.expand(bounds(transformed(o.shape, p)));
        }
      } else {
        for (const ShapeSet& occ : o.occupancies) {
          tick();
          box_.expand(bounds(occ));
        }
      }
    }
  }
  t_max_ = problem_->latest_goal_time();
  if (!(t_max_ > t0()))
    throw InputError(s.source_file + ": planning problem " + std::to_string(problem_->id) + ": latest goal time " +
                     std::to_string(t_max_) + " is not after the initial time");
}

StateXYT PlanningSpace::sample_uniform(std::mt19937_64& rng) const {
  const double x = box_.lo.x + (box_.hi.x - box_.lo.x) * unit_uniform(rng);
  const double y = box_.lo.y + (box_.hi.y - box_.lo.y) * unit_uniform(rng);
  const double t = t0() + (t_max_ - t0()) * unit_uniform(rng);
  return {x, y, t};
}

StateXYT PlanningSpace::sample_goal(std::mt19937_64& rng) const {
  const auto& goals = problem_->goals;
  const std::size_t g = std::min<std::size_t>(goals.size() - 1, std::size_t(unit_uniform(rng) * double(goals.size())));
  const GoalState& goal = goals[g];
  const double lo = std::max(goal.time.lo, t0());
  const double hi = std::min(goal.time.hi, t_max_);
  const double t = lo + (hi - lo) * unit_uniform(rng);
  if (!goal.has_position()) {
    const StateXYT u = sample_uniform(rng);
    return {u.x, u.y, t};
  }
  const Aabb2 b = bounds(goal.position);
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Vec2 p{b.lo.x + (b.hi.x - b.lo.x) * unit_uniform(rng), b.lo.y + (b.hi.y - b.lo.y) * unit_uniform(rng)};
    if (contains(goal.position, p)) return {p.x, p.y, t};
  }
  const Vec2 c = center_of(goal.position.front());
  return {c.x, c.y, t};
}

bool PlanningSpace::accepts_arrival(std::size_t g, double speed, std::optional<double> heading) const {
  const GoalState& goal = problem_->goals[g];
  const Constraints& c = constraints();
  if (c.goal_velocity && !goal.speed_ok(speed / scenario_->dt)) return false;
  if (c.goal_orientation && goal.orientation && !(heading && goal.heading_ok(*heading))) return false;
  return true;
}

bool PlanningSpace::arrives(const StateXYT& prev, const StateXYT& last) const {
  const StateXYT motion[2] = {prev, last};
  return arrives(motion);
}

bool PlanningSpace::arrives(std::span<const StateXYT> tail) const {
  const Arrival a = arrival_of(tail);  // validate_path's arithmetic
  for (std::size_t g = 0; g < problem_->goals.size(); ++g)
    if (problem_->goals[g].reached(tail.back()) && accepts_arrival(g, a.speed, a.heading)) return true;
  return false;
}

std::optional<StateXYT> PlanningSpace::stop_in_goal(const StateXYT& prev, const StateXYT& last) const {
  if (!constraints().goal_velocity) return std::nullopt;
  const StateXYT motion[2] = {prev, last};
  const Arrival a = arrival_of(motion);
  if (!a.heading) return std::nullopt;
  for (std::size_t g = 0; g < problem_->goals.size(); ++g) {
    const GoalState& goal = problem_->goals[g];
    if (!goal.velocity || !goal.velocity->contains(0.0)) continue;
    if (goal.has_position() && !contains(goal.position, last.xy())) continue;
    if (!accepts_arrival(g, 0.0, a.heading)) continue;
    const double end = std::min(goal.time.hi, t_max_);
    const double t = std::max(goal.time.lo, std::min(last.t + 1.0, end));
    if (t > last.t && t <= end) return StateXYT{last.x, last.y, t};
  }
  return std::nullopt;
}

bool PlanningSpace::start_arrives() const {
  for (std::size_t g = 0; g < problem_->goals.size(); ++g)
    if (problem_->goals[g].reached(problem_->initial) && accepts_arrival(g, 0.0, problem_->initial_orientation))
      return true;
  return false;
}

std::optional<Vec2> PlanningSpace::goal_along(std::size_t g, Vec2 p, double heading, double reach) const {
  const GoalState& goal = problem_->goals.at(g);
  if (!goal.has_position()) return p + Vec2{std::cos(heading), std::sin(heading)} * (0.25 * reach);
  const Vec2 dir{std::cos(heading), std::sin(heading)};
  const auto inside = [&](double u) { return contains(goal.position, p + dir * u); };
  if (inside(0.0)) {
    for (double u : {0.25 * reach, reach / 16.0})
      if (inside(u)) return p + dir * u;
    return std::nullopt;
  }
  constexpr int kSamples = 16;
  for (int k = 1; k <= kSamples; ++k) {
    double hi = reach * k / kSamples;
    if (!inside(hi)) continue;
    double lo = reach * (k - 1) / kSamples;  // outside
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      (inside(mid) ? hi : lo) = mid;
    }
    return p + dir * hi;
  }
  return std::nullopt;
}

Vec2 PlanningSpace::goal_target(std::size_t g, Vec2 p) const {
  const GoalState& goal = problem_->goals.at(g);
  if (!goal.has_position()) return p;
  Vec2 best = p;
  double bd = std::numeric_limits<double>::infinity();
  for (const Shape& s : goal.position) {
    Vec2 c = closest_point(s, p);
    // Rounding can leave a boundary point just outside: pull it slightly toward the interior.
    if (!contains(s, c)) c = c + (center_of(s) - c) * 1e-6;
    if (!contains(s, c)) c = center_of(s);
    const double d = norm2(c - p);
    if (d < bd) {
      bd = d;
      best = c;
    }
  }
  return best;
}

}  // namespace mortonplan
