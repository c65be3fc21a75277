// CGAL's convex partition (the project's exact kernel) of the scene polygons for Box2D.
#include "partition.hpp"

#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include <cmath>
#include <iterator>
#include <list>

#include "jig/geometry/kernel.hpp"

namespace jig::physics {

double signed_area(const std::vector<Vec2d>& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) a += ring[i].cross(ring[(i + 1) % ring.size()]);
  return 0.5 * a;
}

namespace {

// Consecutive vertices closer than `weld` merged (also last-first).
std::vector<Vec2d> welded(const std::vector<Vec2d>& ring, double weld) {
  std::vector<Vec2d> out;
  for (const Vec2d& p : ring)
    if (out.empty() || (p - out.back()).norm() >= weld) out.push_back(p);
  while (out.size() > 1 && (out.front() - out.back()).norm() < weld) out.pop_back();
  return out;
}

// Vertices where the boundary turns by less than asin(`sine`) removed (until
// none is left). Box2D's b2PolygonShape::Set recomputes the hull in float by
// gift wrapping; on a piece with nearly collinear vertices (found on an MPEG-7
// outline, apple-9) its orientation tests disagree and the wrap runs past
// b2_maxPolygonVertices (its assertion `m < 8`, an abort).
// A triangle left with such a vertex is a sliver: dropped (empty result).
std::vector<Vec2d> straightened(std::vector<Vec2d> ring, double sine) {
  const auto straight = [&](std::size_t i) {
    const Vec2d a = ring[i] - ring[(i + ring.size() - 1) % ring.size()];
    const Vec2d b = ring[(i + 1) % ring.size()] - ring[i];
    return std::abs(a.cross(b)) <= sine * a.norm() * b.norm();
  };
  for (bool removed = true; removed && ring.size() > 3;) {
    removed = false;
    for (std::size_t i = 0; i < ring.size() && ring.size() > 3; ++i)
      if (straight(i)) {
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
        removed = true;
      }
  }
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (straight(i)) return {};
  return ring;
}

}  // namespace

std::vector<std::vector<Vec2d>> convex_pieces(const std::vector<Vec2d>& ring, int max_vertices, double weld,
                                              double min_area, double straight_sine) {
  JIG_ASSERT(max_vertices >= 3, "convex_pieces: max_vertices < 3");
  using Traits = CGAL::Partition_traits_2<Kernel>;
  std::list<Traits::Polygon_2> parts;
  std::vector<Traits::Point_2> points;
  points.reserve(ring.size());
  for (const Vec2d& p : ring) points.push_back(to_exact(p));
  CGAL::approx_convex_partition_2(points.begin(), points.end(), std::back_inserter(parts), Traits());

  std::vector<std::vector<Vec2d>> out;
  for (const auto& part : parts) {
    std::vector<Vec2d> piece;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) piece.push_back(to_double(*v));
    piece = straightened(welded(piece, weld), straight_sine);
    if (piece.size() < 3) continue;
    // Fan into chunks sharing vertex 0: [0, k, ..., k + max_vertices - 2].
    const std::size_t step = static_cast<std::size_t>(max_vertices) - 2;
    for (std::size_t k = 1; k + 1 < piece.size(); k += step) {
      std::vector<Vec2d> chunk{piece[0]};
      for (std::size_t j = k; j < piece.size() && j <= k + step; ++j) chunk.push_back(piece[j]);
      chunk = straightened(std::move(chunk), straight_sine);  // a fan edge can leave a straight vertex too
      if (chunk.size() >= 3 && signed_area(chunk) >= min_area) out.push_back(std::move(chunk));
    }
  }
  return out;
}

}  // namespace jig::physics
