#pragma once
// The picture of a replay: a strip of its frames (ReplayOptions::record_frames),
// five to a row, the table frame's y axis up; fixed bodies grey, a and b
// coloured, other objects light, finger disks red; the verdict in the title.
#include <string>

#include "jig/core/scene.hpp"
#include "jig/draw/canvas.hpp"
#include "jig/physics/replay.hpp"

namespace jig::physics {

// Each panel is 220 px across the larger side of the common view of all frames.
// Precondition: result.frames is not empty (JIG_ASSERT).
draw::Canvas replay_strip(const Scene& scene, const ReplayResult& result);

}  // namespace jig::physics
