// What the viewer draws over the cage and under its legend, without GL: the creased cube's tag
// lines (render/core/cage_tags.h: 4 semi-sharp edges, 1 infinitely sharp, 2 corners, as `subdiv
// info` counts them) and the field histogram along a colour scale (render/core/field_histogram.h).
#include "render/core/cage_tags.h"
#include "render/core/field_histogram.h"
#include "mesh/mesh_io.h"
#include "mesh/topology_stats.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace subdiv;
using namespace subdiv::render;

TEST(CageTags, CreasedCubeEdgesAndCorners) {
  const Mesh cube = read_mesh(test::model("creased_cube.obj"));
  const CageTagLines t = cage_tag_lines(cube, 0.1);
  const TopologyStats s = topology_stats(cube);
  EXPECT_EQ(t.n_semi_sharp, 4);
  EXPECT_EQ(t.n_infinitely_sharp, 1);
  EXPECT_EQ(t.n_semi_sharp + t.n_infinitely_sharp, s.crease_edges);
  EXPECT_EQ(t.n_infinitely_sharp, s.infinitely_sharp_edges);
  EXPECT_EQ(t.n_corners, 2);
  EXPECT_EQ(t.n_corners, s.corners);
  EXPECT_EQ(t.semi_sharp.segments.size(), 2u * 4);
  EXPECT_EQ(t.infinitely_sharp.segments.size(), 2u);
  EXPECT_EQ(t.corners.segments.size(), 2u * 3 * 2);
  // The infinitely sharp edge joins vertices 0 (-1,-1,-1) and 4 (-1,-1,1).
  const glm::vec3 a = t.infinitely_sharp.positions[0], b = t.infinitely_sharp.positions[1];
  EXPECT_FLOAT_EQ(std::min(a.z, b.z), -1.0f);
  EXPECT_FLOAT_EQ(std::max(a.z, b.z), 1.0f);
  EXPECT_FLOAT_EQ(a.x, -1.0f);
  EXPECT_FLOAT_EQ(a.y, -1.0f);
  // Each corner's cross is centred on its vertex, `corner_size` long.
  const glm::vec3 c0 = t.corners.positions[0], c1 = t.corners.positions[1];
  EXPECT_NEAR(glm::length(c1 - c0), 0.1f, 1e-6f);
  EXPECT_NEAR(glm::length(0.5f * (c0 + c1) - glm::vec3(-1.0f)), 0.0f, 1e-6f);
  // An untagged cube has none.
  const CageTagLines plain = cage_tag_lines(read_mesh(test::model("cube.obj")), 0.1);
  EXPECT_EQ(plain.n_semi_sharp + plain.n_infinitely_sharp + plain.n_corners, 0);
  EXPECT_TRUE(plain.corners.positions.empty());
}

TEST(FieldHistogram, BinsFollowTheScaleAndCountOutliersApart) {
  ColorScale lin;
  lin.lo = -1, lin.hi = 1;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values = {-1.0f, -0.9f, -0.1f, 0.0f, 0.1f, 0.95f, 1.0f, -2.0f, 3.0f, inf, -inf, nan};
  const FieldHistogram h = field_histogram(values, lin, 4);
  ASSERT_EQ(h.counts.size(), 4u);
  EXPECT_EQ(h.counts[0], 2.0f);  // -1, -0.9
  EXPECT_EQ(h.counts[1], 1.0f);  // -0.1
  EXPECT_EQ(h.counts[2], 2.0f);  // 0, 0.1
  EXPECT_EQ(h.counts[3], 2.0f);  // 0.95, 1 (the high end is in the last bin)
  EXPECT_EQ(h.below, 2u);        // -2, -inf
  EXPECT_EQ(h.above, 2u);        // 3, +inf
  EXPECT_EQ(h.undefined, 1u);
  EXPECT_EQ(h.total, values.size());
  EXPECT_EQ(h.max_count, 2.0f);
  // A log scale: decades get equal bins.
  ColorScale lg;
  lg.lo = 1e-3, lg.hi = 1e1, lg.log = true;
  const FieldHistogram l = field_histogram({1.5e-3f, 2e-2f, 5e-2f, 0.5f, 5.0f, 0.0f}, lg, 4);
  EXPECT_EQ(l.counts[0], 1.0f);
  EXPECT_EQ(l.counts[1], 2.0f);
  EXPECT_EQ(l.counts[2], 1.0f);
  EXPECT_EQ(l.counts[3], 1.0f);
  EXPECT_EQ(l.below, 1u);  // 0 lies below a log range
  EXPECT_EQ(field_histogram({}, lin, 0).counts.size(), 1u);
  // By area: a bin holds its values' weights; outliers still count values.
  const FieldHistogram w = field_histogram({-0.9f, -0.8f, 0.5f, 2.0f}, lin, 2, {1.0, 3.0, 0.5, 7.0});
  EXPECT_EQ(w.counts[0], 4.0f);
  EXPECT_EQ(w.counts[1], 0.5f);
  EXPECT_EQ(w.above, 1u);
  EXPECT_EQ(w.max_count, 4.0f);
}
