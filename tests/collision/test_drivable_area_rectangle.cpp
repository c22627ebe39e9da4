// DrivableArea::contains_rectangle and contains_pm_step: hand cases, a real case (US101 lanelets
// with a sub-1e-4 sliver between lanes), and random rectangles and point-mass steps over five road
// layouts against a slow oracle (dense sampling of the body, at many instants, with contains(Vec2))
// and against contains_rectangle itself (an accepted step's rectangles at its instants).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "mortonplan/collision/drivable_area.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

constexpr double kLength = 4.5, kWidth = 1.8;

Lanelet lanelet(std::int64_t id, std::vector<Vec2> right, std::vector<Vec2> left) {
  Lanelet l;
  l.id = id;
  l.right_bound = std::move(right);
  l.left_bound = std::move(left);
  return l;
}

/// The axis-aligned box [x0, x1] x [y0, y1] as a lanelet running along +x, its bounds cut every
/// `step` map units.
Lanelet box_lanelet(std::int64_t id, double x0, double y0, double x1, double y1, double step = 1e9) {
  std::vector<Vec2> r, l;
  const int n = std::max(1, static_cast<int>(std::ceil((x1 - x0) / step)));
  for (int i = 0; i <= n; ++i) {
    const double x = i == n ? x1 : x0 + (x1 - x0) * i / n;
    r.push_back({x, y0});
    l.push_back({x, y1});
  }
  return lanelet(id, r, l);
}

/// The annulus sector around c between radii r0 < r1, angles [a0, a1] [rad], one bound point every
/// `da` [rad]; right bound on the outer circle.
Lanelet arc_lanelet(std::int64_t id, Vec2 c, double r0, double r1, double a0, double a1, double da) {
  std::vector<Vec2> r, l;
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) / da)));
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    r.push_back(c + Vec2{std::cos(a), std::sin(a)} * r1);
    l.push_back(c + Vec2{std::cos(a), std::sin(a)} * r0);
  }
  return lanelet(id, r, l);
}

/// A road layout and the heading [rad] traffic takes at a point of it (the random cases' bias).
struct Layout {
  const char* name;
  std::vector<Lanelet> lanelets;
  double (*heading)(Vec2 p, std::mt19937_64& rng);
  /// Slivers narrower than 1e-4 between lanelets, which contains_rectangle closes or not by their
  /// angle to its chords (the point oracle cannot see them).
  bool seams = false;
};

double random_axis(std::mt19937_64& rng) { return std::uniform_int_distribution<int>(0, 3)(rng) * M_PI / 2.0; }

/// Two lanes y in [0, 3.5] and [3.5, 7], x in [0, 100], four successive lanelets each.
Layout straight_road() {
  Layout s{"straight", {}, [](Vec2, std::mt19937_64& rng) { return random_axis(rng) < M_PI / 2 ? 0.0 : M_PI; }};
  for (int i = 0; i < 4; ++i) {
    s.lanelets.push_back(box_lanelet(10 + i, 25.0 * i, 0.0, 25.0 * (i + 1), 3.5, 5.0));
    s.lanelets.push_back(box_lanelet(20 + i, 25.0 * i, 3.5, 25.0 * (i + 1), 7.0, 5.0));
  }
  return s;
}

/// Two lanes on a half circle around the origin, radii [20, 23.5] and [23.5, 27], three lanelets each,
/// a bound point every 3 degrees.
Layout curved_road() {
  Layout s{"curved", {}, [](Vec2 p, std::mt19937_64&) { return std::atan2(p.x, -p.y); }};
  for (int i = 0; i < 3; ++i) {
    const double a0 = M_PI * i / 3.0, a1 = M_PI * (i + 1) / 3.0, da = 3.0 * M_PI / 180.0;
    s.lanelets.push_back(arc_lanelet(10 + i, {0, 0}, 20.0, 23.5, a0, a1, da));
    s.lanelets.push_back(arc_lanelet(20 + i, {0, 0}, 23.5, 27.0, a0, a1, da));
  }
  return s;
}

/// Three roads with holes: a ring of four lanelets around a 14 x 14 island ([0, 30]^2); a "#" of
/// four overlapping strips over [40, 70] x [0, 9] whose 1 x 1 hole (51, 52) x (4, 5) has only edge
/// crossings for corners; four lanelets meeting around a 1 x 1 hole (87, 88) x (4, 5) over
/// [80, 95] x [0, 9].
Layout roads_with_holes() {
  Layout s{"holes", {}, [](Vec2, std::mt19937_64& rng) { return random_axis(rng); }};
  auto& ls = s.lanelets;
  ls.push_back(box_lanelet(1, 0, 0, 30, 8, 6));
  ls.push_back(box_lanelet(2, 0, 22, 30, 30, 6));
  ls.push_back(box_lanelet(3, 0, 8, 8, 22));
  ls.push_back(box_lanelet(4, 22, 8, 30, 22));
  ls.push_back(box_lanelet(5, 40, 0, 70, 4));
  ls.push_back(box_lanelet(6, 40, 5, 70, 9));
  ls.push_back(box_lanelet(7, 40, 0, 51, 9));
  ls.push_back(box_lanelet(8, 52, 0, 70, 9));
  ls.push_back(box_lanelet(9, 80, 0, 95, 4));
  ls.push_back(box_lanelet(10, 80, 5, 95, 9));
  ls.push_back(box_lanelet(11, 80, 4, 87, 5));
  ls.push_back(box_lanelet(12, 88, 4, 95, 5));
  return s;
}

