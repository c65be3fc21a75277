#include "jig/core/image_file.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/limits.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <sys/stat.h>
#include <sstream>

#include "jig/core/error.hpp"

namespace jig {
namespace {
std::uint32_t be32(const std::string& b, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at])} << 24) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 2])} << 8) | std::uint32_t{static_cast<unsigned char>(b[at + 3])};
}
std::uint32_t le32(const std::string& b, std::size_t at) {
  return std::uint32_t{static_cast<unsigned char>(b[at])} | (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 8) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 2])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 3])} << 24);
}
unsigned byte(const std::string& b, std::size_t at) { return static_cast<unsigned char>(b[at]); }

void png(const std::string& b, const std::string& src, const char* what, ImageHeader& h) {
  // Signature, then IHDR (length 13): width, height at 16 and 20.
  if (b.size() < 33 || b.compare(12, 4, "IHDR") != 0)
    throw InputError(fmt::format("{}: truncated PNG {} (no IHDR header)", src, what));
  h.width = be32(b, 16), h.height = be32(b, 20);
  // The last chunk is IEND: length 0, "IEND", CRC; a PNG cut short has none.
  if (b.size() < 45 || b.compare(b.size() - 8, 4, "IEND") != 0)
    throw InputError(fmt::format("{}: truncated PNG {} (no IEND chunk at the end)", src, what));
}

void jpeg(const std::string& b, const std::string& src, const char* what, ImageHeader& h) {
  // Markers up to the first start of scan: a SOFn gives the size.
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (byte(b, at) != 0xFF) throw InputError(fmt::format("{}: corrupt JPEG {} (bad marker at byte {})", src, what, at));
    const unsigned m = byte(b, at + 1);
    if (m == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {
      at += 2;
      continue;
    }
    const std::size_t len = (std::size_t{byte(b, at + 2)} << 8) | byte(b, at + 3);
    if (len < 2) throw InputError(fmt::format("{}: corrupt JPEG {} (segment length {} at byte {})", src, what, len, at));
    const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof && at + 9 <= b.size()) {
      h.height = (std::int64_t{byte(b, at + 5)} << 8) | byte(b, at + 6);
      h.width = (std::int64_t{byte(b, at + 7)} << 8) | byte(b, at + 8);
    }
    if (m == 0xDA) break;
    at += 2 + len;
  }
  if (h.width == 0 && h.height == 0)
    throw InputError(fmt::format("{}: truncated JPEG {} (no frame header)", src, what));
  // The end-of-image marker FF D9 closes the file (a little padding after it is tolerated).
  constexpr std::size_t kPadding = 64;
  const std::size_t eoi = b.rfind("\xFF\xD9");
  if (eoi == std::string::npos || eoi < at || eoi + 2 + kPadding < b.size())
    throw InputError(fmt::format("{}: truncated JPEG {} (no end-of-image marker)", src, what));
}

void bmp(const std::string& b, const std::string& src, const char* what, ImageHeader& h) {
  if (b.size() < 30) throw InputError(fmt::format("{}: truncated BMP {} (header cut short)", src, what));
  const auto w = static_cast<std::int32_t>(le32(b, 18)), hh = static_cast<std::int32_t>(le32(b, 22));
  h.width = w < 0 ? -std::int64_t{w} : w;
  h.height = hh < 0 ? -std::int64_t{hh} : hh;
  const unsigned bpp = byte(b, 28) | (byte(b, 29) << 8);
  const std::uint32_t offset = le32(b, 10);
  if (h.width * h.height <= kMaxImagePixels && bpp >= 8 && byte(b, 30) == 0) {  // uncompressed: the size is known
    const std::int64_t row = (h.width * bpp + 31) / 32 * 4;
    if (static_cast<std::int64_t>(b.size()) < std::int64_t{offset} + row * h.height)
      throw InputError(fmt::format("{}: truncated BMP {} ({} bytes, its {}x{} pixels need {})", src, what, b.size(),
                                   h.width, h.height, std::int64_t{offset} + row * h.height));
  }
}
}  // namespace

ImageHeader check_image_bytes(const std::string& b, const std::string& src, const char* what) {
  if (b.empty()) throw InputError(fmt::format("{}: empty file (0 bytes), no {} in it", src, what));
  ImageHeader h;
  if (b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    h.format = "png";
    png(b, src, what, h);
  } else if (b.size() >= 2 && byte(b, 0) == 0xFF && byte(b, 1) == 0xD8) {
    h.format = "jpeg";
    jpeg(b, src, what, h);
  } else if (b.size() >= 2 && b.compare(0, 2, "BM") == 0) {
    h.format = "bmp";
    bmp(b, src, what, h);
  }
  if (h.width < 0 || h.height < 0 || (h.format.size() && (h.width == 0 || h.height == 0)))
    throw InputError(fmt::format("{}: {} header gives {}x{} pixels", src, what, h.width, h.height));
  if (h.width * h.height > kMaxImagePixels)
    throw InputError(fmt::format("{}: {} header gives {}x{} pixels, more than the {} an input image may have", src,
                                 what, h.width, h.height, kMaxImagePixels));
  return h;
}

std::string read_image_file(const std::filesystem::path& path, const char* what, ImageHeader* header) {
  if (is_stdio(path)) {  // `-`: the bytes of stdin, with the same checks
    std::string bytes = read_file(path, kMaxInputFileBytes);
    if (bytes.empty()) throw InputError(fmt::format("stdin: empty ({} expected)", what));
    const ImageHeader h = check_image_bytes(bytes, "stdin", what);
    if (header) *header = h;
    return bytes;
  }
  const std::string src = path.string();
  struct stat st {};
  if (::stat(src.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError(fmt::format("{}: {} file not found", src, what));
    throw InputError(fmt::format("{}: cannot read {} file ({})", src, what, std::strerror(err)));
  }
  if (S_ISDIR(st.st_mode))
    throw InputError(fmt::format("{}: is a directory, not a file ({} expected)", src, what));
  if (!S_ISREG(st.st_mode))
    throw InputError(fmt::format("{}: not a regular file ({} expected)", src, what));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read {} file ({})", src, what, std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read error ({} file)", src, what));
  std::string bytes = ss.str();
  const ImageHeader h = check_image_bytes(bytes, src, what);
  if (header) *header = h;
  return bytes;
}

}  // namespace jig
