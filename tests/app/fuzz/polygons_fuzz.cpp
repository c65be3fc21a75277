// libFuzzer target: the polygon readers of `jig convert` (app/polygon_io.hpp:
// WKT, GeoJSON, CGAL .dat) on arbitrary text; the first byte picks the format.
// A bad file throws jig::InputError; anything else is a finding. Polygons that
// were read are written as GeoJSON (final_poses_geojson, as `plan --geojson`
// does) and must read back as the same rings (up to orientation).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "jig/core/error.hpp"
#include "polygon_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kFormats[] = {"wkt", "geojson", "dat"};
  const std::string format = kFormats[data[0] % 3];
  const std::string text = jig::fuzz::text_of(data + 1, size - 1);
  std::vector<jig::app::NamedPolygon> polys;
  try {
    polys = jig::app::parse_polygons(text, format, "fuzz." + format);
  } catch (const jig::InputError&) {
    return 0;
  }
  jig::Scene scene;
  for (std::size_t i = 0; i < polys.size(); ++i) scene.objects.push_back({"p" + std::to_string(i + 1), polys[i].ring});
  jig::fuzz::must_read_back(
      [&] {
        const auto again = jig::app::parse_polygons(jig::app::final_poses_geojson(scene, jig::Plan{}), "geojson", "written.geojson");
        jig::fuzz::require(again.size() == polys.size(), "final_poses_geojson changed the number of polygons");
        for (std::size_t i = 0; i < polys.size(); ++i) {
          auto a = polys[i].ring, b = again[i].ring;
          const auto less = [](const jig::Vec2d& p, const jig::Vec2d& q) { return p.x < q.x || (p.x == q.x && p.y < q.y); };
          std::sort(a.begin(), a.end(), less), std::sort(b.begin(), b.end(), less);
          jig::fuzz::require(a == b, "final_poses_geojson changed a ring");
        }
      },
      "final_poses_geojson of polygons that were read does not read back");
  return 0;
}
