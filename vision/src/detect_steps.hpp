#pragma once
// Steps of detect() with their brute-force references (internal to jig::vision; the
// tests include this header from vision/src to compare each fast step with its
// reference on seeded random inputs).
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <utility>
#include <vector>

#include "jig/core/types.hpp"

namespace jig::vision::detail {

// Per-component statistics as cv::connectedComponentsWithStats gives them (row l of
// stats and centroids, l >= 1; label 0 is not counted).
struct ComponentStats {
  int left = 0, top = 0, width = 0, height = 0, area = 0;  // [px]
  Vec2d centroid;                                          // [px] mean of the pixel coordinates
};

// Labels (CV_32S, 8-connected, cv::CCL_BBDT's numbering) of `fg` (CV_8U) into `labels`
// (reused), and each label's statistics (index l - 1 for label l), from the rows' runs of
// foreground (16 pixels at a time through the background): runs joined by union-find with
// the touching runs of the row above, numbered as BBDT numbers (by each component's first
// 2x2 block in raster order), statistics and labels written per run. With `edge` (CV_8U,
// fg's size, may be empty), the flags per label (index l) of components with a pixel where
// edge is non-zero. With `fg_runs`, fg's row runs (row_runs(fg)) made already.
struct RowRuns;
std::vector<ComponentStats> label_components(const cv::Mat& fg, cv::Mat& labels, const cv::Mat& edge,
                                             std::vector<char>* at_edge, const RowRuns* fg_runs = nullptr);
// Reference: cv::connectedComponentsWithStats(fg, labels, ..., 8, CV_32S, cv::CCL_BBDT).
std::vector<ComponentStats> label_components_reference(const cv::Mat& fg, cv::Mat& labels);

// The pixel of a binary image (CV_8U, non-zero = inside) farthest from the outside, the
// outside including everything beyond the image (exact Euclidean distance; among equal
// distances the first in raster order); (-1, -1) when no pixel is inside. Upper bounds
// (the vertical and horizontal distances), per row and per pixel, leave the exact distance
// (min over the columns of dx^2 + the column's vertical distance^2) to a few pixels.
cv::Point farthest_inside(const cv::Mat& inside);
// Reference: cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE) of the image padded by
// one outside pixel, cv::minMaxLoc's maximum.
cv::Point farthest_inside_reference(const cv::Mat& inside);

// The median (element n / 2 of the sorted values, as std::nth_element) of f (CV_32F)
// where mask (CV_8U) is non-zero; 0 when there is none. Radix selection on the floats'
// ordered bit patterns: O(n), a few passes.
float masked_median(const cv::Mat& f, const cv::Mat& mask);
// Reference: std::nth_element.
float masked_median_reference(const cv::Mat& f, const cv::Mat& mask);

// cv::dilate / cv::erode of a 0/255 mask (CV_8U, continuous) by the disk
// cv::getStructuringElement(cv::MORPH_ELLIPSE, {2r + 1, 2r + 1}), OpenCV's default border
// (outside counts as 0 for the dilation, as 255 for the erosion), into `dst` (src's size,
// CV_8U, continuous, not src), from the rows' runs: each run of a source row, widened by the
// kernel's half-width on each kernel row, is filled into the output rows it reaches
// (erode_runs / dilate_runs below, then written). O(runs * (2r + 1)) fills
// where OpenCV's general filter takes O(area * kernel pixels): an object's compact mask has
// one or two runs a row. r in [0, 100].
void dilate_disk(const cv::Mat& src, cv::Mat& dst, int r);
void erode_disk(const cv::Mat& src, cv::Mat& dst, int r);
// The same from a mask's runs made once (several dilations of one mask): runs of the
// non-zero pixels of each row; their complement (the erosion's); the dilation of the
// runs (inverted: the erosion of the mask whose gaps they are) into dst (runs' size).
struct RowRuns {
  int width = 0, height = 0;
  std::vector<std::pair<int, int>> runs;  // [a, b) of row y: runs[start[y] .. start[y + 1])
  std::vector<int> start;
};
void row_runs(const cv::Mat& src, RowRuns& out);
void complement_runs(const RowRuns& in, RowRuns& out);
void fill_dilation(const RowRuns& runs, cv::Mat& dst, int r, bool invert);
// The erosion and the dilation by the disk of radius r of the mask of `runs`, as runs (a
// frame's opening and closing without writing the image between): each output row's kernel
// rows' runs shrunk by their half-widths and intersected (outside the image counts as inside),
// or widened, sorted and merged. Work in proportion to the runs (a sparse frame).
void erode_runs(const RowRuns& runs, int r, RowRuns& out);
void dilate_runs(const RowRuns& runs, int r, RowRuns& out);
// References: cv::dilate / cv::erode with that kernel.
void dilate_disk_reference(const cv::Mat& src, cv::Mat& dst, int r);
void erode_disk_reference(const cv::Mat& src, cv::Mat& dst, int r);

// The pixel counts of the 8-connected components of a mask (CV_8U, non-zero inside), in
// the order of their first run (raster order), by union-find over the rows' runs.
std::vector<int> component_areas(const cv::Mat& mask);
// Reference: cv::connectedComponents' labels counted (label order).
std::vector<int> component_areas_reference(const cv::Mat& mask);

// iso_loops (iso_contour.hpp) visiting every cell, where iso_loops skips 8 cells at a time
// whose corners are all inside or all outside: the reference of that skip.
std::vector<std::vector<Vec2d>> iso_loops_every_cell(const cv::Mat& f, float level, const cv::Mat& allowed);

}  // namespace jig::vision::detail
