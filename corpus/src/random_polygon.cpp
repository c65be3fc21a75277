#include "jig/corpus/random_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/polygon.hpp"

namespace jig {

std::vector<Vec2d> random_star_polygon(std::mt19937_64& rng, int n, const StarPolygonOptions& o) {
  JIG_ASSERT(n >= 3, "random_star_polygon: n >= 3");
  constexpr double kTwoPi = 2 * std::numbers::pi;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int attempt = 0;; ++attempt) {
    // Angles: n sorted uniform samples with a minimum gap, so the star stays simple.
    std::vector<double> angles(n);
    for (int i = 0; i < n; ++i) angles[i] = (i + 0.15 + 0.7 * u01(rng)) * kTwoPi / n;
    const double phase = u01(rng) * kTwoPi;
    std::vector<double> harmonics;
    for (int k = 0; k < 6; ++k) harmonics.push_back((u01(rng) * 2 - 1) / (k + 1));
    std::vector<Vec2d> pts;
    pts.reserve(n);
    for (int i = 0; i < n; ++i) {
      double noise;
      if (o.smooth) {
        noise = 0;
        for (int k = 0; k < 6; ++k) noise += harmonics[k] * std::sin((k + 2) * angles[i] + phase * (k + 1));
        noise = std::clamp(noise / 1.5, -1.0, 1.0);
      } else {
        noise = u01(rng) * 2 - 1;
      }
      const double r = o.radius * (1 + o.jitter * noise);
      Vec2d p{o.center.x + r * std::cos(angles[i] + phase), o.center.y + r * std::sin(angles[i] + phase)};
      if (o.grid > 0) p = {std::round(p.x / o.grid) * o.grid, std::round(p.y / o.grid) * o.grid};
      pts.push_back(p);
    }
    if (o.grid <= 0) return pts;
    try {
      return Polygon::from_points(pts).to_doubles();
    } catch (const InvalidPolygon&) {
      if (attempt > 1000) throw;  // grid far too coarse for n
    }
  }
}

}  // namespace jig
