#pragma once
// Writes a plan file and its pictures (SVG text, PNG through OpenCV) as one
// transaction: all are written or none is changed (jig::write_files_atomic).
#include <string>

#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"

namespace jig::app {

// Throws InputError now (before planning) if any of the outputs could not be
// written. `svg`/`png` empty: not written.
void check_plan_outputs(const std::string& plan_path, const std::string& svg, const std::string& png,
                        const std::string& geojson = {});

// `svg`/`png`/`geojson` (final poses, polygon_io.hpp) empty: not written. Throws InputError naming the failing path;
// then none of the files is changed.
void write_plan_outputs(const Scene& scene, const Plan& plan, const std::string& plan_path, const std::string& svg,
                        const std::string& png, const std::string& geojson = {});

}  // namespace jig::app
