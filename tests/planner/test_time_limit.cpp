// Time limits that hold through set-up: the deadline is checked while the collision world, the
// drivable area and refinement are built or run, so a run whose limit passes there stops there.
// No assertion here depends on how fast the machine is: a world of 2e5 pieces takes tens of ms to
// build and the limit is 1 ms, so the deadline has always passed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "mortonplan/collision/collision_world.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/deadline.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/refine.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

const Deadline kPassed(Deadline::Clock::now() - std::chrono::seconds(1), 1e-3);

/// l = 200, T = 20 000, N = 10: 2e5 trajectory pieces.
const Scenario& big_scenario() {
  static const Scenario s = generate_synthetic(SyntheticConfig{200.0, 20000, 10, 1});
  return s;
}

TEST(Deadline, NeverExpiresByDefaultAndChecksName) {
  const Deadline never;
  EXPECT_FALSE(never.bounded());
  EXPECT_FALSE(never.expired());
  EXPECT_NO_THROW(never.check("anything"));
  EXPECT_FALSE(Deadline::from_now(1e300).bounded());
  EXPECT_TRUE(Deadline::from_now(86400.0).bounded());
  EXPECT_FALSE(Deadline::from_now(86400.0).expired());
  EXPECT_TRUE(kPassed.expired());
  EXPECT_THROWS_MESSAGE(kPassed.check("the test"), TimeLimitReached, "time limit reached during the test");
}

TEST(Deadline, PollerReadsTheClockEveryNthStepAndStaysExpired) {
  // A passed deadline is seen at the first call (which reads), then every 4th call would read.
  DeadlinePoller passed(kPassed, 4);
  EXPECT_TRUE(passed.expired());
  EXPECT_TRUE(passed.expired());
  // A deadline that passes between reads is seen at the next read, not before: steps are counted.
  const Deadline soon = Deadline::from_now(0.02);
  DeadlinePoller p(soon, 4);
  EXPECT_FALSE(p.expired());  // call 1 reads: not yet
  while (!soon.expired()) {
  }
  EXPECT_FALSE(p.expired());  // calls 2-4 do not read
  EXPECT_FALSE(p.expired());
  EXPECT_FALSE(p.expired());
  EXPECT_TRUE(p.expired());  // call 5 reads
  EXPECT_TRUE(p.expired());
  DeadlinePoller never{Deadline()};
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(never.expired());
}

// Found by fuzz_plan (fixture: its input's scenario): a motion that grazes a rotating obstacle along
// its whole length made one motion check bisect 2^depth sub-intervals, for minutes, where no
// deadline can reach. Each check is bounded now, so every planner ends its 200 iterations (this test
// would run into CTest's timeout otherwise; nothing here is timed).
TEST(Deadline, AMotionGrazingARotatingBodyIsABoundedCheck) {
  const Scenario s = read_commonroad(std::filesystem::path(MORTONPLAN_FIXTURES) / "planner_rotating_graze.xml");
  for (const PlannerInfo& info : planner_table()) {
    SCOPED_TRACE(info.name);
    PlanRequest req;
    req.scenario = &s;
    req.seed = 1;
    req.params = default_params(info);
    req.params.set("max-iterations", "200");
    req.params.set("time-limit", "86400");
    const PlanResult r = run_planner(info, req);
    if (r.status == PlanStatus::Solved)
      EXPECT_TRUE(validate_path(MotionValidator(s, req.constraints), s.problems[0], r.path).valid);
    else
      EXPECT_FALSE(r.message.empty());
  }
}

TEST(Deadline, CollisionWorldBuildStopsOncePassed) {
  for (CollisionBackend b : {CollisionBackend::Bvh, CollisionBackend::Fcl, CollisionBackend::Brute})
    EXPECT_THROWS_MESSAGE(CollisionWorld(big_scenario(), 0.0, b, kPassed), TimeLimitReached,
                          "time limit reached during the collision world");
  // A world smaller than one check interval is built whatever the deadline.
  const Scenario small = generate_synthetic(SyntheticConfig{100.0, 10, 5, 1});
  EXPECT_EQ(CollisionWorld(small, 0.0, CollisionBackend::Bvh, kPassed).piece_count(), 50u);
}

TEST(Deadline, EveryPlannerAnswersTimeLimitReachedWhenSetUpOutlastsTheLimit) {
  for (const PlannerInfo& info : planner_table()) {
    SCOPED_TRACE(info.name);
    PlanRequest req;
    req.scenario = &big_scenario();
    req.params = default_params(info);
    req.params.set("time-limit", "0.001");
    const PlanResult r = run_planner(info, req);
    EXPECT_EQ(r.status, PlanStatus::Failed);
    EXPECT_EQ(r.message, "time limit reached");
    EXPECT_TRUE(r.path.empty());
    EXPECT_GT(r.time_ms, 0.0);
  }
}

TEST(Deadline, RefinementStopsOncePassedAndKeepsAValidPath) {
  const Scenario s = generate_synthetic(SyntheticConfig{100.0, 10, 0, 1});
  Constraints c;
  c.road_keeping = true;
  const MotionValidator v(s, c);
  const Path detour{{0, 0, 0}, {80, 10, 2}, {60, 90, 5}, {20, 95, 7}, {100, 100, 10}};
  ASSERT_TRUE(validate_path(v, s.problems[0], detour).valid);
  RefineOptions options;
  options.deadline = kPassed;
  RefineStats st;
  EXPECT_EQ(refine_path(v, detour, options, &st), detour);
  EXPECT_TRUE(st.stopped_at_deadline);
  EXPECT_EQ(st.checks, 0u);
  options.deadline = Deadline();
  EXPECT_EQ(refine_path(v, detour, options, &st).size(), 2u);
  EXPECT_FALSE(st.stopped_at_deadline);
}

}  // namespace
}  // namespace mortonplan
