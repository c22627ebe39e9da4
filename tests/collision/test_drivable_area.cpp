// DrivableArea against a dense-sampling oracle over random unions of lanelet polygons.

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/collision/drivable_area.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "support/oracle.hpp"

namespace mortonplan {
namespace {

/// Lanelet whose polygon is exactly `poly` (split into a right bound and a reversed left bound).
Lanelet lanelet_of(std::int64_t id, const std::vector<Vec2>& poly) {
  Lanelet l;
  l.id = id;
  const std::size_t k = poly.size() / 2;
  l.right_bound.assign(poly.begin(), poly.begin() + static_cast<std::ptrdiff_t>(k));
  for (std::size_t i = poly.size(); i-- > k;) l.left_bound.push_back(poly[i]);
  return l;
}

Lanelet square(std::int64_t id, double x0, double y0, double x1, double y1) {
  return lanelet_of(id, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

double union_distance(const std::vector<Shape>& polys, Vec2 p) {
  double d = 1e300;
  for (const Shape& s : polys) d = std::min(d, distance(s, p));
  return d;
}

std::vector<Shape> polygons_of(const std::vector<Lanelet>& ls) {
  std::vector<Shape> out;
  for (const Lanelet& l : ls) out.push_back(l.polygon());
  return out;
}

TEST(DrivableArea, LaneletPolygonHelperRoundTrips) {
  const std::vector<Vec2> poly{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_EQ(lanelet_of(1, poly).polygon().vertices, poly);
}

TEST(DrivableArea, PointsAndSimpleSegments) {
  const std::vector<Lanelet> ls{square(1, 0, 0, 1, 1), square(2, 1, 0, 2, 1),
                                lanelet_of(3, {{0, 1}, {1, 1}, {1, 3}, {3, 3}, {3, 4}, {0, 4}})};  // L-shape
  const DrivableArea area(ls);
  EXPECT_FALSE(area.empty());
  EXPECT_EQ(area.bounds(), (Aabb2{{0, 0}, {3, 4}}));
  EXPECT_TRUE(area.contains({0.5, 0.5}));
  EXPECT_TRUE(area.contains({1.0, 0.5}));  // shared edge
  EXPECT_TRUE(area.contains({2.0, 1.0}));  // corner, closed
  EXPECT_FALSE(area.contains({2.0001, 1.0}));
  EXPECT_FALSE(area.contains({2, 2}));                         // in the L's notch
  EXPECT_TRUE(area.contains_segment({0.1, 0.5}, {1.9, 0.5}));  // across the shared edge
  EXPECT_TRUE(area.contains_segment({0, 0}, {2, 0}));          // along the boundary
  EXPECT_TRUE(area.contains_segment({1, 0}, {1, 1}));          // along the shared edge
  EXPECT_TRUE(area.contains_segment({0.5, 0.5}, {0.5, 3.5}));
  EXPECT_TRUE(area.contains_segment({0.5, 3.5}, {2.9, 3.1}));
  EXPECT_FALSE(area.contains_segment({0.9, 2.5}, {2.5, 3.5}));  // both ends inside the L, cuts the notch
  EXPECT_FALSE(area.contains_segment({1.5, 0.5}, {1.5, 1.5}));  // leaves through the top
  EXPECT_TRUE(area.contains_segment({0.5, 0.5}, {0.5, 0.5}));
  EXPECT_FALSE(area.contains_segment({2.5, 0.5}, {2.5, 0.5}));
  const DrivableArea none(std::span<const Lanelet>{});
  EXPECT_TRUE(none.empty());
  EXPECT_FALSE(none.contains({0, 0}));
}

TEST(DrivableArea, GapsAndOverlapsBelowTheToleranceAreClosed) {
  const std::vector<Lanelet> gap{square(1, 0, 0, 1, 1), square(2, 1.0 + 4e-7, 0, 2, 1)};
  EXPECT_TRUE(DrivableArea(gap).contains_segment({0.5, 0.5}, {1.5, 0.5}));
  // Real CommonRoad seams (USA_US101-20_1_T-1 has 4.5e-5 m) are closed; 1e-4 is the tolerance.
  const std::vector<Lanelet> seam{square(1, 0, 0, 1, 1), square(2, 1.0 + 4.5e-5, 0, 2, 1)};
  EXPECT_TRUE(DrivableArea(seam).contains_segment({0.5, 0.5}, {1.5, 0.5}));
  const std::vector<Lanelet> wide{square(1, 0, 0, 1, 1), square(2, 1.0 + 3e-4, 0, 2, 1)};
  EXPECT_FALSE(DrivableArea(wide).contains_segment({0.5, 0.5}, {1.5, 0.5}));
  const std::vector<Lanelet> overlap{square(1, 0, 0, 1, 1), square(2, 1.0 - 3e-7, 0, 2, 1)};
  EXPECT_TRUE(DrivableArea(overlap).contains_segment({0.5, 0.5}, {1.5, 0.5}));
}

TEST(DrivableAreaOracle, RandomUnionsOfSquaresAndLShapes) {
  std::mt19937_64 g(41);
  int inside = 0, outside = 0, unconfirmed_false = 0, n = 0;
  for (int scene = 0; scene < 60; ++scene) {
    // A random subset of a 5 x 5 grid of unit cells; some cells are L-shaped lanelets covering a
    // 2 x 2 block minus one cell; neighbouring cells are shifted by sub-micrometre gaps/overlaps.
    std::vector<Lanelet> ls;
    std::int64_t id = 1;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        const int kind = test::uni_int(g, 0, 9);
        const double e = test::uni(g, -4e-7, 4e-7);
        const double x0 = i + e, y0 = j, x1 = i + 1.0, y1 = j + 1.0;
        if (kind < 5) {
          ls.push_back(square(id++, x0, y0, x1, y1));
        } else if (kind == 5 && i < 4 && j < 4) {
          ls.push_back(lanelet_of(id++, {{x0, y0}, {x1 + 1, y0}, {x1 + 1, y1}, {x1, y1}, {x1, y1 + 1}, {x0, y1 + 1}}));
        }
      }
    }
    const DrivableArea area(ls);
    const std::vector<Shape> polys = polygons_of(ls);
    for (int m = 0; m < 40; ++m, ++n) {
      const Vec2 a{test::uni(g, 0, 5), test::uni(g, 0, 5)};
      const double ang = test::uni(g, 0, 6.3), len = test::uni(g, 0, 3);
      Vec2 b = a + Vec2{len * std::cos(ang), len * std::sin(ang)};
      if (m % 5 == 0) b = {std::round(b.x), b.y};  // axis-aligned runs along shared edges
      if (m % 7 == 0) b = {a.x, b.y};
      const bool got = area.contains_segment(a, b);
      double worst = 0.0;
      for (int i = 0; i <= 2000; ++i) worst = std::max(worst, union_distance(polys, lerp(a, b, i / 2000.0)));
      if (got) {
        ++inside;
        EXPECT_LE(worst, 1e-4) << "segment accepted but leaves the area by " << worst;  // gap tolerance
      } else {
        ++outside;
        if (worst <= 1e-4) ++unconfirmed_false;  // the 2000-sample oracle may miss a short excursion
      }
      // Point queries agree with the closed union (sub-micrometre seams aside).
      const double da = union_distance(polys, a);
      if (da == 0.0) {
        EXPECT_TRUE(area.contains(a));
      }
      if (da > 1e-6) {
        EXPECT_FALSE(area.contains(a));
      }
    }
  }
  EXPECT_GT(inside, n / 10);
  EXPECT_GT(outside, n / 10);
  EXPECT_LE(unconfirmed_false, n / 200);
}

TEST(DrivableAreaOracle, RandomNonConvexPolygons) {
  std::mt19937_64 g(42);
  int n = 0, accepted = 0;
  for (int scene = 0; scene < 100; ++scene) {
    std::vector<Lanelet> ls;
    for (int k = 0; k < 4; ++k) {
      const Shape s = test::random_shape(g, 3.0);
      if (!std::holds_alternative<Polygon>(s)) continue;
      Polygon p = std::get<Polygon>(s);
      const Vec2 off{test::uni(g, 0, 4), test::uni(g, 0, 4)};
      for (Vec2& v : p.vertices) v += off;
      ls.push_back(lanelet_of(k, p.vertices));
    }
    if (ls.empty()) continue;
    const DrivableArea area(ls);
    const std::vector<Shape> polys = polygons_of(ls);
    for (int m = 0; m < 40; ++m, ++n) {
      const Vec2 a{test::uni(g, 0, 5), test::uni(g, 0, 5)};
      const Vec2 b = a + Vec2{test::uni(g, -2, 2), test::uni(g, -2, 2)};
      double worst = 0.0;
      for (int i = 0; i <= 2000; ++i) worst = std::max(worst, union_distance(polys, lerp(a, b, i / 2000.0)));
      if (area.contains_segment(a, b)) {
        ++accepted;
        EXPECT_LE(worst, 1e-4);  // gap tolerance
      } else {
        // Rejected: find a witness point outside with a much denser sweep.
        double w2 = worst;
        for (int i = 0; i <= 200000 && w2 == 0.0; ++i)
          w2 = std::max(w2, union_distance(polys, lerp(a, b, i / 200000.0)));
        EXPECT_GT(w2, 0.0) << "rejected (" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << ")";
      }
    }
  }
  EXPECT_GT(accepted, n / 20);
}

// The convex-piece fast paths change no answer: the same segments and points, with and without them.
void expect_pieces_agree(const std::vector<Lanelet>& ls, const Aabb2& box, double max_len, std::uint64_t seed, int n,
                         int* accepted = nullptr) {
  const DrivableArea fast(ls), exact(ls, DrivableArea::Pieces::None);
  EXPECT_EQ(exact.piece_count(), 0u);
  std::mt19937_64 g(seed);
  for (int m = 0; m < n; ++m) {
    const Vec2 a{test::uni(g, box.lo.x, box.hi.x), test::uni(g, box.lo.y, box.hi.y)};
    const double ang = test::uni(g, 0, 6.3), len = test::uni(g, 0, max_len);
    const Vec2 b = a + Vec2{len * std::cos(ang), len * std::sin(ang)};
    const bool got = fast.contains_segment(a, b);
    ASSERT_EQ(got, exact.contains_segment(a, b)) << "(" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << ")";
    ASSERT_EQ(fast.contains(a), exact.contains(a)) << a.x << ", " << a.y;
    if (accepted) *accepted += got;
  }
}

// A curved road of several lanelets side by side and in sequence, bounds of equal point counts,
// with jitter, one lanelet with a twisted quad (its polygon crosses itself) and one lanelet whose
// bounds differ in count.
TEST(DrivableAreaPieces, CurvedRoadsAgreeWithThePolygons) {
  std::mt19937_64 g(7);
  for (int scene = 0; scene < 20; ++scene) {
    std::vector<Lanelet> ls;
    std::int64_t id = 1;
    const double radius = test::uni(g, 20, 80), width = test::uni(g, 2.5, 4.0);
    for (int lane = 0; lane < 3; ++lane) {
      for (int part = 0; part < 3; ++part) {
        Lanelet l;
        l.id = id++;
        const int pts = 8 + test::uni_int(g, 0, 20);
        for (int i = 0; i < pts; ++i) {
          const double ang = (part + double(i) / (pts - 1)) * 0.4;
          const double ri = radius + lane * width, ro = ri + width;
          Vec2 in{ri * std::cos(ang), ri * std::sin(ang)}, out{ro * std::cos(ang), ro * std::sin(ang)};
          in += Vec2{test::uni(g, -0.05, 0.05), test::uni(g, -0.05, 0.05)};
          if (lane == 0 && part == 0 && i == 3) out = in + (in - out) * 0.1;  // a twisted quad
          l.right_bound.push_back(in);
          l.left_bound.push_back(out);
        }
        if (lane == 2 && part == 1) l.left_bound.pop_back();  // unequal bounds: no pieces
        ls.push_back(l);
      }
    }
    Aabb2 box;
    for (const Lanelet& l : ls)
      for (const auto* bound : {&l.left_bound, &l.right_bound})
        for (Vec2 v : *bound) box.expand(v);
    int accepted = 0;
    expect_pieces_agree(ls, box, 3.0, 100 + scene, 1500, &accepted);
    EXPECT_GT(accepted, 100);
    // Most quads are convex and inside; the self-intersecting and the unequal lanelets give none.
    const std::size_t pieces = DrivableArea(ls).piece_count();
    std::size_t quads = 0;
    for (const Lanelet& l : ls)
      if (l.left_bound.size() == l.right_bound.size()) quads += l.left_bound.size() - 1;
    EXPECT_GT(pieces, quads / 2);
    EXPECT_LT(pieces, quads + 1);
  }
}

// Point containment (crossing number over the edge slabs, plus the 1e-9 boundary band) against a
// brute force over every edge, on star-shaped polygons of 3 to 200 vertices (1 to 25 slabs), for
// random points, points on and next to edges, and vertices.
TEST(DrivableAreaSlabs, PointsMatchABruteForceOverEveryEdge) {
  std::mt19937_64 g(11);
  int inside = 0, band = 0, n = 0;
  for (int scene = 0; scene < 300; ++scene) {
    const int nv = scene % 3 == 0 ? test::uni_int(g, 3, 12) : test::uni_int(g, 16, 200);
    std::vector<Vec2> v;
    const Vec2 c{test::uni(g, -50, 50), test::uni(g, -50, 50)};
    const double stretch = test::uni(g, 0.2, 5.0);  // long in x or in y: either slab axis
    for (int i = 0; i < nv; ++i) {
      const double ang = 6.283185307179586 * i / nv, r = test::uni(g, 1.0, 10.0);
      v.push_back(c + Vec2{r * std::cos(ang) * stretch, r * std::sin(ang)});
    }
    const DrivableArea area(std::vector<Lanelet>{lanelet_of(1, v)});
    const Aabb2 box = area.bounds();
    for (int m = 0; m < 60; ++m, ++n) {
      Vec2 p{test::uni(g, box.lo.x - 1, box.hi.x + 1), test::uni(g, box.lo.y - 1, box.hi.y + 1)};
      const int e = test::uni_int(g, 0, nv - 1);
      if (m % 3 == 1) p = lerp(v[e], v[(e + 1) % nv], test::uni(g, 0, 1)) + Vec2{test::uni(g, -2e-9, 2e-9), 0.0};
      if (m % 10 == 2) p = v[e];
      double d2 = 1e300;
      for (int i = 0, j = nv - 1; i < nv; j = i++) d2 = std::min(d2, detail::point_segment_d2(p, v[j], v[i]));
      const bool brute = detail::point_in_polygon_parity(v.data(), v.size(), p) || d2 <= 1e-18;
      inside += brute;
      band += d2 <= 1e-18;
      ASSERT_EQ(area.contains(p), brute) << "scene " << scene << " point " << m;
    }
  }
  EXPECT_GT(inside, n / 5);
  EXPECT_GT(band, n / 20);
}

// A lanelet whose polygon crosses itself (its left bound swings across the right one) gets no
// pieces: the rung test alone cannot see an edge reaching into a quad through a bound edge.
TEST(DrivableAreaPieces, SelfIntersectingLaneletsGetNone) {
  Lanelet l;
  l.id = 1;
  l.right_bound = {{0, 0}, {2, 0}, {4, 0}, {6, 0}};
  l.left_bound = {{0, 2}, {2, 2}, {4, -1}, {6, 2}};
  EXPECT_EQ(DrivableArea(std::vector<Lanelet>{l}).piece_count(), 0u);
  l.left_bound = {{0, 2}, {2, 2}, {4, 1}, {6, 2}};  // the same lanelet, simple
  EXPECT_GT(DrivableArea(std::vector<Lanelet>{l}).piece_count(), 0u);
  l.left_bound = {{0, 2}, {2, 2}, {4, -1}, {6, 2}};
  Aabb2 box;
  box.expand(Vec2{-1, -2});
  box.expand(Vec2{7, 3});
  expect_pieces_agree({l}, box, 3.0, 9, 3000);
}

TEST(DrivableAreaPieces, SharedScenariosAgreeWithThePolygons) {
  const std::filesystem::path dir = std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent";
  int files = 0;
  std::size_t pieces = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".xml") continue;
    const Scenario s = read_commonroad(e.path());
    if (s.lanelets.empty()) continue;
    ++files;
    const DrivableArea area(s.lanelets);
    pieces += area.piece_count();
    int accepted = 0;
    expect_pieces_agree(s.lanelets, area.bounds(), 3.0, 5, 3000, &accepted);
    EXPECT_GT(accepted, 0) << e.path();
  }
  EXPECT_GT(files, 0);
  EXPECT_GT(pieces, 100u);
}

}  // namespace
}  // namespace mortonplan
