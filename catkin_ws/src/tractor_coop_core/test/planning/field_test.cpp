#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/Field.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using namespace tractor_coop;
using tractor_coop::test_support::errorOf;

namespace {

Field fieldFromText(const std::string& text) { return Field::fromYaml(YamlReader(YAML::Load(text), "field")); }

FieldSpec polygonSpec(std::vector<Eigen::Vector2d> v, double dir = 0.0, double headland = 7.0) {
  FieldSpec s;
  s.shape = FieldSpec::Shape::Polygon;
  s.vertices = std::move(v);
  s.row_direction = dir;
  s.headland_depth = headland;
  return s;
}

}  // namespace

TEST(Field, PaperRectangleHasTwelveRowsBetweenHeadlands) {
  const Field f = Field::rectangle(100.0, 12, 2.2, 7.0);
  ASSERT_EQ(f.swaths().size(), 12u);
  for (int i = 0; i < 12; ++i) {
    const Swath& s = f.swaths()[i];
    EXPECT_EQ(s.index, i);
    EXPECT_NEAR(s.start.x(), 7.0, 1e-9);
    EXPECT_NEAR(s.end.x(), 107.0, 1e-9);
    EXPECT_NEAR(s.start.y(), (i + 0.5) * 2.2, 1e-9);
    EXPECT_NEAR(s.end.y(), s.start.y(), 1e-12);
    EXPECT_NEAR(s.length(), 100.0, 1e-9);
  }
  EXPECT_NEAR(f.unworkedWidth(), 0.0, 1e-9);
  EXPECT_TRUE(f.contains({0.0, 0.0}));
  EXPECT_TRUE(f.contains({114.0, 26.4}));
  EXPECT_FALSE(f.contains({114.01, 10.0}));
  EXPECT_NEAR(f.overshoot({116.0, 5.0}).along_rows, 2.0, 1e-9);
  EXPECT_NEAR(f.overshoot({110.0, 5.0}).along_rows, -4.0, 1e-9);
  EXPECT_NEAR(f.overshoot({110.0, 5.0}).across_rows, -5.0, 1e-9);
  EXPECT_NEAR(f.overshoot({110.0, -0.7}).across_rows, 0.7, 1e-9);
  EXPECT_NEAR(f.overshoot({110.0, -0.7}).along_rows, -4.0, 1e-9);
}

TEST(Field, RectangleByWidthLeavesTheRemainderUnworked) {
  const Field f = fieldFromText("{type: rectangle, row_length: 50, width: 27, swath_width: 2.2, headland_depth: 6}");
  EXPECT_EQ(f.swaths().size(), 12u);
  EXPECT_NEAR(f.unworkedWidth(), 0.6, 1e-9);
}

TEST(Field, ConvexPolygonSwathsAreClippedAndParallelToRows) {
  const double dir = 0.3;
  const FieldSpec spec = polygonSpec({{0, 0}, {120, 10}, {140, 60}, {60, 90}, {-10, 40}}, dir, 8.0);
  const Field f = Field::fromSpec(spec);
  ASSERT_GE(f.swaths().size(), 10u);
  const Eigen::Vector2d axis(std::cos(dir), std::sin(dir));
  const Eigen::Vector2d across(-axis.y(), axis.x());
  for (std::size_t i = 0; i < f.swaths().size(); ++i) {
    const Swath& s = f.swaths()[i];
    EXPECT_NEAR((s.end - s.start).normalized().dot(axis), 1.0, 1e-12);
    if (i > 0) {
      EXPECT_NEAR((s.start - f.swaths()[i - 1].start).dot(across), 2.2, 1e-9);
    }
    // The whole implement width stays inside the field, with the headland in front of each row end.
    for (double side : {-1.1, 1.1}) {
      EXPECT_TRUE(f.contains(s.start + side * across - 8.0 * axis + 1e-7 * axis));
      EXPECT_TRUE(f.contains(s.end + side * across + 8.0 * axis - 1e-7 * axis));
    }
    // ... and exactly the headland: one edge of the strip touches the boundary there.
    const double slackStart = std::max(f.overshoot(s.start - 1.1 * across - 8.0 * axis).along_rows,
                                       f.overshoot(s.start + 1.1 * across - 8.0 * axis).along_rows);
    EXPECT_NEAR(slackStart, 0.0, 1e-7);
  }
}

TEST(Field, PolygonWindingDoesNotMatter) {
  const std::vector<Eigen::Vector2d> ccw{{0, 0}, {100, 0}, {100, 30}, {0, 30}};
  const std::vector<Eigen::Vector2d> cw{{0, 0}, {0, 30}, {100, 30}, {100, 0}};
  const Field a = Field::fromSpec(polygonSpec(ccw));
  const Field b = Field::fromSpec(polygonSpec(cw));
  ASSERT_EQ(a.swaths().size(), b.swaths().size());
  for (std::size_t i = 0; i < a.swaths().size(); ++i) EXPECT_TRUE(a.swaths()[i].start.isApprox(b.swaths()[i].start));
}

