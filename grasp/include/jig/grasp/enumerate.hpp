#pragma once
// 3-contact grasp candidates of a scene's goal pair in its assembled state
// (spec planning-model.md sections 3, 4; issue 3). No CGAL here (pimpl).
//
// Frame: the table frame with object a at its scene placement and b at
// T_rel (the assembled state T_b = T_a o T_rel with T_a = identity).
// Role::fingers_on_a: the fingers hold a, the support touches b.
// Role::fingers_on_b: the reverse.
//
// A candidate (f1, f2, s) is a pair f1 < f2 of samples on the held object and
// a sample s on the supported object such that
//   1. both finger disks (centre c + r n_out) are free of both objects
//      (overlap tested exactly with radius r - 1e-6 mm, spec tolerance);
//   2. the opening |centre1 - centre2| lies in [min_opening - 1e-6, max_opening + 1e-6];
//   3. the two fingers are closed (Nguyen, gripper.friction, exact);
//   4. s lies on the boundary of the convex hull of the assembled pair (where a
//      flat support face can touch the pair without entering it; exact);
//   5. the support face there (the line of that hull edge) leaves both finger
//      disks on the pair's side: each finger centre at least r - 1e-6 mm inside
//      the line (double arithmetic).
// Support samples also include, after the boundary samples, each vertex of the
// supported object that is a vertex of that hull and whose two edges have no
// sample on the hull (t = 0, spec vertex normal, never a finger): a pair
// resting on such a corner touches the support only there; its support line
// for 5 is perpendicular to the vertex normal.
// Whether the support body of the scene really reaches s is the planner's job.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "jig/core/deadline.hpp"
#include "jig/core/scene.hpp"
#include "jig/core/tolerances.hpp"
#include "jig/grasp/closure.hpp"
#include "jig/grasp/contacts.hpp"
#include "jig/grasp/features.hpp"

namespace jig::grasp {


struct GraspOptions {
  SamplingOptions sampling;     // contact candidates on both objects
  int samples_per_object = 0;   // > 0: each object's spacing = its perimeter / this (overrides sampling.spacing)
  bool hull_vertex_supports = true;  // also support samples at the pair's hull vertices (see above)
  // The sample tests as they were before the edge grid and the double
  // filters: the finger-free test against every edge, the hull-edge test
  // exact against every hull edge (the reference, for tests and benchmarks).
  bool unindexed_free_test = false;
  // from_scene and candidates() poll it and throw DeadlineExceeded once it
  // has passed (the planner's time limit holds inside them). Default: never.
  Deadline deadline{};
};

// Which goal object the fingers hold (the other one touches the support).
enum class Role : int { fingers_on_a = 0, fingers_on_b = 1 };
inline constexpr std::array<Role, 2> kRoles{Role::fingers_on_a, Role::fingers_on_b};  // in search order
// 0 or 1: an index for per-role arrays.
constexpr std::size_t role_index(Role r) { return static_cast<std::size_t>(r); }

// Indices: f1 < f2 into the held object's samples, s into the supported one's.
struct Triple {
  std::uint32_t f1 = 0, f2 = 0, s = 0;
  friend auto operator<=>(const Triple&, const Triple&) = default;
};

class GraspProblem {
 public:
  // Builds the assembled pair and its contact samples. Throws InputError when
  // a or b is not an object of the scene, when the assembled pair overlaps
  // and goal.overlap is false (message names both ids and the overlap area),
  // or for bad sampling options.
  static GraspProblem from_scene(const Scene& scene, const GraspOptions& options = {});
  GraspProblem(GraspProblem&&) noexcept;
  GraspProblem& operator=(GraspProblem&&) noexcept;
  ~GraspProblem();

  const std::string& object_id(int object) const;   // 0: a, 1: b
  Pose2d pose(int object) const;                      // 0: identity, 1: T_rel
  std::vector<Vec2d> polygon(int object) const;       // assembled, CCW [mm]
  const std::vector<ContactSample>& samples(int object) const;
  bool finger_free(int object, std::size_t sample) const;     // condition 1
  bool support_reachable(int object, std::size_t sample) const;  // condition 4
  // Condition 5 for fingers i, j on `held` and a reachable sample s on the other object.
  bool fingers_clear_of_support(int held, std::size_t i, std::size_t j, std::size_t s) const;
  static int held_object(Role role) { return static_cast<int>(role); }         // 0: a, 1: b
  static int supported_object(Role role) { return 1 - static_cast<int>(role); }  // the other one

  // Condition 2 alone (opening) for samples i, j of `object`.
  bool opening_ok(int object, std::size_t i, std::size_t j) const;
  // Conditions 2 and 3 for samples i, j of `object` (no disk test).
  bool finger_pair_ok(int object, std::size_t i, std::size_t j) const;

  // All candidates of a role, sorted. Indexed: a 4-D kd-tree over (point,
  // normal) of the free finger samples answers, for each sample, a box query
  // enclosing the friction-cone sector within reach and the matching normal
  // arc; the exact tests above then decide. Condition 5 (per finger) is
  // tabulated as one bit row per finger over the supported object's reachable
  // samples; a pair's supports are the AND of its two rows. Work ~ n log n +
  // pairs tried x (reachable supports / 64) + output. Large outputs are
  // advised for transparent huge pages (Linux; advisory only).
  std::vector<Triple> candidates(Role role) const;
  // The paper's method: every triple (s outermost, then f1 < f2) is tested
  // with the same predicates. O(n_held^2 n_supported). `supports` restricts s
  // to the given sample indices (for sampled timing); empty = all.
  std::vector<Triple> candidates_brute(Role role, std::span<const std::uint32_t> supports = {}) const;
  // Number of finger pairs passing conditions 1-3 found by the index (for stats).
  std::size_t finger_pair_count(Role role) const;

  // The grasp of a triple (fingers, then support; inward unit normals).
  Grasp3 grasp(Role role, const Triple& t) const;
  // The contacts for closure: fingers with gripper.friction, support with
  // support_friction; normals are the exact edge normals (or smoothed ones).
  std::array<PointContact, 3> contacts(Role role, const Triple& t) const;
  // Exact 3-contact force closure (spec section 4). Note: condition 3 (closed
  // fingers) already implies it, so every candidate is force closed; the
  // epsilon below is what tells candidates apart.
  bool force_closed(Role role, const Triple& t) const;
  // Ferrari-Canny epsilon, torque about the assembled pair's area centroid,
  // scaled by the largest centroid-vertex distance (torque_scale()).
  double epsilon(Role role, const Triple& t) const;
  Vec2d centroid() const;       // [mm] area centroid of the assembled pair (a and b's areas added)
  double torque_scale() const;  // [mm]
  const Scene& scene() const;

  struct Impl;  // opaque (exact geometry lives in the .cpp)

 private:
  explicit GraspProblem(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Counts of both roles, as `jig grasps` prints them.
struct GraspCounts {
  std::size_t candidates = 0;  // both roles
  std::size_t closed = 0;      // force closed among them
  std::array<std::size_t, 2> per_role{};         // indexed by role_index
  std::array<std::size_t, 2> closed_per_role{};  // indexed by role_index
  double enumerate_ms = 0.0, closure_ms = 0.0;
};
GraspCounts count_grasps(const GraspProblem& problem, bool brute);

}  // namespace jig::grasp
