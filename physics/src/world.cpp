// The Box2D world. Units inside this file only: Box2D is tuned for moving
// bodies of 0.1-10 m, our objects are 10-300 mm, so 1 Box2D length unit =
// 10 mm (objects 1-30 units; Box2D's linear slop 0.005 units = 0.05 mm, its
// polygon skin 0.1 mm). Mass in kg, time in s: 1 force unit = 1 kg*cm/s^2 =
// 0.01 N, 1 torque unit = 1e-4 N*m, g = 981 units/s^2.
#include "world.hpp"

#include <box2d/box2d.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "jig/core/error.hpp"
#include "partition.hpp"

namespace jig::physics {

namespace {

constexpr double kUnitPerMm = 0.1;           // Box2D length units per mm
constexpr double kKgPerG = 1e-3;
constexpr double kUnitPerN = 100.0;          // Box2D force units per newton
constexpr double kG = kGravity * 100.0;      // [units/s^2]
constexpr double kFingerMassKg = 0.005;      // each finger disk: 5 g (before the inertia scale)
// Inertia scale: every body's inertial mass is 10 times its real mass (the
// table's friction and the carry rule use the real mass). The replay is
// quasi-static (20 mm/s), so inertia plays no part in the outcome, but a 2 g
// object squeezed by 10 N fingers is a stiff, badly conditioned system for
// Box2D's iterative solver (the held object jittered by +-1 mm and the verdict
// changed with the iteration count); at 10x it is steady and the same across
// 8 to 100 velocity iterations (measured on the cap/pen test plan).
constexpr double kInertiaScale = 10.0;
// Velocity iterations: 64 (was 16). A grasp whose axis is tilted inside the
// friction cone must not turn the object (closed form: the two contact forces
// lie on one line; Textbook.TiltedAntipodalGraspDoesNotTurnTheObject). With 16
// iterations the unconverged friction impulses turned a 40 mm square 0.40 deg
// (axis 14 deg off the normals) and 0.59 deg (22 deg): the model's part of the
// turn at the pick. 64: 0.07 and 0.13 deg; 128 and 256: 0.0000 deg. (At 128 the
// cap/pen plan's pen moved 1.7 mm on release: the kick of opening the fingers
// at full force, gone since replay.cpp ramps the grip down; every physics test
// passes at 128 too.) 64 for the time: a replay costs in proportion.
constexpr int kVelocityIterations = 64, kPositionIterations = 6;

constexpr float kSkin = 0.5f * b2_linearSlop;  // polygon skin [units] (see add_pieces)

b2Vec2 to_b2(Vec2d p_mm) { return b2Vec2(static_cast<float>(p_mm.x * kUnitPerMm), static_cast<float>(p_mm.y * kUnitPerMm)); }
Vec2d to_mm(b2Vec2 p) { return {p.x / kUnitPerMm, p.y / kUnitPerMm}; }

enum class Kind : std::uintptr_t { ground = 0, fixed = 1, object = 2, finger = 3 };

// Vertices of the convex intersection of two convex CCW polygons (Sutherland-Hodgman) [mm].
std::vector<Vec2d> clip_convex(const std::vector<Vec2d>& subject, const std::vector<Vec2d>& clip) {
  std::vector<Vec2d> out = subject;
  for (std::size_t i = 0; i < clip.size() && !out.empty(); ++i) {
    const Vec2d a = clip[i], b = clip[(i + 1) % clip.size()];
    const Vec2d e = b - a;
    std::vector<Vec2d> in;
    in.swap(out);
    for (std::size_t j = 0; j < in.size(); ++j) {
      const Vec2d p = in[j], q = in[(j + 1) % in.size()];
      const double sp = e.cross(p - a), sq = e.cross(q - a);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) {
        const double t = sp / (sp - sq);
        out.push_back(p + (q - p) * t);
      }
    }
  }
  return out;
}

}  // namespace

Material material_of(const Scene& scene, const Params& params, const Perturbation& p) {
  Material m;
  m.table_friction = params.table_friction * p.table_friction;
  m.finger_friction = scene.gripper.friction * p.finger_friction;
  m.support_friction = scene.support_friction * p.support_friction;
  m.object_friction = params.object_friction * p.object_friction;
  m.grip_force = params.grip_force * p.grip_force;
  m.insert_friction = params.insert_friction;
  m.density = params.density;
  return m;
}