TEST(Field, InvalidFieldsSayWhatIsWrong) {
  EXPECT_EQ(errorOf([] { Field::rectangle(100, 12, 0.0, 7); }), "field.swath_width = 0: must be > 0");
  EXPECT_EQ(errorOf([] { Field::rectangle(100, 12, -2.2, 7); }), "field.swath_width = -2.2: must be > 0");
  EXPECT_EQ(errorOf([] { Field::rectangle(0, 12, 2.2, 7); }), "field.row_length = 0: must be > 0");
  EXPECT_EQ(errorOf([] { Field::rectangle(100, 0, 2.2, 7); }), "field.swaths = 0: must be >= 1");
  EXPECT_EQ(errorOf([] { Field::rectangle(100, 12, 2.2, -1); }), "field.headland_depth = -1: must be >= 0");
  // Non-convex: a dart (vertex 3 pokes in).
  EXPECT_EQ(errorOf([] { Field::fromSpec(polygonSpec({{0, 0}, {100, 0}, {100, 40}, {50, 10}, {0, 40}})); }),
            "field.vertices[3] = (50, 10): makes the polygon non-convex (the boundary turns the other way there)");
  // Self-intersecting: a bow tie, and a pentagram whose every turn has the same sign.
  EXPECT_EQ(errorOf([] { Field::fromSpec(polygonSpec({{0, 0}, {100, 40}, {100, 0}, {0, 40}})); }),
            "field.vertices = 4 vertices: self-intersecting: edge 0-1 crosses edge 2-3");
  std::vector<Eigen::Vector2d> star;
  for (int i = 0; i < 5; ++i) {
    const double a = M_PI / 2 + i * 4.0 * M_PI / 5.0;
    star.emplace_back(50 * std::cos(a), 50 * std::sin(a));
  }
  EXPECT_NE(errorOf([&] { Field::fromSpec(polygonSpec(star)); }).find("self-intersecting"), std::string::npos);
  EXPECT_EQ(errorOf([] { Field::fromSpec(polygonSpec({{0, 0}, {10, 0}})); }),
            "field.vertices = 2 vertices: a polygon needs at least 3");
  EXPECT_EQ(errorOf([] { Field::fromSpec(polygonSpec({{0, 0}, {10, 0}, {10, 0}, {0, 10}})); }),
            "field.vertices[2] = (10, 0): repeats vertex 1");
  // A headland that leaves no row: 40 m long, two 20 m headlands.
  EXPECT_EQ(errorOf([] { Field::fromSpec(polygonSpec({{0, 0}, {40, 0}, {40, 30}, {0, 30}}, 0.0, 20.0)); }),
            "field.headland_depth = 20: leaves no row: the longest strip along the rows is 40 m, shorter than two "
            "headlands");
  EXPECT_EQ(errorOf([] { Field::fromSpec(polygonSpec({{0, 0}, {40, 0}, {40, 2}, {0, 2}})); }),
            "field.swath_width = 2.2: is wider than the field across the rows (2 m)");
}

TEST(Field, YamlErrorsNameTheParameter) {
  EXPECT_EQ(errorOf([] { fieldFromText("{type: oval}"); }), "field.type = oval: must be rectangle or polygon");
  EXPECT_EQ(errorOf([] { fieldFromText("{type: rectangle, row_length: 100, swaths: 4, width: 9}"); }),
            "field.swaths = <given with width>: give exactly one of swaths (a count) and width (m)");
  EXPECT_EQ(errorOf([] { fieldFromText("{type: rectangle, row_lenght: 100, swaths: 4}"); }),
            "field.row_lenght = <unknown key>: is not a known parameter (typo?)");
  EXPECT_EQ(errorOf([] { fieldFromText("{type: polygon, vertices: [{x: 0, y: 0}, {x: 1}]}"); }),
            "field.vertices[1].y = <missing>: is required");
}

TEST(Field, SpecYamlRoundTrip) {
  const FieldSpec spec = polygonSpec({{0, 0}, {120.1, 10}, {140, 60.3}, {-10, 40}}, 0.1, 8.5);
  const FieldSpec back = fieldSpecFromYaml(YamlReader(fieldSpecToYaml(spec), "field"));
  EXPECT_EQ(back.vertices, spec.vertices);
  EXPECT_EQ(back.row_direction, spec.row_direction);
  EXPECT_EQ(back.headland_depth, spec.headland_depth);
}
