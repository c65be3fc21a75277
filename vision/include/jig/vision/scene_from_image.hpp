#pragma once
// Objects found in an image -> a `jig-scene/1` (spec planning-model.md section 6),
// with the user's choices from GOAL.json (spec cli.md): which component is the
// support, which are a and b, and two point pairs, in pixels or mm.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jig/calib/calibration.hpp"
#include "jig/core/scene.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/goal.hpp"

namespace jig::vision {

// Builds the scene: `support` (fixed), `a`, `b` (objects), every other
// component as a fixed obstacle `obj1`, `obj2`... Point pairs in mm.
// Throws InputError (naming `source` and the field) when a point picks no
// object, two roles pick the same object, or the point pairs are inconsistent.
Scene build_scene(const Detection& det, const calib::Calibration& calib, const GoalSpec& goal,
                  const std::string& source = "goal");

// The scene and which object became which body.
struct ImageScene {
  Scene scene;
  std::vector<std::string> body_ids;  // per det.objects index: its scene id ("" when not in the scene)
  OverlayMarks marks;                 // body_ids, the clicks and the point pairs [px], for draw_overlay
};
ImageScene build_image_scene(const Detection& det, const calib::Calibration& calib, const GoalSpec& goal,
                             const std::string& source = "goal");

// Index into det.objects of the object at a point (pixel or mm), or -1: the object
// whose pixel it is; else the smallest whose outer outline (holes included) holds it;
// else the nearest within 3 px.
int object_at(const Detection& det, const calib::Calibration& calib, Vec2d point, bool units_mm);

}  // namespace jig::vision
