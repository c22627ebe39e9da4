// The safety margin (Constraints::clearance, --clearance): the disc stays more than `clearance`
// from every obstacle, in every planner, in refinement and in the validator; checked against the
// dense-sampling oracle with the inflated disc.
#include <gtest/gtest.h>

#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/shape.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/oracle.hpp"
#include "support/path_oracle.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

/// A static square [40, 60]^2 on an empty 100 x 100 map, T = 10.
Scenario square_map() {
  Scenario s = generate_synthetic(SyntheticConfig{100.0, 10, 0, 1});
  Obstacle o;
  o.id = 10;
  o.type = "parkedVehicle";
  o.motion = ObstacleMotion::Static;
  o.shape = {Rectangle{20.0, 20.0, {}, 0.0}};
  o.static_pose = Pose{{50.0, 50.0}, 0.0};
  s.obstacles.push_back(o);
  return s;
}

TEST(Clearance, ValidatorKeepsTheMarginAndSaysSo) {
  const Scenario s = square_map();
  // Passes the square's corner (60, 40) at distance 1 (along the line x - y = 20 + sqrt(2)).
  const double off = 20.0 + std::sqrt(2.0);
  const Path p{{0, 0, 0}, {off, 0, 1}, {100, 100 - off, 8}, {100, 100, 10}};
  Constraints c;
  c.road_keeping = true;
  for (double clearance : {0.0, 0.5, 0.99}) {
    c.clearance = clearance;
    EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], p).valid) << clearance;
  }
  c.clearance = 1.01;
  const ValidationReport r = validate_path(MotionValidator(s, c), s.problems[0], p);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("within the clearance 1.01 of obstacle 10"), std::string::npos) << r.reason;
  // The same as a disc of radius + clearance.
  c.clearance = 0.6;
  c.radius = 0.5;
  EXPECT_FALSE(validate_path(MotionValidator(s, c), s.problems[0], p).valid);
  c.radius = 0.3;
  EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], p).valid);
}

TEST(Clearance, EveryPlannerAndRefinementKeepIt) {
  for (const PlannerInfo& info : planner_table()) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Scenario s = generate_synthetic(SyntheticConfig{100.0, 10, 8, seed});
      SCOPED_TRACE(info.name + " seed " + std::to_string(seed));
      Constraints c;
      c.road_keeping = true;
      c.clearance = 2.0;
      const PlanResult r = test::plan(s, info.name, seed, c, test::iterations_only(50000, seed == 2));
      if (r.status != PlanStatus::Solved) continue;
      EXPECT_EQ(test::oracle_path_violation(s, s.problems[0], c, r.path), std::nullopt);
      EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
    }
  }
}

}  // namespace
}  // namespace mortonplan
