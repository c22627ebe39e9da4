// The fcl backend's broad phase against brute-force box overlap, the way FCL tests its managers
// (every manager's candidate pairs against an exhaustive enumeration): every item whose box
// overlaps the query (closed boxes: touching faces, edges and corners count) must be visited;
// extra candidates may come only from the documented outward margin.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "mortonplan/collision/detail/fcl_broad_phase.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

using detail::FclBroadPhase;
using detail::kFclBuildNsPerObjectLevel;
using detail::predicted_fcl_build_ms;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A box with corners on a coarse grid (so that random boxes often share a face, an edge or a
/// corner exactly), sometimes degenerate (a point or a segment), sometimes infinite in time.
Aabb3 grid_box(std::mt19937_64& g, double scale, double offset) {
  std::uniform_int_distribution<int> c(0, 20), len(0, 4), kind(0, 9);
  Aabb3 b;
  const double x = offset + scale * c(g), y = offset + scale * c(g), t = c(g);
  b.xy.expand(Vec2{x, y});
  b.xy.expand(Vec2{x + scale * len(g), y + scale * len(g)});
  b.t0 = t;
  b.t1 = t + len(g);
  const int k = kind(g);
  if (k == 0) b.t0 = -kInf, b.t1 = kInf;  // a static obstacle's piece
  if (k == 1) b.t1 = b.t0;                // one instant
  return b;
}

/// The exact overlap with the query t clamped the way the broad phase clamps (clamping preserves
/// every overlap of intervals; only extra candidates can come from it).
bool overlaps_within(const Aabb3& a, const Aabb3& q, double margin) {
  return a.xy.lo.x <= q.xy.hi.x + margin && q.xy.lo.x <= a.xy.hi.x + margin && a.xy.lo.y <= q.xy.hi.y + margin &&
         q.xy.lo.y <= a.xy.hi.y + margin && a.t0 <= q.t1 + margin && q.t0 <= a.t1 + margin;
}

void run(double scale, double offset, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  int overlaps = 0, queries = 0, extra = 0;
  for (int scene = 0; scene < 40; ++scene) {
    std::vector<Aabb3> boxes;
    const int n = std::uniform_int_distribution<int>(1, 300)(g);
    for (int i = 0; i < n; ++i) boxes.push_back(grid_box(g, scale, offset));
    const FclBroadPhase fcl(boxes);
    EXPECT_EQ(fcl.size(), boxes.size());
    for (int k = 0; k < 100; ++k, ++queries) {
      Aabb3 q = grid_box(g, scale, offset);
      if (!std::isfinite(q.t0)) q.t0 = q.t1 = 3.0;  // queries are finite
      std::set<std::uint32_t> seen;
      fcl.visit(q, [&](std::uint32_t i) {
        EXPECT_TRUE(seen.insert(i).second) << "item " << i << " visited twice";
        return false;
      });
      for (std::uint32_t i = 0; i < boxes.size(); ++i) {
        const bool exact = boxes[i].overlaps(q);
        overlaps += exact;
        if (exact) {
          EXPECT_TRUE(seen.count(i)) << "missed a touching/overlapping box, scene " << scene;
        } else if (seen.count(i)) {
          ++extra;
          // Only within the margin: 1e-9 * (1 + |coordinate|) on each side.
          EXPECT_TRUE(overlaps_within(boxes[i], q, 4e-9 * (1.0 + std::abs(offset) + 25 * scale)));
        }
      }
      // Early stop: the first candidate ends the visit.
      int calls = 0;
      const bool stopped = fcl.visit(q, [&](std::uint32_t) { return ++calls, true; });
      EXPECT_EQ(stopped, !seen.empty());
      EXPECT_EQ(calls, seen.empty() ? 0 : 1);
    }
  }
  EXPECT_GT(overlaps, queries);
  ::testing::Test::RecordProperty("extra_candidates", extra);
}

TEST(FclBroadPhase, VisitsEveryOverlapIncludingTouchingBoxes) { run(1.0, 0.0, 1); }
TEST(FclBroadPhase, TouchingBoxesFarFromTheOrigin) { run(0.37, 4.1e5, 2); }  // UTM-like coordinates
TEST(FclBroadPhase, TinyBoxes) { run(1e-6, -3.0, 3); }

TEST(FclBroadPhase, EmptyAndDefault) {
  const FclBroadPhase none;
  EXPECT_EQ(none.size(), 0u);
  Aabb3 q;
  q.xy.expand(Vec2{0, 0});
  q.t0 = q.t1 = 0;
  EXPECT_FALSE(none.visit(q, [](std::uint32_t) { return true; }));
  const FclBroadPhase empty(std::vector<Aabb3>{});
  EXPECT_FALSE(empty.visit(q, [](std::uint32_t) { return true; }));
}

// FCL's bulk build cannot be interrupted, so it must not start when it cannot end before the
// deadline: the run answers "time limit reached" at once instead of after the build.
std::vector<Aabb3> unit_boxes(std::size_t n) {
  std::vector<Aabb3> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i % 100), y = static_cast<double>(i / 100);
    boxes[i].xy.expand(Vec2{x, y});
    boxes[i].xy.expand(Vec2{x + 0.5, y + 0.5});
    boxes[i].t0 = 0.0;
    boxes[i].t1 = 1.0;
  }
  return boxes;
}

