#include "polygon_io.hpp"

#include <fmt/core.h>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/io/wkt/read.hpp>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "jig/core/error.hpp"
#include "jig/core/limits.hpp"

namespace jig::app {
namespace {
namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;
using BgMulti = bg::model::multi_polygon<BgPolygon>;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A ring of `where`, its closing vertex dropped; at least 3 finite vertices.
std::vector<Vec2d> finish_ring(std::vector<Vec2d> ring, const std::string& where) {
  if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
  if (ring.size() < 3) throw InputError(fmt::format("{}: a polygon needs at least 3 vertices (got {})", where, ring.size()));
  for (const Vec2d& v : ring)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || std::abs(v.x) > kMaxCoordinate || std::abs(v.y) > kMaxCoordinate)
      throw InputError(fmt::format("{}: coordinate ({}, {}) is not finite or beyond {:g} mm", where, v.x, v.y, kMaxCoordinate));
  return ring;
}

NamedPolygon from_bg(const BgPolygon& p, const std::string& where) {
  if (!p.inners().empty())
    throw InputError(fmt::format("{}: a polygon with {} hole(s): jig bodies are one ring each", where, p.inners().size()));
  std::vector<Vec2d> ring;
  for (const BgPoint& q : p.outer()) ring.push_back({q.x(), q.y()});
  return {{}, {}, finish_ring(std::move(ring), where)};
}

std::vector<NamedPolygon> parse_wkt(const std::string& text, const std::string& source) {
  std::vector<NamedPolygon> out;
  std::istringstream in(text);
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    const std::size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#') continue;
    const std::string where = fmt::format("{}:{}", source, no);
    const std::string head = lower(line.substr(a, 12));
    try {
      if (head.rfind("multipolygon", 0) == 0) {
        BgMulti m;
        bg::read_wkt(line, m);
        for (std::size_t k = 0; k < m.size(); ++k) out.push_back(from_bg(m[k], fmt::format("{} (polygon {})", where, k + 1)));
      } else if (head.rfind("polygon", 0) == 0) {
        BgPolygon p;
        bg::read_wkt(line, p);
        out.push_back(from_bg(p, where));
      } else {
        throw InputError(fmt::format("{}: expected POLYGON or MULTIPOLYGON, got '{}'", where, line.substr(a, 30)));
      }
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {  // read_wkt_exception, and Boost's lexical casts of the numbers
      // Boost words a coordinate it cannot read as a double (1e400, 1.2.3) "bad lexical cast: ... at 'TOKEN' in ...".
      const std::string what = e.what();
      const std::size_t at = what.find(" at '");
      if (what.rfind("bad lexical cast", 0) == 0 && at != std::string::npos) {
        const std::size_t end = what.find('\'', at + 5);
        throw InputError(fmt::format("{}: not WKT: '{}' is not a finite number", where,
                                     what.substr(at + 5, std::min<std::size_t>(end - at - 5, 40))));
      }
      throw InputError(fmt::format("{}: not WKT: {}", where, what.substr(0, 200)));
    }
  }
  return out;
}

double number(const nlohmann::json& j, const std::string& where) {
  if (!j.is_number()) throw InputError(fmt::format("{}: coordinate {} is not a number", where, j.dump().substr(0, 40)));
  return j.get<double>();
}

// GeoJSON polygon coordinates: [exterior, hole...], each [[x, y], ...].
NamedPolygon geojson_polygon(const nlohmann::json& coords, const std::string& where) {
  if (!coords.is_array() || coords.empty()) throw InputError(fmt::format("{}: Polygon coordinates must be a list of rings", where));
  if (coords.size() > 1)
    throw InputError(fmt::format("{}: a polygon with {} hole(s): jig bodies are one ring each", where, coords.size() - 1));
  const nlohmann::json& ring = coords[0];
  if (!ring.is_array()) throw InputError(fmt::format("{}: a ring must be a list of positions", where));
  std::vector<Vec2d> pts;
  for (const auto& p : ring) {
    if (!p.is_array() || p.size() < 2) throw InputError(fmt::format("{}: position {} is not [x, y]", where, p.dump().substr(0, 40)));
    pts.push_back({number(p[0], where), number(p[1], where)});
  }
  return {{}, {}, finish_ring(std::move(pts), where)};
}

void geojson_geometry(const nlohmann::json& g, const std::string& where, const std::string& id, const std::string& role,
                      std::vector<NamedPolygon>& out) {
  if (!g.is_object() || !g.contains("type") || !g["type"].is_string())
    throw InputError(fmt::format("{}: a geometry needs a \"type\"", where));
  const std::string type = g["type"];
  if (type == "Polygon") {
    NamedPolygon p = geojson_polygon(g.value("coordinates", nlohmann::json()), where);
    p.id = id, p.role = role;
    out.push_back(std::move(p));
  } else if (type == "MultiPolygon") {
    const auto& c = g.value("coordinates", nlohmann::json());
    if (!c.is_array()) throw InputError(fmt::format("{}: MultiPolygon coordinates must be a list", where));
    for (std::size_t k = 0; k < c.size(); ++k) {
      NamedPolygon p = geojson_polygon(c[k], fmt::format("{} polygon {}", where, k + 1));
      p.id = id.empty() || c.size() == 1 ? id : fmt::format("{}{}", id, k + 1);
      p.role = role;
      out.push_back(std::move(p));
    }
  } else if (type == "GeometryCollection") {
    const auto& gs = g.value("geometries", nlohmann::json::array());
    for (std::size_t k = 0; k < gs.size(); ++k) geojson_geometry(gs[k], fmt::format("{} geometry {}", where, k + 1), "", role, out);
  } else {
    throw InputError(fmt::format("{}: geometry type \"{}\" is not a polygon (Polygon, MultiPolygon)", where, type));
  }
}

std::vector<NamedPolygon> parse_geojson(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number beyond double (out_of_range.406)
    throw InputError(fmt::format("{}: not JSON: {}", source, e.what()));
  }
  std::vector<NamedPolygon> out;
  const auto feature = [&](const nlohmann::json& f, const std::string& where) {
    if (!f.is_object()) throw InputError(fmt::format("{}: a feature must be an object", where));
    std::string id, role;
    const nlohmann::json props = f.value("properties", nlohmann::json::object());
    if (f.contains("id")) id = f["id"].is_string() ? f["id"].get<std::string>() : f["id"].dump();
    if (props.is_object() && props.contains("id")) id = props["id"].is_string() ? props["id"].get<std::string>() : props["id"].dump();
    if (props.is_object() && props.contains("role")) {
      if (!props["role"].is_string()) throw InputError(fmt::format("{}: properties.role must be a string", where));
      role = props["role"];
      if (role != "support" && role != "fixed" && role != "object")
        throw InputError(fmt::format("{}: properties.role \"{}\" is not support, fixed or object", where, role));
    }
    if (!f.contains("geometry") || f["geometry"].is_null()) throw InputError(fmt::format("{}: the feature has no geometry", where));
    geojson_geometry(f["geometry"], where, id, role, out);
  };
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(fmt::format("{}: not GeoJSON (an object with a \"type\")", source));
  const std::string type = j["type"];
  if (type == "FeatureCollection") {
    const auto& fs = j.value("features", nlohmann::json());
    if (!fs.is_array()) throw InputError(fmt::format("{}: \"features\" must be a list", source));
    for (std::size_t k = 0; k < fs.size(); ++k) feature(fs[k], fmt::format("{}: feature {}", source, k + 1));
  } else if (type == "Feature") {
    feature(j, source);
  } else {
    geojson_geometry(j, source, "", "", out);
  }
  return out;
}

