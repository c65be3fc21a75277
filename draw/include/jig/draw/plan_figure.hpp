#pragma once
// The picture of a plan: one panel per move (the other bodies, the moved object
// dashed at pick and filled at `to`, finger disks at both, the slide arrow,
// the contact dot) and a final panel with the assembly; panels in a grid of
// three, the table frame's y axis up, and a legend of the symbols below. Body
// labels are placed clear of each other inside their panel (layout_problems()
// of canvas.hpp finds none on the regression set); each panel clips what it
// draws. No CGAL.
#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"
#include "jig/draw/canvas.hpp"

namespace jig::draw {

// Each panel is 400 px across the larger side of the common view of every
// panel, plus a title line.
Canvas plan_canvas(const Scene& scene, const Plan& plan);

}  // namespace jig::draw
