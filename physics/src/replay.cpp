// The replay of a plan: each move as the arm does it (pick with the fingers
// closing, carry lifted, lower at `pre`, slide to `to` quasi-statically,
// release, settle), and the verdict with the failure named.
#include "jig/physics/replay.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"
#include "world.hpp"

namespace jig::physics {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPoseTolMm = 1.0;     // issue: within 1 mm
constexpr double kPoseTolRad = kDeg;   // and 1 degree
constexpr double kBystanderMm = 0.5;   // no other body moved more than 0.5 mm
constexpr double kBackOffForceN = 0.1; // [N] the motor force that backs the open fingers off

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// Pose of the palm for fingers at c1, c2 (world): at their midpoint, x along c2 - c1.
Pose2d palm_for(Vec2d c1, Vec2d c2) {
  const Vec2d mid = (c1 + c2) * 0.5, d = c2 - c1;
  return {mid.x, mid.y, d.norm() > 0 ? std::atan2(d.y, d.x) : 0.0};
}

// Largest displacement of a body's vertices between two placements [mm].
double max_displacement(const std::vector<Vec2d>& polygon, const Pose2d& p, const Pose2d& q) {
  double m = 0.0;
  for (const Vec2d& v : polygon) m = std::max(m, (p.apply(v) - q.apply(v)).norm());
  return m;
}

// Outward unit normal of a CCW polygon at boundary point c (spec section 4: the
// nearest edge's normal; within 1e-6 mm of a vertex the normalised sum of the two).
Vec2d outward_normal(const std::vector<Vec2d>& poly, Vec2d c) {
  const std::size_t n = poly.size();
  auto edge_normal = [&](std::size_t i) {
    const Vec2d e = poly[(i + 1) % n] - poly[i];
    return unit(Vec2d{e.y, -e.x});
  };
  for (std::size_t i = 0; i < n; ++i)
    if ((poly[i] - c).norm() <= 1e-6) return unit(edge_normal((i + n - 1) % n) + edge_normal(i));
  std::size_t best = 0;
  double best_d = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d a = poly[i], e = poly[(i + 1) % n] - a;
    const double t = std::clamp((c - a).dot(e) / e.dot(e), 0.0, 1.0);
    const double d = (a + e * t - c).norm();
    if (d < best_d) best_d = d, best = i;
  }
  return edge_normal(best);
}

// splitmix64: a seeded stream that is the same on every platform (std:: distributions are not).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace

const char* to_string(Failure f) {
  switch (f) {
    case Failure::none: return "assembled";
    case Failure::dropped_in_carry: return "dropped in the carry";
    case Failure::jammed_short: return "jammed short";
    case Failure::slipped_in_fingers: return "held object slipped in the fingers";
    case Failure::moved_on_release: return "moved on release";
    case Failure::supported_pushed_off: return "supported object pushed off the support";
    case Failure::supported_rotated_off: return "supported object rotated off the support";
    case Failure::bystander_pushed: return "bystander pushed";
    case Failure::not_assembled: return "not assembled";
  }
  return "?";
}

const char* key(Failure f) {
  switch (f) {
    case Failure::none: return "none";
    case Failure::dropped_in_carry: return "dropped_in_carry";
    case Failure::jammed_short: return "jammed_short";
    case Failure::slipped_in_fingers: return "slipped_in_fingers";
    case Failure::moved_on_release: return "moved_on_release";
    case Failure::supported_pushed_off: return "supported_pushed_off";
    case Failure::supported_rotated_off: return "supported_rotated_off";
    case Failure::bystander_pushed: return "bystander_pushed";
    case Failure::not_assembled: return "not_assembled";
  }
  return "?";
}

