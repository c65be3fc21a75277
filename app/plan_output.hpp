#pragma once
// Writes a plan file and its pictures (SVG text, PNG through OpenCV), atomically.
#include <string>

#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"

namespace jig::app {

// `svg`/`png` empty: not written.
void write_plan_outputs(const Scene& scene, const Plan& plan, const std::string& plan_path, const std::string& svg,
                        const std::string& png);

}  // namespace jig::app
