// Grasp closure: the textbook case table, exact boundary cases, certificates,
// and agreement of the exact and double tests away from the boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "helpers.hpp"
#include "jig/core/error.hpp"
#include "jig/grasp/closure.hpp"

namespace jig::grasp {
namespace {

PointContact pc(double x, double y, double nx, double ny, double mu) { return {{x, y}, {nx, ny}, mu}; }

// ---- 2 fingers (Nguyen) ---------------------------------------------------
TEST(GraspTwoFinger, AntipodalOnSquareNeedsFriction) {
  // Square [-1,1]^2: fingers at the middles of the bottom and top sides.
  EXPECT_FALSE(two_finger_closed(pc(0, -1, 0, 1, 0.0), pc(0, 1, 0, -1, 0.0)));  // mu = 0: cones have no interior
  EXPECT_TRUE(two_finger_closed(pc(0, -1, 0, 1, 0.5), pc(0, 1, 0, -1, 0.5)));
  EXPECT_TRUE(two_finger_closed(pc(0, -1, 0, 1, 0.01), pc(0, 1, 0, -1, 0.01)));
  // Left/right sides too, normal lengths do not matter.
  EXPECT_TRUE(two_finger_closed(pc(-1, 0.3, 7, 0, 0.2), pc(1, 0.3, -0.5, 0, 0.2)));
}

TEST(GraspTwoFinger, ExactlyOnTheConeBoundaryIsNotClosed) {
  // d = (-1, 2): angle to the normal is atan(1/2) = atan(mu) exactly.
  EXPECT_FALSE(two_finger_closed(pc(0.5, -1, 0, 1, 0.5), pc(-0.5, 1, 0, -1, 0.5)));
  EXPECT_TRUE(two_finger_closed(pc(0.5, -1, 0, 1, 0.5000001), pc(-0.5, 1, 0, -1, 0.5000001)));
  EXPECT_FALSE(two_finger_closed(pc(0.5, -1, 0, 1, 0.4999999), pc(-0.5, 1, 0, -1, 0.4999999)));
  // The same at large coordinates and scaled normals.
  EXPECT_FALSE(two_finger_closed(pc(1e6 + 1.5, -3, 0, 3, 0.5), pc(1e6 - 1.5, 3, 0, -0.25, 0.5)));
  // Mixed friction: boundary for the finger with mu = 0.5 only.
  EXPECT_FALSE(two_finger_closed(pc(0.5, -1, 0, 1, 0.5), pc(-0.5, 1, 0, -1, 0.9)));
}

TEST(GraspTwoFinger, AdjacentSidesAndSameSideAreNotClosed) {
  EXPECT_FALSE(two_finger_closed(pc(0, -1, 0, 1, 0.5), pc(1, 0, -1, 0, 0.5)));
  EXPECT_FALSE(two_finger_closed(pc(-0.5, -1, 0, 1, 0.9), pc(0.5, -1, 0, 1, 0.9)));
  // Pointing away from each other (outward normals given as inward).
  EXPECT_FALSE(two_finger_closed(pc(0, -1, 0, -1, 0.5), pc(0, 1, 0, 1, 0.5)));
}

// ---- 3 contacts -------------------------------------------------------------
TEST(GraspForceClosure, TriangleEdgeMidpoints) {
  // Equilateral triangle, contacts at edge midpoints, inward normals through the centre.
  const double h = std::sqrt(3.0);
  const Vec2d v0{-1, 0}, v1{1, 0}, v2{0, h};
  auto mid = [](Vec2d a, Vec2d b) { return (a + b) * 0.5; };
  auto inward = [](Vec2d a, Vec2d b) { return Vec2d{-(b - a).y, (b - a).x}; };  // CCW triangle
  auto contacts = [&](double mu) {
    return std::array<PointContact, 3>{PointContact{mid(v0, v1), inward(v0, v1), mu},
                                       PointContact{mid(v1, v2), inward(v1, v2), mu},
                                       PointContact{mid(v2, v0), inward(v2, v0), mu}};
  };
  EXPECT_FALSE(force_closed(contacts(0.0)));  // 3 frictionless contacts never close in the plane
  EXPECT_TRUE(force_closed(contacts(0.1)));
  EXPECT_TRUE(force_closed(contacts(1.0)));
  const auto cert = closure_certificate(contacts(0.0));
  EXPECT_FALSE(cert.closed);
}

TEST(GraspForceClosure, TriangleVerticesNearOneCornerAreNotClosed) {
  // Contacts crowded on two edges near one corner, normals not surrounding the centre.
  const std::array<PointContact, 3> c{pc(0.1, 0, 0, 1, 0.2), pc(0.2, 0, 0, 1, 0.2), pc(0, 0.1, 1, 0, 0.2)};
  EXPECT_FALSE(force_closed(c));  // no combination of the cones pushes towards (-1, -1)
}

TEST(GraspForceClosure, AntipodalFingersPlusAnySupport) {
  // Two closed fingers already give force closure; a third contact keeps it.
  for (double mu : {0.2, 0.5}) {
    EXPECT_TRUE(force_closed({pc(0, -1, 0, 1, mu), pc(0, 1, 0, -1, mu), pc(1, 0.7, -1, 0, 0.0)}));
    EXPECT_TRUE(force_closed({pc(0, -1, 0, 1, mu), pc(0, 1, 0, -1, mu), pc(-1, -0.2, 1, 0, 0.4)}));
  }
  // Frictionless fingers on a square + a frictionless third contact: 3 wrenches, not closed.
  EXPECT_FALSE(force_closed({pc(0, -1, 0, 1, 0), pc(0, 1, 0, -1, 0), pc(1, 0, -1, 0, 0)}));
  // Frictionless antipodal fingers + a frictional support on a side: the support
  // friction resists the rotation, but nothing pushes in +x. Not closed.
  EXPECT_FALSE(force_closed({pc(0, -1, 0, 1, 0), pc(0, 1, 0, -1, 0), pc(1, 0, -1, 0, 0.5)}));
}

TEST(GraspForceClosure, DegenerateCollinearContacts) {
  // All on the x-axis, normals along the axis, frictionless: no torque at all (rank 2).
  const std::array<PointContact, 3> c{pc(-1, 0, 1, 0, 0), pc(1, 0, -1, 0, 0), pc(3, 0, -1, 0, 0)};
  EXPECT_FALSE(force_closed(c));
  const auto cert = closure_certificate(c);
  EXPECT_FALSE(cert.closed);
  EXPECT_TRUE(cert.rank_deficient);
  // Collinear points, normals perpendicular to the line and all on one side.
  EXPECT_FALSE(force_closed({pc(-1, 0, 0, 1, 0.5), pc(0, 0, 0, 1, 0.5), pc(1, 0, 0, 1, 0.5)}));
  // Coincident fingers: d = 0 lies in no open cone.
  EXPECT_FALSE(two_finger_closed(pc(0, 0, 0, 1, 0.5), pc(0, 0, 0, -1, 0.5)));
}

TEST(GraspForceClosure, CertificateWitnessesTheVerdict) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), m(0, 0.8);
  int closed = 0, open = 0;
  for (int k = 0; k < test::cases(400); ++k) {
    std::array<PointContact, 3> c;
    for (auto& x : c) x = pc(u(rng), u(rng), u(rng), u(rng), m(rng));
    const auto cert = closure_certificate(c);
    ASSERT_EQ(cert.closed, force_closed(c));
    if (cert.closed) {
      ++closed;
      std::array<double, 3> sum{};
      double scale = 0;
      for (int j = 0; j < 6; ++j) {
        EXPECT_GT(cert.lambda[j], 0);
        for (int d = 0; d < 3; ++d) {
          sum[d] += cert.lambda[j] * cert.wrenches[j][d];
          scale += std::abs(cert.lambda[j] * cert.wrenches[j][d]);
        }
      }
      for (double s : sum) EXPECT_NEAR(s, 0.0, 1e-9 * scale);
    } else if (!cert.rank_deficient) {
      ++open;
      const auto& v = cert.separator;
      const double vn = std::abs(v[0]) + std::abs(v[1]) + std::abs(v[2]);
      EXPECT_GT(vn, 0);
      for (const auto& w : cert.wrenches)
        EXPECT_LE(v[0] * w[0] + v[1] * w[1] + v[2] * w[2], 1e-9 * vn * (std::abs(w[0]) + std::abs(w[1]) + std::abs(w[2])));
    }
  }
  EXPECT_GT(closed, 0);
  EXPECT_GT(open, 0);
}

