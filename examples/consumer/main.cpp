// jig_consumer [SCENE]: reads a jig-scene/1 file (default: the installed
// share/jig/demo/scene.json), plans its goal and checks the plan with the
// independent checker, through an installed jig's libraries only.
// Exit 0: planned and valid; 1: infeasible or invalid; 2: bad input.
#include <cstdio>
#include <exception>
#include <string>

#include "jig/core/error.hpp"
#include "jig/geometry/check.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/planner.hpp"

#ifndef JIG_CONSUMER_DATA
#define JIG_CONSUMER_DATA "."
#endif

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(JIG_CONSUMER_DATA) + "/demo/scene.json";
  try {
    const jig::Scene scene = jig::read_scene(path);
    const jig::Plan plan = jig::grasp::plan_assembly(scene);
    if (!plan.solved) {
      std::printf("%s: infeasible (%s)\n", path.c_str(), plan.reason.value_or("?").c_str());
      return 1;
    }
    const jig::CheckReport report = jig::check_plan(scene, plan);
    std::printf("%s: solved, %zu moves, %lld candidates; check: %s\n", path.c_str(), plan.moves.size(),
                static_cast<long long>(plan.stats.candidates), report.valid() ? "valid" : "INVALID");
    for (const jig::Violation& v : report.violations) std::printf("  %s\n", jig::to_string(v, plan).c_str());
    return report.valid() ? 0 : 1;
  } catch (const jig::InputError& e) {
    std::fprintf(stderr, "jig_consumer: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "jig_consumer: unexpected error: %s\n", e.what());
    return 4;
  }
}
