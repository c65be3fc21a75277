#pragma once
// The completeness reference of `jig bench --reference`: decides whether a
// scene has a plan of the paper's form (a `support` move of one goal object,
// then the `insert` move of the other) on a dense discretisation, by
// exhaustive search with no ranking, no caps and no pruning beyond the spec's
// own rules. It shares no code with the planner (grasp/): it samples contacts,
// pair placements and slide directions itself, tests each move by spec
// section 5 with geometry predicates, and every plan it returns has passed
// the independent checker (check_plan). No `clear` moves, no arm-reach rule.
// No CGAL here.
#include <optional>
#include <string>

#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"

namespace jig::bench {

struct ReferenceOptions {
  double spacing = 1.0;          // [mm] finger contact samples along every boundary
  double position_step = 2.0;    // [mm] placements along every support edge
  int angle_steps = 36;          // pair orientations besides the flush hull edges
  int directions = 16;           // slide directions (uniform) besides the natural ones
  double time_limit_s = 120.0;   // [s] wall clock; then `unknown`
};

enum class ReferenceStatus {
  solvable,    // a valid plan was found (and passed check_plan)
  unsolvable,  // the whole discretisation was searched: no valid plan
  unknown,     // time limit reached first
};
const char* to_string(ReferenceStatus s);

struct ReferenceResult {
  ReferenceStatus status = ReferenceStatus::unknown;
  std::optional<Plan> plan;      // when solvable
  long long placements = 0;      // pair placements touching a support
  long long grasps = 0;          // 3-contact grasps closed at those placements
  long long moves_tested = 0;    // candidate moves tested by the spec's rules
  long long checker_rejected = 0;  // plans found but rejected by check_plan (rounding)
  double time_ms = 0;
};

// Precondition: a valid scene (read_scene). Throws InputError when the goal
// pair cannot be assembled (overlap beyond 1e-6 mm^2 with overlap = false).
ReferenceResult reference_solve(const Scene& scene, const ReferenceOptions& options = {});

}  // namespace jig::bench