/// A four-way intersection of two two-lane roads (x and y in [-40, 40], 3.5 wide lanes) overlapping
/// in the middle, a left-turn lanelet across the middle and a slip road through the south-west
/// corner (radii 8.5 to `slip_outer` around (-12, -12)), both overlapping the roads. With a
/// slip_outer of 12 the slip road passes 0.014 beside the corner (-3.5, -3.5) of the roads, leaving a
/// pocket about 0.03 across outside the union there.
Layout intersection(double slip_outer = 12.5) {
  Layout s{"intersection", {}, [](Vec2, std::mt19937_64& rng) { return random_axis(rng); }};
  auto& ls = s.lanelets;
  ls.push_back(box_lanelet(1, -40, -3.5, 40, 0, 4));
  ls.push_back(box_lanelet(2, -40, 0, 40, 3.5, 4));
  Lanelet v1 = box_lanelet(3, -40, -3.5, 40, 0, 4), v2 = box_lanelet(4, -40, 0, 40, 3.5, 4);
  for (Lanelet* l : {&v1, &v2})
    for (auto* b : {&l->right_bound, &l->left_bound})
      for (Vec2& p : *b) p = {p.y, p.x};
  ls.push_back(v1);
  ls.push_back(v2);
  ls.push_back(arc_lanelet(5, {-3.5, 3.5}, 3.5, 7.0, -M_PI / 2, 0.0, 5.0 * M_PI / 180.0));
  ls.push_back(arc_lanelet(6, {-12, -12}, 8.5, slip_outer, 0.0, M_PI / 2, 5.0 * M_PI / 180.0));
  return s;
}

/// Three lanes on a quarter circle around the origin (radii 40 to 50.5, 3.5 wide), four successive
/// lanelets each (sharing their rungs exactly), a bound point every 0.25 degrees: many short bound
/// segments, as CommonRoad roads have. Each lane boundary is a polyline with a vertex every 0.5
/// degrees, and a point halfway along each of its chords; the outer lane's copy of those halfway
/// points is pushed outwards by up to `seam` (0 to seam, varying along the road), so that a lens-
/// shaped sliver up to `seam` wide runs between neighbouring lanes, closed at every shared vertex
/// (as between lanelets 538 and 540 of USA_US101-1_1_T-1).
Layout seamed_road(double seam = 9.5e-5) {
  Layout s{"seamed", {}, [](Vec2 p, std::mt19937_64&) { return std::atan2(p.x, -p.y); }, true};
  const double radii[] = {40.0, 43.5, 47.0, 50.5}, da = 0.5 * M_PI / 180.0;
  const int per = 45;  // boundary vertices' steps per lanelet (22.5 degrees)
  auto at = [](double r, double a) { return Vec2{std::cos(a), std::sin(a)} * r; };
  for (int lane = 0; lane < 3; ++lane) {
    for (int i = 0; i < 4; ++i) {
      std::vector<Vec2> right, left;  // right: the outer boundary, left: the inner one
      for (int k = 0; k <= per; ++k) {
        const double a = (i * per + k) * da;
        right.push_back(at(radii[lane + 1], a));
        left.push_back(at(radii[lane], a));
        if (k == per) break;
        const double am = a + 0.5 * da;
        const double push = lane == 0 ? 0.0 : seam * (0.5 + 0.5 * std::sin(7.0 * am + 3.0 * lane));
        right.push_back((at(radii[lane + 1], a) + at(radii[lane + 1], a + da)) * 0.5);
        left.push_back((at(radii[lane], a) + at(radii[lane], a + da)) * 0.5 + at(push, am));
      }
      s.lanelets.push_back(lanelet(10 * lane + i, right, left));
    }
  }
  return s;
}

/// contains(q), or with a `slack` > 0, contains at one of the 8 points `slack` away from q (every
/// 45 degrees): a point in a sliver narrower than 0.9 slack passes.
bool contains_near(const DrivableArea& area, Vec2 q, double slack) {
  if (area.contains(q)) return true;
  for (int k = 0; slack > 0.0 && k < 8; ++k)
    if (area.contains(q + Vec2{std::cos(k * M_PI / 4), std::sin(k * M_PI / 4)} * slack)) return true;
  return false;
}

