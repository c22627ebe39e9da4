// The data `plot` hands to tools/plot.py: outlines and obstacle frames.
#include <gtest/gtest.h>

#include <vector>

#include "mortonplan/eval/plot_data.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan {
namespace {

TEST(PlotData, OutlinesAndFrames) {
  const std::vector<Vec2> circle = outline(Circle{2.0, {1, 1}}, 32);
  ASSERT_EQ(circle.size(), 32u);
  for (Vec2 p : circle) EXPECT_NEAR(norm(p - Vec2{1, 1}), 2.0, 1e-12);
  EXPECT_EQ(outline(Rectangle{4, 2, {0, 0}, 0}).size(), 4u);

  const Scenario s = generate_synthetic({100.0, 10, 5, 3});
  const Path path = {{0, 0, 0}, {50, 50, 5}, {100, 100, 10}};
  const nlohmann::json d = make_plot_data(s, 0, path, 0.5, "title");
  EXPECT_EQ(d["title"], "title");
  EXPECT_EQ(d["lanelets"].size(), 1u);
  EXPECT_EQ(d["path"].size(), 3u);
  EXPECT_EQ(d["goals"].size(), 1u);
  EXPECT_EQ(d["t_range"][0], 0);
  EXPECT_EQ(d["t_range"][1], 10);
  // 5 trajectory obstacles existing on steps 0..10: one frame each per step.
  EXPECT_EQ(d["obstacles"].size(), 5u * 11u);
  for (const auto& o : d["obstacles"]) {
    const int t = o["t"].get<int>();
    EXPECT_GE(t, 0);
    EXPECT_LE(t, 10);
    ASSERT_EQ(o["polygons"].size(), 1u);
    EXPECT_EQ(o["polygons"][0].size(), 4u);
  }
  const nlohmann::json few = make_plot_data(s, 0, path, 0.5, "t", 4);
  EXPECT_LE(few["obstacles"].size(), 5u * 4u);
  EXPECT_EQ(few["frame_stride"], 3);
}

}  // namespace
}  // namespace mortonplan
