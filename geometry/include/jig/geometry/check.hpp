#pragma once
// The independent plan checker: validates a `jig-plan/1` against its scene by
// spec planning-model.md section 5. It shares no code with the planner: overlap
// areas come from CGAL Boolean set operations, swept regions are built from
// their pieces (the body at both ends and every edge's parallelogram), and
// force closure is decided exactly by its own extreme-ray test.
#include <string>
#include <vector>

#include "jig/core/plan.hpp"
#include "jig/core/tolerances.hpp"
#include "jig/core/scene.hpp"

namespace jig {


struct Violation {
  int move = -1;        // 0-based move index, -1 for the plan as a whole
  std::string rule;     // "1".."5" (spec section 5), "from", "pre", "final", "plan"
  std::string message;  // one line, with the offending values
};

struct CheckReport {
  std::vector<Violation> violations;
  bool valid() const { return violations.empty(); }
};

// Checks every move and the final assembly. Never throws for a bad plan (that is
// a report); throws InputError only if the scene itself is invalid.
CheckReport check_plan(const Scene& scene, const Plan& plan);

// "move 2 (cap, support): rule 3: ..." or "plan: ..."
std::string to_string(const Violation& v, const Plan& plan);

// Force closure of contacts (p_i, inward normal n_i, friction mu_i) in the plane:
// the friction-cone edge wrenches positively span R^3. Decided exactly on the
// given doubles. Exposed for tests.
struct PlanarContact {
  Vec2d point;
  Vec2d inward_normal;  // need not be unit
  double friction;
};
bool force_closure_exact(const std::vector<PlanarContact>& contacts);
// Nguyen's antipodal test: segment c1-c2 strictly inside both friction cones.
bool antipodal_closed(const PlanarContact& c1, const PlanarContact& c2);

}  // namespace jig
