#pragma once
// The one CGAL kernel of the project: exact predicates and exact
// constructions. Include only from .cpp files (and the exact-geometry headers
// below, which are themselves included only from .cpp files), so that CGAL
// stays out of the headers most translation units see.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include "jig/core/types.hpp"

namespace jig {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;            // exact number (lazy rational)
using Point = Kernel::Point_2;    // exact point [mm]
using Vector = Kernel::Vector_2;  // exact vector [mm]
using Segment = Kernel::Segment_2;

inline Point to_exact(Vec2d p) { return Point(p.x, p.y); }  // exact: doubles are rationals
inline Vector to_exact_vector(Vec2d v) { return Vector(v.x, v.y); }
inline Vec2d to_double(const Point& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }
inline Vec2d to_double(const Vector& v) { return {CGAL::to_double(v.x()), CGAL::to_double(v.y())}; }

}  // namespace jig
