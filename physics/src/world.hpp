#pragma once
// The Box2D world of a scene (internal to jig::physics; the tests use it for
// the textbook cases). Everything here is in the scene's units: mm, rad, N,
// g; the conversion to Box2D units (1 length unit = 10 mm, 1 mass unit = 1 kg,
// 1 force unit = 0.01 N) happens inside world.cpp only.
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jig/core/scene.hpp"
#include "jig/core/types.hpp"
#include "jig/physics/replay.hpp"

namespace jig::physics {

// The frictions and forces of one world (the scene's, possibly perturbed).
struct Material {
  double table_friction = 0.3;    // objects on the table (friction joint)
  double finger_friction = 0.5;   // finger disk on an object
  double support_friction = 0.4;  // object on any fixed body
  double object_friction = 0.3;   // object on object
  double grip_force = 10.0;       // [N]
  double insert_friction = 0.1;   // fraction of grip_force
  double density = 0.005;         // [g/mm^2]
};
Material material_of(const Scene& scene, const Params& params, const Perturbation& p = {});

class World {
 public:
  // Fixed bodies static, objects dynamic at the identity placement, each with
  // a friction joint to the ground (max force table_friction*m*g, max torque
  // that times the radius of gyration about the centroid). `no_collide`: a
  // pair of object ids that pass through each other (an overlap:true goal).
  World(const Scene& scene, const Material& material, double step_s,
        std::optional<std::array<std::string, 2>> no_collide = std::nullopt);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  bool has(const std::string& id) const;
  // Placement of an object (the transform of its scene polygon) [mm, rad].
  Pose2d pose(const std::string& id) const;
  void set_pose(const std::string& id, const Pose2d& placement);  // also zeroes its velocity
  Vec2d centroid(const std::string& id) const;  // [mm] in the scene polygon's frame
  double mass(const std::string& id) const;     // [g]
  Vec2d velocity_at(const std::string& id, Vec2d point_W) const;  // [mm/s]
  // A force for the next step only [N], at a world point [mm].
  void apply_force(const std::string& id, Vec2d point_W, Vec2d force_N);

  // The gripper: a kinematic palm at the midpoint of c1, c2 [mm, world], its x
  // axis along c2 - c1; finger disks (radius r [mm]) on prismatic joints along
  // that axis, geared to move symmetrically, each centred at c_i + r*n_i (n_i the
  // object's outward unit normal at c_i) moved `gap` mm outwards along the axis;
  // motors at rest.
  void add_gripper(Vec2d c1, Vec2d c2, Vec2d n1, Vec2d n2, double radius, double gap);
  bool has_gripper() const;
  void remove_gripper();
  // Motor speed [mm/s] of each finger towards the other (negative opens).
  void set_closing_speed(double mm_per_s);
  // The fingers' motor force limit [N] (add_gripper sets the material's grip_force).
  void set_grip_force(double newtons);
  Pose2d palm() const;                   // palm pose in the world
  void set_palm_velocity(Vec2d v_mm_s);  // kinematic, no rotation
  // Teleports the palm to `X_W_palm`, carrying the fingers and `held` rigidly.
  void carry_to(const Pose2d& X_W_palm, const std::string& held);
  std::vector<Vec2d> finger_centres() const;  // [mm] world

  // The overlap:true insertion: while `held` overlaps `other`, they are joined
  // by a prismatic joint along `axis` (unit, the slide) resisting the slide with
  // up to insert_friction*grip_force (see world.cpp). Empty ids: off.
  void set_insertion(const std::string& held, const std::string& other, Vec2d axis = {1, 0});
  double overlap_area(const std::string& id1, const std::string& id2) const;  // [mm^2]

  void step();  // one time step
  double time() const;  // [s]
  long long steps() const;
  std::vector<std::string> object_ids() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jig::physics