/// The body at centre c, heading h: sample points (its boundary every <= `boundary` map units, a grid
/// over its area every <= `inner`), each tested with contains(Vec2) (contains_near with `slack`).
bool oracle_rect(const DrivableArea& area, Vec2 c, double h, double length, double width, double boundary = 0.05,
                 double inner = 0.4, double slack = 0.0) {
  const Vec2 f{std::cos(h), std::sin(h)}, l{-f.y, f.x};
  auto at = [&](double x, double y) {
    return contains_near(area, c + f * (x * length / 2) + l * (y * width / 2), slack);
  };
  const int nl = std::max(1, static_cast<int>(std::ceil(length / boundary)));
  const int nw = std::max(1, static_cast<int>(std::ceil(width / boundary)));
  for (int i = 0; i <= nl; ++i) {
    const double x = -1.0 + 2.0 * i / nl;
    if (!at(x, -1.0) || !at(x, 1.0)) return false;
  }
  for (int j = 0; j <= nw; ++j) {
    const double y = -1.0 + 2.0 * j / nw;
    if (!at(-1.0, y) || !at(1.0, y)) return false;
  }
  const int gl = std::max(1, static_cast<int>(std::ceil(length / inner)));
  const int gw = std::max(1, static_cast<int>(std::ceil(width / inner)));
  for (int i = 1; i < gl; ++i)
    for (int j = 1; j < gw; ++j)
      if (!at(-1.0 + 2.0 * i / gl, -1.0 + 2.0 * j / gw)) return false;
  return true;
}

/// A point-mass step as contains_pm_step reads it.
struct Step {
  Vec2 p0, v0, p1, v1;
  double rest = 0.0;
  Vec2 pos(double s) const { return p0 + v0 * s + (v1 - v0) * (0.5 * s * s); }
  Vec2 vel(double s) const { return v0 + (v1 - v0) * s; }
};

Step make_step(Vec2 p0, Vec2 v0, Vec2 v1, double rest = 0.0) { return {p0, v0, p0 + (v0 + v1) * 0.5, v1, rest}; }

/// The oracle over a step: the body at `instants` instants spread over [0, 1] (and at the instant where
/// v = 0, when v0 and v1 are exactly opposite), each sampled as oracle_rect does (with `slack`);
/// grown by `grow` on every side.
bool oracle_step(const DrivableArea& area, const Step& st, double grow, int instants = 24, double boundary = 0.05,
                 double slack = 0.0) {
  const double length = kLength + 2 * grow, width = kWidth + 2 * grow;
  // v0 and v1 exactly opposite (the random cases make them so by scaling with powers of 2): v(s) is
  // along v0 except at the one instant where it is 0, though rounding makes v(s) noise near there.
  const bool opposite = cross(st.v0, st.v1) == 0.0 && dot(st.v0, st.v1) < 0.0;
  auto body = [&](double s, bool at_rest) {
    const Vec2 v = opposite ? st.v0 : st.vel(s);
    const double h = at_rest || v == Vec2{} ? st.rest : std::atan2(v.y, v.x);
    return oracle_rect(area, s == 1.0 ? st.p1 : st.pos(s), h, length, width, boundary, 0.4, slack);
  };
  for (int i = 0; i <= instants; ++i) {
    const double s = static_cast<double>(i) / instants;
    if (!body(s, (i == 0 && st.v0 == Vec2{}) || (i == instants && st.v1 == Vec2{}))) return false;
  }
  if (opposite) {
    const double s = norm(st.v0) / (norm(st.v0) + norm(st.v1));
    if (!body(s, true) || !body(s, false)) return false;
  }
  return true;
}

/// contains_rectangle accepts the body at `instants` instants spread over [0, 1] (both ends
/// included; the heading as oracle_step takes it) and at the instant where v = 0 (v0, v1 exactly
/// opposite): an accepted step must pass, since each of these rectangles is part of it. With
/// `corner_slack` > 0, an instant strictly inside (0, 1) also passes when the body shrunk by
/// corner_slack on every side does: contains_rectangle refuses a body whose corner lies in a sliver
/// narrower than 1e-4 between lanelets (a point test), which contains_pm_step does not promise to
/// see between the instants it tests.
bool rectangles_accepted(const DrivableArea& area, const Step& st, int instants, double corner_slack = 0.0,
                         int* failed_at = nullptr) {
  const bool opposite = cross(st.v0, st.v1) == 0.0 && dot(st.v0, st.v1) < 0.0;
  auto body = [&](double s, bool at_rest, bool end) {
    const Vec2 v = opposite ? st.v0 : st.vel(s);
    const double h = at_rest || v == Vec2{} ? st.rest : std::atan2(v.y, v.x);
    const Vec2 c = s == 1.0 ? st.p1 : st.pos(s);
    return area.contains_rectangle(c, h, kLength, kWidth) ||
           (!end && corner_slack > 0.0 &&
            area.contains_rectangle(c, h, kLength - 2 * corner_slack, kWidth - 2 * corner_slack));
  };
  for (int i = 0; i <= instants; ++i) {
    const bool end = i == 0 || i == instants;
    if (!body(static_cast<double>(i) / instants, (i == 0 && st.v0 == Vec2{}) || (i == instants && st.v1 == Vec2{}),
              end)) {
      if (failed_at) *failed_at = i;
      return false;
    }
  }
  if (opposite) {
    const double s = norm(st.v0) / (norm(st.v0) + norm(st.v1));
    if (!body(s, true, true)) return false;
  }
  return true;
}

