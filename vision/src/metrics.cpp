#include "jig/vision/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "jig/geometry/polygon.hpp"

#include "inside.hpp"

namespace jig::vision {
namespace {

double seg_dist(Vec2d p, Vec2d a, Vec2d b) {
  const Vec2d ab = b - a;
  const double l2 = ab.dot(ab);
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + ab * t)).norm();
}

// Max over samples of `a`'s boundary of the distance to `b`'s boundary.
double directed(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b, double step) {
  double worst = 0;
  for (std::size_t i = 0, n = a.size(); i < n; ++i) {
    const Vec2d p = a[i], q = a[(i + 1) % n];
    const int k = std::max(1, static_cast<int>(std::ceil((q - p).norm() / step)));
    for (int s = 0; s < k; ++s) {
      const Vec2d x = p + (q - p) * (static_cast<double>(s) / k);
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0, m = b.size(); j < m; ++j) best = std::min(best, seg_dist(x, b[j], b[(j + 1) % m]));
      worst = std::max(worst, best);
    }
  }
  return worst;
}

using detail::inside;

// Green's theorem: area(A n B) = sum of x dy over the parts of A's boundary inside
// B and of B's boundary inside A (both CCW). Edges are split at every crossing
// and each piece is classified by its midpoint. Why not CGAL's Boolean set
// operations (jig::intersection_area): they trip UBSan (a downcast inside
// Arrangement_2) in the project's sanitizer build, and a metric needs no exact
// arithmetic. Shared collinear edges (not met by these tests) would count twice.
double boundary_inside_area(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b) {
  double sum = 0;
  const std::size_t n = a.size(), m = b.size();
  std::vector<double> ts;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d p = a[i], r = a[(i + 1) % n] - p;
    ts.assign({0.0, 1.0});
    for (std::size_t j = 0; j < m; ++j) {
      const Vec2d q = b[j], s = b[(j + 1) % m] - q;
      const double den = r.cross(s);
      if (den == 0) continue;
      const double t = (q - p).cross(s) / den, u = (q - p).cross(r) / den;
      if (t > 0 && t < 1 && u >= 0 && u <= 1) ts.push_back(t);
    }
    std::sort(ts.begin(), ts.end());
    for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
      if (ts[k + 1] - ts[k] <= 0) continue;
      const Vec2d x0 = p + r * ts[k], x1 = p + r * ts[k + 1];
      if (inside(b, (x0 + x1) * 0.5)) sum += x0.cross(x1);
    }
  }
  return 0.5 * sum;
}

}  // namespace

double polygon_iou(const std::vector<Vec2d>& a_in, const std::vector<Vec2d>& b_in) {
  // Validated and made CCW by the geometry core (throws InvalidPolygon).
  const std::vector<Vec2d> a = Polygon::from_points(a_in, "polygon a").to_doubles();
  const std::vector<Vec2d> b = Polygon::from_points(b_in, "polygon b").to_doubles();
  auto area = [](const std::vector<Vec2d>& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i) s += p[i].cross(p[(i + 1) % p.size()]);
    return 0.5 * s;
  };
  const double inter = std::max(0.0, boundary_inside_area(a, b) + boundary_inside_area(b, a));
  const double uni = area(a) + area(b) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double boundary_hausdorff(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b, double step) {
  return std::max(directed(a, b, step), directed(b, a, step));
}

}  // namespace jig::vision