Params parse_params(const std::string& scene_text, const std::string& source, std::vector<std::string>* warnings) {
  const json::Json root = json::parse(scene_text, source);
  Params p;
  const json::Field top(root, source);
  if (!root.is_object() || !top.has("physics")) return p;
  const json::Field f = top["physics"];
  f.require_object();
  if (f.has("table_friction")) p.table_friction = f["table_friction"].nonnegative_number();
  if (f.has("grip_force")) p.grip_force = f["grip_force"].positive_number();
  if (f.has("density")) p.density = f["density"].positive_number();
  if (f.has("object_friction")) p.object_friction = f["object_friction"].nonnegative_number();
  if (f.has("insert_friction")) p.insert_friction = f["insert_friction"].nonnegative_number();
  if (warnings)
    f.warn_unknown({"table_friction", "grip_force", "density", "object_friction", "insert_friction"}, *warnings);
  return p;
}

Params read_params(const std::filesystem::path& scene_path, std::vector<std::string>* warnings) {
  return parse_params(read_file(scene_path), display_name(scene_path), warnings);
}

Perturbation draw_perturbation(const Scene& scene, const NoiseModel& noise, std::uint64_t seed) {
  Rng rng{seed * 0x2545f4914f6cdd1dULL + 1};
  Perturbation p;
  for (const Body& o : scene.objects) {
    const double dx = rng.uniform(-noise.pose_mm, noise.pose_mm);
    const double dy = rng.uniform(-noise.pose_mm, noise.pose_mm);
    const double dt = rng.uniform(-noise.pose_rad, noise.pose_rad);
    p.start[o.id] = {dx, dy, dt};
  }
  p.table_friction = rng.uniform(1 - noise.friction, 1 + noise.friction);
  p.finger_friction = rng.uniform(1 - noise.friction, 1 + noise.friction);
  p.support_friction = rng.uniform(1 - noise.friction, 1 + noise.friction);
  p.object_friction = rng.uniform(1 - noise.friction, 1 + noise.friction);
  p.grip_force = rng.uniform(1 - noise.grip, 1 + noise.grip);
  return p;
}

