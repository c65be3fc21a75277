// The polygon readers of `jig convert` (app/polygon_io.hpp) in-process: each
// format's refusals name the source, the line or feature and the value; the
// GeoJSON writer of final poses reads back through the GeoJSON reader.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "jig/core/error.hpp"
#include "polygon_io.hpp"

namespace jig::app {
namespace {

std::string refusal(const std::string& text, const std::string& format) {
  try {
    parse_polygons(text, format, "f");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PolygonIo, EachFormatRefusesWithTheReason) {
  EXPECT_EQ(refusal("POLYGON((0 0, 10 0, 10 10, 0 10, 0 0), (2 2, 4 2, 4 4, 2 2))\n", "wkt"),
            "f:1: a polygon with 1 hole(s): jig bodies are one ring each");
  EXPECT_EQ(refusal("# c\nPOLYGON((0 0, 10 0, 10\n", "wkt").rfind("f:2: not WKT: ", 0), 0u);
  EXPECT_EQ(refusal("LINESTRING(0 0, 1 1)\n", "wkt"), "f:1: expected POLYGON or MULTIPOLYGON, got 'LINESTRING(0 0, 1 1)'");
  EXPECT_EQ(refusal("POLYGON((0 0, 1 0, 0 0))\n", "wkt"), "f:1: a polygon needs at least 3 vertices (got 2)");
  EXPECT_EQ(refusal("POLYGON((0 0, 1e7 0, 0 1, 0 0))\n", "wkt"), "f:1: coordinate (10000000, 0) is not finite or beyond 1e+06 mm");
  EXPECT_EQ(refusal("", "wkt"), "f: no polygon found");
  EXPECT_EQ(refusal("POLYGON((0 0, 1e400 0, 0 1, 0 0))\n", "wkt"),
            "f:1: not WKT: '1e400' is not a finite number");
  EXPECT_EQ(refusal(R"({"type": "Polygon", "coordinates": [[[0,0],[9,0],[9,9],[0,0]], [[1,1],[2,1],[2,2],[1,1]]]})", "geojson"),
            "f: a polygon with 1 hole(s): jig bodies are one ring each");
  EXPECT_EQ(refusal(R"({"type": "Point", "coordinates": [0, 0]})", "geojson"),
            "f: geometry type \"Point\" is not a polygon (Polygon, MultiPolygon)");
  EXPECT_EQ(refusal(R"({"type": "Polygon", "coordinates": [[[0,0],["a",0],[9,9],[0,0]]]})", "geojson"),
            "f: coordinate \"a\" is not a number");
  EXPECT_EQ(refusal(R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"role": "lid"},
              "geometry": {"type": "Polygon", "coordinates": [[[0,0],[9,0],[9,9],[0,0]]]}}]})", "geojson"),
            "f: feature 1: properties.role \"lid\" is not support, fixed or object");
  EXPECT_EQ(refusal(R"({"type": "Polygon", "coordinates": [[[0,0],[1e400,0],[9,9],[0,0]]]})", "geojson").rfind("f: not JSON: ", 0), 0u);
  EXPECT_EQ(refusal("3 0 0 10 0 0 10 1 3 1 1 2 1 1 2\n", "dat"), "f: 1 hole(s) after the polygon: jig bodies are one ring each");
  EXPECT_EQ(refusal("4 0 0 10 0 0 10\n", "dat"), "f: polygon 1: 4 vertices announced, 6 numbers follow");
  EXPECT_EQ(refusal("3 0 0 1/0 0 0 10\n", "dat"), "f: polygon 1: '1/0' divides by zero");
  EXPECT_EQ(refusal("3 0 0 x 0 0 10\n", "dat"), "f: polygon 1: 'x' is not a number");
  EXPECT_EQ(refusal("-3 0 0 1 0 0 1\n", "dat"), "f: polygon 1: expected a vertex count, got '-3'");
}

TEST(PolygonIo, FormatFromTheNameOrTheText) {
  EXPECT_EQ(polygon_format("a.WKT", ""), "wkt");
  EXPECT_EQ(polygon_format("a.geojson", ""), "geojson");
  EXPECT_EQ(polygon_format("a.dat", ""), "dat");
  EXPECT_EQ(polygon_format("", "  {\"type\": 1}"), "geojson");
  EXPECT_EQ(polygon_format("", "POLYGON(("), "wkt");
  EXPECT_EQ(polygon_format("", "\n4 0 0"), "dat");
  EXPECT_THROW(polygon_format("x", "   "), InputError);
}

TEST(PolygonIo, ReadsIdsRolesRationalsAndDropsTheClosingVertex) {
  const auto g = parse_polygons(R"({"type": "Feature", "id": 7, "properties": {"role": "fixed"},
      "geometry": {"type": "MultiPolygon", "coordinates": [[[[0,0],[1,0],[0,1],[0,0]]], [[[5,5],[6,5],[5,6]]]]}})", "geojson", "f");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].id, "71");
  EXPECT_EQ(g[1].id, "72");
  EXPECT_EQ(g[0].role, "fixed");
  EXPECT_EQ(g[0].ring.size(), 3u);  // closing vertex dropped
  EXPECT_EQ(g[1].ring.size(), 3u);  // (an open ring is taken as it is)
  const auto d = parse_polygons("3\n1/4 0\n1 0\n0 3/2\n0\n", "dat", "f");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].ring[0].x, 0.25);
  EXPECT_EQ(d[0].ring[2].y, 1.5);
}

TEST(PolygonIo, FinalPosesGeoJsonReadsBackCounterClockwiseAndClosed) {
  Scene scene;
  scene.fixed.push_back({"wall", {{0, 0}, {10, 0}, {10, 1}, {0, 1}}});
  scene.support = "wall";
  scene.objects.push_back({"cw", {{0, 0}, {0, 1}, {1, 0}}});  // clockwise
  Plan plan;
  plan.solved = true;
  plan.final_poses["cw"] = {5, 0, 0};
  const std::string text = final_poses_geojson(scene, plan);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["features"][1]["properties"]["pose"], nlohmann::json::array({5.0, 0.0, 0.0}));
  EXPECT_EQ(j["features"][0]["properties"]["role"], "support");
  const auto ring = j["features"][1]["geometry"]["coordinates"][0];
  EXPECT_EQ(ring.front(), ring.back());
  // Shoelace here, on the written numbers: positive (counter-clockwise).
  double area = 0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i)
    area += ring[i][0].get<double>() * ring[i + 1][1].get<double>() - ring[i + 1][0].get<double>() * ring[i][1].get<double>();
  EXPECT_GT(area, 0);
  const auto back = parse_polygons(text, "geojson", "w");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].id, "cw");
  EXPECT_EQ(back[1].role, "object");
  EXPECT_EQ(back[1].ring.size(), 3u);
}

}  // namespace
}  // namespace jig::app
