#pragma once
// Scratch buffers reused between calls (internal to jig::vision).
#include <algorithm>
#include <cstddef>
#include <opencv2/core/mat.hpp>

namespace jig::vision::detail {

// Makes `m` a `size` x `type` matrix, keeping its memory when it already has that
// size and type and nobody else holds it (a cv::Mat the caller kept, e.g. a
// Detection's labels, still shares it: then a new buffer is allocated, so what the
// caller holds is never overwritten). Fresh memory costs page faults on every call
// for image-sized buffers.
inline void reuse(cv::Mat& m, cv::Size size, int type) {
  if (m.u != nullptr && m.u->refcount > 1) m.release();
  m.create(size, type);
}

// A continuous `size` x `type` matrix on the memory of `pool`, which grows as needed
// (per-object buffers of changing sizes without an allocation each). Not a sub-matrix:
// OpenCV's filters would read a sub-matrix's neighbours in its parent as its border.
// It does not own the memory: valid until the next call with the same pool.
inline cv::Mat view(cv::Mat& pool, cv::Size size, int type) {
  const std::size_t bytes = static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height) * CV_ELEM_SIZE(type);
  if (pool.empty() || pool.total() * pool.elemSize() < bytes) {
    pool.release();
    pool.create(1, static_cast<int>(std::max<std::size_t>(bytes, 1)), CV_8U);
  }
  return cv::Mat(size, type, pool.data);
}

}  // namespace jig::vision::detail
