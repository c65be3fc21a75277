#pragma once
// Contact candidates on a polygon boundary (spec planning-model.md section 4).
// Doubles only (no CGAL): frames are whatever frame the polygon is given in.
#include <cstddef>
#include <vector>

#include "jig/core/types.hpp"

namespace jig::grasp {

// How contact candidates are placed on a boundary.
// Sampling limits (InputError beyond them): a finer spacing or more samples
// would only exhaust time and memory (enumeration grows with samples^2 and more).
inline constexpr double kMinSampleSpacing = 0.01;       // [mm] SamplingOptions::spacing
inline constexpr int kMaxSamplesPerObject = 20000;      // boundary samples of one outline
inline constexpr double kMaxSmoothingRadius = 1000.0;   // [mm] SamplingOptions::smoothing_radius
inline constexpr double kCornerAngle = 0.0087266462599716478;  // [rad] 0.5 degree: SamplingOptions::corner_angle

struct SamplingOptions {
  double spacing = 2.0;           // [mm] arc-length step between samples; > 0
  bool edge_midpoints = true;     // also samples at edge midpoints (those corner_angle selects)
  double smoothing_radius = 0.0;  // [mm] 0: spec edge normals; > 0: normals averaged over the
                                  // boundary within this arc length on each side (noisy outlines)
  // [rad] in [0, pi]. The midpoint of an edge is sampled when the edge is at
  // least `spacing` long or its normal turns by this much or more from the
  // last edge before it (in boundary order from vertex 0) that holds a sample;
  // so nearly collinear runs of short edges (dense, resampled outlines) get
  // arc samples only. 0: every edge midpoint (the rule before issue 20).
  double corner_angle = kCornerAngle;
};

// One contact candidate. Samples never lie within kSpecLengthTolerance of a
// vertex, so the spec normal is always the normal of `edge`.
struct ContactSample {
  Vec2d point;            // [mm] on the boundary (rounded from the exact edge point)
  Vec2d normal_in;        // inward unit normal (edge normal, or smoothed)
  std::size_t edge = 0;   // edge index (from vertex `edge` to `edge + 1`, CCW polygon)
  double t = 0.0;         // exact position on the edge: v_edge + t (v_edge+1 - v_edge), 0 < t < 1
  double arc = 0.0;       // [mm] arc length from vertex 0 along the CCW boundary
};

// Samples at arc lengths k*spacing from vertex 0 (skipping those within
// 1e-6 mm of a vertex) plus the edge midpoints corner_angle selects, in
// boundary order.
// `polygon`: simple, either orientation (stored CCW). Throws InvalidPolygon
// (an InputError) for a bad polygon, InputError (naming the value) for
// spacing <= 0 or smoothing_radius < 0 [mm], or a spacing that gives more
// than kMaxSamplesPerObject samples.
std::vector<ContactSample> sample_boundary(const std::vector<Vec2d>& polygon, const SamplingOptions& options);

}  // namespace jig::grasp