struct World::Impl : b2ContactListener, b2ContactFilter {
  b2World world{b2Vec2(0.0f, 0.0f)};
  Material mat;
  float dt;
  b2Body* ground = nullptr;
  struct Obj {
    b2Body* body = nullptr;
    Vec2d centroid;                          // [mm] scene frame
    std::vector<std::vector<Vec2d>> pieces;  // [mm] relative to the centroid
    double mass_g = 0.0;
  };
  std::map<std::string, Obj> objects;
  std::vector<std::string> order;  // scene order
  std::optional<std::array<b2Body*, 2>> no_collide;
  b2Body* palm = nullptr;
  std::array<b2Body*, 2> fingers{nullptr, nullptr};
  std::array<b2PrismaticJoint*, 2> joints{nullptr, nullptr};
  std::string drag_held, drag_other;
  b2PrismaticJoint* drag = nullptr;  // the insertion while held and other overlap
  Vec2d drag_axis;
  long long steps = 0;

  static Kind kind(b2Body* b) { return static_cast<Kind>(b->GetUserData().pointer); }

  void PreSolve(b2Contact* contact, const b2Manifold*) override {
    const Kind ka = kind(contact->GetFixtureA()->GetBody()), kb = kind(contact->GetFixtureB()->GetBody());
    auto is = [&](Kind x, Kind y) { return (ka == x && kb == y) || (ka == y && kb == x); };
    double mu = 0.0;
    if (is(Kind::finger, Kind::object) || is(Kind::finger, Kind::fixed))
      mu = mat.finger_friction;
    else if (is(Kind::object, Kind::fixed))
      mu = mat.support_friction;
    else if (is(Kind::object, Kind::object))
      mu = mat.object_friction;
    contact->SetFriction(static_cast<float>(mu));
    contact->SetRestitution(0.0f);
  }
  bool ShouldCollide(b2Fixture* a, b2Fixture* b) override {
    if (no_collide) {
      const b2Body *ba = a->GetBody(), *bb = b->GetBody();
      if ((ba == (*no_collide)[0] && bb == (*no_collide)[1]) || (ba == (*no_collide)[1] && bb == (*no_collide)[0]))
        return false;
    }
    return b2ContactFilter::ShouldCollide(a, b);
  }

  const Obj& obj(const std::string& id) const {
    const auto it = objects.find(id);
    JIG_ASSERT(it != objects.end(), "physics::World: unknown object");
    return it->second;
  }

  // Pieces of `o` in the world [mm].
  std::vector<std::vector<Vec2d>> world_pieces(const Obj& o) const {
    const b2Transform& xf = o.body->GetTransform();
    std::vector<std::vector<Vec2d>> out;
    for (const auto& piece : o.pieces) {
      std::vector<Vec2d> w;
      for (const Vec2d& p : piece) w.push_back(to_mm(b2Mul(xf, to_b2(p))));
      out.push_back(std::move(w));
    }
    return out;
  }

  // Area [mm^2] and centroid [mm] of the overlap of two objects.
  std::pair<double, Vec2d> overlap(const Obj& a, const Obj& b) const {
    double area = 0.0;
    Vec2d moment;
    const auto pa = world_pieces(a), pb = world_pieces(b);
    for (const auto& x : pa)
      for (const auto& y : pb) {
        const auto c = clip_convex(x, y);
        if (c.size() < 3) continue;
        for (std::size_t i = 1; i + 1 < c.size(); ++i) {
          const double t = 0.5 * (c[i] - c[0]).cross(c[i + 1] - c[0]);
          area += t;
          moment = moment + (c[0] + c[i] + c[i + 1]) * (t / 3.0);
        }
      }
    return {area, area > 0 ? moment * (1.0 / area) : Vec2d{}};
  }
};

