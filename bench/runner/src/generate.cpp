// Instance generator (generate.hpp).
#include "jig/bench/generate.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <nlohmann/json.hpp>

#include "jig/core/enum_names.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/simplify.hpp"

namespace jig::bench {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kGap = 12.0;          // [mm] free space between bodies' bounding circles
constexpr double kMinThickness = 10.0;  // [mm] shorter bounding-box side after scaling, if possible
constexpr double kMaxLength = 120.0;   // [mm] longer side cap when scaling up thin outlines
constexpr int kCutAttempts = 16;
constexpr int kPlaceAttempts = 400;
constexpr int kOwnStars = 12;           // random star polygons added to the project's shapes

// Portable uniform [0, 1) from the 64-bit engine (std distributions differ between libraries).
double u01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * u01(rng); }

std::vector<fs::path> sorted_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The project's shapes file: {"shapes": {"name": [[x, y], ...], ...}}.
std::vector<Outline> read_shapes(const fs::path& file) {
  const std::string src = file.string();
  const Json j = json::parse(read_file(file), src);
  const json::Field root(j, src);
  std::vector<Outline> out;
  const json::Field shapes = root["shapes"];
  for (const auto& [name, value] : shapes.value().items()) out.push_back({name, shapes[name].points()});
  return out;
}

void read_any(const fs::path& f, std::vector<Outline>& out) {
  if (f.extension() == ".txt") {
    out.push_back(read_mpeg7(f));
  } else if (f.extension() == ".json") {
    const Json j = json::parse(read_file(f), f.string());
    if (j.is_object() && j.contains("shapes")) {
      for (Outline& o : read_shapes(f)) out.push_back(std::move(o));
    } else if (j.is_object() && j.contains("items")) {
      for (Outline& o : read_esicup(f)) out.push_back(std::move(o));
    }
  }
}

std::string sanitize(const std::string& s) {
  std::string r;
  for (char c : s) r += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '-';
  return r;
}

Vec2d centroid(const std::vector<Vec2d>& ring) {
  // Area centroid (the ring is simple, area != 0).
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2d p = ring[i], q = ring[(i + 1) % ring.size()];
    const double w = p.cross(q);
    a += w, cx += (p.x + q.x) * w, cy += (p.y + q.y) * w;
  }
  return {cx / (3 * a), cy / (3 * a)};
}

double radius_about(const std::vector<Vec2d>& ring, Vec2d c) {
  double r = 0;
  for (Vec2d p : ring) r = std::max(r, (p - c).norm());
  return r;
}

std::vector<Vec2d> placed_ring(const Pose2d& X, const std::vector<Vec2d>& ring) {
  std::vector<Vec2d> out;
  out.reserve(ring.size());
  for (Vec2d p : ring) out.push_back(X.apply(p));
  return out;
}

struct Circle {
  Vec2d c;
  double r;
};

// Support polygon and the test that a bounding circle keeps kGap from it.
struct SupportShape {
  std::vector<Vec2d> polygon;
  bool clear(const Circle& k) const;
  SupportKind kind;
};

constexpr Vec2d kPost{160, 120};
constexpr double kPostRadius = 10;

bool SupportShape::clear(const Circle& k) const {
  switch (kind) {
    case SupportKind::wall: return k.c.y - k.r >= 10 + kGap;
    case SupportKind::corner: return k.c.y - k.r >= 10 + kGap && k.c.x - k.r >= 10 + kGap;
    case SupportKind::post: return (k.c - kPost).norm() - k.r >= kPostRadius + kGap;
  }
  return false;
}

SupportShape support_shape(SupportKind kind) {
  SupportShape s{{}, kind};
  switch (kind) {
    case SupportKind::wall: s.polygon = {{0, 0}, {320, 0}, {320, 10}, {0, 10}}; break;
    case SupportKind::corner: s.polygon = {{0, 0}, {320, 0}, {320, 10}, {10, 10}, {10, 240}, {0, 240}}; break;
    case SupportKind::post:
      for (int i = 0; i < 8; ++i)
        s.polygon.push_back(kPost + Vec2d{std::cos(i * kPi / 4), std::sin(i * kPi / 4)} * kPostRadius);
      break;
  }
  return s;
}
}  // namespace

namespace {
constexpr EnumNames<SupportKind, 3> kSupportNames{
    {{{SupportKind::wall, "wall"}, {SupportKind::corner, "corner"}, {SupportKind::post, "post"}}}};
}  // namespace

const char* to_string(SupportKind kind) { return kSupportNames.name(kind); }
std::optional<SupportKind> parse_support_kind(const std::string& name) { return kSupportNames.parse(name); }

