// 3-contact candidate enumeration: the indexed enumerator against the
// all-triples reference on thousands of seeded random and real cases, the
// candidate conditions checked independently, and bad scenes.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "helpers.hpp"
#include "jig/core/error.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/grasp/enumerate.hpp"

namespace jig::grasp {
namespace {

using test::pair_scene;
using test::rect;
using test::shared_datasets;

double perimeter(const std::vector<Vec2d>& p) {
  double l = 0;
  for (std::size_t i = 0; i < p.size(); ++i) l += (p[(i + 1) % p.size()] - p[i]).norm();
  return l;
}

// Indexed == brute for both roles; returns the number of candidates.
std::size_t expect_same_sets(const GraspProblem& g, const std::string& what) {
  std::size_t total = 0;
  for (const Role role : kRoles) {
    const auto fast = g.candidates(role);
    const auto ref = g.candidates_brute(role);
    EXPECT_EQ(fast.size(), ref.size()) << what << " role " << role_index(role);
    EXPECT_TRUE(fast == ref) << what << " role " << role_index(role);
    total += fast.size();
  }
  return total;
}

// Double-precision re-check of the candidate conditions (independent of the
// exact code paths): opening, disks clear of both polygons, support on hull.
double dist_to_polygon(Vec2d c, const std::vector<Vec2d>& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2d a = p[i], b = p[(i + 1) % p.size()];
    const Vec2d ab = b - a;
    const double t = std::clamp((c - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
    best = std::min(best, (c - (a + ab * t)).norm());
  }
  return best;
}
bool inside(Vec2d c, const std::vector<Vec2d>& p) {
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    if ((p[i].y > c.y) != (p[j].y > c.y) && c.x < (p[j].x - p[i].x) * (c.y - p[i].y) / (p[j].y - p[i].y) + p[i].x) in = !in;
  return in;
}

void recheck(const GraspProblem& g, Role role, const std::vector<Triple>& cand) {
  const Scene& s = g.scene();
  const double r = s.gripper.finger_radius;
  const auto held = g.polygon(GraspProblem::held_object(role));
  const auto other = g.polygon(GraspProblem::supported_object(role));
  for (std::size_t k = 0; k < cand.size(); k += std::max<std::size_t>(1, cand.size() / 200)) {
    const Grasp3 gr = g.grasp(role, cand[k]);
    const Vec2d c1 = gr.p[0] - gr.n[0] * r, c2 = gr.p[1] - gr.n[1] * r;
    const double open = (c1 - c2).norm();
    EXPECT_GE(open, s.gripper.min_opening - 1e-5);
    EXPECT_LE(open, s.gripper.max_opening + 1e-5);
    for (const Vec2d c : {c1, c2}) {
      for (const auto* poly : {&held, &other}) {
        EXPECT_GE(dist_to_polygon(c, *poly), r - 1e-5);
        if (r > 1e-5) {
          EXPECT_FALSE(inside(c, *poly));
        }
      }
    }
    // Nguyen in double (the fingers' segment inside both cones, with margin).
    const Vec2d d = gr.p[1] - gr.p[0];
    const double mu = s.gripper.friction;
    EXPECT_LE(std::abs(gr.n[0].cross(d)), mu * gr.n[0].dot(d) + 1e-9);
    EXPECT_LE(std::abs(gr.n[1].cross(d)), -mu * gr.n[1].dot(d) + 1e-9);
    EXPECT_TRUE(g.support_reachable(GraspProblem::supported_object(role), cand[k].s));
    // Condition 5: the support line at s (tangent, normal n3) leaves both finger disks inside.
    for (const Vec2d c : {c1, c2}) EXPECT_GE(gr.n[2].dot(c - gr.p[2]), r - 1e-5);
  }
}

GraspOptions sampling_for(const Scene& s, int n_target, bool midpoints) {
  const double per = std::max(perimeter(s.objects[0].polygon), perimeter(s.objects[1].polygon));
  GraspOptions o;
  o.sampling.spacing = per / n_target;
  o.sampling.edge_midpoints = midpoints;
  return o;
}

void random_gripper(Scene& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  s.gripper.max_opening = 10 + 60 * u(rng);
  s.gripper.min_opening = u(rng) < 0.5 ? 0.0 : 10 * u(rng);
  s.gripper.finger_radius = u(rng) < 0.1 ? 0.0 : 5 * u(rng);
  s.gripper.friction = u(rng) < 0.05 ? 0.0 : (u(rng) < 0.1 ? 0.5 : u(rng));
  s.support_friction = 0.8 * u(rng);
}

TEST(GraspEnumerate, PenAndCapScene) {
  // Demo-like: a 50 x 12 cap open... (a rectangle) and a 130 x 10 pen whose tip sits in it.
  Scene s = pair_scene(rect(40, 60, 90, 72), rect(120, 100, 250, 110), {-40, -39, 0});
  GraspOptions o;
  o.sampling.spacing = 2.0;
  const GraspProblem g = GraspProblem::from_scene(s, o);
  const std::size_t n = expect_same_sets(g, "pen/cap");
  EXPECT_GT(n, 0u);
  // Role 1 (fingers on the pen, support on the cap): the cap's outer end x = 40 is on
  // the hull, its top y = 72 too; the pen's part inside the cap gets no fingers.
  for (std::size_t i = 0; i < g.samples(1).size(); ++i) {
    const Vec2d p = g.samples(1)[i].point;
    if (p.x < 90 - 1e-9) {
      EXPECT_FALSE(g.finger_free(1, i)) << p.x;
    }
  }
  std::size_t closed = 0;
  for (const Role role : kRoles) {
    const auto c = g.candidates(role);
    recheck(g, role, c);
    for (const Triple& t : c) closed += g.force_closed(role, t);
  }
  EXPECT_GT(closed, 0u);
}

TEST(GraspEnumerate, IndexedEqualsBruteOnRandomPolygons) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  const int n_cases = test::cases(2000);
  std::size_t total = 0, nonempty = 0, rejected = 0, free_total = 0, free_compared = 0;
  for (int k = 0; k < n_cases; ++k) {
    StarPolygonOptions oa, ob;
    oa.radius = 10 + 30 * u(rng);
    ob.radius = 10 + 30 * u(rng);
    oa.jitter = ob.jitter = 0.4 * u(rng);
    if (k % 4 == 1) oa.grid = ob.grid = 1.0;  // snapped: exact antipodal and collinear edges
    ob.center = {100, 50};
    const int va = 3 + static_cast<int>(u(rng) * 10), vb = 3 + static_cast<int>(u(rng) * 10);
    auto a = random_star_polygon(rng, va, oa);
    auto b = random_star_polygon(rng, vb, ob);
    const double ang = 2 * std::numbers::pi * u(rng), dist = (oa.radius + ob.radius) * (0.3 + 0.9 * u(rng));
    // b's centre goes near a's centre; theta a multiple of 90 deg on snapped cases.
    const double th = (k % 4 == 1) ? std::numbers::pi / 2 * std::floor(4 * u(rng)) : 2 * std::numbers::pi * u(rng);
    const Pose2d rot{0, 0, th};
    const Vec2d cb = rot.apply(ob.center);
    Vec2d t{dist * std::cos(ang) - cb.x, dist * std::sin(ang) - cb.y};
    if (k % 4 == 1) t = {std::round(t.x), std::round(t.y)};
    Scene s = pair_scene(a, b, {t.x, t.y, th}, u(rng) < 0.8);
    random_gripper(s, rng);
    const int n_target = 10 + static_cast<int>(u(rng) * 30);
    try {
      GraspOptions go = sampling_for(s, n_target, u(rng) < 0.7);
      const GraspProblem g = GraspProblem::from_scene(s, go);
      if (k % 16 == 0) {  // the edge grid's finger-free tests against every-edge ones
        go.unindexed_free_test = true;
        const GraspProblem ref = GraspProblem::from_scene(s, go);
        for (int o = 0; o < 2; ++o) {
          ASSERT_EQ(g.samples(o).size(), ref.samples(o).size());
          for (std::size_t i = 0; i < g.samples(o).size(); ++i) {
            // The lazy kernel's doubles of a sample can differ in the last bit
            // between the two runs (exact evaluations refine approximations):
            // the same disk only when the sample's doubles are the same.
            const ContactSample &x = g.samples(o)[i], &y = ref.samples(o)[i];
            ++free_total;
            if (x.point.x != y.point.x || x.point.y != y.point.y || x.normal_in.x != y.normal_in.x ||
                x.normal_in.y != y.normal_in.y)
              continue;
            ++free_compared;
            ASSERT_EQ(g.finger_free(o, i), ref.finger_free(o, i)) << "case " << k << " object " << o << " sample " << i;
            // Hull reachability (per polygon edge, hull end points by index)
            // and the closure of pairs (exact normals straight from the
            // rotation) against the code as it was.
            ASSERT_EQ(g.support_reachable(o, i), ref.support_reachable(o, i)) << "case " << k << " sample " << i;
            for (std::size_t j = i + 1; j < std::min(g.samples(o).size(), i + 8); ++j)
              ASSERT_EQ(g.finger_pair_ok(o, i, j), ref.finger_pair_ok(o, i, j)) << "case " << k << " pair " << i << " " << j;
          }
        }
      }
      const std::size_t n = expect_same_sets(g, "random case " + std::to_string(k));
      if (::testing::Test::HasFailure()) FAIL() << "first failing case " << k;
      total += n;
      nonempty += n > 0;
      if (k % 50 == 0)
        for (const Role role : kRoles) recheck(g, role, g.candidates(role));
    } catch (const InputError& e) {
      ASSERT_FALSE(s.goal.overlap) << e.what();
      EXPECT_NE(std::string(e.what()).find("cannot be assembled"), std::string::npos) << e.what();
      ++rejected;
    }
  }
  EXPECT_GT(nonempty, static_cast<std::size_t>(n_cases) / 4) << "too few cases with candidates to mean anything";
  EXPECT_GT(rejected, 0u);
  EXPECT_GT(free_compared, free_total / 2) << free_compared << " of " << free_total;
  std::printf("[ info ] %zu of %zu finger-free tests compared with the unindexed ones\n", free_compared, free_total);
  std::printf("[ info ] %d random cases, %zu with candidates, %zu candidates, %zu not assemblable\n", n_cases, nonempty,
              total, rejected);
}

// Many support lines: near-convex outlines with many vertices put most
// samples on the pair's hull, so the per-finger bit rows of candidates() span
// several 64-bit words (word boundaries, the last partial word); finger radii
// from tiny to larger than the outlines' features, friction 0 to large. Some
// outputs are large enough for the huge-page advice (>= 8 MiB).
TEST(GraspEnumerate, IndexedEqualsBruteWithManySupportLines) {
  std::mt19937_64 rng(4096);
  std::uniform_real_distribution<double> u(0, 1);
  const int n_cases = test::cases(60);
  std::size_t total = 0, nonempty = 0, multiword = 0, big = 0, ran = 0;
  for (int k = 0; k < n_cases; ++k) {
    StarPolygonOptions oa, ob;
    oa.radius = 15 + 25 * u(rng);
    ob.radius = 15 + 25 * u(rng);
    oa.jitter = ob.jitter = k % 3 == 0 ? 0.0 : 0.08 * u(rng);
    oa.smooth = ob.smooth = k % 2 == 0;
    ob.center = {100, 50};
    const int va = 16 + static_cast<int>(u(rng) * 180), vb = 16 + static_cast<int>(u(rng) * 180);
    auto a = random_star_polygon(rng, va, oa);
    auto b = random_star_polygon(rng, vb, ob);
    const double ang = 2 * std::numbers::pi * u(rng), dist = (oa.radius + ob.radius) * (0.9 + 0.4 * u(rng));
    const double th = 2 * std::numbers::pi * u(rng);
    const Vec2d cb = Pose2d{0, 0, th}.apply(ob.center);
    Scene s = pair_scene(a, b, {dist * std::cos(ang) - cb.x, dist * std::sin(ang) - cb.y, th}, true);
    random_gripper(s, rng);
    const double rr = u(rng);
    s.gripper.finger_radius = rr < 0.2 ? 1e-3 * u(rng) : (rr < 0.35 ? 10 + 20 * u(rng) : 3 * u(rng));
    const double rf = u(rng);
    s.gripper.friction = rf < 0.1 ? 0.0 : (rf < 0.3 ? 2 + 8 * u(rng) : s.gripper.friction);
    s.gripper.max_opening = 30 + 100 * u(rng);
    const int n_target = k % 20 == 0 ? 200 + static_cast<int>(u(rng) * 60) : 40 + static_cast<int>(u(rng) * 110);
    const GraspProblem g = GraspProblem::from_scene(s, sampling_for(s, n_target, u(rng) < 0.5));
    std::size_t reach_most = 0;
    for (int o = 0; o < 2; ++o) {
      std::size_t r = 0;
      for (std::size_t i = 0; i < g.samples(o).size(); ++i) r += g.support_reachable(o, i);
      reach_most = std::max(reach_most, r);
    }
    multiword += reach_most > 64;
    const std::size_t n = expect_same_sets(g, "many-lines case " + std::to_string(k));
    if (::testing::Test::HasFailure()) FAIL() << "first failing case " << k;
    ++ran;
    total += n;
    nonempty += n > 0;
    big += n * sizeof(Triple) >= 2 * (std::size_t{8} << 20);  // both roles: at least one over 8 MiB
    if (k % 20 == 0)
      for (const Role role : kRoles) recheck(g, role, g.candidates(role));
  }
  EXPECT_GT(nonempty, ran / 2);
  EXPECT_GT(multiword, ran / 4) << "too few cases with more than one word of support bits";
  if (n_cases >= 60) {
    EXPECT_GT(big, 0u) << "no case large enough for the huge-page path";
  }
  std::printf("[ info ] %zu many-line cases, %zu with candidates, %zu with > 64 reachable supports, %zu large, %zu "
              "candidates\n",
              ran, nonempty, multiword, big, total);
}

// Real outlines: ESICUP parts and MPEG-7 silhouettes, scaled to 40-80 mm, paired.
std::vector<std::vector<Vec2d>> real_outlines(std::size_t max_count) {
  std::vector<std::vector<Vec2d>> out;
  const auto dir = shared_datasets();
  auto normalise = [](std::vector<Vec2d> p, double size) {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (Vec2d v : p) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    const double s = size / std::max(x1 - x0, y1 - y0);
    for (Vec2d& v : p) v = {(v.x - x0) * s, (v.y - y0) * s};
    return p;
  };
  std::size_t i = 0;
  for (const char* f : {"albano", "blaz1", "dagli", "fu", "jakobs1", "jakobs2", "mao", "marques", "shapes0", "shirts",
                        "swim", "trousers"}) {
    const auto path = dir / "esicup" / (std::string(f) + ".json");
    if (!std::filesystem::exists(path)) continue;
    for (const Outline& o : read_esicup(path)) out.push_back(normalise(o.points, 40 + 40 * ((i++ % 5) / 4.0)));
  }
  for (const char* c : {"Bone", "apple", "bat", "bottle", "cup", "fork", "hammer", "key", "pencil", "spoon", "watch",
                        "shoe", "heart", "fish", "car"}) {
    for (int k = 1; k <= 3; ++k) {
      const auto path = dir / "mpeg7" / (std::string(c) + "-" + std::to_string(k) + ".txt");
      if (std::filesystem::exists(path)) out.push_back(normalise(read_mpeg7(path).points, 40 + 40 * ((i++ % 5) / 4.0)));
    }
  }
  if (out.size() > max_count) out.resize(max_count);
  return out;
}

TEST(GraspEnumerate, IndexedEqualsBruteOnRealOutlines) {
  if (!std::filesystem::exists(shared_datasets() / "esicup") || !std::filesystem::exists(shared_datasets() / "mpeg7"))
    GTEST_SKIP() << "real datasets not found at " << shared_datasets() << " (../shared/datasets): skipped";
  const auto outlines = real_outlines(400);
  ASSERT_GT(outlines.size(), 50u);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0, 1);
  const int n_cases = test::cases(1000);
  std::size_t total = 0, nonempty = 0, ran = 0;
  for (int k = 0; k < n_cases; ++k) {
    const auto& a = outlines[rng() % outlines.size()];
    const auto& b = outlines[rng() % outlines.size()];
    const double th = 2 * std::numbers::pi * u(rng);
    Scene s = pair_scene(a, b, {0, 0, 0}, true);
    // Put b's bbox centre near a's bbox centre, offset.
    const Pose2d rot{0, 0, th};
    const Vec2d cb = rot.apply({20, 20});
    const double ang = 2 * std::numbers::pi * u(rng), dist = 20 + 40 * u(rng);
    s.goal.relative = Pose2d{20 + dist * std::cos(ang) - cb.x, 20 + dist * std::sin(ang) - cb.y, th};
    random_gripper(s, rng);
    try {
      const bool many = a.size() > 40 || b.size() > 40;
      const GraspProblem g = GraspProblem::from_scene(s, sampling_for(s, 15 + static_cast<int>(u(rng) * 25), !many));
      const std::size_t n = expect_same_sets(g, "real case " + std::to_string(k));
      if (::testing::Test::HasFailure()) FAIL() << "first failing case " << k;
      total += n;
      nonempty += n > 0;
      ++ran;
      if (k % 50 == 0)
        for (const Role role : kRoles) recheck(g, role, g.candidates(role));
    } catch (const InvalidPolygon&) {
      // an outline that is not simple as given: skipped (counted below)
    }
  }
  EXPECT_GT(ran, static_cast<std::size_t>(n_cases) * 8 / 10);
  EXPECT_GT(nonempty, ran / 4);
  std::printf("[ info ] %zu real cases run (%zu outlines), %zu with candidates, %zu candidates\n", ran, outlines.size(),
              nonempty, total);
}

TEST(GraspEnumerate, SampledBruteMatchesTheIndexRestrictedToThoseSupports) {
  Scene s = pair_scene(rect(0, 0, 60, 10), rect(0, 0, 30, 14), {50, -2, 0});
  const GraspProblem g = GraspProblem::from_scene(s, GraspOptions{{1.0, true, 0.0}});
  for (const Role role : kRoles) {
    const auto all = g.candidates(role);
    std::vector<std::uint32_t> subset;
    for (std::uint32_t k = 0; k < g.samples(GraspProblem::supported_object(role)).size(); k += 3) subset.push_back(k);
    std::vector<Triple> expect;
    for (const Triple& t : all)
      if (t.s % 3 == 0) expect.push_back(t);
    EXPECT_EQ(g.candidates_brute(role, subset), expect);
    EXPECT_FALSE(expect.empty());
  }
}

TEST(GraspEnumerate, FrictionlessFingersGiveNoCandidates) {
  Scene s = pair_scene(rect(0, 0, 60, 10), rect(0, 0, 30, 14), {50, -2, 0});
  s.gripper.friction = 0.0;
  const GraspProblem g = GraspProblem::from_scene(s, GraspOptions{{1.0, true, 0.0}});
  EXPECT_TRUE(g.candidates(Role::fingers_on_a).empty());
  EXPECT_TRUE(g.candidates(Role::fingers_on_b).empty());
}

TEST(GraspEnumerate, UnassemblablePairIsAClearError) {
  Scene s = pair_scene(rect(0, 0, 60, 10), rect(0, 0, 30, 14), {50, -2, 0}, /*overlap=*/false);
  const std::string msg = test::error_of<InputError>([&] { (void)GraspProblem::from_scene(s); });
  EXPECT_NE(msg.find("\"a\" and \"b\" overlap by 100 mm^2 once assembled"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot be assembled"), std::string::npos) << msg;
  // Touching only (b flush against a's end): allowed.
  s.goal.relative = Pose2d{60, -2, 0};
  EXPECT_NO_THROW((void)GraspProblem::from_scene(s));
  // Overlap within the spec's 1e-6 mm^2 (a goal written in doubles): allowed;
  // just above it: the error, with the area.
  s.goal.relative = Pose2d{60 - 1e-9, -2, 0};  // 1e-9 x 10 mm = 1e-8 mm^2
  EXPECT_NO_THROW((void)GraspProblem::from_scene(s));
  s.goal.relative = Pose2d{60 - 1e-6, -2, 0};  // 1e-5 mm^2
  const std::string msg2 = test::error_of<InputError>([&] { (void)GraspProblem::from_scene(s); });
  EXPECT_NE(msg2.find("overlap by "), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("e-0"), std::string::npos) << msg2;  // about 1e-05 mm^2
}

TEST(GraspEnumerate, UnknownIdsAreAClearError) {
  Scene s = pair_scene(rect(0, 0, 60, 10), rect(0, 0, 30, 14), {50, -2, 0});
  s.goal.b = "lid";
  std::string msg = test::error_of<InputError>([&] { (void)GraspProblem::from_scene(s); });
  EXPECT_NE(msg.find("goal.b: \"lid\" is not an object of the scene"), std::string::npos) << msg;
  s.goal.b = "wall";
  msg = test::error_of<InputError>([&] { (void)GraspProblem::from_scene(s); });
  EXPECT_NE(msg.find("goal.b: \"wall\" is not an object"), std::string::npos) << msg;
  s.goal.b = "b";
  GraspOptions o;
  o.sampling.spacing = 0;
  msg = test::error_of<InputError>([&] { (void)GraspProblem::from_scene(s, o); });
  EXPECT_NE(msg.find("spacing 0 mm: must be a finite number >= 0.01 mm (kMinSampleSpacing)"), std::string::npos) << msg;
  // The named limits: a spacing below kMinSampleSpacing, more samples than kMaxSamplesPerObject.
  o.sampling.spacing = 1e-9;
  msg = test::error_of<InputError>([&] { (void)GraspProblem::from_scene(s, o); });
  EXPECT_NE(msg.find("spacing 1e-09 mm"), std::string::npos) << msg;
  o.sampling.spacing = kMinSampleSpacing;  // 140 mm of outline: 14000 samples, within the limit
  o.samples_per_object = kMaxSamplesPerObject + 1;
  msg = test::error_of<InputError>([&] { (void)GraspProblem::from_scene(s, o); });
  EXPECT_NE(msg.find(fmt::format("samples per object {}: more than {}", kMaxSamplesPerObject + 1, kMaxSamplesPerObject)),
            std::string::npos)
      << msg;
}

}  // namespace
}  // namespace jig::grasp
