#pragma once
// Making labelled grasps from the analytic quality (issue 4): scenes from real
// outlines or the project's shapes, labels from exact force closure and the
// Ferrari-Canny epsilon, optional camera-like contour noise on the features.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "jig/core/scene.hpp"
#include "jig/grasp/enumerate.hpp"
#include "jig/grasp/labels.hpp"
#include "jig/grasp/planner.hpp"

namespace jig::grasp {

// Limits of `jig label`'s values (InputError beyond them).
inline constexpr int kMaxLabelsPerScene = 100000;  // LabelOptions::per_scene
inline constexpr int kMaxRealScenes = 100000;      // scenes made from real outlines (--real)
inline constexpr double kMaxLabelNoiseMm = 100.0;  // [mm] noise_sigma, simplify_tolerance

struct LabelOptions {
  double epsilon_min = 0.05;    // good = force closed and epsilon >= this
  int per_scene = 200;          // labels per scene (half good, half bad when possible)
  double spacing = 1.0;         // [mm] boundary samples the triples are drawn from
  double noise_sigma = 0.0;     // [mm] > 0: features from a contour jittered by N(0, sigma) (clean labels)
  double noise_step = 1.0;      // [mm] sample step of the noisy contour
  double smoothing_radius = 0;  // [mm] > 0: smoothed normals on the noisy contour
  double simplify_tolerance = 0;  // [mm] > 0: the noisy contour simplified to this tolerance
                                  // (Douglas-Peucker) before measuring, as a vision pipeline does
  // Non-empty: features measured on these outlines of objects a and b instead
  // (e.g. what a camera and the vision pipeline saw), CCW [mm] in the frame of
  // assembled_outlines(); noise_sigma must then be 0 (InputError otherwise, and
  // for fewer than 3 points). smoothing_radius applies.
  std::array<std::vector<Vec2d>, 2> measured;
  std::uint64_t seed = 1;
};

struct LabelStats {
  std::size_t good = 0, bad = 0, tried = 0;
};

// Draws triples of both roles that satisfy the enumerator's conditions 1, 2,
// 4, 5 (finger disks free, opening, support reachable and clear of the
// fingers) but not necessarily the finger closure, and labels them
// good = exact 3-contact force closure with epsilon >= epsilon_min.
// Balanced: up to per_scene/2 of each label. Throws InputError for a scene
// that cannot be assembled.
std::vector<LabelledGrasp> label_scene(const Scene& scene, const LabelOptions& options, LabelStats* stats = nullptr);

// The goal pair's outlines in the labelling frame (a at its scene placement,
// b assembled to it), CCW [mm]: where LabelOptions::measured outlines belong.
// Throws InputError for a scene that cannot be assembled.
std::array<std::vector<Vec2d>, 2> assembled_outlines(const Scene& scene);

// Labels from the plans the planner makes (jig label --physics, issue 16): a
// drawn grasp is judged by the physical outcome of "its plan", the plan whose
// insert move holds the inserted object with that 3-contact grasp (fingers on
// the held object, support contact on the supported one, the role deciding
// which goal object is held); the support move's two-finger grasp, the
// placement and the slide are the planner's own choices.

// A 3-contact candidate of the scene's goal pair (enumerate.hpp's frame).
struct DrawnGrasp {
  Role role = Role::fingers_on_a;
  Triple triple;
  Grasp3 grasp;  // problem.grasp(role, triple): what a label row holds
};

// Up to `count` distinct candidates (GraspProblem::candidates, so finger
// closure holds: the planner ranks nothing else), drawn seeded: a role with
// candidates uniformly, then a candidate of it uniformly; fewer when the scene
// has fewer. `options` must be the GraspOptions the planner will use
// (PlannerOptions::grasp), so that the triples index the same samples.
// Deterministic in `seed`. Throws InputError as GraspProblem::from_scene.
std::vector<DrawnGrasp> draw_candidates(const Scene& scene, const GraspOptions& options, int count, std::uint64_t seed);

// The plan of `drawn`: plan_assembly with a ranker that puts that candidate
// first (score 1, every other 0) and max_grasps_per_role = 1, accepting only a
// plan whose insert move used it (its score 1; also options.accept when set).
// When the planner tries the other role first, that costs one grasp's search.
// Infeasible when no placement, slide or support move of the planner works
// with this grasp. options.ranker, ranker_instance and max_grasps_per_role
// are replaced; the rest (time limit, sampling, search) is used as given.
Plan plan_with_grasp(const Scene& scene, const DrawnGrasp& drawn, const PlannerOptions& options);

// Scenes from outlines: pairs of outlines, each scaled to 40-100 mm and made
// CCW; b is placed touching or partly inside a (overlap allowed); opening and
// finger radius drawn at random, friction 0.5 at the fingers and 0.4 at the
// support (spec defaults). Object ids are the outline names. Outlines that are
// not simple polygons are skipped.
// Deterministic in `seed`.
std::vector<Scene> scenes_from_outlines(const std::vector<std::vector<Vec2d>>& outlines,
                                        const std::vector<std::string>& names, int count, std::uint64_t seed);

}  // namespace jig::grasp