std::vector<Outline> load_outlines(const std::string& source, const fs::path& shared, const fs::path& project) {
  std::vector<Outline> out;
  if (source == "esicup" || source == "mpeg7") {
    if (shared.empty() || !fs::is_directory(shared / source))
      throw InputError(fmt::format("{}: shared datasets folder not found ({})", source, (shared / source).string()));
    for (const fs::path& f : sorted_files(shared / source)) read_any(f, out);
  } else if (source == "own") {
    out = read_shapes(project / "grasp" / "shapes.json");
    std::mt19937_64 rng(7);
    for (int i = 0; i < kOwnStars; ++i) {
      StarPolygonOptions so;
      so.radius = 25;
      so.jitter = 0.3;
      so.smooth = (i % 2) == 0;
      out.push_back({fmt::format("star{}", i), random_star_polygon(rng, 10 + 4 * i, so)});
    }
  } else if (fs::is_directory(source)) {
    for (const fs::path& f : sorted_files(source)) read_any(f, out);
  } else if (fs::is_regular_file(source)) {
    read_any(source, out);
  } else {
    throw InputError(fmt::format("{}: no such outline source (esicup, mpeg7, own, a folder or a file)", source));
  }
  if (out.empty()) throw InputError(fmt::format("{}: no outlines found", source));
  return out;
}

std::vector<Vec2d> resample_ring(const std::vector<Vec2d>& ring, int n) {
  const std::size_t m = ring.size();
  std::vector<double> cum(m + 1, 0.0);
  for (std::size_t i = 0; i < m; ++i) cum[i + 1] = cum[i] + (ring[(i + 1) % m] - ring[i]).norm();
  std::vector<Vec2d> out;
  std::size_t e = 0;
  for (int k = 0; k < n; ++k) {
    const double s = cum[m] * k / n;
    while (e + 1 < m && cum[e + 1] <= s) ++e;
    const double len = cum[e + 1] - cum[e];
    const double t = len > 0 ? (s - cum[e]) / len : 0;
    out.push_back(ring[e] + (ring[(e + 1) % m] - ring[e]) * t);
  }
  return out;
}

std::optional<Instance> make_instance(const Outline& outline, std::mt19937_64& rng, const GenerateOptions& o) {
  if (outline.points.size() < 3) return std::nullopt;
  // Scale to the size range, centred on the bounding box.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (Vec2d p : outline.points)
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  const double longer = std::max(xmax - xmin, ymax - ymin), shorter = std::min(xmax - xmin, ymax - ymin);
  if (!(shorter > 0)) return std::nullopt;
  double scale = uniform(rng, o.min_size, o.max_size) / longer;
  if (shorter * scale < kMinThickness) scale = std::min(kMinThickness / shorter, kMaxLength / longer);
  const Vec2d mid{(xmin + xmax) / 2, (ymin + ymax) / 2};
  std::vector<Vec2d> ring;
  for (Vec2d p : outline.points) ring.push_back((p - mid) * scale);
  const CutKind kind = o.cuts[rng() % o.cuts.size()];
  const SupportKind support = o.supports[rng() % o.supports.size()];
  // Poses and distractors from their own stream, so that resampling the outline
  // (which may change how many cut attempts are needed) keeps the same layout.
  std::mt19937_64 place_rng(rng());
  std::optional<CutParts> parts;
  try {
    if (o.resample > 0) ring = resample_ring(ring, o.resample);
    else if (o.simplify_tolerance > 0) ring = simplify_polygon(ring, o.simplify_tolerance);
    const double size = std::max(xmax - xmin, ymax - ymin) * scale;
    const Vec2d c = centroid(ring);
    for (int attempt = 0; attempt < kCutAttempts && !parts; ++attempt) {
      CutOptions co;
      co.kind = kind;
      co.point = c + Vec2d{uniform(rng, -0.15, 0.15), uniform(rng, -0.15, 0.15)} * size;
      co.angle = uniform(rng, 0, kPi);
      co.step = uniform(rng, 0.08, 0.2) * size;
      co.peg_width = uniform(rng, 0.08, 0.18) * size;
      co.peg_length = uniform(rng, 0.1, 0.25) * size;
      co.min_area_fraction = 0.2;
      parts = cut_outline(ring, co);
    }
  } catch (const InvalidPolygon&) {
    return std::nullopt;  // not simple after scaling / resampling
  }
  if (!parts) return std::nullopt;
  // Random poses: a and b rotated about their centroids and placed apart, clear of the support.
  const SupportShape sup = support_shape(support);
  const int n_distract = o.max_distractors > 0 ? static_cast<int>(place_rng() % (o.max_distractors + 1)) : 0;
  std::vector<std::vector<Vec2d>> shapes{parts->first, parts->second};
  for (int i = 0; i < n_distract; ++i) {
    StarPolygonOptions so;
    so.radius = uniform(place_rng, 7, 14);
    so.jitter = 0.25;
    so.smooth = true;
    shapes.push_back(random_star_polygon(place_rng, 6 + static_cast<int>(place_rng() % 11), so));
  }
  std::vector<Circle> placed;
  std::vector<Pose2d> poses;
  for (const auto& shape : shapes) {
    const Vec2d c = centroid(shape);
    const double r = radius_about(shape, c);
    bool ok = false;
    for (int attempt = 0; attempt < kPlaceAttempts && !ok; ++attempt) {
      const Circle k{{uniform(place_rng, 20 + r, 320 - r), uniform(place_rng, 20 + r, 260 - r)}, r};
      if (!sup.clear(k)) continue;
      ok = std::all_of(placed.begin(), placed.end(),
                       [&](const Circle& q) { return (q.c - k.c).norm() >= q.r + k.r + kGap; });
      if (!ok) continue;
      const double theta = uniform(place_rng, -kPi, kPi);
      const Vec2d rc = Pose2d{0, 0, theta}.apply(c);
      poses.push_back({k.c.x - rc.x, k.c.y - rc.y, theta});
      placed.push_back(k);
    }
    if (!ok) return std::nullopt;
  }
  Scene s;
  s.fixed.push_back({to_string(support), sup.polygon});
  s.objects.push_back({"a", placed_ring(poses[0], shapes[0])});
  s.objects.push_back({"b", placed_ring(poses[1], shapes[1])});
  for (int i = 0; i < n_distract; ++i) s.objects.push_back({fmt::format("obj{}", i + 1), placed_ring(poses[2 + i], shapes[2 + i])});
  s.goal.a = "a";
  s.goal.b = "b";
  // Assembled when both parts carry the same placement of the outline: T_b = T_a ∘ Pa ∘ Pb^-1.
  s.goal.relative = poses[0].compose(poses[1].inverse());
  s.goal.overlap = o.overlap;
  s.support = to_string(support);
  s.gripper = {60, 0, 3, 0.5};
  Instance inst;
  inst.outline = outline.name;
  inst.cut = kind;
  inst.support = support;
  inst.distractors = n_distract;
  try {
    inst.scene = parse_scene(scene_to_json(s), "generated " + outline.name);
  } catch (const InputError&) {
    return std::nullopt;  // rounding made a placed part non-simple
  }
  inst.vertices = static_cast<int>(inst.scene.objects[0].polygon.size() + inst.scene.objects[1].polygon.size());
  return inst;
}

