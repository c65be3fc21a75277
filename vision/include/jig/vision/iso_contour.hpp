#pragma once
// The iso-lines {f = level} of the bilinear interpolation of a CV_32F field
// whose samples sit at the pixel centres (integer coordinates [px]), as closed
// polylines: detect()'s sub-pixel contours (detect.hpp).
//
// A sample is inside when allowed (non-zero in `allowed`) and f > level. Outside
// the image and at samples not allowed the region is cut at the pixel edge (half
// way between the two centres); between two allowed samples the crossing is the
// linear interpolation of f. A cell with two diagonal inside corners (a saddle)
// joins them when the bilinear value at its saddle point is > level (the exact
// topology of the bilinear field); with a cut corner they stay apart.
// Loops are oriented with the inside on their left in (x, y) with y down, i.e.
// positive shoelace area for outer boundaries and negative for holes.
#include <opencv2/core/mat.hpp>
#include <vector>

#include "jig/core/types.hpp"

namespace jig::vision {

using Loop = std::vector<Vec2d>;  // closed polyline (last point joins the first) [px]

// Marching squares over the cells whose corners differ: O(area) to classify
// samples (one comparison each), O(perimeter) to trace. Buffers are reused
// between calls of one thread. Preconditions: f CV_32F, allowed CV_8U of f's
// size (or empty: all allowed).
std::vector<Loop> iso_loops(const cv::Mat& f, float level, const cv::Mat& allowed);

// The brute-force reference for tests: the same region on a grid refined
// `upsample` times (every fine cell centre sampled bilinearly, each cut by the
// allowed mask of its pixel), traced by cv::findContours (outer and holes),
// points at the fine cell centres [px]. O(area * upsample^2).
std::vector<Loop> iso_loops_raster(const cv::Mat& f, float level, const cv::Mat& allowed, int upsample);

// Shoelace area: > 0 for an outer boundary, < 0 for a hole [px^2, or the
// square of whatever unit the points are in].
double loop_area(const Loop& loop);

// Bilinear sample of a CV_32F image at (x, y) [px, pixel centres at integers],
// clamped to the image. Precondition: f CV_32F, not empty.
float bilinear_sample(const cv::Mat& f, double x, double y);

}  // namespace jig::vision