// One number of a .dat file: a decimal or a rational "p/q" (CGAL's exact kernels write those).
double dat_number(const std::string& tok, const std::string& where) {
  const std::size_t slash = tok.find('/');
  const auto one = [&](const std::string& s) {
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x))
      throw InputError(fmt::format("{}: '{}' is not a number", where, tok.substr(0, 40)));
    return x;
  };
  if (slash == std::string::npos) return one(tok);
  const double q = one(tok.substr(slash + 1));
  if (q == 0) throw InputError(fmt::format("{}: '{}' divides by zero", where, tok.substr(0, 40)));
  return one(tok.substr(0, slash)) / q;
}

std::vector<NamedPolygon> parse_dat(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::vector<std::string> toks;
  for (std::string t; in >> t;) toks.push_back(t);
  std::vector<NamedPolygon> out;
  std::size_t i = 0;
  while (i < toks.size()) {
    const std::string where = fmt::format("{}: polygon {}", source, out.size() + 1);
    const std::string& t = toks[i];
    if (t.find_first_not_of("0123456789") != std::string::npos || t.size() > 9)
      throw InputError(fmt::format("{}: expected a vertex count, got '{}'", where, t.substr(0, 40)));
    const std::size_t n = std::stoul(t);
    ++i;
    if (n == 0) continue;  // a Polygon_with_holes_2's hole count of 0
    if (!out.empty() && n < 3)
      throw InputError(fmt::format("{}: {} hole(s) after the polygon: jig bodies are one ring each", source, n));
    if (n > kDefaultMaxVertices * 100 || i + 2 * n > toks.size())
      throw InputError(fmt::format("{}: {} vertices announced, {} numbers follow", where, n, toks.size() - i));
    std::vector<Vec2d> ring;
    for (std::size_t k = 0; k < n; ++k, i += 2) ring.push_back({dat_number(toks[i], where), dat_number(toks[i + 1], where)});
    out.push_back({{}, {}, finish_ring(std::move(ring), where)});
  }
  return out;
}

