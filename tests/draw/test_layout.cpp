// Text layout and clipping of the pictures: layout_problems() finds what it
// should (a label cut at a panel edge, two labels on each other), each panel
// clips what it draws in SVG and PNG, and the plan pictures of the committed
// regression set have every label inside its panel, no two overlapping, and
// every slide arrow inside its panel. The plans are data
// (tests/draw/data/regression-plans, written by `jig bench --plans`).
#include <gtest/gtest.h>

#include "jig/core/opencv_io.hpp"

#include <filesystem>
#include <fstream>

#include "jig/core/plan.hpp"
#include "jig/draw/canvas.hpp"
#include "jig/draw/plan_figure.hpp"
#include "jig/draw/png.hpp"
#include "jig/geometry/scene_io.hpp"

namespace jig::draw {
namespace {
namespace fs = std::filesystem;

TEST(Layout, FindsTextOutsideItsPanelAndOverlaps) {
  Canvas c(200, 100);
  c.begin_panel({0, 0, 100, 100});
  c.text({50, 20}, "inside", 12);
  c.text({95, 50}, "cut at the edge", 12);  // centred 5 px from the right edge
  c.end_panel();
  c.text({150, 20}, "one", 12);
  c.text({152, 22}, "two", 12);  // on top of "one"
  const auto p = layout_problems(c);
  ASSERT_EQ(p.size(), 2u) << ::testing::PrintToString(p);
  EXPECT_NE(p[0].find("\"cut at the edge\""), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("panel 1"), std::string::npos) << p[0];
  EXPECT_EQ(p[1], "\"one\" and \"two\" overlap");
  // The box: 0.62 em per character, 0.8 em up and 0.25 em down from the baseline.
  const Box b = text_box({10, 20}, "abcd", 10, Anchor::start);
  EXPECT_DOUBLE_EQ(b.x1 - b.x0, 24.8);
  EXPECT_DOUBLE_EQ(b.y0, 12);
  EXPECT_DOUBLE_EQ(b.y1, 22.5);
}

TEST(Layout, PanelsClipInSvgAndPng) {
  Canvas c(100, 50, "#ffffff");
  c.begin_panel({0, 0, 50, 50});
  c.line({10, 25}, {95, 25}, Style{"#0000ff", "none", 4.0});  // runs on into the right half
  c.end_panel();
  const cv::Mat img = jig::cvio::imdecode(to_png(c), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.at<cv::Vec3b>(25, 30), cv::Vec3b(255, 0, 0));      // blue inside the panel
  EXPECT_EQ(img.at<cv::Vec3b>(25, 70), cv::Vec3b(255, 255, 255));  // nothing past its edge
  const std::string svg = c.to_svg();
  EXPECT_NE(svg.find("<clipPath id=\"panel0\"><rect x=\"0.00\" y=\"0.00\" width=\"50.00\" height=\"50.00\"/></clipPath>"), std::string::npos);
  EXPECT_NE(svg.find("<g clip-path=\"url(#panel0)\">\n<line"), std::string::npos) << svg;
}

// The PNG's Hershey text stays inside the box layout_problems() assumes: the
// ink of a long label, decoded, lies within text_box.
TEST(Layout, PngTextInkStaysInsideItsBox) {
  Canvas c(400, 60, "#ffffff");
  const std::string t = "WWWWMMMM wide capitals 1234";
  c.text({200, 35}, t, 14, Anchor::middle);
  const Box b = text_box({200, 35}, t, 14, Anchor::middle);
  const cv::Mat img = jig::cvio::imdecode(to_png(c), cv::IMREAD_COLOR);
  int outside = 0, inside = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] + p[1] + p[2] > 600) continue;  // background
      const bool in = x + 1 > b.x0 && x < b.x1 && y + 1 > b.y0 && y < b.y1;
      (in ? inside : outside) += 1;
    }
  EXPECT_GT(inside, 100);
  EXPECT_EQ(outside, 0);
}

TEST(Layout, RegressionPlanPicturesHaveEveryLabelReadable) {
  const fs::path plans = fs::path(JIG_DRAW_DATA) / "regression-plans";
  const fs::path scenes = fs::path(JIG_DATASETS) / "regression";
  const fs::path out = fs::path(JIG_TEST_TMP) / "regression_pictures";
  fs::create_directories(out);
  std::size_t n = 0, scene_files = 0, texts = 0, arrows = 0;
  for (const auto& e : fs::directory_iterator(scenes))
    scene_files += e.path().extension() == ".json" && e.path().filename() != "expected.json" && e.path().filename() != "manifest.json";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(plans)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files) {
    const std::string name = p.filename().string();
    ASSERT_EQ(name.rfind("regression-", 0), 0u) << name;
    const Scene scene = read_scene(scenes / name.substr(std::string("regression-").size()));
    const Plan plan = read_plan(p);
    const Canvas c = plan_canvas(scene, plan);
    const auto problems = layout_problems(c);
    EXPECT_TRUE(problems.empty()) << name << ":\n" << ::testing::PrintToString(problems);
    for (const Item& it : c.items()) {
      texts += it.kind == Item::Kind::text;
      if (it.kind != Item::Kind::arrow) continue;
      ++arrows;
      ASSERT_GE(it.panel, 0) << name;
      const Box& box = c.panels()[static_cast<std::size_t>(it.panel)];
      for (const Vec2d& q : it.points)
        EXPECT_TRUE(q.x >= box.x0 && q.x <= box.x1 && q.y >= box.y0 && q.y <= box.y1)
            << name << ": arrow end (" << q.x << ", " << q.y << ") outside its panel";
    }
    if (n < 3) write_png(out / (p.stem().string() + ".png"), c);  // to look at
    ++n;
  }
  EXPECT_EQ(n, scene_files) << "a plan per regression scene";
  EXPECT_GT(texts, 5 * n);
  EXPECT_GT(arrows, n);
}

}  // namespace
}  // namespace jig::draw
