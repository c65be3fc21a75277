// The 9 features of spec section 8 on hand-computed values, and the named sets.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "jig/core/error.hpp"
#include "jig/grasp/features.hpp"

namespace jig::grasp {
namespace {

TEST(GraspFeatures, PaperNineMatchHandComputedValues) {
  // p1 = (0,0), p2 = (2,0), p3 = (0,2); c = (2/3, 2/3).
  const Grasp3 g{{Vec2d{0, 0}, Vec2d{2, 0}, Vec2d{0, 2}}, {Vec2d{0, 1}, Vec2d{-1, 0}, Vec2d{0, -1}}};
  const auto f = paper_features(g);
  const double r2 = std::sqrt(2.0), r5 = std::sqrt(5.0);
  const double expected[9] = {
      0.0,       // n1.n2
      -1.0,      // n1.n3
      0.0,       // n2.n3
      0.0,       // (p1-p2).n1/|p1-p2| = (-2,0).(0,1)/2
      -1 / r2,   // (p2-p3).n2/|p2-p3| = (2,-2).(-1,0)/(2 sqrt 2)
      -1.0,      // (p3-p1).n3/|p3-p1| = (0,2).(0,-1)/2
      1 / r2,    // (c-p1).n1/|c-p1| = (2/3)/(2 sqrt2/3)
      2 / r5,    // (c-p2).n2/|c-p2| = (4/3)/(sqrt20/3)
      2 / r5,    // (c-p3).n3/|c-p3| = (4/3)/(sqrt20/3)
  };
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(f[i], expected[i], 1e-15) << "feature " << i + 1;
}

TEST(GraspFeatures, SecondHandComputedCase) {
  // Pen-like: fingers antipodal across a 10 mm bar, support at the far end.
  // p1 = (0,-5) n1 = (0,1); p2 = (0,5) n2 = (0,-1); p3 = (30,0) n3 = (-1,0); c = (10,0).
  const Grasp3 g{{Vec2d{0, -5}, Vec2d{0, 5}, Vec2d{30, 0}}, {Vec2d{0, 1}, Vec2d{0, -1}, Vec2d{-1, 0}}};
  const auto f = paper_features(g);
  // |p2 - p3| = |p3 - p1| = sqrt(30^2 + 5^2) = sqrt(925); |c - p1| = |c - p2| = sqrt(10^2 + 5^2) = sqrt(125).
  const double l23 = std::sqrt(925.0), l1c = std::sqrt(125.0);
  const double expected[9] = {
      -1,          // n1.n2 = (0,1).(0,-1)
      0,           // n1.n3 = (0,1).(-1,0)
      0,           // n2.n3 = (0,-1).(-1,0)
      -1,          // (p1-p2).n1/|p1-p2| = (0,-10).(0,1)/10
      -5 / l23,    // (p2-p3).n2/|p2-p3| = (-30,5).(0,-1)/sqrt(925) = -5/sqrt(925)
      -30 / l23,   // (p3-p1).n3/|p3-p1| = (30,5).(-1,0)/sqrt(925) = -30/sqrt(925)
      5 / l1c,     // (c-p1).n1/|c-p1| = (10,5).(0,1)/sqrt(125)
      5 / l1c,     // (c-p2).n2/|c-p2| = (10,-5).(0,-1)/sqrt(125)
      1,           // (c-p3).n3/|c-p3| = (-20,0).(-1,0)/20
  };
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(f[i], expected[i], 1e-15) << "feature " << i + 1;
}

TEST(GraspFeatures, NamedSets) {
  const Grasp3 g{{Vec2d{0, -5}, Vec2d{0, 5}, Vec2d{30, 0}}, {Vec2d{0, 1}, Vec2d{0, -1}, Vec2d{-1, 0}}};
  const auto p9 = grasp_features(g, "paper9");
  const auto ext = grasp_features(g, "ext");
  ASSERT_EQ(p9.size(), 9u);
  ASSERT_EQ(ext.size(), feature_count("ext"));
  EXPECT_GT(ext.size(), 9u);
  const auto f = paper_features(g);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(p9[i], f[i]);
    EXPECT_EQ(ext[i], f[i]);  // ext starts with the paper's 9
  }
  const std::string msg = test::error_of<InputError>([&] { (void)grasp_features(g, "fancy"); });
  EXPECT_NE(msg.find("unknown feature set \"fancy\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("known: paper9, ext, ext2"), std::string::npos) << msg;
}

TEST(GraspFeatures, Ext2AddsTheFingerAxisMargins) {
  // Finger 1's normal 0.3 rad off the finger axis (+y), finger 2's exactly on it.
  const Grasp3 g{{Vec2d{0, -5}, Vec2d{0, 5}, Vec2d{30, 0}},
                 {Vec2d{std::sin(0.3), std::cos(0.3)}, Vec2d{0, -1}, Vec2d{-1, 0}}};
  const auto ext = grasp_features(g, "ext");
  const auto ext2 = grasp_features(g, "ext2");
  ASSERT_EQ(ext2.size(), feature_count("ext2"));
  ASSERT_EQ(ext2.size(), ext.size() + 2);
  for (std::size_t i = 0; i < ext.size(); ++i) EXPECT_EQ(ext2[i], ext[i]);
  EXPECT_NEAR(ext2[ext.size()], std::cos(0.3), 1e-15);  // the worse finger
  EXPECT_NEAR(ext2[ext.size() + 1], 1.0, 1e-15);        // the better one
}

TEST(GraspFeatures, CoincidentPointsAreRejected) {
  const Grasp3 g{{Vec2d{0, 0}, Vec2d{0, 0}, Vec2d{1, 0}}, {Vec2d{0, 1}, Vec2d{0, -1}, Vec2d{-1, 0}}};
  const std::string msg = test::error_of<InputError>([&] { (void)paper_features(g); });
  EXPECT_NE(msg.find("points 1 and 2 coincide at (0, 0)"), std::string::npos) << msg;
}

}  // namespace
}  // namespace jig::grasp