// Exact and double tests agree where the double verdict is stable under
// perturbations of 1e-7 (away from the boundary); exact alone decides the rest.
TEST(GraspForceClosure, ExactAndDoubleAgreeAwayFromTheBoundary) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), m(0, 1.0), jit(-1e-7, 1e-7);
  int stable = 0, closed = 0;
  for (int k = 0; k < test::cases(20000); ++k) {
    std::array<PointContact, 3> c;
    for (auto& x : c) x = pc(100 * u(rng), 100 * u(rng), u(rng), u(rng), m(rng));
    const bool d0 = force_closed_double(c);
    bool is_stable = true;
    for (int r = 0; r < 4 && is_stable; ++r) {
      auto q = c;
      for (auto& x : q) x.n_in = {x.n_in.x + jit(rng), x.n_in.y + jit(rng)};
      is_stable = force_closed_double(q) == d0;
    }
    if (!is_stable) continue;
    ++stable;
    closed += d0;
    ASSERT_EQ(force_closed(c), d0) << "case " << k;
    // Ferrari-Canny: positive exactly when closed (away from the boundary).
    EXPECT_EQ(ferrari_canny(c, {0, 0}, 100) > 0, d0) << "case " << k;
  }
  EXPECT_GT(stable, test::cases(20000) * 9 / 10);
  EXPECT_GT(closed, stable / 20);
}

