#pragma once
// Benchmark instance generator: two-part assemblies made by cutting a real
// outline into two mating parts (jig/corpus/cut.hpp), goal known by
// construction, parts apart at random poses, a support (wall, corner or post)
// and distractor objects. Seeded: the same options give the same files.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "jig/corpus/cut.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/core/scene.hpp"

namespace jig::bench {

enum class SupportKind { wall, corner, post };
const char* to_string(SupportKind kind);
std::optional<SupportKind> parse_support_kind(const std::string& name);

// Outlines from a source: "esicup" / "mpeg7" (../shared/datasets/<name>, read in
// place), "own" (the project's shapes in datasets/grasp/shapes.json plus seeded
// random star polygons), a folder of ESICUP *.json / MPEG-7 *.txt files, or one
// such file. `shared` is the shared datasets folder, `project` the project's
// datasets/ folder. Throws InputError naming the source when it cannot be read
// (or "esicup"/"mpeg7" when the shared folder is absent).
std::vector<Outline> load_outlines(const std::string& source, const std::filesystem::path& shared,
                                   const std::filesystem::path& project);

struct GenerateOptions {
  std::uint64_t seed = 1;
  int count = 20;                     // instances to make
  double min_size = 40, max_size = 70;  // [mm] outline's longer bounding-box side after scaling
  double simplify_tolerance = 0.3;    // [mm] (0: keep every vertex)
  int resample = 0;                   // > 0: resample the outline to this many vertices (arc length)
  int max_distractors = 2;            // 0..max_distractors random star polygons
  bool overlap = true;                // goal.overlap of the scenes
  std::vector<CutKind> cuts{CutKind::straight, CutKind::stepped, CutKind::peg};
  std::vector<SupportKind> supports{SupportKind::wall, SupportKind::corner, SupportKind::post};
};

// One generated instance and how it was made.
struct Instance {
  std::string name;      // "0007-Bone-3-peg-corner"
  std::string outline;   // outline name
  CutKind cut = CutKind::straight;
  SupportKind support = SupportKind::wall;
  int distractors = 0;
  int vertices = 0;      // vertices of a + b
  Scene scene;
};

// One instance from `outline` with the given rng, or nullopt when no cut of it
// works (non-simple after scaling, every tried cut crosses it more than twice).
std::optional<Instance> make_instance(const Outline& outline, std::mt19937_64& rng, const GenerateOptions& options);

// `count` instances, drawing outlines at random from `outlines` (retrying others
// when one fails). Deterministic for given outlines and options.
std::vector<Instance> generate(const std::vector<Outline>& outlines, const GenerateOptions& options);

// Writes each instance as <dir>/<name>.json (jig-scene/1) and <dir>/manifest.json
// (jig-bench-set/1: how each was made). Creates `dir`. Atomic per file.
void write_instances(const std::filesystem::path& dir, const std::vector<Instance>& instances,
                     const GenerateOptions& options, const std::vector<std::string>& sources);

// Arc-length resampling of a closed ring to n vertices (n >= 3); may be non-simple.
std::vector<Vec2d> resample_ring(const std::vector<Vec2d>& ring, int n);

}  // namespace jig::bench
