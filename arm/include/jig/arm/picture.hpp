#pragma once
// A top-down picture of a trajectory in the table frame: the arm base, its
// reach at grasp and carry height, the grasp-point path of every move (carry
// dashed, slides thick) and the finger line at each pick and release.
// Rendered to SVG or PNG by jig::draw.
#include "jig/arm/config.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/draw/canvas.hpp"

#include <string>
#include <vector>

namespace jig::arm {

// A body drawn under the trajectory: its outline in the table frame [mm].
struct PictureBody {
  std::string id;
  std::vector<Vec2d> polygon;  // [mm] table frame
  bool at_start = false;       // true: where it starts (outline dashed), false: where the plan leaves it (filled)
};

// 3 px per mm of the table. `bodies` (optional) are drawn first, labelled
// with their ids, and widen the view to include them.
draw::Canvas trajectory_canvas(const Trajectory& trajectory, const ArmConfig& arm,
                               const std::vector<PictureBody>& bodies = {});

}  // namespace jig::arm
