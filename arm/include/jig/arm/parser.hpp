#pragma once
// Resynchronising stream parser for protocol 1.0 packets. Bytes arrive in any
// chunks; the parser finds `FF FF`, rejects impossible ids and lengths and bad
// checksums, skips garbage, and never reads past its buffer.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "jig/arm/protocol.hpp"

namespace jig::arm {

// What the stream is expected to carry. Status packets never come from the
// broadcast id and have bit 7 of the error byte clear.
enum class StreamKind { instruction, status };

struct ParserStats {
  std::size_t packets = 0;         // good packets returned
  std::size_t bad_checksums = 0;   // framed packets whose checksum did not match
  std::size_t bad_headers = 0;     // FF FF with an impossible id, length or error byte
  std::size_t garbage_bytes = 0;   // bytes skipped while searching for FF FF
};

struct Frame {
  Packet packet;
  bool checksum_ok = true;  // false: the packet framed but its checksum failed
};

class PacketParser {
 public:
  explicit PacketParser(StreamKind kind) : kind_(kind) {}
  void feed(std::span<const std::uint8_t> bytes);
  // The next framed packet (good, or framed with a bad checksum so that a
  // servo can answer with the checksum error bit), skipping garbage;
  // nullopt when more bytes are needed. A bad-checksum frame consumes only its
  // two header bytes, so a real packet hidden inside it is still found.
  std::optional<Frame> next();
  // Next packet with a good checksum (bad ones are counted and skipped).
  std::optional<Packet> next_good();
  void clear();
  std::size_t buffered() const { return buf_.size() - pos_; }
  const ParserStats& stats() const { return stats_; }

 private:
  void compact();
  StreamKind kind_;
  Bytes buf_;
  std::size_t pos_ = 0;
  ParserStats stats_;
};

// Decodes a span that must hold exactly one well-formed packet; nullopt otherwise.
std::optional<Packet> decode_exact(std::span<const std::uint8_t> bytes, StreamKind kind);

}  // namespace jig::arm