double signed_area(const std::vector<Vec2d>& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec2d p = r[i], q = r[(i + 1) % r.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return a / 2;
}
}  // namespace

std::string polygon_format(const std::string& path, const std::string& text) {
  const std::string p = lower(path);
  const auto ends = [&](const char* e) {
    const std::string s(e);
    return p.size() >= s.size() && p.compare(p.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".wkt")) return "wkt";
  if (ends(".geojson") || ends(".json")) return "geojson";
  if (ends(".dat")) return "dat";
  const std::size_t a = text.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) throw InputError(fmt::format("{}: empty (no polygon)", path));
  if (text[a] == '{') return "geojson";
  if (std::isalpha(static_cast<unsigned char>(text[a])) || text[a] == '#') return "wkt";
  if (std::isdigit(static_cast<unsigned char>(text[a]))) return "dat";
  throw InputError(fmt::format("{}: not WKT, GeoJSON or a CGAL .dat file (give --format)", path));
}

std::vector<NamedPolygon> parse_polygons(const std::string& text, const std::string& format, const std::string& source) {
  std::vector<NamedPolygon> out;
  if (format == "wkt") out = parse_wkt(text, source);
  else if (format == "geojson") out = parse_geojson(text, source);
  else if (format == "dat") out = parse_dat(text, source);
  else throw InputError(fmt::format("--format: unknown format '{}' (wkt, geojson, dat)", format));
  if (out.empty()) throw InputError(fmt::format("{}: no polygon found", source));
  return out;
}

std::string final_poses_geojson(const Scene& scene, const Plan& plan) {
  nlohmann::json features = nlohmann::json::array();
  const auto ring = [](std::vector<Vec2d> r) {
    if (signed_area(r) < 0) std::reverse(r.begin(), r.end());
    nlohmann::json c = nlohmann::json::array();
    for (const Vec2d& v : r) c.push_back({v.x, v.y});
    if (!r.empty()) c.push_back({r.front().x, r.front().y});
    return nlohmann::json::array({c});
  };
  for (const Body& b : scene.fixed)
    features.push_back({{"type", "Feature"},
                        {"id", b.id},
                        {"properties", {{"id", b.id}, {"role", scene.support && *scene.support == b.id ? "support" : "fixed"}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", ring(b.polygon)}}}});
  for (const Body& b : scene.objects) {
    const auto it = plan.final_poses.find(b.id);
    const Pose2d pose = it != plan.final_poses.end() ? it->second : Pose2d{};
    std::vector<Vec2d> r;
    for (const Vec2d& v : b.polygon) r.push_back(pose.apply(v));
    features.push_back({{"type", "Feature"},
                        {"id", b.id},
                        {"properties", {{"id", b.id}, {"role", "object"}, {"pose", {pose.tx, pose.ty, pose.theta}}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", ring(r)}}}});
  }
  const nlohmann::json fc{{"type", "FeatureCollection"},
                          {"properties", {{"status", plan.solved ? "solved" : "infeasible"}, {"units", "mm"}}},
                          {"features", features}};
  return fc.dump() + "\n";
}

}  // namespace jig::app