bool accepts(const DrivableArea& area, const Step& st) {
  return area.contains_pm_step(st.p0, st.v0, st.p1, st.v1, st.rest, kLength, kWidth);
}

TEST(DrivableAreaRectangle, FitsALaneButNotAcrossIt) {
  const DrivableArea area(straight_road().lanelets);
  EXPECT_TRUE(area.contains_rectangle({50, 1.75}, 0.0, kLength, kWidth));
  EXPECT_TRUE(area.contains_rectangle({50, 1.75}, M_PI, kLength, kWidth));
  EXPECT_TRUE(area.contains_rectangle({24, 5}, 0.1, kLength, kWidth));           // across successive lanelets
  EXPECT_FALSE(area.contains_rectangle({50, 1.75}, M_PI / 2, kLength, kWidth));  // 4.5 long, y from -0.5
  EXPECT_TRUE(area.contains_rectangle({50, 3.5}, M_PI / 2, kLength, kWidth));    // across both lanes
  EXPECT_FALSE(area.contains_rectangle({50, 3.5}, M_PI / 2, 7.01, kWidth));
  EXPECT_TRUE(area.contains_rectangle({50, 1.75}, 0.0, kLength, 3.5));  // as wide as the lane: touching counts
  EXPECT_FALSE(area.contains_rectangle({50, 1.74}, 0.0, kLength, 3.5));
  EXPECT_FALSE(area.contains_rectangle({1.0, 1.75}, 0.0, kLength, kWidth));  // past the road's start
  EXPECT_TRUE(area.contains_rectangle({50, 0.0}, 0.0, 10.0, 0.0));           // a segment on the edge
  EXPECT_FALSE(area.contains_rectangle({50, -1e-6}, 0.0, 0.0, 0.0));
  EXPECT_FALSE(area.contains_rectangle({NAN, 1}, 0.0, kLength, kWidth));
  EXPECT_THROWS_MESSAGE(area.contains_rectangle({50, 1.75}, 0.0, -1.0, kWidth), InputError,
                        "contains_rectangle: vehicle length -1.000000 and width 1.800000: expected finite values >= 0");
  EXPECT_THROWS_MESSAGE(area.contains_pm_step({}, {}, {}, {}, 0.0, kLength, INFINITY), InputError,
                        "expected finite values >= 0");
}

TEST(DrivableAreaRectangle, HoleSmallerThanTheCarUnderIt) {
  const DrivableArea area(roads_with_holes().lanelets);
  for (const Vec2 c : {Vec2{51.5, 4.5}, Vec2{87.5, 4.5}}) {  // the "#" hole, the hole between lanelets
    // The rectangle's boundary lies in the union; only the hole under it is outside.
    const Vec2 f{kLength / 2, 0}, l{0, kWidth / 2};
    EXPECT_TRUE(area.contains_segment(c - f - l, c + f - l));
    EXPECT_TRUE(area.contains_segment(c + f - l, c + f + l));
    EXPECT_TRUE(area.contains_segment(c + f + l, c - f + l));
    EXPECT_TRUE(area.contains_segment(c - f + l, c - f - l));
    EXPECT_FALSE(area.contains_rectangle(c, 0.0, kLength, kWidth)) << c.x;
    EXPECT_FALSE(area.contains_rectangle(c, 0.3, kLength, kWidth)) << c.x;
    EXPECT_TRUE(area.contains_rectangle(c + Vec2{4, 0}, 0.0, kLength, kWidth)) << c.x;
    EXPECT_TRUE(area.contains_rectangle(c + Vec2{0, -2.3}, 0.0, kLength, kWidth)) << c.x;  // beside it
    // A straight step over the hole, and one beside it.
    EXPECT_FALSE(accepts(area, make_step(c - Vec2{4.5, 0}, {9, 0}, {9, 0})));
    EXPECT_TRUE(accepts(area, make_step(c - Vec2{4.5, 2.3}, {9, 0}, {9, 0})));
    // Turning steps over it and beside it.
    EXPECT_FALSE(accepts(area, make_step(c - Vec2{4.5, 0.5}, {9, 0.5}, {9, 1.5})));
    EXPECT_TRUE(accepts(area, make_step(c - Vec2{4.5, 2.8}, {9, 0.5}, {9, 1.5})));
  }
  EXPECT_FALSE(area.contains_rectangle({15, 15}, 0.0, kLength, kWidth));  // on the island
  EXPECT_TRUE(area.contains_rectangle({15, 4}, 0.0, kLength, kWidth));
  // The pocket beside the intersection's slip road, under a car otherwise inside.
  const DrivableArea pocket(intersection(12.0).lanelets);
  ASSERT_FALSE(pocket.contains({-3.505, -3.505}));
  EXPECT_FALSE(pocket.contains_rectangle({-3.86, -3.9}, 0.0, kLength, kWidth));
  EXPECT_TRUE(pocket.contains_rectangle({-3.86, -3.9}, 0.0, kLength, 0.4));  // a narrower body misses it
  EXPECT_TRUE(DrivableArea(intersection(12.5).lanelets).contains_rectangle({-3.86, -3.9}, 0.0, kLength, kWidth));
}

