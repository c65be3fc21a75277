// jig::draw: the one picture description, its SVG (read back by Python's XML
// parser, another program) and its PNG (decoded by OpenCV).
#include <gtest/gtest.h>

#include "jig/core/opencv_io.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../common/test_support.hpp"
#include "jig/core/error.hpp"
#include "jig/draw/canvas.hpp"
#include "jig/draw/plan_figure.hpp"
#include "jig/draw/png.hpp"

namespace jig::draw {
namespace {

namespace fs = std::filesystem;

fs::path tmp(const std::string& name) {
  const fs::path dir = fs::path(JIG_TEST_TMP) / "draw_tmp";
  fs::create_directories(dir);
  return dir / name;
}

// Runs python3 on a script; true when it exits 0.
bool python_ok(const std::string& script) {
  const fs::path p = tmp("check.py");
  std::ofstream(p) << script;
  return std::system(("python3 " + p.string() + " > /dev/null 2>&1").c_str()) == 0;
}

TEST(Draw, XmlEscapeCoversEveryMarkupCharacter) {
  EXPECT_EQ(xml_escape("a<b&c\"d'e>f"), "a&lt;b&amp;c&quot;d&apos;e&gt;f");
  EXPECT_EQ(xml_escape("plain"), "plain");
}

TEST(Draw, CanvasSizeMustBePositive) {
  EXPECT_EQ(test::error_of<InputError>([] { Canvas(0, 10); }), "picture size must be > 0 px, got 0 x 10");
}

// A plan picture whose body ids hold markup is well-formed XML, and the ids
// come back as written (an XML parser nobody here wrote reads it).
TEST(Draw, PlanPictureWithMarkupInIdsIsWellFormedSvg) {
  Scene s;
  s.fixed.push_back({"bar<&>", {{0, 0}, {100, 0}, {100, 10}, {0, 10}}});
  s.objects.push_back({"cap\"'1", {{10, 20}, {30, 20}, {30, 30}, {10, 30}}});
  s.objects.push_back({"pen", {{50, 20}, {90, 20}, {90, 30}, {50, 30}}});
  s.goal.a = "cap\"'1";
  s.goal.b = "pen";
  s.goal.relative = Pose2d{-40, 0, 0};
  s.support = "bar<&>";
  Plan plan;
  plan.solved = false;
  plan.reason = "no <grasp> & more";
  const fs::path svg = tmp("plan.svg");
  write_svg(svg, plan_canvas(s, plan));
  EXPECT_TRUE(python_ok("import xml.etree.ElementTree as E\n"
                        "t = E.parse('" + svg.string() + "')\n"
                        "texts = [e.text for e in t.iter('{http://www.w3.org/2000/svg}text')]\n"
                        "assert 'bar<&>' in texts, texts\n"
                        "assert 'cap\"\\'1' in texts, texts\n"
                        "assert 'infeasible: no <grasp> & more' in texts, texts\n"));
}

// The PNG shows the shapes of the SVG: a filled square's inside has its fill,
// outside is background; the image has the canvas size.
TEST(Draw, PngDecodedByOpenCvShowsTheShapes) {
  Canvas c(100, 50, "#ffffff");
  c.rect({10, 10}, 20, 20, Style{"none", "#ff0000"});
  c.line({50, 25}, {95, 25}, Style{"#0000ff", "none", 2.0, true});
  const std::vector<unsigned char> bytes = to_png(c);
  const cv::Mat img = jig::cvio::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 100);
  EXPECT_EQ(img.rows, 50);
  EXPECT_EQ(img.at<cv::Vec3b>(20, 20), cv::Vec3b(0, 0, 255));     // BGR red inside the square
  EXPECT_EQ(img.at<cv::Vec3b>(40, 40), cv::Vec3b(255, 255, 255));  // background outside
  // The dashed line: some pixels on it are blue, some (the gaps) are not.
  int blue = 0, white = 0;
  for (int x = 52; x < 94; ++x) {
    const cv::Vec3b p = img.at<cv::Vec3b>(25, x);
    blue += p[0] > 200 && p[2] < 80;
    white += p[0] + p[1] + p[2] > 600;  // a gap: (nearly) background
  }
  EXPECT_GT(blue, 15);
  EXPECT_GT(white, 5);
  // Scale 2 doubles the size.
  const cv::Mat big = jig::cvio::imdecode(to_png(c, 2.0), cv::IMREAD_COLOR);
  EXPECT_EQ(big.cols, 200);
  EXPECT_EQ(big.rows, 100);
}

TEST(Draw, SvgHasEveryItem) {
  Canvas c(40, 40);
  c.line({0, 0}, {10, 10}, Style{});
  c.polyline({{0, 0}, {5, 5}, {9, 0}}, Style{});
  c.circle({20, 20}, 5, Style{"#000000", "#00ff00"});
  c.arrow({0, 30}, {30, 30}, Style{"#6a1b9a", "none", 2});
  c.text({5, 5}, "t", 10, Anchor::start);
  const fs::path svg = tmp("items.svg");
  write_svg(svg, c);
  EXPECT_TRUE(python_ok("import xml.etree.ElementTree as E\n"
                        "t = E.parse('" + svg.string() + "')\n"
                        "ns = '{http://www.w3.org/2000/svg}'\n"
                        "tags = [e.tag[len(ns):] for e in t.getroot()]\n"
                        "assert tags == ['rect', 'line', 'polyline', 'circle', 'line', 'polygon', 'text'], tags\n"));
}

}  // namespace
}  // namespace jig::draw
