#pragma once
// A top-down picture of a trajectory in the table frame: the arm base, its
// reach at grasp and carry height, the grasp-point path of every move (carry
// dashed, slides thick) and the finger line at each pick and release.
#include <string>

#include "jig/arm/config.hpp"
#include "jig/arm/trajectory.hpp"

namespace jig::arm {

std::string trajectory_svg(const Trajectory& trajectory, const ArmConfig& arm);

}  // namespace jig::arm