TEST(DrivableAreaRectangle, StepThatCutsTheCornerIsRefused) {
  // An L: a road along x turning into one along y; the inner corner at (16, 4).
  const std::vector<Lanelet> ls{box_lanelet(1, 0, 0, 20, 4), box_lanelet(2, 16, 4, 20, 30)};
  const DrivableArea area(ls);
  const Step st = make_step({14, 2.8}, {8, 0}, {0, 8});
  ASSERT_TRUE(area.contains_rectangle(st.p0, 0.0, kLength, kWidth));
  ASSERT_TRUE(area.contains_rectangle(st.p1, M_PI / 2, kLength, kWidth));
  ASSERT_FALSE(oracle_step(area, st, 0.0));  // the body's inner side crosses the corner on the way
  EXPECT_FALSE(accepts(area, st));
  // Nearer the outside of the turn it makes it.
  const Step wide = make_step({14, 2.0}, {8, 0}, {0, 8});
  ASSERT_TRUE(oracle_step(area, wide, 0.0));
  EXPECT_TRUE(accepts(area, wide));
  // A turning step along the curved road's inner lane: accepted.
  const DrivableArea curve(curved_road().lanelets);
  const double r = 21.75, w = 2.0 / r;  // 2 map units per step along the lane's centre
  const double a0 = 0.3;
  const Step along = make_step(Vec2{std::cos(a0), std::sin(a0)} * r, Vec2{-std::sin(a0), std::cos(a0)} * 2.0,
                               Vec2{-std::sin(a0 + w), std::cos(a0 + w)} * 2.0);
  ASSERT_TRUE(oracle_step(curve, along, 0.05));
  EXPECT_TRUE(accepts(curve, along));
}

TEST(DrivableAreaRectangle, StepsThroughZeroVelocity) {
  const DrivableArea area(straight_road().lanelets);
  const Vec2 c{50, 1.75};
  // Forward, stop at s = 0.5, back: the rectangle at the stop has rest_heading.
  EXPECT_TRUE(accepts(area, make_step(c, {2, 0}, {-2, 0}, 0.0)));
  EXPECT_TRUE(accepts(area, make_step(c, {2, 0}, {-2, 0}, M_PI)));
  EXPECT_FALSE(accepts(area, make_step(c, {2, 0}, {-2, 0}, M_PI / 2)));
  EXPECT_TRUE(accepts(area, make_step(c, {2, 0}, {-1, 0}, 0.05)));
  EXPECT_FALSE(oracle_step(area, make_step(c, {2, 0}, {-2, 0}, M_PI / 2), 0.0));
  // Not exactly opposite: v passes beside 0 and the heading turns through 90 degrees at s = 0.5.
  const Step spin = make_step(c, {2, 0}, {-2, 1e-9}, 0.0);
  EXPECT_FALSE(oracle_step(area, spin, 0.0));
  EXPECT_FALSE(accepts(area, spin));
  // Along a diagonal (v1 = -v0 exactly): a 7.5 x 0.5 body fits across the road along d, not along y.
  const Vec2 d{0.6, 0.8};
  EXPECT_TRUE(area.contains_pm_step({50, 3.5}, d, {50, 3.5}, d * -1.0, std::atan2(0.8, 0.6), 7.5, 0.5));
  EXPECT_FALSE(area.contains_pm_step({50, 3.5}, d, {50, 3.5}, d * -1.0, M_PI / 2, 7.5, 0.5));
  // Starting from rest, coming to rest, standing.
  EXPECT_TRUE(accepts(area, make_step(c, {0, 0}, {1, 0}, 0.0)));
  EXPECT_FALSE(accepts(area, make_step(c, {0, 0}, {1, 0}, M_PI / 2)));
  EXPECT_TRUE(accepts(area, make_step(c, {1, 0}, {0, 0}, M_PI)));
  EXPECT_FALSE(accepts(area, make_step(c, {1, 0}, {0, 0}, M_PI / 2)));
  EXPECT_TRUE(accepts(area, make_step(c, {0, 0}, {0, 0}, 0.0)));
  EXPECT_FALSE(accepts(area, make_step(c, {0, 0}, {0, 0}, 1.0)));
  // From rest sideways (heading along a after the start): out.
  EXPECT_FALSE(accepts(area, make_step(c, {0, 0}, {0, 0.1}, 0.0)));
  // Reaching the road's end while stopping, and not.
  EXPECT_TRUE(accepts(area, make_step({96, 1.75}, {3, 0}, {0, 0}, 0.0)));
  EXPECT_FALSE(accepts(area, make_step({96.5, 1.75}, {3, 0}, {0, 0}, 0.0)));
}