World::World(const Scene& scene, const Material& material, double step_s,
             std::optional<std::array<std::string, 2>> no_collide)
    : impl_(std::make_unique<Impl>()) {
  JIG_ASSERT(step_s > 0, "physics::World: step <= 0");
  Impl& w = *impl_;
  w.mat = material;
  w.dt = static_cast<float>(step_s);
  w.world.SetAllowSleeping(false);
  w.world.SetContactListener(&w);
  w.world.SetContactFilter(&w);
  b2BodyDef gd;
  gd.userData.pointer = static_cast<std::uintptr_t>(Kind::ground);
  w.ground = w.world.CreateBody(&gd);

  auto add_pieces = [](b2Body* body, const std::vector<std::vector<Vec2d>>& pieces, float density) {
    for (const auto& piece : pieces) {
      std::vector<b2Vec2> v;
      for (const Vec2d& p : piece) v.push_back(to_b2(p));
      b2PolygonShape shape;
      shape.Set(v.data(), static_cast<int32>(v.size()));
      // Skin: Box2D rounds every polygon by b2_polygonRadius (2 * linear slop,
      // 0.1 mm here) and lets contacts rest at a penetration of one slop, so two
      // polygons stopped 0.15 mm apart: a plan that slides O exactly into
      // contact (spec section 5) was pushed back 0.15 mm in the fingers and
      // turned by up to 0.7 degrees. With a skin of half a slop each, two
      // polygons rest with their outlines touching (separation 0;
      // Textbook.BlockRestsAgainstWallWithOutlinesTouching).
      shape.m_radius = kSkin;
      b2FixtureDef fd;
      fd.shape = &shape;
      fd.density = density;
      fd.friction = 0.0f;  // per pair in PreSolve
      body->CreateFixture(&fd);
    }
  };
  for (const Body& f : scene.fixed) {
    b2BodyDef bd;
    bd.type = b2_staticBody;
    bd.userData.pointer = static_cast<std::uintptr_t>(Kind::fixed);
    b2Body* body = w.world.CreateBody(&bd);
    add_pieces(body, convex_pieces(f.polygon), 0.0f);
  }
  // density [g/mm^2] -> [kg/unit^2]: 1 unit^2 = 100 mm^2.
  constexpr double K = kInertiaScale;
  const float density = static_cast<float>(K * material.density * kKgPerG / (kUnitPerMm * kUnitPerMm));
  for (const Body& o : scene.objects) {
    Impl::Obj obj;
    const double a = signed_area(o.polygon);
    Vec2d m;
    for (std::size_t i = 0; i < o.polygon.size(); ++i) {
      const Vec2d p = o.polygon[i], q = o.polygon[(i + 1) % o.polygon.size()];
      m = m + (p + q) * (p.cross(q) / 6.0);
    }
    obj.centroid = m * (1.0 / a);
    std::vector<Vec2d> local;
    for (const Vec2d& p : o.polygon) local.push_back(p - obj.centroid);
    obj.pieces = convex_pieces(local);
    if (obj.pieces.empty())
      throw InputError(fmt::format("object \"{}\": too thin for the physics world (no convex piece of 0.1 mm^2)", o.id));
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = to_b2(obj.centroid);
    bd.userData.pointer = static_cast<std::uintptr_t>(Kind::object);
    obj.body = w.world.CreateBody(&bd);
    add_pieces(obj.body, obj.pieces, density);
    obj.mass_g = obj.body->GetMass() / kKgPerG / K;
    if (material.table_friction > 0) {
      b2FrictionJointDef jd;
      jd.Initialize(w.ground, obj.body, obj.body->GetWorldCenter());
      const double fmax = material.table_friction * obj.body->GetMass() / K * kG;
      b2MassData md;
      obj.body->GetMassData(&md);
      const double r_gyration = std::sqrt((md.I - md.mass * b2Dot(md.center, md.center)) / md.mass);
      jd.maxForce = static_cast<float>(fmax);
      jd.maxTorque = static_cast<float>(fmax * r_gyration);
      w.world.CreateJoint(&jd);
    }
    w.objects.emplace(o.id, std::move(obj));
    w.order.push_back(o.id);
  }
  if (no_collide && w.objects.count((*no_collide)[0]) && w.objects.count((*no_collide)[1]))
    w.no_collide = std::array<b2Body*, 2>{w.objects[(*no_collide)[0]].body, w.objects[(*no_collide)[1]].body};
}

World::~World() = default;

bool World::has(const std::string& id) const { return impl_->objects.count(id) > 0; }

Pose2d World::pose(const std::string& id) const {
  const auto& o = impl_->obj(id);
  const b2Vec2 p = o.body->GetPosition();
  const double th = o.body->GetAngle();
  const Vec2d t = to_mm(p) - Pose2d{0, 0, th}.apply(o.centroid);
  return {t.x, t.y, th};
}

void World::set_pose(const std::string& id, const Pose2d& placement) {
  const auto& o = impl_->obj(id);
  o.body->SetTransform(to_b2(placement.apply(o.centroid)), static_cast<float>(placement.theta));
  o.body->SetLinearVelocity(b2Vec2_zero);
  o.body->SetAngularVelocity(0.0f);
}

Vec2d World::centroid(const std::string& id) const { return impl_->obj(id).centroid; }
double World::mass(const std::string& id) const { return impl_->obj(id).mass_g; }

Vec2d World::velocity_at(const std::string& id, Vec2d point_W) const {
  return to_mm(impl_->obj(id).body->GetLinearVelocityFromWorldPoint(to_b2(point_W)));
}

