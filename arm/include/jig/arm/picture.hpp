#pragma once
// A top-down picture of a trajectory in the table frame: the arm base, its
// reach at grasp and carry height, the grasp-point path of every move (carry
// dashed, slides thick) and the finger line at each pick and release.
// Rendered to SVG or PNG by jig::draw.
#include "jig/arm/config.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/draw/canvas.hpp"

namespace jig::arm {

// 3 px per mm of the table.
draw::Canvas trajectory_canvas(const Trajectory& trajectory, const ArmConfig& arm);

}  // namespace jig::arm