/// Lanelets 536, 538 and 540 of USA_US101-1_1_T-1 (CommonRoad 2020a) around x in [10, 30], their
/// bound points as the file has them: three lanes side by side whose shared bounds do not share
/// their points. Lanelet 540's left bound has points (15.7666, -5.4794), (19.4939, -5.511) and
/// (19.6214, -5.512) that lie up to 8.8e-5 below lanelet 538's right bound (its chord from
/// (18.3207, -5.501) to (21.0826, -5.5244)), leaving a sliver of that width outside the union
/// between the two lanes (536 and 538 have the like beside (14.55, -2.125)).
std::vector<Lanelet> us101_lanelets() {
  return {
      lanelet(536,
              {{3.8691, -2.1429},
               {14.4935, -2.122},
               {14.5533, -2.1253},
               {14.6041, -2.1281},
               {18.3476, -2.3338},
               {18.5712, -2.3383},
               {29.0338, -2.5496}},
              {{4.0595, 1.3226},
               {14.5732, 1.059},
               {14.7279, 1.0531},
               {14.7758, 1.0505},
               {18.5201, 0.84831},
               {18.6354, 0.84197},
               {29.1007, 0.76242}}),
      lanelet(538,
              {{10.3412, -5.4215},
               {14.458, -5.4682},
               {18.3207, -5.501},
               {21.0826, -5.5244},
               {24.7103, -5.7238},
               {24.8081, -5.7284},
               {29.0203, -5.8695}},
              {{10.4571, -2.1333},
               {14.4935, -2.122},
               {18.3476, -2.3338},
               {21.1459, -2.3903},
               {24.8893, -2.4659},
               {24.9601, -2.4673},
               {29.1306, -2.5515}}),
      lanelet(540,
              {{10.4522, -8.6494},
               {15.7075, -8.7445},
               {19.3065, -8.9401},
               {19.4901, -8.9471},
               {21.021, -8.9765},
               {21.0355, -8.9767},
               {24.8917, -9.0294},
               {29.9937, -9.0991}},
              {{10.5104, -5.4348},
               {15.7666, -5.4794},
               {19.4939, -5.511},
               {19.6214, -5.512},
               {21.0826, -5.5244},
               {21.2248, -5.5322},
               {24.9367, -5.7362},
               {30.098, -5.9047}}),
  };
}

/// States 36 to 38 of a planned point-mass trajectory there (a 4.298 x 1.674 car turning right
/// across the sliver): the rectangle at state 37 crosses the sliver at about 26 degrees to its width,
/// where the sliver is 1.1e-4 along the width, so contains_rectangle refuses it; both steps used to
/// be accepted, their hulls sliced across another direction, along which the sliver is under 1e-4.
void expect_us101_case(const DrivableArea& area) {
  const Vec2 p36{19.571646961713874, -4.827770716639143}, v36{0.1890888373973327, -0.13586765074099594};
  const Vec2 p37{19.703799298624556, -4.971668617210219}, v37{0.07521583642402918, -0.1519281504011565};
  const Vec2 p38{19.822815955311913, -5.086344410044911}, v38{0.16281747695068327, -0.07742343526822762};
  const double length = 4.298, width = 1.674, h37 = std::atan2(v37.y, v37.x);
  // A point of the sliver under the rectangle at state 37 (the dense oracle's witness): outside.
  const Vec2 hole{19.4939, -5.51097};
  EXPECT_FALSE(area.contains(hole));
  EXPECT_TRUE(area.contains(hole + Vec2{0, 1e-4}));
  EXPECT_TRUE(area.contains(hole - Vec2{0, 1e-4}));
  const Vec2 f{std::cos(h37), std::sin(h37)}, rel = hole - p37;
  ASSERT_LT(std::abs(dot(rel, f)), length / 2);
  ASSERT_LT(std::abs(cross(f, rel)), width / 2);
  EXPECT_FALSE(area.contains_rectangle(p37, h37, length, width));
  EXPECT_TRUE(area.contains_rectangle(p36, std::atan2(v36.y, v36.x), length, width));
  EXPECT_TRUE(area.contains_rectangle(p38, std::atan2(v38.y, v38.x), length, width));
  EXPECT_FALSE(area.contains_pm_step(p36, v36, p37, v37, 0.0, length, width));
  EXPECT_FALSE(area.contains_pm_step(p37, v37, p38, v38, 0.0, length, width));
  // A car on the sliver heading nearly along the road: its chords cross the sliver steeply, where
  // it is under 1e-4 along them, so the gap rule closes it; steps changing lanes there: accepted.
  const Vec2 q{19.5, -5.4};
  EXPECT_TRUE(area.contains_rectangle(q, 0.0, length, width));
  EXPECT_TRUE(area.contains_rectangle(q, -0.5, length, width));
  const Vec2 va{0.4, -0.02}, vb{0.4, -0.06}, wa{0.4, -0.2}, wb{0.35, -0.25};
  EXPECT_TRUE(area.contains_pm_step(q, va, q + (va + vb) * 0.5, vb, 0.0, length, width));
  EXPECT_TRUE(area.contains_pm_step(q, wa, q + (wa + wb) * 0.5, wb, 0.0, length, width));
}

