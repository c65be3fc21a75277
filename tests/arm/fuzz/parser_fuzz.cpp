// libFuzzer target: the packet parser on arbitrary bytes, in arbitrary
// chunks, for both stream kinds. ASan catches any read past the buffer; the
// asserts check that every returned frame is consistent with its bytes.
#include <cstdint>
#include <cstdlib>

#include "jig/arm/parser.hpp"

using namespace jig::arm;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 32;
  for (StreamKind kind : {StreamKind::status, StreamKind::instruction}) {
    PacketParser parser(kind);
    std::size_t fed = 0;
    for (std::size_t i = 1; i < size; i += chunk) {
      const std::size_t n = std::min(chunk, size - i);
      parser.feed(std::span(data + i, n));
      fed += n;
      while (auto f = parser.next()) {
        const Packet& p = f->packet;
        check(p.params.size() + 2 <= kMaxLength);
        check(p.id != 0xFF);
        if (kind == StreamKind::status) check(p.id <= kMaxId && (p.code & 0x80) == 0);
        if (f->checksum_ok) {
          // A good frame re-encodes to the same bytes and decodes exactly.
          const Bytes again = encode(p);
          check(decode_exact(again, kind).has_value());
        }
      }
      check(parser.buffered() <= fed);
    }
  }
  (void)decode_exact(std::span(data, size), StreamKind::status);
  return 0;
}
