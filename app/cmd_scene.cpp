// `jig scene IMAGE --background BG --calib CALIB [--goal GOAL.json] -o SCENE
//  [--overlay FILE]`: image -> objects -> `jig-scene/1` (vision/).
#include <fmt/core.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "auto_pair.hpp"
#include "command.hpp"
#include "jig/calib/calibration.hpp"
#include "jig/core/error.hpp"
#include "jig/core/json_fields.hpp"
#include "jig/core/scene.hpp"
#include "jig/vision/detect.hpp"
#include "jig/core/file_io.hpp"
#include "jig/vision/capture.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/interactive.hpp"
#include "jig/vision/scene_from_image.hpp"

namespace {
struct SceneOptions {
  std::string image, background, calib, goal, goal_out, out, overlay, region, normals = "gradient";
  double threshold = 4.0, min_area = 150, max_area = 0, simplify = 0.1, overlay_scale = 1.0;
  double shadow = -1;  // the model's default
  int open = 1, close = 1;
  bool json = false, whole_pixel = false, fill_holes = false, interactive = false, auto_pair = false;
  bool whole_image = false, keep_edge = false;
  std::string camera;  // --camera N|VIDEO: one frame instead of IMAGE
};

const bool registered = jig::app::add_command(
    "scene", "Image -> objects -> jig-scene/1 (with --goal GOAL.json); without --goal, lists the objects found",
    [](CLI::App& sub) -> jig::app::Runner {
      auto o = std::make_shared<SceneOptions>();
      sub.add_option("image", o->image, "Top-down camera image (or --camera)");
      sub.add_option("--camera", o->camera,
                     "Take the image from camera N (/dev/videoN) or a video file/URL (its first frame), instead of IMAGE");
      sub.add_option("--background", o->background, "Background model from `jig bg learn`")->required();
      sub.add_option("--calib", o->calib, "CALIB file from `jig calib fit`")->required();
      sub.add_option("--goal", o->goal, "GOAL.json: support, a, b and two point pairs (px or mm)");
      sub.add_option("-o,--out", o->out, "Output scene file (needs --goal or --interactive)");
      sub.add_flag("--interactive", o->interactive,
                   "Click the support, a, b and two point pairs in a window (OpenCV HighGUI) instead of --goal");
      sub.add_option("--goal-out", o->goal_out, "With --interactive: also write the clicks as GOAL.json");
      sub.add_flag("--auto-pair", o->auto_pair,
                   "Instead of --goal: the largest object is the support and `jig pair` proposes the pair and its goal");
      sub.add_option("--overlay", o->overlay, "PNG: mask, component ids and polygons on the image");
      sub.add_option("--overlay-scale", o->overlay_scale, "Scale of the overlay picture")->check(jig::app::finite_in(0.1, 4.0));
      sub.add_option("--mask", o->region,
                     "Where to look (8-bit image, non-zero = look), same size as the image (default: the mask the "
                     "background model was learnt with)");
      sub.add_flag("--whole-image", o->whole_image, "Look in the whole image, not only inside the model's mask");
      sub.add_flag("--keep-edge", o->keep_edge,
                   "Keep components touching the image border or the mask's edge (dropped by default: only partly seen)");
      sub.add_option("--shadow", o->shadow,
                     "Shadows: a colour darkened down to this fraction of the sheet's, with its chromaticity, is "
                     "background (1: no shadow test; default 0.35 on a coloured sheet, 1 on a grey or white one)")
          ->check(jig::app::finite_in(0.01, 1.0));
      sub.add_option("--threshold", o->threshold, "Foreground beyond this many background sigmas")
          ->check(jig::app::finite_above(0, jig::vision::kMaxThresholdSigma));
      sub.add_option("--min-area", o->min_area, "Drop components smaller than this [px]")
          ->check(jig::app::finite_in(0, jig::vision::kMaxAreaPx));
      sub.add_option("--max-area", o->max_area, "Drop components larger than this [px] (0: a quarter of the image)")
          ->check(jig::app::finite_in(0, jig::vision::kMaxAreaPx));
      sub.add_option("--simplify", o->simplify, "Polygon simplification tolerance [mm]")
          ->check(jig::app::finite_in(0, jig::vision::kMaxSimplifyMm));
      sub.add_option("--open", o->open, "Morphological opening radius [px]")
          ->check(CLI::Range(0, jig::vision::kMaxMorphologyRadius));
      sub.add_option("--close", o->close, "Morphological closing radius [px]")
          ->check(CLI::Range(0, jig::vision::kMaxMorphologyRadius));
      sub.add_option("--normals", o->normals, "Contour normals: gradient (of the mask) or polygon")
          ->check(CLI::IsMember({"gradient", "polygon"}));
      sub.add_flag("--fill-holes", o->fill_holes, "Fill holes in components (textured objects)");
      sub.add_flag("--whole-pixel", o->whole_pixel, "Whole-pixel contours (no sub-pixel edges)");
      sub.add_flag("--json", o->json, "Print the objects found as one JSON object on stdout");
      return [o]() {
        using namespace jig::vision;
        if (o->image.empty() == o->camera.empty()) throw jig::InputError("give IMAGE or --camera N, one of them");
        if (!o->camera.empty()) o->image = capture_name(o->camera);  // how messages name it
        if (static_cast<int>(o->interactive) + static_cast<int>(!o->goal.empty()) + static_cast<int>(o->auto_pair) > 1)
          throw jig::InputError("give one of --goal, --interactive and --auto-pair");
        if (o->auto_pair && o->out.empty()) throw jig::InputError("--auto-pair needs -o SCENE");
        if (!o->out.empty() && o->goal.empty() && !o->interactive && !o->auto_pair)
          throw jig::InputError("-o needs --goal GOAL.json, --interactive or --auto-pair (which objects are the support, a and b)");
        if (o->interactive && o->out.empty()) throw jig::InputError("--interactive needs -o SCENE");
        if (!o->goal.empty() && o->out.empty()) throw jig::InputError("--goal needs -o SCENE (where to write the scene)");
        // Every output is checked before the image is processed.
        for (const std::string* p : {&o->out, &o->overlay, &o->goal_out})
          if (!p->empty()) jig::check_writable(*p);
        // Every input file is read and checked before the (slow) detection, so a bad one fails at once.
        GoalSpec goal;
        std::vector<std::string> goal_warnings;
        if (!o->goal.empty()) goal = read_goal(o->goal, &goal_warnings);
        const cv::Mat img = o->camera.empty() ? read_image(o->image) : grab_frames(o->camera, 1).front();
        const BackgroundModel model = BackgroundModel::load(o->background);
        const jig::calib::Calibration calib = jig::calib::load(o->calib);
        DetectParams p;
        p.threshold_sigma = o->threshold;
        p.min_area_px = o->min_area;
        p.max_area_px = o->max_area;
        p.simplify_mm = o->simplify;
        p.open_radius = o->open;
        p.close_radius = o->close;
        p.subpixel = !o->whole_pixel;
        p.fill_holes = o->fill_holes;
        p.normals = o->normals == "polygon" ? NormalSource::polygon : NormalSource::mask_gradient;
        p.shadow_floor = o->shadow;
        p.use_model_mask = !o->whole_image;
        p.keep_edge_components = o->keep_edge;
        if (!o->region.empty()) p.region = read_mask(o->region, img.size());
        for (const auto& w : model.warnings())
          fmt::print(stderr, "warning: {}: {}\n", o->background, w);
        if (!model.mask().empty() && o->region.empty() && !o->whole_image && model.mask().size() != img.size())
          throw jig::InputError(fmt::format("{}: the image is {}x{}, the background model {} was learnt with a {}x{} mask "
                                            "(relearn it, or give --mask or --whole-image)",
                                            o->image, img.cols, img.rows, o->background, model.mask().cols,
                                            model.mask().rows));
        Detection det;
        try {
          det = detect(img, model, &calib, p);
        } catch (const jig::InputError& e) {
          throw jig::InputError(fmt::format("{}: {}", o->image, e.what()));
        }
        for (const auto& w : det.warnings) fmt::print(stderr, "warning: {}: {}\n", o->image, w);
        fmt::print(stderr, "{}: {} objects\n", o->image, det.objects.size());
        const bool listing = o->goal.empty() && !o->interactive && !o->auto_pair;  // with a goal, the scene says what was found
        if (!det.region.empty() && listing)
          fmt::print(stderr, "  looking inside {}\n",
                     !o->region.empty() ? fmt::format("the mask {}", o->region)
                                        : fmt::format("the mask {} was learnt with", o->background));
        nlohmann::json list = nlohmann::json::array(), dropped = nlohmann::json::array();
        for (const auto& ob : det.objects) {
          if (listing)
            fmt::print(stderr, "  {:>3}  click ({:4.0f}, {:4.0f}) px  area {:9.1f} mm^2  centroid ({:8.2f}, {:8.2f}) mm  box [{} {} {} {}] px  {} vertices\n",
                       ob.label, ob.inside_px.x, ob.inside_px.y, ob.area_mm2, ob.centroid_mm.x, ob.centroid_mm.y, ob.box.x,
                       ob.box.y, ob.box.width, ob.box.height, ob.polygon_mm.size());
          list.push_back({{"id", ob.label},
                          {"inside_px", jig::json::to_json(ob.inside_px)},
                          {"area_mm2", ob.area_mm2},
                          {"area_px", ob.area_px},
                          {"centroid_mm", jig::json::to_json(ob.centroid_mm)},
                          {"centroid_px", jig::json::to_json(ob.centroid_px)},
                          {"box_px", {ob.box.x, ob.box.y, ob.box.width, ob.box.height}},
                          {"touches_border", ob.touches_border},
                          {"vertices", ob.polygon_mm.size()}});
        }
        for (const auto& d : det.dropped) {
          if (listing)
            fmt::print(stderr, "  {:>3}  dropped: {} (area {:.0f} px, at ({:.0f}, {:.0f}) px)\n", d.label, d.reason,
                       d.area_px, d.inside_px.x, d.inside_px.y);
          dropped.push_back({{"id", d.label},
                             {"reason", d.reason},
                             {"inside_px", jig::json::to_json(d.inside_px)},
                             {"area_px", d.area_px},
                             {"box_px", {d.box.x, d.box.y, d.box.width, d.box.height}}});
        }
        // The overlay names the bodies once the goal has chosen them; until then (and if
        // the goal fails) it shows the component numbers a GOAL.json refers to.
        auto write_overlay = [&](const OverlayMarks* marks) {
          if (!o->overlay.empty()) write_image(o->overlay, draw_overlay(img, det, &calib, o->overlay_scale, marks));
        };
        nlohmann::json out_json{{"objects", list}, {"dropped", dropped}, {"warnings", det.warnings}};
        if (o->auto_pair) {
          write_overlay(nullptr);
          if (o->json) fmt::print("{}\n", out_json.dump());
          const jig::app::AutoPair ap = jig::app::auto_pair_scene(det, std::nullopt, o->image);
          jig::app::print_proposals(ap.proposals, "  ");
          jig::write_scene(o->out, ap.scene);
          fmt::print(stderr, "scene: support {} (the largest), a={} b={} -> {}\n", ap.scene.support.value_or("?"),
                     ap.scene.goal.a, ap.scene.goal.b, o->out);
          return 0;
        }
        if (o->goal.empty() && !o->interactive) {
          write_overlay(nullptr);
          if (o->json) fmt::print("{}\n", out_json.dump());
          return 0;
        }
        std::string goal_source = o->goal;
        if (o->interactive) {
          const auto picked = pick_goal_interactively(img, det, calib);
          if (!picked) throw jig::InputError("--interactive: cancelled (Esc); no scene written");
          goal = *picked;
          goal_source = "clicks";
          if (!o->goal_out.empty()) jig::write_file_atomic(o->goal_out, goal_to_json(goal));
        } else {
          for (const auto& w : goal_warnings) fmt::print(stderr, "warning: {}\n", w);
        }
        ImageScene built;
        try {
          built = build_image_scene(det, calib, goal, goal_source);
        } catch (const jig::InputError&) {
          write_overlay(nullptr);  // what was found, numbered, to fix the goal by
          throw;
        }
        const jig::Scene& scene = built.scene;
        write_overlay(&built.marks);
        for (std::size_t i = 0; i < det.objects.size(); ++i)
          list[i]["scene_id"] = built.body_ids[i].empty() ? nlohmann::json(nullptr) : nlohmann::json(built.body_ids[i]);
        out_json["objects"] = list;
        if (o->json) fmt::print("{}\n", out_json.dump());
        if (o->out.empty()) throw jig::InputError("--goal needs -o SCENE (where to write the scene)");
        jig::write_scene(o->out, scene);
        // Which component became which body (the overlay names them too).
        for (std::size_t i = 0; i < det.objects.size(); ++i) {
          const auto& ob = det.objects[i];
          const std::string& id = built.body_ids[i];
          fmt::print(stderr, "  {:>8} = component {:>3}  click ({:4.0f}, {:4.0f}) px  area {:9.1f} mm^2\n",
                     id.empty() ? "-" : id, ob.label, ob.inside_px.x, ob.inside_px.y, ob.area_mm2);
        }
        for (const auto& d : det.dropped)
          fmt::print(stderr, "  {:>8}   component {:>3}  dropped: {}\n", "-", d.label, d.reason);
        fmt::print(stderr, "scene: support {}, a, b, {} other bodies -> {}\n", scene.support ? "yes" : "none",
                   scene.fixed.size() - (scene.support ? 1 : 0), o->out);
        return 0;
      };
    });
}  // namespace