TEST(DrivableAreaRectangle, StepNeverAcceptsAnEndRectangleThatIsRefused) {
  for (const auto pieces : {DrivableArea::Pieces::Use, DrivableArea::Pieces::None}) {
    const DrivableArea area(us101_lanelets(), pieces);
    expect_us101_case(area);
  }
}

// The same on the scenario file itself (skipped when the shared data is absent).
TEST(DrivableAreaRectangle, StepNeverAcceptsAnEndRectangleThatIsRefusedOnUS101) {
  const std::filesystem::path file =
      std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios/2020a/USA_US101-1_1_T-1.xml";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared data at " << file;
  const DrivableArea area(read_commonroad(file).lanelets);
  expect_us101_case(area);
}

struct Tally {
  int cases = 0, accepted = 0, well_inside = 0, refused_well_inside = 0;
  int refused_at_ends = 0;  ///< steps well inside refused, contains_rectangle refusing an end (seams)
  double seconds = 0.0;     ///< in the method under test
};

/// f() timed into t.seconds.
template <class F>
bool timed(Tally& t, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool r = f();
  t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// Random rectangles and steps over one layout, counted into the tallies; fails the test on any
/// accepted case the oracle finds leaving the union, and on any answer that changes without the
/// convex pieces (rectangles).
void run_random(const Layout& layout, std::uint64_t seed, int n_rects, int n_steps, Tally& rects, Tally& steps) {
  const DrivableArea area(layout.lanelets);
  const DrivableArea exact(layout.lanelets, DrivableArea::Pieces::None);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Aabb2 box = area.bounds();
  auto centre = [&] {
    for (;;) {
      const Vec2 p{box.lo.x + uni(rng) * box.size().x, box.lo.y + uni(rng) * box.size().y};
      if (area.contains(p)) return p;
    }
  };
  auto heading = [&](Vec2 p) {
    return uni(rng) < 0.2 ? uni(rng) * 2 * M_PI : layout.heading(p, rng) + (uni(rng) - 0.5) * 0.5;
  };
  constexpr double kWell = 0.05;  // "well inside": the body grown by this on every side stays inside
  // Over seams the point oracle closes slivers as the gap rule may (1e-4 across them).
  const double slack = layout.seams ? 1e-4 : 0.0;
  for (int i = 0; i < n_rects; ++i) {
    const Vec2 c = centre();
    const double h = heading(c);
    const bool got = timed(rects, [&] { return area.contains_rectangle(c, h, kLength, kWidth); });
    ASSERT_EQ(got, exact.contains_rectangle(c, h, kLength, kWidth)) << layout.name << " rect " << i;
    ++rects.cases;
    if (got) {
      ++rects.accepted;
      ASSERT_TRUE(oracle_rect(area, c, h, kLength, kWidth, 0.02, 0.1, slack))
          << layout.name << " rect " << i << ": accepted, the oracle finds it leaving; c " << c.x << " " << c.y << " h "
          << h;
    }
    if (oracle_rect(area, c, h, kLength + 2 * kWell, kWidth + 2 * kWell, 0.05, 0.4, slack)) {
      ++rects.well_inside;
      if (!got) ++rects.refused_well_inside;
    }
  }
  for (int i = 0; i < n_steps; ++i) {
    const Vec2 p0 = centre();
    const double h = heading(p0);
    const double speed = uni(rng) * 3.0;
    Vec2 v0 = Vec2{std::cos(h), std::sin(h)} * speed;
    const double am = uni(rng) * 0.6, aa = uni(rng) * 2 * M_PI;
    Vec2 v1 = v0 + Vec2{std::cos(aa), std::sin(aa)} * am;
    const double kind = uni(rng);
    if (kind < 0.05)
      v0 = {};
    else if (kind < 0.10)
      v1 = {};
    else if (kind < 0.15)
      v1 = v0 * -std::ldexp(1.0, std::uniform_int_distribution<int>(-2, 1)(rng));
    else if (kind < 0.20)
      v1 = v0 * 1.5;
    else if (kind < 0.23)  // nearly opposite: v passes beside 0, the heading turns fast
      v1 = v0 * -0.5 + Vec2{-v0.y, v0.x} * 0.05;
    const Step st = make_step(p0, v0, v1, heading(p0));
    const bool got = timed(steps, [&] { return accepts(area, st); });
    ++steps.cases;
    if (got) {
      ++steps.accepted;
      ASSERT_TRUE(oracle_step(area, st, 0.0, 48, 0.03, slack))
          << layout.name << " step " << i << ": accepted, the oracle finds it leaving; p0 " << p0.x << " " << p0.y
          << " v0 " << v0.x << " " << v0.y << " v1 " << v1.x << " " << v1.y << " rest " << st.rest;
      // Its rectangles, the ends first, as contains_rectangle judges them (seams included).
      int at = -1;
      ASSERT_TRUE(rectangles_accepted(area, st, 48, layout.seams ? 1e-4 : 0.0, &at))
          << layout.name << " step " << i << ": accepted, contains_rectangle refuses it at s = " << at << "/48; p0 "
          << p0.x << " " << p0.y << " v0 " << v0.x << " " << v0.y << " v1 " << v1.x << " " << v1.y << " rest "
          << st.rest;
    }
    if (oracle_step(area, st, kWell, 16, 0.1, slack)) {
      ++steps.well_inside;
      // Over a seam contains_rectangle may refuse an end of a step well inside (a corner in the
      // sliver, or chords crossing it too shallowly); the step must follow it.
      if (!got && layout.seams && !rectangles_accepted(area, st, 1))
        ++steps.refused_at_ends;
      else if (!got)
        ++steps.refused_well_inside;
    }
  }
}

TEST(DrivableAreaRectangle, RandomCasesNeverAcceptWhatTheOracleRefuses) {
  const auto t0 = std::chrono::steady_clock::now();
  Tally rects_all, steps_all;
  std::uint64_t seed = 7;
  for (const Layout& layout : {straight_road(), curved_road(), roads_with_holes(), intersection(), seamed_road()}) {
    Tally rects, steps;
    run_random(layout, seed++, 1000, layout.seams ? 600 : 400, rects, steps);
    if (HasFatalFailure()) return;
    std::printf(
        "[ %-12s ] rectangles %d: %d accepted, %d well inside, %d of them refused; steps %d: %d accepted, %d well "
        "inside, %d of them refused (%d more with an end rectangle refused)\n",
        layout.name, rects.cases, rects.accepted, rects.well_inside, rects.refused_well_inside, steps.cases,
        steps.accepted, steps.well_inside, steps.refused_well_inside, steps.refused_at_ends);
    // Rectangles are exact: one with 0.05 to spare is never refused (but for a seam under it,
    // crossing the rectangle's chords too shallowly, or under a corner).
    if (layout.seams)
      EXPECT_LT(rects.refused_well_inside, 0.1 * rects.well_inside) << layout.name;
    else
      EXPECT_EQ(rects.refused_well_inside, 0) << layout.name;
    EXPECT_GT(rects.well_inside, rects.cases / 10) << layout.name;
    EXPECT_GT(steps.well_inside, steps.cases / 10) << layout.name;
    EXPECT_LT(steps.refused_well_inside, 0.05 * steps.well_inside) << layout.name;
    for (auto [all, one] : {std::pair{&rects_all, &rects}, std::pair{&steps_all, &steps}}) {
      all->cases += one->cases;
      all->accepted += one->accepted;
      all->well_inside += one->well_inside;
      all->refused_well_inside += one->refused_well_inside;
      all->refused_at_ends += one->refused_at_ends;
      all->seconds += one->seconds;
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[ all          ] rectangles %d (%d well inside, %d refused; %.1f us each), steps %d (%d well inside, %d "
      "refused; %.1f us each), %.0f ms in all\n",
      rects_all.cases, rects_all.well_inside, rects_all.refused_well_inside, 1e6 * rects_all.seconds / rects_all.cases,
      steps_all.cases, steps_all.well_inside, steps_all.refused_well_inside, 1e6 * steps_all.seconds / steps_all.cases,
      ms);
}

}  // namespace
}  // namespace mortonplan