TEST(GraspTwoFinger, ExactAndDoubleAgreeAwayFromTheBoundary) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1), m(0, 1.0), jit(-1e-7, 1e-7);
  int stable = 0, closed = 0;
  for (int k = 0; k < test::cases(20000); ++k) {
    const PointContact a = pc(50 * u(rng), 50 * u(rng), u(rng), u(rng), m(rng));
    const PointContact b = pc(50 * u(rng), 50 * u(rng), u(rng), u(rng), a.mu);
    const bool d0 = two_finger_closed_double(a, b);
    bool is_stable = true;
    for (int r = 0; r < 4 && is_stable; ++r) {
      PointContact a2 = a, b2 = b;
      a2.n_in = {a.n_in.x + jit(rng), a.n_in.y + jit(rng)};
      b2.n_in = {b.n_in.x + jit(rng), b.n_in.y + jit(rng)};
      is_stable = two_finger_closed_double(a2, b2) == d0;
    }
    if (!is_stable) continue;
    ++stable;
    closed += d0;
    ASSERT_EQ(two_finger_closed(a, b), d0) << "case " << k;
  }
  EXPECT_GT(stable, test::cases(20000) * 9 / 10);
  EXPECT_GT(closed, 0);
}

// Nguyen's 2-finger closure implies 3-contact closure whatever the third
// contact (the enumerator relies on it): the determinant test must agree.
TEST(GraspForceClosure, ClosedFingersImplyThreeContactClosure) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1), m(0, 1.0);
  int hits = 0;
  for (int k = 0; k < test::cases(20000); ++k) {
    const std::array<PointContact, 3> c{pc(20 * u(rng), 20 * u(rng), u(rng), u(rng), m(rng)),
                                        pc(20 * u(rng), 20 * u(rng), u(rng), u(rng), 0),
                                        pc(20 * u(rng), 20 * u(rng), u(rng), u(rng), m(rng))};
    auto f = c;
    f[1].mu = f[0].mu;
    if (!two_finger_closed(f[0], f[1])) continue;
    ++hits;
    ASSERT_TRUE(force_closed(f)) << "case " << k;
  }
  EXPECT_GT(hits, test::cases(20000) / 100);  // ~3% of random pairs are closed
}

TEST(GraspFerrariCanny, SymmetricGraspScoresHigherThanSkewed) {
  // Square [-1,1]^2, antipodal fingers + support on the side: centred beats offset.
  const double centred = ferrari_canny({pc(0, -1, 0, 1, 0.5), pc(0, 1, 0, -1, 0.5), pc(1, 0, -1, 0, 0.4)}, {0, 0}, std::sqrt(2.0));
  const double skewed = ferrari_canny({pc(0.4, -1, 0, 1, 0.5), pc(0.1, 1, 0, -1, 0.5), pc(1, 0.9, -1, 0, 0.4)}, {0, 0}, std::sqrt(2.0));
  EXPECT_GT(centred, 0);
  EXPECT_GT(skewed, 0);
  EXPECT_GT(centred, skewed);
  EXPECT_LE(centred, 1.0);
  EXPECT_EQ(ferrari_canny({pc(0, -1, 0, 1, 0), pc(0, 1, 0, -1, 0), pc(1, 0, -1, 0, 0)}, {0, 0}, 1.0), 0.0);
  const std::string msg = test::error_of<InputError>(
      [] { (void)ferrari_canny({pc(0, -1, 0, 1, 0), pc(0, 1, 0, -1, 0), pc(1, 0, -1, 0, 0)}, {0, 0}, 0.0); });
  EXPECT_NE(msg.find("torque_scale must be > 0 (got 0)"), std::string::npos) << msg;
}

TEST(GraspClosure, RejectsBadContacts) {
  const std::string msg = test::error_of<InputError>(
      [] { (void)two_finger_closed(pc(0, 0, 0, 0, 0.5), pc(0, 1, 0, -1, 0.5)); });
  EXPECT_NE(msg.find("non-zero normal"), std::string::npos) << msg;
  EXPECT_NE(msg.find("n = (0, 0), mu = 0.5"), std::string::npos) << msg;
  const std::string msg2 = test::error_of<InputError>(
      [] { (void)force_closed({pc(0, 0, 0, 1, -0.1), pc(0, 1, 0, -1, 0.5), pc(1, 0, -1, 0, 0)}); });
  EXPECT_NE(msg2.find("mu = -0.1"), std::string::npos) << msg2;
}

}  // namespace
}  // namespace jig::grasp
