#include "jig/vision/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "jig/geometry/polygon.hpp"
#include "jig/geometry/predicates.hpp"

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

}  // namespace

double polygon_iou(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b) {
  const Polygon pa = Polygon::from_points(a, "polygon a"), pb = Polygon::from_points(b, "polygon b");
  const double inter = CGAL::to_double(intersection_area(pa, pb));
  const double uni = CGAL::to_double(pa.area()) + CGAL::to_double(pb.area()) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double boundary_hausdorff(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b, double step) {
  return std::max(directed(a, b, step), directed(b, a, step));
}

}  // namespace jig::vision
