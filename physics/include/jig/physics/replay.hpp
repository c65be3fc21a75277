#pragma once
// Replays a plan (jig-plan/1) in a top-down 2D physics world with friction and
// forces (Box2D inside the .cpp files) and names the physical failure. The
// world: no gravity in the plane; fixed bodies static; objects dynamic (convex
// pieces of their polygons), held on the table by a friction joint each; the
// gripper a kinematic palm following the plan with two finger disks on
// prismatic joints closed by a motor of maximum force grip_force.
// Box2D units (it is tuned for bodies of 0.1-10 m): 1 length unit = 10 mm,
// 1 mass unit = 1 kg, time in s, so 1 force unit = 0.01 N (see README, physics).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"
#include "jig/core/types.hpp"

namespace jig::physics {

// The scene's optional "physics" object (spec planning-model.md section 6), with defaults.
struct Params {
  double table_friction = 0.3;   // Coulomb coefficient of objects on the table
  double grip_force = 10.0;      // [N] the gripper's closing force (motor limit per finger)
  double density = 0.005;        // [g/mm^2] objects' mass per area
  double object_friction = 0.3;  // Coulomb coefficient between two objects
  double insert_friction = 0.1;  // resistance of an overlap:true insertion, a fraction of grip_force
};
constexpr double kGravity = 9.81;  // [m/s^2]

// Reads "physics" from a scene's JSON text (absent: the defaults). Throws
// InputError naming source, field and value (negative or non-finite values,
// grip_force or density not > 0); unknown members go into `warnings`.
Params parse_params(const std::string& scene_text, const std::string& source,
                    std::vector<std::string>* warnings = nullptr);
Params read_params(const std::filesystem::path& scene_path, std::vector<std::string>* warnings = nullptr);

// How the replay is run (not part of the scene).
struct ReplayOptions {
  double slide_speed = 20.0;    // [mm/s] palm speed along the slide (quasi-static)
  double close_speed = 20.0;    // [mm/s] finger motor speed when closing
  double step = 1.0 / 240.0;    // [s] time step
  double close_time = 0.25;     // [s] at pick the grip force ramps from 0 to grip_force
  double hold_time = 0.2;       // [s] held still at full force after closing, and at `to` before release
  double open_time = 0.2;       // [s] at release the grip force ramps down to 0
  double release_speed = 5.0;   // [mm/s] then the fingers back off
  double release_gap = 0.5;     // [mm] by this much each, and the gripper lifts away
  double settle_time = 0.5;     // [s] after each release
  double finger_gap = 0.5;      // [mm] each finger's gap to the object before closing
  bool record_frames = false;   // keep snapshots for the picture
  // Which end states the final checks (b relative to a, the supported object's
  // pose) accept; see FinalReference. The tolerances are the same (1 mm, 1 degree).
  enum class FinalReference {
    // Default: within tolerance of the goal itself (the test: the
    // physics may have taken out a start error, e.g. the support or the
    // other object aligned a turned object flush), or of where the open-loop
    // plan carries each object from its perturbed start (a start, i.e.
    // perception, error carried rigidly is not a physical failure).
    goal_or_carried,
    goal,     // `--strict`: the unperturbed goal and planned pose only
    carried,  // `--carried`: where the plan carries each object from its start only
  };
  FinalReference final_reference = FinalReference::goal_or_carried;
  // The verdict is the end state (the issue's): a slip or turn within a move
  // beyond 1 mm / 1 degree (see Failure) is an event that names the failure when the end
  // state fails. true: the first such event fails the replay at once, even when
  // the end state would be within the tolerances (`--move-checks`).
  bool move_checks = false;
};

// Physical failures, in the order they are looked for in a move. dropped_in_carry,
// jammed_short and bystander_pushed fail the replay at once; the move events
// (slipped_in_fingers .. supported_rotated_off) name the failure when the end
// state fails (see ReplayOptions::move_checks); not_assembled and the supported
// object's end pose name it when no event came first.
enum class Failure {
  none,
  dropped_in_carry,       // 2 * gripper.friction * grip_force < m * g (spec section 6)
  jammed_short,           // the held object stopped more than 1 mm short of `to` along the slide
  slipped_in_fingers,     // the held object moved more than 1 mm / 1 degree relative to the palm
  moved_on_release,       // O ended more than 1 mm / 1 degree from `to` after release and settle
  supported_pushed_off,   // the supported object moved more than 1 mm in an insert
  supported_rotated_off,  // the supported object turned more than 1 degree in an insert
  bystander_pushed,       // an object the move does not hold moved more than 0.5 mm
  not_assembled,          // after the last move, b relative to a is more than 1 mm / 1 degree off
};
const char* to_string(Failure f);  // "held object slipped in the fingers", ...
const char* key(Failure f);        // "slipped_in_fingers", ... (JSON keys)

// A snapshot for the picture: every object's placement and the finger centres [mm].
struct Frame {
  std::string label;
  std::map<std::string, Pose2d> poses;
  std::vector<Vec2d> fingers;  // 0 or 2 centres
};

struct ReplayResult {
  bool success = false;
  Failure failure = Failure::none;
  std::string reason;    // "assembled", or the failure with its figures
  int move = -1;         // index of the failing move (-1: none or the final check)
  std::map<std::string, Pose2d> final_poses;
  std::vector<std::string> events;  // the move events' reasons, in order (also when it succeeded)
  std::vector<Frame> frames;  // when options.record_frames
  long long steps = 0;        // physics steps run
};

// A perturbation of one replay (--noise): start offsets of the objects and factors.
struct Perturbation {
  std::map<std::string, Pose2d> start;  // per object: [dx, dy, dtheta], rotation about its centroid
  double table_friction = 1.0, finger_friction = 1.0, support_friction = 1.0, object_friction = 1.0;
  double grip_force = 1.0;
};
struct NoiseModel {
  double pose_mm = 0.5;      // uniform in [-pose_mm, pose_mm] per axis
  double pose_rad = 0.0174532925199432957;  // uniform in [-1 degree, 1 degree]
  double friction = 0.3;     // factors uniform in [1 - friction, 1 + friction]
  double grip = 0.3;         // factor uniform in [1 - grip, 1 + grip]
};
// A seeded draw (the same seed gives the same perturbation on every platform).
Perturbation draw_perturbation(const Scene& scene, const NoiseModel& noise, std::uint64_t seed);

// Replays a solved plan. Preconditions: the plan's objects are objects of the
// scene (InputError otherwise, naming the move); an infeasible plan is a
// failure "not assembled" with no move run.
ReplayResult replay(const Scene& scene, const Plan& plan, const Params& params, const ReplayOptions& options = {},
                    const Perturbation& perturbation = {});

struct TrialsResult {
  int trials = 0;
  int successes = 0;
  double success_rate = 0.0;
  std::map<std::string, int> failures;  // key(Failure) -> count
  std::vector<std::string> reasons;     // per trial: "assembled" or the failure with its figures
};
// `trials` replays; with `noise` trial i uses draw_perturbation(seed + i), else
// all are the unperturbed replay. Precondition: trials >= 1.
TrialsResult replay_trials(const Scene& scene, const Plan& plan, const Params& params, int trials, bool noise,
                           std::uint64_t seed, const ReplayOptions& options = {}, const NoiseModel& model = {});

// Whether replay_trials(scene, plan, params, trials, true, seed, options,
// model).success_rate >= min_rate, with the fewest replays: the trials run in
// the same order and stop as soon as the answer is known (enough successes, or
// too many failures for min_rate to be reached; with min_rate 1, the first
// failure). The same answer as the full run (a test compares them); `replays`,
// when given, receives the number of replays run. Precondition: trials >= 1.
bool passes_trials(const Scene& scene, const Plan& plan, const Params& params, int trials, double min_rate,
                   std::uint64_t seed, int* replays = nullptr, const ReplayOptions& options = {},
                   const NoiseModel& model = {});

}  // namespace jig::physics