ReplayResult replay(const Scene& scene, const Plan& plan, const Params& params, const ReplayOptions& opt,
                    const Perturbation& perturbation) {
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    bool found = false;
    for (const Body& b : scene.objects) found = found || b.id == plan.moves[i].object;
    if (!found) throw InputError(fmt::format("moves[{}].object: \"{}\" is not an object of the scene", i, plan.moves[i].object));
  }
  ReplayResult r;
  if (!plan.solved) {
    r.failure = Failure::not_assembled;
    r.reason = "not assembled: the plan is infeasible (no moves)";
    return r;
  }
  const Material mat = material_of(scene, params, perturbation);
  std::optional<std::array<std::string, 2>> no_collide;
  if (scene.goal.overlap) no_collide = std::array<std::string, 2>{scene.goal.a, scene.goal.b};
  World world(scene, mat, opt.step, no_collide);
  // E[id]: the start offset as a placement (the scene's start is the identity).
  // The plan is open loop: the fingers go to the plan's table points, so an
  // object that starts at E (and that the grip does not move) ends, if the
  // physics adds nothing, at its planned pose composed with E. The final
  // verdict also accepts that (ReplayOptions::final_reference): a start (perception)
  // error that the plan carries rigidly to the end is not a physical failure;
  // what the contacts, frictions and forces add to it is.
  std::map<std::string, Pose2d> E;
  for (const auto& [id, d] : perturbation.start) {
    if (!world.has(id)) continue;
    const Vec2d c = world.centroid(id);
    const Vec2d t = c + Vec2d{d.tx, d.ty} - Pose2d{0, 0, d.theta}.apply(c);
    E[id] = {t.x, t.y, d.theta};
    world.set_pose(id, E[id]);
  }
  auto offset = [&](const std::string& id) { const auto it = E.find(id); return it == E.end() ? Pose2d{} : it->second; };
  const auto ids = world.object_ids();
  auto snapshot = [&](const std::string& label) {
    if (!opt.record_frames) return;
    Frame f;
    f.label = label;
    for (const auto& id : ids) f.poses[id] = world.pose(id);
    f.fingers = world.finger_centres();
    r.frames.push_back(std::move(f));
  };
  auto run = [&](double seconds) {
    const long long n = std::llround(seconds / opt.step);
    for (long long k = 0; k < n; ++k) world.step();
  };
  // Motor force limit from f0 to f1 [N] linearly over `seconds`, a step each.
  auto ramp_grip = [&](double f0, double f1, double seconds) {
    const long long n = std::max<long long>(1, std::llround(seconds / opt.step));
    for (long long s = 0; s < n; ++s) {
      // Clamped at 0: ((f1 - f0) * n) / n may round past -f0 on the last step of a
      // ramp down (by ~1e-15 N, caught by the world's force >= 0 assertion).
      world.set_grip_force(std::max(0.0, f0 + (f1 - f0) * static_cast<double>(s + 1) / static_cast<double>(n)));
      world.step();
    }
  };
  auto polygon_of = [&](const std::string& id) -> const std::vector<Vec2d>& { return scene.find(id)->polygon; };
  // A move event (see below).
  struct Event {
    Failure failure;
    int move;
    std::string reason;
  };
  std::vector<Event> events;
  auto finish = [&](Failure f, int move, std::string reason) {
    r.success = f == Failure::none;
    r.failure = f;
    r.move = move;
    r.reason = std::move(reason);
    for (const auto& id : ids) r.final_poses[id] = world.pose(id);
    r.steps = world.steps();
    for (const Event& e : events) r.events.push_back(e.reason);
    snapshot(r.success ? "assembled" : std::string(to_string(f)));
    return r;
  };
  // Events within a move (slipped in the fingers, moved on release, the
  // supported object pushed or turned in an insert): the issue's
  // verdict is the end state, so an event fails the replay only when the end
  // state does, and then names the failure (the first event); with
  // options.move_checks the first event fails it at once.
  const auto event = [&](Failure f, int move, std::string reason) {
    events.push_back({f, move, std::move(reason)});
    return opt.move_checks;
  };
  // The first event fails the replay at once (move_checks).
  const auto fail_at_first_event = [&] {
    const Event first = events.front();
    return finish(first.failure, first.move, first.reason);
  };
  // The end state failed (`end`: what failed): named by the first event if there was one.
  const auto fail = [&](Failure f, int move, const std::string& end) {
    if (events.empty()) return finish(f, move, end);
    const Event first = events.front();
    return finish(first.failure, first.move, fmt::format("{}; at the end: {}", first.reason, end));
  };
  snapshot("start");

  for (std::size_t mi = 0; mi < plan.moves.size(); ++mi) {
    const Move& m = plan.moves[mi];
    const int k = static_cast<int>(mi);
    const std::string& O = m.object;
    std::string supported;  // the other goal object, in an insert
    if (m.role == MoveRole::insert) supported = O == scene.goal.a ? scene.goal.b : scene.goal.a;
    std::map<std::string, Pose2d> before;
    for (const auto& id : ids) before[id] = world.pose(id);

    // Pick: the palm where the plan puts the fingers; they close on O as it lies.
    const Pose2d X_W_palm_pick = palm_for(m.fingers[0], m.fingers[1]);
    const Pose2d X_O_palm = m.from.inverse().compose(X_W_palm_pick);
    const std::vector<Vec2d>& poly = polygon_of(O);
    const Pose2d R{0, 0, m.from.theta};
    world.add_gripper(m.fingers[0], m.fingers[1], R.apply(outward_normal(poly, m.from.inverse().apply(m.fingers[0]))),
                      R.apply(outward_normal(poly, m.from.inverse().apply(m.fingers[1]))), scene.gripper.finger_radius,
                      opt.finger_gap);
    // A quasi-static squeeze: the motor force ramps from 0 to grip_force over
    // close_time, then holds (a step to full force is an impact that turns the
    // object by tenths of a degree: the model's, not the grasp's).
    world.set_closing_speed(opt.close_speed);
    ramp_grip(0.0, mat.grip_force, opt.close_time);
    run(opt.hold_time);
    snapshot(fmt::format("{} grasp {}", k + 1, O));
    const double weight_n = world.mass(O) * 1e-3 * kGravity;
    const double hold_n = 2.0 * mat.finger_friction * mat.grip_force;
    if (hold_n < weight_n)
      return finish(Failure::dropped_in_carry, k,
                    fmt::format("move {} ({}): dropped in the carry: 2*mu*F = {:.3g} N < m*g = {:.3g} N", k + 1, O,
                                hold_n, weight_n));
    const Pose2d X_palm_O = world.palm().inverse().compose(world.pose(O));

    // Carry (lifted, collisions off: a teleport), lower at `pre`.
    world.carry_to(m.pre.compose(X_O_palm), O);
    snapshot(fmt::format("{} pre", k + 1));
    const Vec2d c_O = world.centroid(O);
    const Vec2d at_pre = world.pose(O).apply(c_O);
    if (m.role == MoveRole::insert && scene.goal.overlap) world.set_insertion(O, supported, m.direction);

    // Slide by distance along direction at slide_speed, ending exactly at `to`.
    const Vec2d dir = m.direction;
    if (m.distance > 0) {
      const long long n = std::max<long long>(1, std::llround(std::ceil(m.distance / (opt.slide_speed * opt.step))));
      const double v = m.distance / (static_cast<double>(n) * opt.step);
      world.set_palm_velocity(dir * v);
      for (long long s = 0; s < n; ++s) {
        world.step();
        if (opt.record_frames && s == n / 2) snapshot(fmt::format("{} slide", k + 1));
      }
    }
    // The arm stops and holds: the fingers' friction stops O (its inertia is
    // scaled up, world.cpp) before they let go.
    world.set_palm_velocity({0, 0});
    run(opt.hold_time);
    snapshot(fmt::format("{} to", k + 1));
    const Pose2d at_to = world.pose(O);
    const double progress = (at_to.apply(c_O) - at_pre).dot(dir);
    // A jam fails at once: O did not get where the move sends it (the plan was not carried out).
    if (m.distance - progress > kPoseTolMm)
      return finish(Failure::jammed_short, k,
                    fmt::format("move {} ({}, {}): {} {:.2f} mm short ({:.2f} of {:.2f} mm)", k + 1, O,
                                jig::to_string(m.role), m.role == MoveRole::insert ? "insert jammed" : "jammed",
                                m.distance - progress, progress, m.distance));
    const Pose2d slip = X_palm_O.inverse().compose(world.palm().inverse().compose(at_to));
    const double slip_mm = (slip.apply(c_O) - c_O).norm(), slip_rad = std::abs(wrap(slip.theta));
    if ((slip_mm > kPoseTolMm || slip_rad > kPoseTolRad) &&
        event(Failure::slipped_in_fingers, k,
              fmt::format("move {} ({}): held object slipped in the fingers by {:.2f} mm, {:.2f} degrees", k + 1, O,
                          slip_mm, slip_rad / kDeg)))
      return fail_at_first_event();

    // Release as a gripper does it slowly: the grip force ramps down to zero
    // over open_time, the fingers back off by release_gap at release_speed,
    // then the gripper lifts away (removed) and everything settles. Opening at
    // full force in one step let the solver's stored contact impulses (the
    // squeeze against the support) kick O by up to 3 degrees: a rigid body
    // keeps no elastic energy, so by statics O must not move on release
    // (Textbook.ReleasedBlockAgainstWallStays).
    ramp_grip(mat.grip_force, 0.0, opt.open_time);
    world.set_grip_force(kBackOffForceN);
    world.set_closing_speed(-opt.release_speed);
    run(opt.release_gap / opt.release_speed);
    world.remove_gripper();
    run(opt.settle_time);
    world.set_insertion("", "");
    snapshot(fmt::format("{} released", k + 1));

    const Pose2d after = world.pose(O);
    const double rel_mm = (after.apply(c_O) - at_to.apply(c_O)).norm(), rel_rad = std::abs(wrap(after.theta - at_to.theta));
    if ((rel_mm > kPoseTolMm || rel_rad > kPoseTolRad) &&
        event(Failure::moved_on_release, k,
              fmt::format("move {} ({}): moved on release by {:.2f} mm, {:.2f} degrees", k + 1, O, rel_mm,
                          rel_rad / kDeg)))
      return fail_at_first_event();
    if (!supported.empty()) {
      const Pose2d p = world.pose(supported), q = before[supported];
      const Vec2d c = world.centroid(supported);
      const double d_mm = (p.apply(c) - q.apply(c)).norm(), d_rad = std::abs(wrap(p.theta - q.theta));
      if (d_rad > kPoseTolRad) {
        if (event(Failure::supported_rotated_off, k,
                  fmt::format("move {} ({} into {}): supported object rotated off the support by {:.2f} degrees",
                              k + 1, O, supported, d_rad / kDeg)))
          return fail_at_first_event();
      } else if (d_mm > kPoseTolMm &&
                 event(Failure::supported_pushed_off, k,
                       fmt::format("move {} ({} into {}): supported object pushed off the support by {:.2f} mm", k + 1,
                                   O, supported, d_mm))) {
        return fail_at_first_event();
      }
    }
    for (const auto& id : ids) {
      if (id == O || id == supported) continue;
      const double d = max_displacement(polygon_of(id), world.pose(id), before[id]);
      if (d > kBystanderMm)
        return finish(Failure::bystander_pushed, k,
                      fmt::format("move {} ({}): bystander {} pushed by {:.2f} mm", k + 1, O, id, d));
    }
  }

  // Final: b relative to a, and the supported object where the plan leaves it,
  // each against the references options.final_reference names (the goal
  // itself, and/or the plan carried from the perturbed start).
  using Ref = ReplayOptions::FinalReference;
  const bool use_goal = opt.final_reference != Ref::carried, use_carried = opt.final_reference != Ref::goal;
  struct Error {
    double mm = 0.0, rad = 0.0;
    bool ok() const { return mm <= kPoseTolMm && rad <= kPoseTolRad; }
  };
  // Error of placement p against q for body `id` (its centroid's distance and the turn).
  const auto error = [&](const std::string& id, const Pose2d& p, const Pose2d& q) {
    const Vec2d c = world.centroid(id);
    return Error{(p.apply(c) - q.apply(c)).norm(), std::abs(wrap(p.theta - q.theta))};
  };
  // The error against the accepted references: the goal's when it passes, else the carried one's when it
  // passes, else the goal's (the carried one's when it is the only reference).
  const auto judged = [&](const Error& to_goal, const Error& to_carried) {
    if (use_goal && to_goal.ok()) return to_goal;
    if (use_carried && to_carried.ok()) return to_carried;
    return use_goal ? to_goal : to_carried;
  };
  // With both references the failure's figures are the goal's; the carried
  // one's follow (when there is a start offset: else the two are the same).
  const auto both = [&](const Error& to_carried) {
    if (opt.final_reference != Ref::goal_or_carried || E.empty()) return std::string();
    return fmt::format(" from the goal, {:.2f} mm, {:.2f} degrees from where the plan carries it", to_carried.mm,
                       to_carried.rad / kDeg);
  };
  const Pose2d Ta = world.pose(scene.goal.a), Tb = world.pose(scene.goal.b);
  const Pose2d rel = Ta.inverse().compose(Tb);
  const Pose2d G = goal_relative(scene);
  const Pose2d G_carried = offset(scene.goal.a).inverse().compose(G).compose(offset(scene.goal.b));
  const Error rel_goal = error(scene.goal.b, rel, G), rel_carried = error(scene.goal.b, rel, G_carried);
  const Error e = judged(rel_goal, rel_carried);
  if (!e.ok())
    return fail(Failure::not_assembled, -1,
                  fmt::format("not assembled: {} relative to {} off by {:.2f} mm, {:.2f} degrees{}", scene.goal.b,
                              scene.goal.a, e.mm, e.rad / kDeg, both(rel_carried)));
  std::string sup;
  for (const Move& m : plan.moves)
    if (m.role == MoveRole::insert) sup = m.object == scene.goal.a ? scene.goal.b : scene.goal.a;
  if (!sup.empty() && plan.final_poses.count(sup)) {
    const Pose2d p = world.pose(sup), planned = plan.final_poses.at(sup);
    const Error to_goal = error(sup, p, planned), to_carried = error(sup, p, planned.compose(offset(sup)));
    const Error d = judged(to_goal, to_carried);
    const std::string also = both(to_carried);
    if (d.rad > kPoseTolRad)
      return fail(Failure::supported_rotated_off, -1,
                    fmt::format("supported object {} rotated off its planned pose by {:.2f} degrees{}", sup,
                                d.rad / kDeg, also));
    if (d.mm > kPoseTolMm)
      return fail(Failure::supported_pushed_off, -1,
                    fmt::format("supported object {} {:.2f} mm off its planned pose{}", sup, d.mm, also));
  }
  return finish(Failure::none, -1, "assembled");
}

