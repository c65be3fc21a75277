#pragma once
// Translation until first contact. Include from .cpp only.
#include <optional>
#include <span>
#include <vector>

#include "jig/geometry/polygon.hpp"

namespace jig {

// A contact between a vertex of one polygon and an edge of the other at the
// contact time (vertex-vertex contacts appear as vertex-edge pairs).
struct ContactFeature {
  std::size_t obstacle = 0;     // index into `obstacles`
  bool moving_vertex = true;    // vertex of the moving polygon, edge of the obstacle (else the reverse)
  std::size_t vertex = 0;       // vertex index on its polygon
  std::size_t edge = 0;         // edge index on the other polygon
  Point point;                  // contact point at time t (table frame)
};

enum class ContactStatus {
  contact,          // stops at t (t >= 0): touching at t, overlapping just after
  free,             // never overlaps along the whole ray
  overlap_at_start, // already overlapping at t = 0 (an error for the caller)
};

struct ContactResult {
  ContactStatus status = ContactStatus::free;
  FT t = 0;                               // in units of `direction` (valid for `contact`)
  std::size_t obstacle = 0;               // the first obstacle hit (for `contact`)
  std::vector<ContactFeature> features;   // contacts at t
};

// Largest t >= 0 such that moving + t*direction does not overlap the interior
// of any obstacle, exactly. Non-convex polygons allowed. Precondition:
// direction != 0 (JIG_ASSERT).
// Spatial index (CGAL box intersection) on the edges.
ContactResult translate_until_contact(const Polygon& moving, std::span<const Polygon> obstacles,
                                      const Vector& direction);
// Same result by brute force over all vertex-edge pairs (test reference).
ContactResult translate_until_contact_brute(const Polygon& moving, std::span<const Polygon> obstacles,
                                            const Vector& direction);

}  // namespace jig