void World::apply_force(const std::string& id, Vec2d point_W, Vec2d force_N) {
  const b2Vec2 f(static_cast<float>(force_N.x * kUnitPerN), static_cast<float>(force_N.y * kUnitPerN));
  impl_->obj(id).body->ApplyForce(f, to_b2(point_W), true);
}

void World::add_gripper(Vec2d c1, Vec2d c2, Vec2d n1, Vec2d n2, double radius, double gap) {
  Impl& w = *impl_;
  JIG_ASSERT(!w.palm, "physics::World: a gripper is already there");
  JIG_ASSERT(radius > 0 && gap >= 0, "physics::World: finger radius <= 0 or gap < 0");
  const Vec2d mid = (c1 + c2) * 0.5;
  const Vec2d d = c2 - c1;
  const double half = d.norm() / 2;
  const Vec2d axis = half > 0 ? unit(d) : Vec2d{1, 0};
  b2BodyDef pd;
  pd.type = b2_kinematicBody;
  pd.position = to_b2(mid);
  pd.angle = static_cast<float>(std::atan2(axis.y, axis.x));
  pd.userData.pointer = static_cast<std::uintptr_t>(Kind::ground);
  w.palm = w.world.CreateBody(&pd);
  const b2Vec2 axis_b2(static_cast<float>(axis.x), static_cast<float>(axis.y));
  for (int i = 0; i < 2; ++i) {
    const double sign = i == 0 ? -1.0 : 1.0;
    // Tangent to the object at its contact point (spec section 4: centre at c + r*n_out), `gap` back along the axis.
    const Vec2d centre = (i == 0 ? c1 + n1 * radius : c2 + n2 * radius) + axis * (sign * gap);
    b2BodyDef fd;
    fd.type = b2_dynamicBody;
    fd.position = to_b2(centre);
    fd.angle = pd.angle;
    fd.bullet = true;
    fd.userData.pointer = static_cast<std::uintptr_t>(Kind::finger);
    b2Body* finger = w.world.CreateBody(&fd);
    b2CircleShape disk;
    disk.m_radius = static_cast<float>(radius * kUnitPerMm);
    b2FixtureDef fx;
    fx.shape = &disk;
    fx.density = static_cast<float>(kFingerMassKg * kInertiaScale / (b2_pi * disk.m_radius * disk.m_radius));
    fx.friction = 0.0f;
    finger->CreateFixture(&fx);
    b2PrismaticJointDef jd;
    jd.Initialize(w.palm, finger, finger->GetWorldCenter(), axis_b2);
    jd.enableLimit = true;
    // Finger 1 moves along +axis to close, finger 2 along -axis; closing stops with the disks touching.
    const float travel = static_cast<float>((half + gap + radius) * kUnitPerMm);
    const float back = static_cast<float>(10.0 * kUnitPerMm);
    jd.lowerTranslation = i == 0 ? -back : -travel;
    jd.upperTranslation = i == 0 ? travel : back;
    jd.enableMotor = true;
    jd.maxMotorForce = static_cast<float>(w.mat.grip_force * kUnitPerN);
    jd.motorSpeed = 0.0f;
    w.fingers[static_cast<std::size_t>(i)] = finger;
    w.joints[static_cast<std::size_t>(i)] = static_cast<b2PrismaticJoint*>(w.world.CreateJoint(&jd));
  }
  // A parallel gripper's fingers move symmetrically (rack and pinion): t1 + t2 = 0.
  // Without this the finger pair floats along its axis (both motors saturated).
  b2GearJointDef gd;
  gd.bodyA = w.fingers[0];
  gd.bodyB = w.fingers[1];
  gd.joint1 = w.joints[0];
  gd.joint2 = w.joints[1];
  gd.ratio = 1.0f;
  w.world.CreateJoint(&gd);
}

bool World::has_gripper() const { return impl_->palm != nullptr; }

void World::remove_gripper() {
  Impl& w = *impl_;
  if (!w.palm) return;
  for (b2Body* f : w.fingers) w.world.DestroyBody(f);  // destroys the joints too
  w.world.DestroyBody(w.palm);
  w.palm = nullptr;
  w.fingers = {nullptr, nullptr};
  w.joints = {nullptr, nullptr};
}

void World::set_closing_speed(double mm_per_s) {
  Impl& w = *impl_;
  JIG_ASSERT(w.palm, "physics::World: no gripper");
  const float s = static_cast<float>(mm_per_s * kUnitPerMm);
  w.joints[0]->SetMotorSpeed(s);
  w.joints[1]->SetMotorSpeed(-s);
}