TrialsResult replay_trials(const Scene& scene, const Plan& plan, const Params& params, int trials, bool noise,
                           std::uint64_t seed, const ReplayOptions& options, const NoiseModel& model) {
  JIG_ASSERT(trials >= 1, "replay_trials: trials < 1");
  TrialsResult t;
  t.trials = trials;
  ReplayOptions o = options;
  o.record_frames = false;
  std::optional<ReplayResult> clean;
  for (int i = 0; i < trials; ++i) {
    ReplayResult r;
    if (noise) {
      r = replay(scene, plan, params, o, draw_perturbation(scene, model, seed + static_cast<std::uint64_t>(i)));
    } else {
      if (!clean) clean = replay(scene, plan, params, o);  // every unperturbed trial is the same
      r = *clean;
    }
    t.reasons.push_back(r.reason);
    if (r.success)
      ++t.successes;
    else
      ++t.failures[key(r.failure)];
  }
  t.success_rate = static_cast<double>(t.successes) / trials;
  return t;
}

bool passes_trials(const Scene& scene, const Plan& plan, const Params& params, int trials, double min_rate,
                   std::uint64_t seed, int* replays, const ReplayOptions& options, const NoiseModel& model) {
  JIG_ASSERT(trials >= 1, "passes_trials: trials < 1");
  ReplayOptions o = options;
  o.record_frames = false;
  // The verdict replay_trials' caller draws: successes / trials >= min_rate,
  // in the same double arithmetic, decided once every outcome of the trials
  // left gives the same answer.
  const auto rate_ok = [&](int successes) { return static_cast<double>(successes) / trials >= min_rate; };
  int successes = 0, run = 0;
  bool answer = rate_ok(0);
  for (int i = 0; i < trials; ++i) {
    if (rate_ok(successes)) {
      answer = true;  // reached already: more successes only keep it
      break;
    }
    if (!rate_ok(successes + (trials - i))) {
      answer = false;  // not reachable even if every trial left succeeds
      break;
    }
    ++run;
    if (replay(scene, plan, params, o, draw_perturbation(scene, model, seed + static_cast<std::uint64_t>(i))).success)
      ++successes;
    answer = rate_ok(successes);
  }
  if (replays) *replays = run;
  return answer;
}

}  // namespace jig::physics
