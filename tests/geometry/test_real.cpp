// Predicates on real outlines: ESICUP part outlines and MPEG-7 contours from
// ../shared/datasets (skipped with a message when the folder is absent).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "helpers.hpp"
#include "jig/geometry/contact.hpp"
#include "jig/core/error.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/geometry/transform.hpp"

namespace jig {
namespace {

std::filesystem::path datasets() { return shared_datasets_dir(JIG_SHARED_DATASETS); }

// Valid outlines, normalised to a ~60 mm size, from both datasets.
std::vector<std::pair<std::string, Polygon>> real_polygons(int& invalid) {
  std::vector<std::pair<std::string, Polygon>> out;
  invalid = 0;
  auto add = [&](Outline o) {
    try {
      Polygon p = Polygon::from_points(o.points, o.name);
      const CGAL::Bbox_2 b = p.bbox();
      const double size = std::max(b.xmax() - b.xmin(), b.ymax() - b.ymin());
      std::vector<Vec2d> pts;
      for (Vec2d v : p.to_doubles()) pts.push_back({(v.x - b.xmin()) * 60 / size, (v.y - b.ymin()) * 60 / size});
      out.emplace_back(o.name, Polygon::from_points(pts, o.name));
    } catch (const InvalidPolygon&) {
      ++invalid;
    }
  };
  for (const auto& e : std::filesystem::directory_iterator(datasets() / "esicup"))
    for (Outline& o : read_esicup(e.path())) add(std::move(o));
  int k = 0;
  for (const auto& e : std::filesystem::directory_iterator(datasets() / "mpeg7"))
    if (k++ % 7 == 0) add(read_mpeg7(e.path(), 1.0));
  return out;
}

class RealOutlines : public ::testing::Test {
 protected:
  void SetUp() override {
    if (datasets().empty()) GTEST_SKIP() << "../shared/datasets not found at " << JIG_SHARED_DATASETS;
  }
};

TEST_F(RealOutlines, MostAreValidSimplePolygons) {
  int invalid = 0;
  const auto polys = real_polygons(invalid);
  EXPECT_GT(polys.size(), 150u);
  EXPECT_LT(invalid, static_cast<int>(polys.size()) / 10) << invalid << " invalid outlines";
}

TEST_F(RealOutlines, PredicatesAgreeOnPairs) {
  int invalid = 0;
  const auto polys = real_polygons(invalid);
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> off(-70, 70), ang(-3.14, 3.14);
  int overlaps = 0;
  const int n = test::cases(400);
  for (int i = 0; i < n; ++i) {
    const auto& [na, a] = polys[rng() % polys.size()];
    const auto& [nb, b0] = polys[rng() % polys.size()];
    const Polygon b = Transform::from_pose({off(rng), off(rng), ang(rng)}).apply(b0);
    const bool fast = interiors_overlap(a, b);
    ASSERT_EQ(fast, interiors_overlap_brute(a, b)) << na << " vs " << nb;
    ASSERT_EQ(fast, interiors_overlap_boolean(a, b)) << na << " vs " << nb;
    overlaps += fast;
    // Slide b towards a's centre: fast and brute force agree exactly, and the
    // result touches.
    const CGAL::Bbox_2 ba = a.bbox(), bb = b.bbox();
    const Vector d(((ba.xmin() + ba.xmax()) - (bb.xmin() + bb.xmax())) / 2,
                   ((ba.ymin() + ba.ymax()) - (bb.ymin() + bb.ymax())) / 2);
    if (d == CGAL::NULL_VECTOR) continue;
    const std::vector<Polygon> obstacles{a};
    const ContactResult r = translate_until_contact(b, obstacles, d);
    const ContactResult rb = translate_until_contact_brute(b, obstacles, d);
    ASSERT_EQ(r.status, rb.status) << na << " vs " << nb;
    if (r.status == ContactStatus::contact) {
      ASSERT_EQ(r.t, rb.t) << na << " vs " << nb;
      ASSERT_TRUE(touches(b.translated(r.t * d), a)) << na << " vs " << nb;
    }
  }
  EXPECT_GT(overlaps, 0);
  EXPECT_LT(overlaps, n);
}

TEST(Outlines, MalformedMpeg7LineIsNamed) {
  const auto path = std::filesystem::path(JIG_TEST_TMP) / "bad-mpeg7.txt";
  {
    std::ofstream(path) << "0.1 0.2\n0.3 x\n";
  }
  EXPECT_EQ(test::error_of([&] { read_mpeg7(path); }), path.string() + ":2: expected \"x y\", got \"0.3 x\"");
}

}  // namespace
}  // namespace jig
