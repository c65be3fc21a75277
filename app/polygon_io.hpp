#pragma once
// Polygons from other tools, and plans' final poses for them:
//   - WKT (OGC Simple Features text; read by Boost.Geometry): one POLYGON or
//     MULTIPOLYGON per line, blank lines and lines starting with '#' skipped;
//   - GeoJSON (RFC 7946; read with nlohmann-json): a FeatureCollection, a
//     Feature or a bare geometry, of Polygon / MultiPolygon geometries; a
//     feature's "id" (or properties.id) names the body, properties.role
//     ("support", "fixed" or "object") places it;
//   - CGAL .dat (the text of CGAL's operator>> for Polygon_2 and
//     Polygon_with_holes_2, as in CGAL's examples): a vertex count n then n
//     "x y" pairs, repeated for several polygons; a count of 0 after a polygon
//     (its number of holes) is skipped; coordinates may be rationals "p/q".
// Units are mm. Holes are refused (a jig body is one simple ring). Rings are
// returned as given (closing vertex dropped); the scene reader orients them.
#include <string>
#include <vector>

#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"
#include "jig/core/types.hpp"

namespace jig::app {

struct NamedPolygon {
  std::string id;    // empty: not named by the file
  std::string role;  // "support", "fixed", "object", or empty: not said by the file
  std::vector<Vec2d> ring;  // [mm], without a repeated closing vertex
};

// "wkt", "geojson", "dat" from the file name's extension (.wkt, .geojson or
// .json, .dat) or else from the text (a '{' first: GeoJSON; a letter: WKT; a
// digit: .dat).
std::string polygon_format(const std::string& path, const std::string& text);

// Parses `text` in `format`. `source` names the file in messages. Throws
// InputError naming the source, the line or feature and the value (a hole, a
// ring of fewer than 3 vertices, a non-finite coordinate, a syntax error).
std::vector<NamedPolygon> parse_polygons(const std::string& text, const std::string& format, const std::string& source);

// A GeoJSON FeatureCollection of every body where the plan leaves it: fixed
// bodies as they are (properties.role "support" or "fixed"), objects at the
// plan's final pose (role "object", properties.pose [tx, ty, theta] in mm and
// rad; at the start pose, identity, when the plan has none for them).
// Exterior rings counter-clockwise and closed, as RFC 7946 asks.
std::string final_poses_geojson(const Scene& scene, const Plan& plan);

}  // namespace jig::app
