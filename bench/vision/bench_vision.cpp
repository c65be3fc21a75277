// Image-to-polygons on a 1280x800 frame (jig::vision::detect: foreground,
// morphology, components, sub-pixel contours, polygons in mm) against one
// cv::BackgroundSubtractorMOG2::apply on the same frame, in one run. The
// ratio jig / MOG2 is printed at the end (issue 20's target: <= 0.5), on this frame and on the
// demo's (datasets/demo), for detect() and for a Detector kept between frames; and the
// contours by marching squares against the raster reference (ContourTracer::raster).
#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>

#include "jig/calib/calibration.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/iso_contour.hpp"
#include "jig/vision/render.hpp"
#include "synthetic_cases.hpp"

using namespace jig;
using namespace jig::vision;

namespace {

struct Fixture {
  cv::Mat frame, bg1, bg2;
  BackgroundModel model;
  calib::Calibration cal;
  Fixture() {
    RenderParams p;
    frame = render(testing::parts(), p);
    RenderParams q = p;
    q.seed = 101;
    bg1 = render({}, q);
    q.seed = 102;
    bg2 = render({}, q);
    model = BackgroundModel::learn({bg1, bg2}, {});
    cal = calib::Calibration::fit(calibration_pairs(p.camera, 3, 0, 500, 0, 320));
  }
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// Arg: OpenCV threads (0 = OpenCV's default, 1 = single thread for a like-for-like CPU comparison).
struct Threads {
  int saved;
  explicit Threads(int n) : saved(cv::getNumThreads()) {
    if (n > 0) cv::setNumThreads(n);
  }
  ~Threads() { cv::setNumThreads(saved); }
};

void BM_JigImageToPolygons(benchmark::State& st) {
  const auto& f = fixture();
  const Threads t(static_cast<int>(st.range(0)));
  std::size_t n = 0;
  for (auto _ : st) {
    const Detection d = detect(f.frame, f.model, &f.cal);
    n = d.objects.size();
    benchmark::DoNotOptimize(n);
  }
  st.counters["objects"] = static_cast<double>(n);
  // One more run for the breakdown per phase.
  const Detection d = detect(f.frame, f.model, &f.cal);
  for (const auto& [name, ms] : d.timings_ms) st.counters[name] = ms;
}
BENCHMARK(BM_JigImageToPolygons)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same through a Detector kept between frames (the per-bin foreground table made once,
// image-sized buffers reused), as a camera loop would run it; MOG2 too keeps its state.
void BM_JigDetectorImageToPolygons(benchmark::State& st) {
  const auto& f = fixture();
  const Threads t(static_cast<int>(st.range(0)));
  Detector det(f.model, &f.cal);
  for (auto _ : st) benchmark::DoNotOptimize(det.detect(f.frame).objects.size());
  const Detection d = det.detect(f.frame);
  for (const auto& [name, ms] : d.timings_ms) st.counters[name] = ms;
}
BENCHMARK(BM_JigDetectorImageToPolygons)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The demo's frame (what `jig demo` reads: datasets/demo/image.jpg, its background images
// and calibration marks), where issue 20's figure was measured.
struct Demo {
  cv::Mat frame, bg1, bg2;
  BackgroundModel model;
  calib::Calibration cal;
  Demo() {
    const std::filesystem::path d = std::filesystem::path(JIG_DATASETS) / "demo";
    frame = read_image(d / "image.jpg");
    bg1 = read_image(d / "background1.jpg");
    bg2 = read_image(d / "background2.jpg");
    model = BackgroundModel::learn({bg1, bg2}, {});
    cal = calib::Calibration::fit(calib::read_point_pairs(d / "points.json"));
  }
};
const Demo& demo() {
  static const Demo d;
  return d;
}
void BM_DemoJigImageToPolygons(benchmark::State& st) {
  const auto& f = demo();
  const Threads t(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(detect(f.frame, f.model, &f.cal).objects.size());
  st.counters["objects"] = static_cast<double>(detect(f.frame, f.model, &f.cal).objects.size());
}
BENCHMARK(BM_DemoJigImageToPolygons)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_DemoJigDetectorImageToPolygons(benchmark::State& st) {
  const auto& f = demo();
  const Threads t(static_cast<int>(st.range(0)));
  Detector det(f.model, &f.cal);
  for (auto _ : st) benchmark::DoNotOptimize(det.detect(f.frame).objects.size());
}
BENCHMARK(BM_DemoJigDetectorImageToPolygons)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_DemoMog2Apply(benchmark::State& st) {
  const auto& f = demo();
  const Threads t(static_cast<int>(st.range(0)));
  auto mog = cv::createBackgroundSubtractorMOG2();
  cv::Mat fg;
  for (int i = 0; i < 20; ++i) mog->apply(i % 2 ? f.bg1 : f.bg2, fg);
  for (auto _ : st) {
    mog->apply(f.frame, fg);
    benchmark::DoNotOptimize(fg.data);
  }
}
BENCHMARK(BM_DemoMog2Apply)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with the brute-force contour tracer (4x raster + findContours + moving the points).
void BM_JigImageToPolygonsRasterContours(benchmark::State& st) {
  const auto& f = fixture();
  const Threads t(static_cast<int>(st.range(0)));
  DetectParams p;
  p.tracer = ContourTracer::raster;
  for (auto _ : st) benchmark::DoNotOptimize(detect(f.frame, f.model, &f.cal, p).objects.size());
  const Detection d = detect(f.frame, f.model, &f.cal, p);
  for (const auto& [name, ms] : d.timings_ms) st.counters[name] = ms;
}
BENCHMARK(BM_JigImageToPolygonsRasterContours)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The tracers alone on one object's field (its box padded by 7 px, as detect() does; the
// level half way between the field's median inside the component and 0): marching squares
// against the raster reference at detect()'s default upsample 4 (without the reference's
// moving of points onto the iso-line).
struct Field {
  cv::Mat f;
  float level = 0;
  Field() {
    const auto& fx = fixture();
    const Detection d = detect(fx.frame, fx.model, &fx.cal);
    const auto& o = d.objects.at(0);
    const cv::Rect roi = cv::Rect(o.box.x - 7, o.box.y - 7, o.box.width + 14, o.box.height + 14) &
                         cv::Rect(0, 0, fx.frame.cols, fx.frame.rows);
    f = fx.model.distance(fx.frame, roi, d.shadow_floor);
    const cv::Mat comp = d.labels(roi) == o.label;
    level = static_cast<float>(0.5 * cv::mean(f, comp)[0]);
  }
};
const Field& field() {
  static const Field f;
  return f;
}
void BM_IsoLoopsMarchingSquares(benchmark::State& st) {
  const auto& f = field();
  std::size_t n = 0;
  for (auto _ : st) benchmark::DoNotOptimize(n = iso_loops(f.f, f.level, {}).size());
  st.counters["loops"] = static_cast<double>(n);
  st.counters["pixels"] = static_cast<double>(f.f.total());
}
BENCHMARK(BM_IsoLoopsMarchingSquares)->Unit(benchmark::kMicrosecond);
void BM_IsoLoopsRaster4(benchmark::State& st) {
  const auto& f = field();
  std::size_t n = 0;
  for (auto _ : st) benchmark::DoNotOptimize(n = iso_loops_raster(f.f, f.level, {}, 4).size());
  st.counters["loops"] = static_cast<double>(n);
  st.counters["pixels"] = static_cast<double>(f.f.total());
}
BENCHMARK(BM_IsoLoopsRaster4)->Unit(benchmark::kMicrosecond);

void BM_JigImageToPolygonsWholePixel(benchmark::State& st) {
  const auto& f = fixture();
  const Threads t(static_cast<int>(st.range(0)));
  DetectParams p;
  p.subpixel = false;
  for (auto _ : st) benchmark::DoNotOptimize(detect(f.frame, f.model, &f.cal, p).objects.size());
}
BENCHMARK(BM_JigImageToPolygonsWholePixel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_JigForegroundOnly(benchmark::State& st) {
  const auto& f = fixture();
  const Threads t(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(f.model.foreground(f.frame, 4.0).data);
}
BENCHMARK(BM_JigForegroundOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Mog2Apply(benchmark::State& st) {
  const auto& f = fixture();
  const Threads t(static_cast<int>(st.range(0)));
  auto mog = cv::createBackgroundSubtractorMOG2();  // OpenCV defaults (history 500, shadows on)
  cv::Mat fg;
  for (int i = 0; i < 20; ++i) mog->apply(i % 2 ? f.bg1 : f.bg2, fg);
  for (auto _ : st) {
    mog->apply(f.frame, fg);
    benchmark::DoNotOptimize(fg.data);
  }
}
BENCHMARK(BM_Mog2Apply)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Records each benchmark's real time per iteration for the ratio line.
class Recorder : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ms, cpu_ms;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (r.aggregate_name.empty() || r.aggregate_name == "median") {
        ms[r.run_name.str()] = r.GetAdjustedRealTime();
        cpu_ms[r.run_name.str()] = r.GetAdjustedCPUTime();
      }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Recorder rec;
  benchmark::RunSpecifiedBenchmarks(&rec);
  for (const char* arg : {"0", "1"}) {
    const auto a = rec.ms.find(std::string("BM_JigImageToPolygons/") + arg + "/real_time");
    const auto r = rec.ms.find(std::string("BM_JigImageToPolygonsRasterContours/") + arg + "/real_time");
    const std::string threads = arg[0] == '1' ? "1 OpenCV thread" : fmt::format("{} OpenCV threads", cv::getNumThreads());
    auto ratio = [&](const char* what, const std::string& jig, const std::string& mog) {
      const auto x = rec.ms.find(jig + arg + "/real_time"), y = rec.ms.find(mog + arg + "/real_time");
      if (x != rec.ms.end() && y != rec.ms.end())
        fmt::print("{}, {}: jig {:.2f} ms, MOG2 apply {:.2f} ms, ratio jig/MOG2 {:.2f} (CPU {:.2f} / {:.2f} ms: {:.2f})\n", what,
                   threads, x->second, y->second, x->second / y->second, rec.cpu_ms[x->first], rec.cpu_ms[y->first],
                   rec.cpu_ms[x->first] / rec.cpu_ms[y->first]);
    };
    ratio("1280x800 frame, detect()", "BM_JigImageToPolygons/", "BM_Mog2Apply/");
    ratio("1280x800 frame, Detector::detect()", "BM_JigDetectorImageToPolygons/", "BM_Mog2Apply/");
    ratio("demo frame, detect()", "BM_DemoJigImageToPolygons/", "BM_DemoMog2Apply/");
    ratio("demo frame, Detector::detect()", "BM_DemoJigDetectorImageToPolygons/", "BM_DemoMog2Apply/");
    if (a != rec.ms.end() && r != rec.ms.end())
      fmt::print("1280x800 frame, {}: with the raster contour reference {:.2f} ms, marching squares / raster {:.2f}\n",
                 threads, r->second, a->second / r->second);
  }
  const auto m = rec.ms.find("BM_IsoLoopsMarchingSquares"), q = rec.ms.find("BM_IsoLoopsRaster4");
  if (m != rec.ms.end() && q != rec.ms.end())
    fmt::print("one object's field: iso_loops {:.1f} us, iso_loops_raster(4) {:.1f} us, ratio {:.3f}\n", m->second,
               q->second, m->second / q->second);  // both in kMicrosecond
  benchmark::Shutdown();
  return 0;
}
