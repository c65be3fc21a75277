#pragma once
// The recursive assembly planner (source paper section IV-D, spec
// planning-model.md sections 3-7): for each role choice, place the assembled
// pair against the support at a ranked 3-contact grasp's support contact, bring
// the supported object there (a 2-finger grasp and a slide into contact), then
// slide the held object into it; backtrack over grasps, placements, slide
// directions and roles; clear a blocking object out of the way when needed.
// No CGAL here.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"
#include "jig/grasp/enumerate.hpp"

namespace jig::grasp {

class Ranker;  // ranker.hpp

// An arm without wrist roll (like the AX-12 Pincher): its finger line is
// always perpendicular to the vertical plane through the arm's base, so a
// grasp is usable only when c1-c2 is perpendicular to the line from `base` to
// the fingers' midpoint, within `yaw_tolerance`, at pick and along the whole slide
// (both its ends: pre and `to`). Tested first, cheaply: the yaw and the ring
// [min_radius, max_radius] around `base` that the grasp point must lie in;
// then, when set, `check_move`: the arm's own check of the whole move (every
// waypoint's reach, joint limits, gripper opening, carry height), so that
// every move of a solved plan is one the arm executes.
struct ArmReach {
  Vec2d base;                   // [mm] arm base in the table frame
  double yaw_tolerance = 0.087; // [rad]
  double min_radius = 0;        // [mm] from `base`: a necessary condition only
  double max_radius = std::numeric_limits<double>::infinity();  // [mm]
  // Empty string when the arm can execute the move, else why not (one line:
  // the phase, the point and by how much). Optional; called from the planning
  // thread only.
  std::function<std::string(const Move&)> check_move;
};

// The numbers that steer the search (how many candidates, directions and
// positions it tries, in what order). Defaults are the planner's tuned values;
// validate() (below) names a bad field. The number of ranked grasps tried per
// role is PlannerOptions::max_grasps_per_role (kept there for its callers).
struct SearchParams {
  // Support placements: positions along each support edge, tried in this order
  // [fraction of the edge from its first vertex].
  std::vector<double> edge_positions{0.5, 0.3, 0.7, 0.15, 0.85};
  int positions_per_edge = 5;        // [count] the first this many of edge_positions (1..size)
  double short_edge_fingers = 4;     // [finger radii] an edge shorter than this gets only its middle (0.5)
  // Insertion of the held object: directions tried after the centroid line and
  // H's longest edges.
  int insert_edge_directions = 2;    // [count] H's longest edges used as directions (both ways: towards S)
  int insert_directions = 16;        // [count] further directions, evenly spaced around the circle
  double insert_start_margin = 1.0;  // [mm] extra distance beyond both boxes' diagonals to start the slide from
  // Two-finger grasps of a moved body (support, clear moves).
  int max_finger_pairs = 400;        // [count] finger pairs tried, nearest the centroid first
  // Clear moves (a blocker relocated out of the way).
  int clear_rings = 8;               // [count] distances tried, ring k at k * clear_ring_step
  double clear_ring_step = 0.5;      // [body diagonals] spacing of the rings
  int clear_directions = 8;          // [count] directions per ring, evenly spaced from +x
  int clear_attempts = 3;            // [count] support-move attempts of S, each after clearing one blocker
};

// Throws InputError naming the field and its value when `p` is out of range.
void validate(const SearchParams& p);

struct PlannerOptions {
  std::string ranker = "quality";  // quality | svm:MODEL | random (ranker.hpp)
  // Optional: a ranker built once (make_ranker) and shared by many plans, also
  // across threads; when set, `ranker` is not read and no model file is loaded
  // inside the plan's time.
  std::shared_ptr<const Ranker> ranker_instance;
  std::uint64_t seed = 1;          // for the random ranker and tie-breaking
  double time_limit_s = 60.0;      // [s] wall clock; infeasible "time limit" past it
  bool brute = false;              // enumerate candidates with the brute-force reference
  // With an arm: its cheap tests first in double arithmetic with slack, before
  // the exact transforms and slides (a grasp or placement refused there by
  // more than the slack is skipped). Off: the exact tests alone (the
  // reference; the same moves, `backtracks` may count more).
  bool arm_filters = true;
  bool allow_clear = true;         // relocate a blocking object (beyond the paper)
  GraspOptions grasp;              // contact sampling
  int max_grasps_per_role = 400;   // [count] ranked candidates tried per role before giving up on it
  SearchParams search;             // the rest of the numbers that steer the search
  std::optional<ArmReach> arm;     // only moves such an arm can execute
  // Optional: asked about each finished plan the checker accepts; false rejects
  // it and the search goes on with the next grasp (e.g. jig plan --physics:
  // the plan failed its physics replay). Called on the planner's thread.
  std::function<bool(const Plan&)> accept;
  // Insertion inside the support's friction cone (physics, issue 16: the
  // supported object pushed off along the support): when > 0, the held
  // object's slide direction d must lie within atan(insert_cone_margin *
  // scene.support_friction) of the support's inward normal at the support
  // contact, and that normal is tried first. In [0, 1]; 0: off (the paper's
  // directions, unfiltered).
  double insert_cone_margin = 0;
};

// Plans the scene's goal. Always returns a plan: `solved`, or infeasible with
// a reason ("no closed grasp", "no support placement", "blocked",
// "unreachable", "time limit"; with an arm's check_move, `detail` says the
// last move it refused and why). Throws InputError for a scene the planner
// cannot take (e.g. assembled pair overlapping with overlap = false).
// stats.backtracks counts placements abandoned; stats.checker_rejections the
// finished plans that the independent checker (check_plan) rejected, after
// which the search went on.
Plan plan_assembly(const Scene& scene, const PlannerOptions& options = {});

}  // namespace jig::grasp