std::vector<Instance> generate(const std::vector<Outline>& outlines, const GenerateOptions& o) {
  if (outlines.empty() || o.cuts.empty() || o.supports.empty()) throw InputError("generate: nothing to generate from");
  std::vector<Instance> out;
  constexpr int kTries = 200;
  for (int i = 0; i < o.count; ++i) {
    // One stream per (instance, try): instance i is the same whatever the others were.
    std::optional<Instance> inst;
    for (int t = 0; t < kTries && !inst; ++t) {
      std::seed_seq seq{static_cast<std::uint32_t>(o.seed), static_cast<std::uint32_t>(o.seed >> 32),
                        static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(t)};
      std::mt19937_64 rng(seq);
      inst = make_instance(outlines[rng() % outlines.size()], rng, o);
    }
    if (!inst) throw InputError(fmt::format("generate: no instance could be made after {} outlines", kTries));
    inst->name = fmt::format("{:04d}-{}-{}-{}", i, sanitize(inst->outline), to_string(inst->cut), to_string(inst->support));
    out.push_back(std::move(*inst));
  }
  return out;
}

void write_instances(const fs::path& dir, const std::vector<Instance>& instances, const GenerateOptions& o,
                     const std::vector<std::string>& sources) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("{}: cannot create folder: {}", dir.string(), ec.message()));
  Json list = Json::array();
  for (const Instance& inst : instances) {
    write_scene(dir / (inst.name + ".json"), inst.scene);
    list.push_back({{"file", inst.name + ".json"}, {"outline", inst.outline}, {"cut", to_string(inst.cut)},
                    {"support", to_string(inst.support)}, {"distractors", inst.distractors}, {"vertices", inst.vertices}});
  }
  Json cuts = Json::array(), supports = Json::array();
  for (CutKind k : o.cuts) cuts.push_back(to_string(k));
  for (SupportKind k : o.supports) supports.push_back(to_string(k));
  const Json manifest{{"format", "jig-bench-set/1"},
                      {"seed", o.seed},
                      {"count", o.count},
                      {"sources", sources},
                      {"options",
                       {{"min_size", o.min_size}, {"max_size", o.max_size}, {"simplify", o.simplify_tolerance},
                        {"resample", o.resample}, {"max_distractors", o.max_distractors}, {"overlap", o.overlap},
                        {"cuts", cuts}, {"supports", supports}}},
                      {"instances", list}};
  write_file_atomic(dir / "manifest.json", manifest.dump(1) + "\n");
}

}  // namespace jig::bench
