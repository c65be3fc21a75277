// `jig bg learn IMAGE... [--mask MASK]... -o BG [--bins N]`: learns and saves
// the background colour model (vision/background.hpp).
#include <fmt/core.h>

#include <cmath>
#include <memory>

#include "command.hpp"
#include "ui.hpp"
#include <nlohmann/json.hpp>
#include "jig/core/file_io.hpp"
#include "jig/core/error.hpp"
#include "jig/vision/background.hpp"
#include "jig/vision/capture.hpp"
#include "jig/vision/image_io.hpp"

namespace {
struct BgOptions {
  std::vector<std::string> images, masks;
  std::string out;
  int bins = 32, border = 0;
  bool json = false, robust = false;
  std::string camera;  // --camera N|VIDEO --frames K: K frames instead of IMAGEs
  int frames = 10;
};

const bool registered = jig::app::add_command(
    "bg", "Background model: `jig bg learn IMAGE... [--mask MASK] [--robust] -o BG`",
    [](CLI::App& sub) -> jig::app::Runner {
      auto o = std::make_shared<BgOptions>();
      sub.require_subcommand(1);
      CLI::App* learn = sub.add_subcommand("learn", "Learn the background colour model from background images");
      learn->add_option("images", o->images, "Background images (objects absent), or --camera");
      learn->add_option("--camera", o->camera, "Learn from camera N (/dev/videoN) or a video file/URL instead of IMAGEs");
      learn->add_option("--frames", o->frames, "With --camera: frames to learn from")
          ->check(CLI::Range(1, jig::vision::kMaxCaptureFrames));
      learn->add_option("--mask", o->masks,
                        "Where the background is (8-bit image, non-zero = background); one for all images or one per image");
      learn->add_option("-o,--out", o->out, "Output model file (.yml, .xml, .yml.gz)")->required();
      learn->add_option("--bins", o->bins, "Histogram bins per colour channel")->check(CLI::Range(4, 128));
      learn->add_flag("--robust", o->robust,
                      "Learn the main colour only, rejecting outliers (images that contain objects)");
      learn->add_option("--border", o->border,
                        "Learn only from a strip this wide [px] along the image border (where no objects lie)")
          ->check(CLI::Range(1, 10000));
      learn->add_flag("--json", o->json, "Print the model's summary as one JSON object on stdout");
      return [o, learn]() {
        if (!learn->parsed()) return 2;
        jig::check_writable(o->out);  // before reading the images
        std::vector<cv::Mat> imgs, masks;
        if (o->images.empty() == o->camera.empty()) throw jig::InputError("bg learn: give IMAGE... or --camera N, one of them");
        if (!o->camera.empty()) {
          imgs = jig::vision::grab_frames(o->camera, o->frames);
          o->images.assign(imgs.size(), jig::vision::capture_name(o->camera));  // how messages name them
        }
        for (const auto& p : o->camera.empty() ? o->images : std::vector<std::string>{})
          imgs.push_back(jig::vision::read_image(p));
        if (!o->masks.empty() && o->masks.size() != 1 && o->masks.size() != o->images.size())
          throw jig::InputError(fmt::format("--mask given {} times for {} images: give one mask, or one per image",
                                            o->masks.size(), o->images.size()));
        for (std::size_t i = 0; i < o->masks.size(); ++i)
          masks.push_back(jig::vision::read_mask(o->masks[i], imgs[o->masks.size() == 1 ? 0 : i].size()));
        if (o->masks.size() == 1)
          for (std::size_t i = 1; i < imgs.size(); ++i)
            if (imgs[i].size() != imgs[0].size())
              throw jig::InputError(fmt::format("{}: image is {}x{}, the mask {} is {}x{}", o->images[i], imgs[i].cols,
                                                imgs[i].rows, o->masks[0], masks[0].cols, masks[0].rows));
        const auto model = [&] {
          try {
            jig::vision::LearnOptions lo;
            lo.bins = o->bins;
            lo.robust = o->robust;
            lo.border_px = o->border;
            return jig::vision::BackgroundModel::learn(imgs, masks, lo);
          } catch (const jig::InputError& e) {  // about the images given: name them
            std::string names;
            for (std::size_t i = 0; i < o->images.size() && i < 3; ++i) names += (i ? ", " : "") + o->images[i];
            if (o->images.size() > 3) names += fmt::format(" (and {} more)", o->images.size() - 3);
            throw jig::InputError(fmt::format("{}: {}", names, e.what()));
          }
        }();
        for (const auto& w : model.warnings()) fmt::print(stderr, "warning: {}\n", w);
        model.save(o->out);
        const auto& m = model.mean();
        if (o->json && jig::is_stdio(o->out)) throw jig::InputError("-o - and --json both write stdout: give -o a file");
        jig::app::info("background model: {} pixels from {} images, mean BGR ({:.1f}, {:.1f}, {:.1f}), sd ({:.1f}, {:.1f}, {:.1f}){}{} -> {}\n",
                   model.pixel_count(), imgs.size(), m[0], m[1], m[2], std::sqrt(model.covariance()(0, 0)),
                   std::sqrt(model.covariance()(1, 1)), std::sqrt(model.covariance()(2, 2)),
                   model.mask().empty() ? "" : ", keeps the mask (jig scene looks only there)",
                   model.default_shadow_floor() < 1 ? "" : ", grey or white sheet: no shadow test by default",
                   jig::display_name(o->out, true));
        if (o->json)
          fmt::print("{}\n", nlohmann::json{{"pixels", model.pixel_count()},
                                            {"images", imgs.size()},
                                            {"mean_bgr", {m[0], m[1], m[2]}},
                                            {"sd_bgr", {std::sqrt(model.covariance()(0, 0)), std::sqrt(model.covariance()(1, 1)),
                                                        std::sqrt(model.covariance()(2, 2))}},
                                            {"mask", !model.mask().empty()},
                                            {"outlier_fraction", model.outlier_fraction()},
                                            {"bimodality", model.bimodality()},
                                            {"warnings", model.warnings()},
                                            {"out", jig::display_name(o->out, true)}}
                                 .dump());
        return 0;
      };
    });
}  // namespace