void World::set_grip_force(double newtons) {
  Impl& w = *impl_;
  JIG_ASSERT(w.palm && newtons >= 0, "physics::World: no gripper or force < 0");
  for (b2PrismaticJoint* j : w.joints) j->SetMaxMotorForce(static_cast<float>(newtons * kUnitPerN));
}

Pose2d World::palm() const {
  JIG_ASSERT(impl_->palm, "physics::World: no gripper");
  const Vec2d p = to_mm(impl_->palm->GetPosition());
  return {p.x, p.y, impl_->palm->GetAngle()};
}

void World::set_palm_velocity(Vec2d v) {
  JIG_ASSERT(impl_->palm, "physics::World: no gripper");
  impl_->palm->SetLinearVelocity(b2Vec2(static_cast<float>(v.x * kUnitPerMm), static_cast<float>(v.y * kUnitPerMm)));
  impl_->palm->SetAngularVelocity(0.0f);
}

void World::carry_to(const Pose2d& X_W_palm, const std::string& held) {
  Impl& w = *impl_;
  JIG_ASSERT(w.palm, "physics::World: no gripper");
  const b2Transform old_palm = w.palm->GetTransform();
  const b2Transform new_palm(to_b2({X_W_palm.tx, X_W_palm.ty}), b2Rot(static_cast<float>(X_W_palm.theta)));
  auto move = [&](b2Body* b) {
    const b2Transform rel = b2MulT(old_palm, b->GetTransform());
    const b2Transform now = b2Mul(new_palm, rel);
    b->SetTransform(now.p, static_cast<float>(X_W_palm.theta) + (b->GetAngle() - w.palm->GetAngle()));
    b->SetLinearVelocity(b2Vec2_zero);
    b->SetAngularVelocity(0.0f);
  };
  move(w.obj(held).body);
  for (b2Body* f : w.fingers) move(f);
  w.palm->SetTransform(new_palm.p, static_cast<float>(X_W_palm.theta));
  w.palm->SetLinearVelocity(b2Vec2_zero);
}

std::vector<Vec2d> World::finger_centres() const {
  if (!impl_->palm) return {};
  return {to_mm(impl_->fingers[0]->GetPosition()), to_mm(impl_->fingers[1]->GetPosition())};
}

void World::set_insertion(const std::string& held, const std::string& other, Vec2d axis) {
  Impl& w = *impl_;
  if (w.drag) w.world.DestroyJoint(w.drag);
  w.drag = nullptr;
  w.drag_held = held;
  w.drag_other = other;
  w.drag_axis = axis;
}

double World::overlap_area(const std::string& id1, const std::string& id2) const {
  return impl_->overlap(impl_->obj(id1), impl_->obj(id2)).first;
}

void World::step() {
  Impl& w = *impl_;
  // The insertion: while `held` overlaps `other`, a prismatic joint between them
  // along the slide (a pen in a cap slides along the cap, it neither turns in it
  // nor moves sideways), its motor at zero speed with maximum force
  // insert_friction*grip_force: the Coulomb resistance of the insertion, the
  // push the support must take. Created when the overlap begins (area > 0.001
  // mm^2), gone when it ends.
  if (!w.drag_held.empty()) {
    const auto& h = w.obj(w.drag_held);
    const auto& o = w.obj(w.drag_other);
    const auto [area, c] = w.overlap(h, o);
    if (area > 1e-3 && !w.drag) {
      b2PrismaticJointDef jd;
      jd.Initialize(o.body, h.body, to_b2(c), b2Vec2(static_cast<float>(w.drag_axis.x), static_cast<float>(w.drag_axis.y)));
      jd.collideConnected = false;
      jd.enableMotor = true;
      jd.motorSpeed = 0.0f;
      jd.maxMotorForce = static_cast<float>(w.mat.insert_friction * w.mat.grip_force * kUnitPerN);
      w.drag = static_cast<b2PrismaticJoint*>(w.world.CreateJoint(&jd));
    } else if (area <= 1e-3 && w.drag) {
      w.world.DestroyJoint(w.drag);
      w.drag = nullptr;
    }
  }
  w.world.Step(w.dt, kVelocityIterations, kPositionIterations);
  ++w.steps;
}

double World::time() const { return static_cast<double>(impl_->steps) * impl_->dt; }
long long World::steps() const { return impl_->steps; }
std::vector<std::string> World::object_ids() const { return impl_->order; }

}  // namespace jig::physics