TEST(FclBroadPhase, BuildThatCannotEndBeforeTheDeadlineDoesNotStart) {
  // 1000 boxes: predicted about 0.45 ms; a deadline 0.1 ms away (or already passed) cannot hold it.
  const std::vector<Aabb3> boxes = unit_boxes(1000);
  ASSERT_GT(predicted_fcl_build_ms(boxes.size()), 0.1);
  EXPECT_THROWS_MESSAGE(FclBroadPhase(boxes, Deadline::from_now(1e-4)), TimeLimitReached,
                        "FCL's tree of 1000 boxes, predicted");
  // Passed while the objects are made (checked every 1024 boxes).
  const Deadline passed(Deadline::Clock::now() - std::chrono::seconds(2), 1.0);
  EXPECT_THROWS_MESSAGE(FclBroadPhase(unit_boxes(5000), passed), TimeLimitReached,
                        "collision world build (FCL objects)");
  // With time to spare, or no deadline, it builds.
  EXPECT_EQ(FclBroadPhase(boxes, Deadline::from_now(1000.0)).size(), 1000u);
  EXPECT_EQ(FclBroadPhase(boxes).size(), 1000u);
}

TEST(FclBroadPhase, BoxesOfHugeExtentAreStillFound) {
  // A box 1.4e308 wide (its squared diagonal overflows) among ordinary ones: FCL's build crashed on it
  // (fuzz_plan). Clamped, every overlap is still visited.
  std::vector<Aabb3> boxes = unit_boxes(40);
  Aabb3 huge;
  huge.xy.expand(Vec2{-6.9e307, 3.0});
  huge.xy.expand(Vec2{6.9e307, 4.0});
  huge.t0 = 0.0;
  huge.t1 = 1.0;
  boxes.push_back(huge);
  const FclBroadPhase fcl(boxes);
  EXPECT_EQ(fcl.size(), boxes.size());
  Aabb3 q;
  q.xy.expand(Vec2{1e300, 3.5});
  q.t0 = q.t1 = 0.5;
  std::set<std::uint32_t> seen;
  fcl.visit(q, [&](std::uint32_t i) {
    seen.insert(i);
    return false;
  });
  EXPECT_TRUE(seen.count(40)) << "the huge box overlaps a query far out on it";
  Aabb3 near;
  near.xy.expand(Vec2{0.25, 0.25});
  near.t0 = near.t1 = 0.5;
  seen.clear();
  fcl.visit(near, [&](std::uint32_t i) {
    seen.insert(i);
    return false;
  });
  EXPECT_TRUE(seen.count(0));
}

TEST(FclBroadPhase, PredictedBuildTimeGrowsAsNLogN) {
  EXPECT_EQ(predicted_fcl_build_ms(0), 0.0);
  EXPECT_EQ(predicted_fcl_build_ms(1), 0.0);
  double last = 0.0;
  for (std::size_t n = 2; n < 2'000'000; n *= 3) {
    const double p = predicted_fcl_build_ms(n);
    EXPECT_GT(p, last) << n;
    last = p;
  }
  EXPECT_NEAR(predicted_fcl_build_ms(1024), kFclBuildNsPerObjectLevel * 1024 * 10 * 1e-6, 1e-12);
}

}  // namespace
}  // namespace mortonplan
