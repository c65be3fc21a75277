#pragma once
// Exact simple polygon, counter-clockwise. Include from .cpp files only
// (pulls in the CGAL kernel).
#include <span>
#include <string>
#include <vector>

#include "jig/geometry/kernel.hpp"

namespace jig {

class Polygon {
 public:
  Polygon() = default;  // empty; only as a placeholder
  // Validates and stores CCW. `name` appears in error messages.
  // Throws InvalidPolygon when: a coordinate is not finite, fewer than 3
  // distinct vertices, zero area, or two edges cross or touch (message names
  // both edges with coordinates). Consecutive duplicate vertices are removed.
  static Polygon from_points(std::span<const Vec2d> points, const std::string& name = "polygon");
  static Polygon from_exact(std::vector<Point> points, const std::string& name = "polygon");

  const std::vector<Point>& vertices() const { return v_; }
  std::size_t size() const { return v_.size(); }
  const Point& vertex(std::size_t i) const { return v_[i % v_.size()]; }
  Segment edge(std::size_t i) const { return {vertex(i), vertex(i + 1)}; }  // from v_i to v_{i+1}
  CGAL::Bbox_2 bbox() const;
  FT area() const;  // > 0 [mm^2]
  std::vector<Vec2d> to_doubles() const;

  Polygon translated(const Vector& t) const;  // exact, no re-validation

 private:
  explicit Polygon(std::vector<Point> v) : v_(std::move(v)) {}
  std::vector<Point> v_;
  friend class Transform;
};

// The first pair of edges (i, j) that cross or touch when the polygon is not
// simple, or {-1,-1}. Brute force O(n^2); used for error messages and tests.
std::pair<int, int> find_crossing_edges(std::span<const Point> ccw_or_cw);

}  // namespace jig
