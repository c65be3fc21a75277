// OpenCV's imgcodecs, videoio and highgui through plugins loaded on first use (opencv_io.hpp).
#include "jig/core/opencv_io.hpp"

#include "jig/core/data_dir.hpp"

#include <dlfcn.h>
#include <fmt/core.h>

#include <filesystem>
#include <system_error>

#include "jig/core/error.hpp"
#include "plugin_api.hpp"

#ifndef JIG_PLUGIN_BUILD_DIR
#error "JIG_PLUGIN_BUILD_DIR: the build tree's lib/jig (core/CMakeLists.txt)"
#endif
#ifndef JIG_PLUGIN_INSTALL_REL
#error "JIG_PLUGIN_INSTALL_REL: the installed plugins' folder relative to bin/ (core/CMakeLists.txt)"
#endif

namespace jig::cvio {

namespace fs = std::filesystem;

std::vector<std::string> plugin_candidates(const std::string& part) {
  const std::string file = "libjig_opencv_" + part + ".so";
  std::vector<std::string> out;
  // Next to the executable, as data_dir() finds share/jig.
  if (const fs::path exe = executable_path(); !exe.empty()) out.push_back((exe.parent_path() / JIG_PLUGIN_INSTALL_REL / file).lexically_normal().string());
  const std::string build = (fs::path(JIG_PLUGIN_BUILD_DIR) / file).string();
  if (out.empty() || out.front() != build) out.push_back(build);
  out.push_back(file);
  return out;
}

namespace {

// dlopen's the plugin `part` and returns its table (never null); throws InputError.
// Never dlclose'd: the table lives as long as the process.
template <class Table>
const Table* load(const char* part) {
  const std::string symbol = fmt::format("jig_opencv_{}_api", part);
  const std::vector<std::string> candidates = plugin_candidates(part);
  std::string tried;
  for (const std::string& c : candidates) {
    const bool bare = c.find('/') == std::string::npos;
    std::error_code ec;
    if (!bare && !fs::exists(c, ec)) {
      tried += (tried.empty() ? "" : ", ") + c;
      continue;
    }
    void* handle = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      if (bare) break;  // not on the loader's path either
      throw InputError(fmt::format("cannot load OpenCV's {} for jig: {}", part, why ? why : c));
    }
    using Entry = const Table* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, symbol.c_str()));
    const Table* table = entry ? entry() : nullptr;
    if (!table || table->abi != plugin::kPluginAbi)
      throw InputError(fmt::format("{}: not a plugin of this jig build (no {} of ABI {})", c, symbol, plugin::kPluginAbi));
    return table;
  }
  throw InputError(fmt::format("OpenCV's {} for jig is missing: {} is not at {} nor on the library path (an incomplete installation?)",
                               part, candidates.back(), tried));
}

const plugin::Imgcodecs& codecs() {
  static const plugin::Imgcodecs* t = load<plugin::Imgcodecs>("imgcodecs");
  return *t;
}
const plugin::Videoio& video() {
  static const plugin::Videoio* t = load<plugin::Videoio>("videoio");
  return *t;
}
const plugin::Highgui& gui() {
  static const plugin::Highgui* t = load<plugin::Highgui>("highgui");
  return *t;
}

}  // namespace

cv::Mat imread(const std::string& path, int flags) { return codecs().imread(path, flags); }
bool imwrite(const std::string& path, cv::InputArray image, const std::vector<int>& params) {
  return codecs().imwrite(path, image, params);
}
cv::Mat imdecode(cv::InputArray bytes, int flags) { return codecs().imdecode(bytes, flags); }
bool imencode(const std::string& ext, cv::InputArray image, std::vector<unsigned char>& bytes,
              const std::vector<int>& params) {
  return codecs().imencode(ext, image, bytes, params);
}

VideoCapture::VideoCapture() : capture_(video().create()) {}
VideoCapture::~VideoCapture() { video().destroy(capture_); }
bool VideoCapture::open(int index, int api) { return video().open_index(capture_, index, api); }
bool VideoCapture::open(const std::string& name, int api) { return video().open_name(capture_, name, api); }
bool VideoCapture::isOpened() const { return video().is_opened(capture_); }
bool VideoCapture::read(cv::OutputArray frame) { return video().read(capture_, frame); }

void namedWindow(const std::string& name, int flags) { gui().named_window(name, flags); }
void setMouseCallback(const std::string& name, MouseCallback callback, void* user) {
  gui().set_mouse_callback(name, callback, user);
}
void imshow(const std::string& name, cv::InputArray image) { gui().imshow(name, image); }
int waitKey(int delay_ms) { return gui().wait_key(delay_ms); }
void destroyWindow(const std::string& name) { gui().destroy_window(name); }

}  // namespace jig::cvio
