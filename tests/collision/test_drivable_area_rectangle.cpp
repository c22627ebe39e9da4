// DrivableArea::contains_rectangle and contains_pm_step: hand cases, and random rectangles and
// point-mass steps over four road layouts against a slow oracle (dense sampling of the body, at many
// instants, with contains(Vec2)).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "mortonplan/collision/drivable_area.hpp"
#include "mortonplan/core/error.hpp"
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

/// The body at centre c, heading h: sample points (its boundary every <= `boundary` map units, a grid
/// over its area every <= `inner`), each tested with contains(Vec2).
bool oracle_rect(const DrivableArea& area, Vec2 c, double h, double length, double width, double boundary = 0.05,
                 double inner = 0.4) {
  const Vec2 f{std::cos(h), std::sin(h)}, l{-f.y, f.x};
  auto at = [&](double x, double y) { return area.contains(c + f * (x * length / 2) + l * (y * width / 2)); };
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
/// v = 0, when v0 and v1 are exactly opposite), each sampled as oracle_rect does; grown by `grow` on
/// every side.
bool oracle_step(const DrivableArea& area, const Step& st, double grow, int instants = 24, double boundary = 0.05) {
  const double length = kLength + 2 * grow, width = kWidth + 2 * grow;
  // v0 and v1 exactly opposite (the random cases make them so by scaling with powers of 2): v(s) is
  // along v0 except at the one instant where it is 0, though rounding makes v(s) noise near there.
  const bool opposite = cross(st.v0, st.v1) == 0.0 && dot(st.v0, st.v1) < 0.0;
  auto body = [&](double s, bool at_rest) {
    const Vec2 v = opposite ? st.v0 : st.vel(s);
    const double h = at_rest || v == Vec2{} ? st.rest : std::atan2(v.y, v.x);
    return oracle_rect(area, s == 1.0 ? st.p1 : st.pos(s), h, length, width, boundary);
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

struct Tally {
  int cases = 0, accepted = 0, well_inside = 0, refused_well_inside = 0;
  double seconds = 0.0;  ///< in the method under test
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
  for (int i = 0; i < n_rects; ++i) {
    const Vec2 c = centre();
    const double h = heading(c);
    const bool got = timed(rects, [&] { return area.contains_rectangle(c, h, kLength, kWidth); });
    ASSERT_EQ(got, exact.contains_rectangle(c, h, kLength, kWidth)) << layout.name << " rect " << i;
    ++rects.cases;
    if (got) {
      ++rects.accepted;
      ASSERT_TRUE(oracle_rect(area, c, h, kLength, kWidth, 0.02, 0.1))
          << layout.name << " rect " << i << ": accepted, the oracle finds it leaving; c " << c.x << " " << c.y << " h "
          << h;
    }
    if (oracle_rect(area, c, h, kLength + 2 * kWell, kWidth + 2 * kWell)) {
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
      ASSERT_TRUE(oracle_step(area, st, 0.0, 48, 0.03))
          << layout.name << " step " << i << ": accepted, the oracle finds it leaving; p0 " << p0.x << " " << p0.y
          << " v0 " << v0.x << " " << v0.y << " v1 " << v1.x << " " << v1.y << " rest " << st.rest;
    }
    if (oracle_step(area, st, kWell, 16, 0.1)) {
      ++steps.well_inside;
      if (!got) ++steps.refused_well_inside;
    }
  }
}

TEST(DrivableAreaRectangle, RandomCasesNeverAcceptWhatTheOracleRefuses) {
  const auto t0 = std::chrono::steady_clock::now();
  Tally rects_all, steps_all;
  std::uint64_t seed = 7;
  for (const Layout& layout : {straight_road(), curved_road(), roads_with_holes(), intersection()}) {
    Tally rects, steps;
    run_random(layout, seed++, 1000, 400, rects, steps);
    if (HasFatalFailure()) return;
    std::printf(
        "[ %-12s ] rectangles %d: %d accepted, %d well inside, %d of them refused; steps %d: %d accepted, %d well "
        "inside, %d of them refused\n",
        layout.name, rects.cases, rects.accepted, rects.well_inside, rects.refused_well_inside, steps.cases,
        steps.accepted, steps.well_inside, steps.refused_well_inside);
    // Rectangles are exact: one with 0.05 to spare is never refused.
    EXPECT_EQ(rects.refused_well_inside, 0) << layout.name;
    EXPECT_GT(rects.well_inside, rects.cases / 10) << layout.name;
    EXPECT_GT(steps.well_inside, steps.cases / 10) << layout.name;
    EXPECT_LT(steps.refused_well_inside, 0.05 * steps.well_inside) << layout.name;
    for (auto [all, one] : {std::pair{&rects_all, &rects}, std::pair{&steps_all, &steps}}) {
      all->cases += one->cases;
      all->accepted += one->accepted;
      all->well_inside += one->well_inside;
      all->refused_well_inside += one->refused_well_inside;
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
